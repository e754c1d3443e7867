"""A compiled controller: T1 or IT2, centre-of-sets or Mamdani centroid, batch-first.

Everything that does not depend on the inputs is done here once: the membership bank, the literal
table of the antecedents, each output's consequent items (the rules sharing a consequent, whose
firing is summed: exact for centre of sets), consequent centroids (and their IT2 centroid intervals)
sorted for Karnik-Mendel, and the sampled output universes.

Centre of sets runs point by point in a compiled kernel (``kernel.py``) when the JIT is available,
else array by array in numpy here; both do the same operations in the same order (same bits).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from fuzzyrules import _jit
from fuzzyrules.compile import fused, kernel, parallel, scalar
from fuzzyrules.compile.antecedent import Antecedents
from fuzzyrules.compile.bank import MembershipBank
from fuzzyrules.model.footprint import consequent_interval, footprint_problem, interval_pair, nominal
from fuzzyrules.checks.controller import it2_problems
from fuzzyrules.checks.features import general_features
from fuzzyrules.compile.general import GeneralEvaluator
from fuzzyrules.compile.inputs import prepare_matrix
from fuzzyrules.compile.operators import S_NORMS, T_NORMS, apply_hedges
from fuzzyrules.shapes.sampling import sample_points
from fuzzyrules.errors import CompileError, EvaluationError, error
from fuzzyrules.model.controller import Controller
from fuzzyrules.compile.outputs import Outputs
from fuzzyrules.typereduce import centroid_interval
from fuzzyrules.typereduce.karnik_mendel import seq_sum
from fuzzyrules.typereduce.block import CODES
from fuzzyrules.typereduce.reduce import endpoint_items

COS_CHUNK = 4096
"""Centre of sets evaluates batches in chunks of this many points."""

CHUNK_ELEMENTS = 1 << 22
"""Mamdani evaluation works on batch chunks of at most this many (row, term, sample) elements."""


@dataclass(frozen=True)
class OutputPlan:
    """The input-independent part of one output's reduction.

    Centre of sets works on *items*: the consequent terms some rule concludes, in ascending ``c_lo``
    (stable), each summing the firing of its rules in rule order.
    """

    name: str
    terms: tuple[str, ...]
    rule_term: np.ndarray  # (R,) the term each rule concludes for this output, -1 if none
    items: np.ndarray  # (M,) term index of each item, ascending c_lo
    item_rules: tuple[np.ndarray, ...]  # the rules of each item, ascending
    c_lo: np.ndarray  # (M,) consequent centroid interval of each item (T1: c_lo is c_hi)
    c_hi: np.ndarray
    perm: np.ndarray  # (M,) items in ascending c_hi (stable): y_r works in this order
    x: np.ndarray | None  # (P,) samples of the universe (Mamdani only)
    mf_lo: np.ndarray | None  # (K, P) sampled output memberships of every term (Mamdani only)
    mf_hi: np.ndarray | None
    default: float | None

    def group(self, w: np.ndarray) -> np.ndarray:
        """(M, N) item firing: each item's rule firing (rows of `w`, (R, N)) summed in rule order."""
        if not self.items.size:
            return np.zeros((0, w.shape[1]))
        f = w[[rules[0] for rules in self.item_rules]]
        for rank in range(1, max(len(rules) for rules in self.item_rules)):
            sel = [i for i, rules in enumerate(self.item_rules) if len(rules) > rank]
            f[sel] += w[[self.item_rules[i][rank] for i in sel]]
        return f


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


