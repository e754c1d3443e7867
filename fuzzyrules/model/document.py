"""The root of one `.rules` file, with the documents it uses."""

from pydantic import Field

from fuzzyrules.model.base import Node
from fuzzyrules.model.controller import Controller
from fuzzyrules.model.system import System


class Use(Node):
    """`use "other.rules"`: the controllers and systems of another file become visible here."""

    path: str


class Document(Node):
    """One parsed `.rules` file; `source` is its text (for rendering diagnostics), `used` the files it uses."""

    path: str
    source: str = Field(default="", exclude=True, repr=False)
    uses: tuple[Use, ...] = ()
    controllers: tuple[Controller, ...] = ()
    systems: tuple[System, ...] = ()
    used: "tuple[Document, ...]" = Field(default=(), exclude=True, repr=False)

    def local(self, name: str) -> Controller | System | None:
        """The controller or system called `name` defined in this file."""
        return next((c for c in (*self.controllers, *self.systems) if c.name == name), None)

    def find(self, name: str) -> Controller | System | None:
        """`name` defined here or in a used file (this file first, then uses in order)."""
        found = self.local(name)
        for doc in self.used:
            found = found or doc.find(name)
        return found

    def visible_names(self) -> list[str]:
        """Every controller and system name visible from this file."""
        names = [c.name for c in (*self.controllers, *self.systems)]
        for doc in self.used:
            names += [n for n in doc.visible_names() if n not in names]
        return names

    def sources(self) -> dict[str, str]:
        """Path -> text of this file and every file it uses (for rendering diagnostics)."""
        out = {self.path: self.source}
        for doc in self.used:
            out.update(doc.sources())
        return out

    @property
    def entities(self) -> tuple[Controller | System, ...]:
        """Controllers then systems of this file."""
        return (*self.controllers, *self.systems)
