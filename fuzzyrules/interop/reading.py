"""What the readers of the three foreign formats share: the text being read, its problems, their spans.

A reader collects every problem of a file as a located diagnostic (never an exception), so that one
import reports them all at once; `read_guarded` turns a shape of file no reader foresaw into one
internal error at the top of the file instead of a traceback.
"""

from __future__ import annotations

from fuzzyrules.errors import Diagnostic, Span, error, warning
from fuzzyrules.model.document import Document
from fuzzyrules.suggest import did_you_mean


class TextReader:
    """One pass over one foreign text: `self.out` holds the problems found, in the order found."""

    def __init__(self, text: str, path: str) -> None:
        self.text, self.path = text, path
        self.out: list[Diagnostic] = []

    def at(self, line: int, column: int, width: int = 1) -> Span:
        """`width` characters from 1-based `line`, `column` (at least one)."""
        return Span.point(self.path, line, column, max(1, width))

    def err(self, message: str, span: Span | None, hint: str | None = None, code: str = "import") -> None:
        self.out.append(error(message, span, hint, code))

    def warn(self, message: str, span: Span | None, hint: str | None = None, code: str = "import") -> None:
        self.out.append(warning(message, span, hint, code))

    def note(self, message: str, span: Span | None, hint: str | None = None, code: str = "import") -> None:
        self.out.append(Diagnostic("note", message, span, hint, code))


def unknown_name(what: str, name: str, known, span: Span | None, code: str, *, hint: str | None = None,
                 like: str | None = None, more: str = "") -> Diagnostic:
    """`unknown WHAT 'NAME' (known: A, B, ...MORE)` at `span`, hinting at the known names closest to
    `like` (the name as the format compares it; default `name`), else `hint`."""
    return error(f"unknown {what} '{name}' (known: {', '.join(known)}{more})", span,
                 did_you_mean(name if like is None else like, known) or hint, code)


def read_guarded(reader, path: str, unforeseen: tuple[type[Exception], ...]
                 ) -> tuple[Document | None, list[Diagnostic]]:
    """`reader.document()` and its problems; None when one is an error. An exception of `unforeseen`
    (a shape of file the reader did not foresee) becomes an internal error at 1:1."""
    try:
        document = reader.document()
    except unforeseen as e:
        reader.out.append(error(f"cannot import this file: {e!r}", Span.point(path, 1, 1), code="internal"))
        document = None
    if any(d.severity == "error" for d in reader.out):
        document = None
    return document, reader.out
