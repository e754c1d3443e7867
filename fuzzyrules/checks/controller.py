"""Checks of one controller: variables, terms and footprints, rules and tables, defaults, coverage."""

from __future__ import annotations

import math

import numpy as np

from fuzzyrules.model.footprint import footprint_problem
from fuzzyrules.shapes import KERNELS, peak, support
from fuzzyrules.shapes.sampling import sample_points
from fuzzyrules.errors import Diagnostic, error, warning
from fuzzyrules.checks import coverage
from fuzzyrules.checks.features import general_features
from fuzzyrules.model.controller import INTEGRAL_DEFUZZIFIERS, Controller
from fuzzyrules.model.rules import NotExpr, Proposition, Rule, RulesBlock, RuleTable
from fuzzyrules.model.terms import MONOTONIC_SHAPES
from fuzzyrules.model.variables import Variable
from fuzzyrules.model.wording import Out, duplicates, known, line
from fuzzyrules.suggest import did_you_mean


def check_controller(c: Controller) -> Out:
    """Every problem of one controller."""
    variables = (*c.inputs, *c.outputs)
    out = duplicates(((v.name, v.span) for v in variables), "variable", f" in controller '{c.name}'")
    seen: set = set()
    for v in variables:
        key = tuple(t.span for t in v.terms)
        if v.lo == v.hi:
            out.append(warning(f"universe of '{v.name}' has zero width: [{v.lo:g}, {v.hi:g}]", v.span,
                               "give the universe as [lo, hi] with lo < hi", "universe"))
        if key not in seen:  # variables declared together share their terms: check those once
            seen.add(key)
            out += duplicates(((t.name, t.span) for t in v.terms), "term", f" in variable '{v.name}'")
            out += _terms(c, v)
    for source in c.body:
        out += _rules_block(c, source) if isinstance(source, RulesBlock) else _table(c, source)
    out += _assigned(c) + _defaults(c) + _unused(c) + _repeated_rules(c) + _chained(c) + _values(c)
    return out + _coverage(c)


def _terms(c: Controller, v: Variable) -> Out:
    """Problems of the terms of one variable: crisp values, footprints, placement in the universe."""
    out: Out = []
    for t in v.terms:
        if t.shape.kind == "constant":
            out += _crisp(c, v, t)
            continue
        if t.shape.kind in ("linear", "formula"):
            continue  # see _values
        if v.role == "output" and c.settings.for_output(v).defuzzifier.startswith("tsukamoto"):
            out += _monotonic(c, v, t)
        if not coverage.evaluable(t.shape):
            continue
        out += _fou(t, v)
        if v.lo <= v.hi:
            placed = _placement(t, v)
            out += placed
            # under a sampled defuzzifier a term 0 on its universe is warned of once; under centre of
            # sets its centroid is undefined: an error
            if v.role == "output" and not any(d.severity == "error" for d in placed) and not (
                    any(d.code == "support" for d in placed)
                    and c.settings.for_output(v).defuzzifier in INTEGRAL_DEFUZZIFIERS):
                out += _sampled_mass(c, v, t)
    return out


def _sampled_mass(c: Controller, v: Variable, t) -> Out:
    """An output term that is 0 at every sample of its universe (a spike, or narrower than the sample
    spacing): under centre of sets it has no centroid, an error rather than a NaN output at evaluation;
    under a sampled defuzzifier it adds nothing to the set, a warning (fuzzylite accepts it)."""
    s = c.settings.for_output(v)
    if not (math.isfinite(v.lo) and math.isfinite(v.hi)):  # already an error
        return []
    with np.errstate(all="ignore"):
        mu = KERNELS[t.shape.kind](sample_points(v.lo, v.hi, s.resolution, s.sampling), **t.shape.params())
    if np.nansum(mu) > 0:
        return []
    where = (f"output term '{t.name}' of '{v.name}' is 0 at all {s.resolution} samples of its universe "
             f"[{v.lo:g}, {v.hi:g}]")
    hint = ("widen the term (a spike such as triangle(b, b, b) has no area), or sample more finely with "
            "'defuzzify centroid(resolution: N)'")
    if s.defuzzifier in INTEGRAL_DEFUZZIFIERS:
        return [warning(f"{where}: it adds nothing to the output's set", t.span, hint, "support")]
    return [error(f"{where}: its centroid is undefined", t.span, hint, "support")]


