"""Completion in a `.rules` buffer: term names in rules and table cells, variables, shapes, operators,
keywords. The text before the cursor gives the context; the names come from the last document that
parsed (while a line is being typed the buffer usually does not).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from importlib.resources import files

from fuzzyrules.model.controller import DEFUZZIFIERS, REDUCERS, S_NORMS, T_NORMS, Controller
from fuzzyrules.model.document import Document
from fuzzyrules.model.render import render_shape
from fuzzyrules.model.rules import ACTIVATIONS, HEDGES
from fuzzyrules.model.system import System
from fuzzyrules.model.terms import MEMBERSHIP_SHAPES, VALUE_TERMS, positional_params


@dataclass(frozen=True)
class Completion:
    """One proposal: `kind` is term, variable, shape, operator, keyword, controller or signal; `snippet`
    is an LSP snippet to insert instead of the label (`triangle(${1:a}, ...)`)."""

    label: str
    kind: str
    detail: str = ""
    snippet: str | None = None


@lru_cache(maxsize=1)
def grammar_keywords() -> frozenset[str]:
    """Every keyword of the language, read from `grammar.lark`: its quoted words and the alternatives of
    its keyword terminals (SETTING_KEY, HEDGE)."""
    text = files("fuzzyrules.dsl").joinpath("grammar.lark").read_text(encoding="utf-8")
    text = re.sub(r"//[^\n]*", "", text)
    words = set(re.findall(r'"([a-z]+)"', text))
    for alternatives in re.findall(r"/\\b\(([a-z|]+)\)\\b/", text):
        words.update(alternatives.split("|"))
    return frozenset(words)


_TOP = ("controller", "system", "use")
_CONTROLLER = ("input", "output", "rules", "table", "when no rule fires:", "and", "or", "implication",
               "aggregation", "defuzzify", "reduce", "activation")
_VARIABLE = ("lock", "outside", "fou", "defuzzify", "aggregation")
_SYSTEM = ("input", "layer", "output")
_SETTINGS = {"and": T_NORMS, "or": S_NORMS, "implication": T_NORMS, "aggregation": S_NORMS,
             "defuzzify": DEFUZZIFIERS, "reduce": REDUCERS, "activation": ACTIVATIONS}
_HEDGE = "|".join(HEDGES)
_COMMENT = re.compile(r"#[^\n]*|\"[^\"\n]*\"")
_HEADER = re.compile(r"^\s*(controller|system)\s+(\w+)", re.M)
_TABLE = re.compile(r"\btable\s+(\w+)\s+x\s+(\w+)\b[^{]*?->\s*(\w+(?:\s*/\s*\w+)*)\s*\{")


def _shape_snippet(name: str) -> str:
    params = positional_params(MEMBERSHIP_SHAPES[name]) if name in MEMBERSHIP_SHAPES else ()
    if name == "discrete":
        return "discrete((${1:x1}, ${2:mu1}), (${3:x2}, ${4:mu2}))"
    if name == "linear":
        return "linear(${1:constant}, ${2:input}: ${3:factor})"
    if name == "formula":
        return 'formula("${1:expression}")'
    return f"{name}({', '.join(f'${{{i}:{p}}}' for i, p in enumerate(params, 1))})"


def _shapes() -> list[Completion]:
    out = []
    for name in (*MEMBERSHIP_SHAPES, *VALUE_TERMS):
        params = positional_params(MEMBERSHIP_SHAPES[name]) if name in MEMBERSHIP_SHAPES else ()
        detail = f"{name}({', '.join(params)})" if params else ("consequent value" if name in VALUE_TERMS else "")
        out.append(Completion(name, "shape", detail, _shape_snippet(name)))
    return out


def _terms(variable) -> list[Completion]:
    return [Completion(t.name, "term", render_shape(t.shape)) for t in variable.terms] if variable else []


def _variables(c: Controller, roles: tuple[str, ...]) -> list[Completion]:
    return [Completion(v.name, "variable", f"{v.role} [{v.lo:g}, {v.hi:g}]")
            for v in (*c.inputs, *c.outputs) if v.role in roles]


def _enclosing(before: str, document: Document | None) -> tuple[int, Controller | System | None]:
    """The brace depth at the cursor and the controller or system whose block holds it."""
    clean = _COMMENT.sub("", before)
    depth = clean.count("{") - clean.count("}")
    headers = list(_HEADER.finditer(clean))
    if depth <= 0 or not headers or document is None:
        return depth, None
    return depth, document.find(headers[-1].group(2))


def _in_table(before: str, c: Controller) -> list[Completion] | None:
    """Inside a table's body: the column terms on its header line, the row terms first on a row line,
    then the output terms (the k-th output after k slashes in a cell)."""
    clean = _COMMENT.sub("", before)
    tables = list(_TABLE.finditer(clean))
    if not tables or "}" in clean[tables[-1].end():]:
        return None
    table = tables[-1]
    body = clean[table.end():]
    *previous, current = body.split("\n")
    current = re.sub(r"[ \t]*/[ \t]*", "/", current)  # a cell `a / b` is one word
    cells, fresh = current.split(), current == "" or current.endswith((" ", "\t"))
    if not any(line.strip() for line in previous):
        return _terms(c.variable(table.group(2)))
    if len(cells) == 0 or (len(cells) == 1 and not fresh):
        return _terms(c.variable(table.group(1)))
    outputs = [o.strip() for o in table.group(3).split("/")]
    cell = "" if fresh else cells[-1]
    k = cell.count("/")
    return _terms(c.variable(outputs[k])) if k < len(outputs) else []


def complete(text: str, line: int, character: int, document: Document | None) -> list[Completion]:
    """The proposals at the 0-based (line, character) of `text`; `document` is the last parse of it."""
    lines = text.split("\n")
    if line >= len(lines):
        return []
    prefix = lines[line][:character]
    before = "\n".join(lines[:line] + [prefix])
    if "#" in re.sub(r'"[^"\n]*"', "", prefix):
        return []  # in a comment
    depth, owner = _enclosing(before, document)
    if depth <= 0:
        return [Completion(k, "keyword") for k in _TOP]
    if isinstance(owner, System):
        return _in_system(prefix, owner, document)
    c = owner if isinstance(owner, Controller) else None
    if c is not None:
        table = _in_table(before, c)
        if table is not None:
            return table
    setting = re.match(r"^\s*(and|or|implication|aggregation|defuzzify|reduce|activation)\s+\w*$", prefix)
    if setting:
        return [Completion(v, "operator", setting.group(1)) for v in _SETTINGS[setting.group(1)]]
    if re.search(r"^\s*\w+\s*=\s*\w*$", prefix):
        return _shapes()
    if c is None:
        return [Completion(k, "keyword") for k in (*_CONTROLLER, *_VARIABLE, "if")]
    proposition = re.search(rf"\b(\w+)\s+is\s+(?:(?:{_HEDGE})\s+)*\w*$", prefix)
    if proposition:
        hedges = [Completion(h, "keyword", "hedge") for h in HEDGES]
        return _terms(c.variable(proposition.group(1))) + hedges
    if re.search(r"\bthen\s+\w*$", prefix) or (re.search(r"\bthen\b", prefix) and re.search(r",\s*\w*$", prefix)):
        return _variables(c, ("output",))
    if re.search(r"(\b(if|and|or|not|where)|\()\s+\w*$|\(\w*$", prefix):
        return _variables(c, ("input", "output"))
    if re.search(r"\bwith\s+\S*$", prefix):
        return []
    if depth >= 3 or re.search(r"\b(input|output)\b[^{]*\{[^}]*$", before.rsplit("rules", 1)[-1]):
        return [Completion(k, "keyword") for k in _VARIABLE]
    if re.search(r"\brules\s*\{[^}]*$", before):
        return [Completion("if", "keyword")]
    return [Completion(k, "keyword") for k in _CONTROLLER]


def _in_system(prefix: str, s: System, document: Document) -> list[Completion]:
    """In a system: controllers after `instance =`, signals after `<-`, an instance's outputs after `.`."""
    dotted = re.search(r"<-\s*(\w+)\.\w*$", prefix)
    instances = {i.name.name: i for i in s.instances()}
    if dotted:
        instance = instances.get(dotted.group(1))
        c = document.find(instance.controller.name) if instance else None
        return _variables(c, ("output",)) if isinstance(c, Controller) else []
    if re.search(r"<-\s*\w*$", prefix):
        signals = [Completion(v.name, "signal", "system input") for v in s.inputs]
        for name, instance in instances.items():
            c = document.find(instance.controller.name)
            if isinstance(c, Controller):
                signals += [Completion(f"{name}.{o}", "signal", f"output of {c.name}") for o in c.output_names]
        return signals
    if re.search(r"=\s*\w*$", prefix):
        return [Completion(n, "controller") for n in document.visible_names()
                if isinstance(document.find(n), Controller)]
    called = re.search(r"=\s*(\w+)\s*\(([^)]*,)?\s*\w*$", prefix)
    if called:
        c = document.find(called.group(1))
        return _variables(c, ("input",)) if isinstance(c, Controller) else []
    return [Completion(k, "keyword") for k in _SYSTEM]
