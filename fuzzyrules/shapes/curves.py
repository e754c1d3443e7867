"""The sigmoid family: sigmoid, the spline-based zshape / sshape / pishape (MATLAB sigmf, zmf, smf, pimf)
and the difference / product of two sigmoids (dsigmf, psigmf; fuzzylite SigmoidDifference / Product)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from fuzzyrules.shapes.base import (EMPTY_SUPPORT, Params, Shape, as_x, check, everywhere, finish, logistic,
                                    s_spline, silenced, z_spline)


@silenced
def sigmoid(x: ArrayLike, slope: float, inflection: float, height: float = 1.0) -> np.ndarray:
    """Logistic sigmoid.

    Equation:
        mu(x) = height / (1 + exp(-slope (x - inflection)))

        Overflow-safe: a huge ``|slope (x - inflection)|`` gives exactly 0 or height.
        For ``slope == 0``: height / 2 everywhere.

    Args:
        x: Points to evaluate, any shape.
        slope: Steepness; > 0 rises to the right, < 0 falls.
        inflection: Where mu = height / 2.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    slope, inflection, height = check("sigmoid", slope=slope, inflection=inflection, height=height)
    x = as_x(x)
    if slope == 0.0:  # also avoids 0 * inf at x = +-inf
        return finish(x, np.full_like(x, 0.5), height)
    # exp overflows to inf exactly where mu underflows to 0 (see `silenced`); height / (...) as fuzzylite
    return finish(x, height / (1.0 + np.exp(-slope * (x - inflection))), 1.0)


@silenced
def zshape(x: ArrayLike, a: float, b: float, height: float = 1.0) -> np.ndarray:
    """Z-shaped spline (MATLAB ``zmf``): `height` up to `a`, 0 from `b` on.

    Equation:
        with u = (b - x) / (b - a) clipped to [0, 1]:
        mu(x) = height * 2 u^2            for u <= 1/2   (x >= (a + b) / 2)
        mu(x) = height * (1 - 2 (1 - u)^2) for u >  1/2

        For ``a == b``: the step ``height`` for ``x <= a``, 0 for ``x > a``.

    Args:
        x: Points to evaluate, any shape.
        a: End of the top, ``a <= b``.
        b: Start of the zero part.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    a, b, height = check("zshape", ("a", "b"), a=a, b=b, height=height)
    x = as_x(x)
    return finish(x, (x <= a).astype(np.float64) if a == b else z_spline(x, a, b), height)


@silenced
def sshape(x: ArrayLike, a: float, b: float, height: float = 1.0) -> np.ndarray:
    """S-shaped spline (MATLAB ``smf``): 0 up to `a`, `height` from `b` on.

    Equation:
        with t = (x - a) / (b - a) clipped to [0, 1]:
        mu(x) = height * 2 t^2            for t <= 1/2   (x <= (a + b) / 2)
        mu(x) = height * (1 - 2 (1 - t)^2) for t >  1/2

        For ``a == b``: the step ``height`` for ``x >= a``, 0 for ``x < a``.

    Args:
        x: Points to evaluate, any shape.
        a: End of the zero part, ``a <= b``.
        b: Start of the top.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    a, b, height = check("sshape", ("a", "b"), a=a, b=b, height=height)
    x = as_x(x)
    return finish(x, (x >= a).astype(np.float64) if a == b else s_spline(x, a, b), height)


@silenced
def pishape(x: ArrayLike, a: float, b: float, c: float, d: float, height: float = 1.0) -> np.ndarray:
    """Pi-shaped spline (MATLAB ``pimf``): an S-spline up over [a, b], a Z-spline down over [c, d].

    Equation:
        mu(x) = height * smf(x; a, b) * zmf(x; c, d)

        (see `sshape` and `zshape`); `height` on [b, c].

    Args:
        x: Points to evaluate, any shape.
        a: Left foot.
        b: Core start.
        c: Core end.
        d: Right foot, ``a <= b <= c <= d``.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    a, b, c, d, height = check("pishape", ("a", "b", "c", "d"), a=a, b=b, c=c, d=d, height=height)
    x = as_x(x)
    rise = (x >= a).astype(np.float64) if a == b else s_spline(x, a, b)
    fall = (x <= d).astype(np.float64) if c == d else z_spline(x, c, d)
    return finish(x, height * rise * fall, 1.0)  # fuzzylite's order: (height * S) * Z


@silenced
def sigmoid_difference(
    x: ArrayLike, left: float, rising: float, falling: float, right: float, height: float = 1.0
) -> np.ndarray:
    """Difference of two sigmoids (fuzzylite ``SigmoidDifference``, MATLAB ``dsigmf`` up to the abs).

    Equation:
        mu(x) = height * |s(x; rising, left) - s(x; falling, right)|,
        s(x; k, c) = 1 / (1 + exp(-k (x - c)))

        A zero slope makes its sigmoid 1/2. Identical sigmoids give 0 everywhere.

    Args:
        x: Points to evaluate, any shape.
        left: Inflection of the first sigmoid.
        rising: Slope of the first sigmoid.
        falling: Slope of the second sigmoid.
        right: Inflection of the second sigmoid.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    left, rising, falling, right, height = check(
        "sigmoid_difference", left=left, rising=rising, falling=falling, right=right, height=height
    )
    x = as_x(x)
    mu = np.abs(logistic(x, rising, left) - logistic(x, falling, right))
    return finish(x, mu, height)


