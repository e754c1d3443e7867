"""IEC 61131-7 Fuzzy Control Language (`.fcl`), as jFuzzyLogic reads it, <-> our model.

Keywords are case-insensitive; names keep their case. One FUNCTION_BLOCK becomes one controller.

jFuzzyLogic semantics carried into the model (source: jFuzzyLogic's FunctionBlock.java, RuleBlock.java,
Variable.java and the MembershipFunction* classes; sampling from the conformance README):
- COG, COA, MM, LM, RM sample the output universe at 1000 left points (`sampling: left`);
- a variable without RANGE gets jFuzzyLogic's estimate from its terms (gauss mean +- 4 sd, sigm t0 +- 9 /
  |gain|, gbell where mu = 0.001, points their first and last x, ...);
- `AND : X` also sets OR to its De Morgan partner and `OR : X` sets AND (MIN/MAX, PROD/ASUM, BDIF/BSUM,
  DMIN/DMAX, NIPMIN/NIPMAX, HAMACHER/EINSTEIN); ACT defaults to MIN, ACCU to SUM;
- DEFAULT v is the value when no rule fires; DEFAULT NC, or no DEFAULT, keeps the previous value
  (`lock previous`, nan before the first);
- a number as a term is a singleton: on an output, a crisp value; on an input, 1 at exactly that x.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from fuzzyrules.errors import Diagnostic, Span, error, warning
from fuzzyrules.interop.common import Namer, identifiers, make, number
from fuzzyrules.interop.writing import clamp_note, controller_of, refuse
from fuzzyrules.model import terms as mt
from fuzzyrules.model.base import Ref
from fuzzyrules.model.controller import INTEGRAL_DEFUZZIFIERS, Controller, DefaultValue, NoFireDefault, Settings
from fuzzyrules.model.document import Document
from fuzzyrules.model.rules import AndExpr, Assignment, NotExpr, OrExpr, Proposition, Rule, RulesBlock
from fuzzyrules.model.variables import Variable
from fuzzyrules.suggest import did_you_mean

JFUZZY_RESOLUTION = 1000
AND_METHODS = {"MIN": ("min", "max"), "PROD": ("product", "probor"), "BDIF": ("lukasiewicz", "bounded"),
               "DMIN": ("drastic", "drastic"), "NIPMIN": ("nilpotent", "nilpotent"),
               "HAMACHER": ("hamacher", "einstein")}
"""`AND : X` -> (t-norm, the s-norm jFuzzyLogic pairs with it)."""
OR_METHODS = {"MAX": ("min", "max"), "ASUM": ("product", "probor"), "BSUM": ("lukasiewicz", "bounded"),
              "DMAX": ("drastic", "drastic"), "NIPMAX": ("nilpotent", "nilpotent"),
              "EINSTEIN": ("hamacher", "einstein")}
ACT_METHODS = {"MIN": "min", "PROD": "product"}
ACCU_METHODS = {"MAX": "max", "BSUM": "bounded", "PROBOR": "probor", "SUM": "sum"}
DEFUZZ_METHODS = {"COG": "centroid", "COGS": "cos", "COGF": "cos", "COA": "bisector", "MM": "mom", "LM": "som",
                  "RM": "lom"}
FUNCTIONS = {"SIN": "sin", "COS": "cos", "TAN": "tan", "EXP": "exp", "LN": "log", "LOG": "log10", "ABS": "abs"}
"""jFuzzyLogic FUNCTION names -> our formula's."""
SHAPES = {"TRIAN": ("triangle", ("a", "b", "c")), "TRAPE": ("trapezoid", ("a", "b", "c", "d")),
          "GAUSS": ("gaussian", ("mean", "sigma")), "GAUSS2": ("gaussian2", ("mean1", "sigma1", "mean2", "sigma2")),
          "GBELL": ("bell", ("width", "slope", "center")), "SIGM": ("sigmoid", ("slope", "inflection")),
          "DSIGM": ("sigmoid_difference", ("rising", "left", "falling", "right")),
          "COSINE": ("cosine", ("net_max", "center"))}
"""FCL MF -> (our kind, FCL parameter order as our field names; COSINE's net_max is half our width)."""

