"""A controller: its operators, variables and rule sources."""

import weakref
from typing import Annotated, Literal, Union

from pydantic import Field

from fuzzyrules.errors import Span
from fuzzyrules.model.base import Node, Ref
from fuzzyrules.model.rules import Activation, Rule, RuleSource
from fuzzyrules.model.variables import Variable

T_NORMS = ("min", "product", "lukasiewicz", "drastic", "einstein", "hamacher", "nilpotent")
S_NORMS = ("max", "probor", "bounded", "drastic", "einstein", "hamacher", "nilpotent", "sum")
DEFUZZIFIERS = ("cos", "centroid", "bisector", "som", "mom", "lom", "weighted_sum", "tsukamoto", "tsukamoto_sum")
REDUCERS = ("km", "ekm", "eiasc", "exhaustive")
SAMPLINGS = ("midpoint", "inclusive", "left")
INTEGRAL_DEFUZZIFIERS = ("centroid", "bisector", "som", "mom", "lom")
"""The defuzzifiers that sample the aggregated set at `resolution` points (by `sampling`)."""

TNorm = Literal["min", "product", "lukasiewicz", "drastic", "einstein", "hamacher", "nilpotent"]
SNorm = Literal["max", "probor", "bounded", "drastic", "einstein", "hamacher", "nilpotent", "sum"]


class Settings(Node):
    """Operators of one controller (each has a default, so a file states only what it changes).

    `defuzzifier`:
    - `cos`: centre of sets, the weighted average of the consequents' values (eq. 15 for IT2): a crisp,
      linear or formula consequent gives its value (Takagi-Sugeno), a shape its centroid;
    - `weighted_sum`: the same without the division (fuzzylite WeightedSum);
    - `tsukamoto` / `tsukamoto_sum`: the weighted average / sum of the x at which each monotonic
      consequent reaches its rule's firing;
    - `centroid`, `bisector`, `som` / `mom` / `lom` (smallest / mean / largest of maximum): Mamdani,
      implication and aggregation, then the aggregated set sampled at `resolution` points (`sampling`:
      fuzzylite's midpoint rule, MATLAB's inclusive linspace, or jFuzzyLogic's left points). For IT2 only
      `centroid`, the centroid type reduction of the aggregated IT2 set.

    `aggregation` unset means `max` for the sampled defuzzifiers and, for `cos` and the weighted ones,
    that every rule counts on its own; set for those, the firings of rules sharing a consequent term are
    first combined with it (fuzzylite's grouping).
    """

    t_norm: TNorm = "min"
    s_norm: SNorm = "max"
    implication: TNorm = "min"
    aggregation: SNorm | None = None
    defuzzifier: Literal[
        "cos", "centroid", "bisector", "som", "mom", "lom", "weighted_sum", "tsukamoto", "tsukamoto_sum"
    ] = "cos"
    resolution: int = 1000
    sampling: Literal["midpoint", "inclusive", "left"] = "midpoint"
    reducer: Literal["km", "ekm", "eiasc", "exhaustive"] = "km"
    activation: Activation = Activation.model_construct()  # all defaults: no validator built at import
    lines: dict[str, Span] = Field(default_factory=dict, exclude=True, repr=False)
    """Where each stated setting was written (field name -> span of its line), for diagnostics."""

    def line(self, field: str, default: Span | None = None) -> Span | None:
        """The span of the line that set `field`, else `default`."""
        return self.lines.get(field, default)

    def for_output(self, variable: Variable) -> "Settings":
        """These settings with the output's own `defuzzify` / `aggregation` lines applied."""
        changes = {k: v for k, v in variable.options.items() if v is not None}
        return self.model_copy(update=changes) if changes else self

    @property
    def aggregation_or_default(self) -> str | None:
        """The aggregation in force: the stated one, else `max` for the sampled defuzzifiers, None (each
        rule on its own) for the weighted ones."""
        if self.aggregation is not None:
            return self.aggregation
        return "max" if self.defuzzifier in INTEGRAL_DEFUZZIFIERS else None


class DefaultValue(Node):
    """`output = value` in a `when no rule fires` clause."""

    variable: Ref
    value: float
    """The default; nan is allowed (fuzzylite's `default: nan`)."""


class NoFireError(Node):
    """When no rule fires, evaluation raises an error naming the input."""

    kind: Literal["error"] = "error"


class NoFireDefault(Node):
    """When no rule fires, each output takes its stated default value."""

    kind: Literal["default"] = "default"
    values: tuple[DefaultValue, ...]

    def value(self, output: str) -> float | None:
        """The default of `output`, or None when it is not given."""
        return next((v.value for v in self.values if v.variable.name == output), None)


NoFire = Annotated[Union[NoFireError, NoFireDefault], Field(discriminator="kind")]

_EXPANDED: dict[int, tuple[tuple, tuple]] = {}
"""id(controller) -> (the body it was expanded from, its rules); an entry goes with its controller. The
body check makes a stale id harmless: the entry holds its body, so no live controller can have it."""


class Controller(Node):
    """A fuzzy controller definition (instantiable several times in a system)."""

    kind: Literal["controller"] = "controller"
    name: str
    settings: Settings = Settings()
    no_fire: NoFire = NoFireError()
    inputs: tuple[Variable, ...] = ()
    outputs: tuple[Variable, ...] = ()
    body: tuple[RuleSource, ...] = ()

    def rules(self) -> tuple[Rule, ...]:
        """All rules, from rule blocks and tables, in source order.

        Tables are expanded once per controller (the checks and the compiler ask several times, and a
        100 x 100 table is 10,000 rules). The expansion is kept outside the model, so that it takes no part
        in equality or dumps; a copy with another body expands its own.
        """
        hit = _EXPANDED.get(id(self))
        if hit is not None and hit[0] is self.body:
            return hit[1]
        out: list[Rule] = []
        for source in self.body:
            out.extend(source.rules if source.kind == "rules" else source.rules())
        if hit is None:
            weakref.finalize(self, _EXPANDED.pop, id(self), None)
        _EXPANDED[id(self)] = (self.body, tuple(out))
        return _EXPANDED[id(self)][1]

    def variable(self, name: str) -> Variable | None:
        """The input or output variable called `name`, or None."""
        return next((v for v in (*self.inputs, *self.outputs) if v.name == name), None)

    @property
    def input_names(self) -> tuple[str, ...]:
        """Input names in declaration order."""
        return tuple(v.name for v in self.inputs)

    @property
    def output_names(self) -> tuple[str, ...]:
        """Output names in declaration order."""
        return tuple(v.name for v in self.outputs)
