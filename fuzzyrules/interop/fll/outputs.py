"""Reading an FLL output's defuzzifier and aggregation, checked against fuzzylite's semantics."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from fuzzyrules.errors import Span
from fuzzyrules.interop.fll.names import FL_MONOTONIC, INTEGRAL, S_NORMS, VALUE_TERMS, WEIGHTED, WEIGHTED_TYPES
from fuzzyrules.interop.reading import unknown_name
from fuzzyrules.model import terms as mt
from fuzzyrules.model.controller import INTEGRAL_DEFUZZIFIERS

if TYPE_CHECKING:
    from fuzzyrules.interop.fll.engine import VariableInfo


class OutputReading:
    """The `Reader`'s methods for an output's `defuzzifier:` and `aggregation:` lines (on `lines.Source`)."""

    def output_settings(self, info: VariableInfo, terms: list[mt.Term]) -> None:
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
            self.out.append(unknown_name("defuzzifier", name, known, self.at(line.number, name_column, len(name)),
                                    "fll-name"))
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
