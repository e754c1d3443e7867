"""The formulas of interval type-2 footprints of uncertainty (FOU): how each kind scales its parameters.

`fou_scale` k interpolates every footprint between no uncertainty (k = 0: lower = upper = nominal, exactly)
and the footprint as written (k = 1); k > 1 widens it further. Each FOU kind scales its own parameters:

- `sigma [s1, s2]`:    lower sigma = s - k (s - s1), upper sigma = s + k (s2 - s)
- `mean [m1, m2]`:     m1' = m - k (m - m1), m2' = m + k (m2 - m); UMF flat between, LMF the lower gaussian
- `width x[f1, f2]`:   distances from the core scale by 1 - k (1 - f1) (lower) and 1 + k (f2 - 1) (upper)
- `lower scale s lag g`: UMF = nominal (height h), LMF = h s' max(0, (UMF/h - g') / (1 - g')),
  s' = 1 - k (1 - s), g' = k g: the lag is a fraction of the peak height
- explicit lower/upper: pointwise, LMF' = N - k (N - LMF), UMF' = N + k (UMF - N), clipped to [0, 1]
- interval consequent [lo, hi] around c: [c - k (c - lo), c + k (hi - c)]

Everything here works on numbers, parameter dicts and membership callables; the model's terms are turned
into pairs by `fuzzyrules.model.footprint`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from fuzzyrules.shapes.registry import KERNELS

Membership = Callable[[np.ndarray], np.ndarray]

#: Footprints that rebuild the nominal shape with other parameters, and the shapes they apply to.
FOU_SHAPES = {"sigma": ("gaussian",), "mean": ("gaussian",), "width": ("triangle", "trapezoid")}


@dataclass(frozen=True)
class MembershipPair:
    """An IT2 term's lower and upper membership functions, and the shapes they were derived from."""

    lower: Membership
    upper: Membership
    shapes: tuple  # every shape involved (for breakpoints of the coverage analysis)
    lag_levels: tuple[tuple[object, float, float], ...] = ()  # (shape, level, peak): LMF is 0 where shape <= level
    lower_shape: object = None  # the shape whose nominal MF `lower` is, if it is one (vectorised evaluation)
    upper_shape: object = None


def membership(kind: str, params: Mapping[str, object]) -> Membership:
    """The T1 membership function of a shape: x (any shape) -> mu (same shape)."""
    kernel = KERNELS[kind]
    return lambda x: kernel(np.asarray(x, dtype=float), **params)


def scaled_bounds(nominal: float, lo: float, hi: float, k: float) -> tuple[float, float]:
    """``(nominal - k (nominal - lo), nominal + k (hi - nominal))``: a sigma or mean interval at scale k."""
    return nominal - k * (nominal - lo), nominal + k * (hi - nominal)


def width_factors(lo: float, hi: float, k: float) -> tuple[float, float]:
    """The lower and upper width factors ``1 - k (1 - lo)``, ``1 + k (hi - 1)``."""
    return 1.0 - k * (1.0 - lo), 1.0 + k * (hi - 1.0)


def scaled_width(kind: str, p: Mapping[str, float], factor: float) -> dict[str, float]:
    """A triangle's / trapezoid's new outer vertices: the slopes' horizontal extents times `factor`."""
    if kind == "triangle":
        return {"a": p["b"] - factor * (p["b"] - p["a"]), "c": p["b"] + factor * (p["c"] - p["b"])}
    return {"a": p["b"] - factor * (p["b"] - p["a"]), "d": p["c"] + factor * (p["d"] - p["c"])}


def minimum(f: Membership, g: Membership) -> Membership:
    """Pointwise min(f, g): the mean FOU's lower MF."""
    return lambda x: np.minimum(f(x), g(x))