def _crisp(c: Controller, v: Variable, t) -> Out:
    """A crisp input term (error), a crisp term under centroid (error), a value outside the universe."""
    if not math.isfinite(t.shape.value):  # an unknown shape name, already reported
        return []
    if v.role == "input":
        return [error(f"input term '{t.name}' of '{v.name}' is crisp: input terms need a membership function",
                      t.span, f"give it a shape, e.g. {t.name} = triangle(a, b, c)", "crisp-input")]
    out: Out = []
    how = c.settings.for_output(v).defuzzifier
    if how in INTEGRAL_DEFUZZIFIERS:
        out.append(error(f"'defuzzify {how}' needs membership functions, but term '{t.name}' of output "
                         f"'{v.name}' is crisp", t.span,
                         "use 'defuzzify cos' or give the term a shape such as triangle(a, b, c)",
                         "centroid"))
    elif how.startswith("tsukamoto"):
        out.append(error(f"'defuzzify {how}' needs monotonic shapes ({', '.join(MONOTONIC_SHAPES)}), but term "
                         f"'{t.name}' of output '{v.name}' is crisp", t.span,
                         "give the term a monotonic shape, or use 'defuzzify cos'", "tsukamoto"))
    value = t.shape.value
    if math.isfinite(value) and v.lo <= v.hi and not v.lo <= value <= v.hi:
        out.append(warning(f"value {value:g} of term '{t.name}' lies outside the universe "
                           f"[{v.lo:g}, {v.hi:g}] of '{v.name}'", t.span,
                           "move the value inside the universe or widen it", "peak"))
    return out


def _placement(t, v: Variable) -> Out:
    """A term never positive on its universe, or whose peak lies outside it (warnings: fuzzylite accepts
    both; a term 0 everywhere gives a membership of 0, as an output term nothing, or a nan centroid)."""
    kind, params = t.shape.kind, t.shape.params()
    if not coverage.positive_on(t.shape, v.lo, v.hi):
        lo, hi = support(kind, params)
        return [warning(f"term '{t.name}' of '{v.name}' is 0 everywhere on its universe [{v.lo:g}, {v.hi:g}] "
                      f"(support [{lo:g}, {hi:g}])", t.span,
                      "move the term inside the universe or widen the universe", "support")]
    core = {"trapezoid": ("b", "c"), "pishape": ("b", "c"), "rectangle": ("a", "b")}.get(kind)
    if core is not None:
        lo, hi = params[core[0]], params[core[1]]
    elif kind == "gaussian2" and params["mean1"] <= params["mean2"]:
        lo, hi = params["mean1"], params["mean2"]
    else:
        lo = hi = peak(kind, params)
    if not (math.isfinite(lo) and math.isfinite(hi)) or (hi >= v.lo and lo <= v.hi):
        return []
    where = f"x={lo:g}" if lo == hi else f"[{lo:g}, {hi:g}]"
    return [warning(f"peak of term '{t.name}' ({where}) lies outside the universe [{v.lo:g}, {v.hi:g}] of "
                    f"'{v.name}'", t.span, "the term never reaches its full membership; move its peak inside",
                    "peak")]


