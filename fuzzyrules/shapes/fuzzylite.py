"""fuzzylite's own shapes (the formulas of pyfuzzylite 8's terms; edge rules as in the package docstring):
ramp, spike, cosine, concave, binary, arc, semi_ellipse and discrete."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from fuzzyrules.shapes.base import (EMPTY_SUPPORT, TINY_RADIUS, Params, Shape, as_x, check, everywhere, fall,
                                    finish, quarter_circle, rise, silenced)


@silenced
def ramp(x: ArrayLike, start: float, end: float, height: float = 1.0) -> np.ndarray:
    """Ramp (fuzzylite ``Ramp``): 0 at `start`, linear to `height` at `end`, flat beyond both.

    Equation:
        mu(x) = height * clip((x - start) / (end - start), 0, 1)

        Rising for ``start < end``, falling for ``start > end``. ``start == end`` has no direction:
        0 everywhere (fuzzylite: nan everywhere).

    Args:
        x: Points to evaluate, any shape.
        start: Where mu = 0.
        end: Where mu = height.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    start, end, height = check("ramp", start=start, end=end, height=height)
    x = as_x(x)
    if start < end:
        mu = rise(x, start, end)
    elif start > end:
        mu = fall(x, end, start)
    else:
        mu = np.zeros_like(x)
    return finish(x, mu, height)


@silenced
def spike(x: ArrayLike, center: float, width: float, height: float = 1.0) -> np.ndarray:
    """Spike (fuzzylite ``Spike``): an exponential cusp at `center`.

    Equation:
        mu(x) = height * exp(-10 |x - center| / width)

        mu(center +- width / 10) = height / e. For ``width == 0``: height at `center`, 0 elsewhere.

    Args:
        x: Points to evaluate, any shape.
        center: Where mu = height.
        width: Spread, >= 0.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    center, width, height = check("spike", nonneg=("width",), center=center, width=width, height=height)
    x = as_x(x)
    if width == 0.0:
        return finish(x, (x == center).astype(np.float64), height)
    k = 10.0 / width
    if math.isinf(k):  # a subnormal width: |x - c| / w overflows to the right limit (exp(-inf) = 0)
        return finish(x, np.exp(-10.0 * (np.abs(x - center) / width)), height)
    return finish(x, np.exp(-np.abs(k * (x - center))), height)  # fuzzylite's order


@silenced
def cosine(x: ArrayLike, center: float, width: float, height: float = 1.0) -> np.ndarray:
    """Raised cosine (fuzzylite ``Cosine``) over [center - width/2, center + width/2].

    Equation:
        mu(x) = height * (1 + cos(2 pi (x - center) / width)) / 2   for |x - center| <= width / 2
        mu(x) = 0                                                    elsewhere

        For ``width == 0``: height at `center`, 0 elsewhere.

    Args:
        x: Points to evaluate, any shape.
        center: Where mu = height.
        width: Length of the support, >= 0.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    center, width, height = check("cosine", nonneg=("width",), center=center, width=width, height=height)
    x = as_x(x)
    if width == 0.0:
        return finish(x, (x == center).astype(np.float64), height)
    inside = (x >= center - 0.5 * width) & (x <= center + 0.5 * width)
    dx = np.where(inside, x - center, 0.0)  # cos(inf) would be invalid: outside, the value is masked
    mu = np.where(inside, 0.5 * (1.0 + np.cos(2.0 / width * np.pi * dx)), 0.0)  # fuzzylite's order
    return finish(x, mu, height)