def lagged_lower(upper: Membership, height: float, top: float, scale: float, lag: tuple[float, float],
                 k: float) -> tuple[Membership, float, float]:
    """MATLAB's lower MF ``h s' clip((UMF/h - g') / (1 - g'), 0, 1)`` at scale k, and its lags g' (left, right).

    `top` is the UMF's peak: the left lag holds below it, the right one above.
    """
    scale = 1.0 - k * (1.0 - scale)
    lag_left, lag_right = (k * g for g in lag)

    def lower(x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        g = np.where(x < top, lag_left, lag_right)
        u = upper(x) / height
        # lag -> 1 leaves only the peak: the limit of (u - g) / (1 - g) is 0 below it, 1 at it
        with np.errstate(divide="ignore", invalid="ignore"):
            rising = np.where(g < 1.0, (u - g) / np.where(g < 1.0, 1.0 - g, 1.0), (u >= 1.0) * 1.0)
        return scale * np.clip(rising, 0.0, 1.0) * height

    return lower, lag_left, lag_right


def interpolated(nominal: Membership, lower: Membership, upper: Membership, k: float) -> tuple[Membership, Membership]:
    """An explicit pair at scale k: ``N - k (N - LMF)`` and ``N + k (UMF - N)``, clipped to [0, 1]."""
    return (lambda x: np.clip(nominal(x) - k * (nominal(x) - lower(x)), 0.0, 1.0),
            lambda x: np.clip(nominal(x) + k * (upper(x) - nominal(x)), 0.0, 1.0))


def scale_problem(kind: str, k: float, nominal_sigma: float = math.nan, lo: float = math.nan,
                  scale: float = 1.0, lag: tuple[float, float] = (0.0, 0.0)) -> str | None:
    """Why a footprint of `kind` breaks at k > 1 (a lower MF that would vanish or invert), or None.

    Scaling widens a footprint linearly, so each kind has a largest scale: the message states it.
    """
    if kind == "sigma" and nominal_sigma > lo:
        limit = nominal_sigma / (nominal_sigma - lo)
        if k > limit:
            return f"its lower sigma would be {nominal_sigma - k * (nominal_sigma - lo):g} < 0 (largest fou_scale {limit:g})"
    if kind == "width" and lo < 1.0:
        limit = 1.0 / (1.0 - lo)
        if k > limit:
            return f"its lower width factor would be {1.0 - k * (1.0 - lo):g} < 0 (largest fou_scale {limit:g})"
    if kind == "lower":
        if scale < 1.0 and k >= 1.0 / (1.0 - scale):
            return f"its lower scale would be {1.0 - k * (1.0 - scale):g} <= 0 (fou_scale must stay below " \
                   f"{1.0 / (1.0 - scale):g})"
        if max(lag) > 0 and k * max(lag) > 1.0:
            return f"its lag would be {k * max(lag):g} > 1 (largest fou_scale {1.0 / max(lag):g})"
    return None


def level_crossings(kind: str, p: Mapping[str, float], level: float, lo: float, hi: float) -> list[float]:
    """Points of [lo, hi] where the T1 shape equals `level` (0 < level < height): analytic where possible."""
    if level <= 0:
        return []
    r = level / p["height"]
    if kind == "triangle":
        return [p["a"] + r * (p["b"] - p["a"]), p["c"] - r * (p["c"] - p["b"])]
    if kind == "trapezoid":
        return [p["a"] + r * (p["b"] - p["a"]), p["d"] - r * (p["d"] - p["c"])]
    if kind == "gaussian" and r < 1:
        dx = p["sigma"] * math.sqrt(-2.0 * math.log(r))
        return [p["mean"] - dx, p["mean"] + dx]
    # bracket sign changes of mu - level on a fine grid, then bisect each to machine precision
    f = membership(kind, p)
    xs = np.linspace(lo, hi, 4097)
    g = f(xs) - level
    out = []
    for i in np.nonzero(np.sign(g[:-1]) != np.sign(g[1:]))[0]:
        a, b = xs[i], xs[i + 1]
        for _ in range(80):
            m = 0.5 * (a + b)
            if np.sign(f(np.array(m)) - level) == np.sign(g[i]):
                a = m
            else:
                b = m
        out.append(0.5 * (a + b))
    return out
