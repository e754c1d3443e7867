"""The FuzzyLite Language (`.fll`, fuzzylite 6-8) <-> our model.

An `.fll` file is line-oriented `key: value` text: an `Engine:` line, then `InputVariable:`,
`OutputVariable:` and `RuleBlock:` sections whose indented lines set `range`, `term`, `defuzzifier`,
`rule`, ...; `#` starts a comment. `read_fll` builds one `Controller` per engine and reports every problem
at once, located in the `.fll` (1-based line and column); `write_fll` writes the T1 part of a controller
back, every default stated, so that fuzzylite reads the same engine.

fuzzylite keeps operators where we keep them differently, so the reader maps:
- each output's `defuzzifier` / `aggregation`: what most outputs share becomes the controller's line, the
  others the outputs' own lines;
- each rule block's `conjunction` / `disjunction` / `implication` / `activation`: what most blocks share
  becomes the controller's, the others the blocks' own lines; `none` means "unused" and takes the
  controller's (an `and` under `conjunction: none` is an error, as in fuzzylite);
- `default` (nan when absent, as in fuzzylite): `when no rule fires: y = nan, ...` for every output;
- `WeightedAverage` / `WeightedSum` by type: TakagiSugeno -> cos / weighted_sum, Tsukamoto -> tsukamoto /
  tsukamoto_sum, Automatic (or no type) -> the type fuzzylite infers from the output's terms.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass, field
from pathlib import PurePath

from fuzzyrules.errors import Diagnostic, Span, error, warning
from fuzzyrules.interop.common import Namer, controller_of, make, number, refuse
from fuzzyrules.interop.emit import attach_comments
from fuzzyrules.interop.tables import tabulate_document
from fuzzyrules.model import terms as mt
from fuzzyrules.model.base import Ref
from fuzzyrules.model.controller import (
    INTEGRAL_DEFUZZIFIERS, Controller, DefaultValue, NoFireDefault, NoFireError, Settings,
)
from fuzzyrules.model.document import Document
from fuzzyrules.model.rules import (
    HEDGES, Activation, AndExpr, Assignment, NotExpr, OrExpr, Proposition, Rule, RulesBlock, RuleTable,
)
from fuzzyrules.model.variables import Variable
from fuzzyrules.suggest import did_you_mean

T_NORMS = {"Minimum": "min", "AlgebraicProduct": "product", "BoundedDifference": "lukasiewicz",
           "DrasticProduct": "drastic", "EinsteinProduct": "einstein", "HamacherProduct": "hamacher",
           "NilpotentMinimum": "nilpotent"}
"""fuzzylite TNorm -> our t-norm (conjunction, implication)."""
S_NORMS = {"Maximum": "max", "AlgebraicSum": "probor", "BoundedSum": "bounded", "DrasticSum": "drastic",
           "EinsteinSum": "einstein", "HamacherSum": "hamacher", "NilpotentMaximum": "nilpotent",
           "UnboundedSum": "sum", "NormalizedSum": "bounded"}
"""fuzzylite SNorm -> our s-norm (disjunction, aggregation). NormalizedSum, (a + b) / max(1, a + b), is the
bounded sum min(1, a + b) on memberships."""
INTEGRAL = {"Centroid": "centroid", "Bisector": "bisector", "SmallestOfMaximum": "som",
            "MeanOfMaximum": "mom", "LargestOfMaximum": "lom"}
WEIGHTED = {("WeightedAverage", "TakagiSugeno"): "cos", ("WeightedAverage", "Tsukamoto"): "tsukamoto",
            ("WeightedSum", "TakagiSugeno"): "weighted_sum", ("WeightedSum", "Tsukamoto"): "tsukamoto_sum"}
WEIGHTED_TYPES = ("TakagiSugeno", "Tsukamoto", "Automatic")
ACTIVATIONS = {"General": "general", "First": "first", "Last": "last", "Highest": "highest",
               "Lowest": "lowest", "Proportional": "proportional", "Threshold": "threshold"}
COMPARATORS = {"<": "lt", "<=": "le", "==": "eq", "!=": "ne", ">=": "ge", ">": "gt"}
TERMS = {"Triangle": mt.Triangle, "Trapezoid": mt.Trapezoid, "Gaussian": mt.Gaussian,
         "GaussianProduct": mt.Gaussian2, "Bell": mt.Bell, "Sigmoid": mt.Sigmoid, "ZShape": mt.ZShape,
         "SShape": mt.SShape, "PiShape": mt.PiShape, "Rectangle": mt.Rectangle, "Ramp": mt.Ramp,
         "Spike": mt.Spike, "Cosine": mt.Cosine, "Concave": mt.Concave, "Binary": mt.Binary,
         "SigmoidDifference": mt.SigmoidDifference, "SigmoidProduct": mt.SigmoidProduct, "Arc": mt.Arc,
         "SemiEllipse": mt.SemiEllipse}
"""fuzzylite Term -> our shape; the parameters come in the same order (then an optional height)."""
VALUE_TERMS = ("Constant", "Linear", "Function")
"""Terms fuzzylite's weighted defuzzifiers take as Takagi-Sugeno values."""
FL_MONOTONIC = ("Arc", "Concave", "Ramp", "SShape", "Sigmoid", "ZShape")
"""Terms fuzzylite's Automatic type takes as Tsukamoto (its `is_monotonic`)."""

_KEYS = {
    "Engine": ("description",),
    "InputVariable": ("description", "enabled", "range", "lock-range", "term"),
    "OutputVariable": ("description", "enabled", "range", "lock-range", "aggregation", "defuzzifier",
                       "default", "lock-previous", "term"),
    "RuleBlock": ("description", "enabled", "conjunction", "disjunction", "implication", "activation", "rule"),
}
_FL_OUT = {
    "t": {v: k for k, v in reversed(T_NORMS.items())},
    "s": {v: k for k, v in reversed(S_NORMS.items())},
    "integral": {v: k for k, v in INTEGRAL.items()},
    "weighted": {v: f"{k[0]} {k[1]}" for k, v in WEIGHTED.items()},
    "terms": {cls.model_fields["kind"].default: k for k, cls in TERMS.items()},
    "activation": {v: k for k, v in ACTIVATIONS.items()},
    "comparator": {v: k for k, v in COMPARATORS.items()},
}


def fl_identifier(name: str) -> str:
    """The name fuzzylite itself uses for `name` (its `Op.as_identifier`): letters, digits and `_` kept,
    a leading digit prefixed with `_`. Rules refer to variables and terms by this name."""
    out = "".join(ch for ch in name if ch.isalnum() or ch == "_") or "_"
    return f"_{out}" if out[0].isdigit() else out


# ---------------------------------------------------------------- reading: lines and sections


