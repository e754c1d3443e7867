"""One controller -> a static C function ``int fzc_NAME(const real_t *in, real_t *out)``.

The constants come from the engine's own compiled evaluator (`ControllerEvaluator`): the literal table,
each output's consequent items (rules sharing a consequent, their firing summed in rule order), the
consequent centroids sorted for Karnik-Mendel and their permutation for y_r, the sampled output universes
and memberships of Mamdani outputs. The function then does per point what the evaluator does per batch:

    clamp -> memberships -> literals (hedges) -> rule firing [w_lo, w_hi] (eq. 3) -> per output:
    centre of sets (T1 weighted mean; IT2 y_l, y_r by KM / EKM / EIASC / exhaustive, eq. 15), or
    Mamdani centroid of the aggregated (IT2: interval) set over the same samples.

A controller that needs the engine's general T1 path (activation methods, other defuzzifiers, lock,
linear or formula consequents, chained outputs, consequent hedges) is written by ``general.py``; IT2 of
such a controller gets the engine's own located refusal.
"""

from __future__ import annotations



import numpy as np

from fuzzyrules.compile.controller import ControllerEvaluator
from fuzzyrules.checks.features import general_features
from fuzzyrules.export_c import norms
from fuzzyrules.export_c.cwriter import ident
from fuzzyrules.export_c.generated import Generated, input_line, refuse
from fuzzyrules.export_c.shapes import Need, Unsupported, curve, pair
from fuzzyrules.typereduce.karnik_mendel import ekm_start

EPS = {False: float(np.finfo(np.float64).eps), True: float(np.finfo(np.float32).eps)}


class _Writer:
    def __init__(self, ev: ControllerEvaluator, need: Need):
        self.ev, self.need, self.lines = ev, need, []
        self.interval = ev.interval
        self.reals = 0

    def emit(self, line: str = "") -> None:
        self.lines.append(("    " + line) if line else "")

    def array(self, name: str, size: int, kind: str = "real_t") -> None:
        self.emit(f"{kind} {name}[{max(1, size)}];")
        if kind == "real_t":
            self.reals += max(1, size)


def _literal_exprs(ev: ControllerEvaluator, w: _Writer, need: Need) -> list[tuple[str, str]]:
    """(lower, upper) C expression of every literal, after emitting the memberships and hedged literals."""
    controller, a = ev.controller, ev.antecedents
    curves: dict[tuple[str, str], tuple[str, str]] = {}
    lines = []
    count = 0
    for var, _hedges, term in a.literals:
        if term is None or (var, term) in curves:
            continue
        v = ev.inputs.index(var)
        t = controller.variable(var).term(term)
        x = f"x[{v}]"
        try:
            if w.interval:
                from fuzzyrules.model.footprint import interval_pair

                lo, hi = pair(t, interval_pair(t, ev.fou_scale), x, need)
            else:
                lo = hi = curve(t.shape, x, need)
        except Unsupported as e:
            raise refuse(f"{e} of term '{term}' of '{var}'", t.span) from None
        lines.append(f"mu[{count}] = {lo}; /* {var} is {term}{' (lower)' if w.interval else ''} */")
        if w.interval:
            lines.append(f"mu[{count + 1}] = {hi}; /* {var} is {term} (upper) */")
        curves[(var, term)] = (f"mu[{count}]", f"mu[{count + 1 if w.interval else count}]")
        count += 2 if w.interval else 1
    w.array("mu", count)
    hedged_count = sum(1 for _, h, _ in a.literals if h)
    if hedged_count:
        w.array("h_lo", hedged_count)
        if w.interval:
            w.array("h_hi", hedged_count)
    exprs, lines_h, j = [], [], 0
    for var, hedges, term in a.literals:
        lo, hi = curves[(var, term)] if term is not None else ("1.0", "1.0")
        if hedges:
            h_lo, h_hi = norms.hedged(hedges, lo, hi, need)
            lines_h.append(f"h_lo[{j}] = {h_lo}; /* {' '.join(hedges)} */")
            if w.interval:
                lines_h.append(f"h_hi[{j}] = {h_hi};")
            lo, hi = f"h_lo[{j}]", (f"h_hi[{j}]" if w.interval else f"h_lo[{j}]")
            j += 1
        exprs.append((lo, hi))
    w.pending = lines + lines_h
    return exprs


