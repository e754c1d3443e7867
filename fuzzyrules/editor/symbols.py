"""Where each name of a `.rules` file is used and what it names: the index behind hover and go to definition.

`index(document)` walks the model (every node keeps the span of its name) and lists each occurrence of a
name, definitions included, with the `Target` it resolves to. Names that do not resolve (the checks report
them) are simply left out.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from fuzzyrules.errors import Span
from fuzzyrules.model.controller import Controller
from fuzzyrules.model.document import Document
from fuzzyrules.model.render import _num, render_fou, render_shape
from fuzzyrules.model.rules import Proposition
from fuzzyrules.model.system import Signal, System
from fuzzyrules.model.variables import Variable


@dataclass(frozen=True)
class Target:
    """What a name refers to: its kind, its name, where it is defined (`span`, or `path` for a file), and
    the hover text (markdown)."""

    kind: str  # controller, system, input, output, term, instance, file
    name: str
    span: Span | None
    hover: str
    path: str | None = None


@dataclass(frozen=True)
class Occurrence:
    """One place (`span`) where the name of `target` is written."""

    span: Span
    target: Target


def _unit(v: Variable) -> str:
    return f" {v.unit}" if v.unit else ""


def term_hover(term, variable: Variable) -> str:
    """`term good of input service [0, 10]`, then the shape with its parameters, then the footprint."""
    lines = [f"**term** `{term.name}` of {variable.role} `{variable.name}` in "
             f"[{_num(variable.lo)}, {_num(variable.hi)}]{_unit(variable)}", "", f"`{render_shape(term.shape)}`"]
    params = {k: v for k, v in _params(term.shape).items() if k != "height" or v != 1.0}
    if params:
        lines += ["", ", ".join(f"{k} = {v}" for k, v in params.items())]
    if term.fou is not None:
        lines += ["", f"IT2 footprint: `{render_fou(term.fou)}`"]
    return "\n".join(lines)


def _params(shape) -> dict[str, str]:
    if shape.kind in ("constant", "formula", "linear", "discrete"):
        return {}
    return {k: _num(v) for k, v in shape.params().items()}


def variable_hover(v: Variable, owner: str) -> str:
    """`input service in [0, 10]` of its owner, then one line per term."""
    lines = [f"**{v.role}** `{v.name}` in [{_num(v.lo)}, {_num(v.hi)}]{_unit(v)} of `{owner}`"]
    if v.terms:
        lines += ["", *(f"- `{t.name}` = `{render_shape(t.shape)}`" for t in v.terms)]
    return "\n".join(lines)


def controller_hover(c: Controller) -> str:
    """A controller's inputs, outputs, operators and rule count."""
    s = c.settings
    return "\n".join([
        f"**controller** `{c.name}`", "",
        f"inputs: {', '.join(f'`{n}`' for n in c.input_names) or 'none'}",
        f"outputs: {', '.join(f'`{n}`' for n in c.output_names) or 'none'}",
        f"and {s.t_norm}, or {s.s_norm}, defuzzify {s.defuzzifier}; {len(c.rules())} rule(s)",
    ])


def system_hover(s: System) -> str:
    """A system's inputs, instances and outputs."""
    instances = ", ".join(f"`{i.name.name}` = `{i.controller.name}`" for i in s.instances())
    return "\n".join([
        f"**system** `{s.name}`", "",
        f"inputs: {', '.join(f'`{n}`' for n in s.input_names) or 'none'}",
        f"instances: {instances or 'none'}",
        f"outputs: {', '.join(f'`{n}`' for n in s.output_names) or 'none'}",
    ])


