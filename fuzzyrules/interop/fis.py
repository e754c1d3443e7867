"""MATLAB Fuzzy Logic Toolbox `.fis` files (the text format of `readfis` / `writefis`) <-> our model.

A `.fis` file has a `[System]` section, one `[InputN]` / `[OutputN]` section per variable with its
membership functions `MFk='name':'type',[params]`, and `[Rules]`, one rule a line: `1 2, 1 (1) : 1` gives
the term index per input (0: not used, negative: `not`), the term index per output, the weight, and the
connective (1 AND, 2 OR). Rules refer to terms by index, so duplicate term names are legal there; we
rename them.

MATLAB semantics carried into the model:
- integral defuzzifiers sample `linspace(lo, hi, 101)`, both ends included (evalfis' default
  NumSamplePoints; `defuzzify centroid(resolution: 101, sampling: inclusive)`);
- when no rule fires, evalfis warns "No rules fired for Output k. Defuzzified output value set to its mean
  range value" and returns (lo + hi) / 2: `when no rule fires: y = (lo + hi) / 2`;
- Sugeno systems (`wtaver` / `wtsum`) weigh each rule on its own: ImpMethod and AggMethod take no part.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from fuzzyrules.errors import Diagnostic, Span, error, warning
from fuzzyrules.interop.common import Namer, make, number
from fuzzyrules.interop.writing import clamp_note, controller_of, refuse
from fuzzyrules.model import terms as mt
from fuzzyrules.model.base import Ref
from fuzzyrules.model.controller import Controller, DefaultValue, NoFireDefault, Settings
from fuzzyrules.model.document import Document
from fuzzyrules.model.rules import AndExpr, Assignment, NotExpr, OrExpr, Proposition, Rule, RulesBlock
from fuzzyrules.model.variables import Variable
from fuzzyrules.suggest import did_you_mean

MATLAB_RESOLUTION = 101
"""evalfis' default NumSamplePoints for the output universe."""

T_NORMS = {"min": "min", "prod": "product", "algebraic_product": "product", "einstein_product": "einstein",
           "hamacher_product": "hamacher", "drastic_product": "drastic", "bounded_difference": "lukasiewicz"}
"""AndMethod / ImpMethod name (MATLAB, and Octave's fuzzy-logic-toolkit) -> our t-norm."""
S_NORMS = {"max": "max", "probor": "probor", "algebraic_sum": "probor", "einstein_sum": "einstein",
           "hamacher_sum": "hamacher", "drastic_sum": "drastic", "bounded_sum": "bounded", "sum": "sum"}
"""OrMethod / AggMethod name -> our s-norm."""
DEFUZZIFIERS = {"centroid": "centroid", "bisector": "bisector", "mom": "mom", "som": "som", "lom": "lom",
                "wtaver": "cos", "wtsum": "weighted_sum"}
SUGENO_DEFUZZIFIERS = ("wtaver", "wtsum")

# The names MATLAB writes back for ours (the first MATLAB name of each of ours).
_T_OUT = {v: k for k, v in reversed(T_NORMS.items())}
_S_OUT = {v: k for k, v in reversed(S_NORMS.items())}
_D_OUT = {v: k for k, v in DEFUZZIFIERS.items()}

# MATLAB MF -> (our kind, how many parameters, MATLAB parameter order as our field names).
SHAPES: dict[str, tuple[str, tuple[str, ...]]] = {
    "trimf": ("triangle", ("a", "b", "c")),
    "trapmf": ("trapezoid", ("a", "b", "c", "d")),
    "gaussmf": ("gaussian", ("sigma", "mean")),
    "gauss2mf": ("gaussian2", ("sigma1", "mean1", "sigma2", "mean2")),
    "gbellmf": ("bell", ("width", "slope", "center")),
    "sigmf": ("sigmoid", ("slope", "inflection")),
    "dsigmf": ("sigmoid_difference", ("rising", "left", "falling", "right")),
    "psigmf": ("sigmoid_product", ("rising", "left", "falling", "right")),
    "smf": ("sshape", ("a", "b")),
    "zmf": ("zshape", ("a", "b")),
    "pimf": ("pishape", ("a", "b", "c", "d")),
    "linsmf": ("ramp", ("start", "end")),
    "linzmf": ("ramp", ("end", "start")),  # 1 at a falling to 0 at b: a ramp from b up to a
}
_MF_NAMES = (*SHAPES, "constant", "linear")
HEDGE_DECIMALS = {0.0: (), 0.05: ("somewhat",), 0.2: ("very",), 0.3: ("extremely",), 0.4: ("very", "very")}
"""The decimal part of a rule's term number -> hedges (Octave's fuzzy-logic-toolkit; fuzzylite reads them)."""
_HEDGES_OUT = {v: k for k, v in HEDGE_DECIMALS.items()}

