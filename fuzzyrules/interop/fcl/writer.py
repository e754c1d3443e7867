"""`write_fcl`: the type-1 part of a controller as FCL text (one FUNCTION_BLOCK), as jFuzzyLogic reads it."""

from __future__ import annotations

import math
import re

from fuzzyrules.errors import Diagnostic, warning
from fuzzyrules.interop.common import number
from fuzzyrules.interop.fcl.names import (
    ACCU_OUT, ACT_OUT, AND_METHODS, AND_OUT, DEFUZZ_OUT, FUNCTIONS_OUT, JFUZZY_RESOLUTION, OR_METHODS, SHAPES_OUT,
)
from fuzzyrules.interop.writing import Writer, clamp_note, write_with
from fuzzyrules.model import terms as mt
from fuzzyrules.model.controller import INTEGRAL_DEFUZZIFIERS, Controller
from fuzzyrules.model.document import Document
from fuzzyrules.model.rules import AndExpr, NotExpr, Proposition, Rule
from fuzzyrules.model.variables import Variable


class FclWriter(Writer):
    """One controller as FCL text; what FCL cannot say is an error in `self.out` at its span."""

    FORMAT = "FCL"

    def text(self) -> str:
        c, s = self.c, self.c.settings
        lines = [f"FUNCTION_BLOCK {c.name}", "", "VAR_INPUT"]
        lines += [f"\t{v.name} : REAL;" for v in c.inputs] + ["END_VAR", "", "VAR_OUTPUT"]
        lines += [f"\t{v.name} : REAL;" for v in c.outputs] + ["END_VAR", ""]
        if s.activation.kind != "general":
            self.refuse(f"jFuzzyLogic has no rule activation '{s.activation.kind}'", s.activation.span or c.span)
        clamp_note(c, "jFuzzyLogic", self.out)
        for v in c.inputs:
            lines += [f"FUZZIFY {v.name}"] + [f"\tTERM {t.name} := {self.term(t, v)};" for t in v.terms]
            lines += self.range(v) + ["END_FUZZIFY", ""]
        for v in c.outputs:
            lines += [f"DEFUZZIFY {v.name}"] + [f"\tTERM {t.name} := {self.term(t, v)};" for t in v.terms]
            lines += [f"\tMETHOD : {self.method(v)};", f"\tDEFAULT := {self.default(v)};",
                      *self.range(v), "END_DEFUZZIFY", ""]
        accu = self.accu()
        for k, source in enumerate(c.body, start=1):
            t_norm = getattr(source, "t_norm", None) or s.t_norm
            s_norm = getattr(source, "s_norm", None) or s.s_norm
            implication = getattr(source, "implication", None) or s.implication
            rules = source.rules if source.kind == "rules" else source.rules()
            lines += [f"RULEBLOCK No{k}", f"\t{self.connectives(t_norm, s_norm, rules, source.span)};"]
            if implication not in ACT_OUT:
                self.refuse(f"jFuzzyLogic's ACT is MIN or PROD, not '{implication}'", source.span)
            lines += [f"\tACT : {ACT_OUT.get(implication, 'MIN')};", f"\tACCU : {accu};"]
            if getattr(source, "activation", None) is not None and source.activation.kind != "general":
                self.refuse(f"jFuzzyLogic has no rule activation '{source.activation.kind}'", source.span)
            lines += [f"\tRULE {n} : {self.rule(r)};" for n, r in enumerate(rules, start=1)]
            lines += ["END_RULEBLOCK", ""]
        return "\n".join(lines + ["END_FUNCTION_BLOCK"]) + "\n"

    def range(self, v: Variable) -> list[str]:
        """RANGE, but none for an empty universe (jFuzzyLogic refuses min = max; it estimates the same)."""
        return [f"\tRANGE := ({number(v.lo)} .. {number(v.hi)});"] if v.lo < v.hi else []

    def connectives(self, t_norm: str, s_norm: str, rules, span) -> str:
        """`AND : X` (which also sets OR), or `OR : X` when only OR is used: jFuzzyLogic pairs them."""
        if (t_norm, s_norm) in AND_OUT:
            return f"AND : {AND_OUT[(t_norm, s_norm)]}"
        uses = {k for r in rules for k in _connectives(r.antecedent)}
        for key, table in (("AND", AND_METHODS), ("OR", OR_METHODS)):
            wanted = t_norm if key == "AND" else s_norm
            for name, pair in table.items():
                if pair[0 if key == "AND" else 1] == wanted and not (uses - {key.lower()}):
                    return f"{key} : {name}"
        self.refuse(f"jFuzzyLogic pairs each AND with one OR; and {t_norm} with or {s_norm} is no such pair",
                    span, "use min/max, product/probor, lukasiewicz/bounded, drastic/drastic, nilpotent/nilpotent "
                          "or hamacher/einstein")
        return "AND : MIN"

    def accu(self) -> str:
        c, s = self.c, self.c.settings
        for v in c.outputs:
            if v.aggregation not in (None, s.aggregation):
                self.refuse(f"output '{v.name}' sets its own aggregation; jFuzzyLogic's ACCU is per rule block",
                            v.span)
        agg = s.aggregation if s.aggregation is not None else (
            "max" if any(s.for_output(v).defuzzifier in INTEGRAL_DEFUZZIFIERS for v in c.outputs) else None)
        if agg is None:  # weighted defuzzifiers with each rule on its own: SUM keeps the rules apart
            agg = "sum"
        if agg not in ACCU_OUT:
            self.refuse(f"jFuzzyLogic has no ACCU for '{agg}'", c.span)
            return "MAX"
        return ACCU_OUT[agg]

    def method(self, v: Variable) -> str:
        s = self.c.settings.for_output(v)
        if s.defuzzifier not in DEFUZZ_OUT:
            self.refuse(f"jFuzzyLogic has no defuzzifier '{s.defuzzifier}'", v.span)
            return "COG"
        if s.defuzzifier in INTEGRAL_DEFUZZIFIERS and (s.resolution, s.sampling) != (JFUZZY_RESOLUTION, "left"):
            self.out.append(warning(f"jFuzzyLogic samples '{v.name}' at {JFUZZY_RESOLUTION} left points; this "
                                    f"controller samples {s.resolution} ({s.sampling}): results differ slightly",
                                    v.span, code="export"))
        if v.lock_range:
            self.refuse(f"output '{v.name}' locks its range", v.span)
        return DEFUZZ_OUT[s.defuzzifier]

    def default(self, v: Variable) -> str:
        no_fire = self.c.no_fire
        value = no_fire.value(v.name) if no_fire.kind == "default" else None
        if no_fire.kind == "error":
            self.out.append(warning(f"jFuzzyLogic keeps the previous '{v.name}' when no rule fires, where this "
                                    "controller raises an error", no_fire.span or self.c.span, code="export"))
            return "NC"
        if value is None or math.isnan(value):
            if not v.lock_previous:
                self.refuse(f"'{v.name}' is nan when no rule fires; jFuzzyLogic keeps the previous value",
                            no_fire.span or v.span, "add 'lock previous' to the output")
            return "NC"
        if v.lock_previous:
            self.refuse(f"'{v.name}' both has a default and locks its previous value", v.span)
        return number(value)

    def term(self, t: mt.Term, v: Variable) -> str:
        s = t.shape
        self.footprint_note(t)
        self.full_height(t, "FCL terms")
        if s.kind == "discrete":
            return " ".join(f"({number(x)}, {number(y)})" for x, y in s.points)
        if s.kind == "cosine":
            return f"COSINE {number(s.width / 2)} {number(s.center)}"
        if s.kind == "sigmoid_difference":
            if not (s.rising == s.falling and ((s.rising >= 0 and s.left <= s.right) or
                                               (s.rising <= 0 and s.left >= s.right))):
                self.out.append(warning(f"term '{t.name}': jFuzzyLogic's DSIGM is max(s1 - s2, 0), not |s1 - s2|",
                                        s.span or t.span, code="export"))
        if s.kind in SHAPES_OUT:
            fcl, fields = SHAPES_OUT[s.kind]
            return f"{fcl} " + " ".join(number(getattr(s, f)) for f in fields)
        if s.kind == "constant" and v.role == "output":
            return number(s.value)
        if s.kind == "rectangle" and v.role == "input" and s.a == s.b:
            return number(s.a)
        if s.kind == "formula" and v.role == "output":
            return "FUNCTION " + self.formula(s.text, s.span or t.span)
        self.refuse(f"FCL has no membership function for {s.kind} (term '{t.name}' of '{v.name}')",
                    s.span or t.span, "FCL has points, TRIAN, TRAPE, GAUSS, GAUSS2, GBELL, SIGM, DSIGM, COSINE, "
                                      "singletons and FUNCTION outputs")
        return "0"

    def formula(self, text: str, span) -> str:
        def name(m: re.Match) -> str:
            word = m.group(1)
            if word not in FUNCTIONS_OUT:
                self.refuse(f"jFuzzyLogic has no function '{word}'", span,
                            f"it has {', '.join(sorted(FUNCTIONS_OUT))}")
                return word
            return FUNCTIONS_OUT[word]
        return re.sub(r"\b([A-Za-z_]\w*)\s*(?=\()", name, text)

    def rule(self, r: Rule) -> str:
        text = f"IF {self.condition(r.antecedent, top=True)} THEN " + ", ".join(
            f"{a.variable.name} IS {a.term.name}" for a in r.consequents)
        return text + (f" WITH {number(r.weight)}" if r.weight != 1.0 else "")

    def condition(self, e, top: bool = False) -> str:
        if isinstance(e, Proposition):
            hedges = e.hedges
            if e.term is None or hedges not in ((), ("not",)):
                self.refuse(f"FCL has no hedge '{' '.join(hedges)}'", e.span, "only 'not' is FCL")
            term = e.term.name if e.term is not None else "?"
            return f"{e.variable.name} IS {'NOT ' if hedges == ('not',) else ''}{term}"
        if isinstance(e, NotExpr):
            return f"NOT ({self.condition(e.operand, top=True)})"
        joiner = " AND " if isinstance(e, AndExpr) else " OR "
        inner = joiner.join(self.condition(o) for o in e.operands)
        return inner if top else f"({inner})"


def _connectives(e) -> set[str]:
    if isinstance(e, Proposition):
        return set()
    if isinstance(e, NotExpr):
        return _connectives(e.operand)
    own = {"and" if isinstance(e, AndExpr) else "or"}
    return own.union(*(_connectives(o) for o in e.operands))


def write_fcl(source: Document | Controller, diagnostics: list[Diagnostic] | None = None, *,
              name: str | None = None) -> str:
    """The type-1 part of a controller as FCL text (one FUNCTION_BLOCK).

    Raises `ModelError` with every problem when something cannot be said in FCL (hedges other than
    `not`, a term kind FCL lacks, an AND/OR pair jFuzzyLogic cannot set, ...); warnings and notes
    (approximations) go to `diagnostics`.
    """
    return write_with(FclWriter, source, name, diagnostics, "an .fcl file")
