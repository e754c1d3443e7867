"""`fuzzy import` and `fuzzy export`: fuzzylite / MATLAB / IEC 61131-7 engines <-> `.rules` files.

Thin: read the file, call `fuzzyrules.interop.convert`, render its diagnostics on stderr, write the result
atomically (or print it). Notes and warnings are shown; errors exit 1 and write nothing.
"""

from __future__ import annotations

import sys
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from fuzzyrules.errors import FuzzyRulesError
from fuzzyrules_cli import shipped
from fuzzyrules_cli.files import write_atomic
from fuzzyrules_cli.fmt import _read
from fuzzyrules_cli.options import Kind, Reducer

if TYPE_CHECKING:
    from rich.console import Console

EXIT_OK = 0
EXIT_INVALID_INPUT = 1


class Target(str, Enum):
    """The formats `fuzzy export` writes."""

    fll = "fll"
    fis = "fis"
    fcl = "fcl"
    c = "c"


def _stderr() -> Console:
    from rich.console import Console

    return Console(stderr=True, highlight=False, soft_wrap=False)


def _show(diagnostics, sources) -> None:
    from fuzzyrules_cli.text import Out, diagnostic

    out = Out(stderr=True)
    for d in diagnostics:
        diagnostic(out, d, sources)


def import_(
    file: Annotated[Path, typer.Argument(help="A fuzzylite .fll, MATLAB .fis or IEC 61131-7 .fcl file.",
                                         show_default=False)],
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Write the .rules file here (default: print "
                                             "it).", show_default=False)] = None,
) -> None:
    """Import a fuzzylite, MATLAB or FCL engine.

    Translates it into a readable, checked .rules file (tables where the rules form one).
    """
    from fuzzyrules.interop.convert import format_of, import_text

    if format_of(str(file)) is None:
        raise typer.BadParameter("the file must end in .fll, .fis or .fcl", param_hint="FILE")
    try:
        text = _read(file)
    except FuzzyRulesError as e:
        _show(e.diagnostics, e.sources)
        raise typer.Exit(EXIT_INVALID_INPUT) from None
    result = import_text(text, str(file), str(out) if out else f"{file.stem}.rules")
    _show(result.diagnostics, result.sources)
    if not result.ok:
        raise typer.Exit(EXIT_INVALID_INPUT)
    if out is None:
        sys.stdout.write(result.text)
    else:
        write_atomic(out, result.text)
        _stderr().print(f"wrote {out}")
    raise typer.Exit(EXIT_OK)


def export(
    file: Annotated[Path, typer.Argument(help="The .rules file to export.", show_default=False)],
    to: Annotated[Target, typer.Option("--to", help="The format to write.", show_default=False)],
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Write the file here (default: print it); "
                                             "for --to c the folder of P.h and P.c.", show_default=False)] = None,
    name: Annotated[str | None, typer.Option("--name", help="--to c: the controller or system.")] = None,
    prefix: Annotated[str | None, typer.Option("--prefix", help="--to c: file and function prefix P "
                                               "(default: the name).")] = None,
    kind: Annotated[Kind, typer.Option("--type", "-t", help="--to c: type-1 or interval type-2.")] = Kind.t1,
    reducer: Annotated[Reducer | None, typer.Option(help="--to c: IT2 type reducer (default: the file's).")] = None,
    single: Annotated[bool, typer.Option("--float", help="--to c: single precision.")] = False,
) -> None:
    """Export to fuzzylite, MATLAB, FCL or C99.

    Writes the T1 part of a .rules file for fuzzylite (fll), MATLAB (fis) or IEC 61131-7 tools (fcl), or a
    controller or system as dependency-free C99 (c: P.h and P.c).
    """
    file = shipped.rules_file(file)
    if to is Target.c:
        from fuzzyrules_cli.export_c import export_c

        export_c(file, out, name, prefix, kind.value, reducer.value if reducer else None, single, _show, _stderr)
    import fuzzyrules
    from fuzzyrules.interop.convert import export_document

    loaded = fuzzyrules.read(file)
    if not loaded.ok:
        _show(loaded.diagnostics, loaded.sources)
        raise typer.Exit(EXIT_INVALID_INPUT)
    text, diagnostics = export_document(loaded.document, to.value)
    _show(diagnostics, loaded.sources)
    if text is None:
        raise typer.Exit(EXIT_INVALID_INPUT)
    if out is None:
        sys.stdout.write(text)
    else:
        write_atomic(out, text)
        _stderr().print(f"wrote {out}")
    raise typer.Exit(EXIT_OK)


def register(app: typer.Typer) -> None:
    """Add `import` and `export` to `app`."""
    app.command("import")(import_)
    app.command("export")(export)