@dataclass
class _Line:
    """One `key: value` line: 1-based line number, the columns of key and value."""

    number: int
    key: str
    value: str
    key_column: int
    value_column: int

    def words(self) -> list[tuple[str, int]]:
        """The value's whitespace-separated words with their columns."""
        return [(m.group(), self.value_column + m.start()) for m in re.finditer(r"\S+", self.value)]


@dataclass
class _Section:
    kind: str  # Engine | InputVariable | OutputVariable | RuleBlock
    head: _Line
    lines: list[_Line] = field(default_factory=list)


class _Reader:
    """One pass over one `.fll` text; problems collect in `self.out`, descriptions in `self.comments`."""

    def __init__(self, text: str, path: str) -> None:
        self.text, self.path = text, path
        self.out: list[Diagnostic] = []
        self.comments: dict[tuple, str] = {}

    def at(self, line: int, column: int, width: int = 1) -> Span:
        return Span.point(self.path, line, column, max(1, width))

    def line_span(self, line: _Line) -> Span:
        return Span(self.path, line.number, line.key_column, line.number,
                    line.value_column + len(line.value))

    def value_span(self, line: _Line) -> Span:
        return self.at(line.number, line.value_column, len(line.value) or 1)

    def err(self, message: str, span: Span | None, hint: str | None = None, code: str = "import") -> None:
        self.out.append(error(message, span, hint, code))

    def warn(self, message: str, span: Span | None, hint: str | None = None, code: str = "import") -> None:
        self.out.append(warning(message, span, hint, code))

    def note(self, message: str, span: Span | None, hint: str | None = None, code: str = "import") -> None:
        self.out.append(Diagnostic("note", message, span, hint, code))

    def lines(self) -> list[_Line]:
        out = []
        for number_, raw in enumerate(self.text.split("\n"), start=1):
            code = raw.rstrip("\r").split("#", 1)[0]  # fuzzylite drops everything after '#'
            if not code.strip():
                continue
            key_column = len(code) - len(code.lstrip()) + 1
            key, colon, value = code.strip().partition(":")
            if not colon:
                self.err(f"expected 'key: value', but found '{code.strip()}'", self.at(number_, key_column,
                         len(code.strip())), "every FLL line is 'key: value', e.g. 'range: 0 1'", "fll-syntax")
                continue
            after = code.index(":", key_column - 1) + 1
            value_column = after + (len(code[after:]) - len(code[after:].lstrip())) + 1
            out.append(_Line(number_, key.strip(), value.strip(), key_column, value_column))
        return out

    def sections(self, lines: list[_Line]) -> list[list[_Section]]:
        """The sections grouped by engine (a new `Engine:` line starts the next one)."""
        engines: list[list[_Section]] = []
        current: _Section | None = None
        for line in lines:
            if line.key in _KEYS:
                current = _Section(line.key, line)
                if line.key == "Engine" or not engines:
                    engines.append([])
                engines[-1].append(current)
            elif current is None:
                self.err(f"'{line.key}' comes before any section", self.line_span(line),
                         "an FLL file starts with 'Engine: NAME'", "fll-syntax")
            elif line.key not in _KEYS[current.kind]:
                known = _KEYS[current.kind]
                self.err(f"'{line.key}' is not a key of {current.kind} (known: {', '.join(known)})",
                         self.at(line.number, line.key_column, len(line.key)), did_you_mean(line.key, known),
                         "fll-key")
            else:
                current.lines.append(line)
        return engines

    def single(self, section: _Section) -> dict[str, _Line]:
        """The section's keys other than `term` / `rule`; a repeated key is a warning, the last one counts."""
        out: dict[str, _Line] = {}
        for line in section.lines:
            if line.key in ("term", "rule"):
                continue
            if line.key in out:
                self.warn(f"'{line.key}' is given twice in {section.kind} '{section.head.value}'; the last one "
                          f"counts (as in fuzzylite)", self.line_span(line), f"first given at line "
                          f"{out[line.key].number}", "fll-duplicate")
            out[line.key] = line
        return out

    # ------------------------------------------------------------ values
    def number(self, text: str, line: int, column: int, what: str) -> float | None:
        try:
            return float(text)
        except ValueError:
            self.err(f"{what} must be a number, got '{text}'", self.at(line, column, len(text)), code="fll-number")
            return None

    def boolean(self, line: _Line | None, default: bool) -> bool:
        if line is None:
            return default
        if line.value in ("true", "false"):
            return line.value == "true"
        self.err(f"'{line.key}' must be true or false, got '{line.value}'", self.value_span(line), code="fll-value")
        return default

    def norm(self, line: _Line | None, table: dict[str, str], what: str) -> str | None:
        """A t-norm or s-norm name (None for `none` or absent)."""
        if line is None or line.value in ("", "none"):
            return None
        if line.value not in table:
            self.err(f"unknown {what} '{line.value}' (known: {', '.join(table)}, none)", self.value_span(line),
                     did_you_mean(line.value, table), "fll-name")
            return None
        return table[line.value]

    # ------------------------------------------------------------ document
    def document(self) -> Document | None:
        engines = self.sections(self.lines())
        if not engines:
            self.err("no engine in the file", self.at(1, 1), "an FLL file starts with 'Engine: NAME'", "fll-syntax")
            return None
        names = Namer("engine", self.out)
        controllers = [c for sections in engines if (c := self.engine(sections, names)) is not None]
        return Document(path=self.path, source=self.text, controllers=tuple(controllers))

    def engine(self, sections: list[_Section], names: Namer) -> Controller | None:
        head = sections[0] if sections[0].kind == "Engine" else None
        raw = head.head.value if head is not None else ""
        where = self.at(head.head.number, head.head.value_column, len(raw)) if head else self.at(1, 1)
        if not raw:
            raw = fl_identifier(PurePath(self.path).stem or "engine")
            self.note(f"the engine has no name; the controller is called '{raw}' after the file", where,
                      code="fll-name")
        if fl_identifier(raw) != raw:
            self.warn(f"fuzzylite reads the name '{raw}' as '{fl_identifier(raw)}'", where, code="import-rename")
        name = names(fl_identifier(raw), where)
        if head is not None:
            description = self.single(head).get("description")
            if description is not None:
                self.comments[("controller", name)] = description.value
        engine = _Engine(name, where)
        variables = Namer("variable", self.out)
        for section in sections:
            if section.kind in ("InputVariable", "OutputVariable"):
                self.variable(section, engine, variables)
        for v in engine.all:  # every variable is known by now: a Linear term names the inputs
            v.terms = self.terms(v, engine)
            if v.role == "output":
                self.output_settings(v, v.terms)
        blocks = [self.rule_block(s, engine) for s in sections if s.kind == "RuleBlock"]
        return engine.controller(self, [b for b in blocks if b is not None])

    # ------------------------------------------------------------ variables
    def variable(self, section: _Section, engine: _Engine, names: Namer) -> None:
        role = "input" if section.kind == "InputVariable" else "output"
        head = section.head
        span = self.at(head.number, head.value_column, len(head.value))
        if not head.value:
            self.err(f"{section.kind} without a name", self.line_span(head), code="fll-name")
            return
        keys = self.single(section)
        fl_name = fl_identifier(head.value)
        if fl_name != head.value:
            self.warn(f"fuzzylite reads the name '{head.value}' as '{fl_name}'", span, code="import-rename")
        name = names(fl_name, span)
        info = _VariableInfo(name=name, role=role, span=span, keys=keys, fl_name=fl_name)
        if not self.boolean(keys.get("enabled"), True):
            info.enabled = False
        lo, hi = self.range(keys.get("range"), head, name)
        info.lock_range_line = keys.get("lock-range")
        info.lock_range = self.boolean(info.lock_range_line, False)
        engine.all.append(info)
        info.term_lines = [line for line in section.lines if line.key == "term"]
        fields = {"name": name, "role": role, "lo": lo, "hi": hi}
        if role == "output":
            info.lock_previous = self.boolean(keys.get("lock-previous"), False)
            info.default = self.default(keys.get("default"))
        info.fields = fields
        if (description := keys.get("description")) is not None:
            self.comments[("variable", engine.name, name)] = description.value

    def range(self, line: _Line | None, head: _Line, name: str) -> tuple[float, float]:
        if line is None:
            self.err(f"variable '{name}' has no range", self.line_span(head),
                     "add 'range: LO HI' (fuzzyrules needs a finite universe)", "fll-range")
            return 0.0, 1.0
        words = line.words()
        if len(words) != 2:
            self.err(f"range must be two numbers 'LO HI', got '{line.value}'", self.value_span(line), code="fll-range")
            return 0.0, 1.0
        values = [self.number(w, line.number, c, "range") for w, c in words]
        if None in values:
            return 0.0, 1.0
        lo, hi = values
        if not (math.isfinite(lo) and math.isfinite(hi)):
            self.err(f"range of '{name}' must be finite, got {line.value}", self.value_span(line),
                     "centroids, clamping and coverage need finite bounds", "fll-range")
            return 0.0, 1.0
        if lo > hi:
            self.err(f"range of '{name}' is empty: {number(lo)} > {number(hi)}", self.value_span(line),
                     "write the range as 'LO HI' with LO <= HI", "fll-range")
            return 0.0, 1.0
        return lo, hi

    def default(self, line: _Line | None) -> float:
        if line is None:
            return math.nan
        v = self.number(line.value, line.number, line.value_column, "default")
        if v is None:
            return math.nan
        if math.isinf(v):
            self.err(f"default must be a finite number or nan, got {line.value}", self.value_span(line),
                     code="fll-value")
            return math.nan
        return v

    def terms(self, info: _VariableInfo, engine: _Engine) -> list[mt.Term]:
        out, first = [], {}
        names = Namer(f"term of '{info.name}'", self.out)
        for line in info.term_lines:
            m = re.match(r"(\S+)(\s+(\S+))?(\s+(.*))?$", line.value)
            raw, kind, params = m.group(1), m.group(3), m.group(5) or ""
            name_span = self.at(line.number, line.value_column, len(raw))
            if kind is None:
                self.err(f"expected 'term: NAME KIND [parameters]', but found '{line.value}'",
                         self.value_span(line), code="fll-term")
                continue
            kind_column = line.value_column + m.start(3)
            params_column = line.value_column + (m.start(5) if m.group(5) is not None else len(line.value))
            fl_name = fl_identifier(raw)
            if fl_name in first:
                self.err(f"duplicate term '{fl_name}' in variable '{info.name}' (lines {first[fl_name]} and "
                         f"{line.number})", name_span,
                         f"'{fl_name}' is first defined at line {first[fl_name]}; fuzzylite 8 uses the last, fuzzylite "
                         "C++ the first: rename one of them", "duplicate")
                continue
            first[fl_name] = line.number
            if fl_name != raw:
                self.warn(f"fuzzylite reads the name '{raw}' as '{fl_name}'", name_span, code="import-rename")
            name = names(fl_name, name_span)
            info.term_names[fl_name] = name
            shape = self.shape(kind, params, line, kind_column, params_column, info, engine)
            if shape is None:
                continue
            info.kinds[name] = kind
            out.append(make(mt.Term, name_span, self.out, f"term '{name}'", name=name, shape=shape))
        return out

    def shape(self, kind: str, params: str, line: _Line, kind_column: int, column: int, info, engine):
        """One term's shape from its kind and parameter text; None (reported) when it cannot be built."""
        where = self.at(line.number, column, len(params) or 1)
        if kind == "Function":
            return self.formula(params, line.number, column, engine)
        values = []
        for m in re.finditer(r"\S+", params):
            v = self.number(m.group(), line.number, column + m.start(), f"parameter of {kind}")
            if v is None:
                return None
            values.append(v)
        if kind == "Constant":
            if len(values) != 1:
                self.err(f"Constant takes 1 parameter, got {len(values)}", where, code="fll-arity")
                return None
            return make(mt.Constant, where, self.out, "Constant", value=values[0])
        if kind == "Linear":
            return self.linear(values, where, info, engine)
        if kind == "Discrete":
            height = values.pop() if len(values) % 2 else 1.0
            if not values:
                self.err("Discrete takes pairs 'x1 y1 x2 y2 ...', got none", where, code="fll-arity")
                return None
            points = tuple(zip(values[0::2], values[1::2]))
            return make(mt.Discrete, where, self.out, "Discrete", points=points, height=height)
        cls = TERMS.get(kind)
        if cls is None:
            known = (*TERMS, "Constant", "Linear", "Function", "Discrete")
            self.err(f"unknown term kind '{kind}' (known: {', '.join(known)})",
                     self.at(line.number, kind_column, len(kind)), did_you_mean(kind, known), "fll-term")
            return None
        names = mt.positional_params(cls)
        if len(values) not in (len(names), len(names) + 1):
            self.err(f"{kind} takes {len(names)} parameters (or {len(names) + 1} with the height), got "
                     f"{len(values)}", where, f"write 'term: NAME {kind} {' '.join(names)} [height]'", "fll-arity")
            return None
        fields = dict(zip(names, values))
        if len(values) > len(names):
            fields["height"] = values[-1]
        if kind == "Binary" and math.isinf(fields["direction"]) and math.isfinite(fields["start"]):
            # only the side of `start` that `direction` points to matters; our parameters are finite
            fields["direction"] = fields["start"] + math.copysign(1.0, fields["direction"])
            self.note(f"Binary direction {number(values[1])} is written {number(fields['direction'])} (start "
                      f"{'+' if values[1] > 0 else '-'} 1): the same side of start", where, code="fll-binary")
        return make(cls, where, self.out, kind, **fields)

    def linear(self, values: list[float], where: Span, info, engine: _Engine):
        """fuzzylite `Linear c1 ... cn [k]`: one coefficient per input variable (in order), then the constant."""
        inputs = [v.name for v in engine.inputs]
        if len(values) not in (len(inputs), len(inputs) + 1):
            self.err(f"Linear takes {len(inputs)} coefficients (one per input variable: {', '.join(inputs)}) and "
                     f"an optional constant, got {len(values)} values", where, code="fll-arity")
            return None
        constant = values[len(inputs)] if len(values) > len(inputs) else 0.0
        coefficients = tuple(mt.Coefficient(variable=Ref(name=n, span=where), value=v, span=where)
                             for n, v in zip(inputs, values))
        return make(mt.Linear, where, self.out, "Linear", constant=constant, coefficients=coefficients)

    def formula(self, text: str, line: int, column: int, engine: _Engine):
        """A `Function` term; variables renamed on import are renamed in its text too."""
        from fuzzyrules.model.formula import FormulaError, parse_formula

        where = self.at(line, column, len(text) or 1)
        if not text.strip():
            self.err("Function needs a formula", where, code="fll-term")
            return None
        if '"' in text:
            self.err("a formula with '\"' cannot be written in .rules", where, code="fll-term")
            return None
        renames = {v.fl_name: v.name for v in engine.all if v.fl_name != v.name}
        if renames:
            text = re.sub(r"[A-Za-z_][A-Za-z0-9_]*", lambda m: renames.get(m.group(), m.group()), text)
        try:
            parse_formula(text)
        except FormulaError as e:
            self.err(f"formula: {e.message}", self.at(line, column + e.offset, e.width), e.hint, "formula")
            return None
        return mt.Formula(text=text, span=where)

    # ------------------------------------------------------------ outputs
    def output_settings(self, info: _VariableInfo, terms: list[mt.Term]) -> None:
        """The output's defuzzifier, resolution and aggregation, checked against fuzzylite's semantics."""
        line = info.keys.get("defuzzifier")
        if line is None or line.value in ("", "none"):
            self.err(f"output '{info.name}' has no defuzzifier", line and self.value_span(line) or info.span,
                     "add e.g. 'defuzzifier: Centroid 1000' or 'defuzzifier: WeightedAverage TakagiSugeno'",
                     "fll-defuzzifier")
            return
        (name, name_column), *params = line.words()
        span = self.value_span(line)
        kinds = [info.kinds.get(t.name) for t in terms]
        if name in INTEGRAL:
            info.defuzzifier, info.resolution = INTEGRAL[name], 1000
            if len(params) > 1:
                self.err(f"{name} takes one parameter (the resolution), got {len(params)}", span, code="fll-arity")
            elif params:
                text, column = params[0]
                if not re.fullmatch(r"\d+", text) or not 2 <= int(text) <= 100_000:
                    self.err(f"{name} resolution must be a whole number from 2 to 100000, got '{text}'",
                             self.at(line.number, column, len(text)), code="fll-value")
                else:
                    info.resolution = int(text)
            crisp = [t.name for t, k in zip(terms, kinds) if k in ("Constant", "Linear")]
            if crisp:
                self.err(f"{name} needs membership functions, but output '{info.name}' has Takagi-Sugeno terms "
                         f"({', '.join(crisp)})", span, "use 'WeightedAverage TakagiSugeno'", "fll-defuzzifier")
            # a Function under a sampled defuzzifier is a membership function of x, the output's value
        elif name in ("WeightedAverage", "WeightedSum"):
            kind = params[0][0] if params else "Automatic"
            if len(params) > 1 or kind not in WEIGHTED_TYPES:
                self.err(f"{name} takes one type ({', '.join(WEIGHTED_TYPES)}), got '{' '.join(p for p, _ in params)}'",
                         span, code="fll-value")
                return
            if kind == "Automatic":
                kind = self.infer_type(name, info, terms, kinds, span)
                if kind is None:
                    return
            info.defuzzifier = WEIGHTED[(name, kind)]
            if kind == "TakagiSugeno":
                shapes = [t.name for t, k in zip(terms, kinds) if k not in VALUE_TERMS]
                if shapes:
                    self.err(f"{name} TakagiSugeno over membership functions ({', '.join(shapes)}) is not supported: "
                             "fuzzylite evaluates each at the firing degree", span,
                             "give the output Constant, Linear or Function terms", "fll-defuzzifier")
            else:
                bad = [t.name for t in terms if t.shape.kind not in mt.MONOTONIC_SHAPES]
                if bad:
                    self.err(f"Tsukamoto needs monotonic terms ({', '.join(mt.MONOTONIC_SHAPES)}), but output "
                             f"'{info.name}' has {', '.join(bad)}", span, code="fll-defuzzifier")
        else:
            known = (*INTEGRAL, "WeightedAverage", "WeightedSum")
            self.err(f"unknown defuzzifier '{name}' (known: {', '.join(known)})",
                     self.at(line.number, name_column, len(name)), did_you_mean(name, known), "fll-name")
            return
        agg = info.keys.get("aggregation")
        info.aggregation = self.norm(agg, S_NORMS, "aggregation")
        unknown = agg is not None and agg.value not in ("", "none", *S_NORMS)  # already reported
        if info.defuzzifier in INTEGRAL_DEFUZZIFIERS and info.aggregation is None and not unknown:
            self.err(f"{name} needs an aggregation, but output '{info.name}' has none",
                     self.value_span(agg) if agg is not None else info.span, "add 'aggregation: Maximum'",
                     "fll-aggregation")

    def infer_type(self, name: str, info, terms, kinds, span: Span) -> str | None:
        """fuzzylite's Automatic type: TakagiSugeno over Constant / Linear / Function, Tsukamoto over
        monotonic terms; anything else is its 'inverse Tsukamoto', which we lack."""
        if all(k in VALUE_TERMS for k in kinds):
            return "TakagiSugeno"
        if all(k in FL_MONOTONIC for k in kinds):
            return "Tsukamoto"
        self.err(f"{name} cannot tell the type of output '{info.name}' from its terms "
                 f"({', '.join(sorted(set(k for k in kinds if k)))})", span,
                 f"state the type: '{name} TakagiSugeno' or '{name} Tsukamoto'", "fll-defuzzifier")
        return None

    # ------------------------------------------------------------ rule blocks
    def rule_block(self, section: _Section, engine: _Engine) -> _Block | None:
        keys = self.single(section)
        head = section.head
        if not self.boolean(keys.get("enabled"), True):
            self.warn(f"rule block '{head.value}' is disabled: it is left out", self.line_span(head),
                      "fuzzylite does not evaluate disabled rule blocks", "fll-disabled")
            return None
        block = _Block(head=head, keys=keys)
        block.t_norm = self.norm(keys.get("conjunction"), T_NORMS, "conjunction")
        block.s_norm = self.norm(keys.get("disjunction"), S_NORMS, "disjunction")
        block.implication = self.norm(keys.get("implication"), T_NORMS, "implication")
        block.activation = self.activation(keys.get("activation"), head)
        for line in section.lines:
            if line.key == "rule":
                parsed = self.rule(line, engine)
                if parsed is not None:
                    block.rules.append(parsed[0])
                    block.tokens.append(parsed[1])
        text = "rule block" + (f" '{head.value}'" if head.value else "")
        description = keys.get("description")
        block.comment = f"{text}: {description.value}" if description is not None else (
            text if head.value else None)
        return block

    def activation(self, line: _Line | None, head: _Line) -> Activation:
        if line is None or line.value in ("", "none"):
            where = self.value_span(line) if line is not None else self.line_span(head)
            self.warn("the rule block has no activation method; General is assumed", where,
                      "fuzzylite needs one: add 'activation: General'", "fll-activation")
            return Activation()
        (name, column), *params = line.words()
        if name not in ACTIVATIONS:
            self.err(f"unknown activation '{name}' (known: {', '.join(ACTIVATIONS)})",
                     self.at(line.number, column, len(name)), did_you_mean(name, ACTIVATIONS), "fll-name")
            return Activation()
        kind = ACTIVATIONS[name]
        span = self.value_span(line)
        expected = {"first": 2, "last": 2, "highest": 1, "lowest": 1, "threshold": 2}.get(kind, 0)
        if params and len(params) != expected:
            self.err(f"{name} takes {expected or 'no'} parameters, got {len(params)}", span, code="fll-arity")
            return Activation(kind=kind)
        fields: dict[str, object] = {"kind": kind}
        if kind == "threshold":
            fields["comparison"] = "gt"  # fuzzylite's default comparator is '>'
        if params and kind in ("first", "last", "highest", "lowest"):
            text, column = params[0]
            if not re.fullmatch(r"\d+", text) or int(text) < 1:
                self.err(f"{name} rules must be a whole number >= 1, got '{text}'",
                         self.at(line.number, column, len(text)), code="fll-value")
            else:
                fields["rules"] = int(text)
        if params and kind in ("first", "last"):
            text, column = params[1]
            v = self.number(text, line.number, column, f"{name} threshold")
            if v is not None:
                fields["threshold"] = v
        if params and kind == "threshold":
            (op, op_column), (text, column) = params
            if op not in COMPARATORS:
                self.err(f"unknown comparator '{op}' (known: {', '.join(COMPARATORS)})",
                         self.at(line.number, op_column, len(op)), code="fll-value")
            else:
                fields["comparison"] = COMPARATORS[op]
            v = self.number(text, line.number, column, "Threshold threshold")
            if v is not None:
                fields["threshold"] = v
        return make(Activation, span, self.out, name, **fields)

    def rule(self, line: _Line, engine: _Engine) -> tuple[Rule, list[_Token]] | None:
        """A rule and the tokens of its condition (to locate an `and` / `or` that its block cannot take)."""
        tokens = [_Token(m.group(), line.number, line.value_column + m.start())
                  for m in re.finditer(r"[()]|[^\s()]+", line.value)]
        span = self.value_span(line)
        if not tokens:
            self.err("empty rule", self.line_span(line), "write 'rule: if X is A then Y is B'", "fll-rule")
            return None
        parser = _RuleParser(tokens, engine, self.path, span)
        try:
            result = parser.rule()
            for message, token in parser.notes:
                self.note(message, self.at(token.line, token.column, len(token.text)))
            return result
        except _RuleError as e:
            where = self.at(e.token.line, e.token.column, len(e.token.text)) if e.token is not None else span
            self.err(e.message, where, e.hint, "fll-rule")
            return None


