"""Static coverage analysis: where in the input space does no rule fire (exact, no sampling).

Each input's universe is cut at every parameter of every shape of the terms the rules use (nominal shapes,
the lower/upper shapes of their footprints, the level crossings of lagged lower MFs) into pieces: each cut
point, and each open interval between consecutive cuts. On one piece every membership is either 0 or
positive throughout, and either full (1) or not, so one representative per piece decides it; a cell (one
piece per input) is then covered when some rule's antecedent is positive there.

What the analysis relies on (exact unless noted):

- very, somewhat, extremely and seldom keep 0 at 0 and 1 at 1; `not` (1 - mu) maps positive <-> not full.
- `and`: positive iff every operand is positive for min, product, einstein and hamacher; for drastic iff
  every operand is positive and at most one is not full. lukasiewicz and nilpotent need the values
  (a + b > 1), so there a conjunction is taken as firing wherever its operands are positive: holes may be
  missed (a note says so). Full iff every operand is full (every t-norm).
- `or`: positive iff some operand is positive (every s-norm). Full iff some operand is full for max, probor,
  einstein, hamacher; for drastic also when two operands are positive; for bounded, nilpotent and sum it
  needs the values and is taken as `some operand full` (approximate, only matters under a `not`).
- A rule with weight 0 never fires; a rule naming an unknown variable or term is skipped (already an error).
- Positivity comes from `membership.support` (a far gaussian underflows to 0 but is positive), fullness of
  gaussian, bell, gaussian2 and sigmoid from their exact core (a far sigmoid rounds to 1 but is not full);
  piecewise shapes are full where `mu >= 1 - 1e-12` (exactly their core, whose ends are cuts).

Every approximation above over-states firing (positivity is only over-, fullness only under-estimated, and
and/or/not preserve that), so the analysis may miss a hole but never reports a false one.

Interval type-2: the same pass runs on the lower and the upper memberships (`not` swaps them: lower(not A)
= 1 - upper(A)), and a cell where some upper firing is > 0 but every lower firing is 0 is 'upper-only'.
'No rule fires' is decided on the nominal (T1) memberships. A footprint the checks reject counts as none.

Limits: only cells of at most `MAX_CELLS` are enumerated (else a note); inputs no valid rule tests are one
piece ('anywhere'); uncovered cells are merged into boxes greedily, so one connected region that is not a
box is reported as several boxes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from fuzzyrules.model import footprint as fou
from fuzzyrules.shapes import KERNELS, support
from fuzzyrules.model.controller import Controller
from fuzzyrules.model.rules import NotExpr, Proposition, Rule

MAX_CELLS = 2_000_000
MAX_REGIONS = 10_000
FULL = 1.0 - 1e-12
_APPROX_AND = ("lukasiewicz", "nilpotent")
_APPROX_OR_FULL = ("bounded", "nilpotent", "sum")


@dataclass(frozen=True)
class Piece:
    """A point (`lo == hi`) or an open interval (lo, hi) of one universe, with its representative `x`."""

    lo: float
    hi: float
    x: float

    @property
    def is_point(self) -> bool:
        """True for a single point."""
        return self.lo == self.hi


@dataclass(frozen=True)
class Bound:
    """The extent of a region along one input; `closed_lo` / `closed_hi` say whether the ends belong to it."""

    lo: float
    hi: float
    closed_lo: bool
    closed_hi: bool
    anywhere: bool = False

    def contains(self, x: float) -> bool:
        """True when `x` lies in this extent."""
        if self.anywhere:
            return True
        above = x > self.lo or (self.closed_lo and x == self.lo)
        below = x < self.hi or (self.closed_hi and x == self.hi)
        return above and below

    def describe(self, name: str) -> str:
        """`d in (525, 700]`, `d = 2` or `d anywhere`."""
        if self.anywhere:
            return f"{name} anywhere"
        if self.lo == self.hi:
            return f"{name} = {_num(self.lo)}"
        left, right = "[" if self.closed_lo else "(", "]" if self.closed_hi else ")"
        return f"{name} in {left}{_num(self.lo)}, {_num(self.hi)}{right}"


@dataclass(frozen=True)
class Region:
    """A box of the input space.

    `kind` is 'no-fire', 'output' (no rule assigning `output` fires) or 'upper-only'; `example` is one input
    vector inside the box, `bounds` its extent per input (in declaration order).
    """

    kind: str
    bounds: dict[str, Bound]
    example: dict[str, float]
    output: str | None = None

    def contains(self, point: dict[str, float]) -> bool:
        """True when `point` (input name -> value) lies in the region."""
        return all(b.contains(point[name]) for name, b in self.bounds.items())

    def describe(self) -> str:
        """`d=612.5, phi=0.3 (region d in (525, 700), phi anywhere)`."""
        example = ", ".join(f"{n}={_num(v)}" for n, v in self.example.items())
        return f"{example} (region {', '.join(b.describe(n) for n, b in self.bounds.items())})"


@dataclass
class Coverage:
    """The result for one controller; `checked` is False when the analysis was skipped (see `notes`)."""

    controller: str
    regions: list[Region] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    checked: bool = True
    truncated: bool = False

    def of_kind(self, kind: str, output: str | None = None) -> list[Region]:
        """The regions of one kind (and output)."""
        return [r for r in self.regions if r.kind == kind and r.output == output]


def _num(v: float) -> str:
    return f"{v:.6g}"


# ---------------------------------------------------------------- pieces and memberships


def pieces(cuts: list[float], lo: float, hi: float) -> list[Piece]:
    """The universe [lo, hi] cut at `cuts`: points and the open intervals between them, in order."""
    inside = sorted({float(c) for c in cuts if math.isfinite(c) and lo < c < hi})
    ends = [e for e in (lo, hi) if math.isfinite(e)]
    points = sorted({*inside, *ends})
    out: list[Piece] = []
    if not points:
        return [Piece(lo, hi, 0.0)]
    if lo < points[0]:
        out.append(Piece(lo, points[0], points[0] - 1.0 - abs(points[0])))
    for i, p in enumerate(points):
        out.append(Piece(p, p, p))
        nxt = points[i + 1] if i + 1 < len(points) else hi
        if nxt > p:
            mid = p + 1.0 + abs(p) if math.isinf(nxt) else 0.5 * (p + nxt)
            if p < mid < nxt:  # an interval between adjacent floats holds no number
                out.append(Piece(p, nxt, mid))
    return out


def _inside(lo: float, hi: float) -> float:
    """A finite point of [lo, hi] (its midpoint when both ends are finite)."""
    if math.isfinite(lo) and math.isfinite(hi):
        return 0.5 * (lo + hi)
    return lo if math.isfinite(lo) else hi if math.isfinite(hi) else 0.0


def _window(shape, lo: float, hi: float) -> tuple[float, float]:
    """[lo, hi] with an infinite end replaced by a finite one well beyond the shape's parameters."""
    params = [p for p in positions(shape) if math.isfinite(p)] or [0.0]
    margin = 10.0 * (max(params) - min(params) + 1.0)
    return (lo if math.isfinite(lo) else min(params) - margin, hi if math.isfinite(hi) else max(params) + margin)


