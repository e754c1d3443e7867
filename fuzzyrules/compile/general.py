"""The general T1 path: every feature of the language, with fuzzylite's semantics, batch-first.

`ControllerEvaluator` sends a controller here when it uses something its fast paths do not (see
`fuzzyrules.checks.features`). One evaluation of N points follows fuzzylite's `Engine.process`:

1. The rule blocks in source order (a table is a block with the controller's operators). A rule's
   activation degree is w_r = weight_r * A_r, A_r its antecedent under the block's t-norm / s-norm. The
   block's activation method decides which rules are *triggered* (and, for `proportional`, rescales w);
   a triggered rule appends (term, h(w_r), implication) to the *activated list* of every output it
   concludes, h the hedges of that consequent (none: h(w) = w).
   A proposition on an output reads that output term's grouped degree over the list so far (chained
   outputs), so rule order matters there.
2. The outputs in declaration order, each with its own settings (`Settings.for_output`):

   integral (P samples x_p, `sampling`):  mu(x_p) = S_i T_i(w_i, mu_{t_i}(x_p)) over the list (S the
   aggregation, T_i the rule's implication), then
       centroid    y = sum_p x_p mu_p / sum_p mu_p
       bisector    the mean of the x_p minimising |C_p / C_P - 1/2|, C_p = sum_{q <= p} mu_q
       som / mom / lom   min / mean / max of the x_p with mu_p = max mu > 0 (exact ties, as fuzzylite)
   weighted: the list grouped by term, W_t = S over its entries (S the stated aggregation, else the plain
   sum: each rule on its own), z_t the term's value (constant; linear c0 + sum c_i x_i; formula; a shape's
   centroid; tsukamoto: the x where the monotonic shape reaches W_t), then
       cos, tsukamoto                y = sum_t W_t z_t / sum_t W_t
       weighted_sum, tsukamoto_sum   y = sum_t W_t z_t
   Both give nan where nothing fired (sum_t W_t = 0).

   Then, as fuzzylite's `OutputVariable.defuzzify`: `lock previous` replaces a nan by the last non-nan
   value before it in the batch, else the previous call's last committed value; the `when no rule fires`
   default replaces the remaining nans (a nan default keeps them; `error` raises where no rule fired);
   `lock range` clips to the universe. A formula sees the inputs and the committed values of the outputs
   declared before its own.

`lock previous` is the only state: `GeneralEvaluator.previous` holds each output's last committed value
(nan at first); `reset()` forgets it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from fuzzyrules.compile.antecedent import degree, hedged
from fuzzyrules.model.footprint import nominal
from fuzzyrules.compile.operators import S_NORMS, T_NORMS
from fuzzyrules.shapes.sampling import sample_points
from fuzzyrules.errors import EvaluationError, error
from fuzzyrules.model.controller import INTEGRAL_DEFUZZIFIERS, Controller
from fuzzyrules.model.rules import Activation, Proposition, Rule, RulesBlock

CHUNK_ELEMENTS = 1 << 22
"""Integral defuzzification works on batch chunks of at most this many (point, sample) elements."""

WEIGHTED = ("cos", "weighted_sum", "tsukamoto", "tsukamoto_sum")
_COMPARE = {"lt": np.less, "le": np.less_equal, "eq": np.equal, "ne": np.not_equal, "ge": np.greater_equal,
            "gt": np.greater}


# ---------------------------------------------------------------- compiled plans


@dataclass(frozen=True)
class _RulePlan:
    index: int  # in Controller.rules()
    rule: Rule
    consequents: tuple[tuple[int, int, tuple[str, ...]], ...]  # (output, term, hedges)
    implication: str


@dataclass(frozen=True)
class _BlockPlan:
    rules: tuple[_RulePlan, ...]
    t_norm: str
    s_norm: str
    activation: Activation


@dataclass(frozen=True)
class _OutputPlan:
    name: str
    lo: float
    hi: float
    terms: tuple  # the terms' shapes
    defuzzifier: str
    aggregation: str | None  # integral: the S aggregating the implied sets; weighted: grouping, None = sum
    x: np.ndarray | None  # (P,) samples (integral)
    mf: np.ndarray | None  # (K, P) sampled term memberships (integral)
    centroids: np.ndarray | None  # (K,) centroids of shape terms (cos), nan for value terms
    formulas: dict[int, object]  # term index -> parsed formula
    lock_previous: bool
    lock_range: bool
    default: float | None  # None: `when no rule fires: error`


@dataclass
class _Activated:
    """One output's activated list during an evaluation: (term, degree, present) in trigger order;
    `present` is False where fuzzylite would not have appended the entry (a rule not triggered)."""

    entries: list[tuple[int, np.ndarray, np.ndarray, str]] = field(default_factory=list)

    def grouped(self, term: int, aggregation: str | None) -> tuple[np.ndarray, np.ndarray] | None:
        """(W, present) of one term: its entries' degrees folded with `aggregation` (None: summed)."""
        norm = S_NORMS[aggregation or "sum"]
        w = present = None
        for t, d, p, _ in self.entries:
            if t != term:
                continue
            # as fuzzylite's grouping: a term's first entry is its degree, the later ones fold in; an absent
            # entry is skipped (0 is not the identity of a bounded sum of degrees above 1)
            if w is None:
                w, present = d, p
            else:
                w, present = np.where(p, np.where(present, norm(w, d), d), w), present | p
        return None if w is None else (w, present)