# ---------------------------------------------------------------- reading: engine state and rules


@dataclass
class _VariableInfo:
    """What the reader learns about one variable before the controller is assembled."""

    name: str
    role: str
    span: Span
    keys: dict[str, _Line]
    fl_name: str
    enabled: bool = True
    lock_range: bool = False
    lock_range_line: _Line | None = None
    lock_previous: bool = False
    default: float = math.nan
    fields: dict = field(default_factory=dict)
    term_lines: list[_Line] = field(default_factory=list)
    term_names: dict[str, str] = field(default_factory=dict)  # fuzzylite name -> ours
    kinds: dict[str, str] = field(default_factory=dict)  # our term name -> fuzzylite kind
    terms: list[mt.Term] = field(default_factory=list)
    defuzzifier: str | None = None
    resolution: int | None = None
    aggregation: str | None = None


@dataclass
class _Block:
    head: _Line
    keys: dict[str, _Line]
    t_norm: str | None = None
    s_norm: str | None = None
    implication: str | None = None
    activation: Activation = field(default_factory=Activation)
    rules: list[Rule] = field(default_factory=list)
    tokens: list[list[_Token]] = field(default_factory=list)  # each rule's condition tokens
    comment: str | None = None


def _key(value: object) -> object:
    """A hashable stand-in for comparing settings (an Activation node also carries its span)."""
    return value.model_dump_json() if isinstance(value, Activation) else value