_TOKEN = re.compile(r"""(?P<ws>\s+)|(?P<comment>//[^\n]*|/\*.*?\*/|\(\*.*?\*\))
    |(?P<number>(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)
    |(?P<op>:=|\.\.|[:;(),=+\-*/^])|(?P<bad>.)""", re.DOTALL | re.VERBOSE)


@dataclass
class _Tok:
    kind: str  # number | name | op | end
    text: str
    span: Span

    def key(self) -> str:
        return self.text.upper() if self.kind == "name" else self.text


class _Syntax(Exception):
    """A token the grammar does not allow here; the reader skips to the next ';' or END_."""


class _Reader:
    """A recursive-descent reader of one FCL text; every problem goes to `self.out`."""

    def __init__(self, text: str, path: str) -> None:
        self.text, self.path, self.out = text, path, []
        self.toks = self.lex()
        self.i = 0

    # ------------------------------------------------------------ tokens
    def lex(self) -> list[_Tok]:
        toks, line, start = [], 1, 0
        for m in _TOKEN.finditer(self.text):
            kind = m.lastgroup
            col = m.start() - start + 1
            span = Span(self.path, line, col, line, col + len(m.group()))
            if kind == "bad":
                self.out.append(error(f"unexpected character {m.group()!r}", span, code="import-syntax"))
            elif kind in ("number", "name", "op"):
                toks.append(_Tok(kind, m.group(), span))
            newlines = m.group().count("\n")
            if newlines:
                line += newlines
                start = m.start() + m.group().rindex("\n") + 1
        end = Span(self.path, line, len(self.text) - start + 1, line, len(self.text) - start + 2)
        toks.append(_Tok("end", "", end))
        return toks

    @property
    def tok(self) -> _Tok:
        return self.toks[self.i]

    def next(self) -> _Tok:
        t = self.toks[self.i]
        self.i = min(self.i + 1, len(self.toks) - 1)
        return t

    def at(self, *keys: str) -> bool:
        return self.tok.key() in keys

    def expect(self, *keys: str, what: str | None = None) -> _Tok:
        if not self.at(*keys):
            found = f"'{self.tok.text}'" if self.tok.kind != "end" else "the end of the file"
            self.out.append(error(f"expected {what or ' or '.join(repr(k) for k in keys)}, but found {found}",
                                  self.tok.span, code="import-syntax"))
            raise _Syntax
        return self.next()

    def name(self, what: str) -> _Tok:
        if self.tok.kind != "name":
            found = f"'{self.tok.text}'" if self.tok.kind != "end" else "the end of the file"
            self.out.append(error(f"expected {what}, but found {found}", self.tok.span, code="import-syntax"))
            raise _Syntax
        return self.next()

    def signed(self, what: str) -> float:
        sign = -1.0 if self.at("-") else 1.0
        if self.at("-", "+"):
            self.next()
        if self.tok.kind != "number":
            found = f"'{self.tok.text}'" if self.tok.kind != "end" else "the end of the file"
            self.out.append(error(f"expected a number for {what}, but found {found}", self.tok.span,
                                  "jFuzzyLogic's variable-valued parameters are not supported"
                                  if self.tok.kind == "name" else None, "import-syntax"))
            raise _Syntax
        return sign * float(self.next().text)

    def recover(self, *ends: str) -> None:
        """Skip past the next ';' (or up to one of `ends`) after a syntax error."""
        while self.tok.kind != "end" and not self.at(";", *ends):
            self.next()
        if self.at(";"):
            self.next()

    # ------------------------------------------------------------ the file
    def document(self) -> Document | None:
        controllers = []
        while self.tok.kind != "end":
            try:
                if not self.at("FUNCTION_BLOCK"):
                    self.expect("FUNCTION_BLOCK")
                controllers.append(self.block())
            except _Syntax:
                self.recover("FUNCTION_BLOCK")
                if self.at(";"):
                    self.next()
                while self.tok.kind != "end" and not self.at("FUNCTION_BLOCK"):
                    self.next()
        if not controllers and not any(d.severity == "error" for d in self.out):
            self.out.append(error("no FUNCTION_BLOCK in this file", Span.point(self.path, 1, 1),
                                  code="import-syntax"))
        names = Namer("function block", self.out)
        controllers = [identifiers(c, self.out).model_copy(update={"name": names(c.name, c.span)})
                       for c in controllers]
        return Document(path=self.path, source=self.text, controllers=tuple(controllers))

    def block(self) -> Controller:
        start = self.expect("FUNCTION_BLOCK")
        name = self.next().text if self.tok.kind == "name" and not self.at(*_SECTIONS) else "function_block"
        self.declared: dict[str, tuple[str, Span, tuple[float, float] | None]] = {}
        self.variables: dict[str, dict] = {}
        blocks: list[dict] = []
        while not self.at("END_FUNCTION_BLOCK"):
            if self.tok.kind == "end":
                self.expect("END_FUNCTION_BLOCK")
            try:
                if self.at("VAR_INPUT", "VAR_OUTPUT"):
                    self.declarations()
                elif self.at("FUZZIFY", "DEFUZZIFY"):
                    self.fuzzify()
                elif self.at("RULEBLOCK"):
                    blocks.append(self.ruleblock())
                else:
                    self.expect(*_SECTIONS, what="VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or "
                                                 "END_FUNCTION_BLOCK")
            except _Syntax:
                self.recover(*_SECTIONS)
        self.next()
        return self.controller(name, start.span, blocks)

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
            except _Syntax:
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
                        self.out.append(error(f"unknown defuzzification method '{method.text}' (known: "
                                              f"{', '.join(DEFUZZ_METHODS)})", method.span,
                                              did_you_mean(method.key(), DEFUZZ_METHODS), "import-unknown"))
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
            except _Syntax:
                self.recover(end, *_SECTIONS)
                if self.at(*_SECTIONS):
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
            return make(mt.Discrete, self._from(start), self.out, f"term '{term}'", points=tuple(points))
        if key in SHAPES:
            self.next()
            ours, fields = SHAPES[key]
            values = {}
            for f in fields:
                values[f] = self.signed(f"{key} parameter {f}")
            span = self._from(start)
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
            raise _Syntax
        if self.tok.kind == "number" or self.at("-", "+"):
            value = self.signed("the singleton")
            span = self._from(start)
            if role == "input":  # jFuzzyLogic: 1 at exactly x, else 0
                return mt.Rectangle(a=value, b=value, span=span)
            return mt.Constant(value=value, span=span)
        self.expect(*SHAPES, what="a membership function (points, TRIAN, TRAPE, GAUSS, GAUSS2, GBELL, SIGM, "
                                  "DSIGM, COSINE, FUNCTION or a number)")

    def _from(self, start: _Tok) -> Span:
        last = self.toks[max(self.i - 1, 0)].span
        return Span(self.path, start.span.line, start.span.column, last.end_line, last.end_column)

    def _dsigm(self, v: dict, span: Span, term: str) -> None:
        """jFuzzyLogic clips s1 - s2 at 0 where we take |s1 - s2|: the same when s1 >= s2 everywhere."""
        a1, c1, a2, c2 = v["rising"], v["left"], v["falling"], v["right"]
        if not (a1 == a2 and ((a1 >= 0 and c1 <= c2) or (a1 <= 0 and c1 >= c2))):
            self.out.append(warning(f"term '{term}': DSIGM is max(s1 - s2, 0) in jFuzzyLogic but |s1 - s2| "
                                    "here; the two differ where s2 > s1", span,
                                    "give both sigmoids the same gain to make them agree", "import-semantics"))

    def function(self, role: str, term: str, start: _Tok):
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
                    self.out.append(error(f"unknown function '{t.text}' (known: {', '.join(FUNCTIONS)})", t.span,
                                          did_you_mean(t.key(), FUNCTIONS), "import-unknown"))
                    parts.append(t.text.lower())
                    continue
                parts.append(FUNCTIONS[t.key()])
            else:
                parts.append(t.text)
        span = self._from(start)
        if role == "input":
            self.out.append(error(f"FUNCTION term '{term}' on an input cannot be imported", span,
                                  code="import-unknown"))
        text = re.sub(r"\s*([+\-*/^])\s*", r" \1 ", " ".join(parts))
        text = re.sub(r"\(\s+", "(", re.sub(r"\s+\)", ")", text)).replace(" ,", ",")
        return make(mt.Formula, span, self.out, f"term '{term}'", text=re.sub(r"(\w)\s+\(", r"\1(", text))

    # ------------------------------------------------------------ rules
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
                        self.out.append(error(f"unknown {key} method '{method.text}' (known: {', '.join(table)})",
                                              method.span, did_you_mean(method.key(), table), "import-unknown"))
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
            except _Syntax:
                self.recover("END_RULEBLOCK", *_SECTIONS)
                if self.at(*_SECTIONS):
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
        span = self._from(start)
        self.expect(";")
        return Rule(antecedent=antecedent, consequents=tuple(consequents), weight=weight, span=span)

    def disjunction(self):
        start = self.tok
        operands = [self.conjunction()]
        while self.at("OR"):
            self.next()
            operands.append(self.conjunction())
        return operands[0] if len(operands) == 1 else OrExpr(operands=tuple(operands), span=self._from(start))

    def conjunction(self):
        start = self.tok
        operands = [self.negation()]
        while self.at("AND"):
            self.next()
            operands.append(self.negation())
        return operands[0] if len(operands) == 1 else AndExpr(operands=tuple(operands), span=self._from(start))

    def negation(self):
        start = self.tok
        if self.at("NOT"):
            self.next()
            return NotExpr(operand=self.negation(), span=self._from(start))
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
                           hedges=hedges, span=self._from(start))

    def consequent(self) -> Assignment:
        start = self.tok
        var = self.name("an output name")
        self.expect("IS")
        if self.at("NOT"):
            self.out.append(error("a negated consequent cannot be imported", self.tok.span, code="import-rule"))
            self.next()
        term = self.name("a term name")
        return Assignment(variable=Ref(name=var.text, span=var.span), term=Ref(name=term.text, span=term.span),
                          span=self._from(start))

    # ------------------------------------------------------------ the model
    def controller(self, name: str, span: Span, blocks: list[dict]) -> Controller:
        inputs, outputs = [], []
        for var_name, (role, vspan, bounds) in self.declared.items():
            info = self.variables.get(var_name, {"terms": [], "range": None, "method": None, "default": None})
            terms, term_names = [], set()
            for tok, shape in info["terms"]:
                if tok.text in term_names:
                    self.out.append(error(f"term '{tok.text}' of '{var_name}' is defined twice", tok.span,
                                          "jFuzzyLogic keeps the last one; rules name terms", "import-duplicate"))
                    continue
                term_names.add(tok.text)
                terms.append(mt.Term(name=tok.text, shape=shape, span=tok.span))
            given = info["range"] or bounds
            lo, hi = given if given else self.estimate(var_name, terms, info.get("default"), vspan)
            variable = Variable(name=var_name, role=role, lo=lo, hi=hi, terms=tuple(terms), span=vspan)
            (inputs if role == "input" else outputs).append((variable, info))
        methods = [DEFUZZ_METHODS[info["method"][0]] if info["method"] else "centroid" for _, info in outputs]
        main = methods[0] if methods else "cos"
        integral = any(m in INTEGRAL_DEFUZZIFIERS for m in methods)
        first = blocks[0] if blocks else {"t_norm": None, "s_norm": None, "implication": None, "accu": None}
        accus = [b["accu"] for b in blocks]
        accu = next((a for a in accus if a), None)
        for a in accus:
            if (a[0] if a else "sum") != (accu[0] if accu else "sum"):
                self.out.append(error("rule blocks with different ACCU methods cannot be imported: the "
                                      "aggregation belongs to the controller", (a or accu)[1], code="import-unknown"))
                break
        settings = Settings(t_norm=first["t_norm"] or "min", s_norm=first["s_norm"] or "max",
                            implication=first["implication"] or "min", aggregation=accu[0] if accu else "sum",
                            defuzzifier=main, **({"resolution": JFUZZY_RESOLUTION, "sampling": "left"}
                                                 if integral else {}))
        out_vars, defaults = [], []
        for (v, info), method in zip(outputs, methods):
            default = info["default"]
            update = {"lock_previous": default is None or math.isnan(default[0])}
            if method != main:
                update["defuzzifier"] = method
            if method == "cos" and any(t.shape.kind not in ("constant", "formula") for t in v.terms):
                self.out.append(warning(f"COGS on '{v.name}' with non-singleton terms: jFuzzyLogic expects "
                                        "singletons; here each term counts at its centroid", info["method"][1]
                                        if info["method"] else v.span, code="import-semantics"))
            out_vars.append(v.model_copy(update=update))
            defaults.append(DefaultValue(variable=Ref(name=v.name), value=default[0] if default else math.nan,
                                         span=default[1] if default else v.span))
        body = []
        for k, b in enumerate(blocks):
            own = {} if k == 0 else {key: b[key] for key in ("t_norm", "s_norm", "implication")
                                     if b[key] is not None and b[key] != getattr(settings, key)}
            body.append(RulesBlock(rules=tuple(b["rules"]), span=b["span"], **own))
        return Controller(name=name, settings=settings, inputs=tuple(v for v, _ in inputs),
                          outputs=tuple(out_vars), body=tuple(body), span=span,
                          **({"no_fire": NoFireDefault(values=tuple(defaults), span=span)} if defaults else {}))

    def estimate(self, name: str, terms: list[mt.Term], default, span: Span) -> tuple[float, float]:
        """jFuzzyLogic's universe when no RANGE is given: the union of its terms' estimated supports."""
        lows, highs = [], []
        for t in terms:
            s = t.shape
            k = s.kind
            if k == "discrete":
                lo, hi = s.points[0][0], s.points[-1][0]
            elif k in ("triangle", "rectangle"):
                lo, hi = s.a, (s.c if k == "triangle" else s.b)
            elif k == "trapezoid":
                lo, hi = s.a, s.d
            elif k == "gaussian":
                lo, hi = s.mean - 4 * s.sigma, s.mean + 4 * s.sigma
            elif k == "gaussian2":
                lo, hi = s.mean1 - 4 * s.sigma1, s.mean2 + 4 * s.sigma2
            elif k == "bell":
                delta = 999 ** (1 / (2 * s.slope)) * s.width if s.slope > 0 else math.inf
                lo, hi = s.center - delta, s.center + delta
            elif k == "sigmoid":
                d = 9 / abs(s.slope) if s.slope else math.inf
                lo, hi = s.inflection - d, s.inflection + d
            elif k == "sigmoid_difference":
                d1 = 9 / abs(s.rising) if s.rising else math.inf
                d2 = 9 / abs(s.falling) if s.falling else math.inf
                lo, hi = min(s.left - d1, s.right - d2), max(s.left + d1, s.right + d2)
            elif k == "cosine":
                lo, hi = s.center - s.width / 2, s.center + s.width / 2
            elif k == "constant":
                lo = hi = s.value
            else:  # a FUNCTION: no support to estimate
                continue
            lows.append(lo)
            highs.append(hi)
        if lows:
            lo, hi = min(lows), max(highs)
        else:
            lo = hi = default[0] if default and math.isfinite(default[0]) else 0.0
        if not (math.isfinite(lo) and math.isfinite(hi)):
            self.out.append(error(f"'{name}' has no RANGE and its terms give no finite universe", span,
                                  "add RANGE := (min .. max);", "import-universe"))
            return 0.0, 1.0
        self.out.append(Diagnostic("note", f"'{name}' has no RANGE: its universe [{number(lo)}, {number(hi)}] is "
                                   "jFuzzyLogic's estimate from its terms; inputs are clamped to it here, "
                                   "jFuzzyLogic does not clamp", span, "add RANGE := (min .. max); to choose it",
                                   "import-universe"))
        return lo, hi