@silenced
def concave(x: ArrayLike, inflection: float, end: float, height: float = 1.0) -> np.ndarray:
    """Concave edge (fuzzylite ``Concave``): a hyperbola reaching `height` at `end`, flat beyond it.

    Equation:
        for inflection <= end (increasing):
            mu(x) = height * (end - inflection) / ((end - inflection) + (end - x))   for x < end
        for inflection > end (decreasing):
            mu(x) = height * (inflection - end) / ((inflection - end) + (x - end))   for x > end
        mu(x) = height on the other side of `end` (`end` included).

        mu(inflection) = height / 2; the far tail tends to 0 and never reaches it. For
        ``inflection == end``: a spike, height at `end` only.

    Args:
        x: Points to evaluate, any shape.
        inflection: Where mu = height / 2.
        end: Where mu reaches height.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    inflection, end, height = check("concave", inflection=inflection, end=end, height=height)
    x = as_x(x)
    if inflection == end:  # both sides slope, with a zero numerator: 0 except at `end`
        return finish(x, (x == end).astype(np.float64), height)
    # fuzzylite's formulas: (e - i) / (2 e - i - x) for x < e rising, (i - e) / (i - 2 e + x) for x > e
    # falling; the denominator exceeds |e - i| on the sloped side, and is masked on the flat side
    if inflection <= end:
        sloped = x < end
        den = 2.0 * end - inflection - np.where(sloped, x, -1.0)
        mu = np.where(sloped, (end - inflection) / np.where(sloped, den, 1.0), 1.0)
    else:
        sloped = x > end
        den = inflection - 2.0 * end + np.where(sloped, x, 1.0)
        mu = np.where(sloped, (inflection - end) / np.where(sloped, den, 1.0), 1.0)
    return finish(x, mu, height)


@silenced
def binary(x: ArrayLike, start: float, direction: float, height: float = 1.0) -> np.ndarray:
    """Crisp half-line (fuzzylite ``Binary``): `height` from `start` towards `direction`.

    Equation:
        mu(x) = height if x >= start (direction > start) or x <= start (direction < start), else 0

        Only the side of `direction` matters (fuzzylite writes it as +-inf). ``direction == start``:
        0 everywhere (as in fuzzylite).

    Args:
        x: Points to evaluate, any shape.
        start: The edge (included).
        direction: Any point on the side of `start` where mu = height.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    start, direction, height = check("binary", start=start, direction=direction, height=height)
    x = as_x(x)
    if direction > start:
        mu = x >= start
    elif direction < start:
        mu = x <= start
    else:
        mu = np.zeros_like(x, dtype=bool)
    return finish(x, mu.astype(np.float64), height)




@silenced
def arc(x: ArrayLike, start: float, end: float, height: float = 1.0) -> np.ndarray:
    """Quarter circle (fuzzylite ``Arc``): 0 at `start`, `height` at `end`, flat beyond `end`.

    Equation:
        mu(x) = height * sqrt(1 - ((x - end) / (end - start))^2)  between start and end
        mu(x) = height beyond `end`, 0 beyond `start`

        The circle of radius |end - start| centred on (end, 0): vertical at `start`, horizontal at
        `end`. Rising for ``start < end``, falling for ``start > end``; ``start == end``: 0 everywhere
        (as in fuzzylite).

    Args:
        x: Points to evaluate, any shape.
        start: Where mu = 0.
        end: Where mu reaches height.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    start, end, height = check("arc", start=start, end=end, height=height)
    x = as_x(x)
    if start == end:
        return finish(x, np.zeros_like(x), height)
    # fuzzylite's formula, sqrt(r^2 - (x - c)^2) / |r| with r = end - start, c = start + r, between
    # start and c; height beyond c, 0 beyond start (the radicand clipped at 0 against rounding; c may round
    # off `end`, and fuzzylite's 0 in the gap between them is not kept)
    r = end - start
    c = start + r
    between = ((start <= x) & (x <= c)) if start < end else ((c <= x) & (x <= start))
    dx = np.where(between, x, c) - c
    if TINY_RADIUS < abs(r) < 1.0 / TINY_RADIUS:
        circle = np.sqrt(np.maximum(r * r - np.square(dx), 0.0)) / abs(r)
    else:  # r^2 would underflow or overflow: the same circle in units of r
        circle = quarter_circle(dx / abs(r))
    beyond = (x > c) if start < end else (x < c)
    mu = np.where(between, circle, np.where(beyond, 1.0, 0.0))
    return finish(x, mu, height)


@silenced
def semi_ellipse(x: ArrayLike, start: float, end: float, height: float = 1.0) -> np.ndarray:
    """Upper half ellipse (fuzzylite ``SemiEllipse``) over [start, end], `height` at the middle.

    Equation:
        mu(x) = height * sqrt(1 - ((x - c) / r)^2)   for start <= x <= end, else 0,
        r = (end - start) / 2, c = start + r

        For ``start == end``: height at `start` only.

    Args:
        x: Points to evaluate, any shape.
        start: Left end, ``start <= end``.
        end: Right end.
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    start, end, height = check("semi_ellipse", ("start", "end"), start=start, end=end, height=height)
    x = as_x(x)
    if start == end:
        return finish(x, (x == start).astype(np.float64), height)
    # fuzzylite's formula, sqrt(r^2 - (x - c)^2) / r, r = (end - start) / 2, c = start + r (the radicand
    # clipped at 0 against rounding); inf - c is masked out: only finite x are inside
    r = (end - start) / 2
    c = start + r
    inside = (x >= start) & (x <= end)
    dx = np.where(inside, x, c) - c
    if TINY_RADIUS < r < 1.0 / TINY_RADIUS:
        mu = np.sqrt(np.maximum(r * r - np.square(dx), 0.0)) / r
    else:  # r^2 would underflow or overflow: the same ellipse in units of r
        mu = quarter_circle(dx / r)
    return finish(x, np.where(inside, mu, 0.0), height)


