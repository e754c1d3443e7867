"""Membership functions as C expressions: the kernels of ``fuzzyrules/shapes`` and the IT2 pairs of
``model/footprint.py``, operation for operation.

Each kernel is ``_finish(x, mu, height) = mu * height + 0.0`` of its unit-height curve; parameters that the
numpy code derives before touching x (``b - a``, ``-slope``, ``center - width / 2``) are computed here in
Python, in the same order, and written as exact literals. `Need` collects the helpers and tables used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from fuzzyrules.shapes import peak
from fuzzyrules.shapes.base import TINY_RADIUS
from fuzzyrules.export_c.cwriter import num, table


@dataclass
class Need:
    """What the generated text uses: helper names (`runtime.HELPERS`) and file-level constant tables."""

    single: bool
    helpers: set[str] = field(default_factory=set)
    tables: list[str] = field(default_factory=list)

    def n(self, value: float) -> str:
        return num(value, self.single)

    def call(self, helper: str, *args: str) -> str:
        self.helpers.add(helper)
        return f"{helper}({', '.join(args)})"

    def table(self, prefix: str, values, kind: str = "real_t") -> str:
        name = f"{prefix}{len(self.tables)}"
        self.tables.append(table(name, values, self.single, kind))
        return name


class Unsupported(Exception):
    """A curve the generator cannot write (the caller turns it into a located diagnostic)."""


def _rise(x: str, lo: float, hi: float, need: Need) -> str:
    if lo == hi:
        return f"({x} >= {need.n(lo)} ? 1.0 : 0.0)"
    return need.call("fz_clip01", f"({x} - {need.n(lo)}) / {need.n(hi - lo)}")


def _fall(x: str, lo: float, hi: float, need: Need) -> str:
    if lo == hi:
        return f"({x} <= {need.n(hi)} ? 1.0 : 0.0)"
    return need.call("fz_clip01", f"({need.n(hi)} - {x}) / {need.n(hi - lo)}")


def _at(x: str, point: float, need: Need) -> str:
    return f"({x} == {need.n(point)} ? 1.0 : 0.0)"


def _logistic(x: str, slope: float, inflection: float, need: Need) -> str:
    return need.call("fz_logistic", x, need.n(-slope), need.n(inflection))


def _gauss(x: str, mean: float, sigma: float, need: Need) -> str:
    """`membership._gauss`: exp(-(x - mean)^2 / q), q = 2 sigma^2 computed here as the engine does."""
    q = 2.0 * sigma * sigma
    if q == 0.0:
        return _at(x, mean, need)
    if math.isinf(q):  # the engine's fallback for a sigma beyond 1e154
        return need.call("fz_gauss_z", x, need.n(mean), need.n(sigma))
    return need.call("fz_gauss", x, need.n(mean), need.n(q))


def _s_spline(x: str, a: float, b: float, need: Need) -> str:
    """`membership._s_spline` (a < b): fuzzylite's SShape."""
    n, w = need.n, b - a
    low, high = (need.call("fz_sq", f"({x} - {n(v)}) / {n(w)}") for v in (a, b))
    return (f"({x} <= {n(a)} ? 0.0 : ({x} <= {n(0.5 * (a + b))} ? 2.0 * {low}"
            f" : ({x} < {n(b)} ? 1.0 - 2.0 * {high} : 1.0)))")


def _z_spline(x: str, a: float, b: float, need: Need) -> str:
    """`membership._z_spline` (a < b): fuzzylite's ZShape."""
    n, w = need.n, b - a
    low, high = (need.call("fz_sq", f"({x} - {n(v)}) / {n(w)}") for v in (a, b))
    return (f"({x} <= {n(a)} ? 1.0 : ({x} < {n(0.5 * (a + b))} ? 1.0 - 2.0 * {low}"
            f" : ({x} < {n(b)} ? 2.0 * {high} : 0.0)))")


def _circle(x: str, c: float, r: float, need: Need) -> str:
    """sqrt(max(r^2 - (x - c)^2, 0)) / r (r > 0) as `arc` / `semi_ellipse`; in units of r where r^2 would
    under- or overflow (the engine's `TINY_RADIUS`)."""
    if TINY_RADIUS < r < 1.0 / TINY_RADIUS:
        return need.call("fz_circle", x, need.n(c), need.n(r * r), need.n(r))
    return need.call("fz_quarter", f"({x} - {need.n(c)}) / {need.n(r)}")


