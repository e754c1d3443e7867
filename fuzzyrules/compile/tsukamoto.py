"""Tsukamoto consequents: the x at which a monotonic output term reaches a rule's firing degree.

A Tsukamoto rule fires with degree w and its consequent term answers the crisp x with mu(x) = w; the output
is the w-weighted average of those x. `inverse` is that x, for every shape of
`fuzzyrules.model.terms.MONOTONIC_SHAPES` (and arc), with fuzzylite's formulas *as written*, outside
[0, height] included, so that imported engines reproduce fuzzylite's outputs:

    ramp:     x = start + (end - start) w / h                 (linear beyond [0, h] too)
    sigmoid:  x = inflection - log(h / w - 1) / slope         (w = 0: -inf, w = h: +inf for slope > 0,
                                                               nan outside [0, h]; slope = 0: +-inf or nan)
    sshape:   x = a + (b - a) sqrt(w / (2h))          w <= h/2 (w = 0: a, nan for w < 0)
              x = b - (b - a) sqrt((h - w) / (2h))    w > h/2  (w = h: b, nan for w > h)
    zshape:   x = b - (b - a) sqrt(w / (2h))          w <= h/2 (w = 0: b)
              x = a + (b - a) sqrt((h - w) / (2h))    w > h/2  (w = h: a)
    concave:  x = h (inflection - end) / w + 2 end - inflection   (w = h: end; w = 0: -inf rising,
                                                               +inf falling, nan for inflection = end)
    arc:      x = end -+ |r| sqrt(1 - (w / h)^2), r = end - start, minus when rising (w = 0: start,
                                                               w = h: end, nan for |w| > h)

nan in w gives nan. No numpy warning escapes: the divisions by zero and logarithms/roots of negatives are the
intended ``+-inf`` / nan above.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np
from numpy.typing import ArrayLike

from fuzzyrules.shapes import PARAMETERS

__all__ = ["INVERTIBLE", "inverse"]


def _ramp(w: np.ndarray, start: float, end: float, h: float) -> np.ndarray:
    return start + (end - start) * w / h


def _sigmoid(w: np.ndarray, slope: float, inflection: float, h: float) -> np.ndarray:
    return inflection + np.log(h / w - 1.0) / -slope


def _sshape(w: np.ndarray, a: float, b: float, h: float) -> np.ndarray:
    # np.where evaluates both branches: the nan of the unused one is masked
    return np.where(w <= h / 2.0, a + (b - a) * np.sqrt(w / (2.0 * h)), b - (b - a) * np.sqrt((h - w) / (2.0 * h)))


def _zshape(w: np.ndarray, a: float, b: float, h: float) -> np.ndarray:
    return np.where(w <= h / 2.0, b - (b - a) * np.sqrt(w / (2.0 * h)), a + (b - a) * np.sqrt((h - w) / (2.0 * h)))


def _concave(w: np.ndarray, inflection: float, end: float, h: float) -> np.ndarray:
    # one formula for both directions: solve h (e - i) / (2e - i - x) = w, or its mirror, for x
    return h * (inflection - end) / w + 2.0 * end - inflection


def _arc(w: np.ndarray, start: float, end: float, h: float) -> np.ndarray:
    # fuzzylite's end -+ sqrt(r^2 - (w r / h)^2), as |r| sqrt((1 - q)(1 + q)), q = w / h: w = h gives
    # exactly `end` instead of the square root of a rounded negative
    q = w / h
    sign = -1.0 if start < end else 1.0  # the rising arc is left of its centre `end`
    return end + sign * abs(end - start) * np.sqrt((1.0 - q) * (1.0 + q))


#: Inverse formulas by kind; each takes (w, *kernel parameters without height, height).
INVERTIBLE: dict[str, Callable[..., np.ndarray]] = {
    "ramp": _ramp,
    "sigmoid": _sigmoid,
    "sshape": _sshape,
    "zshape": _zshape,
    "concave": _concave,
    "arc": _arc,
}


def inverse(kind: str, params: Mapping[str, float], w: ArrayLike) -> np.ndarray:
    """The x at which the monotonic term `kind` reaches membership `w` (fuzzylite's ``tsukamoto``).

    Args:
        kind: One of `INVERTIBLE` (the model's ``MONOTONIC_SHAPES``, plus arc).
        params: The kernel's parameters by name (``height`` optional, default 1; must be > 0).
        w: Firing degrees, any shape.

    Returns:
        x, an array of `w`'s shape (see the module docstring for w = 0, w = height and outside).

    Raises:
        ValueError: `kind` is not invertible, or its parameters are unknown, missing or not finite.
    """
    if kind not in INVERTIBLE:
        raise ValueError(f"{kind} is not monotonic: Tsukamoto needs one of {', '.join(INVERTIBLE)}")
    names = [n for n in PARAMETERS[kind] if n != "height"]
    unknown = set(params) - set(names) - {"height"}
    missing = [n for n in names if n not in params]
    if unknown or missing:
        raise ValueError(f"{kind}: expects parameters {', '.join(names)} (and height), got {', '.join(params)}")
    values = [float(params[n]) for n in names]
    height = float(params.get("height", 1.0))
    if not all(np.isfinite(v) for v in values) or not (np.isfinite(height) and height > 0.0):
        raise ValueError(f"{kind}: parameters must be finite and height > 0, got {dict(params)}")
    w = np.asarray(w, dtype=np.float64)
    with np.errstate(all="ignore"):  # the +-inf and nan of the formulas are the answers
        x = INVERTIBLE[kind](w, *values, height)
    return np.where(np.isnan(w), np.nan, x) + 0.0
