"""`fuzzy tune SPEC --out DIR`: tune a `.rules` file's membership functions and footprints (`fuzzyrules.tune`).

Thin: load the spec, start or resume the checkpoint in DIR, run CMA-ES generation by generation (checkpoint
written atomically after each, progress bar with the best cost so far), then write the tuned file,
report.json, convergence.png and membership.png, and print the training and held-out costs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from fuzzyrules_cli.files import ready, write_files

from fuzzyrules.errors import FuzzyRulesError, error

EXIT_INVALID_INPUT = 1


def _fail(console, e: FuzzyRulesError) -> None:
    from fuzzyrules_cli.text import Out, diagnostic

    for d in e.diagnostics:
        diagnostic(Out.like(console), d, e.sources)
    raise typer.Exit(EXIT_INVALID_INPUT)


def tune(
    spec: Annotated[Path, typer.Argument(help="The tune spec (.toml).", show_default=False)],
    out: Annotated[Path, typer.Option("--out", "-o", help="Output folder (its checkpoint is resumed).",
                                      show_default=False)],
    budget: Annotated[int | None, typer.Option(min=1, help="Evaluations, overriding the spec's; a larger one "
                                               "continues a finished tune.")] = None,
    force: Annotated[bool, typer.Option("--force", help="Start over, ignoring a checkpoint in --out.")] = False,
    workers: Annotated[int | None, typer.Option(min=1, help="Evaluate the closed loop through the sweep engine "
                                                "on a local Dask cluster of N worker processes.")] = None,
    scheduler: Annotated[str | None, typer.Option("--scheduler", help="Evaluate the closed loop through the "
                                                  "sweep engine on a running Dask scheduler, tcp://HOST:PORT.")] = None,
    connect_timeout: Annotated[float, typer.Option(min=0.1, help="Seconds to wait for --scheduler.")] = 10.0,
    optimizer: Annotated[str | None, typer.Option("--optimizer", help="cmaes, or optuna (its TPE sampler; needs "
                                                  "optuna installed): overrides the spec's [optimiser] method.",
                                                  show_default=False)] = None,
) -> None:
    """Tune membership functions and footprints of a .rules file against data or the closed loop.

    Writes the tuned file, report.json, convergence.png and membership.png into --out. By default a
    generation runs in this process as one lockstep batch; --workers / --scheduler send it through the sweep
    engine (the same costs, bit for bit).
    """
    from contextlib import nullcontext

    from rich.console import Console

    console = Console(highlight=False, soft_wrap=False)
    from fuzzyrules.tune.session import CHECKPOINT, Session
    from fuzzyrules.tune.problem import load_spec

    checkpoint = out / CHECKPOINT
    try:
        loaded, text = load_spec(spec)
        if optimizer is not None:
            if optimizer not in ("cmaes", "optuna"):
                raise FuzzyRulesError([error(f"--optimizer: expected cmaes or optuna, got {optimizer!r}")])
            loaded = loaded.model_copy(update={"optimiser": loaded.optimiser.model_copy(update={"method": optimizer})})
        cluster = nullcontext()
        if workers is not None or scheduler is not None:
            from fuzzyrules.study.execute import Dask
            from fuzzyrules.tune.session import LOCAL_ONLY

            if loaded.closed_loop is None:  # before a cluster starts
                raise FuzzyRulesError([error(LOCAL_ONLY, code="tune")])

            cluster = Dask(workers, scheduler, connect_timeout, dashboard=False)
        with cluster as executor:
            session = Session(loaded, text, budget, executor)
            if checkpoint.is_file() and not force:
                state = session.resume(checkpoint.read_bytes(), str(checkpoint))
                console.print(f"resuming {checkpoint}: generation {state.generation}, {state.evaluations} evaluations")
            else:
                state = session.start()
                write_files({checkpoint: state.dumps()})
            state = _run(console, session, state, checkpoint)
            outputs = session.finish(state)
    except FuzzyRulesError as e:
        _fail(console, e)
    try:
        write_files({out / name: data for name, data in outputs.files.items()})
    except OSError as e:
        _fail(console, FuzzyRulesError([error(f"cannot write {out}: {e.strerror or e}")]))
    _summary(console, outputs, state)
    console.print(f"wrote {out}/{', '.join(outputs.files)}")


def _run(console, session, state, checkpoint: Path):
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    with Progress(TextColumn("[bold]tuning"), BarColumn(), MofNCompleteColumn(), TextColumn("evaluations"),
                  TextColumn("best {task.fields[best]}"), TimeRemainingColumn(), console=console,
                  transient=True) as bar:
        task = bar.add_task("tune", total=session.budget, completed=state.evaluations, best=f"{state.best_cost:.6g}")

        def saved(s) -> None:
            write_files({checkpoint: s.dumps()})
            bar.update(task, completed=s.evaluations, best=f"{s.best_cost:.6g}")
            ready(f"generation {s.generation}")

        ready("tuning")
        return session.run(state, saved)


def _summary(console, outputs, state) -> None:
    from rich.table import Table

    def show(v):
        return "n/a" if v is None else f"{v:.6g}"

    console.print(f"fuzzy tune: {state.evaluations} evaluations, {state.generation} generations")
    table = Table()
    for column in ("cost", "start", "tuned"):
        table.add_column(column, justify="right" if column != "cost" else "left")
    for which in ("training", "heldout"):
        c = outputs.costs[which]
        table.add_row("held out" if which == "heldout" else which, show(c["start"]), show(c["tuned"]))
    console.print(table)
    if outputs.costs["heldout"]["start"] is None:
        console.print("no held-out data: name a [data] heldout CSV to judge the tuned file on data it never saw")


def register(app: typer.Typer) -> None:
    """Add the `tune` command to `app`."""
    app.command("tune")(tune)