def _fou(t, v: Variable) -> Out:
    """A footprint that does not fit its shape, or whose interval misses the nominal parameter."""
    f, s = t.fou, t.shape
    if f is None or f.kind in ("interval", "lower"):
        return []
    if f.kind in ("sigma", "mean") and s.kind != "gaussian":
        return [error(f"'fou {f.kind}' needs a gaussian term, but term '{t.name}' is a {s.kind}", f.span,
                      "use 'fou width x[lo, hi]' for a triangle or trapezoid, "
                      "or 'fou lower SHAPE upper SHAPE'", "fou")]
    if f.kind == "width" and s.kind not in ("triangle", "trapezoid"):
        return [error(f"'fou width' needs a triangle or trapezoid term, but term '{t.name}' is a {s.kind}",
                      f.span, "use 'fou sigma [lo, hi]' or 'fou mean [lo, hi]' for a gaussian, or "
                      "'fou lower SHAPE upper SHAPE'", "fou")]
    given = f"[{f.lo:g}, {f.hi:g}]" if f.kind != "explicit" else ""
    if f.kind != "explicit" and not f.lo <= f.hi:  # an inverted interval, already reported
        return []
    if f.kind != "explicit" and not (math.isfinite(f.lo) and math.isfinite(f.hi)):
        return [error(f"{f.kind} interval {given} of term '{t.name}' must be finite", f.span, code="fou")]
    if f.kind == "sigma" and f.lo <= 0:
        return [error(f"sigma interval {given} of term '{t.name}' must have lo > 0", f.span, code="fou")]
    if f.kind == "sigma" and not f.lo <= s.sigma <= f.hi:
        return [error(f"sigma interval {given} of term '{t.name}' must contain its nominal sigma {s.sigma:g}",
                      f.span, f"e.g. fou sigma [{0.8 * s.sigma:g}, {1.2 * s.sigma:g}]", "fou")]
    if f.kind == "mean" and not f.lo <= s.mean <= f.hi:
        return [error(f"mean interval {given} of term '{t.name}' must contain its nominal mean {s.mean:g}",
                      f.span, code="fou")]
    if f.kind == "width" and not 0 < f.lo <= 1 <= f.hi:
        return [error(f"width factors x{given} of term '{t.name}' must satisfy 0 < lo <= 1 <= hi", f.span,
                      "e.g. fou width x[0.8, 1.2]", "fou")]
    if f.kind in ("sigma", "mean", "width") and footprint_problem(t, 1.0):
        return [error(f"footprint {f.kind} {given} of term '{t.name}' is too wide: {footprint_problem(t, 1.0)}",
                      f.span, code="fou")]
    return _explicit(t, v) if f.kind == "explicit" else []


def _explicit(t, v: Variable) -> Out:
    """An explicit pair: lower must lie under upper; the nominal shape should lie between them."""
    f = t.fou
    shapes = (t.shape, f.lower, f.upper)
    if not all(coverage.evaluable(s) for s in shapes):
        return []
    params = [p for s in shapes for p in coverage.positions(s)]
    lo, hi = (v.lo, v.hi) if math.isfinite(v.lo) and math.isfinite(v.hi) and v.lo <= v.hi else (
        min(params) - 10.0, max(params) + 10.0)
    xs = np.unique(np.concatenate([np.linspace(lo, hi, 2001), [p for p in params if lo <= p <= hi]]))
    nom, low, up = (KERNELS[s.kind](xs, **s.params()) for s in shapes)
    bad = np.nonzero(low > up + 1e-12)[0]
    if bad.size:
        i = bad[0]
        return [error(f"lower membership of term '{t.name}' exceeds its upper at x={xs[i]:g} "
                      f"({low[i]:.3g} > {up[i]:.3g})", f.span,
                      "the lower shape must lie under the upper shape everywhere", "fou")]
    out = np.nonzero((nom > up + 1e-12) | (nom < low - 1e-12))[0]
    if out.size:
        i = out[0]
        return [warning(f"nominal shape of term '{t.name}' leaves its footprint at x={xs[i]:g} (lower "
                        f"{low[i]:.3g}, nominal {nom[i]:.3g}, upper {up[i]:.3g})", t.shape.span or t.span,
                        "make the lower shape lie under the nominal one and the upper shape over it", "fou")]
    return []


# ---------------------------------------------------------------- rules and tables


def _condition(c: Controller, ref) -> tuple[Variable | None, Out]:
    """Resolve a variable tested by a rule's condition: an input, or an output of the same controller
    (fuzzylite's chained outputs; `_chained` checks the order of their rules)."""
    var = c.variable(ref.name)
    if var is not None and var.role == "output":
        return var, []
    return _input(c, ref, "")


