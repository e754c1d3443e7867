"""Foreign engine files <-> `.rules`: pick the format by extension, read, emit, check, write back.

`import_text` is what `fuzzy import` does: the foreign file becomes our model (every problem a located
diagnostic in that file), then readable `.rules` text, which is read back and checked like any file we
parse, so an import never hands the user a file that `fuzzy check` would reject. `export_document` is
`fuzzy export`: the T1 part of a checked document in another tool's format.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import PurePath

from fuzzyrules.errors import Diagnostic, error
from fuzzyrules.model.document import Document

FORMATS = {".fll": "fll", ".fis": "fis", ".fcl": "fcl"}
"""File extension -> format name."""


def format_of(path: str) -> str | None:
    """The format of a file by its extension (case-insensitive), or None."""
    return FORMATS.get(PurePath(path).suffix.lower())


def _reader(fmt: str):
    if fmt == "fll":
        from fuzzyrules.interop.fll import read_fll as read
    elif fmt == "fis":
        from fuzzyrules.interop.fis import read_fis as read
    else:
        from fuzzyrules.interop.fcl import read_fcl as read
    return read


def _writer(fmt: str):
    if fmt == "fll":
        from fuzzyrules.interop.fll import write_fll as write
    elif fmt == "fis":
        from fuzzyrules.interop.fis import write_fis as write
    else:
        from fuzzyrules.interop.fcl import write_fcl as write
    return write


@dataclass
class Imported:
    """What importing gave: the model (None on errors), the `.rules` text, and every diagnostic.

    `diagnostics` locate problems in the foreign file; `sources` holds the texts to render them (the
    foreign file, and the emitted `.rules` text should a check of it fail).
    """

    document: Document | None
    text: str | None
    diagnostics: list[Diagnostic]
    sources: dict[str, str] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """True when no diagnostic is an error."""
        return self.text is not None and not any(d.severity == "error" for d in self.diagnostics)


def read_foreign(text: str, path: str, fmt: str | None = None) -> tuple[Document | None, list[Diagnostic]]:
    """A foreign file's text -> our model and the diagnostics (the format by `fmt` or by extension)."""
    fmt = fmt or format_of(path)
    if fmt is None:
        return None, [error(f"cannot tell the format of {path}", None,
                            "name the file *.fll (fuzzylite), *.fis (MATLAB) or *.fcl (IEC 61131-7)", code="io")]
    return _reader(fmt)(text, path)


def import_text(text: str, path: str, rules_path: str = "<imported>", fmt: str | None = None) -> Imported:
    """Foreign text -> checked `.rules` text (see the module docstring)."""
    from fuzzyrules.interop.emit import emit_document
    from fuzzyrules.loader import read_text

    document, diagnostics = read_foreign(text, path, fmt)
    sources = {path: text}
    if document is None or any(d.severity == "error" for d in diagnostics):
        return Imported(None, None, diagnostics, sources)
    emitted = emit_document(document, PurePath(path).name)
    loaded = read_text(emitted, rules_path)
    sources.update(loaded.sources)
    problems = [d for d in loaded.diagnostics if d.severity == "error"]
    if problems:  # our bug, not the user's: say so, and show where the emitted text is wrong
        return Imported(None, None, [*diagnostics, *problems, error(
            f"the .rules text made from {path} does not check: this is a bug in fuzzyrules' importer", None,
            "please report it with the file", code="internal")], sources)
    return Imported(loaded.document, emitted, [*diagnostics, *loaded.diagnostics], sources)


def export_document(document: Document, fmt: str) -> tuple[str | None, list[Diagnostic]]:
    """A checked document's T1 part in format `fmt` (fll | fis | fcl), and the writer's diagnostics.

    A writer raises `FuzzyRulesError` with every problem when the format cannot say something (text None),
    and lists its notes and warnings (what it drops or approximates) in `diagnostics`.
    """
    from fuzzyrules.errors import FuzzyRulesError

    notes: list[Diagnostic] = []
    unnamed = _fll_unnamed(document) if fmt == "fll" else []
    if unnamed:
        return None, unnamed
    try:
        text = _writer(fmt)(document, diagnostics=notes)
    except FuzzyRulesError as e:
        return None, [*notes, *e.diagnostics]
    return text, notes


def _fll_unnamed(document: Document) -> list[Diagnostic]:
    """The terms of shapes that fuzzylite has no term for (the FLL writer names only the ones it knows)."""
    from fuzzyrules.interop.fll import TERMS

    named = {cls.model_fields["kind"].default for cls in TERMS.values()} | {"constant", "linear", "formula",
                                                                            "discrete"}
    return [error(f"cannot export to .fll: fuzzylite has no term for {t.shape.kind} (term '{t.name}' of "
                  f"'{v.name}')", t.shape.span or t.span, f"fuzzylite has {', '.join(TERMS)}, Discrete, Constant, "
                  "Linear and Function", code="export")
            for c in document.controllers for v in (*c.inputs, *c.outputs) for t in v.terms
            if t.shape.kind not in named]
