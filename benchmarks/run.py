"""Benchmark fuzzyrules against PyIT2FLS, pyfuzzylite and scikit-fuzzy on the same controllers, in one run.

    .venv/bin/python benchmarks/run.py [--quick] [--seeds N] [--json FILE]

Cases: 1 IT2 centre of sets (attraction; PyIT2FLS), 2 T1 weighted average (attraction; pyfuzzylite,
scikit-fuzzy's MFs), 3 T1 Mamdani centroid at 1000 points (tipper; pyfuzzylite, scikit-fuzzy's control API),
4 closed-loop simulation throughput, 5 the fixed speed yardsticks of ../shared/bench (numpy and pure Python) on
their controller, benchmarks/yardstick.rules (`yardstick.py`). Rates are medians of repeats timed with `time.perf_counter`; every peer
row states its largest disagreement with fuzzyrules. Exits 1 when an asserted agreement fails.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from dataclasses import asdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run as a script from anywhere

from rich.console import Console
from rich.markup import escape
from rich.table import Table

from benchmarks import cases, sim_bench, yardstick
from benchmarks.timing import machine_info

DEFAULT = cases.Settings(batch=100_000, repeats=5, budget=0.5)
QUICK = cases.Settings(batch=10_000, repeats=3, budget=0.1)


def _parse(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="smoke run (~30 s): 1e4 points, 3 repeats, 20 seeds")
    p.add_argument("--seeds", type=int, default=None, help="robots per simulation batch (default 1000: the issue's study, measured; quick 20)")
    p.add_argument("--json", type=Path, default=None, metavar="FILE", help="also write every figure here")
    p.add_argument("--cases", default="1,2,3,4,5", help="comma-separated subset of the cases 1-5")
    args = p.parse_args(argv)
    if args.seeds is not None and args.seeds < 1:
        p.error(f"expected --seeds >= 1, but got {args.seeds}")
    unknown = {c.strip() for c in args.cases.split(",")} - {"1", "2", "3", "4", "5"}
    if unknown:
        p.error(f"expected --cases from 1, 2, 3, 4, 5, but got {', '.join(sorted(unknown))}")
    return args


def _rate(x: float) -> str:
    return f"{x:,.0f}" if x >= 100 else f"{x:,.1f}"


def _cpu(cpu: float, wall: float) -> str:
    """Process CPU time over wall time: well below 100 % on a shared machine means the run waited for a core."""
    return f"{100 * cpu / wall:.0f}%"


def _rows_table(rows: list[cases.Row]) -> Table:
    table = Table("case", "engine", "mode", "points", "evals/s", "cpu", "ours/peer", "max |diff|", "check",
                  title="Evaluation throughput (median of repeats)", title_justify="left")
    last = None
    for r in rows:
        if last is not None and r.case != last:
            table.add_section()
        last = r.case
        if r.timing is None:
            table.add_row(r.case, r.engine, r.mode, "", "", "", "", "", escape(r.note))
            continue
        check = "" if r.passed is None else ("ok" if r.passed else "[bold red]FAIL[/]")
        if r.tolerance is not None:
            check += f" ({r.tolerance[0]:g}" + (f" + {r.tolerance[1]:g} rel)" if r.tolerance[1] else " abs)")
        table.add_row(r.case, r.engine, r.mode, f"{r.timing.points:,}", _rate(r.timing.rate),
                      _cpu(r.timing.cpu_seconds, r.timing.seconds),
                      "" if r.ratio is None else f"{r.ratio:.2f}x", "" if r.diff is None else f"{r.diff:.1e}",
                      check or "reported only")
    return table


def _sim_table(single: list[dict], batches: list[dict]) -> Table:
    table = Table("run", "scenario", "type", "robots", "ticks", "robot-ticks", "wall [s]", "cpu", "robot-ticks/s",
                  title="Simulation (control ticks of 50 ms simulated: sensors, controllers, 5 x 10 ms arcs)",
                  title_justify="left")
    for r in single:
        table.add_row(f"one robot (median of {r['repeats']})", r["scenario"], r["kind"], "1", str(r["ticks"]),
                      f"{r['robot_ticks']:,}", f"{r['wall_s']:.2f}", _cpu(r["cpu_s"], r["wall_s"]),
                      _rate(r["robot_ticks_per_s"]))
    if single and batches:
        table.add_section()
    for r in batches:
        table.add_row("seed batch", r["scenario"], r["kind"], str(r["robots"]), str(r["ticks"]),
                      f"{r['robot_ticks']:,}", f"{r['wall_s']:.2f}", _cpu(r["cpu_s"], r["wall_s"]),
                      _rate(r["robot_ticks_per_s"]))
    return table


def _header(console: Console, info: dict, settings: cases.Settings) -> None:
    peers = ", ".join(f"{k} {info[k] or 'not installed'}" for k in ("pyit2fls", "pyfuzzylite", "scikit-fuzzy"))
    console.print(f"[bold]fuzzyrules {info['fuzzyrules']}[/] benchmark  |  {info['cpu']}, {info['cores']} cores "
                  f"({info['usable_cores']} usable), load {info['load_average']}")
    console.print(f"python {info['python']}, numpy {info['numpy']}  |  peers: {peers}")
    if info["blas_environment"]:
        console.print(f"BLAS environment: {info['blas_environment']}")
    console.print(f"batch {settings.batch:,} seeded uniform points, {settings.repeats} repeats of about "
                  f"{settings.budget:g} s per row (a slow engine is timed on a prefix of the points)\n")


def write_json(path: Path, data: dict) -> None:
    """Write `data` as JSON atomically: a temporary file beside `path`, then `os.replace`."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as f:
            json.dump(data, f, indent=2, default=float)
            f.write("\n")
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def _row_json(r: cases.Row) -> dict:
    out = asdict(r)
    out["timing"] = None if r.timing is None else {**asdict(r.timing), "rate": r.timing.rate}
    return out


