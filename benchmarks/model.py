"""A loaded controller as plain rule lists, for translating it into the peers' APIs.

Only what the benchmarked controllers use is translated: rules whose antecedent is one proposition or a
flat `and` / `or` of propositions without hedges, weight 1. Anything else raises `Untranslatable`, so a
benchmark never silently compares different systems.
"""

from __future__ import annotations

from dataclasses import dataclass

from fuzzyrules.model.rules import AndExpr, OrExpr, Proposition


class Untranslatable(ValueError):
    """The controller uses a feature the peer translation does not cover."""


@dataclass(frozen=True)
class FlatRule:
    """`if a is A <connective> b is B ... then y is Y, z is Z`."""

    antecedent: tuple[tuple[str, str], ...]  # (input, term)
    connective: str  # "and" | "or"
    consequents: tuple[tuple[str, str], ...]  # (output, term)


def flat_rules(controller) -> list[FlatRule]:
    """The controller's rules (tables expanded), each as a `FlatRule`."""
    out = []
    for rule in controller.rules():
        if rule.weight != 1.0:
            raise Untranslatable(f"rule weight {rule.weight} is not translated")
        e = rule.antecedent
        if isinstance(e, Proposition):
            connective, props = "and", (e,)
        elif isinstance(e, (AndExpr, OrExpr)) and all(isinstance(p, Proposition) for p in e.operands):
            connective, props = ("and" if isinstance(e, AndExpr) else "or"), e.operands
        else:
            raise Untranslatable("only flat and/or antecedents are translated")
        if any(p.hedges for p in props):
            raise Untranslatable("hedges are not translated")
        out.append(FlatRule(tuple((p.variable.name, p.term.name) for p in props), connective,
                            tuple((a.variable.name, a.term.name) for a in rule.consequents)))
    return out


def term(controller, variable: str, name: str):
    """The model term `name` of `variable`."""
    return controller.variable(variable).term(name)


def width_pair(shape, fou) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Lower and upper triangle/trapezoid parameters of `fou width x[f1, f2]`: slopes scaled about the core."""
    def scaled(f: float) -> tuple[float, ...]:
        if shape.kind == "triangle":
            return shape.b - f * (shape.b - shape.a), shape.b, shape.b + f * (shape.c - shape.b)
        return shape.b - f * (shape.b - shape.a), shape.b, shape.c, shape.c + f * (shape.d - shape.c)
    return scaled(fou.lo), scaled(fou.hi)
