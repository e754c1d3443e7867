"""Membership-function shapes and interval type-2 footprints of uncertainty (FOU).

A `Term` declares its nominal (type-1) shape and, optionally, how its FOU is built, so one file compiles
to both T1 and IT2. Parameter names match the kernels in `fuzzyrules.shapes`.
"""

from typing import Literal

from pydantic import ValidationInfo, field_validator

from fuzzyrules.model.base import Node, Ref, invariant, one_of
from fuzzyrules.shapes import parameter_problem, problem


class _Shape(Node):
    """A membership function's fields; `fuzzyrules.shapes` checks its parameters (`parameter_problem`,
    `problem`: orderings, finiteness, widths), the model only the height every shape shares."""

    height: float = 1.0

    @field_validator("height")
    @classmethod
    def _height_in_unit_interval(cls, v: float) -> float:
        if not 0.0 < v <= 1.0:
            raise ValueError(f"height must lie in (0, 1], got {v:g}")
        return v

    @field_validator("*")
    @classmethod
    def _parameter_rules(cls, v: object, info: ValidationInfo) -> object:
        """A parameter wrong on its own (gaussian's sigma): reported beside the other fields' mistakes."""
        message = parameter_problem(cls.model_fields["kind"].default, info.field_name, v)
        if message is not None:
            raise ValueError(message)
        return v

    @invariant
    def _shape_rules(self) -> None:
        """The parameters together, as `fuzzyrules.shapes` states their rules."""
        message = problem(self.kind, self.params())
        if message is not None:
            raise ValueError(message)

    def params(self) -> dict[str, float]:
        """The kernel parameters by name (no `kind`, no span)."""
        return self.model_dump(exclude={"kind"})


class Triangle(_Shape):
    """mu(x) = height * max(0, min((x - a)/(b - a), (c - x)/(c - b)))."""

    kind: Literal["triangle"] = "triangle"
    a: float
    b: float
    c: float


class Trapezoid(_Shape):
    """mu(x) = height * max(0, min((x - a)/(b - a), 1, (d - x)/(d - c)))."""

    kind: Literal["trapezoid"] = "trapezoid"
    a: float
    b: float
    c: float
    d: float


class Gaussian(_Shape):
    """mu(x) = height * exp(-(x - mean)^2 / (2 sigma^2))."""

    kind: Literal["gaussian"] = "gaussian"
    mean: float
    sigma: float


class Gaussian2(_Shape):
    """Two-sided gaussian: sigma1 gaussian left of mean1, 1 on [mean1, mean2], sigma2 gaussian right of mean2."""

    kind: Literal["gaussian2"] = "gaussian2"
    mean1: float
    sigma1: float
    mean2: float
    sigma2: float


class Bell(_Shape):
    """Generalised bell: mu(x) = height / (1 + |(x - center)/width|^(2 slope))."""

    kind: Literal["bell"] = "bell"
    center: float
    width: float
    slope: float


class Sigmoid(_Shape):
    """mu(x) = height / (1 + exp(-slope (x - inflection)))."""

    kind: Literal["sigmoid"] = "sigmoid"
    inflection: float
    slope: float


class ZShape(_Shape):
    """Spline-based Z shape (MATLAB zmf): 1 left of a, 0 right of b."""

    kind: Literal["zshape"] = "zshape"
    a: float
    b: float


class SShape(_Shape):
    """Spline-based S shape (MATLAB smf): 0 left of a, 1 right of b."""

    kind: Literal["sshape"] = "sshape"
    a: float
    b: float


class PiShape(_Shape):
    """MATLAB pimf: sshape(a, b) * zshape(c, d)."""

    kind: Literal["pishape"] = "pishape"
    a: float
    b: float
    c: float
    d: float


class Rectangle(_Shape):
    """mu(x) = height on [a, b], 0 elsewhere."""

    kind: Literal["rectangle"] = "rectangle"
    a: float
    b: float


class Ramp(_Shape):
    """fuzzylite Ramp: 0 at `start`, rising (or falling, when end < start) linearly to 1 at `end`, flat beyond."""

    kind: Literal["ramp"] = "ramp"
    start: float
    end: float


class Spike(_Shape):
    """fuzzylite Spike: mu(x) = height * exp(-|10 (x - center) / width|)."""

    kind: Literal["spike"] = "spike"
    center: float
    width: float


class Cosine(_Shape):
    """fuzzylite Cosine: mu(x) = height * (1 + cos(2 pi (x - center) / width)) / 2 on |x - center| <= width/2."""

    kind: Literal["cosine"] = "cosine"
    center: float
    width: float


class Concave(_Shape):
    """fuzzylite Concave: mu(x) = (end - inflection) / (2 end - inflection - x), increasing towards `end`
    (decreasing when end < inflection); 1 beyond `end`."""

    kind: Literal["concave"] = "concave"
    inflection: float
    end: float


class Binary(_Shape):
    """fuzzylite Binary: height on the side of `start` that `direction` points to (x >= start when
    direction > start, x <= start when direction < start), 0 elsewhere."""

    kind: Literal["binary"] = "binary"
    start: float
    direction: float


class SigmoidDifference(_Shape):
    """mu(x) = height * |s(x; rising, left) - s(x; falling, right)|, s(x; k, c) = 1 / (1 + exp(-k (x - c)))."""

    kind: Literal["sigmoid_difference"] = "sigmoid_difference"
    left: float
    rising: float
    falling: float
    right: float


class SigmoidProduct(_Shape):
    """mu(x) = height * s(x; rising, left) * s(x; falling, right), s(x; k, c) = 1 / (1 + exp(-k (x - c)))."""

    kind: Literal["sigmoid_product"] = "sigmoid_product"
    left: float
    rising: float
    falling: float
    right: float


