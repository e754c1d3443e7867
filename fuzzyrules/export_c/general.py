"""The engine's general T1 path (`compile/general.py`, fuzzylite's semantics) as a C function.

For one point, as `GeneralEvaluator.run` for a batch: rule blocks in source order with their operators and
activation method (general, threshold, first, last, highest, lowest, proportional); each triggered rule
appends (term, h(w), implication) to its outputs' activated lists (statically known: the C code keeps a
degree and a `present` flag per entry); chained propositions read a term's grouped degree over the entries
before them. Outputs in declaration order: integral defuzzifiers (centroid, bisector, som, mom, lom; numpy's
pairwise sums reproduced by `_pairwise`) or weighted ones (cos, weighted_sum, tsukamoto, tsukamoto_sum;
constant, linear, shape-centroid and Tsukamoto values), then the no-fire default and `lock range`.

`lock previous` keeps state between calls: the function then takes the previous outputs as a third
argument (the caller's `P_state`, see `export_c/__init__.py`), read where an output is nan and written
with every output after a successful call, as `GeneralEvaluator.previous`.
"""

from __future__ import annotations

import numpy as np

from fuzzyrules.compile.antecedent import hedged as numpy_hedged
from fuzzyrules.compile.general import GeneralEvaluator
from fuzzyrules.export_c import formula_c, norms
from fuzzyrules.export_c.cwriter import ident
from fuzzyrules.export_c.generated import Generated, input_line, refuse, universe
from fuzzyrules.export_c.shapes import Need, Unsupported, curve
from fuzzyrules.model.controller import INTEGRAL_DEFUZZIFIERS
from fuzzyrules.model.rules import AndExpr, NotExpr, Proposition

_COMPARE = {"lt": "<", "le": "<=", "eq": "==", "ne": "!=", "ge": ">=", "gt": ">"}


def _pairwise(array: str, start: int, n: int) -> str:
    """numpy's pairwise sum of array[start:start + n] (`np.add.reduce` of a contiguous row) as C."""
    if n <= 128:
        return f"fz_pw({array} + {start}, {n})"
    half = n // 2
    half -= half % 8
    return f"({_pairwise(array, start, half)} + {_pairwise(array, start + half, n - half)})"


def _t1_hedges(hedges: tuple[str, ...], mu: str, need: Need) -> str:
    """`antecedent.hedged`: right to left, `not` is 1 - mu."""
    for h in reversed(hedges):
        mu = f"(1.0 - {mu})" if h == "not" else norms.hedge(h, mu, need)
    return mu


def _tsukamoto(shape, w: str, need: Need) -> str:
    """`tsukamoto.inverse` of a monotonic shape at degree w, as C (nan in w gives nan)."""
    p = shape.params()
    h = p.pop("height", 1.0)
    n = need.n
    k = shape.kind
    if k == "ramp":
        x = f"{n(p['start'])} + {n(p['end'] - p['start'])} * {w} / {n(h)}"
    elif k == "sigmoid":
        x = f"{n(p['inflection'])} + log({n(h)} / {w} - 1.0) / {n(-p['slope'])}"
    elif k in ("sshape", "zshape"):
        a, b = p["a"], p["b"]
        lo, hi = f"sqrt({w} / {n(2.0 * h)})", f"sqrt(({n(h)} - {w}) / {n(2.0 * h)})"
        first, second = (f"{n(a)} + {n(b - a)} * {lo}", f"{n(b)} - {n(b - a)} * {hi}") if k == "sshape" else (
            f"{n(b)} - {n(b - a)} * {lo}", f"{n(a)} + {n(b - a)} * {hi}")
        x = f"({w} <= {n(h / 2.0)} ? {first} : {second})"
    elif k == "concave":
        x = f"{n(h * (p['inflection'] - p['end']))} / {w} + {n(2.0 * p['end'])} - {n(p['inflection'])}"
    elif k == "arc":
        q = f"({w} / {n(h)})"
        sign = -1.0 if p["start"] < p["end"] else 1.0
        x = f"{n(p['end'])} + {n(sign * abs(p['end'] - p['start']))} * sqrt((1.0 - {q}) * (1.0 + {q}))"
    else:
        raise Unsupported(f"tsukamoto with a {k} term")
    return f"({w} != {w} ? NAN : ({x}) + 0.0)"