class _Indexer:
    def __init__(self, document: Document) -> None:
        self.document = document
        self.out: list[Occurrence] = []

    def add(self, span: Span | None, target: Target | None) -> None:
        if span is not None and target is not None and span.path == self.document.path:
            self.out.append(Occurrence(span, target))

    # ------------------------------------------------------------ targets
    @staticmethod
    def variable(v: Variable | None, owner: str) -> Target | None:
        return None if v is None else Target(v.role, v.name, v.span, variable_hover(v, owner))

    @staticmethod
    def term(v: Variable | None, name: str | None) -> Target | None:
        t = v.term(name) if v is not None and name is not None else None
        return None if t is None else Target("term", t.name, t.span, term_hover(t, v))

    def entity(self, name: str) -> Target | None:
        found = self.document.find(name)
        if isinstance(found, Controller):
            return Target("controller", found.name, found.span, controller_hover(found))
        if isinstance(found, System):
            return Target("system", found.name, found.span, system_hover(found))
        return None

    # ------------------------------------------------------------ walks
    def run(self) -> list[Occurrence]:
        doc = self.document
        for use in doc.uses:
            target = str(Path(doc.path).parent / use.path) if doc.path != "<text>" else use.path
            self.add(use.span, Target("file", use.path, None, f"**file** `{target}`", path=target))
        for c in doc.controllers:
            self.controller(c)
        for s in doc.systems:
            self.system(s)
        return self.out

    def controller(self, c: Controller) -> None:
        self.add(c.span, self.entity(c.name))
        for v in (*c.inputs, *c.outputs):
            self.add(v.span, self.variable(v, c.name))
            for t in v.terms:
                self.add(t.span, self.term(v, t.name))
                for coefficient in getattr(t.shape, "coefficients", ()):
                    self.add(coefficient.variable.span, self.variable(c.variable(coefficient.variable.name), c.name))
        if c.no_fire.kind == "default":
            for d in c.no_fire.values:
                self.add(d.variable.span, self.variable(c.variable(d.variable.name), c.name))
        for source in c.body:
            if source.kind == "rules":
                for rule in source.rules:
                    self.expr(c, rule.antecedent)
                    for a in rule.consequents:
                        self.pair(c, a.variable, a.term)
            else:
                self.table(c, source)

    def pair(self, c: Controller, variable_ref, term_ref) -> None:
        v = c.variable(variable_ref.name)
        self.add(variable_ref.span, self.variable(v, c.name))
        if term_ref is not None:
            self.add(term_ref.span, self.term(v, term_ref.name))

    def expr(self, c: Controller, e) -> None:
        if isinstance(e, Proposition):
            self.pair(c, e.variable, e.term)
        elif e.kind == "not":
            self.expr(c, e.operand)
        else:
            for o in e.operands:
                self.expr(c, o)

    def table(self, c: Controller, table) -> None:
        row_var, col_var = c.variable(table.row_variable.name), c.variable(table.column_variable.name)
        for ref, v in ((table.row_variable, row_var), (table.column_variable, col_var)):
            self.add(ref.span, self.variable(v, c.name))
        outputs = [c.variable(o.name) for o in table.outputs]
        for ref, v in zip(table.outputs, outputs):
            self.add(ref.span, self.variable(v, c.name))
        if table.condition is not None:
            self.expr(c, table.condition)
        for ref in table.columns:
            self.add(ref.span, self.term(col_var, ref.name))
        for row in table.rows:
            self.add(row.label.span, self.term(row_var, row.label.name))
            for cell in row.cells:
                for k, ref in enumerate(cell):
                    v = outputs[k] if k < len(outputs) else None
                    # the terms of a cell `a / b` share the cell's span: narrow it to the name
                    self.add(_narrow(self.document.source, ref.span, ref.name, k), self.term(v, ref.name))

    def system(self, s: System) -> None:
        self.add(s.span, self.entity(s.name))
        for v in s.inputs:
            self.add(v.span, self.variable(v, s.name))
        instances = {i.name.name: i for i in s.instances()}
        for i in s.instances():
            controller = self.document.find(i.controller.name)
            controller = controller if isinstance(controller, Controller) else None
            self.add(i.name.span, Target("instance", i.name.name, i.name.span,
                                         f"**instance** `{i.name.name}` of `{i.controller.name}`"))
            self.add(i.controller.span, self.entity(i.controller.name))
            for w in i.wires:
                if controller is not None:
                    self.add(w.port.span, self.variable(controller.variable(w.port.name), controller.name))
                if isinstance(w.source, Signal):
                    self.signal(s, instances, w.source)
        for o in s.outputs:
            self.add(o.name.span, Target("output", o.name.name, o.name.span,
                                         f"**system output** `{o.name.name}` <- `{o.source}`"))
            self.signal(s, instances, o.source)

    def signal(self, s: System, instances: dict, signal: Signal) -> None:
        """`port` (a system input) or `instance.port`: the instance's span is the signal's first name."""
        span = signal.span
        if span is None:
            return
        if signal.instance is None:
            v = next((v for v in s.inputs if v.name == signal.port), None)
            self.add(span, self.variable(v, s.name))
            return
        instance = instances.get(signal.instance)
        if instance is None:
            return
        head = Span(span.path, span.line, span.column, span.line, span.column + len(signal.instance))
        self.add(head, Target("instance", instance.name.name, instance.name.span,
                              f"**instance** `{instance.name.name}` of `{instance.controller.name}`"))
        controller = self.document.find(instance.controller.name)
        if isinstance(controller, Controller) and span.end_line == span.line:
            tail = Span(span.path, span.line, span.end_column - len(signal.port), span.line, span.end_column)
            self.add(tail, self.variable(controller.variable(signal.port), controller.name))


def _narrow(source: str, span: Span | None, name: str, k: int) -> Span | None:
    """The span of the `k`-th name of a table cell `a / b` whose span covers the whole cell."""
    if span is None or span.line != span.end_line or span.end_column - span.column == len(name):
        return span
    lines = source.splitlines()
    if span.line > len(lines):
        return span
    text = lines[span.line - 1][span.column - 1:span.end_column - 1]
    parts = [p.strip() for p in text.split("/")]
    if k >= len(parts) or parts[k] != name:
        return span
    offset = sum(len(p) + 1 for p in text.split("/")[:k])
    offset += len(text.split("/")[k]) - len(text.split("/")[k].lstrip())
    start = span.column + offset
    return Span(span.path, span.line, start, span.line, start + len(name))


def index(document: Document) -> list[Occurrence]:
    """Every resolved occurrence of a name in `document`'s own file, in source order."""
    return sorted(_Indexer(document).run(), key=lambda o: (o.span.line, o.span.column))


def at(occurrences: list[Occurrence], line: int, column: int) -> Occurrence | None:
    """The occurrence under the 1-based (line, column), else one ending just before it (a cursor placed
    after a word), the narrowest if several hold."""
    def inside(o: Occurrence) -> bool:
        return (o.span.line, o.span.column) <= (line, column) < (o.span.end_line, o.span.end_column)

    def before(o: Occurrence) -> bool:
        return (o.span.end_line, o.span.end_column) == (line, column)

    for hits in ([o for o in occurrences if inside(o)], [o for o in occurrences if before(o)]):
        if hits:
            return min(hits, key=lambda o: (o.span.end_line - o.span.line, o.span.end_column - o.span.column))
    return None