def positions(shape) -> list[float]:
    """The positions where a shape's formula may change: its scalar parameters, a discrete's x's."""
    if shape.kind == "discrete":
        return [float(x) for x, _ in shape.points]
    return [v for k, v in shape.params().items() if k != "height" and isinstance(v, (int, float))]


def _core(shape) -> tuple[float, float] | None:
    """Where a smooth shape (gaussian, bell, gaussian2, sigmoid) equals 1 exactly; None for the others."""
    p = shape.params()
    if shape.kind == "gaussian":
        return p["mean"], p["mean"]
    if shape.kind == "bell":
        return p["center"], p["center"]
    if shape.kind == "gaussian2":
        return (p["mean1"], p["mean2"]) if p["mean1"] <= p["mean2"] else (math.inf, -math.inf)
    if shape.kind == "sigmoid":
        return math.inf, -math.inf  # tends to its height, never reaches it
    return None


def _shape_truth(shape, xs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(positive, full) of a T1 shape at `xs`, decided from the support / core where values may round.

    A gaussian far out underflows to 0 and a sigmoid far out rounds to 1: neither is what the set is.
    """
    params = shape.params()
    mu = KERNELS[shape.kind](xs, **params)
    slo, shi = support(shape.kind, params)
    positive = ((xs > slo) & (xs < shi)) | ((mu > 0) & (xs >= slo) & (xs <= shi))
    core = _core(shape)
    if core is None:  # piecewise shapes reach 1 exactly on their core, and the core ends are cuts
        return positive, mu >= FULL
    return positive, (xs >= core[0]) & (xs <= core[1]) & (params.get("height", 1.0) >= FULL)


@dataclass(frozen=True)
class _TermTruth:
    """(positive, full) of a term's nominal, lower and upper memberships on one input's pieces."""

    nominal: tuple[np.ndarray, np.ndarray]
    lower: tuple[np.ndarray, np.ndarray]
    upper: tuple[np.ndarray, np.ndarray]


def _footprint_ok(term) -> bool:
    """False for a footprint the checks reject (its coverage would only echo that error)."""
    f, s = term.fou, term.shape
    if f.kind in ("sigma", "mean"):
        nominal = getattr(s, f.kind, None)
        return s.kind == "gaussian" and f.lo <= nominal <= f.hi and (f.kind == "mean" or f.lo > 0)
    if f.kind == "width":
        return s.kind in ("triangle", "trapezoid") and 0 < f.lo <= 1 <= f.hi
    if f.kind == "lower":
        return 0 < f.scale <= 1 and all(0 <= g < 1 for g in f.lag)
    return f.kind == "explicit" and evaluable(f.lower) and evaluable(f.upper)


def evaluable(shape) -> bool:
    """True for a membership function whose parameters the kernels accept (not a crisp value)."""
    if shape.kind == "constant" or shape._unchecked:  # unchecked: its problems are already reported
        return False
    try:
        KERNELS[shape.kind](np.zeros(1), **shape.params())
        return True
    except Exception:  # noqa: BLE001  invalid parameters: reported when the node was built
        return False


def _footprint(term):
    """The FOU pair of `term`, or None when it has no (usable) footprint."""
    if term.fou is None or term.fou.kind == "interval" or not _footprint_ok(term):
        return None
    try:
        pair = fou.interval_pair(term)
    except Exception:  # noqa: BLE001  an invalid footprint is reported by the checks; treat the term as T1
        return None
    return pair if all(evaluable(shape) for shape in pair.shapes) else None


def term_cuts(term, lo: float, hi: float) -> list[float]:
    """Every x where a membership of `term` may change between 0, positive and full."""
    cuts = positions(term.shape)
    pair = _footprint(term)
    if pair is not None:
        for shape in pair.shapes:
            cuts += positions(shape)
        for shape, level, top in pair.lag_levels:
            cuts += fou.level_crossings(shape, level, *_window(shape, lo, hi)) + [top]
    return cuts


def _term_truth(term, xs: np.ndarray) -> _TermTruth:
    """A term's truth tables at the representatives `xs`, from the shapes its footprint is made of."""
    nominal = _shape_truth(term.shape, xs)
    pair = _footprint(term)
    if pair is None:
        return _TermTruth(nominal, nominal, nominal)
    kind, shapes = term.fou.kind, pair.shapes
    if kind in ("sigma", "width"):
        return _TermTruth(nominal, _shape_truth(shapes[0], xs), _shape_truth(shapes[1], xs))
    if kind == "mean":
        (p1, f1), (p2, f2) = _shape_truth(shapes[0], xs), _shape_truth(shapes[1], xs)
        return _TermTruth(nominal, (p1 & p2, f1 & f2), _shape_truth(shapes[2], xs))
    if kind == "explicit":
        return _TermTruth(nominal, _shape_truth(shapes[1], xs), _shape_truth(shapes[2], xs))
    # lower scale s lag g: LMF > 0 exactly where UMF > g * height (and where UMF > 0 on a side without lag)
    upper = _shape_truth(term.shape, xs)
    top = pair.lag_levels[0][2]
    lag = np.where(xs < top, term.fou.lag[0], term.fou.lag[1])
    mu = KERNELS[term.shape.kind](xs, **term.shape.params()) / term.shape.height
    positive = np.where(lag > 0, mu - lag > 1e-12, upper[0])
    return _TermTruth(nominal, (positive, upper[1] & (term.fou.scale >= FULL)), upper)


# ---------------------------------------------------------------- antecedents on the grid

_FLIP = {"nominal": "nominal", "lower": "upper", "upper": "lower"}


class _Grid:
    """The cells of one controller: one axis per input, truth tables per (input, term) and mode."""

    def __init__(self, controller: Controller, used: dict[str, set[str]]) -> None:
        self.controller = controller
        self.names = list(controller.input_names)
        self.pieces: dict[str, list[Piece]] = {}
        self.truth: dict[tuple[str, str], _TermTruth] = {}
        for v in controller.inputs:
            terms = [t for t in v.terms if t.name in used.get(v.name, ())]
            cuts = [c for t in terms for c in term_cuts(t, v.lo, v.hi)]
            anywhere = [Piece(v.lo, v.hi, _inside(v.lo, v.hi))]
            self.pieces[v.name] = pieces(cuts, v.lo, v.hi) if terms else anywhere
            xs = np.array([p.x for p in self.pieces[v.name]])
            for t in terms:
                # for a duplicated term name the first term counts, as in Variable.term
                self.truth.setdefault((v.name, t.name), _term_truth(t, xs))
        self.shape = tuple(len(self.pieces[n]) for n in self.names)

    def proposition(self, p: Proposition, mode: str) -> tuple[np.ndarray, np.ndarray]:
        """(positive, full) of `variable is [hedges] term`, shaped to broadcast along its input's axis.

        `any` is 1 (positive and full); a condition on an output is taken as positive and not full
        anywhere (over-stating firing, as every approximation here).
        """
        hedges = p.hedges[: p.hedges.index("any")] if "any" in p.hedges else p.hedges
        negated = hedges.count("not") % 2 == 1  # the other hedges keep 0 at 0 and 1 at 1
        if "any" in p.hedges or p.variable.name not in self.names:
            pos = np.ones([1] * len(self.names), dtype=bool)
            full = pos if "any" in p.hedges else ~pos
            return (~full, ~pos) if negated else (pos, full)
        truth = self.truth[(p.variable.name, p.term.name)]
        pos, full = getattr(truth, _FLIP[mode] if negated else mode)
        if negated:
            pos, full = ~full, ~pos
        axis = self.names.index(p.variable.name)
        view = [1] * len(self.names)
        view[axis] = -1
        return pos.reshape(view), full.reshape(view)

    def expr(self, e, mode: str) -> tuple[np.ndarray, np.ndarray]:
        """(positive, full) of an antecedent in `mode` ('nominal', 'lower' or 'upper') on the grid."""
        if isinstance(e, Proposition):
            return self.proposition(e, mode)
        if isinstance(e, NotExpr):
            pos, full = self.expr(e.operand, _FLIP[mode])
            return ~full, ~pos
        parts = [self.expr(o, mode) for o in e.operands]
        pos = [p for p, _ in parts]
        full = [f for _, f in parts]
        settings = self.controller.settings
        if e.kind == "and":
            if settings.t_norm == "drastic":
                not_full = sum(np.logical_not(f).astype(np.int32) for f in full)
                return _all(pos) & (not_full <= 1), _all(full)
            return _all(pos), _all(full)
        if settings.s_norm == "drastic":
            return _any(pos), _any(full) | (sum(p.astype(np.int32) for p in pos) >= 2)
        return _any(pos), _any(full)


def _all(arrays):
    out = arrays[0]
    for a in arrays[1:]:
        out = out & a
    return out


def _any(arrays):
    out = arrays[0]
    for a in arrays[1:]:
        out = out | a
    return out


def _valid(rule: Rule, controller: Controller) -> bool:
    """True for a rule that can fire: known input variables and terms, weight > 0."""
    for p in rule.propositions():
        var = controller.variable(p.variable.name)
        if var is None or (p.term is None and "any" not in p.hedges):
            return False
        if "any" not in p.hedges and var.term(p.term.name) is None:
            return False
        if any(h not in ("not", "very", "somewhat", "extremely", "seldom", "any") for h in p.hedges):
            return False
    return rule.weight > 0


def _usable(controller: Controller) -> bool:
    """False when some input or its terms cannot be evaluated (already reported as errors)."""
    names = [v.name for v in (*controller.inputs, *controller.outputs)]
    if len(set(names)) != len(names):
        return False
    return all(v.lo <= v.hi and all(evaluable(t.shape) for t in v.terms) for v in controller.inputs)


# ---------------------------------------------------------------- regions


def _boxes(mask: np.ndarray, cap: int) -> tuple[list[tuple[list[int], list[int]]], bool]:
    """Cover the True cells of `mask` by disjoint boxes (greedy, in C order); also says if `cap` was hit."""
    m = mask.copy()
    flat = m.reshape(-1)
    out, start = [], 0
    while start < flat.size:
        i = start + int(np.argmax(flat[start:]))
        if not flat[i]:
            break
        lo = list(np.unravel_index(i, m.shape))
        hi = list(lo)
        for d in reversed(range(m.ndim)):
            while hi[d] + 1 < m.shape[d]:
                probe = tuple(hi[k] + 1 if k == d else slice(lo[k], hi[k] + 1) for k in range(m.ndim))
                if not m[probe].all():
                    break
                hi[d] += 1
        m[tuple(slice(a, b + 1) for a, b in zip(lo, hi, strict=True))] = False
        out.append((lo, hi))
        start = i + 1
        if len(out) >= cap:
            return out, bool(flat[start:].any())
    return out, False


def _region(grid: _Grid, lo: list[int], hi: list[int], kind: str, output: str | None) -> Region:
    """A box of pieces as a region; its example takes an open-interval piece near the middle of each side."""
    bounds, example = {}, {}
    for d, name in enumerate(grid.names):
        ps = grid.pieces[name]
        a, b = lo[d], hi[d]
        intervals = [k for k in range(a, b + 1) if not ps[k].is_point] or [a]
        example[name] = ps[intervals[len(intervals) // 2]].x
        anywhere = a == 0 and b == len(ps) - 1
        bounds[name] = Bound(ps[a].lo, ps[b].hi, ps[a].is_point, ps[b].is_point, anywhere)
    return Region(kind, bounds, example, output)


def analyze(controller: Controller, max_cells: int = MAX_CELLS) -> Coverage:
    """Find the regions of `controller`'s input space where no rule fires (and IT2 upper-only regions)."""
    result = Coverage(controller.name)
    rules = [r for r in controller.rules() if _valid(r, controller)]
    if not controller.inputs or not rules or not _usable(controller):
        result.checked = False
        return result
    used: dict[str, set[str]] = {}
    for r in rules:
        for p in r.propositions():
            if "any" not in p.hedges and p.variable.name in controller.input_names:
                used.setdefault(p.variable.name, set()).add(p.term.name)
    grid = _Grid(controller, used)
    cells = math.prod(grid.shape)
    if cells > max_cells:
        counts = ", ".join(f"{n} {len(grid.pieces[n])}" for n in grid.names)
        result.notes.append(f"coverage of controller '{controller.name}' not checked: {cells:.3g} cells "
                            f"(pieces per input: {counts}) exceed the limit of {max_cells:.3g}")
        result.checked = False
        return result
    result.notes += _approximation_notes(controller, rules)
    # The firings are OR-ed as they come (memory of one grid per output, not one per rule: a 100 x 100
    # table is 10,000 rules on a 200 x 200 grid).
    outputs = controller.output_names
    fired_any = None
    fired_by: dict[str, np.ndarray] = {}
    for r in rules:
        fired = grid.expr(r.antecedent, "nominal")[0]
        fired_any = fired if fired_any is None else fired_any | fired
        if len(outputs) > 1:
            for out in dict.fromkeys(c.variable.name for c in r.consequents):
                if out in outputs:
                    fired_by[out] = fired if out not in fired_by else fired_by[out] | fired
    nothing = ~np.broadcast_to(fired_any, grid.shape)
    _collect(result, grid, nothing, "no-fire", None)
    for out in outputs if len(outputs) > 1 else ():
        if out in fired_by:  # an output no rule assigns is a warning of its own
            _collect(result, grid, ~nothing & ~np.broadcast_to(fired_by[out], grid.shape), "output", out)
    used_terms = [t for v in controller.inputs for t in v.terms if t.name in used.get(v.name, ())]
    if any(_footprint(t) is not None for t in used_terms):
        upper = lower = None
        for r in rules:
            u, lo = grid.expr(r.antecedent, "upper")[0], grid.expr(r.antecedent, "lower")[0]
            upper = u if upper is None else upper | u
            lower = lo if lower is None else lower | lo
        _collect(result, grid, np.broadcast_to(upper & ~lower, grid.shape), "upper-only", None)
    return result


def _collect(result: Coverage, grid: _Grid, mask: np.ndarray, kind: str, output: str | None) -> None:
    """Add the True cells of `mask` to `result` as regions of `kind`."""
    boxes, truncated = _boxes(np.ascontiguousarray(mask), MAX_REGIONS)
    result.regions += [_region(grid, lo, hi, kind, output) for lo, hi in boxes]
    result.truncated |= truncated


def _approximation_notes(controller: Controller, rules: list[Rule]) -> list[str]:
    """Notes for operators whose positivity or fullness needs the values (see the module docstring)."""
    notes = []
    settings = controller.settings
    kinds = {_kinds(r.antecedent, False) for r in rules}
    if settings.t_norm in _APPROX_AND and any("and" in k for k in kinds):
        notes.append(f"coverage of controller '{controller.name}' is approximate: with "
                     f"'and {settings.t_norm}' a conjunction is taken to fire wherever all its operands are "
                     "positive, so holes may be missed")
    if settings.s_norm in _APPROX_OR_FULL and any("or-under-not" in k for k in kinds):
        notes.append(f"coverage of controller '{controller.name}' is approximate: with "
                     f"'or {settings.s_norm}' a disjunction under 'not' is taken as full only where one "
                     "operand is full")
    return notes


def _kinds(e, under_not: bool) -> frozenset[str]:
    """Which operators an antecedent uses ('and', 'or-under-not')."""
    if isinstance(e, Proposition):
        return frozenset()
    if isinstance(e, NotExpr):
        return _kinds(e.operand, True)
    inner = frozenset().union(*(_kinds(o, under_not) for o in e.operands))
    if e.kind == "and":
        return inner | {"and"}
    return inner | ({"or-under-not"} if under_not else set())


def positive_on(shape, lo: float, hi: float) -> bool:
    """True when the T1 `shape` is > 0 somewhere on [lo, hi] (exact, by the same pieces)."""
    xs = np.array([p.x for p in pieces(positions(shape), lo, hi)])
    return bool(_shape_truth(shape, xs)[0].any())
