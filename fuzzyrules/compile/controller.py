"""A compiled controller: T1 or IT2, centre-of-sets or Mamdani centroid, batch-first.

Everything that does not depend on the inputs is done here once: membership callables, the literal
table of the antecedents, the rule -> consequent matrices, consequent centroids (and their IT2
centroid intervals), their sort orders for Karnik-Mendel, and the sampled output universes.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from fuzzyrules.compile.antecedent import Antecedents
from fuzzyrules.compile.fou import consequent_interval, footprint_problem, interval_pair, nominal
from fuzzyrules.compile.inputs import prepare_inputs
from fuzzyrules.compile.operators import S_NORMS, T_NORMS, reduce_norm
from fuzzyrules.errors import CompileError, EvaluationError, error
from fuzzyrules.model.controller import Controller
from fuzzyrules.typereduce import centroid_interval, left_endpoint, right_endpoint

CHUNK_ELEMENTS = 1 << 22
"""Mamdani evaluation works on batch chunks of at most this many (row, term, sample) elements."""


def sample_points(lo: float, hi: float, resolution: int, sampling: str) -> np.ndarray:
    """The points where an output universe is sampled: fuzzylite's midpoints or MATLAB's inclusive grid."""
    if sampling == "inclusive":
        return np.linspace(lo, hi, resolution)
    dx = (hi - lo) / resolution
    return lo + (np.arange(resolution) + 0.5) * dx


@dataclass(frozen=True)
class OutputPlan:
    """The input-independent part of one output's reduction."""

    name: str
    terms: tuple[str, ...]
    rule_term: np.ndarray  # (R,) the term each rule concludes for this output, -1 if none
    rule_order: np.ndarray  # rules concluding this output, grouped by term
    group_starts: np.ndarray  # where each used term's group starts in rule_order
    group_terms: np.ndarray  # the used terms, in group order
    c_lo: np.ndarray  # (K,) consequent centroid interval (T1: c_lo is c_hi)
    c_hi: np.ndarray
    order_lo: np.ndarray  # argsort of c_lo, c_hi (KM needs sorted consequents)
    order_hi: np.ndarray
    x: np.ndarray | None  # (P,) samples of the universe (Mamdani only)
    mf_lo: np.ndarray | None  # (K, P) sampled output memberships (Mamdani only)
    mf_hi: np.ndarray | None
    default: float | None


@dataclass(frozen=True)
class OutputTrace:
    """What one output's reduction did for one input point (see `ControllerEvaluator.explain`).

    `items` are the consequents that fire (upper firing > 0), their firing summed over the rules that
    share them; the switch points are None for T1.
    """

    y_l: float
    y_r: float
    y: float
    items: tuple[tuple[str, float, float, float, float], ...]  # (term, c_lo, c_hi, F_lo, F_hi), ascending c_lo
    switch_left: int | None  # L: the first L items in ascending c_lo take their upper firing for y_l
    switch_right: int | None  # R: the items in ascending c_hi from the R-th on take their upper firing for y_r
    fired: bool


@dataclass(frozen=True)
class Explanation:
    """The trace of one evaluation: memberships, rule firings, reductions."""

    controller: str
    kind: str
    inputs: dict[str, float]
    memberships: dict[str, dict[str, tuple[float, float]]]
    rules: tuple[tuple[int, str, float, float], ...]  # (index, rule text, w_lo, w_hi)
    outputs: dict[str, OutputTrace]


def _refuse_unchecked(controller: Controller) -> None:
    """Raise ValueError naming the first term whose shape or footprint failed validation."""
    for v in (*controller.inputs, *controller.outputs):
        for t in v.terms:
            nodes = [t.shape, t.fou] + ([t.fou.lower, t.fou.upper] if t.fou is not None and t.fou.kind == "explicit" else [])
            if any(node is not None and node._unchecked for node in nodes):
                raise ValueError(f"term '{t.name}' of '{v.name}' is invalid")


