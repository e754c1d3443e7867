"""Linguistic variables: a name, a universe [lo, hi] with a unit, and their terms."""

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
    defuzzifier: str | None = None
    """An output's own `defuzzify` line (None: the controller's); `resolution` / `sampling` likewise."""
    resolution: int | None = None
    sampling: str | None = None
    aggregation: str | None = None
    lock_previous: bool = False
    """`lock previous`: a nan result (no rule fired, or a formula undefined) takes the output's previous
    value, the row before in a batch, else the previous call's (fuzzylite's lock-previous)."""
    lock_range: bool = False
    """`lock range` on an output: its value is clipped to the universe (fuzzylite's lock-range)."""
    outside: Literal["clamp", "extrapolate"] = "clamp"
    """An input's values outside its universe: `clamp`ed to it (the default), or `extrapolate`d: the terms
    are evaluated where the value is (fuzzylite's input without lock-range)."""

    @property
    def options(self) -> dict[str, object]:
        """The per-output settings (None where the controller's apply)."""
        return {"defuzzifier": self.defuzzifier, "resolution": self.resolution, "sampling": self.sampling,
                "aggregation": self.aggregation}

    def term(self, name: str) -> Term | None:
        """The term called `name`, or None."""
        return next((t for t in self.terms if t.name == name), None)

    @property
    def term_names(self) -> tuple[str, ...]:
        """Term names in declaration order."""
        return tuple(t.name for t in self.terms)
