"""Reading `[InputN]` / `[OutputN]` sections: a variable's name, range and membership functions.

A Sugeno output's terms are `constant` or `linear` (one factor per input, then the constant); every
other MF is a membership function with MATLAB's parameter order (`names.SHAPES`).
"""

from __future__ import annotations

import math

from fuzzyrules.errors import Span, error, warning
from fuzzyrules.interop.common import Namer, make, number
from fuzzyrules.interop.fis.names import MF_NAMES, SHAPES
from fuzzyrules.interop.fis.sections import Section
from fuzzyrules.model import terms as mt
from fuzzyrules.model.base import Ref
from fuzzyrules.model.variables import Variable
from fuzzyrules.suggest import did_you_mean


class VariableReading:
    """The `Reader`'s methods for variable sections (on `sections.Source`)."""

    def variables(self, sections: list[Section], role: str, names: Namer, sugeno: bool) -> list[Variable]:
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

    def terms(self, section: Section, variable: str, role: str, sugeno: bool, n_inputs: int) -> list[mt.Term]:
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
            self.out.append(error(f"{what}: unknown membership function '{kind}' (known: {', '.join(MF_NAMES)})",
                                  span, did_you_mean(kind, MF_NAMES), "import-unknown"))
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

