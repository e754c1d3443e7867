"""`write_fll`: the T1 part of a controller as FLL, every default stated so fuzzylite reads the same engine."""

from __future__ import annotations

import math

from fuzzyrules.errors import Diagnostic, error
from fuzzyrules.interop.common import number
from fuzzyrules.interop.fll.names import FL_OUT
from fuzzyrules.interop.writing import controller_of, export_note, linear_values, nested, refuse
from fuzzyrules.model import terms as mt
from fuzzyrules.model.controller import INTEGRAL_DEFUZZIFIERS, Controller, Settings
from fuzzyrules.model.document import Document
from fuzzyrules.model.rules import Activation, AndExpr, NotExpr, Proposition, Rule, RulesBlock, RuleTable
from fuzzyrules.model.variables import Variable


def write_fll(source: Document | Controller, name: str | None = None,
              diagnostics: list[Diagnostic] | None = None) -> str:
    """The T1 part of a controller as FLL (every default stated, so that fuzzylite reads the same engine).

    What FLL cannot hold is reported: notes in `diagnostics` (when given) for what is dropped (IT2
    footprints, units, the type reducer, a sampling other than fuzzylite's midpoints), `ModelError` for
    what cannot be written at all (`not (...)` over a compound condition).
    """
    c = controller_of(source, name, "FLL")
    sources = source.sources() if isinstance(source, Document) else {}
    problems: list[Diagnostic] = []
    if isinstance(source, Document) and source.systems:
        names = ", ".join(s.name for s in source.systems)
        problems.append(export_note(f"systems are not exported to FLL: {names}", None))
    lines = [f"Engine: {c.name}"]
    inputs = c.input_names
    for v in c.inputs:
        lines += [f"InputVariable: {v.name}", "  enabled: true", f"  range: {number(v.lo)} {number(v.hi)}",
                  f"  lock-range: {str(v.outside == 'clamp').lower()}"]  # fuzzylite clamps with lock-range
        lines += [f"  term: {_term_fll(t, inputs, problems)}" for t in v.terms]
    defaults = {d.variable.name: d.value for d in c.no_fire.values} if c.no_fire.kind == "default" else {}
    if c.no_fire.kind == "error":
        problems.append(export_note("FLL has no 'when no rule fires: error': the outputs default to nan",
                                    c.no_fire.span))
    for v in c.outputs:
        s = c.settings.for_output(v)
        aggregation = s.aggregation_or_default
        lines += [f"OutputVariable: {v.name}", "  enabled: true", f"  range: {number(v.lo)} {number(v.hi)}",
                  f"  lock-range: {str(v.lock_range).lower()}",
                  f"  aggregation: {FL_OUT['s'][aggregation] if aggregation else 'none'}",
                  f"  defuzzifier: {_defuzzifier_fll(s, v, problems)}",
                  f"  default: {number(defaults.get(v.name, math.nan))}",
                  f"  lock-previous: {str(v.lock_previous).lower()}"]
        lines += [f"  term: {_term_fll(t, inputs, problems)}" for t in v.terms]
    for rule_source in c.body:
        lines += _block_fll(c, rule_source, problems)
    _dropped(c, problems)
    refuse(problems, diagnostics, sources)
    return "\n".join(lines) + "\n"


def _dropped(c: Controller, problems: list[Diagnostic]) -> None:
    """Notes for the parts of `c` that FLL cannot hold."""
    fou = [f"{v.name}.{t.name}" for v in (*c.inputs, *c.outputs) for t in v.terms if t.fou is not None]
    if fou:
        problems.append(export_note(f"IT2 footprints are dropped (FLL is type-1): {', '.join(fou)}", c.span))
    if c.settings.reducer != Settings().reducer:
        problems.append(export_note(f"the type reducer ({c.settings.reducer}) is dropped", c.settings.span))
    units = [v.name for v in (*c.inputs, *c.outputs) if v.unit]
    if units:
        problems.append(export_note(f"units are dropped (FLL has none): {', '.join(units)}", c.span))


def _term_fll(t: mt.Term, inputs: tuple[str, ...], problems: list[Diagnostic]) -> str:
    s = t.shape
    if s.kind == "constant":
        return f"{t.name} Constant {number(s.value)}"
    if s.kind == "linear":
        values, stray = linear_values(s, inputs)
        if stray:
            problems.append(error(f"linear term '{t.name}' has factors of non-inputs ({', '.join(stray)}): FLL's "
                                  "Linear takes one factor per input", t.span, code="export"))
        return f"{t.name} Linear {' '.join(number(v) for v in values)}"
    if s.kind == "formula":
        return f"{t.name} Function {s.text}"
    if s.kind == "discrete":
        values = [number(v) for p in s.points for v in p]
    else:
        values = [number(getattr(s, n)) for n in mt.positional_params(type(s))]
    if s.height != 1.0:
        values.append(number(s.height))
    return f"{t.name} {FL_OUT['terms'].get(s.kind, 'Discrete')} {' '.join(values)}"