def _walk(expr, lits, t_norm: str, s_norm: str, need: Need) -> tuple[str, str]:
    """`Antecedents._walk`: (lower, upper) of a compiled expression; `not` swaps, and/or fold left to right."""
    op, arg = expr
    if op == "literal":
        return lits[arg]
    if op == "not":
        lo, hi = _walk(arg, lits, t_norm, s_norm, need)
        return f"(1.0 - {hi})", f"(1.0 - {lo})"
    norm = (lambda a, b: norms.t_norm(t_norm, a, b, need)) if op == "and" else (
        lambda a, b: norms.s_norm(s_norm, a, b, need))
    parts = [_walk(e, lits, t_norm, s_norm, need) for e in arg]
    lo, hi = parts[0]
    for p_lo, p_hi in parts[1:]:
        lo, hi = norm(lo, p_lo), norm(hi, p_hi)
    return lo, hi


def _firing(ev: ControllerEvaluator, w: _Writer, lits, need: Need) -> list[str]:
    """Lines computing w_lo[r] (and w_hi[r]) for every rule, as `Antecedents.fire`."""
    a, out = ev.antecedents, []
    pad = len(a.literals)
    weighted = bool(np.any(a.weights != 1.0))
    bounds = ("lo", "hi") if w.interval else ("lo",)
    for row, r in enumerate(a.conjunction_rules):
        idx = [int(i) for i in a.conjunction_index[row]]
        for b, side in enumerate(bounds):
            acc = lits[idx[0]][b]
            for i in idx[1:]:
                if i == pad:
                    if norms.exact_unit(a.t_norm):
                        continue
                    acc = norms.t_norm(a.t_norm, acc, "1.0", need)
                else:
                    acc = norms.t_norm(a.t_norm, acc, lits[i][b], need)
            out.append(f"w_{side}[{r}] = {acc};")
    for r, expr in a.general_rules:
        lo, hi = _walk(expr, lits, a.t_norm, a.s_norm, need)
        if w.interval:  # probor / hamacher of bounds within an ulp of 1 can round the lower above the upper
            out += [f"t_lo = {lo};", f"t_hi = {hi};", f"w_lo[{r}] = {norms.t_norm('min', 't_lo', 't_hi', need)};",
                    f"w_hi[{r}] = t_hi;"]
        else:
            out.append(f"w_lo[{r}] = {lo};")
    if weighted:
        for r, weight in enumerate(a.weights):
            if weight != 1.0:
                out += [f"w_{side}[{r}] = w_{side}[{r}] * {need.n(weight)};" for side in bounds]
    return out


def _no_fire(plan, o: int, interval: bool, need: Need) -> list[str]:
    if plan.default is None:
        return [f"out[{o}] = NAN;", "rc = FZ_NO_RULE_FIRED;"]
    d = float(plan.default)
    return [f"out[{o}] = {need.n(0.5 * (d + d) if interval else d)}; /* when no rule fires */"]


def _reduce(method: str, m: int, c: str, lo: str, hi: str, order: str, c_values, right: bool, need: Need,
            single: bool) -> str:
    """The C call giving the left switch count of (c, lo, hi) read through `order`."""
    tol = 8.0 * (m + 1) * EPS[single] * float(np.max(np.abs(c_values)))
    if method == "km":
        return need.call("fz_left_km", str(m), c, lo, hi, order, need.n(tol))
    if method == "ekm":
        return need.call("fz_left_ekm", str(m), c, lo, hi, order, need.n(tol), str(ekm_start(m, right)), "sc",
                         f"sc + {m + 1}")
    if method == "eiasc":
        return need.call("fz_left_eiasc", str(m), c, lo, hi, order)
    return need.call("fz_left_exhaustive", str(m), c, lo, hi, order, "sc", f"sc + {m + 1}")


