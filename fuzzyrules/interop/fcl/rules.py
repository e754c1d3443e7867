"""Reading FCL rule blocks: their AND / OR / ACT / ACCU lines and `RULE n : IF ... THEN ... [WITH w];`.

`AND : X` also sets OR to its De Morgan partner and `OR : X` sets AND, as in jFuzzyLogic; NOT binds
tighter than AND, AND than OR.
"""

from __future__ import annotations

from fuzzyrules.errors import error
from fuzzyrules.interop.common import number
from fuzzyrules.interop.fcl.names import ACCU_METHODS, ACT_METHODS, AND_METHODS, OR_METHODS
from fuzzyrules.interop.fcl.tokens import SECTIONS, Syntax
from fuzzyrules.interop.reading import unknown_name
from fuzzyrules.model.base import Ref
from fuzzyrules.model.rules import AndExpr, Assignment, NotExpr, OrExpr, Proposition, Rule


class RuleReading:
    """The `Reader`'s methods for RULEBLOCKs (on `tokens.Tokens`)."""

    def ruleblock(self) -> dict:
        start = self.expect("RULEBLOCK")
        block = {"span": start.span, "t_norm": None, "s_norm": None, "implication": None, "accu": None,
                 "rules": []}
        if self.tok.kind == "name" and not self.at("AND", "OR", "ACT", "ACCU", "RULE", "END_RULEBLOCK"):
            self.next()
        while not self.at("END_RULEBLOCK"):
            try:
                key = self.tok.key()
                if key in ("AND", "OR", "ACT", "ACCU"):
                    tok = self.next()
                    self.expect(":")
                    method = self.name(f"an {key} method")
                    table = {"AND": AND_METHODS, "OR": OR_METHODS, "ACT": ACT_METHODS, "ACCU": ACCU_METHODS}[key]
                    if method.key() not in table:
                        self.out.append(unknown_name(f"{key} method", method.text, table, method.span, "import-unknown",
                                                like=method.key()))
                    elif key in ("AND", "OR"):
                        if block["rules"]:  # jFuzzyLogic refuses it: the rules before used the old pair
                            self.out.append(error(f"{key} must come before the rules", tok.span,
                                                  code="import-syntax"))
                        block["t_norm"], block["s_norm"] = table[method.key()]
                    elif key == "ACT":
                        block["implication"] = table[method.key()]
                    else:
                        block["accu"] = (table[method.key()], method.span)
                    self.expect(";")
                elif key == "RULE":
                    block["rules"].append(self.rule())
                else:
                    self.expect("RULE", what="RULE, AND, OR, ACT, ACCU or END_RULEBLOCK")
            except Syntax:
                self.recover("END_RULEBLOCK", *SECTIONS)
                if self.at(*SECTIONS):
                    return block
        self.next()
        return block

    def rule(self) -> Rule:
        start = self.expect("RULE")
        if self.tok.kind in ("number", "name"):
            self.next()
        self.expect(":")
        self.expect("IF")
        self.mixed = False
        antecedent = self.disjunction()
        self.expect("THEN")
        consequents = [self.consequent()]
        while self.at(",", "AND"):
            self.next()
            consequents.append(self.consequent())
        weight = 1.0
        if self.at("WITH"):
            tok = self.next()
            weight = self.signed("the weight")
            if not 0 <= weight <= 1:
                self.out.append(error(f"rule weight must lie in [0, 1], got {number(weight)}", tok.span,
                                      code="import-rule"))
                weight = min(max(weight, 0.0), 1.0)
        span = self.span_from(start)
        self.expect(";")
        return Rule(antecedent=antecedent, consequents=tuple(consequents), weight=weight, span=span)

    def disjunction(self):
        start = self.tok
        operands = [self.conjunction()]
        while self.at("OR"):
            self.next()
            operands.append(self.conjunction())
        return operands[0] if len(operands) == 1 else OrExpr(operands=tuple(operands), span=self.span_from(start))

    def conjunction(self):
        start = self.tok
        operands = [self.negation()]
        while self.at("AND"):
            self.next()
            operands.append(self.negation())
        return operands[0] if len(operands) == 1 else AndExpr(operands=tuple(operands), span=self.span_from(start))

    def negation(self):
        start = self.tok
        if self.at("NOT"):
            self.next()
            return NotExpr(operand=self.negation(), span=self.span_from(start))
        if self.at("("):
            self.next()
            inner = self.disjunction()
            self.expect(")")
            return inner
        var = self.name("a variable name")
        self.expect("IS")
        hedges = ()
        if self.at("NOT"):
            self.next()
            hedges = ("not",)
        term = self.name("a term name")
        return Proposition(variable=Ref(name=var.text, span=var.span), term=Ref(name=term.text, span=term.span),
                           hedges=hedges, span=self.span_from(start))

    def consequent(self) -> Assignment:
        start = self.tok
        var = self.name("an output name")
        self.expect("IS")
        if self.at("NOT"):
            self.out.append(error("a negated consequent cannot be imported", self.tok.span, code="import-rule"))
            self.next()
        term = self.name("a term name")
        return Assignment(variable=Ref(name=var.text, span=var.span), term=Ref(name=term.text, span=term.span),
                          span=self.span_from(start))
