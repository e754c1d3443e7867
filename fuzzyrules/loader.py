"""Files -> checked `Document`s: parse, build the model, resolve `use`, run the checks."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from fuzzyrules.dsl.parser import parse_text
from fuzzyrules.dsl.transformer import transform
from fuzzyrules.errors import Diagnostic, DslSyntaxError, FuzzyRulesError, ModelError, Span, error, sort_diagnostics
from fuzzyrules.model.document import Document

MAX_SOURCE_BYTES = 2 * 1024 * 1024
"""Larger files (and longer texts, in characters) are refused with a diagnostic rather than parsed: loading
and checking take about 10 s per MB on one core (the paper's files are 2-8 kB), so this bounds a load to
about 20 s. Several files joined by `use` are each held to it."""
_TOO_LARGE_HINT = "split it into several files joined by 'use \"FILE\"'"


@dataclass
class Loaded:
    """What reading a file gave: the document (None if it could not be built) and every diagnostic."""

    document: Document | None
    diagnostics: list[Diagnostic]
    sources: dict[str, str] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """True when no diagnostic is an error."""
        return self.document is not None and not any(d.severity == "error" for d in self.diagnostics)

    def raise_for_errors(self) -> Document:
        """The document, or `DslSyntaxError` / `ModelError` carrying every diagnostic."""
        if self.ok:
            return self.document
        syntax = any(d.code == "syntax" for d in self.diagnostics)
        raise (DslSyntaxError if syntax else ModelError)(self.diagnostics, self.sources)


def _read_text(path: Path) -> tuple[str | None, Diagnostic | None]:
    try:
        size = path.stat().st_size
        if size > MAX_SOURCE_BYTES:
            return None, error(f"file is larger than {MAX_SOURCE_BYTES // (1024 * 1024)} MiB ({size:,} bytes): {path}",
                               None, _TOO_LARGE_HINT, code="io")
        return path.read_text(encoding="utf-8"), None
    except FileNotFoundError:
        return None, error(f"no such file: {path}", None, code="io")
    except UnicodeDecodeError as e:
        from fuzzyrules.encoding import not_utf8  # located by line and column

        return None, not_utf8(path.read_bytes(), e, path)
    except OSError as e:
        return None, error(f"cannot read {path}: {e.strerror or e}", None, code="io")
    except ValueError as e:  # a NUL byte in the path
        return None, error(f"cannot read {str(path)!r}: {e}", None, code="io")


def read_text(text: str, path: str = "<text>", *, check: bool = True, _stack: tuple[str, ...] = ()) -> Loaded:
    """Parse and build `text` (as if read from `path`), resolve its `use` items relative to it, check it."""
    from fuzzyrules.checks import check as run_checks, remember  # numpy: only when a file is read

    text = text.removeprefix("\ufeff")  # a UTF-8 byte-order mark, as some editors write it
    if len(text) > MAX_SOURCE_BYTES:
        return Loaded(None, [error(f"text is longer than {MAX_SOURCE_BYTES // (1024 * 1024)} Mi characters "
                                   f"({len(text):,})", Span.point(path, 1, 1), _TOO_LARGE_HINT, "io")], {})
    sources = {path: text}
    try:
        tree = parse_text(text, path)
        document, diagnostics = transform(tree, text, path)
    except FuzzyRulesError as e:
        return Loaded(None, e.diagnostics, sources)
    except RecursionError:  # a last line of defence: deep expressions are refused by the transformer
        return Loaded(None, [error("file nested too deeply to read", Span.point(path, 1, 1),
                                   "split deeply nested expressions", "nesting")], sources)
    used = []
    for use in document.uses:
        target = (Path(path).parent / use.path) if path != "<text>" else Path(use.path)
        key = str(target)
        if key in _stack or key == path:
            diagnostics.append(error(f"'use' cycle: {' -> '.join((*_stack, path, key))}", use.span, code="use"))
            continue
        content, problem = _read_text(target)
        if problem is not None:
            diagnostics.append(error(problem.message, use.span, "paths in 'use' are relative to this file", "use"))
            continue
        sub = read_text(content, key, check=check, _stack=(*_stack, path))
        sources.update(sub.sources)
        diagnostics.extend(sub.diagnostics)
        if sub.document is not None:
            used.append(sub.document)
    document = document.model_copy(update={"used": tuple(used)})
    if check:
        diagnostics.extend(run_checks(document))
        remember(document, diagnostics)
    return Loaded(document, sort_diagnostics(diagnostics), sources)


def read(path: str | Path, *, check: bool = True) -> Loaded:
    """Read a `.rules` file; never raises for problems in the file (they are diagnostics)."""
    text, problem = _read_text(Path(path))
    if problem is not None:  # a located problem (bad encoding) shows its line, decoded with U+FFFD
        shown = {problem.span.path: Path(path).read_bytes().decode("utf-8", "replace")} if problem.span else {}
        return Loaded(None, [problem], shown)
    return read_text(text, str(path), check=check)


def load(path: str | Path) -> Document:
    """Parse and check a `.rules` file; raises `FuzzyRulesError` (with every diagnostic) on any error."""
    return read(path).raise_for_errors()


def loads(text: str, path: str = "<text>") -> Document:
    """Like `load`, from a string."""
    return read_text(text, path).raise_for_errors()