def _majority(values: list) -> object:
    """The value more than half of `values` share, else None (each then keeps its own line)."""
    if not values:
        return None
    value, count = Counter(values).most_common(1)[0]
    return value if 2 * count > len(values) else None


class _Engine:
    """The variables of one engine while it is read; `controller` assembles the model."""

    def __init__(self, name: str, span: Span) -> None:
        self.name, self.span = name, span
        self.all: list[_VariableInfo] = []

    @property
    def inputs(self) -> list[_VariableInfo]:
        return [v for v in self.all if v.role == "input"]

    @property
    def outputs(self) -> list[_VariableInfo]:
        return [v for v in self.all if v.role == "output"]

    def find(self, fl_name: str) -> _VariableInfo | None:
        return next((v for v in self.all if v.fl_name == fl_name), None)

    def controller(self, reader: _Reader, blocks: list[_Block]) -> Controller:
        reader_checks(reader, blocks, self.outputs)
        self.disabled(reader, blocks)
        outputs = [v for v in self.outputs if v.enabled]
        settings, per_output = self.output_settings(outputs)
        settings.update(self.block_settings(blocks))
        built = make(Settings, None, reader.out, "settings", **settings)
        # fuzzylite clamps an input only with lock-range; otherwise its terms are evaluated where it is
        inputs = tuple(make(Variable, v.span, reader.out, f"variable '{v.name}'", terms=tuple(v.terms),
                            outside="clamp" if v.lock_range else "extrapolate", **v.fields)
                       for v in self.inputs)
        outs = tuple(make(Variable, v.span, reader.out, f"variable '{v.name}'", terms=tuple(v.terms),
                          lock_previous=v.lock_previous, lock_range=v.lock_range, **v.fields, **per_output[v.name])
                     for v in outputs)
        defaults = tuple(DefaultValue(variable=Ref(name=v.name, span=v.span), value=v.default, span=v.span)
                         for v in outputs)
        body = []
        for block in blocks:
            if block.comment:
                reader.comments[("rules", self.name, len(body))] = block.comment
            own = {}
            for key in ("t_norm", "s_norm", "implication", "activation"):
                value = getattr(block, key)
                own[key] = value if value is not None and _key(value) != _key(getattr(built, key)) else None
            body.append(RulesBlock(rules=tuple(block.rules), span=reader.line_span(block.head), **own))
        return make(Controller, self.span, reader.out, f"engine '{self.name}'", name=self.name, settings=built,
                    no_fire=NoFireDefault(values=defaults) if defaults else NoFireError(), inputs=inputs,
                    outputs=outs, body=tuple(body))

    def disabled(self, reader: _Reader, blocks: list[_Block]) -> None:
        """Disabled outputs are left out with the consequents that set them; a disabled input in a rule
        (fuzzylite gives its propositions 0) cannot be expressed."""
        for v in self.all:
            if v.enabled:
                continue
            line = v.keys["enabled"]
            if v.role == "output":
                reader.warn(f"output '{v.name}' is disabled: it is left out, with the rules' assignments to it",
                            reader.line_span(line), "fuzzylite neither evaluates nor defuzzifies it", "fll-disabled")
            used = [r for b in blocks for r in b.rules for p in r.propositions() if p.variable.name == v.name]
            if used:
                reader.err(f"disabled {v.role} '{v.name}' is used in a rule condition, which fuzzylite then "
                           "takes as 0: fuzzyrules cannot express that", used[0].span,
                           f"enable '{v.name}' or remove the rules that test it", "fll-disabled")
            elif v.role == "input":
                reader.warn(f"input '{v.name}' is disabled and no rule tests it: it is left out",
                            reader.line_span(line), code="fll-disabled")
        gone = {v.name for v in self.all if not v.enabled}
        if not gone:
            return
        self.all = [v for v in self.all if v.enabled]
        for b in blocks:
            kept = []
            for r in b.rules:
                consequents = tuple(a for a in r.consequents if a.variable.name not in gone)
                if consequents:
                    kept.append(r.model_copy(update={"consequents": consequents}))
            b.rules = kept

    def output_settings(self, outputs: list[_VariableInfo]) -> tuple[dict, dict[str, dict]]:
        """The controller's defuzzify / resolution / aggregation (the most common) and each output's own."""
        settings: dict[str, object] = {}
        defuzzifier = _majority([v.defuzzifier for v in outputs if v.defuzzifier is not None])
        if defuzzifier is not None:
            settings["defuzzifier"] = defuzzifier
            resolution = _majority([v.resolution for v in outputs if v.defuzzifier == defuzzifier and v.resolution])
            if resolution is not None:
                settings["resolution"] = resolution
        aggregations = [v.aggregation for v in outputs]
        if None not in aggregations and _majority(aggregations) is not None:
            settings["aggregation"] = _majority(aggregations)
        default = Settings()
        per_output = {}
        for v in outputs:
            own: dict[str, object] = {}
            if v.defuzzifier is not None and v.defuzzifier != settings.get("defuzzifier", default.defuzzifier):
                own["defuzzifier"] = v.defuzzifier
                if v.resolution is not None:
                    own["resolution"] = v.resolution
            elif v.resolution is not None and v.resolution != settings.get("resolution", default.resolution):
                own["defuzzifier"], own["resolution"] = v.defuzzifier, v.resolution
            if v.aggregation is not None and v.aggregation != settings.get("aggregation"):
                own["aggregation"] = v.aggregation
            per_output[v.name] = own
        return settings, per_output

    @staticmethod
    def block_settings(blocks: list[_Block]) -> dict:
        """The controller's and / or / implication / activation: what most rule blocks that state one share."""
        out: dict[str, object] = {}
        for key in ("t_norm", "s_norm", "implication", "activation"):
            values = {_key(getattr(b, key)): getattr(b, key) for b in blocks if getattr(b, key) is not None}
            common = _majority([_key(getattr(b, key)) for b in blocks if getattr(b, key) is not None])
            if common is not None:
                out[key] = values[common]
        return out