_SECTION = re.compile(r"\s*\[\s*(System|Input|Output|Rules)\s*(\d*)\s*\]\s*$", re.IGNORECASE)
_KEY = re.compile(r"\s*([A-Za-z]\w*)\s*=\s*(.*?)\s*$")
_MF = re.compile(r"\s*MF(\d+)\s*=\s*'([^']*)'\s*:\s*'([^']*)'\s*,\s*\[([^\]]*)\]\s*(.*?)\s*$")
_RULE = re.compile(r"\s*([^,(:]*?)\s*,\s*([^(:]*?)\s*\(\s*([^)]*?)\s*\)\s*:\s*(\S+)\s*$")
_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\Z")


@dataclass
class _Value:
    text: str
    span: Span


@dataclass
class _Section:
    kind: str  # system | input | output | rules
    index: int
    span: Span
    keys: dict[str, _Value] = field(default_factory=dict)
    mfs: list[tuple[int, str, str, list[float], Span, Span]] = field(default_factory=list)
    lines: list[tuple[str, int]] = field(default_factory=list)  # rule lines: text, line number


class _Reader:
    """One pass over one `.fis` text; every problem goes to `self.out`."""

    def __init__(self, text: str, path: str) -> None:
        self.text, self.path = text, path
        self.out: list[Diagnostic] = []
        self.input_names: list[str] = []  # for the factors of Sugeno linear outputs

    def at(self, line: int, column: int, width: int = 1) -> Span:
        return Span.point(self.path, line, column, max(1, width))

    # ------------------------------------------------------------ the sections
    def sections(self) -> list[_Section]:
        found: list[_Section] = []
        for n, raw in enumerate(self.text.splitlines(), start=1):
            line = raw.rstrip()
            if not line.strip() or line.lstrip().startswith(("%", "#")):
                continue
            m = _SECTION.match(line)
            if m:
                kind, index = m.group(1).lower(), int(m.group(2) or 0)
                found.append(_Section(kind, index, self.at(n, m.start(1), len(line.strip()))))
                continue
            if not found:
                self.out.append(error("text before the [System] section", self.at(n, 1, len(line)),
                                      "a .fis file starts with [System]", "import-syntax"))
                continue
            section = found[-1]
            if section.kind == "rules":
                section.lines.append((line, n))
                continue
            m = _MF.match(line)
            if m:
                params = self.numbers(m.group(4), n, m.start(4) + 1)
                if m.group(5):
                    self.out.append(warning(f"text after the parameters of MF{m.group(1)} is ignored",
                                            self.at(n, m.start(5) + 1, len(m.group(5))), code="import-ignored"))
                section.mfs.append((int(m.group(1)), m.group(2), m.group(3), params,
                                    self.at(n, m.start(2), len(m.group(2)) + 2),
                                    self.at(n, m.start(3), m.end(4) - m.start(3) + 1)))
                continue
            m = _KEY.match(line)
            if m:
                section.keys[m.group(1).lower()] = _Value(m.group(2), self.at(n, m.start(2) + 1, len(m.group(2))))
                continue
            self.out.append(error(f"cannot read this line of [{section.kind.title()}]", self.at(n, 1, len(line)),
                                  "write KEY=VALUE or MFk='name':'type',[params]", "import-syntax"))
        return found

    def numbers(self, text: str, line: int, column: int) -> list[float]:
        out = []
        for m in re.finditer(r"[^\s,;]+", text):
            if _NUMBER.match(m.group()):
                out.append(float(m.group()))
            else:
                self.out.append(error(f"expected a number, but found '{m.group()}'",
                                      self.at(line, column + m.start(), len(m.group())), code="import-syntax"))
                out.append(math.nan)
        return out

    def string(self, section: _Section, key: str, default: str | None = None) -> str | None:
        v = section.keys.get(key.lower())
        if v is None:
            if default is None:
                self.out.append(error(f"[{section.kind.title()}] has no {key}", section.span,
                                      f"add {key}='...'", "import-missing"))
            return default
        text = v.text
        if len(text) >= 2 and text[0] == text[-1] == "'":
            return text[1:-1]
        self.out.append(error(f"{key} must be a quoted text such as '{text}'", v.span, code="import-syntax"))
        return text

    def vector(self, section: _Section, key: str, size: int) -> list[float] | None:
        v = section.keys.get(key.lower())
        if v is None:
            self.out.append(error(f"[{section.kind.title()}{section.index or ''}] has no {key}", section.span,
                                  f"add {key}=[lo hi]", "import-missing"))
            return None
        m = re.fullmatch(r"\[(.*)\]", v.text)
        if not m:
            self.out.append(error(f"{key} must be written [lo hi], got {v.text}", v.span, code="import-syntax"))
            return None
        values = self.numbers(m.group(1), v.span.line, v.span.column + 1)
        if len(values) != size:
            self.out.append(error(f"{key} needs {size} numbers, got {len(values)}", v.span, code="import-syntax"))
            return None
        return values if all(math.isfinite(x) for x in values) else None

    def method(self, system: _Section, key: str, table: dict[str, str], default: str) -> tuple[str, str]:
        """(MATLAB name, our name) of one operator line; unknown names are reported."""
        name = self.string(system, key, default) or default
        if name not in table:
            self.out.append(error(f"unknown {key} '{name}' (known: {', '.join(table)})", system.keys[key.lower()].span,
                                  did_you_mean(name, table) or "custom MATLAB functions cannot be imported",
                                  "import-unknown"))
            return name, table[default]
        return name, table[name]

    # ------------------------------------------------------------ the model
    def document(self) -> Document | None:
        sections = self.sections()
        systems = [s for s in sections if s.kind == "system"]
        if not systems:
            self.out.append(error("no [System] section: this is not a .fis file", Span.point(self.path, 1, 1),
                                  "a .fis file starts with [System]", "import-syntax"))
            return None
        system = systems[0]
        for extra in systems[1:]:
            self.out.append(error("a second [System] section", extra.span, code="import-syntax"))
        name = self.string(system, "Name", "fis") or "fis"
        kind = (self.string(system, "Type", "mamdani") or "mamdani").lower()
        if kind not in ("mamdani", "sugeno"):
            self.out.append(error(f"unknown Type '{kind}' (known: mamdani, sugeno)", system.keys["type"].span,
                                  code="import-unknown"))
            kind = "mamdani"
        sugeno = kind == "sugeno"
        settings = self.settings(system, sugeno)

        names = Namer("variable", self.out)
        inputs = self.variables(sections, "input", names, sugeno)
        outputs = self.variables(sections, "output", names, sugeno)
        self.count(system, "NumInputs", len(inputs), "[Input] sections")
        self.count(system, "NumOutputs", len(outputs), "[Output] sections")
        rules_sections = [s for s in sections if s.kind == "rules"]
        rules = self.rules(rules_sections[0], inputs, outputs) if rules_sections else []
        if not rules_sections:
            self.out.append(warning("no [Rules] section", system.span, code="import-missing"))
        self.count(system, "NumRules", len(rules), "rules in [Rules]")

        defaults = tuple(DefaultValue(variable=Ref(name=v.name), value=(v.lo + v.hi) / 2, span=v.span)
                         for v in outputs)
        if sugeno:
            self.out.append(Diagnostic(
                "note", "when no rule fires, the outputs take the middle of their range, as MATLAB's evalfis "
                "does for Mamdani systems ('Defuzzified output value set to its mean range value'); for "
                "Sugeno systems this follows the same evalfis warning, not a tested reference",
                system.keys["type"].span if "type" in system.keys else system.span,
                "change 'when no rule fires' in the .rules file if the system must behave otherwise",
                "import-semantics"))
        controller = Controller(
            name=Namer("controller", self.out)(name, system.keys["name"].span if "name" in system.keys else None),
            settings=settings, no_fire=NoFireDefault(values=defaults, span=system.span), inputs=tuple(inputs),
            outputs=tuple(outputs), body=(RulesBlock(rules=tuple(rules), span=rules_sections[0].span),)
            if rules_sections else (), span=system.span)
        return Document(path=self.path, source=self.text, controllers=(controller,))

    def settings(self, system: _Section, sugeno: bool) -> Settings:
        _, t_norm = self.method(system, "AndMethod", T_NORMS, "min")
        _, s_norm = self.method(system, "OrMethod", S_NORMS, "max")
        _, implication = self.method(system, "ImpMethod", T_NORMS, "prod" if sugeno else "min")
        _, aggregation = self.method(system, "AggMethod", S_NORMS, "sum" if sugeno else "max")
        defuzz, defuzzifier = self.method(system, "DefuzzMethod", DEFUZZIFIERS, "wtaver" if sugeno else "centroid")
        if sugeno != (defuzz in SUGENO_DEFUZZIFIERS):
            want = "wtaver or wtsum" if sugeno else "centroid, bisector, mom, som or lom"
            self.out.append(error(f"a {'Sugeno' if sugeno else 'Mamdani'} system defuzzifies with {want}, "
                                  f"not {defuzz}", system.keys["defuzzmethod"].span, code="import-unknown"))
        if sugeno:  # every rule on its own (Σ w z / Σ w): the implication and aggregation take no part
            return Settings(t_norm=t_norm, s_norm=s_norm, defuzzifier=defuzzifier)
        return Settings(t_norm=t_norm, s_norm=s_norm, implication=implication, aggregation=aggregation,
                        defuzzifier=defuzzifier, resolution=MATLAB_RESOLUTION, sampling="inclusive")

    def count(self, system: _Section, key: str, found: int, what: str) -> None:
        v = system.keys.get(key.lower())
        if v is not None and v.text.strip() != str(found):
            self.out.append(warning(f"{key}={v.text} but the file has {found} {what}", v.span,
                                    "the file's contents are imported", "import-count"))

    def variables(self, sections: list[_Section], role: str, names: Namer, sugeno: bool) -> list[Variable]:
        found = sorted((s for s in sections if s.kind == role), key=lambda s: s.index)
        out = []
        for k, section in enumerate(found, start=1):
            if section.index != k:
                self.out.append(error(f"[{role.title()}{section.index}] out of sequence: expected "
                                      f"[{role.title()}{k}]", section.span, code="import-syntax"))
            raw = self.string(section, "Name", f"{role}{k}") or f"{role}{k}"
            name = names(raw, section.keys["name"].span if "name" in section.keys else section.span)
            bounds = self.vector(section, "Range", 2) or [0.0, 1.0]
            if bounds[0] > bounds[1]:
                self.out.append(error(f"Range of '{raw}' is empty: {number(bounds[0])} > {number(bounds[1])}",
                                      section.keys["range"].span, code="import-parameter"))
            terms = self.terms(section, name, role, sugeno, len([s for s in sections if s.kind == "input"]))
            self.count(section, "NumMFs", len(terms), "MF lines")
            out.append(Variable(name=name, role=role, lo=bounds[0], hi=bounds[1], terms=tuple(terms),
                                span=section.keys["name"].span if "name" in section.keys else section.span))
            if role == "input":
                self.input_names.append(name)
        return out

    def terms(self, section: _Section, variable: str, role: str, sugeno: bool, n_inputs: int) -> list[mt.Term]:
        names = Namer(f"term of '{variable}'", self.out)
        out = []
        # readfis takes the MF lines in file order; fuzzylite's importer likewise
        for index, raw, kind, params, name_span, shape_span in section.mfs:
            if index != len(out) + 1:
                self.out.append(warning(f"MF{index} is MF number {len(out) + 1} of '{variable}'", name_span,
                                        "MATLAB numbers the MF lines in file order", "import-count"))
            name = names(raw, name_span, " (MATLAB rules use term numbers)")
            shape = self.shape(kind, params, shape_span, role, sugeno, n_inputs, f"MF{index} '{raw}'")
            out.append(mt.Term(name=name, shape=shape, span=name_span))
        return out

    def shape(self, kind: str, params: list[float], span: Span, role: str, sugeno: bool, n_inputs: int, what: str):
        value_term = kind in ("constant", "linear")
        if value_term and not (sugeno and role == "output"):
            self.out.append(error(f"{what}: '{kind}' is a Sugeno output function, not a membership function of "
                                  f"{'a Mamdani output' if role == 'output' else 'an input'}", span,
                                  code="import-unknown"))
            return mt.Constant.unchecked(value=math.nan, span=span)
        if sugeno and role == "output" and not value_term:
            self.out.append(error(f"{what}: a Sugeno output takes 'constant' or 'linear', not '{kind}'", span,
                                  code="import-unknown"))
            return mt.Constant.unchecked(value=math.nan, span=span)
        if not all(math.isfinite(p) for p in params):
            return mt.Constant.unchecked(value=math.nan, span=span)  # already reported
        if kind == "constant":
            self.arity(what, kind, params, 1, span)
            return mt.Constant(value=params[0] if params else 0.0, span=span)
        if kind == "linear":
            if len(params) != n_inputs + 1:
                self.out.append(error(f"{what}: linear needs {n_inputs + 1} parameters (one factor per input, "
                                      f"then the constant), got {len(params)}", span, code="import-arity"))
                params = (params + [0.0] * (n_inputs + 1))[:n_inputs + 1]
            *factors, constant = params
            coefficients = tuple(mt.Coefficient(variable=Ref(name=name, span=span), value=f, span=span)
                                 for name, f in zip(self.input_names, factors) if f != 0)
            return mt.Linear(constant=constant, coefficients=coefficients, span=span)
        if kind not in SHAPES:
            self.out.append(error(f"{what}: unknown membership function '{kind}' (known: {', '.join(_MF_NAMES)})",
                                  span, did_you_mean(kind, _MF_NAMES), "import-unknown"))
            return mt.Constant.unchecked(value=math.nan, span=span)
        ours, fields = SHAPES[kind]
        if not self.arity(what, kind, params, len(fields), span):
            return mt.MEMBERSHIP_SHAPES[ours].unchecked(span=span, **dict.fromkeys(fields, 0.0))
        return make(mt.MEMBERSHIP_SHAPES[ours], span, self.out, f"{what} ({kind})", **dict(zip(fields, params)))

    def arity(self, what: str, kind: str, params: list[float], size: int, span: Span) -> bool:
        if len(params) < size:
            self.out.append(error(f"{what}: {kind} needs {size} parameters, got {len(params)}", span,
                                  code="import-arity"))
            return False
        if len(params) > size:  # MATLAB's MF functions read the first ones (fuzzylite's importer likewise)
            self.out.append(warning(f"{what}: {kind} takes {size} parameters; the other {len(params) - size} "
                                    "are ignored, as MATLAB does", span, code="import-ignored"))
        return True

    # ------------------------------------------------------------ rules
    def rules(self, section: _Section, inputs: list[Variable], outputs: list[Variable]) -> list[Rule]:
        out = []
        for text, n in section.lines:
            body = re.split(r"[%#]", text, maxsplit=1)[0].rstrip()
            if not body.strip():
                continue
            m = _RULE.match(body)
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