def _input(c: Controller, ref, where: str) -> tuple[Variable | None, Out]:
    """Resolve a variable used in a condition (or as a table axis)."""
    var = c.variable(ref.name)
    inputs = c.input_names
    if var is None:
        return None, [error(f"unknown variable '{ref.name}'{where} (known inputs: {known(inputs)})", ref.span,
                            did_you_mean(ref.name, inputs), "unknown-variable")]
    if var.role != "input":
        return None, [error(f"output '{ref.name}' cannot be used in a condition{where} (known inputs: "
                            f"{known(inputs)})", ref.span, "conditions test inputs; outputs go after 'then'",
                            "output-in-condition")]
    return var, []


def _output(c: Controller, ref, where: str) -> tuple[Variable | None, Out]:
    """Resolve a variable assigned by a consequent (or a table output)."""
    var = c.variable(ref.name)
    outputs = c.output_names
    if var is None:
        return None, [error(f"unknown output '{ref.name}'{where} (known: {known(outputs)})", ref.span,
                            did_you_mean(ref.name, outputs), "unknown-variable")]
    if var.role != "output":
        return None, [error(f"input '{ref.name}' cannot be assigned by a rule{where} (known outputs: "
                            f"{known(outputs)})", ref.span, "consequents set outputs; inputs go after 'if'",
                            "input-in-consequent")]
    return var, []


def _term(var: Variable | None, ref) -> Out:
    """An unknown term of a resolved variable."""
    if var is None or var.term(ref.name) is not None:
        return []
    return [error(f"unknown term '{ref.name}' for variable '{var.name}' (known: {known(var.term_names)})",
                  ref.span, did_you_mean(ref.name, var.term_names), "unknown-term")]


def _rules_block(c: Controller, block: RulesBlock) -> Out:
    """Names in `if ... then ...` rules, and outputs assigned twice by one rule."""
    out: Out = []
    for rule in block.rules:
        for p in rule.propositions():
            var, problems = _condition(c, p.variable)
            out += problems + (_term(var, p.term) if p.term is not None else [])
        assigned: set[str] = set()
        for a in rule.consequents:
            var, problems = _output(c, a.variable, "")
            out += problems + _term(var, a.term)
            if a.variable.name in assigned:
                out.append(error(f"rule assigns output '{a.variable.name}' twice", a.variable.span,
                                 "keep one assignment per output", "double-assignment"))
            assigned.add(a.variable.name)
    return out


def _table(c: Controller, table: RuleTable) -> Out:
    """The roles of a table's axes and outputs, and the terms of its header, row labels and cells."""
    rows, out = _input(c, table.row_variable, " for the table rows")
    cols, problems = _input(c, table.column_variable, " for the table columns")
    out += problems
    outputs = []
    for ref in table.outputs:
        var, problems = _output(c, ref, " in the table")
        out += problems
        outputs.append(var)
    out += duplicates(((o.name, o.span) for o in table.outputs), "table output")
    if table.condition is not None:
        for p in Rule(antecedent=table.condition, consequents=()).propositions():
            var, problems = (_condition(c, p.variable) if c.variable(p.variable.name) is not None
                             else _input(c, p.variable, " in the table condition"))
            out += problems + (_term(var, p.term) if p.term is not None else [])
    for col in table.columns:
        out += _term(cols, col) if col.name.isidentifier() else []  # a bad header cell is already reported
    for row in table.rows:
        out += _term(rows, row.label)
        for cell in row.cells:
            for var, ref in zip(outputs, cell, strict=False):
                out += _term(var, ref)
    return out


def _assigned(c: Controller) -> Out:
    """Outputs that no rule assigns (a warning, as fuzzylite accepts them: the output is always its `when no
    rule fires` default, or nan)."""
    assigned = {a.variable.name for r in c.rules() for a in r.consequents}
    return [warning(f"no rule assigns output '{v.name}' of controller '{c.name}'", v.span,
                  f"add a rule 'if ... then {v.name} is TERM', or remove the output", "unassigned")
            for v in c.outputs if v.name not in assigned]


