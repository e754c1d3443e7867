"""What the writers of the three foreign formats share: the controller to write, refusals and notes.

A writer states what the format cannot hold: an error (`refuse`) where the file would mean something
else, a note or warning where it drops or approximates; `write_with` raises `ModelError` with every
problem when one is an error, and otherwise hands the notes to the caller.
"""

from __future__ import annotations

from fuzzyrules.errors import Diagnostic, ModelError, Span, error
from fuzzyrules.interop.common import number
from fuzzyrules.model.controller import Controller
from fuzzyrules.model.document import Document
from fuzzyrules.model.rules import AndExpr, OrExpr


def controller_of(source: Document | Controller, name: str | None, fmt: str) -> Controller:
    """The controller to export: `source` itself, the one named `name`, or the document's only one."""
    if isinstance(source, Controller):
        return source
    if name is not None:
        found = next((c for c in source.controllers if c.name == name), None)
        if found is None:
            raise ModelError([error(f"no controller '{name}' to export to {fmt}", None, code="export")],
                             source.sources())
        return found
    if len(source.controllers) != 1:
        raise ModelError([error(f"{fmt} holds one controller, but {source.path} has {len(source.controllers)}",
                                None, "name the controller to export", code="export")], source.sources())
    return source.controllers[0]


def refuse(problems: list[Diagnostic], diagnostics: list[Diagnostic] | None, sources: dict[str, str]) -> None:
    """Raise `ModelError` with every problem when one is an error; otherwise pass the warnings on."""
    if any(d.severity == "error" for d in problems):
        raise ModelError(problems, sources)
    if diagnostics is not None:
        diagnostics.extend(problems)


def export_note(message: str, span: Span | None) -> Diagnostic:
    """A note on what the export drops or approximates."""
    return Diagnostic("note", message, span, code="export")


def clamp_note(c, tool: str, out: list) -> None:
    """A note naming the inputs that clamp (`outside clamp`): `tool` has no such setting, it evaluates an
    input outside its range where it is (as `outside extrapolate`)."""
    clamped = [v.name for v in c.inputs if v.outside == "clamp"]
    if clamped:
        out.append(Diagnostic("note", f"{tool} evaluates an input outside its range where it is; this "
                              f"controller clamps {', '.join(clamped)} to the range: results differ only for "
                              "values outside it", c.span,
                              "write 'outside extrapolate' in an input to say it", "export"))


def linear_values(shape, inputs) -> tuple[list[float], list[str]]:
    """A `linear` term as the foreign tools write it, one factor per input in order (0 where it has none)
    then the constant; and the names of its factors that are not inputs (which they cannot say)."""
    factors = {k.variable.name: k.value for k in shape.coefficients}
    stray = [n for n in factors if n not in inputs]
    return [factors.get(n, 0.0) for n in inputs] + [shape.constant], stray


def nested(e, parent: type | None) -> bool:
    """Whether condition `e` under an operator of type `parent` needs parentheses to read back as the
    same tree: a group of the same operator (the norms fold left), or an `or` inside an `and`."""
    return parent is type(e) or (parent is AndExpr and isinstance(e, OrExpr))


class Writer:
    """One controller as text of format `FORMAT` (`text()`, in each format's subclass); what it cannot say is
    an error in `self.out` at its span."""

    FORMAT = ""

    def __init__(self, c: Controller) -> None:
        self.c, self.out = c, []

    def refuse(self, message: str, span: Span | None, hint: str | None = None) -> None:
        self.out.append(error(f"cannot export to .{self.FORMAT.lower()}: {message}", span, hint, "export"))

    def footprint_note(self, t) -> None:
        """A type-1 format drops a term's footprint: say so."""
        if t.fou is not None:
            message = f"the footprint of term '{t.name}' is left out ({self.FORMAT} is type-1)"
            self.out.append(export_note(message, t.fou.span or t.span))

    def full_height(self, t, what: str) -> None:
        """Refuse a term whose shape does not reach 1: `what` (the format's membership functions) do."""
        s = t.shape
        if getattr(s, "height", 1.0) != 1.0:
            self.refuse(f"term '{t.name}' has height {number(s.height)}; {what} reach 1", s.span or t.span)


def write_with(writer: type[Writer], source: Document | Controller, name: str | None,
               diagnostics: list[Diagnostic] | None, what: str) -> str:
    """The text `writer` makes of the controller `source` names (`controller_of`; `what` names the file
    kind in its errors), every problem reported as `refuse` says."""
    w = writer(controller_of(source, name, what))
    text = w.text()
    refuse(w.out, diagnostics, source.sources() if isinstance(source, Document) else {})
    return text
