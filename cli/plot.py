"""`fuzzy plot`: membership-function figures and T1 / IT2 control surfaces as PNG files.

`register(app)` adds the command to a typer app (cli/main.py calls it). The figures come from
`fuzzyrules.plot`; this module only parses options, names the files and writes them atomically.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from fuzzyrules_cli import shipped
from fuzzyrules_cli.files import write_atomic
from fuzzyrules_cli.options import Kind

from fuzzyrules.errors import FuzzyRulesError, error

if TYPE_CHECKING:
    from rich.console import Console

EXIT_INVALID_INPUT = 1


def _console() -> Console:
    from rich.console import Console

    return Console(highlight=False, soft_wrap=False)


def _fail(console: Console, e: FuzzyRulesError) -> None:
    from fuzzyrules_cli.text import Out, diagnostic

    for d in e.diagnostics:
        diagnostic(Out.like(console), d, e.sources)
    raise typer.Exit(EXIT_INVALID_INPUT)


def _parse_fix(pairs: list[str]) -> dict[str, float]:
    values: dict[str, float] = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        try:
            if not sep or not name.strip():
                raise ValueError
            number = float(value)
        except ValueError:
            raise typer.BadParameter(f"expected NAME=NUMBER, got {pair!r}", param_hint="--fix") from None
        if name.strip() in values:
            raise typer.BadParameter(f"'{name.strip()}' is fixed twice", param_hint="--fix")
        values[name.strip()] = number
    return values


def _parse_inputs(text: str | None) -> tuple[str, ...] | None:
    if text is None:
        return None
    names = tuple(n.strip() for n in text.split(","))
    if not 1 <= len(names) <= 2 or not all(names):
        raise typer.BadParameter(f"expected one or two input names separated by a comma (X,Y), got {text!r}",
                                 param_hint="--inputs")
    if len(set(names)) != len(names):
        raise typer.BadParameter(f"the two inputs must differ, got {text!r}", param_hint="--inputs")
    return names


def _destinations(targets, out: Path | None, stem: str) -> list[Path]:
    """One path per target: `--out` itself when it names a .png (one figure only), else files in the folder."""
    if out is not None and out.suffix.lower() == ".png":
        if len(targets) != 1:
            raise typer.BadParameter(f"{out} names one file, but {len(targets)} figures are asked for: give a "
                                     "folder", param_hint="--out")
        return [out]
    folder = out if out is not None else Path(".")
    return [folder / t.filename(stem) for t in targets]


def plot(
    file: Annotated[Path, typer.Argument(help="The .rules file.", show_default=False)],
    controller: Annotated[str | None, typer.Option("--controller", "-c", help="Controller or system name.")] = None,
    variables: Annotated[list[str] | None, typer.Option(
        "--variable", "-v", help="Plot the membership functions of this variable (repeatable).")] = None,
    surface: Annotated[str | None, typer.Option(
        "--surface", "-s", help="Plot the control surface of this output: T1 | IT2 | IT2 - T1.")] = None,
    everything: Annotated[bool, typer.Option(
        "--all", help="Every variable of every controller and every output surface.")] = False,
    out: Annotated[Path | None, typer.Option(
        "--out", "-o", help="A folder (default: the current one), or a .png path for a single figure.")] = None,
    fou_scale: Annotated[float, typer.Option(
        min=0.0, help="0 = no uncertainty, 1 = as written, >1 wider.")] = 1.0,
    resolution: Annotated[int, typer.Option(min=2, max=2001, help="Surface grid points per axis.")] = 81,
    inputs: Annotated[str | None, typer.Option(
        "--inputs", help="The input(s) along the surface's axes: X,Y (or X for a line plot).")] = None,
    fix: Annotated[list[str] | None, typer.Option(
        "--fix", help="NAME=VALUE for an input not plotted (default: the middle of its universe); repeated.")] = None,
    kind: Annotated[Kind | None, typer.Option(
        "--type", "-t", help="Surfaces of T1 or IT2 only [default: both where IT2 applies, else T1].",
        show_default=False)] = None,
) -> None:
    """Plot membership functions or control surfaces.

    Membership functions (with IT2 footprints) or T1 / IT2 control surfaces, as PNG files. With --all, a
    figure that fails is reported and the others are still written (exit 1 at the end).
    """
    import fuzzyrules
    from fuzzyrules import plot as fplot  # matplotlib is imported only when plotting

    console = _console()
    modes = sum([bool(variables), surface is not None, everything])
    if modes != 1:
        raise typer.BadParameter("give exactly one of --variable VAR, --surface OUTPUT or --all")
    if (inputs is not None or fix) and surface is None:
        raise typer.BadParameter("--inputs and --fix apply to --surface only")
    axes = _parse_inputs(inputs)
    fixed = _parse_fix(fix or [])
    try:
        document = fuzzyrules.load(shipped.rules_file(file))
        if variables:
            targets = [fplot.variable_target(document, controller, v) for v in dict.fromkeys(variables)]
        elif surface is not None:
            targets = [fplot.surface_target(document, controller, surface)]
        else:
            targets = fplot.plot_targets(document, controller)
            if not targets:
                raise FuzzyRulesError([error(f"{file} defines nothing to plot")])
        paths = _destinations(targets, out, file.stem)
    except FuzzyRulesError as e:
        _fail(console, e)
    options = dict(fou_scale=fou_scale, resolution=resolution, inputs=axes, fix=fixed,
                   kinds=(kind.value,) if kind is not None else None)
    failed = _write_all(console, document, list(zip(targets, paths)), options)
    if failed:
        console.print(f"{len(failed)} of {len(targets)} figure(s) failed: {', '.join(failed)}", highlight=False,
                      soft_wrap=True)
        raise typer.Exit(EXIT_INVALID_INPUT)


def _write_all(console: Console, document, jobs, options) -> list[str]:
    """Render and write each (target, path); a failing figure is reported and the rest are still written.

    Returns the names of the files that failed. A progress bar runs when there are several figures.
    """
    from rich.markup import escape
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from fuzzyrules import plot as fplot
    from fuzzyrules_cli.text import Out, diagnostic

    failed = []
    bar = Progress(TextColumn("[bold]plotting"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                   console=console, transient=True, disable=len(jobs) < 2)
    with bar:
        task = bar.add_task("plot", total=len(jobs))
        for target, path in jobs:
            try:
                data = fplot.to_png(fplot.render(document, target, **options))
                try:
                    write_atomic(path, data)
                except OSError as e:
                    raise FuzzyRulesError([error(f"cannot write {path}: {e.strerror or e}")]) from None
                console.print(escape(f"wrote {path}"), highlight=False, soft_wrap=True)
            except FuzzyRulesError as e:
                console.print(escape(f"{path.name}: failed"), highlight=False, soft_wrap=True)
                for d in e.diagnostics:
                    diagnostic(Out.like(console), d, e.sources or document.sources())
                failed.append(path.name)
            bar.advance(task)
    return failed


def register(app: typer.Typer) -> None:
    """Add the `plot` command to `app`."""
    app.command("plot")(plot)