def main(argv: list[str] | None = None) -> int:
    args = _parse(argv)
    settings = QUICK if args.quick else DEFAULT
    seeds = args.seeds or (20 if args.quick else 1000)
    wanted = {c.strip() for c in args.cases.split(",")}
    console = Console(highlight=False)
    if not console.is_terminal:
        console = Console(highlight=False, width=200)  # a file or a pipe: keep the table's rows on one line
    info = machine_info()
    _header(console, info, settings)
    started = time.perf_counter()

    rows: list[cases.Row] = []
    for key, label, run in (("1", "1: IT2 centre of sets, attraction", cases.it2_case),
                            ("2", "2: T1 weighted average, attraction", cases.t1_case),
                            ("3", "3: T1 Mamdani centroid at 1000 midpoints, tipper", cases.mamdani_case),
                            ("5", "5: the speed yardsticks' controller, ours against ../shared/bench",
                             yardstick.yardstick_case)):
        if key in wanted:
            console.log(f"case {label}")
            rows += run(settings)
    single, batches, projected = [], [], None
    if "4" in wanted:
        console.log("case 4 simulation: one robot on Fig. 14")
        single = sim_bench.single_runs(1 if args.quick else 3)
        console.log(f"case 4 simulation: {seeds} seeds x 3 scenarios x 2 types")
        batches, projected = sim_bench.seed_batches(seeds)

    if rows:
        console.print(_rows_table(rows))
        notes: dict[str, list[str]] = {}
        for r in rows:
            if r.timing is not None and r.note and r.engine not in notes.setdefault(r.note, []):
                notes[r.note].append(r.engine)
        console.print("\n".join(f"  - {', '.join(engines)}: {escape(note)}" for note, engines in notes.items()))
        mismatch = next((r.extra["membership_mismatch"] for r in rows if "membership_mismatch" in r.extra), None)
        if mismatch is not None:
            console.print(f"  - PyIT2FLS lower/upper MFs vs fuzzyrules' fou.interval_pair: max |diff| {mismatch:.1e}")
        console.print("  ratio = fuzzyrules evals/s (same reducer, same mode) / peer evals/s; "
                      "cpu = process CPU time / wall time (below 100 %: the run waited for a core)")
        console.print("".join(f"  {line}\n" for line in yardstick.summary(rows)))
    if single or batches:
        console.print(_sim_table(single, batches))
        how = ("measured: the sum of the six batches above" if seeds == sim_bench.PROJECTED_SEEDS else
               f"scaled linearly from the {seeds}-seed batches (an upper bound: the cost per robot falls with the batch)")
        console.print(f"  {sim_bench.PROJECTED_SEEDS} seeds x 3 scenarios x 2 types: {projected:.0f} s "
                      f"({projected / 60:.1f} min), {how}\n"
                      "  one robot: simulate() wall time, loading and compiling both .rules files included, imports excluded\n")

    failures = [f"{r.case} / {r.engine} / {r.mode}: max |diff| {r.diff:.3g}" for r in rows if r.passed is False]
    elapsed = time.perf_counter() - started
    console.print(f"done in {elapsed:.0f} s" + (f"; [bold red]{len(failures)} agreement check(s) failed[/]"
                                                if failures else "; every asserted agreement holds"))
    for f in failures:
        console.print(f"  FAIL {f}")
    if args.json is not None:
        write_json(args.json, {"machine": info | {"load_average_end": list(os.getloadavg())},
                               "settings": asdict(settings) | {"seeds": seeds, "quick": args.quick},
                               "rows": [_row_json(r) for r in rows],
                               "simulation": {"single": single, "batches": batches, "projected_s": projected,
                                              "projected_for": [sim_bench.PROJECTED_SEEDS, 3, 2]},
                               "failures": failures, "elapsed_s": elapsed})
        console.print(f"wrote {args.json}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
