"""What an editor asks of a `.rules` buffer, as pure functions of its text: diagnostics, hover, definition,
formatting. Positions are 0-based (line, character) counted in characters (code points), as in LSP; the
language server converts them to the client's units.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import fuzzyrules
from fuzzyrules.errors import Diagnostic, FuzzyRulesError, Span
from fuzzyrules.editor.symbols import Occurrence, at, index
from fuzzyrules.model.document import Document


@dataclass(frozen=True, order=True)
class Range:
    """A 0-based range, end exclusive: (line, character) to (end_line, end_character)."""

    line: int
    character: int
    end_line: int
    end_character: int


def to_range(span: Span | None) -> Range:
    """A 1-based `Span` as a 0-based range; no span is the start of the file."""
    if span is None:
        return Range(0, 0, 0, 0)
    return Range(span.line - 1, span.column - 1, span.end_line - 1, max(span.end_column - 1, 0))


@dataclass(frozen=True)
class Related:
    """Another place a diagnostic refers to (a file, a range there, a message)."""

    path: str
    range: Range
    message: str


@dataclass(frozen=True)
class EditorDiagnostic:
    """A diagnostic of one buffer: the hint, when there is one, is both the message's second line and a
    related note (clients show one or the other)."""

    range: Range
    severity: str  # error, warning, note
    message: str
    code: str
    related: tuple[Related, ...] = ()


@dataclass
class Analysis:
    """One buffer read and checked: the document (None if it does not parse), its diagnostics, its index."""

    path: str
    document: Document | None
    diagnostics: list[EditorDiagnostic]
    occurrences: list[Occurrence] = field(default_factory=list)


def analyze(text: str, path: str) -> Analysis:
    """Parse, build and check `text` as the file `path` (its `use` items read relative to it), exactly as
    `fuzzy check` does (`fuzzyrules.read_text`)."""
    loaded = fuzzyrules.read_text(text, path)
    diagnostics = [_editor_diagnostic(d, path) for d in loaded.diagnostics]
    occurrences = index(loaded.document) if loaded.document is not None else []
    return Analysis(path, loaded.document, diagnostics, occurrences)


def _editor_diagnostic(d: Diagnostic, path: str) -> EditorDiagnostic:
    message = d.message + (f"\nhint: {d.hint}" if d.hint else "")
    related = (Related(path, to_range(d.span), f"hint: {d.hint}"),) if d.hint else ()
    if d.span is not None and d.span.path != path:
        # a problem of a used file: shown at the top of this one, and located in the related note
        where = Related(d.span.path, to_range(d.span), d.message)
        return EditorDiagnostic(Range(0, 0, 0, 0), d.severity, f"{d.span}: {message}", d.code, (where,))
    return EditorDiagnostic(to_range(d.span), d.severity, message, d.code, related)


def hover(analysis: Analysis, line: int, character: int) -> tuple[Range, str] | None:
    """The markdown describing the name at the 0-based position, and the range of that name."""
    o = at(analysis.occurrences, line + 1, character + 1)
    return None if o is None else (to_range(o.span), o.target.hover)


def definition(analysis: Analysis, line: int, character: int) -> tuple[str, Range] | None:
    """Where the name at the 0-based position is defined: (path, range); a `use` line gives its file."""
    o = at(analysis.occurrences, line + 1, character + 1)
    if o is None:
        return None
    if o.target.kind == "file":
        return o.target.path, Range(0, 0, 0, 0)
    if o.target.span is None:
        return None
    return o.target.span.path, to_range(o.target.span)


def formatted(text: str, path: str) -> str | None:
    """`text` in the layout of `fuzzy fmt`, or None when it does not parse (the diagnostics say why)."""
    from fuzzyrules.dsl.format import format_text

    try:
        return format_text(text, path)
    except FuzzyRulesError:
        return None


def whole(text: str) -> Range:
    """The range of all of `text` (for a formatting edit that replaces it)."""
    lines = text.split("\n")
    return Range(0, 0, len(lines) - 1, len(lines[-1]))
