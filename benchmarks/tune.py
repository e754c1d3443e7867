"""Candidate evaluations per second of `fuzzy tune`, and the time of a closed-loop tune of 16 candidates x 40
generations x 32 training seeds estimated from them.

    python -m benchmarks.tune [--seeds 32] [--population 16] [--short 3] [--scenario fig14_circle_obstacles]
                              [--workers 2]

Data fit: a generation of the tipper (centres of `tip`, widths of `service`) against 100 rows; a candidate is
rewritten, loaded and checked (`fuzzy check --strict`), compiled and evaluated. Yardstick, in the same run:
the compiled tipper evaluating the same rows alone.

Closed loop: one generation of the attraction controller (centres of d, phi mirrored, VR; footprints)
= population x seeds robots in ONE lockstep batch (one controller per candidate), over a horizon shortened
to --short seconds. Yardstick, in the same run: the start controller alone on the seeds over the scenario's
whole horizon, which also gives the number of ticks a generation takes (the batch steps until its last
robot stops). Estimate: 40 generations x (seconds per tick of a generation) x (ticks of the yardstick),
plus the start's and the held-out evaluations; it is an estimate, under the load printed with it. With
--workers N, the same generation also through the sweep engine (`fuzzy tune --workers N`), and whether
its costs equal the in-process ones.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _machine() -> str:
    try:
        model = next(line.split(":", 1)[1].strip() for line in subprocess.run(
            ["lscpu"], capture_output=True, text=True).stdout.splitlines() if line.startswith("Model name"))
    except (OSError, StopIteration):
        model = platform.processor() or "unknown"
    return f"{model}, {os.cpu_count()} cores, load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}"


def _session(text: str, folder: Path):
    from fuzzyrules.tune.session import Session
    from fuzzyrules.tune.spec import loads_spec

    path = folder / "spec.toml"
    path.write_text(text)
    return Session(loads_spec(text, str(path)), text)


def _generation(session, population: int, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    lo, hi = session.problem.bounds.T
    start = session.problem.start
    return [np.clip(start + 0.2 * rng.standard_normal(len(start)) * (hi - lo) / 2, lo, hi) for _ in range(population)]


def data_fit(folder: Path, population: int) -> None:
    import fuzzyrules

    truth = fuzzyrules.compile(fuzzyrules.load(ROOT / "tests" / "cases" / "tipper.rules"), "tipper")
    rng = np.random.default_rng(0)
    service, food = rng.uniform(0, 10, 100), rng.uniform(0, 10, 100)
    tip = truth.evaluate({"service": service, "food": food})["tip"]
    (folder / "data.csv").write_text("service,food,tip\n" + "".join(
        f"{float(s)!r},{float(f)!r},{float(t)!r}\n" for s, f, t in zip(service, food, tip)))
    session = _session(f"""rules = "{ROOT / 'tests' / 'cases' / 'tipper.rules'}"
controller = "tipper"
[[centres]]
variables = ["tip"]
[[widths]]
variables = ["service"]
[data]
csv = "data.csv"
""", folder)
    zs = _generation(session, population)
    session.costs_of(zs)  # warm-up
    start = time.perf_counter()
    repeats = 3
    for _ in range(repeats):
        session.costs_of(zs)
    tune_rate = repeats * population / (time.perf_counter() - start)
    start, n = time.perf_counter(), 0
    while time.perf_counter() - start < 1.0:
        truth.evaluate({"service": service, "food": food})
        n += 1
    eval_rate = n / (time.perf_counter() - start)
    print(f"data fit (tipper, 100 rows): {tune_rate:.1f} candidates/s; the compiled controller alone: "
          f"{eval_rate:.0f} evaluations of the rows/s (ratio {eval_rate / tune_rate:.0f}: a candidate is "
          "rewritten, loaded, checked and compiled)")


def closed_loop(folder: Path, population: int, seeds: int, short: float, scenario: str, workers: int = 0) -> None:
    from fuzzyrules.sim.loop import Options, simulate

    spec = f"""rules = "{ROOT / 'rules' / 'attraction.rules'}"
