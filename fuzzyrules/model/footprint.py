"""Terms -> membership callables: the nominal (T1) shape, and the IT2 lower/upper pair at a given `fou_scale`.

The formulas are `fuzzyrules.shapes.footprint`'s; here a term's footprint node picks them and the derived
parameters become shapes of the model again (the compiler's vectorised bank and the checks read them).
"""

from __future__ import annotations

import math

from fuzzyrules.model import terms as mt
from fuzzyrules.shapes import footprint as fp
from fuzzyrules.shapes.footprint import Membership, MembershipPair
from fuzzyrules.shapes.registry import peak

__all__ = ["Membership", "MembershipPair", "consequent_interval", "footprint_problem", "interval_pair",
           "level_crossings", "nominal"]


def nominal(shape) -> Membership:
    """The T1 membership function of a shape: x (any shape) -> mu (same shape)."""
    return fp.membership(shape.kind, shape.params())


def _replace(shape, **changes):
    return shape.model_copy(update=changes)


def interval_pair(term: mt.Term, fou_scale: float = 1.0) -> MembershipPair:
    """The lower/upper membership functions of `term` at `fou_scale` (a term without FOU has lower = upper)."""
    k, shape, fou = float(fou_scale), term.shape, term.fou
    if fou is None or k == 0.0 or fou.kind == "interval":
        f = nominal(shape)
        return MembershipPair(f, f, (shape,), lower_shape=shape, upper_shape=shape)
    if fou.kind == "sigma":
        s_lo, s_hi = fp.scaled_bounds(shape.sigma, fou.lo, fou.hi, k)
        lo, hi = _replace(shape, sigma=s_lo), _replace(shape, sigma=s_hi)
        return MembershipPair(nominal(lo), nominal(hi), (lo, hi), lower_shape=lo, upper_shape=hi)
    if fou.kind == "mean":
        m1, m2 = fp.scaled_bounds(shape.mean, fou.lo, fou.hi, k)
        left, right = _replace(shape, mean=m1), _replace(shape, mean=m2)
        flat = mt.Gaussian2(mean1=m1, sigma1=shape.sigma, mean2=m2, sigma2=shape.sigma, height=shape.height)
        return MembershipPair(fp.minimum(nominal(left), nominal(right)), nominal(flat), (left, right, flat),
                              upper_shape=flat)
    if fou.kind == "width":
        f_lo, f_hi = fp.width_factors(fou.lo, fou.hi, k)
        lo = _replace(shape, **fp.scaled_width(shape.kind, shape.params(), f_lo))
        hi = _replace(shape, **fp.scaled_width(shape.kind, shape.params(), f_hi))
        return MembershipPair(nominal(lo), nominal(hi), (lo, hi), lower_shape=lo, upper_shape=hi)
    if fou.kind == "lower":
        upper, top = nominal(shape), peak(shape.kind, shape.params())
        lower, lag_left, lag_right = fp.lagged_lower(upper, shape.height, top, fou.scale, fou.lag, k)
        levels = ((shape, lag_left * shape.height, top), (shape, lag_right * shape.height, top))
        return MembershipPair(lower, upper, (shape,), levels, upper_shape=shape)
    # explicit lower/upper pair, interpolated pointwise around the nominal shape
    f_nom, f_lo, f_hi = nominal(shape), nominal(fou.lower), nominal(fou.upper)
    if k == 1.0:
        return MembershipPair(f_lo, f_hi, (shape, fou.lower, fou.upper), lower_shape=fou.lower,
                              upper_shape=fou.upper)
    return MembershipPair(*fp.interpolated(f_nom, f_lo, f_hi, k), (shape, fou.lower, fou.upper))


def footprint_problem(term: mt.Term, fou_scale: float) -> str | None:
    """Why `term`'s footprint is invalid at `fou_scale` (a lower MF that would vanish or invert), or None."""
    k, shape, fou = float(fou_scale), term.shape, term.fou
    if fou is None or k == 0.0:
        return None
    needs = fp.FOU_SHAPES.get(fou.kind)
    if needs is not None and shape.kind not in needs:
        return (f"'fou {fou.kind}' needs a {' or '.join(needs)} term, not a {shape.kind} "
                f"(any shape takes 'fou lower scale ...' or 'fou lower SHAPE upper SHAPE')")
    # discrete's parameters include its point columns: every number counts
    derived = [v for sh in interval_pair(term, k).shapes for p in sh.params().values()
               for v in (p if isinstance(p, tuple) else (p,))]
    if not all(math.isfinite(p) for p in derived):  # e.g. x[0.8, 1e308]: the upper MF's vertex overflows
        return "its lower or upper membership function has non-finite parameters"
    if k <= 1.0:
        return None  # at most as written: validated by the model
    if fou.kind == "sigma":
        return fp.scale_problem("sigma", k, nominal_sigma=shape.sigma, lo=fou.lo)
    if fou.kind == "width":
        return fp.scale_problem("width", k, lo=fou.lo)
    if fou.kind == "lower":
        return fp.scale_problem("lower", k, scale=fou.scale, lag=fou.lag)
    return None


def consequent_interval(term: mt.Term, fou_scale: float = 1.0) -> tuple[float, float]:
    """The consequent interval [c_lo, c_hi] of a crisp output term at `fou_scale`."""
    c = term.shape.value
    if term.fou is None or term.fou.kind != "interval":
        return c, c
    return fp.scaled_bounds(c, term.fou.lo, term.fou.hi, float(fou_scale))


def level_crossings(shape, level: float, lo: float, hi: float) -> list[float]:
    """Points of [lo, hi] where the T1 `shape` equals `level` (0 < level < height): analytic where possible."""
    return fp.level_crossings(shape.kind, shape.params(), level, lo, hi)
