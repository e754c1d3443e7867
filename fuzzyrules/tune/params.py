"""Free coordinates of the search <-> the numbers of the file, valid by construction.

Each spec entry becomes a block of coordinates (CMA-ES searches their box):

- `centres` of a variable: the distinct values of its terms' location parameters (triangle and trapezoid
  vertices, gaussian means, crisp values), sorted, u_1 < ... < u_n, inside its universe [L, R] (values at
  L or R stay). The n + 1 gaps g_i of L < u_1 < ... < u_n < R are g = (R - L) softmax(x_1..x_n, 0):
  positive increments that sum to the span, so every term keeps its order, its neighbours, the universe
  and the coverage, whatever x. With `mirror = m`, the values above m are tuned on [m, R] and those below
  follow as 2m - u (the terms of `phi` stay symmetric around 0).
- `widths`: each width (gaussian sigma, bell width, ...) is w0 f, with f = lo (hi / lo)^z, z in [0, 1]:
  positive, within [lo, hi] times the start.
- `fous`: each footprint [lo, hi] around its pivot p (1 for `fou width`, the term's sigma for `fou sigma`,
  its mean for `fou mean`, its value for `c +- d`) is [p (1 - a), p (1 + b)] (width, sigma: relative, so
  the lower MF stays under the upper MF and positive) or [p - a, p + b], with spreads a, b = z max >= 0
  (one spread when symmetric).
- `param`: one number at lo + z (hi - lo).

`tie = true` gives a whole block one coordinate (one factor, one spread).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from fuzzyrules.tune.sites import Site


class SpecProblem(Exception):
    """A spec entry that cannot be realised: `loc` is its key path in the spec (located by `spec`)."""

    def __init__(self, loc: tuple, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.loc, self.message, self.hint = loc, message, hint


@dataclass
class Block:
    """Coordinates of one spec entry and how they set the values of its sites."""

    label: str
    names: list[str]
    lo: np.ndarray
    hi: np.ndarray
    start: np.ndarray
    sites: list[int] = field(default_factory=list)
    """Indices (in the file's site list) this block writes."""

    def apply(self, z: np.ndarray, values: dict[int, float], all_sites: list[Site]) -> None:
        """Write the values of this block's sites for coordinates `z` into `values`."""
        raise NotImplementedError

    @property
    def size(self) -> int:
        return len(self.start)


def _close(a: float, b: float, span: float) -> bool:
    return abs(a - b) <= 1e-9 * max(span, 1e-300)


class Centres(Block):
    """Ordered locations by positive increments (module docstring)."""

    def __init__(self, label: str, loc: tuple, sites: list[tuple[int, Site]], mirror: float | None) -> None:
        universes = {s.universe for _, s in sites}
        if len(universes) > 1:
            raise SpecProblem(loc, f"{label}: the variables have different universes "
                                   f"({', '.join(f'[{a:g}, {b:g}]' for a, b in sorted(universes))})",
                              "tune centres of variables on one universe together")
        lo_u, hi_u = universes.pop()
        span = hi_u - lo_u
        values = sorted({s.value for _, s in sites})
        distinct = [v for i, v in enumerate(values) if i == 0 or not _close(v, values[i - 1], span)]
        frame_lo = lo_u if mirror is None else mirror
        if mirror is not None:
            if not lo_u < mirror < hi_u:
                raise SpecProblem((*loc, "mirror"), f"{label}: mirror {mirror:g} is not inside the universe "
                                                    f"[{lo_u:g}, {hi_u:g}]")
            if not _close(mirror - lo_u, hi_u - mirror, span):
                raise SpecProblem((*loc, "mirror"), f"{label}: the universe [{lo_u:g}, {hi_u:g}] is not symmetric "
                                                    f"around {mirror:g}")
            unmatched = [v for v in distinct if not any(_close(2 * mirror - v, w, span) for w in distinct)]
            if unmatched:
                raise SpecProblem((*loc, "mirror"), f"{label}: the terms are not symmetric around {mirror:g} "
                                                    f"({', '.join(f'{v:g}' for v in unmatched)} have no mirror image)")
        self.free = [v for v in distinct if frame_lo + 1e-9 * span < v < hi_u - 1e-9 * span]
        if not self.free:
            raise SpecProblem(loc, f"{label}: no location to tune (every one is at the universe's ends"
                                   f"{' or the mirror' if mirror is not None else ''})")
        gaps = np.diff([frame_lo, *self.free, hi_u])
        x0 = np.log(gaps[:-1] / gaps[-1])
        super().__init__(label, [f"{label} gap {i}" for i in range(len(x0))], x0 - 3.0, x0 + 3.0, x0,
                         [i for i, _ in sites])
        self.frame, self.mirror, self.span = (frame_lo, hi_u), mirror, span
        self._by_site = {i: s.value for i, s in sites}

    def positions(self, z: np.ndarray) -> np.ndarray:
        """The free locations for coordinates z: frame_lo + (R - frame_lo) cumsum(softmax(z, 0))."""
        e = np.exp(np.append(z, 0.0) - max(0.0, float(np.max(z))))
        return self.frame[0] + (self.frame[1] - self.frame[0]) * np.cumsum(e / e.sum())[:-1]

    def apply(self, z, values, all_sites) -> None:
        new = self.positions(z)

        def moved(v: float) -> float:
            for old, now in zip(self.free, new):
                if _close(v, old, self.span):
                    return float(now)
            return v

        for i, v in self._by_site.items():
            if self.mirror is not None and v < self.mirror - 1e-9 * self.span:
                values[i] = 2 * self.mirror - moved(2 * self.mirror - v)
            else:
                values[i] = moved(v)


class Widths(Block):
    """w = w0 lo (hi / lo)^z."""

    def __init__(self, label: str, loc: tuple, sites: list[tuple[int, Site]], bounds: tuple[float, float],
                 tie: bool) -> None:
        lo, hi = bounds
        if not 0 < lo <= 1 <= hi or lo == hi:
            raise SpecProblem((*loc, "bounds"), f"{label}: bounds are factors of the start with "
                                                f"0 < lo <= 1 <= hi and lo < hi, got [{lo:g}, {hi:g}]")
        bad = [s.path for _, s in sites if not s.value > 0]
        if bad:
            raise SpecProblem(loc, f"{label}: widths must start positive, got {bad[0]} = 0")
        z0 = math.log(1 / lo) / math.log(hi / lo)
        n = 1 if tie else len(sites)
        names = [label] if tie else [f"{label} {s.path}" for _, s in sites]
        super().__init__(label, names, np.zeros(n), np.ones(n), np.full(n, z0), [i for i, _ in sites])
        self.factors, self.tie, self._start = (lo, hi), tie, [(i, s.value) for i, s in sites]

    def apply(self, z, values, all_sites) -> None:
        lo, hi = self.factors
        for k, (i, v) in enumerate(self._start):
            zk = z[0] if self.tie else z[k]
            values[i] = v * lo * (hi / lo) ** zk


class Param(Block):
    """One number at lo + z (hi - lo)."""

    def __init__(self, label: str, loc: tuple, index: int, site: Site, bounds: tuple[float, float]) -> None:
        lo, hi = bounds
        if not lo < hi:
            raise SpecProblem((*loc, "bounds"), f"{label}: bounds must satisfy lo < hi, got [{lo:g}, {hi:g}]")
        if not lo <= site.value <= hi:
            raise SpecProblem((*loc, "bounds"), f"{label}: the start value {site.value:g} is outside the bounds "
                                                f"[{lo:g}, {hi:g}]")
        super().__init__(label, [site.path], np.zeros(1), np.ones(1),
                         np.array([(site.value - lo) / (hi - lo)]), [index])
        self.bounds = bounds

    def apply(self, z, values, all_sites) -> None:
        lo, hi = self.bounds
        values[self.sites[0]] = lo + float(z[0]) * (hi - lo)


RELATIVE = ("width", "sigma")
"""Footprints whose bounds scale with their pivot: [p (1 - a), p (1 + b)]."""


@dataclass
class _Footprint:
    term: str
    kind: str  # width | sigma | mean | interval (c +- d) | span ([lo, hi])
    lo: int | None = None
    hi: int | None = None
    spread: int | None = None
    pivot: int | None = None  # the site of the pivot (sigma, mean, value), None: fixed
    pivot_value: float = 1.0


class Footprints(Block):
    """Footprint bounds by non-negative spreads around their pivot (module docstring)."""

    def __init__(self, label: str, loc: tuple, sites: list[tuple[int, Site]], all_sites: list[Site],
                 maximum: float | None, symmetric: bool | None, tie: bool) -> None:
        prints: dict[tuple, _Footprint] = {}
        for i, s in sites:
            key = (s.controller, s.variables, s.term)
            kind = "interval" if s.param == "spread" else "span" if s.shape == "interval" else s.fou
            fp = prints.setdefault(key, _Footprint(s.term, kind))
            if s.param == "spread":
                fp.spread = i
            else:
                setattr(fp, s.param.removeprefix("fou."), i)
        for key, fp in prints.items():
            owner = {"sigma": "sigma", "mean": "mean", "interval": "value"}.get(fp.kind)
            match = next((j for j, s in enumerate(all_sites) if (s.controller, s.variables, s.term) == key
                          and s.param == owner), None) if owner else None
            fp.pivot = match
            if fp.kind == "width":
                fp.pivot_value = 1.0
            elif match is not None:
                fp.pivot_value = all_sites[match].value
            elif fp.kind == "span":
                fp.pivot_value = (all_sites[fp.lo].value + all_sites[fp.hi].value) / 2
            else:
                raise SpecProblem(loc, f"{label}: the footprint of term '{fp.term}' has no pivot to spread around",
                                  "footprints of gaussian2 or explicit shapes are tuned with [[param]] entries")
        self.prints = list(prints.values())
        spreads = [self._spreads(fp, all_sites) for fp in self.prints]
        if any(a < -1e-12 or b < -1e-12 for a, b in spreads):
            bad = next(fp.term for fp, (a, b) in zip(self.prints, spreads) if a < -1e-12 or b < -1e-12)
            raise SpecProblem(loc, f"{label}: the footprint of term '{bad}' does not contain its pivot",
                              "footprints are tuned as spreads around the nominal value")
        even = all(abs(a - b) <= 1e-9 * max(1.0, abs(a)) for a, b in spreads)
        self.symmetric = even if symmetric is None else symmetric
        if self.symmetric and not even:
            raise SpecProblem((*loc, "symmetric"), f"{label}: symmetric, but the footprints start asymmetric",
                              "set symmetric = false")
        per = 1 if self.symmetric else 2
        flat = [v for a, b in spreads for v in ((a,) if self.symmetric else (a, b))]
        if tie and any(abs(v - flat[0]) > 1e-9 * max(1.0, abs(flat[0])) for v in flat):
            raise SpecProblem((*loc, "tie"), f"{label}: tie, but the footprints start with different spreads",
                              "set tie = false, or make them equal first")
        relative = {fp.kind in RELATIVE for fp in self.prints}
        if len(relative) > 1:
            raise SpecProblem(loc, f"{label}: mixes relative footprints (fou width / sigma) with absolute ones",
                              "tune them in separate [[fous]] entries")
        self.relative = relative.pop()
        top = maximum if maximum is not None else (0.9 if self.relative else 2 * max(max(flat), 1e-12))
        if not top > 0 or (self.relative and top >= 1):
            limit = " and < 1 (a fraction of the pivot)" if self.relative else ""
            raise SpecProblem((*loc, "max"), f"{label}: max must be > 0{limit}, got {top:g}")
        if max(flat) > top:
            raise SpecProblem((*loc, "max"), f"{label}: a footprint starts wider ({max(flat):g}) than max {top:g}")
        self.top, self.tie, self.per = top, tie, per
        sides = ("spread",) if per == 1 else ("lower", "upper")
        names = [f"{label} {s}" for s in sides] if tie else [f"{label} {fp.term} {s}" for fp in self.prints
                                                              for s in sides]
        start = np.array(flat[:per] if tie else flat) / top
        super().__init__(label, names, np.zeros(len(names)), np.ones(len(names)), start, [i for i, _ in sites])

    def _spreads(self, fp: _Footprint, all_sites: list[Site]) -> tuple[float, float]:
        p = fp.pivot_value
        if fp.spread is not None:
            d = all_sites[fp.spread].value
            return d, d
        lo, hi = all_sites[fp.lo].value, all_sites[fp.hi].value
        return ((1 - lo / p, hi / p - 1) if fp.kind in RELATIVE else (p - lo, hi - p))

    def apply(self, z, values, all_sites) -> None:
        for k, fp in enumerate(self.prints):
            base = 0 if self.tie else k * self.per
            a = float(z[base]) * self.top
            b = float(z[base + self.per - 1]) * self.top
            if fp.spread is not None:
                values[fp.spread] = a
                continue
            p = values.get(fp.pivot, fp.pivot_value) if fp.pivot is not None else fp.pivot_value
            if fp.kind in RELATIVE:
                values[fp.lo], values[fp.hi] = p * (1 - a), p * (1 + b)
            else:
                values[fp.lo], values[fp.hi] = p - a, p + b