controller = "attraction"
kind = "t1"
[[centres]]
variables = ["d"]
[[centres]]
variables = ["phi"]
mirror = 0.0
[[centres]]
variables = ["VR"]
[[fous]]
variables = ["d"]
tie = true
[closed_loop]
scenarios = ["{scenario}"]
seeds = {{ count = {seeds} }}
heldout_seeds = {{ count = {seeds}, first = 1000000 }}
"""
    full = _session(spec, folder)
    yard = full.train
    t0 = time.perf_counter()
    scenario_ = yard._scenario(yard.training.runs[0][0], Path(full.problem.path))  # the spec names one
    result = simulate([scenario_] * seeds, list(range(seeds)), Options(kind="t1"))
    yard_wall = time.perf_counter() - t0
    ticks = len(result.t)
    print(f"yardstick: the start controller alone, {seeds} seeds of {scenario} over its whole horizon "
          f"({ticks} ticks): {yard_wall:.1f} s, {seeds * ticks / yard_wall:.0f} robot-ticks/s")
    shortened = _session(spec.replace("[closed_loop]\n", f"[closed_loop]\nt_max = {short}\n"), folder)
    zs = _generation(shortened, population)
    t0 = time.perf_counter()
    shortened.costs_of(zs)
    wall = time.perf_counter() - t0
    short_ticks = int(np.ceil(short / scenario_.control.period)) + 1
    per_tick = wall / short_ticks
    print(f"closed loop: one generation of {population} candidates x {seeds} seeds = {population * seeds} robots in "
          f"one batch, {short:g} s ({short_ticks} ticks): {wall:.1f} s, {population / wall:.2f} candidates/s "
          f"at this horizon, {population * seeds * short_ticks / wall:.0f} robot-ticks/s")
    if workers:
        sweep_generation(shortened, zs, wall, workers)
    generation = per_tick * ticks
    extra = 3 * yard_wall  # the start's training cost, and the start and tuned on the held-out seeds
    total = 40 * generation + extra
    print(f"estimate: a generation over the whole horizon ~ {generation:.0f} s; 16 x 40 x {seeds} seeds: "
          f"~ {total / 60:.0f} min ({total:.0f} s) with the start and held-out evaluations; "
          f"{'within' if total < 900 else 'over'} the issue's 15 minutes")


def sweep_generation(session, zs, in_process: float, workers: int) -> None:
    """The same generation through the sweep engine on a local cluster of `workers` processes (the second
    call is timed: the first starts the workers' numba kernels and imports)."""
    from fuzzyrules.study.execute import Dask
    from fuzzyrules.tune.cluster import SweepLoop
    from fuzzyrules.tune.objective import candidate

    found = [candidate(session.problem, session.problem.values(z)) for z in zs]
    valid = [c for c in found if c is not None]
    with Dask(workers, dashboard=False) as executor:
        loop = SweepLoop(session.spec, session.train.training, executor)
        same = loop.costs(valid) == session.train.costs(valid)
        t0 = time.perf_counter()
        loop.costs(valid)
        wall = time.perf_counter() - t0
    print(f"on the sweep engine's executor, {workers} local workers (one slice of candidates each): {wall:.1f} s, "
          f"{len(valid) / wall:.2f} candidates/s; in process {in_process:.1f} s (ratio {in_process / wall:.2f}); "
          f"the same costs: {same}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--population", type=int, default=16)
    parser.add_argument("--seeds", type=int, default=32)
    parser.add_argument("--short", type=float, default=3.0, help="s: the horizon of the timed generation")
    parser.add_argument("--scenario", default="fig14_circle_obstacles")
    parser.add_argument("--skip-closed-loop", action="store_true")
    parser.add_argument("--workers", type=int, default=0, help="also time the generation on a local cluster")
    args = parser.parse_args()
    os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba-cache"))
    print(_machine())
    with tempfile.TemporaryDirectory() as tmp:
        data_fit(Path(tmp), args.population)
        if not args.skip_closed_loop:
            closed_loop(Path(tmp), args.population, args.seeds, args.short, args.scenario, args.workers)
    print(_machine())


if __name__ == "__main__":
    main()
