"""`fuzzy simulate` and `fuzzy compare`: run scenarios, write results atomically, print summaries."""

from __future__ import annotations

import contextlib
import math
import re
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from fuzzyrules.errors import FuzzyRulesError, error
from fuzzyrules.sim.limits import LIMITS
from fuzzyrules_cli import shipped
from fuzzyrules_cli.files import ready, temporary_beside, write_atomic, write_files
from fuzzyrules_cli.options import Kind

if TYPE_CHECKING:
    from rich.console import Console

    from fuzzyrules.sim.scenario import Scenario


class Preset(str, Enum):
    """The navigation stack: the robust default, or the paper's method bit for bit."""

    robust = "robust"
    paper = "paper"


PRESET_HELP = "Navigation stack: 'robust' (default) or 'paper' (the paper's method, today's results bit for bit)."


def _fail(console: Console, e: FuzzyRulesError) -> None:
    from fuzzyrules_cli.text import Out, diagnostic

    for d in e.diagnostics:
        diagnostic(Out.like(console), d, e.sources)
    raise typer.Exit(1)


def _console() -> Console:
    from rich.console import Console

    return Console(highlight=False)


def load(given: str) -> Scenario:
    """A scenario file, or a shipped scenario by name (`fig14`); an unknown name lists the shipped ones."""
    from fuzzyrules.sim.scenario import load_scenario

    path = shipped.scenario_file(given)
    if not path.exists():
        names = ", ".join(shipped.listing()["scenarios"])
        raise FuzzyRulesError([error(f"no such scenario file or shipped scenario: {given}", None,
                                     f"shipped scenarios: {names} (a unique prefix will do, e.g. fig14)")])
    return load_scenario(path)


def _safe(name: str) -> str:
    """A scenario name as one harmless folder name (the default output folder is named after it)."""
    return re.sub(r"[^A-Za-z0-9._+-]+", "_", name).strip("._") or "scenario"


def _floats(text: str | None, option: str) -> list[float] | None:
    if text is None:
        return None
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise typer.BadParameter(f"expected comma-separated numbers, got {text!r}", param_hint=option) from None
    limit = LIMITS[{"--noise": "sensor_noise"}.get(option, option.removeprefix("--").replace("-", "_"))]
    if not values or any(not (math.isfinite(v) and 0 <= v <= limit) for v in values):
        raise typer.BadParameter(f"expected finite numbers in [0, {limit:g}], got {text!r}", param_hint=option)
    return values


def _progress(console: Console, label: str):
    from rich.markup import escape
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    return Progress(TextColumn(f"[bold]{escape(label)}"), BarColumn(), TextColumn("{task.completed:.1f}/{task.total:.0f} s"),
                    TimeRemainingColumn(), console=console, transient=True)