class Arc(_Shape):
    """fuzzylite Arc: a quarter circle from 0 at `start` to 1 at `end` (falling when end < start)."""

    kind: Literal["arc"] = "arc"
    start: float
    end: float


class SemiEllipse(_Shape):
    """fuzzylite SemiEllipse: the upper half of the ellipse over [start, end], reaching 1 at the middle."""

    kind: Literal["semi_ellipse"] = "semi_ellipse"
    start: float
    end: float


class Elliptic(_Shape):
    """PyIT2FLS elliptic: mu(x) = height (1 - |(x - center) / width|^exponent)^(1 / exponent) on |x - center| <= width."""

    kind: Literal["elliptic"] = "elliptic"
    center: float
    width: float
    exponent: float


class Discrete(_Shape):
    """Piecewise linear through the points (x, mu), x non-decreasing; the end values hold beyond the ends."""

    kind: Literal["discrete"] = "discrete"
    points: tuple[tuple[float, float], ...]

    def params(self) -> dict[str, float]:
        """x and mu columns (the kernel's `xs`, `ys`) and the height."""
        return {"xs": tuple(p[0] for p in self.points), "ys": tuple(p[1] for p in self.points),
                "height": self.height}


class Constant(Node):
    """A crisp consequent value (a singleton for centre-of-sets)."""

    kind: Literal["constant"] = "constant"
    value: float

    def params(self) -> dict[str, float]:
        """The kernel parameters by name."""
        return {"value": self.value}


class Coefficient(Node):
    """One `input: factor` of a linear consequent."""

    variable: Ref
    value: float


class Linear(Node):
    """A Takagi-Sugeno linear consequent: constant + sum of factor * input (fuzzylite Linear, MATLAB linear)."""

    kind: Literal["linear"] = "linear"
    constant: float = 0.0
    coefficients: tuple[Coefficient, ...] = ()

    def params(self) -> dict[str, object]:
        """The constant and the factors by input name."""
        return {"constant": self.constant, "coefficients": {c.variable.name: c.value for c in self.coefficients}}


class Formula(Node):
    """A formula over the inputs (and outputs declared before), as text: a consequent value, or a membership
    function of its own input (fuzzylite Function). `fuzzyrules.model.formula` parses and evaluates it."""

    kind: Literal["formula"] = "formula"
    text: str

    def params(self) -> dict[str, object]:
        """The formula text."""
        return {"text": self.text}


SHAPES = (Triangle, Trapezoid, Gaussian, Gaussian2, Bell, Sigmoid, ZShape, SShape, PiShape, Rectangle, Ramp, Spike,
          Cosine, Concave, Binary, SigmoidDifference, SigmoidProduct, Arc, SemiEllipse, Elliptic, Discrete,
          Constant, Linear, Formula)
"""What a term's shape may be: a membership function or a consequent value."""

Shape = one_of(*SHAPES)

MEMBERSHIP_SHAPES: dict[str, type] = {
    cls.model_fields["kind"].default: cls for cls in SHAPES if issubclass(cls, _Shape)
}
"""DSL name -> shape class, for the membership functions a user may call by name (the `_Shape`s of
`SHAPES`, in its order)."""

VALUE_TERMS: dict[str, type] = {"linear": Linear, "formula": Formula}
"""DSL name -> consequent-value class (Takagi-Sugeno consequents that depend on the inputs)."""

MONOTONIC_SHAPES = ("ramp", "sigmoid", "sshape", "zshape", "concave")
"""The shapes a Tsukamoto consequent may use: each is invertible, so a firing degree gives one x."""


def positional_params(cls: type) -> tuple[str, ...]:
    """The parameter names a shape takes positionally, in DSL order (height is keyword-only)."""
    return tuple(n for n in cls.model_fields if n not in ("span", "kind", "height"))


# ---------------------------------------------------------------- footprints of uncertainty


class SigmaFou(Node):
    """Gaussian with uncertain standard deviation sigma in [lo, hi]: LMF uses lo, UMF uses hi."""

    kind: Literal["sigma"] = "sigma"
    lo: float
    hi: float


class MeanFou(Node):
    """Gaussian with uncertain mean in [lo, hi]: UMF flat between the means, LMF the lower of the two."""

    kind: Literal["mean"] = "mean"
    lo: float
    hi: float


class WidthFou(Node):
    """Triangle/trapezoid with uncertain width: the distances from the core scale by [lo, hi] (lo <= 1 <= hi)."""

    kind: Literal["width"] = "width"
    lo: float
    hi: float


class LowerScaledFou(Node):
    """MATLAB-style FOU: UMF = the nominal shape, LMF = scale * max(0, (UMF - lag) / (1 - lag)).

    `lag` is given per side of the peak (left, right), each in [0, 1).
    """

    kind: Literal["lower"] = "lower"
    scale: float
    lag: tuple[float, float] = (0.0, 0.0)


class ExplicitFou(Node):
    """An explicit lower/upper membership function pair around the nominal shape."""

    kind: Literal["explicit"] = "explicit"
    lower: Shape
    upper: Shape


class IntervalFou(Node):
    """An interval consequent [lo, hi] around a crisp nominal value."""

    kind: Literal["interval"] = "interval"
    lo: float
    hi: float


Fou = one_of(SigmaFou, MeanFou, WidthFou, LowerScaledFou, ExplicitFou, IntervalFou)


class Term(Node):
    """A linguistic term: a name, its nominal (T1) shape and its optional IT2 footprint."""

    name: str
    shape: Shape
    fou: Fou | None = None
