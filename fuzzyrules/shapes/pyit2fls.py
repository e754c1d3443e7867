"""PyIT2FLS's shapes that the other tools lack: the elliptic membership function, a superellipse over
[center - width, center + width]."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from fuzzyrules.shapes.base import Params, Shape, as_x, check, finish, silenced


@silenced
def elliptic(x: ArrayLike, center: float, width: float, exponent: float, height: float = 1.0) -> np.ndarray:
    """Elliptic (PyIT2FLS ``elliptic_mf``): the upper half of a superellipse of exponent `exponent`.

    Equation:
        mu(x) = height * (1 - |(x - center) / width|^exponent)^(1 / exponent)   for |x - center| <= width
        mu(x) = 0 elsewhere

        exponent 2 is the semi-ellipse, 1 the triangle (center - width, center, center + width). A zero
        width is a spike: `height` at `center` only.

    Args:
        x: Points to evaluate, any shape.
        center: The peak, finite.
        width: The half-width of the support, >= 0.
        exponent: > 0.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    center, width, exponent, height = check("elliptic", (), ("width",), center=center, width=width,
                                            exponent=exponent, height=height)
    if exponent <= 0.0:
        raise ValueError(f"elliptic: parameter exponent={exponent} must be > 0")
    x = as_x(x)
    if width == 0.0:
        return finish(x, (x == center).astype(np.float64), height)
    u = np.abs(x - center) / width
    inside = u <= 1.0
    # 1 - u^e >= 0 inside; outside the value is replaced, so clip keeps the power real there
    mu = np.clip(1.0 - np.where(inside, u, 1.0) ** exponent, 0.0, 1.0) ** (1.0 / exponent)
    return finish(x, np.where(inside, mu, 0.0), height)


def _problem(p: Params) -> str | None:
    """The user's parameters: a width >= 0 and an exponent > 0."""
    if p["width"] < 0 or p["exponent"] <= 0:
        return f"elliptic needs width >= 0 and exponent > 0, got width={p['width']:g} exponent={p['exponent']:g}"
    return None


SHAPES = {
    "elliptic": Shape(elliptic, peak=lambda p: p["center"],
                      support=lambda p: (p["center"] - p["width"], p["center"] + p["width"]), problem=_problem),
}