def _defuzzifier_fll(s: Settings, v: Variable, problems: list[Diagnostic]) -> str:
    if s.defuzzifier in INTEGRAL_DEFUZZIFIERS:
        if s.sampling != "midpoint":
            problems.append(export_note(f"output '{v.name}' samples '{s.sampling}'; fuzzylite samples midpoints, "
                                        "so its results differ slightly", v.span))
        return f"{FL_OUT['integral'][s.defuzzifier]} {s.resolution}"
    if s.defuzzifier in ("cos", "weighted_sum"):
        shapes = [t.name for t in v.terms if t.shape.kind not in ("constant", "linear", "formula")]
        if shapes:
            problems.append(export_note(f"output '{v.name}': fuzzylite's TakagiSugeno weighs the membership of "
                                        f"{', '.join(shapes)} at the firing degree, not their centroids", v.span))
    return FL_OUT["weighted"][s.defuzzifier]


def _activation_fll(a: Activation) -> str:
    name = FL_OUT["activation"][a.kind]
    if a.kind in ("first", "last"):
        return f"{name} {a.rules} {number(a.threshold)}"
    if a.kind in ("highest", "lowest"):
        return f"{name} {a.rules}"
    if a.kind == "threshold":
        return f"{name} {FL_OUT['comparator'][a.comparison]} {number(a.threshold)}"
    return name


def _block_fll(c: Controller, source: RulesBlock | RuleTable, problems: list[Diagnostic]) -> list[str]:
    s = c.settings
    block = source if isinstance(source, RulesBlock) else None
    t_norm = (block and block.t_norm) or s.t_norm
    s_norm = (block and block.s_norm) or s.s_norm
    implication = (block and block.implication) or s.implication
    activation = (block and block.activation) or s.activation
    lines = ["RuleBlock: ", "  enabled: true", f"  conjunction: {FL_OUT['t'][t_norm]}",
             f"  disjunction: {FL_OUT['s'][s_norm]}", f"  implication: {FL_OUT['t'][implication]}",
             f"  activation: {_activation_fll(activation)}"]
    rules = source.rules if block is not None else source.rules()
    for rule in rules:
        try:
            lines.append(f"  rule: {_rule_fll(rule)}")
        except ValueError as e:
            problems.append(error(str(e), rule.span, "rewrite the condition with 'is not' on each proposition",
                                  "export"))
    return lines


def _rule_fll(rule: Rule) -> str:
    """A rule in FLL. fuzzylite carries a conclusion's hedges into the later ones (see `consequents`), so each
    conclusion states only the hedges it adds to the one before; a rule whose hedges do not nest so is
    refused (write it as one rule per output)."""
    parts, before = [], ()
    for a in sorted(rule.consequents, key=lambda a: len(a.hedges)):
        if a.hedges[len(a.hedges) - len(before):] != before:
            raise ValueError(f"the hedges of '{a.variable.name} is {' '.join(a.hedges)} {a.term.name}' cannot be "
                             "said in FLL, where a conclusion's hedges carry into the later ones")
        own = a.hedges[:len(a.hedges) - len(before)]
        parts.append(" ".join((a.variable.name, "is", *own, a.term.name)))
        before = a.hedges
    then = " and ".join(parts)
    weight = f" with {number(rule.weight)}" if rule.weight != 1.0 else ""
    return f"if {_expr_fll(rule.antecedent)} then {then}{weight}"


def _expr_fll(e, parent: type | None = None, hedges: tuple[str, ...] = ()) -> str:
    """An antecedent in FLL: fuzzylite negates propositions only (the `not` hedge)."""
    if isinstance(e, Proposition):
        words = [e.variable.name, "is", *hedges, *e.hedges] + ([e.term.name] if e.term is not None else [])
        return " ".join(words)
    if isinstance(e, NotExpr):
        if isinstance(e.operand, (Proposition, NotExpr)):
            return _expr_fll(e.operand, parent, (*hedges, "not"))
        raise ValueError("FLL cannot negate a compound condition ('not (...)')")
    word = "and" if isinstance(e, AndExpr) else "or"
    text = f" {word} ".join(_expr_fll(o, type(e)) for o in e.operands)
    return f"({text})" if nested(e, parent) else text