class _Gen:
    def __init__(self, controller, need: Need):
        self.c, self.need = controller, need
        self.g = GeneralEvaluator(controller)
        self.lines: list[str] = []
        self.mu: dict[tuple[str, str], int] = {}
        self.entries: list[list[tuple[int, int]]] = [[] for _ in controller.outputs]  # per output: (term, e)
        self.n_entries = 0
        self.block_max = 1

    def emit(self, line: str) -> None:
        self.lines.append(line)

    def membership(self, var: str, term: str) -> str:
        key = (var, term)
        if key not in self.mu:
            self.mu[key] = len(self.mu)
            shape = self.g._input_terms[key]
            v = self.c.input_names.index(var)
            try:
                if shape.kind == "formula":  # a membership function of x that may read the inputs
                    env = {n: f"x[{i}]" for i, n in enumerate(self.c.input_names)}
                    expr = formula_c.expression(shape.text, {**env, "x": f"x[{v}]"}, self.need)
                else:
                    expr = curve(shape, f"x[{v}]", self.need)
            except Unsupported as e:
                raise refuse(f"{e} of term '{term}' of '{var}'", self.c.variable(var).term(term).span) from None
            self.pre.append(f"mu[{self.mu[key]}] = {expr}; /* {var} is {term} */")
        return f"mu[{self.mu[key]}]"

    def grouped(self, o: int, t: int, aggregation: str | None) -> str | None:
        """`_Activated.grouped`: the term's first present entry is its degree, later present ones fold in,
        absent ones are skipped (0 is not the identity of a bounded sum of degrees above 1). The value of
        a term with no present entry is the first entry's degree (0)."""
        w = None
        for term, e in self.entries[o]:
            if term != t:
                continue
            if w is None:
                w, present = f"ew[{e}]", f"ep[{e}]"
            else:
                folded = norms.s_norm(aggregation or "sum", w, f"ew[{e}]", self.need)
                w = f"(ep[{e}] ? ({present} ? {folded} : ew[{e}]) : {w})"
                present = f"({present} || ep[{e}])"
        return w

    def proposition(self, p: Proposition) -> str:
        if "any" in p.hedges:
            return self.need.n(float(np.asarray(numpy_hedged(p.hedges, None)).ravel()[0]))
        outputs = self.c.output_names
        if p.variable.name in outputs:
            o = outputs.index(p.variable.name)
            t = self.c.outputs[o].term_names.index(p.term.name)
            mu = self.grouped(o, t, self.g._outputs[o].aggregation) or "0.0"
        else:
            mu = self.membership(p.variable.name, p.term.name)
        return _t1_hedges(p.hedges, mu, self.need) if p.hedges else mu

    def degree(self, expr, t_norm: str, s_norm: str) -> str:
        if isinstance(expr, Proposition):
            return self.proposition(expr)
        if isinstance(expr, NotExpr):
            return f"(1.0 - {self.degree(expr.operand, t_norm, s_norm)})"
        out = self.degree(expr.operands[0], t_norm, s_norm)
        for e in expr.operands[1:]:
            b = self.degree(e, t_norm, s_norm)
            out = (norms.t_norm(t_norm, out, b, self.need) if isinstance(expr, AndExpr)
                   else norms.s_norm(s_norm, out, b, self.need))
        return out

    def compute(self, plan, block) -> str:
        a = self.degree(plan.rule.antecedent, block.t_norm, block.s_norm)
        weight = plan.rule.weight
        return a if weight == 1.0 else f"{self.need.n(weight)} * {a}"

    def trigger(self, plan, w: str, present: str) -> None:
        for o, t, hedges in plan.consequents:
            wc = _t1_hedges(hedges, w, self.need) if hedges else w
            e = self.n_entries
            self.n_entries += 1
            self.emit(f"ep[{e}] = {present};")
            self.emit(f"ew[{e}] = ep[{e}] ? {self.need.call('fz_activated', wc)} : 0.0;")
            self.emit(f"if (ew[{e}] > 0.0) fired[{o}] = 1;")
            self.entries[o].append((t, e))
            self.implications[e] = plan.implication

    def block(self, block) -> None:
        act, kind = block.activation, block.activation.kind
        rules = block.rules
        if kind in ("general", "threshold"):
            for plan in rules:
                self.emit(f"w = {self.compute(plan, block)}; /* rule {plan.index + 1} */")
                present = "1" if kind == "general" else f"(w {_COMPARE[act.comparison]} {self.need.n(act.threshold)})"
                self.trigger(plan, "w", present)
            return
        if kind in ("first", "last"):
            self.emit("count = 0;")
            for plan in (rules if kind == "first" else tuple(reversed(rules))):
                self.emit(f"w = {self.compute(plan, block)}; /* rule {plan.index + 1} */")
                self.emit(f"take = count < {act.rules} && w > 0.0 && w >= {self.need.n(act.threshold)};")
                self.emit("count += take;")
                self.trigger(plan, "w", "take")
            return
        self.block_max = max(self.block_max, len(rules))
        for i, plan in enumerate(rules):  # every rule of the block first, then the triggers
            self.emit(f"wr[{i}] = {self.compute(plan, block)}; /* rule {plan.index + 1} */")
        if kind == "proportional":
            terms = [f"(wr[{i}] > 0.0 ? wr[{i}] : 0.0)" for i in range(len(rules))]
            self.emit(f"total = {' + '.join(terms)};")
            for i, plan in enumerate(rules):
                self.emit(f"w = wr[{i}] > 0.0 ? wr[{i}] / total : wr[{i}];")
                self.trigger(plan, "w", f"(wr[{i}] > 0.0)")
            return
        sign = "-" if kind == "highest" else ""
        for i in range(len(rules)):
            self.emit(f"key[{i}] = wr[{i}] > 0.0 ? {sign}wr[{i}] : INFINITY;")
        for i in range(len(rules)):  # the stable rank of rule i among the positive degrees
            self.emit(f"for (rk[{i}] = 0, j = 0; j < {len(rules)}; ++j) rk[{i}] += key[j] < key[{i}] || "
                      f"(key[j] == key[{i}] && j < {i});")
        # triggered in rank order, as fuzzylite pops its heap: the entries of rank k, then k + 1, ...
        # (the activated list's order matters to the aggregation's rounding)
        for k in range(min(act.rules, len(rules))):
            for i, plan in enumerate(rules):
                self.trigger(plan, f"wr[{i}]", f"(wr[{i}] > 0.0 && rk[{i}] == {k})")

    def value(self, plan, t: int, w: str) -> str:
        shape = plan.terms[t]
        if shape.kind == "constant":
            return self.need.n(shape.value)
        if shape.kind == "linear":
            z = self.need.n(shape.constant)
            for coefficient in shape.coefficients:
                name = coefficient.variable.name
                source = (f"x[{self.c.input_names.index(name)}]" if name in self.c.input_names
                          else f"out[{self.c.output_names.index(name)}]")
                z = f"({z} + {self.need.n(coefficient.value)} * {source})"
            return z
        if shape.kind == "formula":  # reads the inputs and the outputs committed before this one
            env = {n: f"x[{i}]" for i, n in enumerate(self.c.input_names)}
            env.update({n: f"out[{j}]" for j, n in enumerate(self.c.output_names[:self.c.output_names.index(plan.name)])})
            try:
                return f"({formula_c.expression(shape.text, env, self.need)})"
            except Unsupported as e:
                raise refuse(str(e), self.c.variable(plan.name).terms[t].span) from None
        if plan.defuzzifier.startswith("tsukamoto"):
            try:
                return _tsukamoto(shape, w, self.need)
            except Unsupported as e:
                raise refuse(str(e), self.c.variable(plan.name).terms[t].span) from None
        return self.need.n(float(plan.centroids[t]))

    def defuzzify(self, o: int, plan) -> None:
        entries = self.entries[o]
        if plan.defuzzifier in INTEGRAL_DEFUZZIFIERS:
            self.integral(o, plan, entries)
        else:
            self.emit("num = 0.0; den = 0.0; any = 0;")
            for t in dict.fromkeys(t for t, _ in entries):
                es = [e for term, e in entries if term == t]
                self.emit(f"g = {self.grouped(o, t, plan.aggregation)};")
                self.emit(f"gp = {' || '.join(f'ep[{e}]' for e in es)};")
                self.emit(f"num = num + (gp ? g * {self.value(plan, t, 'g')} : 0.0);")
                self.emit("den = den + g;")
                self.emit("any = any || gp;")
            ratio = "num / den" if plan.defuzzifier in ("cos", "tsukamoto") else "(den == 0.0 ? NAN : num)"
            self.emit(f"y = any ? {ratio} : NAN;")
        # commit: lock previous, the no-fire policy, then lock range (fuzzylite's order)
        if self.c.outputs[o].lock_previous:
            self.emit(f"if (y != y) y = previous[{o}]; /* lock previous */")
        if plan.default is None:
            # an integral set empty at every sample (nan) is no firing, as the engine's `fired &= ~isnan(y)`
            unfired = "1" if plan.defuzzifier in INTEGRAL_DEFUZZIFIERS else f"!fired[{o}]"
            self.emit(f"if (y != y && {unfired}) rc = FZ_NO_RULE_FIRED;")
        elif not np.isnan(plan.default):
            self.emit(f"if (y != y) y = {self.need.n(plan.default)}; /* when no rule fires */")
        if plan.lock_range:
            self.emit(f"y = {self.need.call('fz_min', self.need.call('fz_max', 'y', self.need.n(plan.lo)), self.need.n(plan.hi))};")
        self.emit(f"out[{o}] = y;")

    def integral(self, o: int, plan, entries) -> None:
        if not entries:
            self.emit("y = NAN;")
            return
        p_count = int(plan.x.size)
        self.samples = max(self.samples, p_count)
        x_t = self.need.table(f"{ident(self.c.name)}_{ident(plan.name)}_x", plan.x)
        rows = {t: self.need.table(f"{ident(self.c.name)}_{ident(plan.name)}_mf", plan.mf[t])
                for t in dict.fromkeys(t for t, _ in entries)}
        # fuzzylite's Aggregated: S(..S(S(0, a_1), a_2).., a_k) over the entries it appended (absent skipped)
        self.emit(f"for (p = 0; p < {p_count}; ++p) {{")
        self.emit("    a = 0.0;")
        for t, e in entries:
            implied = norms.t_norm(self.implications[e], f"ew[{e}]", f"{rows[t]}[p]", self.need)
            self.emit(f"    if (ep[{e}]) a = {norms.s_norm(plan.aggregation, 'a', implied, self.need)};")
        self.emit("    s_mu[p] = a;")
        self.emit("}")
        self.need.helpers.add("fz_pw")
        kind = plan.defuzzifier
        if kind == "centroid":
            self.emit(f"for (p = 0; p < {p_count}; ++p) s_a[p] = s_mu[p] * {x_t}[p];")
            self.emit(f"y = {_pairwise('s_a', 0, p_count)} / {_pairwise('s_mu', 0, p_count)};")
            return
        if kind == "bisector":
            self.emit(f"for (s_a[0] = s_mu[0], p = 1; p < {p_count}; ++p) s_a[p] = s_a[p - 1] + s_mu[p];")
            self.emit(f"for (top = INFINITY, p = 0; p < {p_count}; ++p) {{")
            self.emit(f"    s_a[p] = fabs(s_a[p] / s_a[{p_count - 1}] - 0.5);")
            self.emit("    top = s_a[p] != s_a[p] || top != top ? NAN : (s_a[p] < top ? s_a[p] : top);")
            self.emit("}")
            mask = "s_a[p] == top"
        else:
            self.emit(f"for (top = s_mu[0], p = 1; p < {p_count}; ++p) if (s_mu[p] > top) top = s_mu[p];")
            mask = "s_mu[p] > 0.0 && s_mu[p] == top"
        if kind in ("bisector", "mom"):
            self.emit(f"for (count = 0, p = 0; p < {p_count}; ++p) {{ take = {mask}; count += take; "
                      f"s_mu[p] = take ? {x_t}[p] : 0.0; }}")
            self.emit(f"y = count > 0 ? {_pairwise('s_mu', 0, p_count)} / count : NAN;")
            return
        pick = "<" if kind == "som" else ">"
        self.emit(f"for (y = NAN, p = 0; p < {p_count}; ++p) if (({mask}) && (y != y || {x_t}[p] {pick} y)) "
                  f"y = {x_t}[p];")


