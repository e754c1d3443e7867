"""An FCL function block's declarations, variables and rule blocks assembled into a `Controller`.

jFuzzyLogic's defaults carried into the model: COG, COA, MM, LM, RM sample 1000 left points; ACT defaults
to MIN, ACCU to SUM; DEFAULT NC, or none, keeps the previous value; a variable without RANGE gets
jFuzzyLogic's estimate from its terms (`estimate`).
"""

from __future__ import annotations

import math

from fuzzyrules.errors import Diagnostic, Span, error, warning
from fuzzyrules.interop.common import number
from fuzzyrules.interop.fcl.names import DEFUZZ_METHODS, JFUZZY_RESOLUTION
from fuzzyrules.model import terms as mt
from fuzzyrules.model.base import Ref
from fuzzyrules.model.controller import INTEGRAL_DEFUZZIFIERS, Controller, DefaultValue, NoFireDefault, Settings
from fuzzyrules.model.rules import RulesBlock
from fuzzyrules.model.variables import Variable


class ControllerAssembly:
    """The `Reader`'s last step: the model of what it read (on `tokens.Tokens`)."""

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