class ControllerEvaluator:
    """Evaluates one controller on a batch: `evaluate({name: array}) -> {output: array}`.

    Inputs are arrays of a common (broadcastable) shape, scalars included; outputs have that shape.
    IT2 outputs are (y_l + y_r) / 2 (eq. 15); `evaluate_interval` also gives [y_l, y_r].
    """

    def __init__(self, controller: Controller, kind: str = "t1", *, reducer: str | None = None,
                 fou_scale: float = 1.0, resolution: int | None = None, sampling: str | None = None,
                 clamp: bool = True) -> None:
        if kind not in ("t1", "it2"):
            raise CompileError([error(f"unknown controller type '{kind}' (known: t1, it2)")])
        if fou_scale < 0 or not np.isfinite(fou_scale):
            raise CompileError([error(f"fou_scale must be a finite number >= 0, got {fou_scale}")])
        s = controller.settings
        self.controller = controller
        self.name = controller.name
        self.kind = kind
        self.reducer = reducer or s.reducer
        self.fou_scale = float(fou_scale)
        self.clamp = clamp
        self.defuzzifier = s.defuzzifier
        self.resolution = resolution or s.resolution
        self.sampling = sampling or s.sampling
        self.implication, self.aggregation = s.implication, s.aggregation
        self.inputs = controller.input_names
        self.outputs = controller.output_names
        self.universes = {v.name: (v.lo, v.hi) for v in controller.inputs}
        self.rules = controller.rules()
        self.antecedents = Antecedents.build(self.rules, s.t_norm, s.s_norm)
        self.error_on_no_fire = controller.no_fire.kind == "error"
        # IT2 with no footprint anywhere (or fou_scale 0) reduces exactly as T1: bit-identical outputs.
        has_fou = any(t.fou is not None for v in (*controller.inputs, *controller.outputs) for t in v.terms)
        self.interval = kind == "it2" and has_fou and self.fou_scale > 0
        if self.interval:
            self._check_footprints(controller)
        try:
            _refuse_unchecked(controller)
            self._memberships = self._compile_memberships()
            self._plans = tuple(self._compile_output(v, r) for r, v in enumerate(controller.outputs))
        except (ValueError, KeyError, AttributeError, TypeError) as e:  # a document with errors (read, not load)
            raise CompileError([error(f"controller '{self.name}' has errors and cannot be compiled ({e})",
                                      controller.span, "run `fuzzy check`; compile what fuzzyrules.load "
                                      "returns")]) from None

    # ------------------------------------------------------------ compile time
    def _check_footprints(self, controller: Controller) -> None:
        problems = []
        for v in (*controller.inputs, *controller.outputs):
            for t in v.terms:
                why = footprint_problem(t, self.fou_scale)
                if why:
                    problems.append(error(f"fou_scale {self.fou_scale:g} breaks the footprint of term '{t.name}' of "
                                          f"'{v.name}': {why}", t.span, "use a smaller fou_scale"))
        if problems:
            raise CompileError(problems)

    def _pair(self, term):
        if self.interval:
            pair = interval_pair(term, self.fou_scale)
            return pair.lower, pair.upper
        f = nominal(term.shape)
        return f, None

    def _compile_memberships(self) -> dict[tuple[str, str], tuple]:
        out = {}
        for var, _hedges, term in self.antecedents.literals:
            variable = self.controller.variable(var)
            out[(var, term)] = self._pair(variable.term(term))
        return out

    def _compile_output(self, variable, _index) -> OutputPlan:
        terms = variable.term_names
        rule_term = np.full(len(self.rules), -1, dtype=np.intp)
        for r, rule in enumerate(self.rules):
            for c in rule.consequents:
                if c.variable.name == variable.name:
                    rule_term[r] = terms.index(c.term.name)
        concluding = np.nonzero(rule_term >= 0)[0]
        rule_order = concluding[np.argsort(rule_term[concluding], kind="stable")]
        group_terms, group_starts = np.unique(rule_term[rule_order], return_index=True)
        default = None if self.error_on_no_fire else self.controller.no_fire.value(variable.name)
        x = mf_lo = mf_hi = None
        if self.defuzzifier == "centroid":
            constants = [t.name for t in variable.terms if t.shape.kind == "constant"]
            if constants:
                raise CompileError([error(
                    f"output '{variable.name}' has crisp terms ({', '.join(constants)}): centroid defuzzification "
                    "needs membership functions", variable.span, "use 'defuzzify cos' or give the terms shapes")])
            x = sample_points(variable.lo, variable.hi, self.resolution, self.sampling)
            pairs = [self._pair(t) for t in variable.terms]
            mf_lo = np.array([lo(x) for lo, _ in pairs]).reshape(len(terms), x.size)
            mf_hi = mf_lo if not self.interval else np.array([hi(x) for _, hi in pairs]).reshape(len(terms), x.size)
            c_lo = c_hi = np.zeros(len(terms))
        else:
            c_lo, c_hi = self._centroids(variable)
        return OutputPlan(variable.name, terms, rule_term, rule_order, group_starts, group_terms, c_lo, c_hi,
                          np.argsort(c_lo, kind="stable"), np.argsort(c_hi, kind="stable"), x, mf_lo, mf_hi, default)

    def _centroids(self, variable) -> tuple[np.ndarray, np.ndarray]:
        """Consequent centroids: a crisp term's value (IT2: its interval), a shape's (IT2: interval) centroid."""
        lo, hi = [], []
        x = sample_points(variable.lo, variable.hi, self.resolution, self.sampling)
        for term in variable.terms:
            if term.shape.kind == "constant":
                a, b = consequent_interval(term, self.fou_scale) if self.interval else (term.shape.value,) * 2
            elif self.interval:
                pair = interval_pair(term, self.fou_scale)
                iv = centroid_interval(x, pair.lower(x)[None, :], pair.upper(x)[None, :], self.reducer)
                a, b = float(iv.y_l[0]), float(iv.y_r[0])
            else:
                mu = nominal(term.shape)(x)
                a = b = float(mu @ x / mu.sum()) if mu.sum() > 0 else float("nan")
            lo.append(a)
            hi.append(b)
        c_lo = np.array(lo, dtype=float)
        return c_lo, (c_lo if not self.interval else np.array(hi, dtype=float))

    # ------------------------------------------------------------ evaluation
    def _fire(self, values: dict[str, np.ndarray], n: int):
        memberships = {}
        for key, (lower, upper) in self._memberships.items():
            x = values[key[0]]
            lo = lower(x)
            memberships[key] = (lo, upper(x) if upper is not None else lo)
        lower, upper = self.antecedents.literal_matrix(memberships, n)
        return self.antecedents.fire(lower, upper if self.interval else None), memberships

    @staticmethod
    def _group(plan: OutputPlan, w: np.ndarray) -> np.ndarray:
        """(N, K) firing summed over the rules sharing each consequent (exact for centre of sets).

        `w` is (R, N). A segment sum rather than a matrix product: BLAS would sum in a batch-size
        dependent order, and a batch must give the same bits as its rows evaluated one by one.
        """
        f = np.zeros((len(plan.terms), w.shape[1]))
        if plan.rule_order.size:
            f[plan.group_terms] = np.add.reduceat(w[plan.rule_order], plan.group_starts, axis=0)
        return np.ascontiguousarray(f.T)

    def _reduce(self, plan: OutputPlan, w_lo: np.ndarray, w_hi: np.ndarray):
        """(y_l, y_r, fired) for one output; rows where nothing fired are nan here."""
        if plan.x is not None:
            return self._reduce_centroid(plan, w_lo, w_hi)
        f_lo = self._group(plan, w_lo)
        f_hi = f_lo if w_hi is w_lo else self._group(plan, w_hi)
        fired = f_hi.sum(axis=1) > 0
        if not self.interval:
            with np.errstate(invalid="ignore", divide="ignore"):
                y = (f_lo * plan.c_lo).sum(axis=1) / f_lo.sum(axis=1)
            y = np.where(fired, y, np.nan)
            return y, y, fired, (f_lo, f_hi, None, None)
        o_lo, o_hi = plan.order_lo, plan.order_hi
        left = left_endpoint(plan.c_lo[o_lo], f_lo[:, o_lo], f_hi[:, o_lo], self.reducer)
        right = right_endpoint(plan.c_hi[o_hi], f_lo[:, o_hi], f_hi[:, o_hi], self.reducer)
        return left.y, right.y, fired, (f_lo, f_hi, left.switch, right.switch)

    def _reduce_centroid(self, plan: OutputPlan, w_lo: np.ndarray, w_hi: np.ndarray):
        """Mamdani: implication, aggregation over rules, then the (IT2: interval) centroid of the sampled set."""
        impl, agg = T_NORMS[self.implication], self.aggregation
        used = plan.rule_term >= 0
        term_of = plan.rule_term[used]
        n, k, p = w_lo.shape[1], int(used.sum()), plan.x.size
        chunk = max(1, CHUNK_ELEMENTS // max(1, k * p))
        y_l, y_r = np.full(n, np.nan), np.full(n, np.nan)
        fired = np.zeros(n, dtype=bool)
        for start in range(0, n, chunk):
            rows = slice(start, start + chunk)
            sets = []
            for w, mf in ((w_lo, plan.mf_lo), (w_hi, plan.mf_hi)) if self.interval else ((w_lo, plan.mf_lo),):
                clipped = impl(w[used][:, rows].T[:, :, None], mf[term_of][None, :, :])
                sets.append(reduce_norm(S_NORMS, agg, clipped, axis=1) if k else np.zeros((clipped.shape[0], p)))
            mass = sets[-1].sum(axis=1)
            ok = mass > 0
            fired[rows] = ok
            if self.interval:
                iv = centroid_interval(plan.x, sets[0], sets[1], self.reducer)
                y_l[rows], y_r[rows] = np.where(ok, iv.y_l, np.nan), np.where(ok, iv.y_r, np.nan)
            else:
                with np.errstate(invalid="ignore", divide="ignore"):
                    y_l[rows] = np.where(ok, (sets[0] * plan.x).sum(axis=1) / mass, np.nan)
                y_r[rows] = y_l[rows]
        return y_l, y_r, fired, None

    def _run(self, inputs: Mapping[str, object]):
        values, shape, n = prepare_inputs(inputs, self.inputs, self.universes, self.clamp, self.name)
        (w_lo, w_hi), memberships = self._fire(values, n)
        results = {}
        for plan in self._plans:
            y_l, y_r, fired, detail = self._reduce(plan, w_lo, w_hi)
            if not fired.all():
                y_l, y_r = self._no_fire(plan, y_l, y_r, fired, values)
            results[plan.name] = (y_l, y_r, fired, detail)
        return values, shape, memberships, (w_lo, w_hi), results

    def _no_fire(self, plan: OutputPlan, y_l, y_r, fired, values):
        if plan.default is None:
            row = int(np.argmin(fired))
            where = ", ".join(f"{k}={values[k][row]:g}" for k in self.inputs)
            raise EvaluationError([error(
                f"no rule of controller '{self.name}' fires for output '{plan.name}' at {where}",
                None, "add rules covering this input, or a 'when no rule fires' default")])
        return np.where(fired, y_l, plan.default), np.where(fired, y_r, plan.default)

    def evaluate(self, inputs: Mapping[str, object]) -> dict[str, np.ndarray]:
        """Crisp outputs by name, shaped like the inputs (IT2: (y_l + y_r) / 2)."""
        *_, shape, _m, _w, results = self._run(inputs)
        if not self.interval:
            return {name: r[0].reshape(shape) for name, r in results.items()}
        return {name: (0.5 * (r[0] + r[1])).reshape(shape) for name, r in results.items()}

    def evaluate_interval(self, inputs: Mapping[str, object]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """[y_l, y_r] per output (T1, or IT2 without footprint: y_l == y_r)."""
        *_, shape, _m, _w, results = self._run(inputs)
        return {name: (r[0].reshape(shape), r[1].reshape(shape)) for name, r in results.items()}

    def explain(self, point: Mapping[str, float]) -> Explanation:
        """Memberships, rule firings, consequent items, switch points and [y_l, y_r] for one input point."""
        from fuzzyrules.model.render import render_rule

        values, shape, memberships, (w_lo, w_hi), results = self._run(point)
        if int(np.prod(shape)) != 1:
            raise EvaluationError([error("explain takes one input point (scalars), got a batch")])
        grouped: dict[str, dict[str, tuple[float, float]]] = {}
        for (var, term), (lo, hi) in memberships.items():
            grouped.setdefault(var, {})[term] = (float(lo[0]), float(hi[0]))
        rules = tuple((r, render_rule(rule), float(w_lo[r, 0]), float(w_hi[r, 0])) for r, rule in enumerate(self.rules))
        outputs = {}
        for plan in self._plans:
            y_l, y_r, fired, detail = results[plan.name]
            items, left, right = (), None, None
            if detail is not None:
                f_lo, f_hi, s_l, s_r = detail
                fired_item = f_hi[0] > 0
                items = tuple((plan.terms[k], float(plan.c_lo[k]), float(plan.c_hi[k]), float(f_lo[0, k]),
                               float(f_hi[0, k])) for k in plan.order_lo if fired_item[k])
                if s_l is not None:  # the reducers count over all consequents; the trace over those that fire
                    left = int(fired_item[plan.order_lo][: s_l[0]].sum())
                    right = int(fired_item[plan.order_hi][: s_r[0]].sum())
            yl, yr = float(y_l[0]), float(y_r[0])
            outputs[plan.name] = OutputTrace(yl, yr, 0.5 * (yl + yr), items, left, right, bool(fired[0]))
        return Explanation(self.name, self.kind, {k: float(v[0]) for k, v in values.items()}, grouped, rules, outputs)