SCALED = ("gaussian2", "sigmoid", "pishape")
"""Kernels that apply their height inside the formula (fuzzylite's order); their `_finish` factor is 1."""


def unit_curve(kind: str, p: dict, x: str, need: Need, height: float = 1.0) -> str:
    """The membership `mu` of a kernel before `_finish`'s ``* height + 0.0`` as a C expression of `x`:
    unit height, except for the `SCALED` kernels, which include `height` in fuzzylite's order."""
    n = need.n
    if kind == "triangle":
        return need.call("fz_min", _rise(x, p["a"], p["b"], need), _fall(x, p["b"], p["c"], need))
    if kind == "trapezoid":
        return need.call("fz_min", _rise(x, p["a"], p["b"], need), _fall(x, p["c"], p["d"], need))
    if kind == "gaussian":
        return _gauss(x, p["mean"], p["sigma"], need)
    if kind == "gaussian2":  # fuzzylite's order, (height * L) * R (the caller's height factor is then 1)
        left = _gauss(need.call("fz_min", x, n(p["mean1"])), p["mean1"], p["sigma1"], need)
        right = _gauss(need.call("fz_max", x, n(p["mean2"])), p["mean2"], p["sigma2"], need)
        return f"({n(height)} * {left} * {right})"
    if kind == "bell":
        if p["width"] == 0.0:
            return _at(x, p["center"], need)
        base = f"fabs(({x} - {n(p['center'])}) / {n(p['width'])})"
        power = 2.0 * p["slope"]
        # numpy's power takes its square and square-root fast paths for these exponents
        powered = (f"({base} * {base})" if power == 2.0 else f"sqrt({base})" if power == 0.5
                   else base if power == 1.0 else f"pow({base}, {n(power)})")
        return f"(1.0 / (1.0 + {powered}))"
    if kind == "sigmoid":  # height / (1 + exp(-slope (x - inflection))), as fuzzylite
        if p["slope"] == 0.0:
            return f"(0.5 * {n(height)})"
        return f"({n(height)} / (1.0 + exp({n(-p['slope'])} * ({x} - {n(p['inflection'])}))))"
    if kind == "zshape":
        return f"({x} <= {n(p['a'])} ? 1.0 : 0.0)" if p["a"] == p["b"] else _z_spline(x, p["a"], p["b"], need)
    if kind == "sshape":
        return f"({x} >= {n(p['a'])} ? 1.0 : 0.0)" if p["a"] == p["b"] else _s_spline(x, p["a"], p["b"], need)
    if kind == "pishape":  # fuzzylite's order, (height * S) * Z
        rise = f"({x} >= {n(p['a'])} ? 1.0 : 0.0)" if p["a"] == p["b"] else _s_spline(x, p["a"], p["b"], need)
        fall = f"({x} <= {n(p['d'])} ? 1.0 : 0.0)" if p["c"] == p["d"] else _z_spline(x, p["c"], p["d"], need)
        return f"({n(height)} * {rise} * {fall})"
    if kind == "rectangle":
        return f"({x} >= {n(p['a'])} && {x} <= {n(p['b'])} ? 1.0 : 0.0)"
    if kind == "ramp":
        if p["start"] < p["end"]:
            return _rise(x, p["start"], p["end"], need)
        if p["start"] > p["end"]:
            return _fall(x, p["end"], p["start"], need)
        return "0.0"
    if kind == "spike":
        if p["width"] == 0.0:
            return _at(x, p["center"], need)
        k = 10.0 / p["width"]
        if math.isinf(k):  # a subnormal width (the engine's own fallback)
            return f"exp(-10.0 * (fabs({x} - {n(p['center'])}) / {n(p['width'])}))"
        return f"exp(-fabs({n(k)} * ({x} - {n(p['center'])})))"  # fuzzylite's order
    if kind == "cosine":
        c, w = p["center"], p["width"]
        if w == 0.0:
            return _at(x, c, need)
        inside = f"({x} >= {n(c - 0.5 * w)} && {x} <= {n(c + 0.5 * w)})"
        return f"({inside} ? 0.5 * (1.0 + cos({n(2.0 / w * math.pi)} * ({x} - {n(c)}))) : 0.0)"
    if kind == "concave":  # fuzzylite's (e - i) / (2 e - i - x) rising, (i - e) / (i - 2 e + x) falling
        i, e = p["inflection"], p["end"]
        if i == e:
            return _at(x, e, need)
        if i <= e:
            return f"({x} < {n(e)} ? {n(e - i)} / ({n(2.0 * e - i)} - {x}) : 1.0)"
        return f"({x} > {n(e)} ? {n(i - e)} / ({n(i - 2.0 * e)} + {x}) : 1.0)"
    if kind == "binary":
        s, d = p["start"], p["direction"]
        if d > s:
            return f"({x} >= {n(s)} ? 1.0 : 0.0)"
        if d < s:
            return f"({x} <= {n(s)} ? 1.0 : 0.0)"
        return "0.0"
    if kind == "sigmoid_difference":
        return (f"fabs({_logistic(x, p['rising'], p['left'], need)} - "
                f"{_logistic(x, p['falling'], p['right'], need)})")
    if kind == "sigmoid_product":
        return f"({_logistic(x, p['rising'], p['left'], need)} * {_logistic(x, p['falling'], p['right'], need)})"
    if kind == "arc":  # fuzzylite's sqrt(r^2 - (x - c)^2) / |r|, r = end - start, c = start + r
        s, e = p["start"], p["end"]
        if s == e:
            return "0.0"
        r = e - s
        c = s + r
        between = f"({n(s)} <= {x} && {x} <= {n(c)})" if s < e else f"({n(c)} <= {x} && {x} <= {n(s)})"
        beyond = f"{x} > {n(c)}" if s < e else f"{x} < {n(c)}"
        return f"({between} ? {_circle(x, c, abs(r), need)} : ({beyond} ? 1.0 : 0.0))"
    if kind == "semi_ellipse":  # fuzzylite's sqrt(r^2 - (x - c)^2) / r, r = (end - start) / 2, c = start + r
        s, e = p["start"], p["end"]
        if s == e:
            return _at(x, s, need)
        r = (e - s) / 2
        return f"({x} >= {n(s)} && {x} <= {n(e)} ? {_circle(x, s + r, r, need)} : 0.0)"
    if kind == "discrete":
        xs, ys = need.table("fz_dx", p["xs"]), need.table("fz_dy", p["ys"])
        need.helpers.add("fz_interp")
        return f"fz_interp({x}, {len(p['xs'])}, {xs}, {ys})"
    raise Unsupported(f"{kind} membership function")