_SECTIONS = ("VAR_INPUT", "VAR_OUTPUT", "FUZZIFY", "DEFUZZIFY", "RULEBLOCK", "END_FUNCTION_BLOCK")


def read_fcl(text: str, path: str = "<fcl>") -> tuple[Document | None, list[Diagnostic]]:
    """An FCL text -> our model and every problem, located in the `.fcl` (None on errors)."""
    reader = _Reader(text.removeprefix("\ufeff"), path)
    try:
        document = reader.document()
    except (KeyError, IndexError, ValueError, TypeError) as e:  # a shape of file the reader did not foresee
        reader.out.append(error(f"cannot import this file: {e!r}", Span.point(path, 1, 1), code="internal"))
        document = None
    if any(d.severity == "error" for d in reader.out):
        document = None
    return document, reader.out


# ---------------------------------------------------------------- writing

_SHAPES_OUT = {ours: (fcl, fields) for fcl, (ours, fields) in SHAPES.items()}
_AND_OUT = {pair: key for key, pair in AND_METHODS.items()}
_ACT_OUT = {v: k for k, v in ACT_METHODS.items()}
_ACCU_OUT = {v: k for k, v in ACCU_METHODS.items()}
_DEFUZZ_OUT = {"centroid": "COG", "cos": "COGS", "bisector": "COA", "mom": "MM", "som": "LM", "lom": "RM"}
_FUNCTIONS_OUT = {v: k for k, v in FUNCTIONS.items()}


