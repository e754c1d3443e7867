"""What a controller uses beyond the fast evaluation paths: the T1 general path evaluates it, IT2 refuses it.

The fast paths do centre of sets (rules sharing a consequent summed) and Mamdani centroid, one set of
operators, general activation, terms with kernels as inputs and constants / shapes as consequents.
"""

from __future__ import annotations

from fuzzyrules.model.controller import Controller
from fuzzyrules.model.rules import RulesBlock
from fuzzyrules.shapes import KERNELS


def general_features(c: Controller) -> list[tuple[str, object]]:
    """What in `c` needs this path, as (what, span) pairs; empty when the fast paths evaluate it exactly.

    The fast paths do centre of sets (rules sharing a consequent summed) and Mamdani centroid, one set of
    operators, general activation, terms with kernels as inputs and constants / shapes as consequents.
    """
    s = c.settings
    out: list[tuple[str, object]] = []
    if s.activation.kind != "general":
        out.append((f"activation {s.activation.kind}", s.activation.span or s.line("activation", c.span)))
    for block in c.body:
        if isinstance(block, RulesBlock):
            own = {"and": (block.t_norm, s.t_norm), "or": (block.s_norm, s.s_norm),
                   "implication": (block.implication, s.implication)}
            out += [(f"a rules block's own '{k}'", block.span) for k, (mine, theirs) in own.items()
                    if mine is not None and mine != theirs]
            if block.activation is not None and block.activation.kind != "general":
                out.append((f"activation {block.activation.kind}", block.activation.span or block.span))
    for v in c.outputs:
        o = s.for_output(v)
        if o.defuzzifier not in ("cos", "centroid"):
            out.append((f"defuzzify {o.defuzzifier}", v.span if o is not s else s.line("defuzzifier", c.span)))
        if (o.defuzzifier, o.resolution, o.sampling, o.aggregation) != (s.defuzzifier, s.resolution, s.sampling,
                                                                         s.aggregation):
            out.append((f"output '{v.name}' with its own defuzzify / aggregation", v.span))
        elif o.defuzzifier == "cos" and o.aggregation is not None:
            out.append(("an aggregation grouping the firings of centre of sets", s.line("aggregation", c.span)))
        if v.lock_previous:
            out.append(("lock previous", v.span))
        if v.lock_range:
            out.append(("lock range", v.span))
        out += [(f"{t.shape.kind} consequent '{t.name}'", t.span) for t in v.terms
                if t.shape.kind in ("linear", "formula")]
    for v in c.inputs:
        out += [(f"{t.shape.kind} term '{t.name}' of an input", t.span) for t in v.terms
                if t.shape.kind not in KERNELS]
    outputs = set(c.output_names)
    for rule in c.rules():
        out += [(f"a condition on output '{p.variable.name}'", p.span) for p in rule.propositions()
                if p.variable.name in outputs]
        out += [(f"hedges on the consequent '{a.variable.name} is {' '.join(a.hedges)} {a.term.name}'", a.span)
                for a in rule.consequents if a.hedges]
    return out
