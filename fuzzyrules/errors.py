"""Source spans, diagnostics and the exceptions that carry them.

The library never prints: problems travel as `Diagnostic` values, and only the CLI renders them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

Severity = Literal["error", "warning", "note"]


@dataclass(frozen=True, slots=True, order=True)
class Span:
    """A 1-based region of a source file (like lark's `meta`): columns count characters."""

    path: str
    line: int
    column: int
    end_line: int
    end_column: int

    @classmethod
    def point(cls, path: str, line: int, column: int, width: int = 1) -> Span:
        """A span of `width` characters starting at (line, column)."""
        return cls(path, line, column, line, column + width)

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.column}"


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One problem found in a source file; `span` is None for problems with no location."""

    severity: Severity
    message: str
    span: Span | None = None
    hint: str | None = None
    code: str = ""

    def sort_key(self) -> tuple:
        """Diagnostics sort by file, then position, then severity."""
        s = self.span
        return (s.path, s.line, s.column) if s else ("", 0, 0), self.severity, self.message

    def to_dict(self) -> dict:
        """A JSON-ready view (used by `fuzzy check --format json`)."""
        s = self.span
        return {
            "severity": self.severity,
            "code": self.code,
            "message": self.message,
            "hint": self.hint,
            "path": s.path if s else None,
            "line": s.line if s else None,
            "column": s.column if s else None,
            "end_line": s.end_line if s else None,
            "end_column": s.end_column if s else None,
        }


def error(message: str, span: Span | None = None, hint: str | None = None, code: str = "") -> Diagnostic:
    """Shorthand for an error diagnostic."""
    return Diagnostic("error", message, span, hint, code)


def warning(message: str, span: Span | None = None, hint: str | None = None, code: str = "") -> Diagnostic:
    """Shorthand for a warning diagnostic."""
    return Diagnostic("warning", message, span, hint, code)


def sort_diagnostics(diagnostics: list[Diagnostic] | tuple[Diagnostic, ...]) -> list[Diagnostic]:
    """All diagnostics, sorted by position, duplicates removed."""
    unique = list(dict.fromkeys(diagnostics))
    return sorted(unique, key=Diagnostic.sort_key)


@dataclass
class FuzzyRulesError(Exception):
    """Base of every error the library raises; it always carries at least one diagnostic.

    `sources` maps a path to its text so that a renderer can show the offending line.
    """

    diagnostics: list[Diagnostic]
    sources: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        super().__init__(self.__str__())

    def __str__(self) -> str:
        lines = []
        for d in self.diagnostics:
            where = f"{d.span}: " if d.span else ""
            lines.append(f"{where}{d.severity}: {d.message}")
        return "\n".join(lines)


class DslSyntaxError(FuzzyRulesError):
    """The text is not a valid `.rules` file."""


class ModelError(FuzzyRulesError):
    """The file parses but is not a valid model (unknown names, bad parameters, ...)."""


class CompileError(FuzzyRulesError):
    """The model cannot be compiled with the requested options."""


class EvaluationError(FuzzyRulesError):
    """A runtime problem while evaluating (missing input, no rule fired under the `error` policy, ...)."""
