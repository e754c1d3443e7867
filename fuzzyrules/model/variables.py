"""Linguistic variables: a name, a universe [lo, hi] with a unit, and their terms."""

from __future__ import annotations

from typing import Literal

from fuzzyrules.model.base import Node
from fuzzyrules.model.terms import Term


class Variable(Node):
    """An input or output variable of a controller, or an input of a system (which has no terms)."""

    name: str
    role: Literal["input", "output"]
    lo: float
    hi: float
    unit: str | None = None
    terms: tuple[Term, ...] = ()

    def term(self, name: str) -> Term | None:
        """The term called `name`, or None."""
        return next((t for t in self.terms if t.name == name), None)

    @property
    def term_names(self) -> tuple[str, ...]:
        """Term names in declaration order."""
        return tuple(t.name for t in self.terms)