def _defaults(c: Controller) -> Out:
    """`when no rule fires` defaults: unknown, repeated or missing outputs."""
    if c.no_fire.kind != "default":
        return []
    out: Out = []
    given: dict[str, object] = {}
    for d in c.no_fire.values:
        name = d.variable.name
        if name not in c.output_names:
            role = "an input, not an output" if name in c.input_names else "not an output"
            out.append(error(f"unknown output '{name}' in 'when no rule fires': '{name}' is {role} (known: "
                             f"{known(c.output_names)})", d.variable.span, did_you_mean(name, c.output_names),
                             "unknown-variable"))
        elif name in given:
            out.append(error(f"default of output '{name}' is given twice", d.variable.span,
                             f"first given at {line(given[name])}", "duplicate"))
        given.setdefault(name, d.variable.span)
    missing = [o for o in c.output_names if o not in given]
    if missing:
        out.append(error(f"'when no rule fires' gives no default for output(s) {', '.join(missing)}",
                         c.no_fire.span, f"add {', '.join(f'{m} = VALUE' for m in missing)}", "no-fire"))
    return out


def _unused(c: Controller) -> Out:
    """Inputs no condition tests; input and output terms no rule names (terms shared by variables declared
    together count as used when any of those variables uses them)."""
    used: set[tuple[str, str]] = set()
    for r in c.rules():
        used |= {(p.variable.name, p.term.name) for p in r.propositions() if p.term is not None}
        used |= {(a.variable.name, a.term.name) for a in r.consequents}
    used_vars = {p.variable.name for r in c.rules() for p in r.propositions() if p.variable.name in c.input_names}
    out: Out = []
    for v in c.inputs:
        if v.name not in used_vars:
            out.append(warning(f"input '{v.name}' of controller '{c.name}' is not used by any rule", v.span,
                               "use it in a rule or remove it", "unused"))
    owners: dict[object, list[tuple[Variable, object]]] = {}
    for v in (*c.inputs, *c.outputs):
        if v.role == "output" or v.name in used_vars:
            for t in v.terms:
                owners.setdefault((v.role, t.span, t.name), []).append((v, t))
    for (role, span, name), pairs in owners.items():
        if not any((v.name, name) in used for v, _ in pairs):
            names = ", ".join(f"'{v.name}'" for v, _ in pairs[:3]) + (", ..." if len(pairs) > 3 else "")
            plural = "s" if len(pairs) > 1 else ""
            out.append(warning(f"term '{name}' of {role}{plural} {names} is never used by a rule", span,
                               "use it in a rule or remove it", "unused"))
    return out


def _key(e) -> tuple:
    """The structure of an antecedent, with the operands of and/or sorted and flattened."""
    if isinstance(e, Proposition):
        return ("is", e.variable.name, e.hedges, e.term.name if e.term is not None else None)
    if isinstance(e, NotExpr):
        return ("not", _key(e.operand))
    flat = []
    for o in e.operands:
        k = _key(o)
        flat += list(k[1]) if k[0] == e.kind else [k]
    return (e.kind, tuple(sorted(flat, key=repr)))


def _repeated_rules(c: Controller) -> Out:
    """Warnings at a rule with the same condition as an earlier one: duplicate, or contradicting it."""
    out: Out = []
    earlier: dict[tuple, list[Rule]] = {}
    for rule in c.rules():
        mine = {a.variable.name: a.term.name for a in rule.consequents}
        for first in earlier.get(_key(rule.antecedent), []):
            theirs = {a.variable.name: a.term.name for a in first.consequents}
            at = line(first.span)
            if theirs == mine:
                out.append(warning(f"duplicate rule in controller '{c.name}': same condition and "
                                   f"consequents as the rule at {at}", rule.span,
                                   f"the earlier rule is at {at}; remove one", "duplicate-rule"))
                break
            clash = [o for o in mine if o in theirs and mine[o] != theirs[o]]
            if clash:
                o = clash[0]
                out.append(warning(f"rule contradicts the rule at {at}: same condition, but '{o}' is "
                                   f"'{mine[o]}' here and '{theirs[o]}' there", rule.span,
                                   f"the earlier rule is at {at}; merge them or change one condition",
                                   "contradiction"))
                break
        earlier.setdefault(_key(rule.antecedent), []).append(rule)
    return out


