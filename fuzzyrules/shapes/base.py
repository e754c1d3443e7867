"""What every membership kernel shares: parameter checks, the numpy building blocks, and `Shape`, the
record of one shape's mathematics (kernel, peak, support) that the registry collects.

The kernels' conventions (special inputs, degenerate parameters) are in the package docstring.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

Params = Mapping[str, float]


@dataclass(frozen=True)
class Shape:
    """One membership shape's mathematics.

    kernel(x, **params) -> mu (vectorised, validates its parameters: ValueError); peak(p) and support(p)
    the exact, sampling-free maximiser and closed hull of {mu > 0}, given the bound parameters `p` (height
    included). The user's parameters, as the model checks them (`registry.problem`): `order` names the
    parameters that must be non-decreasing (checked first), then every number must be finite, then
    problem(p), if given, says what else is wrong (a message, or None); parameter(name, value), if given,
    checks one parameter on its own (reported beside the other parameters' mistakes, before the rest).
    """

    kernel: Callable[..., np.ndarray]
    peak: Callable[[Params], float]
    support: Callable[[Params], tuple[float, float]]
    problem: Callable[[Params], str | None] | None = None
    order: tuple[str, ...] = ()
    parameter: Callable[[str, float], str | None] | None = None


def no_peak(_p: Params) -> float:
    """No distinguished point (flat, or 0 everywhere)."""
    return math.nan


def everywhere(_p: Params) -> tuple[float, float]:
    """Positive on the whole line."""
    return (-math.inf, math.inf)



#: The hull of an empty set, returned by `support` for a shape that is 0 everywhere (``height == 0``,
#: ``constant`` with ``value <= 0``). ``lo > hi``, so ``lo <= x <= hi`` never holds, and the
#: ``min``/``max`` of several supports ignores it.
EMPTY_SUPPORT: tuple[float, float] = (math.inf, -math.inf)


# --------------------------------------------------------------------------------------------------
# Parameter checks and shared building blocks
# --------------------------------------------------------------------------------------------------


def check(kind: str, order: tuple[str, ...] = (), nonneg: tuple[str, ...] = (), **params: float) -> list:
    """Validate one kernel's parameters; return them as floats, in keyword order.

    `order` names parameters that must be non-decreasing; `nonneg` names parameters that must be >= 0
    (``height`` is always among them when present).
    """
    values = {}
    for name, value in params.items():
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f"{kind}: parameter {name}={v} must be finite")
        values[name] = v
    for name in (*nonneg, "height"):
        if name in values and values[name] < 0:
            raise ValueError(f"{kind}: parameter {name}={values[name]} must be >= 0")
    chain = [values[n] for n in order]
    if any(lo > hi for lo, hi in zip(chain, chain[1:])):
        shown = ", ".join(f"{n}={values[n]}" for n in order)
        raise ValueError(f"{kind}: needs {' <= '.join(order)}, got {shown}")
    return list(values.values())


def silenced(fn: Callable[..., np.ndarray]) -> Callable[..., np.ndarray]:
    """Run a kernel with overflow/underflow silenced (whatever the caller's ``np.seterr``).

    In these formulas both round to the correct limits: ``exp(-z)`` or ``|z|^p`` overflowing to inf
    makes ``1 / (1 + inf)`` exactly 0, a tiny value underflowing to 0 is 0. Division-by-zero and
    invalid operations are not silenced: the formulas avoid them by construction.
    """

    @functools.wraps(fn)
    def run(*args: object, **kwargs: object) -> np.ndarray:
        with np.errstate(over="ignore", under="ignore"):
            return fn(*args, **kwargs)

    return run


def as_x(x: ArrayLike) -> np.ndarray:
    return np.asarray(x, dtype=np.float64)


def finish(x: np.ndarray, mu: np.ndarray, height: float) -> np.ndarray:
    """Scale by `height`, put nan back where `x` is nan, and return an array of `x`'s shape.

    ``+ 0.0`` turns any ``-0.0`` into ``0.0``.
    """
    return np.where(np.isnan(x), np.nan, mu * height + 0.0)


def rise(x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """The linear ramp 0 -> 1 over [lo, hi]; for ``lo == hi`` the closed step ``x >= lo``.

    ``clip((x - lo) / (hi - lo), 0, 1)``
    """
    if lo == hi:
        return (x >= lo).astype(np.float64)
    return np.clip((x - lo) / (hi - lo), 0.0, 1.0)


def fall(x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """The linear ramp 1 -> 0 over [lo, hi]; for ``lo == hi`` the closed step ``x <= hi``.

    ``clip((hi - x) / (hi - lo), 0, 1)``
    """
    if lo == hi:
        return (x <= hi).astype(np.float64)
    return np.clip((hi - x) / (hi - lo), 0.0, 1.0)


def gauss(x: np.ndarray, mean: float, sigma: float) -> np.ndarray:
    """Unit-height gaussian ``exp(-(x - mean)^2 / (2 sigma^2))``; ``sigma == 0`` is 1 at `mean`, 0 elsewhere.

    Written as fuzzylite writes it (pyfuzzylite 8, `Gaussian`), operation for operation: a sampled
    maximum or a drastic product compares memberships exactly, so both must round alike.
    """
    q = 2.0 * sigma * sigma  # == 2.0 * sigma**2 (both correctly rounded), without Python's OverflowError
    if q == 0.0:  # sigma == 0, or so small that q underflows: the spike it tends to
        return (x == mean).astype(np.float64)
    if math.isinf(q):  # a sigma beyond 1e154: (x - mean)^2 / q would be inf / inf
        z = (x - mean) / sigma
        return np.exp(-0.5 * (z * z))
    return np.exp(-np.square(x - mean) / q)


def spline(u: np.ndarray) -> np.ndarray:
    """The quadratic S-spline on u in [0, 1] (MATLAB smf in normalised form).

    ``2 u^2`` for ``u <= 1/2``, ``1 - 2 (1 - u)^2`` above; S(0) = 0, S(1/2) = 1/2, S(1) = 1, so a 0/1
    step passes through unchanged.
    """
    return np.where(u <= 0.5, 2.0 * u * u, 1.0 - 2.0 * (1.0 - u) ** 2)


def s_spline(x: np.ndarray, a: float, b: float) -> np.ndarray:
    """0 -> 1 over [a, b] as fuzzylite's `SShape` computes it (a < b): ``2 ((x - a) / (b - a))^2`` up to
    the middle, ``1 - 2 ((x - b) / (b - a))^2`` above (the same spline as `spline`, rounded as fuzzylite)."""
    w = b - a
    return np.where(x <= a, 0.0, np.where(x <= 0.5 * (a + b), 2.0 * np.square((x - a) / w),
                                          np.where(x < b, 1.0 - 2.0 * np.square((x - b) / w), 1.0)))


def z_spline(x: np.ndarray, a: float, b: float) -> np.ndarray:
    """1 -> 0 over [a, b] as fuzzylite's `ZShape` computes it (a < b)."""
    w = b - a
    return np.where(x <= a, 1.0, np.where(x < 0.5 * (a + b), 1.0 - 2.0 * np.square((x - a) / w),
                                          np.where(x < b, 2.0 * np.square((x - b) / w), 0.0)))


def logistic(x: np.ndarray, slope: float, inflection: float) -> np.ndarray:
    """Unit-height logistic ``1 / (1 + exp(-slope (x - inflection)))``; ``slope == 0`` is 1/2."""
    if slope == 0.0:  # also avoids 0 * inf at x = +-inf
        return np.full_like(x, 0.5)
    return 1.0 / (1.0 + np.exp(-slope * (x - inflection)))


TINY_RADIUS = 1e-150
"""Below this radius r^2 loses precision (underflow), above its inverse it overflows: `arc` and
`semi_ellipse` then scale by r first."""


def quarter_circle(u: np.ndarray) -> np.ndarray:
    """``sqrt(1 - u^2)`` for u in [-1, 1] (clipped), as ``sqrt((1 - u)(1 + u))``: no cancellation near 1."""
    u = np.clip(u, -1.0, 1.0)
    return np.sqrt((1.0 - u) * (1.0 + u))