def reader_checks(reader: _Reader, blocks: list[_Block], outputs: list[_VariableInfo]) -> None:
    """What fuzzylite would refuse at evaluation: an `and` / `or` under `none`, an implication missing
    where a rule sets a sampled output."""
    integral = {v.name for v in outputs if v.defuzzifier in INTEGRAL_DEFUZZIFIERS}
    for b in blocks:
        for rule, tokens in zip(b.rules, b.tokens, strict=True):
            for word, key, what in (("and", "t_norm", "conjunction"), ("or", "s_norm", "disjunction")):
                token = next((t for t in tokens if t.text == word), None)
                if token is not None and getattr(b, key) is None:
                    reader.err(f"rule uses '{word}', but its rule block has no {what}",
                               reader.at(token.line, token.column, len(word)),
                               f"set '{what}:' in the rule block (e.g. {what}: "
                               f"{'Minimum' if word == 'and' else 'Maximum'})", "fll-operator")
            sampled = [a.variable.name for a in rule.consequents if a.variable.name in integral]
            if sampled and b.implication is None:
                line = b.keys.get("implication")
                reader.err(f"rule sets '{sampled[0]}' (a sampled defuzzifier), but its rule block has no implication",
                           reader.value_span(line) if line is not None else reader.line_span(b.head),
                           "set 'implication: Minimum' in the rule block", "fll-operator")
                break