def _fold(norm, values: np.ndarray) -> np.ndarray:
    """Aggregate (B, R, P) implied sets over the rules, in rule order: S(S(a0, a1), a2) ..."""
    out = values[:, 0]
    for r in range(1, values.shape[1]):
        out = norm(out, values[:, r])
    return out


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
        self.implication, self.aggregation = s.implication, s.aggregation_or_default
        self.inputs = controller.input_names
        self.outputs = controller.output_names
        # an input that extrapolates has no bounds to clamp to (or to refuse values beyond, clamp=False)
        self.universes = {v.name: (v.lo, v.hi) if v.outside == "clamp" else (-math.inf, math.inf)
                          for v in controller.inputs}
        self.rules = controller.rules()
        self.error_on_no_fire = controller.no_fire.kind == "error"
        self._general = None
        self._point_entry = None  # the compiled one-point path, built by the first `point` call (scalar.py)
        self._packed: np.ndarray | None | bool = False  # fused.pack's program; None without one; False: not yet
        self.point_unsupported: str | None = None
        self.threads: int | None = None
        """Threads for large centre-of-sets batches; None: `parallel.threads()` (FUZZYRULES_THREADS, else the cores)."""
        if self._dispatch_general(controller, kind, resolution, sampling):
            return
        self.antecedents = Antecedents.build(self.rules, s.t_norm, s.s_norm)
        # IT2 with no footprint anywhere (or fou_scale 0) reduces exactly as T1: bit-identical outputs.
        has_fou = any(t.fou is not None for v in (*controller.inputs, *controller.outputs) for t in v.terms)
        self.interval = kind == "it2" and has_fou and self.fou_scale > 0
        if self.interval:
            self._check_footprints(controller)
        try:
            _refuse_unchecked(controller)
            self._compile_literals()
            self._plans = tuple(self._compile_output(v) for v in controller.outputs)
        except (ValueError, KeyError, AttributeError, TypeError) as e:  # a document with errors (read, not load)
            raise CompileError([error(f"controller '{self.name}' has errors and cannot be compiled ({e})",
                                      controller.span, "run `fuzzy check`; compile what fuzzyrules.load "
                                      "returns")]) from None
        self._compile_kernel_tables()

    # ------------------------------------------------------------ compile time
    def _dispatch_general(self, controller: Controller, kind: str, resolution, sampling) -> bool:
        """Compile `controller` for the general path (`general.py`) when it needs it; False for the fast paths.

        IT2 has no general path: what only it supports is refused with located diagnostics.
        """
        features = general_features(controller)
        if not features:
            return False
        if kind == "it2":
            problems = it2_problems(controller)
            raise CompileError(problems or [error(f"interval type-2 evaluation does not support {what}", span,
                                                  "evaluate it as t1") for what, span in features[:1]])
        self.interval = False
        try:
            _refuse_unchecked(controller)
            self._general = GeneralEvaluator(controller, resolution=resolution, sampling=sampling)
        except (ValueError, KeyError, AttributeError, TypeError, IndexError) as e:
            raise CompileError([error(f"controller '{self.name}' has errors and cannot be compiled ({e})",
                                      controller.span, "run `fuzzy check`; compile what fuzzyrules.load "
                                      "returns")]) from None
        return True

    def reset(self) -> None:
        """Forget the state `lock previous` keeps between calls (the outputs' last values); a no-op for a
        controller without `lock previous`."""
        if self._general is not None:
            self._general.reset()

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
        """(lower shape, lower MF, upper shape, upper MF); a shape is None where the MF is not a plain shape."""
        if self.interval:
            pair = interval_pair(term, self.fou_scale)
            return pair.lower_shape, pair.lower, pair.upper_shape, pair.upper
        return term.shape, nominal(term.shape), term.shape, None

    def _compile_literals(self) -> None:
        """The membership bank, each literal's lower/upper row in its output, and the hedged literals."""
        curves, rows = [], {}  # rows[(var, term)] = (lower curve, upper curve)
        for var, _hedges, term in self.antecedents.literals:
            if (var, term) in rows or term is None:  # `any` reads the ones row
                continue
            v = self.inputs.index(var)
            lo_shape, lo_f, hi_shape, hi_f = self._pair(self.controller.variable(var).term(term))
            curves.append((v, lo_shape, lo_f))
            if hi_f is None:
                rows[(var, term)] = (len(curves) - 1,) * 2
            else:
                curves.append((v, hi_shape, hi_f))
                rows[(var, term)] = (len(curves) - 2, len(curves) - 1)
        self._bank = bank = MembershipBank(curves)
        self._term_rows = {key: (int(bank.position[lo]), int(bank.position[hi])) for key, (lo, hi) in rows.items()}
        lit_lo, lit_hi, hedged = [], [], []
        extra = bank.size + 1
        for var, hedges, term in self.antecedents.literals:
            lo, hi = self._term_rows[(var, term)] if term is not None else (bank.ones, bank.ones)
            if hedges:
                hedged.append((hedges, lo, hi))
                lo, hi = extra, (extra + 1 if self.interval else extra)
                extra = hi + 1
            lit_lo.append(lo)
            lit_hi.append(hi)
        self._hedged = tuple(hedged)
        self._extra = extra - (bank.size + 1)
        # literal index -> row, with the padding literal (index n_literals) on the ones row
        self._lit_lo = np.array(lit_lo + [bank.ones], dtype=np.intp)
        self._lit_hi = np.array(lit_hi + [bank.ones], dtype=np.intp)

    def _compile_output(self, variable) -> OutputPlan:
        terms = variable.term_names
        rule_term = np.full(len(self.rules), -1, dtype=np.intp)
        for r, rule in enumerate(self.rules):
            for c in rule.consequents:
                if c.variable.name == variable.name:
                    rule_term[r] = terms.index(c.term.name)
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
            mf_lo = np.array([lo(x) for _, lo, _, _ in pairs]).reshape(len(terms), x.size)
            mf_hi = mf_lo if not self.interval else np.array([hi(x) for *_, hi in pairs]).reshape(len(terms), x.size)
            c_lo = c_hi = np.zeros(len(terms))
        else:
            c_lo, c_hi = self._centroids(variable)
        used = np.unique(rule_term[rule_term >= 0])
        items = used[np.argsort(c_lo[used], kind="stable")]
        item_rules = tuple(np.flatnonzero(rule_term == t) for t in items)
        perm = np.argsort(c_hi[items], kind="stable")
        return OutputPlan(variable.name, terms, rule_term, items, item_rules, c_lo[items], c_hi[items], perm,
                          x, mf_lo, mf_hi, default)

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

    def _compile_kernel_tables(self) -> None:
        """The flat arrays the compiled centre-of-sets kernel reads (see ``kernel.py``)."""
        a = self.antecedents
        self._fused = (not a.general_rules and len(a.conjunction_rules) == a.n_rules and a.n_rules > 0
                       and a.t_norm in kernel.T_NORM_CODES)
        self._conj_lo = np.ascontiguousarray(self._lit_lo[a.conjunction_index])
        self._conj_hi = np.ascontiguousarray(self._lit_hi[a.conjunction_index])
        self._firing_args = (kernel.T_NORM_CODES.get(a.t_norm, -1), a.weights, bool(np.any(a.weights != 1.0)))
        if self.defuzzifier == "centroid":
            return
        plans = self._plans
        sizes = [p.items.size for p in plans]
        self._item_start = np.concatenate([[0], np.cumsum(sizes)]).astype(np.intp)
        rules = [r for p in plans for r in p.item_rules]
        self._rule_start = np.concatenate([[0], np.cumsum([len(r) for r in rules])]).astype(np.intp)
        self._rule_index = np.concatenate(rules + [np.zeros(0, dtype=np.intp)]).astype(np.intp)
        self._c_lo = np.concatenate([p.c_lo for p in plans] + [np.zeros(0)])
        self._c_hi_sorted = np.concatenate([p.c_hi[p.perm] for p in plans] + [np.zeros(0)])
        self._perm = np.concatenate([p.perm for p in plans] + [np.zeros(0, dtype=np.intp)]).astype(np.intp)
        self._method = CODES[self.reducer]
        self._tables = (self.interval, self._method, self._item_start, self._rule_start, self._rule_index,
                        self._c_lo, self._c_hi_sorted, self._perm)
        item_of = kernel.item_of(self._item_start, self._rule_start, self._rule_index, len(self.rules))
        self._fused_args = (self._conj_lo, self._conj_hi, *self._firing_args, *self._tables, item_of)

    # ------------------------------------------------------------ evaluation
    def _memberships(self, xs: np.ndarray) -> np.ndarray:
        """(rows, N) membership rows of inputs `xs` (V, N): the bank's, then the hedged literals'."""
        rows = self._bank.evaluate(xs, self._extra)
        extra = self._bank.size + 1
        for hedges, lo, hi in self._hedged:
            h_lo, h_hi = apply_hedges(hedges, rows[lo], rows[hi])
            rows[extra] = h_lo
            if self.interval:
                rows[extra + 1] = h_hi
            extra += 2 if self.interval else 1
        return rows

    def _fire(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(R, N) lower and upper rule firing (T1: the same array twice)."""
        lower = rows[self._lit_lo]
        return self.antecedents.fire(lower, rows[self._lit_hi] if self.interval else None)

    def _cos_numpy(self, w_lo: np.ndarray, w_hi: np.ndarray, plan: OutputPlan):
        """(y_l, y_r, fired, (f_lo, f_hi, left, right)) of one output, array by array (the kernel's twin)."""
        f_lo = plan.group(w_lo)
        f_hi = f_lo if w_hi is w_lo else plan.group(w_hi)
        n = w_lo.shape[1]
        if not plan.items.size:
            nan = np.full(n, np.nan)
            return nan, nan, np.zeros(n, dtype=bool), (f_lo, f_hi, None, None)
        total = seq_sum(f_hi)
        fired = total > 0
        if not self.interval:
            with np.errstate(invalid="ignore", divide="ignore"):
                y = seq_sum(f_lo * plan.c_lo[:, None]) / total
            y = np.where(fired, y, np.nan)
            return y, y, fired, (f_lo, f_hi, None, None)
        left = endpoint_items(plan.c_lo, f_lo, f_hi, self.reducer, False)
        right = endpoint_items(plan.c_hi[plan.perm], f_lo[plan.perm], f_hi[plan.perm], self.reducer, True)
        return left.y, right.y, fired, (f_lo, f_hi, left.switch, right.switch)

    def _cos(self, rows: np.ndarray, y: np.ndarray, fired: np.ndarray) -> None:
        """Centre of sets: y_l, y_r (y[0], y[1], each (O, N)) and fired (O, N) of every output, written
        into the given arrays (views of the whole batch's, so that chunks need no concatenation)."""
        if not _jit.ENABLED:
            w_lo, w_hi = self._fire(rows)
            for o, plan in enumerate(self._plans):
                y[0, o], y[1, o], fired[o] = self._cos_numpy(w_lo, w_hi, plan)[:3]
            return
        if self._fused:
            kernel.cos_from_literals(rows, *self._fused_args, y[0], y[1], fired)
        else:
            w_lo, w_hi = self._fire(rows)
            kernel.cos_from_firing(w_lo, w_hi, *self._tables, y[0], y[1], fired)

    def _reduce_centroid(self, plan: OutputPlan, w_lo: np.ndarray, w_hi: np.ndarray):
        """Mamdani: implication, aggregation over rules, then the (IT2: interval) centroid of the sampled set.

        The centroid's sums run in x order (the compiled kernel's order, so both give the same bits).
        """
        used = plan.rule_term >= 0
        term_of = plan.rule_term[used]
        n, k, p = w_lo.shape[1], int(used.sum()), plan.x.size
        if (_jit.ENABLED and not self.interval and k and self.implication in kernel.IMPLICATION_CODES
                and self.aggregation in kernel.AGGREGATION_CODES):
            y, fired = np.empty(n), np.empty(n, dtype=bool)
            kernel.centroid_t1(np.ascontiguousarray(w_lo[used]), term_of, plan.mf_lo, plan.x,
                               kernel.IMPLICATION_CODES[self.implication], kernel.AGGREGATION_CODES[self.aggregation],
                               y, fired)
            return y, y, fired
        impl, agg = T_NORMS[self.implication], self.aggregation
        chunk = max(1, CHUNK_ELEMENTS // max(1, k * p))
        y_l, y_r = np.full(n, np.nan), np.full(n, np.nan)
        fired = np.zeros(n, dtype=bool)
        in_order = lambda a: np.cumsum(a, axis=1)[:, -1]  # noqa: E731  (strictly left to right)
        for start in range(0, n, chunk):
            rows = slice(start, start + chunk)
            sets = []
            for w, mf in ((w_lo, plan.mf_lo), (w_hi, plan.mf_hi)) if self.interval else ((w_lo, plan.mf_lo),):
                clipped = impl(w[used][:, rows].T[:, :, None], mf[term_of][None, :, :])
                sets.append(_fold(S_NORMS[agg], clipped) if k else np.zeros((clipped.shape[0], p)))
            mass = in_order(sets[-1])
            ok = mass > 0
            fired[rows] = ok
            if self.interval:  # an aggregation that rounds the lower set above the upper one: keep the order
                iv = centroid_interval(plan.x, np.minimum(sets[0], sets[1]), sets[1], self.reducer)
                y_l[rows], y_r[rows] = np.where(ok, iv.y_l, np.nan), np.where(ok, iv.y_r, np.nan)
            else:
                with np.errstate(invalid="ignore", divide="ignore"):
                    y_l[rows] = np.where(ok, in_order(sets[0] * plan.x) / mass, np.nan)
                y_r[rows] = y_l[rows]
        return y_l, y_r, fired

    def _run(self, inputs: Mapping[str, object]):
        """(xs, shape, y_l, y_r) with the no-fire policy applied: xs (inputs, N) are the clamped inputs,
        y_l, y_r (outputs, N)."""
        xs, shape, n = prepare_matrix(inputs, self.inputs, self.universes, self.clamp, self.name)
        if self._general is not None:
            y, _, _ = self._general.run(xs)
            return xs, shape, y, y
        if self.defuzzifier == "centroid":
            w_lo, w_hi = self._fire(self._memberships(xs))
            y_l, y_r, fired = (np.array(part).reshape(len(self._plans), n) for part in
                               zip(*(self._reduce_centroid(plan, w_lo, w_hi) for plan in self._plans)))
        else:  # chunks keep the membership rows in cache; every point is computed the same way
            y, fired = np.empty((2, len(self._plans), n)), np.empty((len(self._plans), n), dtype=bool)
            table = self._program()
            if table is not None:  # chunks in GIL-free calls (fused.py), shared out among `threads` threads
                xs, count = np.ascontiguousarray(xs), parallel.threads() if self.threads is None else self.threads
                if n <= COS_CHUNK or count <= 1:
                    fused.cos_chunk(table, xs, 0, n, y[0], y[1], fired)
                else:
                    counter, chunks = np.zeros(2, dtype=np.int64), -(-n // COS_CHUNK)
                    parallel.run_shared(lambda: fused.cos_shared(table, xs, n, COS_CHUNK, counter, y[0], y[1],
                                                                 fired), min(count, chunks),
                                        lambda: counter[1] >= chunks)
            elif n <= COS_CHUNK:
                self._cos(self._memberships(xs), y, fired)
            else:  # the chunks on `threads` threads (parallel.py): the same chunks, the same bits, whatever the count
                parallel.run_chunks(n, COS_CHUNK, lambda part: self._cos(self._memberships(np.ascontiguousarray(
                    xs[:, part])), y[:, :, part], fired[:, part]), self.threads)
            y_l, y_r = y[0], y[1]
        if not fired.all():
            values = dict(zip(self.inputs, xs))
            for o, plan in enumerate(self._plans):
                if not fired[o].all():
                    y_l[o], y_r[o] = self._no_fire(plan, y_l[o], y_r[o], fired[o], values)
        return xs, shape, y_l, y_r

    def _program(self) -> np.ndarray | None:
        """The packed program of the fused batch kernel and the compiled point (`fused.pack`), None when
        `fused.supported` says this controller has none; built on first use."""
        if self._packed is False:
            self._packed = fused.pack(self) if fused.supported(self) is None else None
        return self._packed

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
        if self._point_entry is not None:  # one point of plain numbers, once `point` has compiled its path
            fast = scalar.evaluate_point(self._point_entry, inputs, self.inputs, self.outputs)
            if fast is not None:
                return fast
        _, shape, y_l, y_r = self._run(inputs)
        y = y_l if not self.interval else 0.5 * (y_l + y_r)
        return Outputs({name: y[o].reshape(shape) for o, name in enumerate(self.outputs)})

    def point(self, *values: float) -> tuple[float, ...]:
        """The crisp outputs (in the order of `outputs`) at one point: the inputs' values as floats, in the order
        of `inputs`. The same numbers as `evaluate`, bit for bit, in one compiled call.

        The first call compiles the controller's one-point path (cached on disk); a controller or a point that
        path does not cover goes through `evaluate` (`point_unsupported` says why, None when covered).
        `evaluate` of plain numbers takes the compiled path too, once it is built.
        """
        self.point, self._point_entry, self.point_unsupported = scalar.point_function(self)
        return self.point(*values)

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state.pop("point", None)  # compiled code: built again on first use
        state["_point_entry"] = None
        return state

    def evaluate_interval(self, inputs: Mapping[str, object]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """[y_l, y_r] per output (T1, or IT2 without footprint: y_l == y_r)."""
        _, shape, y_l, y_r = self._run(inputs)
        return Outputs({name: (y_l[o].reshape(shape), y_r[o].reshape(shape)) for o, name in enumerate(self.outputs)})

    def explain(self, point: Mapping[str, float]) -> Explanation:
        """Memberships, rule firings, consequent items, switch points and [y_l, y_r] for one input point."""
        from fuzzyrules.model.render import render_rule

        if self._general is not None:
            return self._explain_general(point, render_rule)
        xs, shape, y_ls, y_rs = self._run(point)
        if int(np.prod(shape)) != 1:
            raise EvaluationError([error("explain takes one input point (scalars), got a batch")])
        rows = self._memberships(xs if self.inputs else np.zeros((0, 1)))
        w_lo, w_hi = self._fire(rows)
        grouped: dict[str, dict[str, tuple[float, float]]] = {}
        for (var, term), (lo, hi) in self._term_rows.items():
            grouped.setdefault(var, {})[term] = (float(rows[lo, 0]), float(rows[hi, 0]))
        rules = tuple((r, render_rule(rule), float(w_lo[r, 0]), float(w_hi[r, 0])) for r, rule in enumerate(self.rules))
        outputs = {}
        for o, plan in enumerate(self._plans):
            y_l, y_r = y_ls[o], y_rs[o]
            fired = bool(np.any(w_hi[plan.rule_term >= 0, 0] > 0)) if plan.x is None else bool(np.isfinite(y_l[0]))
            items, left, right = (), None, None
            if plan.x is None:
                _, _, fired_row, (f_lo, f_hi, s_l, s_r) = self._cos_numpy(w_lo, w_hi, plan)
                fired = bool(fired_row[0])
                firing = f_hi[:, 0] > 0
                items = tuple((plan.terms[t], float(plan.c_lo[i]), float(plan.c_hi[i]), float(f_lo[i, 0]),
                               float(f_hi[i, 0])) for i, t in enumerate(plan.items) if firing[i])
                if s_l is not None and fired:  # the reducers count over all items; the trace over those that fire
                    left = int(firing[: s_l[0]].sum())
                    right = int(firing[plan.perm][: s_r[0]].sum())
            yl, yr = float(y_l[0]), float(y_r[0])
            outputs[plan.name] = OutputTrace(yl, yr, 0.5 * (yl + yr), items, left, right, fired)
        grouped_inputs = {k: float(v[0]) for k, v in zip(self.inputs, xs)}
        return Explanation(self.name, self.kind, grouped_inputs, grouped, rules, outputs)

    def _explain_general(self, point: Mapping[str, float], render_rule) -> Explanation:
        """`explain` on the general path: memberships, activation degrees, each output's grouped terms
        (term, value, value, W, W) with W > 0; lock previous is not advanced."""
        xs, shape, _ = prepare_matrix(point, self.inputs, self.universes, self.clamp, self.name)
        if int(np.prod(shape)) != 1:
            raise EvaluationError([error("explain takes one input point (scalars), got a batch")])
        y, fired, trace = self._general.run(xs, keep_state=True)
        memberships = {var: {t: (float(mu[0]), float(mu[0])) for t, mu in terms.items()}
                       for var, terms in trace.memberships.items()}
        rules = tuple((r, render_rule(rule), float(trace.degrees[r, 0]), float(trace.degrees[r, 0]))
                      for r, rule in enumerate(self.rules))
        outputs = {}
        for o, name in enumerate(self.outputs):
            v = float(y[o, 0])
            items = tuple((t, z, z, w, w) for t, z, w in trace.groups[name])
            outputs[name] = OutputTrace(v, v, v, items, None, None, bool(fired[o, 0]))
        inputs = {k: float(xs[i, 0]) for i, k in enumerate(self.inputs)}
        return Explanation(self.name, self.kind, inputs, memberships, rules, outputs)