class _Writer:
    """One controller as FCL text; what FCL cannot say is an error in `self.out` at its span."""

    def __init__(self, c: Controller) -> None:
        self.c, self.out = c, []

    def refuse(self, message: str, span: Span | None, hint: str | None = None) -> None:
        self.out.append(error(f"cannot export to .fcl: {message}", span, hint, "export"))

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
            if implication not in _ACT_OUT:
                self.refuse(f"jFuzzyLogic's ACT is MIN or PROD, not '{implication}'", source.span)
            lines += [f"\tACT : {_ACT_OUT.get(implication, 'MIN')};", f"\tACCU : {accu};"]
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
        if (t_norm, s_norm) in _AND_OUT:
            return f"AND : {_AND_OUT[(t_norm, s_norm)]}"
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
        if agg not in _ACCU_OUT:
            self.refuse(f"jFuzzyLogic has no ACCU for '{agg}'", c.span)
            return "MAX"
        return _ACCU_OUT[agg]

    def method(self, v: Variable) -> str:
        s = self.c.settings.for_output(v)
        if s.defuzzifier not in _DEFUZZ_OUT:
            self.refuse(f"jFuzzyLogic has no defuzzifier '{s.defuzzifier}'", v.span)
            return "COG"
        if s.defuzzifier in INTEGRAL_DEFUZZIFIERS and (s.resolution, s.sampling) != (JFUZZY_RESOLUTION, "left"):
            self.out.append(warning(f"jFuzzyLogic samples '{v.name}' at {JFUZZY_RESOLUTION} left points; this "
                                    f"controller samples {s.resolution} ({s.sampling}): results differ slightly",
                                    v.span, code="export"))
        if v.lock_range:
            self.refuse(f"output '{v.name}' locks its range", v.span)
        return _DEFUZZ_OUT[s.defuzzifier]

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
        if t.fou is not None:
            self.out.append(Diagnostic("note", f"the footprint of term '{t.name}' is left out (FCL is type-1)",
                                       t.fou.span or t.span, code="export"))
        if getattr(s, "height", 1.0) != 1.0:
            self.refuse(f"term '{t.name}' has height {number(s.height)}; FCL terms reach 1", s.span or t.span)
        if s.kind == "discrete":
            return " ".join(f"({number(x)}, {number(y)})" for x, y in s.points)
        if s.kind == "cosine":
            return f"COSINE {number(s.width / 2)} {number(s.center)}"
        if s.kind == "sigmoid_difference":
            if not (s.rising == s.falling and ((s.rising >= 0 and s.left <= s.right) or
                                               (s.rising <= 0 and s.left >= s.right))):
                self.out.append(warning(f"term '{t.name}': jFuzzyLogic's DSIGM is max(s1 - s2, 0), not |s1 - s2|",
                                        s.span or t.span, code="export"))
        if s.kind in _SHAPES_OUT:
            fcl, fields = _SHAPES_OUT[s.kind]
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
            if word not in _FUNCTIONS_OUT:
                self.refuse(f"jFuzzyLogic has no function '{word}'", span,
                            f"it has {', '.join(sorted(_FUNCTIONS_OUT))}")
                return word
            return _FUNCTIONS_OUT[word]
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
    controller = controller_of(source, name, "an .fcl file")
    writer = _Writer(controller)
    text = writer.text()
    refuse(writer.out, diagnostics, source.sources() if isinstance(source, Document) else {})
    return text
