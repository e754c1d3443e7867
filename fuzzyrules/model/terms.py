"""Membership-function shapes and interval type-2 footprints of uncertainty (FOU).

A `Term` declares its nominal (type-1) shape and, optionally, how its FOU is built, so one file compiles
to both T1 and IT2. Parameter names match the kernels in `fuzzyrules.compile.membership`.
"""

from __future__ import annotations

import math
from typing import Annotated, ClassVar, Literal, Union

from pydantic import Field, field_validator

from fuzzyrules.model.base import Node, invariant


def _require_order(kind: str, names: str, values: list[float]) -> None:
    if any(b < a for a, b in zip(values, values[1:])):
        got = " ".join(f"{n}={v:g}" for n, v in zip(names.split(), values))
        raise ValueError(f"{kind} parameters must satisfy {' <= '.join(names.split())}, got {got}")


class _Shape(Node):
    ORDERED: ClassVar[tuple[str, ...]] = ()
    """Parameters that must be non-decreasing (triangle a <= b <= c, ...)."""

    height: float = 1.0

    @field_validator("height")
    @classmethod
    def _height_in_unit_interval(cls, v: float) -> float:
        if not 0.0 < v <= 1.0:
            raise ValueError(f"height must lie in (0, 1], got {v:g}")
        return v

    @invariant
    def _check_order(self) -> None:
        _require_order(self.kind, " ".join(self.ORDERED), [getattr(self, n) for n in self.ORDERED])

    @invariant
    def _finite(self) -> None:
        bad = [f"{k}={v}" for k, v in self.params().items() if not math.isfinite(v)]
        if bad:
            raise ValueError(f"{self.kind} parameters must be finite numbers, got {', '.join(bad)}")

    def params(self) -> dict[str, float]:
        """The kernel parameters by name (no `kind`, no span)."""
        return self.model_dump(exclude={"kind"})


class Triangle(_Shape):
    """mu(x) = height * max(0, min((x - a)/(b - a), (c - x)/(c - b)))."""

    kind: Literal["triangle"] = "triangle"
    ORDERED: ClassVar[tuple[str, ...]] = ("a", "b", "c")
    a: float
    b: float
    c: float



class Trapezoid(_Shape):
    """mu(x) = height * max(0, min((x - a)/(b - a), 1, (d - x)/(d - c)))."""

    kind: Literal["trapezoid"] = "trapezoid"
    ORDERED: ClassVar[tuple[str, ...]] = ("a", "b", "c", "d")
    a: float
    b: float
    c: float
    d: float



class Gaussian(_Shape):
    """mu(x) = height * exp(-(x - mean)^2 / (2 sigma^2))."""

    kind: Literal["gaussian"] = "gaussian"
    mean: float
    sigma: float

    @field_validator("sigma")
    @classmethod
    def _sigma_positive(cls, v: float) -> float:
        if v < 0:
            raise ValueError(f"gaussian sigma must be >= 0, got {v:g}")
        return v


class Gaussian2(_Shape):
    """Two-sided gaussian: sigma1 gaussian left of mean1, 1 on [mean1, mean2], sigma2 gaussian right of mean2."""

    kind: Literal["gaussian2"] = "gaussian2"
    mean1: float
    sigma1: float
    mean2: float
    sigma2: float

    @invariant
    def _valid(self) -> None:
        if self.sigma1 < 0 or self.sigma2 < 0:
            raise ValueError(f"gaussian2 sigmas must be >= 0, got sigma1={self.sigma1:g} sigma2={self.sigma2:g}")
        if self.mean1 > self.mean2 and self.sigma1 == 0 and self.sigma2 == 0:
            raise ValueError(f"gaussian2 with mean1 > mean2 and both sigmas 0 is zero everywhere, "
                             f"got mean1={self.mean1:g} mean2={self.mean2:g}")


class Bell(_Shape):
    """Generalised bell: mu(x) = height / (1 + |(x - center)/width|^(2 slope))."""

    kind: Literal["bell"] = "bell"
    center: float
    width: float
    slope: float

    @invariant
    def _valid(self) -> None:
        if self.width < 0 or self.slope <= 0:
            raise ValueError(f"bell needs width >= 0 and slope > 0, got width={self.width:g} slope={self.slope:g}")


class Sigmoid(_Shape):
    """mu(x) = height / (1 + exp(-slope (x - inflection)))."""

    kind: Literal["sigmoid"] = "sigmoid"
    inflection: float
    slope: float


class ZShape(_Shape):
    """Spline-based Z shape (MATLAB zmf): 1 left of a, 0 right of b."""

    kind: Literal["zshape"] = "zshape"
    ORDERED: ClassVar[tuple[str, ...]] = ("a", "b")
    a: float
    b: float



class SShape(_Shape):
    """Spline-based S shape (MATLAB smf): 0 left of a, 1 right of b."""

    kind: Literal["sshape"] = "sshape"
    ORDERED: ClassVar[tuple[str, ...]] = ("a", "b")
    a: float
    b: float



class PiShape(_Shape):
    """MATLAB pimf: sshape(a, b) * zshape(c, d)."""

    kind: Literal["pishape"] = "pishape"
    ORDERED: ClassVar[tuple[str, ...]] = ("a", "b", "c", "d")
    a: float
    b: float
    c: float
    d: float



class Rectangle(_Shape):
    """mu(x) = height on [a, b], 0 elsewhere."""

    kind: Literal["rectangle"] = "rectangle"
    ORDERED: ClassVar[tuple[str, ...]] = ("a", "b")
    a: float
    b: float



class Constant(Node):
    """A crisp consequent value (a singleton for centre-of-sets)."""

    kind: Literal["constant"] = "constant"
    value: float

    def params(self) -> dict[str, float]:
        """The kernel parameters by name."""
        return {"value": self.value}


Shape = Annotated[
    Union[Triangle, Trapezoid, Gaussian, Gaussian2, Bell, Sigmoid, ZShape, SShape, PiShape, Rectangle, Constant],
    Field(discriminator="kind"),
]

MEMBERSHIP_SHAPES: dict[str, type] = {
    cls.model_fields["kind"].default: cls
    for cls in (Triangle, Trapezoid, Gaussian, Gaussian2, Bell, Sigmoid, ZShape, SShape, PiShape, Rectangle)
}
"""DSL name -> shape class, for the membership functions a user may call by name."""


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


Fou = Annotated[
    Union[SigmaFou, MeanFou, WidthFou, LowerScaledFou, ExplicitFou, IntervalFou], Field(discriminator="kind")
]


class Term(Node):
    """A linguistic term: a name, its nominal (T1) shape and its optional IT2 footprint."""

    name: str
    shape: Shape
    fou: Fou | None = None