@dataclass
class _Token:
    text: str
    line: int
    column: int


class _RuleError(Exception):
    def __init__(self, message: str, token: _Token | None, hint: str | None = None) -> None:
        super().__init__(message)
        self.message, self.token, self.hint = message, token, hint


class _RuleParser:
    """`if ANTECEDENT then CONSEQUENT [with WEIGHT]` with fuzzylite's precedence (`and` over `or`)."""

    def __init__(self, tokens: list[_Token], engine: _Engine, path: str, span: Span) -> None:
        self.tokens, self.engine, self.path, self.span = tokens, engine, path, span
        self.pos = 0
        self.stop = len(tokens)
        self.notes: list[tuple[str, _Token]] = []  # (message, where): for the reader to report

    def peek(self) -> _Token | None:
        return self.tokens[self.pos] if self.pos < self.stop else None

    def take(self, what: str) -> _Token:
        token = self.peek()
        if token is None:
            last = self.tokens[self.stop - 1] if self.stop else None
            raise _RuleError(f"expected {what} after '{last.text if last else 'if'}'", last)
        self.pos += 1
        return token

    def ref(self, token: _Token) -> Ref:
        return Ref(name=token.text, span=Span.point(self.path, token.line, token.column, len(token.text)))

    def rule(self) -> tuple[Rule, list[_Token]]:
        words = [t.text for t in self.tokens]
        if not words or words[0] != "if":
            raise _RuleError("a rule starts with 'if'", self.tokens[0] if self.tokens else None)
        if "then" not in words:
            raise _RuleError("rule has no 'then'", self.tokens[-1])
        then = words.index("then")
        with_at = words.index("with", then) if "with" in words[then:] else len(words)
        antecedent_tokens = self.tokens[1:then]
        self.pos, self.stop = 1, then
        if not antecedent_tokens:
            raise _RuleError("rule has no condition", self.tokens[then])
        antecedent = self.disjunction()
        if self.pos < self.stop:
            raise _RuleError(f"unexpected '{self.tokens[self.pos].text}'", self.tokens[self.pos],
                             "expected 'and', 'or' or 'then'")
        self.pos, self.stop = then + 1, with_at
        consequents = self.consequents()
        weight = 1.0
        if with_at < len(words):
            rest = self.tokens[with_at + 1:]
            if len(rest) != 1:
                raise _RuleError("'with' takes one weight", rest[1] if rest else self.tokens[with_at])
            try:
                weight = float(rest[0].text)
            except ValueError:
                raise _RuleError(f"rule weight must be a number, got '{rest[0].text}'", rest[0]) from None
            if not 0 <= weight <= 1:
                raise _RuleError(f"rule weight must lie in [0, 1], got {rest[0].text}", rest[0])
        rule = Rule(antecedent=antecedent, consequents=tuple(consequents), weight=weight, span=self.span)
        return rule, antecedent_tokens

    def disjunction(self):
        operands = [self.conjunction()]
        while (t := self.peek()) is not None and t.text == "or":
            self.pos += 1
            operands.append(self.conjunction())
        return operands[0] if len(operands) == 1 else OrExpr(operands=tuple(_flat(operands, OrExpr)))

    def conjunction(self):
        operands = [self.atom()]
        while (t := self.peek()) is not None and t.text == "and":
            self.pos += 1
            operands.append(self.atom())
        return operands[0] if len(operands) == 1 else AndExpr(operands=tuple(_flat(operands, AndExpr)))

    def atom(self):
        token = self.take("a variable or '('")
        if token.text == "(":
            inner = self.disjunction()
            close = self.take("')'")
            if close.text != ")":
                raise _RuleError(f"expected ')', but found '{close.text}'", close)
            return inner
        var = self.engine.find(token.text)
        if var is None:
            names = [v.fl_name for v in self.engine.all]
            raise _RuleError(f"unknown variable '{token.text}' (known: {', '.join(names)})", token,
                             did_you_mean(token.text, names))
        is_ = self.take("'is'")
        if is_.text != "is":
            raise _RuleError(f"expected 'is', but found '{is_.text}'", is_)
        hedges = []
        while (t := self.peek()) is not None and t.text in HEDGES:
            self.pos += 1
            hedges.append(t.text)
            if t.text == "any":  # as in fuzzylite, `any` ends the proposition
                return Proposition(variable=self.var_ref(var, token), term=None, hedges=tuple(hedges),
                                   span=self.ref(token).span)
        term = self.take("a term")
        return Proposition(variable=self.var_ref(var, token), term=self.term(var, term), hedges=tuple(hedges),
                           span=self.ref(token).span)

    def var_ref(self, var: _VariableInfo, token: _Token) -> Ref:
        return Ref(name=var.name, span=self.ref(token).span)

    def term(self, var: _VariableInfo, token: _Token) -> Ref:
        name = var.term_names.get(token.text)
        if name is None:
            known = list(var.term_names)
            raise _RuleError(f"unknown term '{token.text}' of variable '{var.fl_name}' (known: "
                             f"{', '.join(known) or 'none'})", token, did_you_mean(token.text, known))
        return Ref(name=name, span=self.ref(token).span)

    def consequents(self) -> list[Assignment]:
        out = []
        while True:
            token = self.take("an output variable")
            var = self.engine.find(token.text)
            if var is None or var.role != "output":
                names = [v.fl_name for v in self.engine.outputs]
                raise _RuleError(f"'{token.text}' is not an output variable (known: {', '.join(names)})", token,
                                 did_you_mean(token.text, names))
            is_ = self.take("'is'")
            if is_.text != "is":
                raise _RuleError(f"expected 'is', but found '{is_.text}'", is_)
            term = self.take("a term")
            hedges = []
            while term.text in HEDGES:
                if term.text == "any":
                    raise _RuleError("'any' cannot modify a consequent", term)
                hedges.append(term.text)
                term = self.take("a term")
            # fuzzylite applies a consequent's hedges to the rule's degree and keeps the result for the
            # conclusions after it (Consequent.modify): spelled out, each carries the hedges before it too.
            carried = tuple(hedges) + (out[-1].hedges if out else ())
            if out and out[-1].hedges:
                self.notes.append((f"fuzzylite applies the hedges of a conclusion to the later conclusions of the "
                                   f"rule too: '{var.fl_name} is {' '.join(carried)} {term.text}' says so", token))
            out.append(Assignment(variable=self.var_ref(var, token), term=self.term(var, term), hedges=carried,
                                  span=self.ref(token).span))
            nxt = self.peek()
            if nxt is None:
                return out
            if nxt.text != "and":
                raise _RuleError(f"expected 'and' or 'with', but found '{nxt.text}'", nxt)
            self.pos += 1


