"""Reading the `[Rules]` section: `in1 in2 ..., out1 ... (weight) : connective`, one rule a line.

Term numbers index the variable's MFs (0: not used, negative: `not`); a decimal part is a hedge
(`names.HEDGE_DECIMALS`, Octave's reading); the connective is 1 (AND) or 2 (OR).
"""

from __future__ import annotations

import math
import re

from fuzzyrules.errors import error, warning
from fuzzyrules.interop.common import number
from fuzzyrules.interop.fis.names import HEDGE_DECIMALS
from fuzzyrules.interop.fis.sections import RULE, Section
from fuzzyrules.model.base import Ref
from fuzzyrules.model.rules import AndExpr, Assignment, OrExpr, Proposition, Rule
from fuzzyrules.model.variables import Variable


class RuleReading:
    """The `Reader`'s methods for `[Rules]` (on `sections.Source`)."""

    def rules(self, section: Section, inputs: list[Variable], outputs: list[Variable]) -> list[Rule]:
        out = []
        for text, n in section.lines:
            body = re.split(r"[%#]", text, maxsplit=1)[0].rstrip()
            if not body.strip():
                continue
            m = RULE.match(body)
            if not m:
                self.out.append(error("cannot read this rule", self.at(n, 1, len(body)),
                                      "a rule reads 'in1 in2 ..., out1 ... (weight) : connective', e.g. "
                                      "'1 2, 1 (1) : 1'", "import-syntax"))
                continue
            rule = self.rule(m, n, inputs, outputs)
            if rule is not None:
                out.append(rule)
        return out

    def indices(self, m: re.Match, group: int, n: int, variables: list[Variable], side: str) -> list[int] | None:
        values = self.numbers(m.group(group), n, m.start(group) + 1)
        span = self.at(n, m.start(group) + 1, max(1, len(m.group(group))))
        if len(values) != len(variables):
            self.out.append(error(f"rule gives {len(values)} {side} term number(s), but the system has "
                                  f"{len(variables)} {side}s", span, code="import-rule"))
            return None
        ok, out = True, []
        for v, var in zip(values, variables):
            whole, hedge = divmod(abs(v), 1) if math.isfinite(v) else (0, 0)
            hedge = round(hedge, 6)
            if not math.isfinite(v):
                ok = False
            elif whole > len(var.terms) or hedge not in HEDGE_DECIMALS or (hedge and not whole):
                self.out.append(error(f"no term {number(v)} in {side} '{var.name}' (it has {len(var.terms)})",
                                      span, "a decimal part is a hedge: .05 somewhat, .2 very, .3 extremely, "
                                      ".4 very very" if hedge else None, "import-rule"))
                ok = False
            else:
                if hedge == 0.3:  # Octave: mu^3; fuzzylite's importer (and its reference data): Extremely
                    self.out.append(warning(f"hedge .3 on '{var.name}' is read as 'extremely' (fuzzylite's "
                                            "reading); Octave's fuzzy-logic-toolkit computes mu^3", span,
                                            code="import-semantics"))
                out.append((int(math.copysign(whole, v)), HEDGE_DECIMALS[hedge]))
        return out if ok else None

    def rule(self, m: re.Match, n: int, inputs: list[Variable], outputs: list[Variable]) -> Rule | None:
        span = self.at(n, m.start(1) + 1, m.end(4) - m.start(1))
        ins = self.indices(m, 1, n, inputs, "input")
        outs = self.indices(m, 2, n, outputs, "output")
        weight = self.numbers(m.group(3), n, m.start(3) + 1)
        connective = m.group(4)
        if connective not in ("1", "2"):
            self.out.append(error(f"rule connective must be 1 (AND) or 2 (OR), got {connective}",
                                  self.at(n, m.start(4) + 1, len(connective)), code="import-rule"))
            return None
        if len(weight) != 1 or not math.isfinite(weight[0]) or not 0 <= weight[0] <= 1:
            if len(weight) == 1 and math.isfinite(weight[0]):
                self.out.append(error(f"rule weight must lie in [0, 1], got {number(weight[0])}",
                                      self.at(n, m.start(3) + 1, len(m.group(3))), code="import-rule"))
            return None
        if ins is None or outs is None:
            return None
        if any(o < 0 for o, _ in outs):
            self.out.append(error("a negated consequent (negative output term number) cannot be imported",
                                  self.at(n, m.start(2) + 1, len(m.group(2))), code="import-rule"))
            return None
        if not any(o for o, _ in outs):
            self.out.append(error("rule assigns no output (every output term number is 0)",
                                  self.at(n, m.start(2) + 1, len(m.group(2))), code="import-rule"))
            return None
        props = []
        for (i, hedges), var in zip(ins, inputs):
            if i == 0:
                continue
            props.append(Proposition(variable=Ref(name=var.name, span=span), span=span,
                                     term=Ref(name=var.terms[abs(i) - 1].name, span=span),
                                     hedges=(("not",) if i < 0 else ()) + hedges))
        if not props:  # every input "don't care": the rule always fires
            props = [Proposition(variable=Ref(name=inputs[0].name, span=span), term=None, hedges=("any",),
                                 span=span)] if inputs else []
        if not props:
            self.out.append(error("rule has no condition and the system no input", span, code="import-rule"))
            return None
        antecedent = props[0] if len(props) == 1 else (AndExpr if connective == "1" else OrExpr)(
            operands=tuple(props), span=span)
        # A hedge on an output term modifies the rule's firing for that output (how fuzzylite reads it).
        consequents = tuple(Assignment(variable=Ref(name=var.name, span=span),
                                       term=Ref(name=var.terms[o - 1].name, span=span), hedges=hedges, span=span)
                            for (o, hedges), var in zip(outs, outputs) if o)
        return Rule(antecedent=antecedent, consequents=consequents, weight=weight[0], span=span)
