"""Cross-node checks of one document: names, rules, footprints, wiring, units and coverage -> diagnostics.

Problems local to one node (syntax, parameters of one shape) are reported while building the model; the
checks find what needs several nodes at once (`controller`, `system`). Names defined in used documents
are visible through `Document.find`, but the used documents themselves are checked when they are loaded.

The error diagnostics of a document are cached here, keyed by the document's identity (a frozen model
hashes by value, which would cost a walk of the whole tree): `errors(document)` checks once, and the
loader hands over what it already found with `remember`. An entry goes when its document is collected.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Iterable

from fuzzyrules.checks.controller import check_controller
from fuzzyrules.checks.system import check_system
from fuzzyrules.checks.units import check_units
from fuzzyrules.errors import Diagnostic, sort_diagnostics
from fuzzyrules.model.document import Document
from fuzzyrules.model.wording import Out, duplicates

_ERRORS: dict[int, tuple[Diagnostic, ...]] = {}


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


def errors(document: Document) -> tuple[Diagnostic, ...]:
    """The error diagnostics of `document`'s checks (cached per document)."""
    found = _ERRORS.get(id(document))
    if found is None:
        found = remember(document, check(document))
    return found


def remember(document: Document, diagnostics: Iterable[Diagnostic]) -> tuple[Diagnostic, ...]:
    """Cache the errors among `diagnostics` (this file's parse, model and check diagnostics) for `document`."""
    key = id(document)
    found = _ERRORS[key] = tuple(d for d in diagnostics if d.severity == "error")
    weakref.finalize(document, _ERRORS.pop, key, None)
    return found


def _guard(out: Out, run: Callable[[], Out]) -> None:
    """Run one family of checks; a crash on malformed input becomes a note instead of an exception."""
    try:
        out.extend(run())
    except Exception as exc:  # noqa: BLE001  check() must never raise
        out.append(Diagnostic("note", f"internal error in a check, some problems may be unreported: {exc!r}",
                              code="internal"))
