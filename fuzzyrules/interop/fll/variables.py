"""Reading an FLL variable: its name, range, flags, default and terms (shapes, Linear, Function)."""

from __future__ import annotations

import math
import re
from typing import TYPE_CHECKING

from fuzzyrules.errors import Span
from fuzzyrules.interop.common import Namer, make, number
from fuzzyrules.interop.fll.engine import VariableInfo
from fuzzyrules.interop.fll.names import TERMS, fl_identifier
from fuzzyrules.interop.reading import unknown_name
from fuzzyrules.model import terms as mt
from fuzzyrules.model.base import Ref

if TYPE_CHECKING:
    from fuzzyrules.interop.fll.engine import Engine
    from fuzzyrules.interop.fll.lines import Line, Section


class VariableReading:
    """The `Reader`'s methods for `InputVariable:` / `OutputVariable:` sections (on `lines.Source`)."""

    def variable(self, section: Section, engine: Engine, names: Namer) -> None:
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
        info = VariableInfo(name=name, role=role, span=span, keys=keys, fl_name=fl_name)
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

    def range(self, line: Line | None, head: Line, name: str) -> tuple[float, float]:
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

    def default(self, line: Line | None) -> float:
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

    def terms(self, info: VariableInfo, engine: Engine) -> list[mt.Term]:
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

    def shape(self, kind: str, params: str, line: Line, kind_column: int, column: int, info, engine):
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
            self.out.append(unknown_name("term kind", kind, known, self.at(line.number, kind_column, len(kind)),
                                    "fll-term"))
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

    def linear(self, values: list[float], where: Span, info, engine: Engine):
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

    def formula(self, text: str, line: int, column: int, engine: Engine):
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
