"""The gaussian family: gaussian, two-sided gaussian2 (MATLAB gaussmf, gauss2mf) and the generalised bell
(gbellmf)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from fuzzyrules.shapes.base import Params, Shape, as_x, check, everywhere, finish, gauss, silenced


@silenced
def gaussian(x: ArrayLike, mean: float, sigma: float, height: float = 1.0) -> np.ndarray:
    """Gaussian bell.

    Equation:
        mu(x) = height * exp(-(x - mean)^2 / (2 sigma^2))

        For ``sigma == 0``: height at ``x == mean``, 0 elsewhere.

    Args:
        x: Points to evaluate, any shape.
        mean: Centre.
        sigma: Standard deviation, >= 0.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    mean, sigma, height = check("gaussian", nonneg=("sigma",), mean=mean, sigma=sigma, height=height)
    x = as_x(x)
    return finish(x, gauss(x, mean, sigma), height)


@silenced
def gaussian2(
    x: ArrayLike, mean1: float, sigma1: float, mean2: float, sigma2: float, height: float = 1.0
) -> np.ndarray:
    """Two-sided gaussian (MATLAB ``gauss2mf``).

    Equation:
        mu(x) = height * L(x) * R(x), where
        L(x) = exp(-(x - mean1)^2 / (2 sigma1^2)) for x < mean1, else 1
        R(x) = exp(-(x - mean2)^2 / (2 sigma2^2)) for x > mean2, else 1

        For ``mean1 <= mean2`` this is the sigma1 gaussian left of mean1, `height` on
        [mean1, mean2] and the sigma2 gaussian right of mean2. For ``mean1 > mean2`` both factors act
        on [mean2, mean1], as in MATLAB: the maximum,
        ``exp(-(mean1 - mean2)^2 / (2 (sigma1^2 + sigma2^2)))`` times height, is below `height`,
        reached at ``(mean1 sigma2^2 + mean2 sigma1^2) / (sigma1^2 + sigma2^2)``. A zero sigma turns
        its side into a step (0 strictly beyond the mean).

    Args:
        x: Points to evaluate, any shape.
        mean1: Where the left flank ends.
        sigma1: Left flank's standard deviation, >= 0.
        mean2: Where the right flank starts.
        sigma2: Right flank's standard deviation, >= 0.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    mean1, sigma1, mean2, sigma2, height = _check_gaussian2(mean1, sigma1, mean2, sigma2, height)
    x = as_x(x)
    left = gauss(np.minimum(x, mean1), mean1, sigma1)
    right = gauss(np.maximum(x, mean2), mean2, sigma2)
    return finish(x, height * left * right, 1.0)  # fuzzylite's order: (height * L) * R


def _check_gaussian2(mean1: float, sigma1: float, mean2: float, sigma2: float, height: float) -> list:
    names = {"mean1": mean1, "sigma1": sigma1, "mean2": mean2, "sigma2": sigma2, "height": height}
    p = check("gaussian2", nonneg=("sigma1", "sigma2"), **names)
    if p[0] > p[2] and p[1] == 0.0 and p[3] == 0.0:
        raise ValueError("gaussian2: mean1 > mean2 with sigma1 == sigma2 == 0 is zero everywhere")
    return p


@silenced
def bell(x: ArrayLike, center: float, width: float, slope: float, height: float = 1.0) -> np.ndarray:
    """Generalised bell (MATLAB ``gbellmf``).

    Equation:
        mu(x) = height / (1 + |(x - center) / width|^(2 slope))

        For ``width == 0``: height at ``x == center``, 0 elsewhere.

    Args:
        x: Points to evaluate, any shape.
        center: Centre.
        width: Half-width at half height (mu(center +- width) = height / 2), >= 0.
        slope: Steepness of the flanks, > 0.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    center, width, slope, height = check(
        "bell", nonneg=("width",), center=center, width=width, slope=slope, height=height
    )
    if slope <= 0.0:
        raise ValueError(f"bell: parameter slope={slope} must be > 0")
    x = as_x(x)
    if width == 0.0:
        return finish(x, (x == center).astype(np.float64), height)
    mu = 1.0 / (1.0 + np.abs((x - center) / width) ** (2.0 * slope))
    return finish(x, mu, height)


def _gaussian2_peak(p: Params) -> float:
    """``(mean1 + mean2) / 2`` if ``mean1 <= mean2``, else the maximiser of the product,
    ``(mean1 sigma2^2 + mean2 sigma1^2) / (sigma1^2 + sigma2^2)``."""
    m1, s1, m2, s2 = p["mean1"], p["sigma1"], p["mean2"], p["sigma2"]
    if m1 <= m2:
        return (m1 + m2) / 2.0
    if s1 == 0.0:  # the left side is a step at m1: exactly m1, no rounding off the step
        return m1
    if s2 == 0.0:
        return m2
    # = (m1 s2^2 + m2 s1^2) / (s1^2 + s2^2), written so that tiny or huge sigmas cannot
    # underflow to 0 / 0.
    return m2 + (m1 - m2) * (s2 / math.hypot(s1, s2)) ** 2


def _gaussian2_support(p: Params) -> tuple[float, float]:
    """The whole line, with a zero-sigma side closed at its mean."""
    return (-math.inf if p["sigma1"] > 0 else p["mean1"], math.inf if p["sigma2"] > 0 else p["mean2"])


# ---------------------------------------------------------------- the user's parameters (the model's messages)


def _gaussian_parameter(name: str, v: float) -> str | None:
    """A negative sigma, on its own."""
    return f"gaussian sigma must be >= 0, got {v:g}" if name == "sigma" and v < 0 else None


def _gaussian2_problem(p: Params) -> str | None:
    """Sigmas >= 0, and not identically zero (mean1 > mean2 with both sigmas 0)."""
    if p["sigma1"] < 0 or p["sigma2"] < 0:
        return f"gaussian2 sigmas must be >= 0, got sigma1={p['sigma1']:g} sigma2={p['sigma2']:g}"
    if p["mean1"] > p["mean2"] and p["sigma1"] == 0 and p["sigma2"] == 0:
        return (f"gaussian2 with mean1 > mean2 and both sigmas 0 is zero everywhere, "
                f"got mean1={p['mean1']:g} mean2={p['mean2']:g}")
    return None


def _bell_problem(p: Params) -> str | None:
    """A width >= 0 and a slope > 0."""
    if p["width"] < 0 or p["slope"] <= 0:
        return f"bell needs width >= 0 and slope > 0, got width={p['width']:g} slope={p['slope']:g}"
    return None


SHAPES = {
    "gaussian": Shape(gaussian, peak=lambda p: p["mean"],
                      support=lambda p: everywhere(p) if p["sigma"] > 0 else (p["mean"], p["mean"]),
                      parameter=_gaussian_parameter),
    "gaussian2": Shape(gaussian2, peak=_gaussian2_peak, support=_gaussian2_support, problem=_gaussian2_problem),
    "bell": Shape(bell, peak=lambda p: p["center"],
                  support=lambda p: everywhere(p) if p["width"] > 0 else (p["center"], p["center"]),
                  problem=_bell_problem),
}