def _check_discrete(xs: object, ys: object, height: float) -> tuple[np.ndarray, np.ndarray, float]:
    px, py = np.asarray(xs, dtype=np.float64), np.asarray(ys, dtype=np.float64)
    if px.ndim != 1 or px.shape != py.shape or px.size == 0:
        raise ValueError(f"discrete: needs as many xs as ys, at least one, got {px.size} xs and {py.size} ys")
    if not (np.all(np.isfinite(px)) and np.all(np.isfinite(py))):
        raise ValueError("discrete: points must be finite")
    if np.any(px[1:] < px[:-1]):
        raise ValueError("discrete: xs must be non-decreasing")
    if np.any((py < 0.0) | (py > 1.0)):
        raise ValueError("discrete: ys must lie in [0, 1]")
    (height,) = check("discrete", height=height)
    return px, py, height


@silenced
def discrete(x: ArrayLike, xs: tuple[float, ...], ys: tuple[float, ...], height: float = 1.0) -> np.ndarray:
    """Piecewise linear through points (fuzzylite ``Discrete``), constant beyond the first and last.

    Equation:
        mu(x) = height * (y_i + (y_{i+1} - y_i) (x - x_i) / (x_{i+1} - x_i))   for x_i <= x <= x_{i+1}
        mu(x) = height * y_0 for x < x_0, height * y_last for x > x_last

        (``numpy.interp``). A repeated x is a vertical jump: at it, the last of those points holds.

    Args:
        x: Points to evaluate, any shape.
        xs: The points' x, non-decreasing, finite.
        ys: The points' membership, each in [0, 1].
        height: Scale factor, >= 0.

    Returns:
        mu(x), same shape as `x`.
    """
    px, py, height = _check_discrete(xs, ys, height)
    x = as_x(x)
    return finish(x, np.interp(x, px, py), height)


def _discrete_peak(xs: tuple[float, ...], ys: tuple[float, ...]) -> float:
    """The middle of the first run of maximal points, or the infinity where the maximum holds.

    At a repeated x whose higher point comes first, the maximum is only a limit (the kernel takes the
    last point's value there): the peak is that x all the same.
    """
    top = max(ys)
    first = ys.index(top)
    last = first
    while last + 1 < len(ys) and ys[last + 1] == top:
        last += 1
    at_left, at_right = first == 0, last == len(ys) - 1
    if at_left and at_right:
        return math.nan  # every point maximal: flat
    if at_left:
        return -math.inf
    if at_right:
        return math.inf
    return xs[first] + (xs[last] - xs[first]) / 2.0


def _discrete_support(xs: tuple[float, ...], ys: tuple[float, ...]) -> tuple[float, float]:
    positive = [i for i, y in enumerate(ys) if y > 0.0]
    if not positive:
        return EMPTY_SUPPORT
    first, last = positive[0], positive[-1]
    lo = -math.inf if first == 0 else xs[first - 1]
    hi = math.inf if last == len(ys) - 1 else xs[last + 1]
    return (lo, hi)


