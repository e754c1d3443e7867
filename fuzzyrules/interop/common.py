"""What the readers and writers of foreign formats share: names, name tables, numbers and nodes.

Foreign names may hold spaces or dashes, or be words the `.rules` grammar reserves: a reader renames them
to identifiers (with a warning at the original), so that the emitted `.rules` text reads back as the same
model and a writer gives the new names back.
"""

from __future__ import annotations

import math
import re

from pydantic import ValidationError

from fuzzyrules.errors import Diagnostic, Span, error, warning

IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
RESERVED = frozenset({
    "and", "or", "not", "very", "somewhat", "extremely", "seldom", "any", "if", "then", "with", "lock",
    "outside",
    "implication", "aggregation", "defuzzify", "reduce", "activation", "when", "controller", "system",
    "input", "output", "layer", "use", "fou", "is", "in", "error", "lag", "rules", "table", "where",
})
"""Words that cannot name a variable or term in `.rules` (keywords of the rule and setting lines; the
list is checked against the grammar by tests/interop/test_fcl.py)."""


def identifier(name: str) -> str:
    """`name` made a `.rules` identifier: other characters become `_`, a leading digit or a reserved
    word gets an underscore."""
    out = re.sub(r"[^A-Za-z0-9_]", "_", name.strip()) or "_"
    if out[0].isdigit():
        out = "_" + out
    return out + "_" if out in RESERVED else out


class Namer:
    """Hands out unique identifiers within one scope (the variables of a controller, the terms of one
    variable), warning where a foreign name had to change."""

    def __init__(self, what: str, out: list[Diagnostic]) -> None:
        self.what, self.out, self.used = what, out, set()

    def __call__(self, name: str, span: Span | None, why_duplicate: str = "") -> str:
        base = identifier(name)
        new, k = base, 2
        while new in self.used:
            new, k = f"{base}_{k}", k + 1
        self.used.add(new)
        if new != name:
            reason = ("it is a .rules keyword" if name in RESERVED else "it is not a .rules identifier"
                      if base != name else f"the name is used twice{why_duplicate}")
            self.out.append(warning(f"{self.what} '{name}' is renamed '{new}': {reason}", span,
                                    "the exported file uses the new name", code="import-rename"))
        return new


def identifiers(controller, out: list[Diagnostic]):
    """`controller` with every variable and term name made a `.rules` identifier (`Namer`, a warning per
    change), and every reference to them (rules, defaults, linear factors, formulas) following."""
    from fuzzyrules.model.rules import Assignment, NotExpr, Proposition, RulesBlock

    names = Namer("variable", out)
    var_map = {v.name: names(v.name, v.span) for v in (*controller.inputs, *controller.outputs)}
    term_maps = {}
    for v in (*controller.inputs, *controller.outputs):
        terms = Namer(f"term of '{var_map[v.name]}'", out)
        term_maps[v.name] = {t.name: terms(t.name, t.span) for t in v.terms}
    if all(k == n for k, n in var_map.items()) and all(k == n for m in term_maps.values() for k, n in m.items()):
        return controller

    def ref(r, mapping):
        return r.model_copy(update={"name": mapping.get(r.name, r.name)})

    def formula(text: str) -> str:
        return re.sub(r"[A-Za-z_][A-Za-z0-9_]*", lambda m: var_map.get(m.group(), m.group()), text)

    def shape(sh):
        if sh.kind == "linear":
            return sh.model_copy(update={"coefficients": tuple(
                k.model_copy(update={"variable": ref(k.variable, var_map)}) for k in sh.coefficients)})
        return sh.model_copy(update={"text": formula(sh.text)}) if sh.kind == "formula" else sh

    def variable(v):
        terms = tuple(t.model_copy(update={"name": term_maps[v.name][t.name], "shape": shape(t.shape)})
                      for t in v.terms)
        return v.model_copy(update={"name": var_map[v.name], "terms": terms})

    def expr(e):
        if isinstance(e, Proposition):
            term = ref(e.term, term_maps.get(e.variable.name, {})) if e.term is not None else None
            return e.model_copy(update={"variable": ref(e.variable, var_map), "term": term})
        if isinstance(e, NotExpr):
            return e.model_copy(update={"operand": expr(e.operand)})
        return e.model_copy(update={"operands": tuple(expr(o) for o in e.operands)})

    def assignment(a: Assignment):
        return a.model_copy(update={"variable": ref(a.variable, var_map),
                                    "term": ref(a.term, term_maps.get(a.variable.name, {}))})

    def rule(r):
        return r.model_copy(update={"antecedent": expr(r.antecedent),
                                    "consequents": tuple(map(assignment, r.consequents))})

    body = tuple(b.model_copy(update={"rules": tuple(map(rule, b.rules))}) if isinstance(b, RulesBlock) else b
                 for b in controller.body)
    no_fire = controller.no_fire
    if no_fire.kind == "default":
        no_fire = no_fire.model_copy(update={"values": tuple(
            d.model_copy(update={"variable": ref(d.variable, var_map)}) for d in no_fire.values)})
    return controller.model_copy(update={"inputs": tuple(map(variable, controller.inputs)),
                                         "outputs": tuple(map(variable, controller.outputs)),
                                         "body": body, "no_fire": no_fire})


def make(cls, span: Span | None, out: list[Diagnostic], what: str, **fields):
    """A model node, or an unchecked one with its validation errors reported at `span`."""
    try:
        return cls(span=span, **fields)
    except ValidationError as e:
        for problem in e.errors():
            message = str(problem.get("msg", problem)).removeprefix("Value error, ")
            out.append(error(f"{what}: {message}", span, code="import-parameter"))
        return cls.unchecked(span=span, **fields)


def number(v: float) -> str:
    """A number as the shortest text that reads back exactly (integers without a point)."""
    if math.isfinite(v) and v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return repr(float(v))


def reverse(table: dict) -> dict:
    """A foreign-name -> our-name table turned round: our name -> the first foreign name for it (the name
    a writer gives back where several foreign names read as one of ours)."""
    out: dict = {}
    for foreign, ours in table.items():
        out.setdefault(ours, foreign)
    return out
