"""Cross-node checks of one document: names, rules, footprints, wiring and coverage -> diagnostics.

Problems local to one node (syntax, parameters of one shape) are reported while building the model; the
checks find what needs several nodes at once (`check_controller`, `check_system`). Names defined in used
documents are visible through `Document.find`, but the used documents themselves are checked when they
are loaded.
"""

from __future__ import annotations

from collections.abc import Callable

from fuzzyrules.errors import Diagnostic, sort_diagnostics
from fuzzyrules.model.check_controller import check_controller
from fuzzyrules.model.check_system import check_system
from fuzzyrules.model.check_units import check_units
from fuzzyrules.model.document import Document
from fuzzyrules.model.wording import Out, duplicates


def check(document: Document) -> list[Diagnostic]:
    """Every cross-node problem of `document`, sorted by position; never raises for bad input."""
    out: Out = []
    _guard(out, lambda: duplicates(((e.name, e.span) for e in document.entities), "controller or system"))
    for c in document.controllers:
        _guard(out, lambda c=c: check_controller(c))
    for s in document.systems:
        _guard(out, lambda s=s: check_system(document, s))
    _guard(out, lambda: check_units(document))
    return sort_diagnostics(out)


def _guard(out: Out, run: Callable[[], Out]) -> None:
    """Run one family of checks; a crash on malformed input becomes a note instead of an exception."""
    try:
        out.extend(run())
    except Exception as exc:  # noqa: BLE001  check() must never raise
        out.append(Diagnostic("note", f"internal error in a check, some problems may be unreported: {exc!r}",
                              code="internal"))