def _interval_lines(method, m, c_lo, c_hi_sorted, perm, lo, hi, need, single, prefix) -> tuple[list[str], str]:
    """Lines setting y_l and y_r from firing arrays `lo`, `hi` of m items (sorted by c_lo; perm sorts c_hi)."""
    ident_t = need.table(f"{prefix}_id", range(m), "int")
    perm_t = need.table(f"{prefix}_perm", perm, "int")
    mirror_t = need.table(f"{prefix}_mirror", [perm[m - 1 - i] for i in range(m)], "int")
    clo_t = need.table(f"{prefix}_clo", c_lo)
    chi_t = need.table(f"{prefix}_chi", c_hi_sorted)
    cm_values = [-c_hi_sorted[m - 1 - i] for i in range(m)]
    cm_t = need.table(f"{prefix}_cm", cm_values)
    need.helpers.add("fz_switched")
    lines = [
        f"k = {_reduce(method, m, clo_t, lo, hi, ident_t, c_lo, False, need, single)};",
        f"y_l = fz_switched({m}, {clo_t}, {hi}, {lo}, {ident_t}, k);",
        f"k = {m} - {_reduce(method, m, cm_t, lo, hi, mirror_t, cm_values, True, need, single)};",
        f"y_r = fz_switched({m}, {chi_t}, {lo}, {hi}, {perm_t}, k);",
    ]
    return lines, "0.5 * (y_l + y_r)"


def _cos(ev, plan, o: int, w: _Writer, need: Need, single: bool, prefix: str) -> list[str]:
    m = int(plan.items.size)
    if m == 0:
        return _no_fire(plan, o, w.interval, need)
    out = []
    for side in ("lo", "hi") if w.interval else ("lo",):
        for i, rules in enumerate(plan.item_rules):
            out.append(f"f_{side}[{i}] = {' + '.join(f'w_{side}[{int(r)}]' for r in rules)};")
    upper = "f_hi" if w.interval else "f_lo"
    out.append(f"total = {' + '.join(f'{upper}[{i}]' for i in range(m))};")
    if not w.interval:
        mean = " + ".join(f"f_lo[{i}] * {need.n(c)}" for i, c in enumerate(plan.c_lo))
        body, value = [], f"({mean}) / total"
    else:
        body, value = _interval_lines(ev.reducer, m, [float(c) for c in plan.c_lo],
                                      [float(c) for c in plan.c_hi[plan.perm]], [int(p) for p in plan.perm],
                                      "f_lo", "f_hi", need, single, prefix)
    return out + ["if (total > 0.0) {", *("    " + b for b in body), f"    out[{o}] = {value};", "} else {",
                  *("    " + b for b in _no_fire(plan, o, w.interval, need)), "}"]


def _centroid(ev, plan, o: int, w: _Writer, need: Need, single: bool, prefix: str) -> list[str]:
    used = np.flatnonzero(plan.rule_term >= 0)
    if used.size == 0:
        return _no_fire(plan, o, w.interval, need)
    p_count = int(plan.x.size)
    lo_rows = {int(t): need.table(f"{prefix}_mf", plan.mf_lo[t]) for t in np.unique(plan.rule_term[used])}
    hi_rows = ({int(t): need.table(f"{prefix}_mfu", plan.mf_hi[t]) for t in lo_rows} if w.interval else lo_rows)

    def aggregate(side: str, rows) -> str:
        acc = None
        for r in used:
            a = norms.t_norm(ev.implication, f"w_{side}[{int(r)}]", f"{rows[int(plan.rule_term[r])]}[p]", need)
            acc = a if acc is None else norms.s_norm(ev.aggregation, acc, a, need)
        return acc

    if not w.interval:
        x_t = need.table(f"{prefix}_x", plan.x)
        return ["num = 0.0;", "total = 0.0;", f"for (p = 0; p < {p_count}; ++p) {{",
                f"    a = {aggregate('lo', lo_rows)};", f"    num += a * {x_t}[p];", "    total += a;", "}",
                "if (total > 0.0) {", f"    out[{o}] = num / total;", "} else {",
                *("    " + b for b in _no_fire(plan, o, False, need)), "}"]
    body, value = _interval_lines(ev.reducer, p_count, [float(v) for v in plan.x], [float(v) for v in plan.x],
                                  list(range(p_count)), "s_lo", "s_hi", need, single, prefix)
    return ["total = 0.0;", f"for (p = 0; p < {p_count}; ++p) {{", f"    a = {aggregate('lo', lo_rows)};",
            f"    s_hi[p] = {aggregate('hi', hi_rows)};", f"    s_lo[p] = {norms.t_norm('min', 'a', 's_hi[p]', need)};",
            "    total += s_hi[p];", "}", "if (total > 0.0) {", *("    " + b for b in body),
            f"    out[{o}] = {value};", "} else {", *("    " + b for b in _no_fire(plan, o, True, need)), "}"]