def curve(shape, x: str, need: Need) -> str:
    """A term's kernel, ``mu * height + 0.0``, as a C expression of `x`."""
    params = shape.params()
    height = params.pop("height", 1.0)
    mu = unit_curve(shape.kind, params, x, need, height)
    return f"({mu} * {need.n(1.0 if shape.kind in SCALED else height)} + 0.0)"


def pair(term, pair_, x: str, need: Need) -> tuple[str, str]:
    """(lower, upper) C expressions of an IT2 term's membership pair (`fou.interval_pair` at fou_scale 1)."""
    lower = curve(pair_.lower_shape, x, need) if pair_.lower_shape is not None else None
    upper = curve(pair_.upper_shape, x, need) if pair_.upper_shape is not None else None
    fou = term.fou
    if lower is None and fou is not None and fou.kind == "mean":  # min of the two shifted gaussians
        left, right, _flat = pair_.shapes
        lower = need.call("fz_min", curve(left, x, need), curve(right, x, need))
    if lower is None and fou is not None and fou.kind == "lower":  # MATLAB's scaled, lagged lower MF
        shape = term.shape
        scale, (lag_l, lag_r) = 1.0 - 1.0 * (1.0 - fou.scale), (1.0 * g for g in fou.lag)
        top = peak(shape.kind, shape.params())
        u = f"({curve(shape, x, need)} / {need.n(shape.height)})"

        def rising(lag: float) -> str:
            return (f"({u} - {need.n(lag)}) / {need.n(1.0 - lag)}" if lag < 1.0
                    else f"({u} >= 1.0 ? 1.0 : 0.0)")

        clipped = need.call("fz_clip01", f"({x} < {need.n(top)} ? {rising(lag_l)} : {rising(lag_r)})")
        lower = f"({need.n(scale)} * {clipped} * {need.n(shape.height)})"
    if lower is None or upper is None:
        raise Unsupported(f"the footprint 'fou {fou.kind if fou is not None else '?'}'")
    return lower, upper
