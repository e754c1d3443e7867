"""`fuzzy`: check and evaluate `.rules` files. Thin: parse arguments, call fuzzyrules, render, exit.

Start-up matters (every command and every test that runs the CLI pays it): this module and the command
modules import only typer and the standard library at the top; numpy, the model, the compiler, numba,
matplotlib and the simulator are imported inside the commands that use them. `fuzzy --help` renders
with click's plain formatter for the same reason (typer's rich help imports a Markdown parser).
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from fuzzyrules_cli import fmt as fmt_command
from fuzzyrules_cli import lsp as lsp_command
from fuzzyrules_cli import interop as interop_command
from fuzzyrules_cli import plot, shipped, simulate
from fuzzyrules_cli import sweep as sweep_command
from fuzzyrules_cli import tune as tune_command
from fuzzyrules_cli.files import INTERRUPTS, Interrupted, ignore_swallowed_interrupts, raise_interrupted
from fuzzyrules_cli.options import Format, Kind, Reducer

from fuzzyrules.errors import FuzzyRulesError

if TYPE_CHECKING:
    import numpy as np
    from rich.console import Console

# The command's models are internal: pydantic's plugin discovery (which scans every installed distribution's
# entry points, tens of ms at start-up) has nothing to find for them.
os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")

# Recent typer vendors click, older typer depends on it: find click's usage-error base either way.
ClickException = next(c for c in typer.BadParameter.__mro__ if c.__name__ == "ClickException")
Abort = typer.Abort

EXIT_OK = 0
EXIT_INVALID_INPUT = 1
EXIT_USAGE = 2
EXIT_INTERNAL = 3
EXIT_INTERRUPTED = 130
MAX_SHOWN = 200
"""Diagnostics `fuzzy check` prints per file (in source order); the rest are counted, and all are in JSON."""

app = typer.Typer(
    name="fuzzy", help="Fuzzy controllers written in .rules files: check, evaluate (T1 and IT2), plot, "
                       "import and export fuzzylite / MATLAB / FCL engines, and simulate the paper's robot.",
    context_settings={"help_option_names": ["-h", "--help"]}, no_args_is_help=True, add_completion=True,
    pretty_exceptions_enable=False, rich_markup_mode=None,
)


def _version(value: bool) -> None:
    if value:
        from fuzzyrules import __version__

        typer.echo(f"fuzzy (fuzzyrules) {__version__}")
        raise typer.Exit(EXIT_OK)


@app.callback()
def _options(
    version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                          help="Print the version and exit.")] = False,
) -> None:
    """The options of `fuzzy` itself (its help text is the app's)."""


def _console() -> Console:
    from rich.console import Console

    return Console(highlight=False, soft_wrap=False)


def _fail(console: Console, e: FuzzyRulesError, fmt: Format = Format.text) -> None:
    import json

    from fuzzyrules_cli.text import Out, diagnostic

    if fmt is Format.json:
        console.print_json(json.dumps({"ok": False, "diagnostics": [d.to_dict() for d in e.diagnostics]}))
    else:
        for d in e.diagnostics:
            diagnostic(Out.like(console), d, e.sources)
    raise typer.Exit(EXIT_INVALID_INPUT)


@app.command()
def check(
    files: Annotated[list[Path], typer.Argument(help="The .rules files to check (or the names of shipped ones: "
                                                "see `fuzzy scenario --list`).", show_default=False)],
    strict: Annotated[bool, typer.Option("--strict", help="Warnings fail too (exit 1).")] = False,
    fmt: Annotated[Format, typer.Option("--format", help="text for people, json for machines.")] = Format.text,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Print diagnostics only, no summary.")] = False,
) -> None:
    """Check .rules files and report every problem.

    Each problem as file:line:col, the source line and a hint; on success, a summary of the file.
    """
    import json

    from fuzzyrules_cli.text import Out, diagnostic, summary

    import fuzzyrules

    out = Out()
    failed = False
    report = []
    for given in files:
        path = shipped.rules_file(given)
        loaded = fuzzyrules.read(path)
        errors = [d for d in loaded.diagnostics if d.severity == "error"]
        warnings = [d for d in loaded.diagnostics if d.severity == "warning"]
        failed |= bool(errors) or (strict and bool(warnings))
        if fmt is Format.json:
            report.append({"path": str(path), "ok": loaded.ok and not (strict and warnings),
                           "diagnostics": [d.to_dict() for d in loaded.diagnostics]})
            continue
        for d in loaded.diagnostics[:MAX_SHOWN]:
            diagnostic(out, d, loaded.sources)
        if len(loaded.diagnostics) > MAX_SHOWN:
            out.line(f"{path}: {len(loaded.diagnostics) - MAX_SHOWN} more diagnostic(s) not shown "
                     "(--format json lists them all)")
        if loaded.ok and not quiet:
            summary(out, loaded.document)
        if loaded.diagnostics:
            out.line(f"{path}: {len(errors)} error(s), {len(warnings)} warning(s)")
    if fmt is Format.json:
        print(json.dumps({"ok": not failed, "files": report}, indent=2))
    raise typer.Exit(EXIT_INVALID_INPUT if failed else EXIT_OK)


def _parse_inputs(pairs: list[str]) -> dict[str, float]:
    values = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        try:
            if not sep or not name.strip():
                raise ValueError
            values[name.strip()] = float(value)
        except ValueError:
            raise typer.BadParameter(f"expected NAME=NUMBER, got {pair!r}", param_hint="--input") from None
    return values


@app.command("eval")
def evaluate(
    file: Annotated[Path, typer.Argument(help="The .rules file.", show_default=False)],
    controller: Annotated[str | None, typer.Option("--controller", "-c", help="Controller or system name.")] = None,
    kind: Annotated[Kind, typer.Option("--type", "-t", help="Type-1 or interval type-2.")] = Kind.t1,
    reducer: Annotated[Reducer | None, typer.Option(help="IT2 type reducer (default: the file's).")] = None,
    fou_scale: Annotated[float, typer.Option(help="0 = no uncertainty, 1 = as written, >1 wider.")] = 1.0,
    inputs: Annotated[list[str] | None, typer.Option("--input", "-i", help="NAME=VALUE, repeated.")] = None,
    csv_path: Annotated[Path | None, typer.Option("--csv", help="A CSV of input points (header: names).")] = None,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Write the CSV results here (atomically).")] = None,
    explain: Annotated[bool, typer.Option("--explain", help="Print memberships, firings and reductions.")] = False,
    fmt: Annotated[Format, typer.Option("--format", help="text or json.")] = Format.text,
    clamp: Annotated[bool, typer.Option("--clamp/--no-clamp", help="Clamp inputs to their universes "
                                        "(else a value outside is an error).")] = True,
) -> None:
    """Evaluate a controller or system (T1 or IT2).

    At one point (--input) or at every row of a CSV (--csv).
    """
    import json

    from fuzzyrules_cli import render
    from rich.markup import escape

    import fuzzyrules

    console = _console()
    if (csv_path is None) == (not inputs):
        raise typer.BadParameter("give either --input NAME=VALUE (one point) or --csv FILE (a batch)")
    point = _parse_inputs(inputs or [])
    from fuzzyrules_cli import batch

    lines = None
    try:
        document = fuzzyrules.load(shipped.rules_file(file))
        ev = fuzzyrules.compile(document, controller, kind.value, reducer=reducer.value if reducer else None,
                                fou_scale=fou_scale, clamp=clamp)
        values, lines = batch.read_csv(csv_path) if csv_path is not None else (point, None)
        clamped = batch.clamp_warnings(ev, values, lines) if clamp else []
        for warning in clamped:  # stderr: stdout stays the results
            print(f"fuzzy: warning: {warning}", file=sys.stderr)
        try:
            outputs = ev.evaluate(values)
        except FuzzyRulesError as e:
            if lines is None or not isinstance(e, fuzzyrules.EvaluationError):
                raise
            raise batch.failing_rows(ev, values, lines, csv_path, e) from None
        bounds = ev.evaluate_interval(values) if kind is Kind.it2 and hasattr(ev, "evaluate_interval") else {}
        traces = ev.explain(point) if explain and csv_path is None else None
    except FuzzyRulesError as e:
        _fail(console, e, fmt)
    if csv_path is not None:
        _write_batch(values, outputs, bounds, out, fmt)
        return
    result = {k: float(v) for k, v in outputs.items()}
    interval = {k: [float(lo), float(hi)] for k, (lo, hi) in bounds.items()}
    if fmt is Format.json:
        print(json.dumps({"entity": ev.name, "type": kind.value, "inputs": point, "outputs": result,
                          **({"intervals": interval} if interval else {}), "units": _units(document, ev),
                          "clamped": clamped}))
        return
    if traces is not None:
        for title, trace in (traces.items() if isinstance(traces, dict) else [(None, traces)]):
            render.explanation(console, trace, title)
    for name, y in result.items():
        extra = f"  [y_l, y_r] = [{interval[name][0]:.6g}, {interval[name][1]:.6g}]" if name in interval else ""
        console.print(escape(f"{name} = {y:.6g}{extra}"), highlight=False)


def _units(document, ev) -> dict[str, str | None]:
    """The unit of each input and output of the evaluated controller or system (None: unitless)."""
    entity = document.find(ev.name)
    out = {v.name: v.unit for v in entity.inputs}
    if entity.kind == "controller":
        return out | {v.name: v.unit for v in entity.outputs}
    controllers = {i.name.name: document.find(i.controller.name) for i in entity.instances()}
    for o in entity.outputs:
        src = o.source
        port = controllers[src.instance].variable(src.port) if src.instance in controllers else None
        out[o.name.name] = port.unit if port is not None else out.get(src.port)
    return out


def _write_batch(values, outputs, bounds, out: Path | None, fmt: Format) -> None:
    import csv
    import io
    import json

    import numpy as np
    from fuzzyrules_cli.files import write_atomic

    names = list(values) + list(outputs) + [f"{k}_{e}" for k in bounds for e in ("l", "r")]
    columns = [values[k] for k in values] + [outputs[k] for k in outputs]
    columns += [b for k in bounds for b in bounds[k]]
    rows = np.column_stack([np.ravel(c) for c in columns]) if columns else np.empty((0, 0))
    if fmt is Format.json:
        text = json.dumps([dict(zip(names, map(float, r))) for r in rows]) + "\n"
    else:
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(names)
        writer.writerows([[repr(float(v)) for v in r] for r in rows])
        text = buffer.getvalue()
    if out is None:
        sys.stdout.write(text)
    else:
        write_atomic(out, text)


plot.register(app)
simulate.register(app)
fmt_command.register(app)
interop_command.register(app)
sweep_command.register(app)
tune_command.register(app)
lsp_command.register(app)


def main() -> None:
    """Console entry point: usage errors exit 2, bad input 1, Ctrl-C 130, and never a traceback.

    An unexpected exception is one line, `fuzzy: internal error: ...`, and exit 3; with FUZZY_DEBUG=1 it
    is raised with its traceback instead.
    """
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, raise_interrupted)
        sys.unraisablehook = ignore_swallowed_interrupts
    try:
        # One name whatever starts it (`fuzzy`, `python -m fuzzyrules`): usage lines and shell completion's
        # variable (_FUZZY_COMPLETE) read it.
        with _only_the_command(sys.argv[1:]):
            code = app(standalone_mode=False, prog_name="fuzzy")
    except typer.Exit as e:
        code = e.exit_code
    except (Interrupted, KeyboardInterrupt, Abort):
        _interrupted()
    except FuzzyRulesError as e:
        from fuzzyrules_cli.text import Out, diagnostic

        for d in e.diagnostics:
            diagnostic(Out(stderr=True), d, e.sources)
        sys.exit(EXIT_INVALID_INPUT)
    except ClickException as e:
        e.show()
        sys.exit(e.exit_code)
    except OSError as e:  # a file the command reads or writes: the user's to fix, not a bug
        where = f": {e.filename}" if e.filename else ""
        print(f"fuzzy: error: {e.strerror or e}{where}", file=sys.stderr)
        sys.exit(EXIT_INVALID_INPUT)
    except Exception as e:  # the last line of defence: one line, not a traceback
        if INTERRUPTS:  # Ctrl-C landed in C code that swallowed it and failed in its own way
            _interrupted()
        if os.environ.get("FUZZY_DEBUG") == "1":
            raise
        first = (str(e).strip().splitlines() or [""])[0]
        print(f"fuzzy: internal error: {type(e).__name__}: {first} (please report it; FUZZY_DEBUG=1 shows the "
              "traceback)", file=sys.stderr)
        sys.exit(EXIT_INTERNAL)
    sys.exit(code or EXIT_OK)


@contextmanager
def _only_the_command(args: list[str]):
    """While `fuzzy NAME ...` runs, the app holds only command NAME.

    typer builds every command's parameters (their type hints resolved) before it dispatches: about 25 ms of
    each start-up for commands that do not run. `fuzzy --help`, `fuzzy` alone, an unknown name and shell
    completion see every command.
    """
    saved = app.registered_commands
    name = args[0] if args and not args[0].startswith("-") else None
    chosen = [c for c in saved if (c.name or typer.main.get_command_name(c.callback.__name__)) == name]
    if chosen and "_FUZZY_COMPLETE" not in os.environ:
        app.registered_commands = chosen
    try:
        yield
    finally:
        app.registered_commands = saved


def _interrupted() -> None:
    """Ctrl-C: one line on stderr, exit 130 (the outputs are whole or absent: see `files.write_files`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C while exiting changes nothing
    sys.stderr.write("fuzzy: interrupted\n")
    sys.exit(EXIT_INTERRUPTED)


if __name__ == "__main__":
    main()