def _flat(operands: list, kind: type) -> list:
    """`(a and b) and c` as `a and b and c`: fuzzylite folds left, T(T(a, b), c), so only a leading group of
    the same operator merges; `a and (b and c)`, T(a, T(b, c)), keeps its group (the norms are associative
    only in exact arithmetic, and not at all with degrees above 1)."""
    first = operands[0]
    return [*(first.operands if isinstance(first, kind) else [first]), *operands[1:]]


def read_fll(text: str, path: str = "<fll>") -> tuple[Document | None, list[Diagnostic]]:
    """An `.fll` text -> our model (None on errors) and every problem, located in the `.fll`.

    The model's rule blocks that form inference matrices are tables already (`tabulate_document`), so
    emitting it and reading the text back gives the same model. The engines' descriptions go along as
    comments for `emit_document`.
    """
    from fuzzyrules.checks import check

    reader = _Reader(text.removeprefix("\ufeff"), path)
    document = reader.document()
    if document is None or any(d.severity == "error" for d in reader.out):
        return None, reader.out
    document = tabulate_document(document)
    problems = [d for d in check(document) if d.severity == "error"]
    if problems:
        return None, [*reader.out, *problems]
    return attach_comments(document, reader.comments), reader.out


# ---------------------------------------------------------------- writing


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
        problems.append(_note(f"systems are not exported to FLL: {', '.join(s.name for s in source.systems)}",
                              None))
    lines = [f"Engine: {c.name}"]
    inputs = c.input_names
    for v in c.inputs:
        lines += [f"InputVariable: {v.name}", "  enabled: true", f"  range: {number(v.lo)} {number(v.hi)}",
                  f"  lock-range: {str(v.outside == 'clamp').lower()}"]  # fuzzylite clamps with lock-range
        lines += [f"  term: {_term_fll(t, inputs, problems)}" for t in v.terms]
    defaults = {d.variable.name: d.value for d in c.no_fire.values} if c.no_fire.kind == "default" else {}
    if c.no_fire.kind == "error":
        problems.append(_note("FLL has no 'when no rule fires: error': the outputs default to nan", c.no_fire.span))
    for v in c.outputs:
        s = c.settings.for_output(v)
        aggregation = s.aggregation_or_default
        lines += [f"OutputVariable: {v.name}", "  enabled: true", f"  range: {number(v.lo)} {number(v.hi)}",
                  f"  lock-range: {str(v.lock_range).lower()}",
                  f"  aggregation: {_FL_OUT['s'][aggregation] if aggregation else 'none'}",
                  f"  defuzzifier: {_defuzzifier_fll(s, v, problems)}",
                  f"  default: {number(defaults.get(v.name, math.nan))}",
                  f"  lock-previous: {str(v.lock_previous).lower()}"]
        lines += [f"  term: {_term_fll(t, inputs, problems)}" for t in v.terms]
    for rule_source in c.body:
        lines += _block_fll(c, rule_source, problems)
    _dropped(c, problems)
    refuse(problems, diagnostics, sources)
    return "\n".join(lines) + "\n"


