"""Piecewise-linear and flat shapes: triangle, trapezoid, rectangle (MATLAB trimf, trapmf) and the crisp
`constant` (a singleton consequent)."""

from __future__ import annotations


import numpy as np
from numpy.typing import ArrayLike

from fuzzyrules.shapes.base import (EMPTY_SUPPORT, Shape, as_x, check, everywhere, fall, finish, no_peak, rise,
                                    silenced)


@silenced
def triangle(x: ArrayLike, a: float, b: float, c: float, height: float = 1.0) -> np.ndarray:
    """Triangle with feet `a`, `c` and apex `b`.

    Equation:
        mu(x) = height * max(0, min((x - a) / (b - a), (c - x) / (c - b)))

        with ``a == b`` read as the closed step ``x >= a`` (left shoulder: mu(a) = height) and
        ``b == c`` as ``x <= c`` (right shoulder); ``a == b == c`` is a spike, height at b only.

    Args:
        x: Points to evaluate, any shape.
        a: Left foot.
        b: Apex, ``a <= b <= c``.
        c: Right foot.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`, in [0, height].
    """
    a, b, c, height = check("triangle", ("a", "b", "c"), a=a, b=b, c=c, height=height)
    x = as_x(x)
    return finish(x, np.minimum(rise(x, a, b), fall(x, b, c)), height)


@silenced
def trapezoid(x: ArrayLike, a: float, b: float, c: float, d: float, height: float = 1.0) -> np.ndarray:
    """Trapezoid with feet `a`, `d` and core [`b`, `c`].

    Equation:
        mu(x) = height * clip(min((x - a) / (b - a), (d - x) / (d - c)), 0, 1)

        with ``a == b`` read as the closed step ``x >= a`` and ``c == d`` as ``x <= d`` (shoulders).

    Args:
        x: Points to evaluate, any shape.
        a: Left foot.
        b: Core start.
        c: Core end.
        d: Right foot, ``a <= b <= c <= d``.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`; equal to `height` on [b, c].
    """
    a, b, c, d, height = check("trapezoid", ("a", "b", "c", "d"), a=a, b=b, c=c, d=d, height=height)
    x = as_x(x)
    return finish(x, np.minimum(rise(x, a, b), fall(x, c, d)), height)


@silenced
def rectangle(x: ArrayLike, a: float, b: float, height: float = 1.0) -> np.ndarray:
    """Rectangle (crisp interval).

    Equation:
        mu(x) = height if a <= x <= b else 0

    Args:
        x: Points to evaluate, any shape.
        a: Start, ``a <= b`` (``a == b`` is a spike).
        b: End.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    a, b, height = check("rectangle", ("a", "b"), a=a, b=b, height=height)
    x = as_x(x)
    return finish(x, ((x >= a) & (x <= b)).astype(np.float64), height)


@silenced
def constant(x: ArrayLike, value: float) -> np.ndarray:
    """Constant output term: `value` broadcast to `x`'s shape (not clipped; nan where `x` is nan).

    Equation:
        mu(x) = value

    Args:
        x: Points to evaluate, any shape.
        value: Any finite number.

    Returns:
        An array of `x`'s shape filled with `value`.
    """
    (value,) = check("constant", value=value)
    x = as_x(x)
    return finish(x, np.ones_like(x), value)


SHAPES = {
    "triangle": Shape(triangle, peak=lambda p: p["b"], support=lambda p: (p["a"], p["c"]), order=("a", "b", "c")),
    "trapezoid": Shape(trapezoid, peak=lambda p: (p["b"] + p["c"]) / 2.0, support=lambda p: (p["a"], p["d"]),
                       order=("a", "b", "c", "d")),
    "rectangle": Shape(rectangle, peak=lambda p: (p["a"] + p["b"]) / 2.0, support=lambda p: (p["a"], p["b"]),
                       order=("a", "b")),
    "constant": Shape(constant, peak=no_peak,
                      support=lambda p: everywhere(p) if p["value"] > 0.0 else EMPTY_SUPPORT),
}
