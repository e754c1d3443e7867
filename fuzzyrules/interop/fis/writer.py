"""`write_fis`: the type-1 part of a controller as `.fis` text, as MATLAB's readfis reads it."""

from __future__ import annotations

from fuzzyrules.errors import Diagnostic, warning
from fuzzyrules.interop.common import number
from fuzzyrules.interop.fis.names import D_OUT, HEDGES_OUT, MATLAB_RESOLUTION, S_OUT, SHAPES, SHAPES_OUT, T_OUT
from fuzzyrules.interop.writing import Writer, clamp_note, linear_values, write_with
from fuzzyrules.model import terms as mt
from fuzzyrules.model.controller import Controller
from fuzzyrules.model.document import Document
from fuzzyrules.model.rules import AndExpr, NotExpr, OrExpr, Proposition, Rule
from fuzzyrules.model.variables import Variable


class FisWriter(Writer):
    """One controller as `.fis` text; what FIS cannot say is an error in `self.out` at its span."""

    FORMAT = "FIS"

    def text(self) -> str:
        c, s = self.c, self.c.settings
        sugeno = s.defuzzifier in ("cos", "weighted_sum")
        rules = c.rules()
        self.check_settings(sugeno)
        lines = ["[System]", f"Name='{c.name}'", f"Type='{'sugeno' if sugeno else 'mamdani'}'", "Version=2.0",
                 f"NumInputs={len(c.inputs)}", f"NumOutputs={len(c.outputs)}", f"NumRules={len(rules)}",
                 f"AndMethod='{self.t_norm(s.t_norm, 'and')}'", f"OrMethod='{self.s_norm(s.s_norm, 'or')}'",
                 f"ImpMethod='{'prod' if sugeno else self.t_norm(s.implication, 'implication')}'",
                 f"AggMethod='{'sum' if sugeno else self.s_norm(s.aggregation_or_default, 'aggregation')}'",
                 f"DefuzzMethod='{D_OUT.get(s.defuzzifier, s.defuzzifier)}'"]
        clamp_note(c, "MATLAB", self.out)
        for role, variables in (("Input", c.inputs), ("Output", c.outputs)):
            for k, v in enumerate(variables, start=1):
                lines += ["", f"[{role}{k}]", f"Name='{v.name}'", f"Range=[{number(v.lo)} {number(v.hi)}]",
                          f"NumMFs={len(v.terms)}"]
                lines += [f"MF{j}='{t.name}':{self.mf(t, v, sugeno)}" for j, t in enumerate(v.terms, start=1)]
        lines += ["", "[Rules]"] + [self.rule(r) for r in rules]
        return "\n".join(lines) + "\n"

    def t_norm(self, name: str, what: str) -> str:
        if name not in T_OUT:  # the nilpotent minimum has no MATLAB or Octave name
            self.refuse(f"{what} '{name}' has no MATLAB name", self.c.span)
            return "min"
        return T_OUT[name]

    def s_norm(self, name: str | None, what: str) -> str:
        if name not in S_OUT:
            self.refuse(f"{what} '{name}' has no MATLAB name", self.c.span)
            return "max"
        return S_OUT[name]

    def check_settings(self, sugeno: bool) -> None:
        c, s = self.c, self.c.settings
        if s.defuzzifier not in D_OUT:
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
        self.footprint_note(t)
        if sugeno and v.role == "output":
            if shape.kind == "constant":
                return f"'constant',[{number(shape.value)}]"
            if shape.kind == "linear":
                values, stray = linear_values(shape, self.c.input_names)
                if stray:
                    self.refuse(f"linear term '{t.name}' uses {', '.join(sorted(stray))}, which are not inputs",
                                shape.span or t.span)
                return f"'linear',[{' '.join(number(x) for x in values)}]"
            self.refuse(f"a Sugeno output term is constant or linear, but '{t.name}' is {shape.kind}",
                        shape.span or t.span)
            return "'constant',[0]"
        if shape.kind not in SHAPES_OUT:
            self.refuse(f"MATLAB has no membership function for {shape.kind} (term '{t.name}')", shape.span or t.span,
                        f"MATLAB has {', '.join(sorted(set(SHAPES_OUT)))}")
            return "'trimf',[0 0 0]"
        self.full_height(t, "MATLAB MFs")
        matlab, fields = SHAPES_OUT[shape.kind]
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
            if hedges not in HEDGES_OUT:
                self.refuse(f"hedge '{' '.join(hedges)}' has no FIS number", p.span,
                            "FIS (Octave) knows somewhat, very, extremely, very very")
                continue
            if ins[name] != "0":
                self.refuse(f"'{name}' appears twice in one rule; a FIS rule gives one term per input", p.span)
            index = var.term_names.index(p.term.name) + 1 + HEDGES_OUT[hedges]
            ins[name] = number(-index if negated else index)
        outs = dict.fromkeys(c.output_names, "0")
        for a in rule.consequents:
            var = c.variable(a.variable.name)
            if var is None or var.term(a.term.name) is None:
                self.refuse(f"'{a.variable.name} is {a.term.name}' names no output term", a.span)
                continue
            if a.hedges not in HEDGES_OUT:
                self.refuse(f"hedge '{' '.join(a.hedges)}' has no FIS number", a.span)
                continue
            outs[var.name] = number(var.term_names.index(a.term.name) + 1 + HEDGES_OUT[a.hedges])
        return f"{' '.join(ins.values())}, {' '.join(outs.values())} ({number(rule.weight)}) : {connective}"


def write_fis(source: Document | Controller, diagnostics: list[Diagnostic] | None = None, *,
              name: str | None = None) -> str:
    """The type-1 part of a controller as `.fis` text.

    Raises `ModelError` with every problem when something cannot be said in FIS (a term kind MATLAB
    lacks, per-block operators, ...); warnings and notes (approximations) go to `diagnostics`.
    """
    return write_with(FisWriter, source, name, diagnostics, "a .fis file")
