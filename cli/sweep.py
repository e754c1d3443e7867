"""`fuzzy sweep SPEC --out DIR`: a study on a Dask cluster (local by default); thin: renders and reports."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from fuzzyrules_cli.files import ready

if TYPE_CHECKING:
    from rich.console import Console

SHOWN_FAILURES = 20


def _progress(console: Console):
    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TaskProgressColumn, TextColumn,
                               TimeElapsedColumn, TimeRemainingColumn)

    return Progress(TextColumn("[bold]runs"), BarColumn(), MofNCompleteColumn(), TaskProgressColumn(),
                    TextColumn("{task.fields[rate]}"), TextColumn("elapsed"), TimeElapsedColumn(), TextColumn("left"),
                    TimeRemainingColumn(), console=console, transient=False)


def _table(outcome, baseline: str):
    """Per condition and variant (all groups pooled): success, and the total path against the baseline."""
    from rich.markup import escape
    from rich.table import Table

    groups = {r["group"] for r in outcome.summary}
    pooled = "all" if "all" in groups else next(iter(groups), None)
    table = Table("condition", "variant", "success", escape(f"path - {baseline} [mm]"), "wins", "p",
                  title=f"{outcome.plan.spec.name}: total path, variant - {baseline} over pairs (95% CI)",
                  title_justify="left")
    for r in outcome.summary:
        if r["group"] != pooled or r["metric"] != "path_total":
            continue
        diff = "-" if r.get("mean_diff") is None else f"{r['mean_diff']:+.1f}"
        if r.get("mean_diff_lo") is not None:
            diff += f" [{r['mean_diff_lo']:+.1f}, {r['mean_diff_hi']:+.1f}]"
        wins = "-" if r.get("win_rate") is None else f"{100 * r['win_rate']:.0f}%"
        p = "-" if r.get("p_value") is None else f"{r['p_value']:.2g}"
        table.add_row(r["condition"], r["variant"], f"{r['successes']}/{r['runs']}", diff, wins, p)
    return table


def register(app: typer.Typer) -> None:
    """Add `sweep` to the `fuzzy` app."""

    @app.command("sweep")
    def sweep_command(
        spec_file: Annotated[Path, typer.Argument(metavar="SPEC", help="The study: a sweep spec .toml (README, "
                                                  "'Sweep specs').", show_default=False)],
        out: Annotated[Path, typer.Option("--out", "-o", help="Folder of the results; the same folder resumes.")],
        workers: Annotated[int | None, typer.Option(min=1, help="Worker processes of the local cluster "
                                                    "[default: one per core].")] = None,
        scheduler: Annotated[str | None, typer.Option(help="A running Dask scheduler, tcp://HOST:PORT, "
                                                      "instead of a local cluster.")] = None,
        chunk_size: Annotated[int | None, typer.Option(min=1, help="Runs per chunk (one lockstep batch each) "
                                                       "[default: the one DIR's study began with, else 128].",
                                                       show_default=False)] = None,
        force: Annotated[bool, typer.Option("--force", help="Delete the results of another study in --out and "
                                            "start over.")] = False,
        fail_fast: Annotated[bool, typer.Option("--fail-fast", help="Stop at the first run that fails.")] = False,
        connect_timeout: Annotated[float, typer.Option(min=0.1, help="Seconds to wait for --scheduler.")] = 10.0,
        in_process: Annotated[bool, typer.Option("--in-process", help="No cluster: run the chunks in this "
                                                 "process, one after the other.")] = False,
    ) -> None:
        """Run a study: scenarios x noise x variants x seeds, paired, in chunks on Dask.

        Writes DIR/runs.parquet, summary.csv, differences.png, noise.png and manifest.json; finished chunks
        are kept under DIR/chunks/, so the same command after a Ctrl-C or a crash runs only what is missing.
        """
        from rich.console import Console

        from fuzzyrules.errors import FuzzyRulesError
        from fuzzyrules.study.execute import Dask, InProcess
        from fuzzyrules.study.plan import CHUNK_SIZE, make_plan
        from fuzzyrules.study.store import FolderStore
        from fuzzyrules.study.spec import load_spec

        console = Console(highlight=False)
        try:
            spec, text = load_spec(spec_file)
            plan = make_plan(spec, text, chunk_size or FolderStore(out).chunk_size() or CHUNK_SIZE)
            executor = InProcess() if in_process else Dask(workers, scheduler, connect_timeout)
            outcome = _run(console, plan, text, out, executor, force, fail_fast)
        except FuzzyRulesError as e:
            from fuzzyrules_cli.text import Out, diagnostic

            for d in e.diagnostics:
                diagnostic(Out.like(console), d, e.sources)
            raise typer.Exit(1) from None
        _report(console, outcome, out)


def _run(console: Console, plan, text: str, out: Path, executor, force: bool, fail_fast: bool):
    """The study on `executor`, under a progress bar."""
    from fuzzyrules.study.engine import sweep

    with executor:
        if executor.dashboard:
            console.print(f"dashboard: {executor.dashboard}")
        elif executor.note:
            console.print(executor.note)
        with _progress(console) as bar:
            task = bar.add_task("runs", total=None, rate="")
            first: dict[str, tuple[float, int]] = {}

            def progress(done: int, total: int) -> None:
                now = bar.get_time()
                t0, d0 = first.setdefault("at", (now, done))  # the rate of this call's runs only
                rate = f"{(done - d0) / (now - t0):.1f} runs/s" if now > t0 and done > d0 else ""
                bar.update(task, completed=done, total=total, rate=rate)
                ready(f"runs {done}")

            return sweep(plan, text, out, executor, force=force, fail_fast=fail_fast, progress=progress)


def _report(console: Console, outcome, out: Path) -> None:
    """The table, the files, the failures (exit 1 if any)."""
    from rich.markup import escape

    console.print(_table(outcome, outcome.plan.spec.baseline_name))
    resumed = f" ({outcome.resumed} of {len(outcome.plan.chunks)} chunks were done before)" if outcome.resumed else ""
    console.print(f"{outcome.plan.runs} runs{resumed}; wrote {out}/runs.parquet, summary.csv, differences.png, "
                  "noise.png, manifest.json")
    if outcome.failures:
        console.print(f"[bold red]{len(outcome.failures)} runs failed[/] (their rows in runs.parquet hold "
                      "the error):")
        for f in outcome.failures[:SHOWN_FAILURES]:
            console.print(escape(f"  scenario {f.scenario}, variant {f.variant}, seed {f.seed}, {f.condition}: "
                                 f"{f.error}"), soft_wrap=True)
        if len(outcome.failures) > SHOWN_FAILURES:
            console.print(f"  ... and {len(outcome.failures) - SHOWN_FAILURES} more")
        raise typer.Exit(1)
