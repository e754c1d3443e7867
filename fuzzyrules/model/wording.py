"""Wording shared by the checks: line references, name lists, duplicate-name diagnostics."""

from __future__ import annotations

from collections.abc import Iterable

from fuzzyrules.errors import Diagnostic, Span, error

Out = list[Diagnostic]


def line(span: Span | None) -> str:
    """`line N` of a span, for hints."""
    return f"line {span.line}" if span else "another place"


def known(names: Iterable[str]) -> str:
    """`a, b, c` (or `none`)."""
    names = list(dict.fromkeys(names))
    return ", ".join(names) if names else "none"


def duplicates(items: Iterable[tuple[str, Span | None]], what: str, where: str = "") -> Out:
    """An error at every repeated name (the hint names the line of the first)."""
    first: dict[str, Span | None] = {}
    out: Out = []
    for name, span in items:
        if name in first:
            hint = f"'{name}' is first defined at {line(first[name])}; rename or remove one of them"
            out.append(error(f"duplicate {what} '{name}'{where}", span, hint, "duplicate"))
        else:
            first[name] = span
    return out