def _note(message: str, span: Span | None) -> Diagnostic:
    return Diagnostic("note", message, span, None, "export")


def _dropped(c: Controller, problems: list[Diagnostic]) -> None:
    """Notes for the parts of `c` that FLL cannot hold."""
    fou = [f"{v.name}.{t.name}" for v in (*c.inputs, *c.outputs) for t in v.terms if t.fou is not None]
    if fou:
        problems.append(_note(f"IT2 footprints are dropped (FLL is type-1): {', '.join(fou)}", c.span))
    if c.settings.reducer != Settings().reducer:
        problems.append(_note(f"the type reducer ({c.settings.reducer}) is dropped", c.settings.span))
    units = [v.name for v in (*c.inputs, *c.outputs) if v.unit]
    if units:
        problems.append(_note(f"units are dropped (FLL has none): {', '.join(units)}", c.span))


def _term_fll(t: mt.Term, inputs: tuple[str, ...], problems: list[Diagnostic]) -> str:
    s = t.shape
    if s.kind == "constant":
        return f"{t.name} Constant {number(s.value)}"
    if s.kind == "linear":
        factors = {c.variable.name: c.value for c in s.coefficients}
        stray = [n for n in factors if n not in inputs]
        if stray:
            problems.append(error(f"linear term '{t.name}' has factors of non-inputs ({', '.join(stray)}): FLL's "
                                  "Linear takes one factor per input", t.span, code="export"))
        values = [factors.get(n, 0.0) for n in inputs] + [s.constant]
        return f"{t.name} Linear {' '.join(number(v) for v in values)}"
    if s.kind == "formula":
        return f"{t.name} Function {s.text}"
    if s.kind == "discrete":
        values = [number(v) for p in s.points for v in p]
    else:
        values = [number(getattr(s, n)) for n in mt.positional_params(type(s))]
    if s.height != 1.0:
        values.append(number(s.height))
    return f"{t.name} {_FL_OUT['terms'].get(s.kind, 'Discrete')} {' '.join(values)}"


def _defuzzifier_fll(s: Settings, v: Variable, problems: list[Diagnostic]) -> str:
    if s.defuzzifier in INTEGRAL_DEFUZZIFIERS:
        if s.sampling != "midpoint":
            problems.append(_note(f"output '{v.name}' samples '{s.sampling}'; fuzzylite samples midpoints, so "
                                  "its results differ slightly", v.span))
        return f"{_FL_OUT['integral'][s.defuzzifier]} {s.resolution}"
    if s.defuzzifier in ("cos", "weighted_sum"):
        shapes = [t.name for t in v.terms if t.shape.kind not in ("constant", "linear", "formula")]
        if shapes:
            problems.append(_note(f"output '{v.name}': fuzzylite's TakagiSugeno weighs the membership of "
                                  f"{', '.join(shapes)} at the firing degree, not their centroids", v.span))
    return _FL_OUT["weighted"][s.defuzzifier]


def _activation_fll(a: Activation) -> str:
    name = _FL_OUT["activation"][a.kind]
    if a.kind in ("first", "last"):
        return f"{name} {a.rules} {number(a.threshold)}"
    if a.kind in ("highest", "lowest"):
        return f"{name} {a.rules}"
    if a.kind == "threshold":
        return f"{name} {_FL_OUT['comparator'][a.comparison]} {number(a.threshold)}"
    return name


def _block_fll(c: Controller, source: RulesBlock | RuleTable, problems: list[Diagnostic]) -> list[str]:
    s = c.settings
    block = source if isinstance(source, RulesBlock) else None
    t_norm = (block and block.t_norm) or s.t_norm
    s_norm = (block and block.s_norm) or s.s_norm
    implication = (block and block.implication) or s.implication
    activation = (block and block.activation) or s.activation
    lines = ["RuleBlock: ", "  enabled: true", f"  conjunction: {_FL_OUT['t'][t_norm]}",
             f"  disjunction: {_FL_OUT['s'][s_norm]}", f"  implication: {_FL_OUT['t'][implication]}",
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
    return f"({text})" if parent is AndExpr and isinstance(e, OrExpr) or parent is type(e) else text
