"""`fuzzy fmt`: `.rules` files in the canonical layout (`fuzzyrules.dsl.format`).

`register(app)` adds the command to a typer app (cli/main.py calls it). One file and no flag prints the
result; `--write` rewrites the files that change (atomically); `--check` writes nothing and lists the
files that are not formatted. Diagnostics go to stderr, so stdout stays the formatted text.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from fuzzyrules_cli.files import write_atomic

from fuzzyrules.errors import FuzzyRulesError, error

EXIT_OK = 0
EXIT_INVALID_INPUT = 1


def _read(path: Path) -> str:
    """The file's text, line endings untouched (a CRLF file is not in the canonical layout)."""
    from fuzzyrules.loader import MAX_SOURCE_BYTES

    try:
        if path.stat().st_size > MAX_SOURCE_BYTES:
            limit = MAX_SOURCE_BYTES // (1024 * 1024)
            raise FuzzyRulesError([error(f"file is larger than {limit} MiB: {path}", code="io")])
        return path.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise FuzzyRulesError([error(f"no such file: {path}", code="io")]) from None
    except UnicodeDecodeError as e:
        from fuzzyrules.encoding import not_utf8

        data = path.read_bytes()
        raise FuzzyRulesError([not_utf8(data, e, path)], {str(path): data.decode("utf-8", "replace")}) from None
    except OSError as e:
        raise FuzzyRulesError([error(f"cannot read {path}: {e.strerror or e}", code="io")]) from None
    except ValueError as e:  # a NUL byte in the path
        raise FuzzyRulesError([error(f"cannot read {str(path)!r}: {e}", code="io")]) from None


def fmt(
    files: Annotated[list[Path], typer.Argument(help="The .rules files to format.", show_default=False)],
    write: Annotated[bool, typer.Option("--write", "-w", help="Rewrite files in place, atomically.")] = False,
    check: Annotated[bool, typer.Option("--check", help="Write nothing; list the files that are not "
                                        "formatted, exit 1 if any.")] = False,
) -> None:
    """Format .rules files in the canonical layout.

    Whitespace only, comments kept: print the result, rewrite the files (--write) or check them (--check).
    """
    if write and check:
        raise typer.BadParameter("give --write or --check, not both")
    if len(files) > 1 and not (write or check):
        raise typer.BadParameter("several files need --write or --check", param_hint="FILES")
    from fuzzyrules_cli.text import Out, diagnostic

    from fuzzyrules.dsl.format import format_text

    stderr = Out(stderr=True)
    failed = False
    for path in files:
        try:
            text = _read(path)
            formatted = format_text(text, str(path))
        except FuzzyRulesError as e:
            for d in e.diagnostics:
                diagnostic(stderr, d, e.sources)
            failed = True
            continue
        if check:
            if formatted != text:
                typer.echo(str(path))
                failed = True
        elif write:
            if formatted != text:
                write_atomic(path, formatted)
                typer.echo(f"reformatted {path}")
        else:
            sys.stdout.write(formatted)
    raise typer.Exit(EXIT_INVALID_INPUT if failed else EXIT_OK)


def register(app: typer.Typer) -> None:
    """Add the `fmt` command to `app`."""
    app.command("fmt")(fmt)