def read_fis(text: str, path: str = "<fis>") -> tuple[Document | None, list[Diagnostic]]:
    """A `.fis` text -> our model and every problem, located in the `.fis` (None on errors)."""
    reader = _Reader(text.removeprefix("\ufeff"), path)
    try:
        document = reader.document()
    except (KeyError, IndexError, ValueError) as e:  # a shape of file the reader did not foresee
        reader.out.append(error(f"cannot import this file: {e!r}", Span.point(path, 1, 1), code="internal"))
        document = None
    if any(d.severity == "error" for d in reader.out):
        document = None
    return document, reader.out


# ---------------------------------------------------------------- writing

_SHAPES_OUT = {ours: (matlab, fields) for matlab, (ours, fields) in SHAPES.items() if matlab != "linzmf"}


class _Writer:
    """One controller as `.fis` text; what FIS cannot say is an error in `self.out` at its span."""

    def __init__(self, c: Controller) -> None:
        self.c, self.out = c, []

    def refuse(self, message: str, span: Span | None, hint: str | None = None) -> None:
        self.out.append(error(f"cannot export to .fis: {message}", span, hint, "export"))

    def text(self) -> str:
        c, s = self.c, self.c.settings
        sugeno = s.defuzzifier in ("cos", "weighted_sum")
        rules = c.rules()
        self.check_settings(sugeno)
        lines = ["[System]", f"Name='{c.name}'", f"Type='{'sugeno' if sugeno else 'mamdani'}'", "Version=2.0",
                 f"NumInputs={len(c.inputs)}", f"NumOutputs={len(c.outputs)}", f"NumRules={len(rules)}",
                 f"AndMethod='{_T_OUT[s.t_norm]}'", f"OrMethod='{self.s_norm(s.s_norm, 'or')}'",
                 f"ImpMethod='{'prod' if sugeno else _T_OUT[s.implication]}'",
                 f"AggMethod='{'sum' if sugeno else self.s_norm(s.aggregation_or_default, 'aggregation')}'",
                 f"DefuzzMethod='{_D_OUT.get(s.defuzzifier, s.defuzzifier)}'"]
        clamp_note(c, "MATLAB", self.out)
        for role, variables in (("Input", c.inputs), ("Output", c.outputs)):
            for k, v in enumerate(variables, start=1):
                lines += ["", f"[{role}{k}]", f"Name='{v.name}'", f"Range=[{number(v.lo)} {number(v.hi)}]",
                          f"NumMFs={len(v.terms)}"]
                lines += [f"MF{j}='{t.name}':{self.mf(t, v, sugeno)}" for j, t in enumerate(v.terms, start=1)]
        lines += ["", "[Rules]"] + [self.rule(r) for r in rules]
        return "\n".join(lines) + "\n"

    def s_norm(self, name: str | None, what: str) -> str:
        if name not in _S_OUT:
            self.refuse(f"{what} '{name}' has no MATLAB name", self.c.span)
            return "max"
        return _S_OUT[name]

    def check_settings(self, sugeno: bool) -> None:
        c, s = self.c, self.c.settings
        if s.defuzzifier not in _D_OUT:
            self.refuse(f"MATLAB has no defuzzifier '{s.defuzzifier}'", c.span,
                        "use centroid, bisector, som, mom, lom, cos or weighted_sum")
        if not sugeno and (s.resolution, s.sampling) != (MATLAB_RESOLUTION, "inclusive"):
            self.out.append(warning(f"MATLAB samples the output at {MATLAB_RESOLUTION} points, both ends "
                                    f"included; this controller samples {s.resolution} points ({s.sampling}): "
                                    "results differ slightly", c.span, code="export"))
        if sugeno and s.aggregation is not None:
            self.refuse(f"a Sugeno system weighs each rule on its own; 'aggregation {s.aggregation}' cannot be "
                        "kept", c.span)
        if s.activation.kind != "general":
            self.refuse(f"MATLAB has no rule activation '{s.activation.kind}'", s.activation.span or c.span)
        for v in c.outputs:
            own = {k: val for k, val in v.options.items() if val is not None}
            if own:
                self.refuse(f"output '{v.name}' sets its own {', '.join(own)}; FIS settings are system-wide",
                            v.span)
            if v.lock_previous or v.lock_range:
                self.refuse(f"output '{v.name}' locks its {'previous value' if v.lock_previous else 'range'}",
                            v.span)
        for source in c.body:
            if source.kind != "rules":
                continue
            for key, ours in (("t_norm", s.t_norm), ("s_norm", s.s_norm), ("implication", s.implication)):
                if getattr(source, key) not in (None, ours):
                    self.refuse(f"a rules block sets its own {key.replace('_', '-')}; FIS operators are "
                                "system-wide", source.span)
            if source.activation is not None and source.activation.kind != "general":
                self.refuse(f"MATLAB has no rule activation '{source.activation.kind}'", source.span)
        no_fire = c.no_fire
        if no_fire.kind == "error":
            self.out.append(warning("MATLAB gives the middle of the output range when no rule fires, where this "
                                    "controller raises an error", no_fire.span or c.span, code="export"))
        else:
            for v in c.outputs:
                value = no_fire.value(v.name)
                if value is None or value != (v.lo + v.hi) / 2:
                    self.refuse(f"when no rule fires MATLAB sets '{v.name}' to the middle of its range "
                                f"({number((v.lo + v.hi) / 2)}), not {value if value is None else number(value)}",
                                no_fire.span or c.span)

    def mf(self, t: mt.Term, v: Variable, sugeno: bool) -> str:
        shape = t.shape
        if t.fou is not None:
            self.out.append(Diagnostic("note", f"the footprint of term '{t.name}' is left out (FIS is type-1)",
                                       t.fou.span or t.span, code="export"))
        if sugeno and v.role == "output":
            if shape.kind == "constant":
                return f"'constant',[{number(shape.value)}]"
            if shape.kind == "linear":
                factors = {k.variable.name: k.value for k in shape.coefficients}
                unknown = set(factors) - set(self.c.input_names)
                if unknown:
                    self.refuse(f"linear term '{t.name}' uses {', '.join(sorted(unknown))}, which are not inputs",
                                shape.span or t.span)
                values = [factors.get(n, 0.0) for n in self.c.input_names] + [shape.constant]
                return f"'linear',[{' '.join(number(x) for x in values)}]"
            self.refuse(f"a Sugeno output term is constant or linear, but '{t.name}' is {shape.kind}",
                        shape.span or t.span)
            return "'constant',[0]"
        if shape.kind not in _SHAPES_OUT:
            self.refuse(f"MATLAB has no membership function for {shape.kind} (term '{t.name}')", shape.span or t.span,
                        f"MATLAB has {', '.join(sorted(set(_SHAPES_OUT)))}")
            return "'trimf',[0 0 0]"
        if getattr(shape, "height", 1.0) != 1.0:
            self.refuse(f"term '{t.name}' has height {number(shape.height)}; MATLAB MFs reach 1",
                        shape.span or t.span)
        matlab, fields = _SHAPES_OUT[shape.kind]
        if shape.kind == "ramp" and shape.end < shape.start:
            matlab, fields = "linzmf", SHAPES["linzmf"][1]
        return f"'{matlab}',[{' '.join(number(getattr(shape, f)) for f in fields)}]"

    def rule(self, rule: Rule) -> str:
        c = self.c
        ins = dict.fromkeys(c.input_names, "0")
        e = rule.antecedent
        connective = "2" if isinstance(e, OrExpr) else "1"
        operands = e.operands if isinstance(e, (AndExpr, OrExpr)) else (e,)
        for p in operands:
            negated = isinstance(p, NotExpr)
            if negated:
                p = p.operand
            if not isinstance(p, Proposition):
                self.refuse("a FIS rule is one AND or one OR of 'input is [not] term'", rule.span,
                            "split the rule into several rules")
                continue
            hedges = p.hedges
            if hedges[:1] == ("not",):
                negated, hedges = not negated, hedges[1:]
            name = p.variable.name
            if hedges == ("any",):
                continue  # always 1: MATLAB's "don't care"
            var = c.variable(name)
            if var is None or var.role != "input" or p.term is None or var.term(p.term.name) is None:
                self.refuse(f"'{name}' is not an input with term '{p.term.name if p.term else ''}'", p.span)
                continue
            if hedges not in _HEDGES_OUT:
                self.refuse(f"hedge '{' '.join(hedges)}' has no FIS number", p.span,
                            "FIS (Octave) knows somewhat, very, extremely, very very")
                continue
            if ins[name] != "0":
                self.refuse(f"'{name}' appears twice in one rule; a FIS rule gives one term per input", p.span)
            index = var.term_names.index(p.term.name) + 1 + _HEDGES_OUT[hedges]
            ins[name] = number(-index if negated else index)
        outs = dict.fromkeys(c.output_names, "0")
        for a in rule.consequents:
            var = c.variable(a.variable.name)
            if var is None or var.term(a.term.name) is None:
                self.refuse(f"'{a.variable.name} is {a.term.name}' names no output term", a.span)
                continue
            if a.hedges not in _HEDGES_OUT:
                self.refuse(f"hedge '{' '.join(a.hedges)}' has no FIS number", a.span)
                continue
            outs[var.name] = number(var.term_names.index(a.term.name) + 1 + _HEDGES_OUT[a.hedges])
        return f"{' '.join(ins.values())}, {' '.join(outs.values())} ({number(rule.weight)}) : {connective}"


def write_fis(source: Document | Controller, diagnostics: list[Diagnostic] | None = None, *,
              name: str | None = None) -> str:
    """The type-1 part of a controller as `.fis` text.

    Raises `ModelError` with every problem when something cannot be said in FIS (a term kind MATLAB
    lacks, per-block operators, ...); warnings and notes (approximations) go to `diagnostics`.
    """
    controller = controller_of(source, name, "a .fis file")
    writer = _Writer(controller)
    text = writer.text()
    refuse(writer.out, diagnostics, source.sources() if isinstance(source, Document) else {})
    return text