def generate(controller, kind: str, reducer: str | None, need: Need) -> Generated:
    """The C function of `controller` (constants as `Need` tables and helpers)."""
    if general_features(controller):
        if kind == "it2":  # the engine has no IT2 general path: its own located refusal
            ControllerEvaluator(controller, kind, reducer=reducer)
        from fuzzyrules.export_c import general

        return general.generate(controller, need)
    ev = ControllerEvaluator(controller, kind, reducer=reducer)  # its constants are the C code's
    cname = ident(controller.name)
    w = _Writer(ev, need)
    n_in, n_out = len(ev.inputs), len(ev.outputs)
    w.array("x", n_in)
    lits = _literal_exprs(ev, w, need)
    n_rules = len(ev.rules)
    w.array("w_lo", n_rules)
    if w.interval:
        w.array("w_hi", n_rules)
    cos = ev.defuzzifier != "centroid"
    m_max = max([int(p.items.size) for p in ev._plans] + [1]) if cos else max(int(p.x.size) for p in ev._plans)
    if cos:
        w.array("f_lo", m_max)
        if w.interval:
            w.array("f_hi", m_max)
    elif w.interval:
        w.array("s_lo", m_max)
        w.array("s_hi", m_max)
    if w.interval and ev.reducer in ("ekm", "exhaustive"):
        w.array("sc", 2 * (m_max + 1))
    scalars = ["total"] + (["a"] if not cos else []) + (["num"] if not cos and not w.interval else []) + (["y_l", "y_r"] if w.interval else []) + (
        ["t_lo", "t_hi"] if w.interval and ev.antecedents.general_rules else [])
    w.emit(f"real_t {', '.join(scalars)};")
    w.reals += len(scalars)
    ints = ["i", "rc = FZ_OK"] + (["k"] if w.interval else []) + (["p"] if not cos else [])
    w.emit(f"int {', '.join(ints)};")
    w.emit(f"for (i = 0; i < {n_in}; ++i) {{")
    w.emit("    if (in[i] != in[i]) { /* NaN */")
    w.emit(f"        for (i = 0; i < {n_out}; ++i) out[i] = NAN;")
    w.emit("        return FZ_NAN_INPUT;")
    w.emit("    }")
    w.emit("}")
    for v, name in enumerate(ev.inputs):
        w.emit(input_line(v, name, *ev.universes[name], need))
    for line in w.pending:
        w.emit(line)
    for line in _firing(ev, w, lits, need):
        w.emit(line)
    for o, plan in enumerate(ev._plans):
        w.emit(f"/* output {plan.name} */")
        prefix = f"{cname}_{ident(plan.name)}"
        lines = (_cos if cos else _centroid)(ev, plan, o, w, need, need.single,
                                             prefix)
        for line in lines:
            w.emit(line)
    w.emit("return rc;")
    function = f"fzc_{cname}"
    what = (f"{'IT2' if ev.interval else 'T1'}, and {ev.antecedents.t_norm}, "
            + ("centre of sets" if cos else f"centroid over {m_max} samples ({ev.sampling}), implication "
               f"{ev.implication}, aggregation {ev.aggregation}")
            + (f", type reducer {ev.reducer}" if ev.interval else "") + f", {n_rules} rules")
    text = (f"/* controller {controller.name}: {what} */\n"
            f"static int {function}(const real_t *in, real_t *out) {{\n" + "\n".join(w.lines) + "\n}\n")
    units = {v.name: v.unit for v in (*controller.inputs, *controller.outputs)}
    return Generated(controller.name, function, text,
                     tuple((n, *ev.universes[n], units.get(n)) for n in ev.inputs),
                     tuple((n, units.get(n)) for n in ev.outputs), w.reals, what)