@dataclass(frozen=True)
class Trace:
    """What one evaluation did (see `ControllerEvaluator.explain`)."""

    memberships: dict[str, dict[str, float]]
    degrees: np.ndarray  # (R, N) activation degrees (proportional: normalised)
    groups: dict[str, tuple[tuple[str, float, float], ...]]  # output -> (term, z, W) with W > 0
    fired: np.ndarray  # (O, N)


class GeneralEvaluator:
    """The general T1 evaluation of one controller: `run(xs)` -> (y (O, N), fired (O, N)).

    `previous` holds the state of `lock previous` (each output's last committed value, nan at first);
    it advances with every `run` and `reset()` clears it.
    """

    def __init__(self, controller: Controller, *, resolution: int | None = None, sampling: str | None = None,
                 name: str | None = None) -> None:
        self.controller = controller
        self.name = name or controller.name
        self.inputs = controller.input_names
        self.outputs = controller.output_names
        self._index = {v: i for i, v in enumerate(self.outputs)}
        self._rules = controller.rules()
        self._input_terms = {(v.name, t.name): t.shape for v in controller.inputs for t in reversed(v.terms)}
        self._input_formulas = {key: _parse(shape) for key, shape in self._input_terms.items()
                                if shape.kind == "formula"}
        self._outputs = tuple(self._output_plan(v, resolution, sampling) for v in controller.outputs)
        self._blocks = self._block_plans()
        self.previous = np.full(len(self.outputs), np.nan)

    def reset(self) -> None:
        """Forget the `lock previous` state (as a fresh evaluator)."""
        self.previous = np.full(len(self.outputs), np.nan)

    # ------------------------------------------------------------ compile time
    def _block_plans(self) -> tuple[_BlockPlan, ...]:
        s, c = self.controller.settings, self.controller
        plans, start = [], 0
        for source in c.body:
            count = len(source.rules) if isinstance(source, RulesBlock) else len(source.rules())
            own = source if isinstance(source, RulesBlock) else None
            implication = (own.implication if own is not None and own.implication else None) or s.implication
            rules = []
            for r in range(start, start + count):
                rule = self._rules[r]
                pairs = []
                for a in rule.consequents:
                    o = self._index[a.variable.name]
                    pairs.append((o, _term_index(c.outputs[o], a.term.name), a.hedges))
                rules.append(_RulePlan(r, rule, tuple(pairs), implication))
            plans.append(_BlockPlan(
                tuple(rules), (own.t_norm if own is not None and own.t_norm else None) or s.t_norm,
                (own.s_norm if own is not None and own.s_norm else None) or s.s_norm,
                (own.activation if own is not None and own.activation is not None else None) or s.activation))
            start += count
        return tuple(plans)

    def _output_plan(self, v, resolution: int | None, sampling: str | None) -> _OutputPlan:
        c = self.controller
        o = c.settings.for_output(v)
        res, smp = resolution or o.resolution, sampling or o.sampling
        shapes = tuple(t.shape for t in v.terms)
        x = mf = centroids = None
        if o.defuzzifier in INTEGRAL_DEFUZZIFIERS:
            x = sample_points(v.lo, v.hi, res, smp)
            mf = np.array([_sampled(shape, x) for shape in shapes]).reshape(len(shapes), x.size)
        elif o.defuzzifier == "cos":
            xs = sample_points(v.lo, v.hi, res, smp)
            centroids = np.full(len(shapes), np.nan)
            for k, shape in enumerate(shapes):
                if shape.kind not in ("constant", "linear", "formula"):
                    mu = _sampled(shape, xs)
                    centroids[k] = float(mu @ xs / mu.sum()) if mu.sum() > 0 else np.nan
        formulas = {k: _parse(shape) for k, shape in enumerate(shapes) if shape.kind == "formula"}
        default = None if c.no_fire.kind == "error" else c.no_fire.value(v.name)
        return _OutputPlan(v.name, v.lo, v.hi, shapes, o.defuzzifier, o.aggregation_or_default, x, mf, centroids,
                           formulas, v.lock_previous, v.lock_range, default)

    # ------------------------------------------------------------ evaluation
    def run(self, xs: np.ndarray, *, keep_state: bool = False) -> tuple[np.ndarray, np.ndarray, Trace]:
        """Outputs (O, N), where some rule fired (O, N), and the trace, for inputs `xs` (V, N).

        `keep_state` leaves `previous` as it was (explain must not advance lock previous).
        """
        n = xs.shape[1]
        env: dict[str, np.ndarray] = dict(zip(self.inputs, xs))
        cache: dict[tuple[str, str], np.ndarray] = {}
        fuzzy = [_Activated() for _ in self.outputs]
        degrees = np.zeros((len(self._rules), n))
        fired = np.zeros((len(self.outputs), n), dtype=bool)

        def membership(var: str, term: str) -> np.ndarray:
            key = (var, term)
            if key not in cache:
                shape = self._input_terms[key]
                if key in self._input_formulas:
                    cache[key] = _formula(self._input_formulas[key], {**env, "x": env[var]}, n)
                else:
                    cache[key] = nominal(shape)(env[var])
            return cache[key]

        def proposition(p: Proposition) -> np.ndarray:
            if "any" in p.hedges:
                return np.broadcast_to(hedged(p.hedges, None), (n,))
            o = self._index.get(p.variable.name)
            if o is None:
                mu = membership(p.variable.name, p.term.name)
            else:  # a chained output: the term's degree over the rules triggered so far
                plan = self._outputs[o]
                got = fuzzy[o].grouped(_term_index(self.controller.outputs[o], p.term.name), plan.aggregation)
                mu = got[0] if got is not None else np.zeros(n)
            return hedged(p.hedges, mu) if p.hedges else mu

        for block in self._blocks:
            self._activate(block, proposition, fuzzy, degrees, fired, n)
        y = np.empty((len(self.outputs), n))
        groups = {}
        for o, plan in enumerate(self._outputs):
            y[o], groups[plan.name] = self._defuzzify(plan, fuzzy[o], env, n)
            if plan.defuzzifier in INTEGRAL_DEFUZZIFIERS:
                # a rule that fired on a term 0 at every sample adds nothing: an empty set is no firing
                # (the fast path's `den > 0`), so that the no-fire policy, not a silent nan, applies there
                fired[o] &= ~np.isnan(y[o])
            y[o] = self._commit(o, plan, y[o], fired[o], env)
            env[plan.name] = y[o]
        if not keep_state and n:
            self.previous = y[:, -1].copy()
        memberships: dict[str, dict[str, float]] = {}
        for (var, term), mu in cache.items():
            memberships.setdefault(var, {})[term] = mu
        return y, fired, Trace(memberships, degrees, groups, fired)

    def _activate(self, block: _BlockPlan, proposition: Callable, fuzzy: list[_Activated], degrees: np.ndarray,
                  fired: np.ndarray, n: int) -> None:
        """Decide the triggered rules of one block and append them to the outputs' activated lists.

        As fuzzylite's activation methods: general, first, last and threshold compute and trigger rule by
        rule (last from the end), so a chained proposition sees the rules triggered before; highest,
        lowest and proportional compute every rule of the block first.
        """
        act, kind = block.activation, block.activation.kind

        def compute(plan: _RulePlan) -> np.ndarray:
            w = plan.rule.weight * degree(plan.rule.antecedent, proposition, block.t_norm, block.s_norm)
            w = np.broadcast_to(np.asarray(w, dtype=float), (n,))
            degrees[plan.index] = w
            return w

        def trigger(plan: _RulePlan, w: np.ndarray, present: np.ndarray) -> None:
            for o, t, hedges in plan.consequents:
                # a consequent's hedges modify the rule's degree for its output; then, as fuzzylite's
                # Activated, a nan degree counts as 0 and +inf as 1
                wc = hedged(hedges, w) if hedges else w
                wc = np.where(present, np.nan_to_num(wc, nan=0.0, neginf=0.0, posinf=1.0), 0.0)
                fuzzy[o].entries.append((t, wc, present, plan.implication))
                fired[o] |= wc > 0

        everywhere = np.ones(n, dtype=bool)
        if kind in ("general", "threshold"):
            for plan in block.rules:
                w = compute(plan)
                trigger(plan, w, everywhere if kind == "general" else _COMPARE[act.comparison](w, act.threshold))
        elif kind in ("first", "last"):
            count = np.zeros(n, dtype=np.intp)
            for plan in (block.rules if kind == "first" else reversed(block.rules)):
                w = compute(plan)
                take = (count < act.rules) & (w > 0.0) & (w >= act.threshold)
                count += take
                trigger(plan, w, take)
        else:
            ws = np.array([compute(plan) for plan in block.rules]).reshape(len(block.rules), n)
            positive = ws > 0.0
            if kind == "proportional":
                total = np.where(positive, ws, 0.0).sum(axis=0)
                with np.errstate(invalid="ignore", divide="ignore"):
                    ws = np.where(positive, ws / total, ws)
                for plan, w, take in zip(block.rules, ws, positive):
                    degrees[plan.index] = w
                    trigger(plan, w, take)
                return
            # highest / lowest: rank among the positive degrees, ties by rule order (a stable sort), and
            # trigger in rank order, as fuzzylite pops its heap (the order of the activated list matters to
            # the aggregation's rounding)
            key = np.where(positive, -ws if kind == "highest" else ws, np.inf)
            order = np.argsort(key, axis=0, kind="stable")
            rank = np.empty_like(order)
            np.put_along_axis(rank, order, np.arange(len(block.rules))[:, None], axis=0)
            taken = positive & (rank < act.rules)
            for k in range(min(act.rules, len(block.rules))):
                for plan, w, at in zip(block.rules, ws, taken & (rank == k)):
                    if at.any():
                        trigger(plan, w, at)

    def _defuzzify(self, plan: _OutputPlan, fuzzy: _Activated, env: dict, n: int):
        """(y (N,), the trace's groups) of one output (see the module docstring)."""
        if plan.defuzzifier in INTEGRAL_DEFUZZIFIERS:
            return self._integral(plan, fuzzy, n), ()
        num, den = np.zeros(n), np.zeros(n)
        present_any = np.zeros(n, dtype=bool)
        groups = []
        for t in dict.fromkeys(e[0] for e in fuzzy.entries):
            w, present = fuzzy.grouped(t, plan.aggregation)
            z = self._value(plan, t, w, env, n)
            # an entry fuzzylite appended counts even at w = 0 (0 * nan is nan there, as in fuzzylite)
            num = num + np.where(present, w * z, 0.0)
            den = den + w
            present_any |= present
            if n == 1 and w[0] > 0:
                groups.append((_name(self.controller, plan.name, t), float(z[0]), float(w[0])))
        with np.errstate(invalid="ignore", divide="ignore"):
            y = num / den if plan.defuzzifier in ("cos", "tsukamoto") else np.where(den == 0.0, np.nan, num)
        return np.where(present_any, y, np.nan), tuple(groups)

    def _value(self, plan: _OutputPlan, t: int, w: np.ndarray, env: dict, n: int) -> np.ndarray:
        """z_t (N,): the value of consequent term t (tsukamoto: where it reaches w)."""
        shape = plan.terms[t]
        if shape.kind == "constant":
            return np.full(n, shape.value)
        if shape.kind == "linear":
            z = np.full(n, shape.constant)
            for coefficient in shape.coefficients:
                z = z + coefficient.value * env[coefficient.variable.name]
            return z
        if shape.kind == "formula":
            return _formula(plan.formulas[t], env, n)
        if plan.defuzzifier.startswith("tsukamoto"):
            from fuzzyrules.compile.tsukamoto import inverse

            return np.broadcast_to(np.asarray(inverse(shape.kind, shape.params(), w), dtype=float), (n,))
        return np.full(n, plan.centroids[t])

    def _integral(self, plan: _OutputPlan, fuzzy: _Activated, n: int) -> np.ndarray:
        """Implication, aggregation over the activated list, then the sampled defuzzifier, by chunks."""
        y = np.full(n, np.nan)
        if not fuzzy.entries:
            return y
        p, agg = plan.x.size, S_NORMS[plan.aggregation]
        chunk = max(1, CHUNK_ELEMENTS // max(1, p))
        for start in range(0, n, chunk):
            rows = slice(start, start + chunk)
            mu = np.zeros((min(n, start + chunk) - start, p))
            for t, w, present, implication in fuzzy.entries:
                # fuzzylite's Aggregated: mu = S(..S(S(0, a_1), a_2).., a_k) over the entries it appended
                implied = agg(mu, T_NORMS[implication](w[rows, None], plan.mf[t][None, :]))
                mu = implied if present.all() else np.where(present[rows, None], implied, mu)
            y[rows] = _sampled_defuzzifier(plan.defuzzifier, plan.x, mu)
        return y

    def _commit(self, o: int, plan: _OutputPlan, y: np.ndarray, fired: np.ndarray, env: dict) -> np.ndarray:
        """Lock previous, the no-fire policy, lock range (fuzzylite's order)."""
        if plan.lock_previous:
            y = _hold(y, self.previous[o])
        missing = np.isnan(y)
        if missing.any():
            if plan.default is None:
                bad = missing & ~fired
                if bad.any():
                    row = int(np.argmax(bad))
                    where = ", ".join(f"{k}={env[k][row]:g}" for k in self.inputs)
                    raise EvaluationError([error(
                        f"no rule of controller '{self.name}' fires for output '{plan.name}' at {where}", None,
                        "add rules covering this input, or a 'when no rule fires' default")])
            elif not np.isnan(plan.default):
                y = np.where(missing, plan.default, y)
        return np.clip(y, plan.lo, plan.hi) if plan.lock_range else y


# ---------------------------------------------------------------- helpers


def _sampled_defuzzifier(kind: str, x: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """(B,) defuzzified values of B sampled sets mu (B, P) at the samples x (P,); nan for an empty set."""
    with np.errstate(invalid="ignore", divide="ignore"):
        if kind == "centroid":
            return (mu * x).sum(axis=1) / mu.sum(axis=1)
        if kind == "bisector":
            area = np.nancumsum(mu, axis=1)
            gap = np.abs(area / area[:, -1:] - 0.5)  # nan for an empty set
            ties = gap == gap.min(axis=1, keepdims=True)
            return _mean_where(ties, x)
        top = (mu > 0) & (mu == mu.max(axis=1, keepdims=True))
    if kind == "mom":
        return _mean_where(top, x)
    picked = np.where(top, x, np.inf if kind == "som" else -np.inf)
    out = picked.min(axis=1) if kind == "som" else picked.max(axis=1)
    return np.where(top.any(axis=1), out, np.nan)


def _mean_where(mask: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Mean of x over each row's mask, nan for an empty row."""
    count = mask.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, np.where(mask, x, 0.0).sum(axis=1) / count, np.nan)


def _hold(y: np.ndarray, start: float) -> np.ndarray:
    """Each nan replaced by the last non-nan value before it, `start` before the first one."""
    ok = ~np.isnan(y)
    if ok.all():
        return y
    last = np.maximum.accumulate(np.where(ok, np.arange(y.size), -1))
    return np.where(last >= 0, y[np.maximum(last, 0)], start)


def _sampled(shape, x: np.ndarray) -> np.ndarray:
    """A term's membership at the samples x: its kernel, or its formula of x."""
    if shape.kind == "formula":
        return _formula(_parse(shape), {"x": x}, x.size)
    return nominal(shape)(x)


def _parse(shape):
    from fuzzyrules.model.formula import parse_formula

    return parse_formula(shape.text)


def _formula(parsed, env: dict, n: int) -> np.ndarray:
    """A parsed formula's (N,) value; undefined points (0 / 0, log(-1), ...) are nan."""
    from fuzzyrules.model.formula import evaluate

    with np.errstate(all="ignore"):
        return np.broadcast_to(np.asarray(evaluate(parsed, env), dtype=float), (n,))


def _term_index(variable, name: str) -> int:
    """The index of term `name` in `variable` (the first of that name, as Variable.term)."""
    return variable.term_names.index(name)


def _name(controller: Controller, output: str, t: int) -> str:
    return controller.variable(output).terms[t].name


__all__ = ["GeneralEvaluator", "Trace"]