@silenced
def sigmoid_product(
    x: ArrayLike, left: float, rising: float, falling: float, right: float, height: float = 1.0
) -> np.ndarray:
    """Product of two sigmoids (fuzzylite ``SigmoidProduct``, MATLAB ``psigmf``).

    Equation:
        mu(x) = height * s(x; rising, left) * s(x; falling, right),
        s(x; k, c) = 1 / (1 + exp(-k (x - c)))

        A bump for ``rising > 0 > falling``; a zero slope makes its sigmoid 1/2.

    Args:
        x: Points to evaluate, any shape.
        left: Inflection of the first sigmoid.
        rising: Slope of the first sigmoid.
        falling: Slope of the second sigmoid.
        right: Inflection of the second sigmoid.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    left, rising, falling, right, height = check(
        "sigmoid_product", left=left, rising=rising, falling=falling, right=right, height=height
    )
    x = as_x(x)
    return finish(x, logistic(x, rising, left) * logistic(x, falling, right), height)


def _sigmoid_product_peak(left: float, rising: float, falling: float, right: float) -> float:
    """Root of g(x) = rising (1 - s1(x)) + falling (1 - s2(x)), the derivative of log(s1 s2).

    Each term is non-increasing in x, so g is: g(-inf) = max(rising, 0) + max(falling, 0) and
    g(+inf) = min(rising, 0) + min(falling, 0) tell whether there is a root.
    """
    if rising == 0.0 and falling == 0.0:
        return math.nan
    if min(rising, falling) >= 0.0:
        return math.inf  # g > 0: increasing
    if max(rising, falling) <= 0.0:
        return -math.inf

    def g(x: float) -> float:
        with np.errstate(over="ignore", under="ignore"):
            s1, s2 = logistic(np.array(x), rising, left), logistic(np.array(x), falling, right)
            return float(rising * (1.0 - s1) + falling * (1.0 - s2))

    # beyond 40 / |slope| each sigmoid is flat to double precision; capped so that the bracket stays finite
    width = min(40.0 / min(abs(rising), abs(falling)), 1e300)
    lo, hi = max(min(left, right) - width, -1e300), min(max(left, right) + width, 1e300)
    for _ in range(64):  # slopes near the underflow limit may need a wider bracket
        if g(lo) > 0.0 or lo == -1e300:
            break
        lo = max(lo - width, -1e300)
    for _ in range(64):
        if g(hi) < 0.0 or hi == 1e300:
            break
        hi = min(hi + width, 1e300)
    if g(lo) <= 0.0:  # no rise left of the bracket that floats can see
        return -math.inf
    if g(hi) >= 0.0:
        return math.inf
    return _bisect(g, lo, hi)


def _bisect(g: Callable[[float], float], lo: float, hi: float) -> float:
    """The sign change of a non-increasing `g` between `lo` (g > 0) and `hi` (g < 0), to rounding."""
    for _ in range(2100):  # ample for any float interval: each step halves it or stops
        mid = lo + (hi - lo) / 2.0
        if mid in (lo, hi):
            break
        v = g(mid)
        if v == 0.0:
            return mid
        lo, hi = (mid, hi) if v > 0.0 else (lo, mid)
    return lo + (hi - lo) / 2.0


def _sigmoid_difference_peak(left: float, rising: float, falling: float, right: float) -> float:
    if (rising == falling == 0.0) or (rising == falling and left == right):
        return math.nan  # identical sigmoids: 0 everywhere

    def f(x: np.ndarray) -> np.ndarray:
        return sigmoid_difference(x, left, rising, falling, right)

    # each sigmoid changes only within 40 / |slope| of its inflection (exp(-40) is below rounding)
    grid = np.unique(np.concatenate([c + np.linspace(-40.0, 40.0, 2001) / abs(k)
                                     for c, k in ((left, rising), (right, falling)) if k != 0.0]))
    values = f(grid)
    i = int(np.argmax(values))
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    for _ in range(200):  # golden-section search on the bracketing cells
        c, d = b - ratio * (b - a), a + ratio * (b - a)
        if not a < c < d < b:
            break
        if f(np.array(c)) >= f(np.array(d)):
            b = d
        else:
            a = c
    best = a + (b - a) / 2.0
    top = float(f(np.array(best)))
    if float(values[i]) > top:  # refinement never loses the grid's best point
        best, top = float(grid[i]), float(values[i])
    at_left, at_right = float(f(np.array(-math.inf))), float(f(np.array(math.inf)))
    if max(at_left, at_right) >= top:
        return math.inf if at_right >= at_left else -math.inf
    return best


def _sigmoid_peak(p: Params) -> float:
    """``+inf`` for a rising sigmoid, ``-inf`` for a falling one, nan when flat (``slope == 0``)."""
    return math.inf if p["slope"] > 0 else -math.inf if p["slope"] < 0 else math.nan


def _pair(p: Params) -> tuple[float, float, float, float]:
    return p["left"], p["rising"], p["falling"], p["right"]


def _sigmoid_difference_support(p: Params) -> tuple[float, float]:
    return EMPTY_SUPPORT if math.isnan(_sigmoid_difference_peak(*_pair(p))) else everywhere(p)


SHAPES = {
    "sigmoid": Shape(sigmoid, peak=_sigmoid_peak, support=everywhere),
    "zshape": Shape(zshape, peak=lambda p: -math.inf, support=lambda p: (-math.inf, p["b"]), order=("a", "b")),
    "sshape": Shape(sshape, peak=lambda p: math.inf, support=lambda p: (p["a"], math.inf), order=("a", "b")),
    "pishape": Shape(pishape, peak=lambda p: (p["b"] + p["c"]) / 2.0, support=lambda p: (p["a"], p["d"]),
                     order=("a", "b", "c", "d")),
    "sigmoid_difference": Shape(sigmoid_difference, peak=lambda p: _sigmoid_difference_peak(*_pair(p)),
                                support=_sigmoid_difference_support),
    "sigmoid_product": Shape(sigmoid_product, peak=lambda p: _sigmoid_product_peak(*_pair(p)),
                             support=everywhere),
}
