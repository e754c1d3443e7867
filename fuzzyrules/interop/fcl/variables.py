"""Reading FCL variables: VAR_INPUT / VAR_OUTPUT declarations, FUZZIFY / DEFUZZIFY blocks and their terms.

A number as a term is a singleton: on an output a crisp value, on an input 1 at exactly that x.
"""

from __future__ import annotations

import math
import re

from fuzzyrules.errors import Span, error, warning
from fuzzyrules.interop.common import make, number
from fuzzyrules.interop.fcl.names import DEFUZZ_METHODS, FUNCTIONS, SHAPES
from fuzzyrules.interop.fcl.tokens import SECTIONS, Syntax, Tok
from fuzzyrules.interop.reading import unknown_name
from fuzzyrules.model import terms as mt
from fuzzyrules.suggest import did_you_mean


class VariableReading:
    """The `Reader`'s methods for declarations and (DE)FUZZIFY blocks (on `tokens.Tokens`)."""

    def declarations(self) -> None:
        role = "input" if self.next().key() == "VAR_INPUT" else "output"
        while not self.at("END_VAR"):
            try:
                tok = self.name("a variable name or END_VAR")
                self.expect(":")
                kind = self.name("REAL")
                if kind.key() != "REAL":
                    self.out.append(warning(f"type {kind.text} is read as REAL", kind.span, code="import-ignored"))
                self.expect(";")
                bounds = self.range() if self.at("RANGE") else None
                if tok.text in self.declared:
                    self.out.append(error(f"variable '{tok.text}' is declared twice", tok.span,
                                          code="import-duplicate"))
                    continue
                self.declared[tok.text] = (role, tok.span, bounds)
            except Syntax:
                self.recover("END_VAR")
        self.next()

    def range(self) -> tuple[float, float] | None:
        tok = self.expect("RANGE")
        self.expect(":=")
        self.expect("(")
        lo = self.signed("the range's minimum")
        self.expect("..")
        hi = self.signed("the range's maximum")
        self.expect(")")
        self.expect(";")
        if not lo < hi:  # jFuzzyLogic refuses it too
            self.out.append(error(f"RANGE minimum {number(lo)} must be below its maximum {number(hi)}", tok.span,
                                  code="import-parameter"))
            return None
        return lo, hi

    def fuzzify(self) -> None:
        head = self.next()
        role = "input" if head.key() == "FUZZIFY" else "output"
        end = "END_FUZZIFY" if role == "input" else "END_DEFUZZIFY"
        tok = self.name("a variable name")
        declared = self.declared.get(tok.text)
        if declared is None:
            self.out.append(error(f"{head.text} of undeclared variable '{tok.text}'", tok.span,
                                  did_you_mean(tok.text, self.declared) or
                                  f"declare it in {'VAR_INPUT' if role == 'input' else 'VAR_OUTPUT'}",
                                  "import-unknown"))
        elif declared[0] != role:
            self.out.append(error(f"{head.text} of {declared[0]} '{tok.text}'", tok.span,
                                  "FUZZIFY inputs, DEFUZZIFY outputs", "import-syntax"))
        v = self.variables.setdefault(tok.text, {"role": role, "span": tok.span, "terms": [], "range": None,
                                                 "method": None, "default": None})
        while not self.at(end):
            try:
                if self.at("TERM"):
                    self.next()
                    name = self.name("a term name")
                    self.expect(":=")
                    v["terms"].append((name, self.membership(role, name.text)))
                    self.expect(";")
                elif self.at("RANGE"):
                    v["range"] = self.range()
                elif role == "output" and self.at("METHOD"):
                    self.next()
                    self.expect(":")
                    method = self.name("a defuzzification method")
                    if method.key() not in DEFUZZ_METHODS:
                        self.out.append(unknown_name("defuzzification method", method.text, DEFUZZ_METHODS,
                                                method.span, "import-unknown", like=method.key()))
                    else:
                        v["method"] = (method.key(), method.span)
                    self.expect(";")
                elif role == "output" and self.at("DEFAULT"):
                    self.next()
                    self.expect(":=", "=")
                    if self.at("NC"):
                        self.next()
                        v["default"] = (math.nan, self.tok.span)
                    else:
                        span = self.tok.span
                        v["default"] = (self.signed("the default"), span)
                    if self.at(";"):  # jFuzzyLogic's grammar lets DEFAULT go without (junit_functions.fcl)
                        self.next()
                elif role == "output" and self.at("ACCU"):
                    self.out.append(error("ACCU belongs in a RULEBLOCK", self.tok.span, code="import-syntax"))
                    self.recover(end)
                else:
                    what = "TERM, RANGE" + (", METHOD, DEFAULT" if role == "output" else "") + f" or {end}"
                    self.expect("TERM", what=what)
            except Syntax:
                self.recover(end, *SECTIONS)
                if self.at(*SECTIONS):
                    return
        self.next()

    def membership(self, role: str, term: str):
        start = self.tok
        key = start.key()
        if self.at("("):
            points = []
            while self.at("("):
                self.next()
                x = self.signed("a point's x")
                self.expect(",")
                y = self.signed("a point's membership")
                self.expect(")")
                points.append((x, y))
            return make(mt.Discrete, self.span_from(start), self.out, f"term '{term}'", points=tuple(points))
        if key in SHAPES:
            self.next()
            ours, fields = SHAPES[key]
            values = {}
            for f in fields:
                values[f] = self.signed(f"{key} parameter {f}")
            span = self.span_from(start)
            if key == "COSINE":
                if values["net_max"] < 0:
                    self.out.append(error("COSINE net_max must be >= 0", span, code="import-parameter"))
                values["width"] = 2 * abs(values.pop("net_max"))
            if key == "DSIGM":
                self._dsigm(values, span, term)
            return make(mt.MEMBERSHIP_SHAPES[ours], span, self.out, f"term '{term}' ({key})", **values)
        if key == "FUNCTION":
            self.next()
            return self.function(role, term, start)
        if key == "SINGLETONS":
            self.out.append(error("SINGLETONS (several weighted singletons in one term) cannot be imported",
                                  start.span, "give each singleton its own term", "import-unknown"))
            raise Syntax
        if self.tok.kind == "number" or self.at("-", "+"):
            value = self.signed("the singleton")
            span = self.span_from(start)
            if role == "input":  # jFuzzyLogic: 1 at exactly x, else 0
                return mt.Rectangle(a=value, b=value, span=span)
            return mt.Constant(value=value, span=span)
        self.expect(*SHAPES, what="a membership function (points, TRIAN, TRAPE, GAUSS, GAUSS2, GBELL, SIGM, "
                                  "DSIGM, COSINE, FUNCTION or a number)")

    def _dsigm(self, v: dict, span: Span, term: str) -> None:
        """jFuzzyLogic clips s1 - s2 at 0 where we take |s1 - s2|: the same when s1 >= s2 everywhere."""
        a1, c1, a2, c2 = v["rising"], v["left"], v["falling"], v["right"]
        if not (a1 == a2 and ((a1 >= 0 and c1 <= c2) or (a1 <= 0 and c1 >= c2))):
            self.out.append(warning(f"term '{term}': DSIGM is max(s1 - s2, 0) in jFuzzyLogic but |s1 - s2| "
                                    "here; the two differ where s2 > s1", span,
                                    "give both sigmoids the same gain to make them agree", "import-semantics"))

    def function(self, role: str, term: str, start: Tok):
        """FUNCTION expression ;  -> formula("..."), with jFuzzyLogic's function names translated."""
        parts, depth = [], 0
        while not (self.at(";") and depth == 0) and self.tok.kind != "end":
            t = self.next()
            if t.text == "(":
                depth += 1
            elif t.text == ")":
                depth -= 1
            if t.kind == "name" and self.at("("):
                if t.key() not in FUNCTIONS:
                    self.out.append(unknown_name("function", t.text, FUNCTIONS, t.span, "import-unknown", like=t.key()))
                    parts.append(t.text.lower())
                    continue
                parts.append(FUNCTIONS[t.key()])
            else:
                parts.append(t.text)
        span = self.span_from(start)
        if role == "input":
            self.out.append(error(f"FUNCTION term '{term}' on an input cannot be imported", span,
                                  code="import-unknown"))
        text = re.sub(r"\s*([+\-*/^])\s*", r" \1 ", " ".join(parts))
        text = re.sub(r"\(\s+", "(", re.sub(r"\s+\)", ")", text)).replace(" ,", ",")
        return make(mt.Formula, span, self.out, f"term '{term}'", text=re.sub(r"(\w)\s+\(", r"\1(", text))