def generate(controller, need: Need) -> Generated:
    """The general path's C function of a T1 controller."""
    gen = _Gen(controller, need)
    gen.pre, gen.implications, gen.samples = [], {}, 0
    for block in gen.g._blocks:
        gen.block(block)
    for o, plan in enumerate(gen.g._outputs):
        gen.emit(f"/* output {plan.name}: {plan.defuzzifier} */")
        gen.defuzzify(o, plan)
    n_in, n_out = len(controller.inputs), len(controller.outputs)
    universes = {v.name: universe(v) for v in controller.inputs}
    decl = [(f"real_t x[{max(1, n_in)}], mu[{max(1, len(gen.mu))}], ew[{max(1, gen.n_entries)}], "
             f"wr[{gen.block_max}], key[{gen.block_max}], a = 0.0, s_mu[{max(1, gen.samples)}], s_a[{max(1, gen.samples)}];"),
            "real_t w = 0.0, y = 0.0, g = 0.0, num = 0.0, den = 0.0, total = 0.0, top = 0.0;",
            (f"int ep[{max(1, gen.n_entries)}], fired[{max(1, n_out)}], rk[{gen.block_max}], i, j = 0, p = 0, rank = 0, count = 0, "
             "take = 0, gp = 0, any = 0, rc = FZ_OK;"),
            "(void)w; (void)g; (void)num; (void)den; (void)total; (void)top; (void)j; (void)p; (void)rank;",
            "(void)count; (void)take; (void)gp; (void)any; (void)wr; (void)key; (void)s_mu; (void)s_a; (void)mu; (void)ep; (void)ew;",
            "(void)fired; (void)rk; (void)a;",
            f"for (i = 0; i < {n_in}; ++i) {{",
            "    if (in[i] != in[i]) {",
            f"        for (i = 0; i < {n_out}; ++i) out[i] = NAN;",
            "        return FZ_NAN_INPUT;", "    }", "}",
            f"for (i = 0; i < {n_out}; ++i) fired[i] = 0;"]
    for v, name in enumerate(controller.input_names):
        decl.append(input_line(v, name, *universes[name], need))
    stateful = any(v.lock_previous for v in controller.outputs)
    state = [f"if (rc == FZ_OK) for (i = 0; i < {n_out}; ++i) previous[i] = out[i]; /* lock previous */"]
    body = decl + gen.pre + gen.lines + (state if stateful else []) + ["return rc;"]
    reals = n_in + len(gen.mu) + gen.n_entries + 2 * gen.block_max + 2 * gen.samples + 8
    function = f"fzc_{ident(controller.name)}"
    what = (f"T1 (fuzzylite's general path), {len(gen.g._rules)} rules in {len(gen.g._blocks)} blocks, "
            + ", ".join(f"{p.name}: {p.defuzzifier}" for p in gen.g._outputs))
    text = (f"/* controller {controller.name}: {what} */\n"
            f"static int {function}(const real_t *in, real_t *out{', real_t *previous' if stateful else ''}) {{\n" + "\n".join("    " + ln for ln in body)
            + "\n}\n")
    units = {v.name: v.unit for v in (*controller.inputs, *controller.outputs)}
    return Generated(controller.name, function, text,
                     tuple((n, *universes[n], units.get(n)) for n in controller.input_names),
                     tuple((n, units.get(n)) for n in controller.output_names), reals, what, stateful,
                     next((v.span for v in controller.outputs if v.lock_previous), None))
