"""Units: every unit names a real unit (pint), and every wire joins signals of one unit.

No silent conversion: a signal wired into an input of another unit is an error, and the error names the
conversion (`1 mm = 0.001 m`; `degC = K - 273.15`) or the two dimensions that cannot meet. A side
without a unit is not checked (nothing to compare with).
"""

from __future__ import annotations

import re

from fuzzyrules.errors import Span, error
from fuzzyrules.model.controller import Controller
from fuzzyrules.model.document import Document
from fuzzyrules.model.system import Signal, System
from fuzzyrules.model.variables import Variable
from fuzzyrules.model.wording import Out

_UNIT = re.compile(r"\]\s*([A-Za-z%°][A-Za-z0-9_%°^]*(?:\s*/\s*[A-Za-z%°][A-Za-z0-9_%°^]*)*)")


def check_units(document: Document) -> Out:
    """Unknown units (located at the unit, with a suggestion) and wires between different units."""
    variables = [v for c in document.controllers for v in (*c.inputs, *c.outputs)]
    variables += [v for s in document.systems for v in s.inputs]
    texts = {v.unit for v in variables if v.unit}
    if not texts and not document.systems:
        return []  # no units: pint and its cache are never touched
    from fuzzyrules import units

    known = units.lookup(_wired_units(document) | texts)
    out: Out = []
    for v in variables:
        u = known.get(v.unit) if v.unit else None
        if u is not None and u.problem:
            out.append(error(f"{u.problem} (variable '{v.name}')", unit_span(document, v), u.hint, "unit"))
    for s in document.systems:
        out += _wires(document, s, known)
    return out


def _wired_units(document: Document) -> set[str]:
    """The units of the used controllers' ports that this file's systems wire."""
    found = set()
    for s in document.systems:
        for inst in s.instances():
            c = document.find(inst.controller.name)
            if isinstance(c, Controller):
                found |= {v.unit for v in (*c.inputs, *c.outputs) if v.unit}
    return found


def _wires(document: Document, s: System, known) -> Out:
    out: Out = []
    inputs = {v.name: v for v in s.inputs}
    instances = {i.name.name: document.find(i.controller.name) for i in s.instances()}
    for inst in s.instances():
        ctrl = instances[inst.name.name]
        if not isinstance(ctrl, Controller):
            continue
        for w in inst.wires:
            target = ctrl.variable(w.port.name)
            if not isinstance(w.source, Signal) or target is None or not target.unit:
                continue
            source = _source(w.source, inputs, instances)
            if source is None or not source.unit:
                continue
            a, b = known.get(source.unit), known.get(target.unit)
            if a is None or b is None or a.problem or b.problem or a.same_as(b):
                continue
            what = (f"signal '{w.source}' in {source.unit} wired into input '{target.name}' of instance "
                    f"'{inst.name.name}' in {target.unit}")
            conv = a.conversion_to(b)
            if conv is None:
                out.append(error(f"{what}: {a.dimension} is not {b.dimension}", w.span,
                                 "wire a signal of the input's dimension", "unit"))
            else:
                out.append(error(f"{what}: the units differ ({conversion(a, b, *conv)}) and wires never convert",
                                 w.span,
                                 f"give both the same unit, or convert the signal to {target.unit}", "unit"))
    return out


def conversion(a, b, scale: float, shift: float) -> str:
    """`1 mm = 0.001 m`, or `degC = K - 273.15` when there is an offset."""
    if abs(shift) <= 1e-12 * max(1.0, abs(scale)):
        return f"1 {a.text} = {scale:.6g} {b.text}"
    times = "" if abs(scale - 1.0) <= 1e-12 else f"{scale:.6g} * "
    return f"{b.text} = {times}{a.text} {'+' if shift >= 0 else '-'} {abs(shift):.6g}"


def _source(signal: Signal, inputs: dict[str, Variable], instances: dict) -> Variable | None:
    if signal.instance is None:
        return inputs.get(signal.port)
    ctrl = instances.get(signal.instance)
    if not isinstance(ctrl, Controller):
        return None
    var = ctrl.variable(signal.port)
    return var if var is not None and var.role == "output" else None


def unit_span(document: Document, v: Variable) -> Span | None:
    """Where `v`'s unit is written: after the `]` of its universe (the model keeps only the variable's span)."""
    span = v.span
    text = document.sources().get(span.path) if span is not None else None
    if text is None:
        return span
    lines = text.splitlines(keepends=True)
    start = sum(len(x) for x in lines[:span.line - 1]) + span.column - 1
    m = _UNIT.search(text, start)
    if m is None:
        return span
    at = m.start(1)
    line = text.count("\n", 0, at) + 1
    column = at - (text.rfind("\n", 0, at) + 1) + 1
    return Span(span.path, line, column, line, column + len(m.group(1)))