def _monotonic(c: Controller, v: Variable, t) -> Out:
    """A tsukamoto output's term must be monotonic: a firing degree then gives one x."""
    if t.shape.kind in MONOTONIC_SHAPES:
        return []
    how = c.settings.for_output(v).defuzzifier
    return [error(f"'defuzzify {how}' needs monotonic terms, but term '{t.name}' of output '{v.name}' is a "
                  f"{t.shape.kind}", t.span, f"use one of {', '.join(MONOTONIC_SHAPES)}, or 'defuzzify cos'",
                  "tsukamoto")]


def _chained(c: Controller) -> Out:
    """Conditions on outputs (chained outputs): every rule concluding the output must come before.

    A condition `y is T` reads T's activation by the rules evaluated before it (fuzzylite), so a rule
    concluding `y` after the condition would be silently left out; this also rules out cycles (a rule
    concluding the output it tests, or y testing z testing y). Under `activation highest`, `lowest`,
    `proportional` and `last` a block evaluates all its rules (or runs backwards) before it concludes
    anything, so there the rules concluding `y` must be in an earlier block.
    """
    outputs = set(c.output_names)
    if not any(p.variable.name in outputs for r in c.rules() for p in r.propositions()):
        return []
    rules: list[tuple[int, Rule, bool]] = []  # (block, rule, the block evaluates every rule first)
    for b, source in enumerate(c.body):
        act = (source.activation if isinstance(source, RulesBlock) else None) or c.settings.activation
        batch = act.kind in ("highest", "lowest", "proportional", "last")
        rules += [(b, rule, batch) for rule in (source.rules if isinstance(source, RulesBlock) else source.rules())]
    out: Out = []
    for i, (b, rule, batch) in enumerate(rules):
        for p in rule.propositions():
            name = p.variable.name
            if name not in outputs:
                continue
            late = next(((j, r) for j, (b2, r, _) in enumerate(rules)
                         if any(a.variable.name == name for a in r.consequents)
                         and (j >= i or (batch and b2 == b))), None)
            if late is None:
                continue
            j, other = late
            why = ("this rule concludes it itself" if j == i else f"the rule at {line(other.span)} concludes it "
                   + ("later" if j > i else "in the same block, whose activation evaluates every rule first"))
            out.append(error(f"condition on output '{name}' is evaluated before all the rules concluding it: {why}",
                             p.span, f"move the rules concluding '{name}' before this rule (to an earlier block "
                             "under highest / lowest / proportional / last activation)", "chained-output"))
    return out


def _formula_names(text: str) -> list[str]:
    """The variable names a formula reads (the formula module's, else identifiers not called as functions)."""
    from fuzzyrules.model import formula

    names = getattr(formula, "names", None)
    if names is not None:
        try:
            return list(names(formula.parse_formula(text)))
        except formula.FormulaError:  # already reported where the term was read
            return []
    import re

    return [m.group(1) for m in re.finditer(r"\b([A-Za-z_]\w*)\b(?!\s*\()", text)
            if m.group(1) not in ("pi", "e", "inf", "nan")]