def _edge(lo: str, hi: str, still: float = math.nan) -> tuple:
    """peak and support of an edge shape that rises when p[lo] < p[hi] and falls when p[lo] > p[hi].

    peak ``+inf`` rising, ``-inf`` falling, `still` without direction; support ``(p[lo], inf)`` rising,
    ``(-inf, p[lo])`` falling, empty without direction (0 everywhere).
    """
    def peak(p: Params) -> float:
        return still if p[lo] == p[hi] else math.inf if p[lo] < p[hi] else -math.inf

    def support(p: Params) -> tuple[float, float]:
        if p[lo] == p[hi]:
            return EMPTY_SUPPORT
        return (p[lo], math.inf) if p[lo] < p[hi] else (-math.inf, p[lo])

    return peak, support


def _centred_support(p: Params, inside: bool) -> tuple[float, float]:
    c, w = p["center"], p["width"]
    if w == 0.0:
        return (c, c)
    return (c - 0.5 * w, c + 0.5 * w) if inside else everywhere(p)  # the kernel's own bounds


def _concave_peak(p: Params) -> float:
    """An edge towards `end`; without direction the spike at `end`."""
    return p["end"] if p["inflection"] == p["end"] else _edge(*EDGES["concave"])[0](p)


def _concave_support(p: Params) -> tuple[float, float]:
    """The whole line; concave's spike (``inflection == end``) only ``(end, end)``."""
    return everywhere(p) if p["inflection"] != p["end"] else (p["end"], p["end"])


#: The edge shapes' (from, to) parameters: the shape rises when from < to, falls when from > to.
EDGES = {"ramp": ("start", "end"), "arc": ("start", "end"), "binary": ("start", "direction"),
         "concave": ("inflection", "end")}

# ---------------------------------------------------------------- the user's parameters (the model's messages)


def _width_problem(kind: str) -> Callable[[Params], str | None]:
    """A width >= 0 (spike, cosine)."""
    return lambda p: f"{kind} width must be >= 0, got {p['width']:g}" if p["width"] < 0 else None


def _binary_problem(p: Params) -> str | None:
    """A direction: `direction` must differ from `start`."""
    if p["direction"] == p["start"]:
        return f"binary direction must differ from start, got start = direction = {p['start']:g}"
    return None


def _discrete_problem(p: Params) -> str | None:
    """Finite points, at least one, in non-decreasing x, with memberships in [0, 1]."""
    xs, ys = p["xs"], p["ys"]
    if not all(math.isfinite(v) for v in (*xs, *ys)):
        return "discrete points must be finite numbers"
    if len(xs) < 1:
        return "discrete needs at least one point (x, mu)"
    if any(b < a for a, b in zip(xs, xs[1:])):
        return "discrete points must be given in non-decreasing x"
    bad = [f"({x:g}, {y:g})" for x, y in zip(xs, ys) if not 0.0 <= y <= 1.0]
    if bad:
        return f"discrete memberships must lie in [0, 1], got {', '.join(bad[:3])}"
    return None


SHAPES = {
    "ramp": Shape(ramp, *_edge(*EDGES["ramp"])),
    "spike": Shape(spike, peak=lambda p: p["center"], support=lambda p: _centred_support(p, inside=False),
                   problem=_width_problem("spike")),
    "cosine": Shape(cosine, peak=lambda p: p["center"], support=lambda p: _centred_support(p, inside=True),
                    problem=_width_problem("cosine")),
    "concave": Shape(concave, peak=_concave_peak, support=_concave_support),
    "binary": Shape(binary, *_edge(*EDGES["binary"]), problem=_binary_problem),
    "arc": Shape(arc, *_edge(*EDGES["arc"])),
    # the kernel's own centre: mu there is height
    "semi_ellipse": Shape(semi_ellipse, peak=lambda p: p["start"] + (p["end"] - p["start"]) / 2.0,
                          support=lambda p: (p["start"], p["end"]), order=("start", "end")),
    "discrete": Shape(discrete, peak=lambda p: _discrete_peak(p["xs"], p["ys"]),
                      support=lambda p: _discrete_support(p["xs"], p["ys"]), problem=_discrete_problem),
}