@contextlib.contextmanager
def _frames_progress(console: Console):
    """A progress bar of GIF frames: (bar, task) for `bar.update(task, completed=, total=)`."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    with Progress(TextColumn("[bold]animating"), BarColumn(), MofNCompleteColumn(), TextColumn("frames"),
                  TimeRemainingColumn(), console=console, transient=True) as bar:
        yield bar, bar.add_task("gif", total=None)


def trajectory_csv(result, index: int = 0) -> str:
    """The logged signals of one robot: time, pose, wheels, mode, target pose, IR estimates."""
    import csv
    import io

    from fuzzyrules.sim.result import MODES

    r = result.robot(index)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["t", "x", "y", "heading", "VR", "VL", "mode", "target_x", "target_y", "target_heading",
                     *(f"ir{j}" for j in range(8))])
    for k in range(len(r["t"])):
        writer.writerow([f"{r['t'][k]:.3f}", *(f"{v:.6f}" for v in r["pose"][k]), *(f"{v:.6f}" for v in r["wheels"][k]),
                         MODES[int(r["mode"][k])], *(f"{v:.6f}" for v in r["target"][k]),
                         *(f"{v:.3f}" for v in r["sensors"][k])])
    return buffer.getvalue()


def _summary(console: Console, metrics: dict, title: str) -> None:
    from rich.table import Table

    from fuzzyrules.sim.metrics import UNITS

    table = Table("metric", "value", "unit", title=title, title_justify="left")
    for key, value in metrics.items():
        unit = UNITS.get(key, "") if isinstance(value, (int, float)) and not isinstance(value, bool) else ""
        table.add_row(key, f"{value:.2f}" if isinstance(value, float) else str(value), "" if unit == "count" else unit)
    console.print(table)


def register(app: typer.Typer) -> None:
    """Add `simulate` and `compare` to the `fuzzy` app."""

    @app.command("simulate")
    def simulate_command(
        scenario: Annotated[str, typer.Argument(help="A scenario .toml file, or the name of a shipped one (fig14; "
                                                "see fuzzy scenario --list).", show_default=False)],
        kind: Annotated[Kind, typer.Option("--type", "-t", help="Type-1 or interval type-2 fuzzy controllers.")] = Kind.t1,
        seed: Annotated[int, typer.Option(min=0, help="Noise seed: the same seed gives the same run, bit for bit.")] = 0,
        out: Annotated[Path | None, typer.Option("--out", "-o", help="Output folder [default: out/SCENARIO-TYPE-sSEED].")] = None,
        gif: Annotated[bool, typer.Option("--gif", help="Also write an animation, trajectory.gif.")] = False,
        fou_scale: Annotated[float, typer.Option(min=0, max=LIMITS["fou_scale"], help="IT2 footprint scale (0 = T1).")] = 1.0,
        sensor_noise: Annotated[float | None, typer.Option(min=0, max=LIMITS["sensor_noise"],
                                                           help="IR noise sigma [raw counts].")] = None,
        target_noise: Annotated[float | None, typer.Option(min=0, max=LIMITS["target_noise"],
                                                           help="Target measurement noise sigma [mm].")] = None,
        wheel_slip: Annotated[float | None, typer.Option(min=0, max=LIMITS["wheel_slip"],
                                                         help="Wheel-speed error sigma (0.05 = 5 %).")] = None,
        preset: Annotated[Preset, typer.Option("--preset", help=PRESET_HELP)] = Preset.robust,
    ) -> None:
        """Simulate a scenario: a file or a shipped name.

        Writes trajectory.csv, metrics.json and trajectory.png, and prints a summary.
        """
        from fuzzyrules_cli import figure_worker

        figure = figure_worker.Worker()
        try:
            _simulate(scenario, kind, seed, out, gif, figure, dict(
                fou_scale=fou_scale, sensor_noise=sensor_noise, target_noise=target_noise, wheel_slip=wheel_slip,
                preset=preset.value))
        finally:
            figure.close()

    @app.command("scenario")
    def scenario_command(
        which: Annotated[str | None, typer.Argument(
            metavar="SEED|NAME", help="A seed (a random scenario drawn from it) or the name of a shipped scenario "
                                      "(its file, to copy and edit).", show_default=False)] = None,
        out: Annotated[Path | None, typer.Option("--out", "-o", help="Write the TOML here (else print it).")] = None,
        listing: Annotated[bool, typer.Option("--list", help="List the shipped scenarios and controllers.")] = False,
    ) -> None:
        """Print a random or a shipped scenario, or --list.

        A seed gives a random scenario (obstacles, target path, start heading); a name gives a shipped
        scenario's file, to copy and edit; --list shows the shipped scenarios and controllers.
        """
        if listing == (which is not None):
            raise typer.BadParameter("give a SEED or a NAME, or --list")
        if listing:
            _list(_console())
            return
        if which.isdigit():
            from fuzzyrules.sim.generate import random_scenario, to_toml

            text = to_toml(random_scenario(int(which)))
        else:
            from fuzzyrules.shipped import scenario_file

            path = scenario_file(which)
            if path is None:
                names = ", ".join(shipped.listing()["scenarios"])
                raise typer.BadParameter(f"expected a seed (0, 1, ...) or a shipped scenario ({names}), got {which!r}",
                                         param_hint="SEED|NAME")
            text = path.read_text(encoding="utf-8")
        if out is None:
            print(text, end="")
        else:
            write_atomic(out, text)

    @app.command("compare")
    def compare_command(
        scenarios: Annotated[list[str], typer.Argument(help="Scenario .toml files, names of shipped ones (fig14), "
                                                       "or 'random' (one random scenario per seed).",
                                                       show_default=False)],
        seeds: Annotated[int, typer.Option(min=1, help="Seeds per scenario (paired: T1 and IT2 share them).")] = 1,
        seed0: Annotated[int, typer.Option(min=0, help="First seed.")] = 0,
        noise: Annotated[str | None, typer.Option(help="IR noise sigmas to sweep, e.g. 0,10,25 [raw counts].")] = None,
        target_noise: Annotated[str | None, typer.Option(help="Target measurement noise sigmas [mm].")] = None,
        wheel_slip: Annotated[str | None, typer.Option(help="Wheel-slip sigmas, e.g. 0,0.05.")] = None,
        fou_scale: Annotated[str | None, typer.Option(help="IT2 footprint scales, e.g. 0.5,1,1.5.")] = None,
        out: Annotated[Path, typer.Option("--out", "-o", help="Folder for runs.csv, summary.csv, compare.png.")] = Path("out/compare"),
        preset: Annotated[Preset, typer.Option("--preset", help=PRESET_HELP)] = Preset.robust,
    ) -> None:
        """Compare T1 and IT2 on the same seeds.

        The paper's Table 1 (one seed), or paired statistics over many seeds and noise levels.
        """
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        from fuzzyrules.study.compare import compare, conditions

        console = _console()
        sweeps = conditions(_floats(noise, "--noise"), _floats(target_noise, "--target-noise"),
                            _floats(wheel_slip, "--wheel-slip"), _floats(fou_scale, "--fou-scale"))
        try:
            loaded = [name if name == "random" else load(name) for name in scenarios]
            with Progress(TextColumn("[bold]comparing"), BarColumn(), TextColumn("{task.completed}/{task.total} runs"),
                          TimeRemainingColumn(), console=console, transient=True) as bar:
                task = bar.add_task("compare", total=None)
                ready("running")
                report = compare(loaded, list(range(seed0, seed0 + seeds)), sweeps, preset=preset.value,
                                 progress=lambda done, total: bar.update(task, completed=done, total=total))
        except FuzzyRulesError as e:
            _fail(console, e)
        from fuzzyrules_cli.compare_render import render_report

        try:
            render_report(console, report, out)
        except OSError as e:
            _fail(console, FuzzyRulesError([error(f"cannot write {out}: {e.strerror or e}")]))


def _simulate(scenario: str, kind: Kind, seed: int, out: Path | None, gif: bool, figure, options: dict) -> None:
    """`fuzzy simulate`'s work: run, render the three files (the figure by `figure`, a `figure_worker.Worker`),
    write them, print the summary."""
    import json

    from fuzzyrules.sim.loop import Options, simulate

    def progress(t: float, bar, task) -> None:
        if figure.start():  # after the first tick: the figure's process uses the other core while the loop runs
            ready("figure process")
        bar.update(task, completed=t)

    console = _console()
    try:
        s = load(scenario)
        with _progress(console, f"{s.name} ({kind.value})") as bar:
            task = bar.add_task("run", total=s.control.t_max)
            ready("running")
            result = simulate([s], [seed], Options(kind=kind.value, **options),
                              progress=lambda t, _: progress(t, bar, task))
    except FuzzyRulesError as e:
        _fail(console, e)
    figure.send(result, s, 0)  # it draws while the CSV and the JSON are rendered here
    from fuzzyrules.sim.metrics import UNITS

    def units_of(m: dict) -> dict:
        return {k: UNITS[k] for k in m if k in UNITS}

    folder = out or Path("out") / f"{_safe(s.name)}-{kind.value}-s{seed}"
    metrics = result.metrics[0]
    # everything is rendered before the first file is written, and the files are renamed into place
    # together with Ctrl-C held: an interruption leaves all of them or none
    files = {folder / "trajectory.csv": trajectory_csv(result),
             folder / "metrics.json": json.dumps({**metrics, "units": units_of(metrics)}, indent=2) + "\n"}
    files[folder / "trajectory.png"] = figure.png()
    animation = {}
    try:
        if gif:
            from fuzzyrules.plot.gif import save_gif

            animation[folder / "trajectory.gif"] = temporary_beside(folder / "trajectory.gif", ".gif")
            ready("animating")
            with _frames_progress(console) as (bar, task):
                save_gif(result, s, 0, animation[folder / "trajectory.gif"],
                         progress=lambda done, total: bar.update(task, completed=done, total=total))
        write_files(files, animation)
    except OSError as e:
        _fail(console, FuzzyRulesError([error(f"cannot write {folder}: {e.strerror or e}")]))
    finally:
        for tmp in animation.values():
            tmp.unlink(missing_ok=True)  # renamed into place, or left over by a failure
    _summary(console, metrics, f"{s.name}, {kind.value}, seed {seed}")
    console.print(f"wrote {folder}/trajectory.csv, metrics.json, trajectory.png" + (", trajectory.gif" if gif else ""))


def _list(console: Console) -> None:
    """The shipped scenarios (name, description) and controllers (name, file)."""
    import tomllib

    from rich.markup import escape
    from rich.table import Table

    found = shipped.listing()
    scenarios = Table("scenario", "description", title="shipped scenarios (fuzzy simulate NAME)", title_justify="left")
    for name, path in found["scenarios"].items():
        scenarios.add_row(escape(name), escape(tomllib.loads(path.read_text(encoding="utf-8")).get("description", "")))
    rules = Table("name", "file", title="shipped controllers (fuzzy check NAME)", title_justify="left")
    for name, path in found["rules"].items():
        rules.add_row(escape(name), escape(str(path)))
    console.print(scenarios)
    console.print(rules)