def _values(c: Controller) -> Out:
    """Linear and formula terms: what they may name, and the defuzzifiers that can use them.

    A linear factor names an input; a consequent formula names inputs and the outputs declared before its
    own (their values are final when it is evaluated); an input term's formula names `x` (its input's
    value) and the inputs. Value terms are consequents of `cos` / `weighted_sum`; a tsukamoto defuzzifier
    needs shapes, and a sampled one shapes or formulas of `x` (fuzzylite's Function as a membership function).
    """
    out: Out = []
    inputs = c.input_names
    for v in (*c.inputs, *c.outputs):
        before = c.output_names[: c.output_names.index(v.name)] if v.role == "output" else ()
        how = c.settings.for_output(v).defuzzifier
        for t in v.terms:
            kind = t.shape.kind
            if kind not in ("linear", "formula"):
                continue
            sampled = v.role == "output" and how in INTEGRAL_DEFUZZIFIERS
            if v.role == "output" and how not in ("cos", "weighted_sum") and not (kind == "formula" and sampled):
                out.append(error(f"{kind} term '{t.name}' of output '{v.name}' cannot be defuzzified with "
                                 f"'{how}': it is a value, not a membership function", t.span,
                                 "use 'defuzzify cos' (or weighted_sum) for Takagi-Sugeno outputs", "value-term"))
            if kind == "linear":
                if v.role == "input":
                    out.append(error(f"linear term '{t.name}' of input '{v.name}' is a value, not a membership "
                                     "function", t.span, "linear terms are consequents of outputs", "value-term"))
                for k in t.shape.coefficients:
                    name = k.variable.name
                    if name in inputs:
                        continue
                    what = "an output" if name in c.output_names else "not a variable of this controller"
                    out.append(error(f"linear factor names '{name}', which is {what} (known inputs: "
                                     f"{known(inputs)})", k.span or t.span, did_you_mean(name, inputs),
                                     "unknown-variable"))
                continue
            # a formula sampled as the membership function of its output reads x, the sample point
            allowed = (*inputs, "x") if v.role == "input" else ("x",) if sampled else (*inputs, *before)
            for name in dict.fromkeys(_formula_names(t.shape.text)):
                if name in allowed:
                    continue
                if v.role == "output" and name in c.output_names:
                    why = (f"output '{v.name}' itself" if name == v.name else
                           f"output '{name}', declared after '{v.name}'")
                    out.append(error(f"formula of term '{t.name}' reads {why}: its value is not known yet",
                                     t.shape.span or t.span, "a formula may read the inputs and the outputs "
                                     "declared before its own; reorder the outputs", "formula-order"))
                else:
                    out.append(error(f"formula of term '{t.name}' names unknown variable '{name}' (known: "
                                     f"{known(allowed)})", t.shape.span or t.span, did_you_mean(name, allowed),
                                     "unknown-variable"))
    return out


# ---------------------------------------------------------------- coverage


def _coverage(c: Controller) -> Out:
    """The coverage findings (see `coverage.analyze`): at most five per kind, then a count."""
    result = coverage.analyze(c)
    out: Out = [Diagnostic("note", n, c.span, None, "coverage") for n in result.notes]
    defaults = c.no_fire.kind == "default"
    for kind, output in dict.fromkeys((r.kind, r.output) for r in result.regions):
        regions = result.of_kind(kind, output)
        for region in regions[:5]:
            out.append(_region_diagnostic(c, region, defaults))
        more = len(regions) - 5
        if more > 0:
            plus = "at least " if result.truncated else ""
            message = f"and {plus}{more} more such regions in controller '{c.name}'"
            out.append(Diagnostic("note", message, c.span, None, "coverage"))
    return out


def _region_diagnostic(c: Controller, region: coverage.Region, defaults: bool) -> Diagnostic:
    """A warning at the controller's name; a note when `when no rule fires` defaults cover the region."""
    where = region.describe()
    if region.kind == "upper-only":
        return warning(f"only upper firing in controller '{c.name}' for {where}: some rule's upper firing "
                       "is > 0 but every rule's lower firing is 0", c.span,
                       "widen the lower membership functions there, or add rules for that region",
                       "coverage")
    what = "no rule fires" if region.kind == "no-fire" else f"no rule for output '{region.output}' fires"
    message = f"{what} in controller '{c.name}' for {where}"
    if defaults:
        hint = "the 'when no rule fires' defaults apply there"
        return Diagnostic("note", message, c.span, hint, "coverage")
    hint = "add rules for that region, or a 'when no rule fires' default"
    return warning(message, c.span, hint, "coverage")


# ---------------------------------------------------------------- interval type-2


def it2_problems(c: Controller) -> Out:
    """What an IT2 evaluation of `c` cannot do, located (`ControllerEvaluator(kind="it2")` refuses them).

    IT2 has centre of sets and the centroid type reduction over one set of operators; everything the T1
    general path adds (other defuzzifiers and activations, per-block or per-output settings, locks, linear /
    formula consequents, conditions on outputs) has no interval meaning here.
    """
    return [error(f"interval type-2 evaluation does not support {what}", span,
                  "evaluate this controller as t1 (kind='t1'), or use only what IT2 supports: centre of sets or "
                  "centroid, general activation, one set of operators", "it2")
            for what, span in general_features(c)]
