"""`fuzzy sweep`'s throughput with 1 and 2 workers, and the peak memory of a large study.

    python benchmarks/sweep.py                      # runs/s and robot-steps/s, 1 and 2 workers, the ratio
    python benchmarks/sweep.py --memory 10000       # peak RSS of a 10k-run sweep (client and workers)

The study: random layouts (`[[scenarios.random]]`), T1 and IT2, one seed, each run cut to `--t-max`
seconds (robot-steps = integration steps of 10 ms, summed over the runs). Each cluster is warmed up first
(its workers load the numba kernels from the cache), so the timed sweep measures running chunks, not
starting processes. The machine's load average is printed beside the figures: on a shared machine a
ratio below 2 says as much about the other processes as about the sweep.
"""

from __future__ import annotations

import argparse
import logging
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

SPEC = """name = "bench"
[[scenarios.random]]
count = {layouts}
first = {first}
[seeds]
count = 1
[variants.t1]
control = {{ t_max = {t_max} }}
[variants.it2]
type = "it2"
control = {{ t_max = {t_max} }}
"""


def _plan(folder: Path, layouts: int, t_max: float, chunk_size: int, first: int = 0):
    from fuzzyrules.study.plan import make_plan
    from fuzzyrules.study.spec import load_spec

    path = folder / f"spec-{layouts}-{first}.toml"
    path.write_text(SPEC.format(layouts=layouts, first=first, t_max=t_max))
    spec, text = load_spec(path)
    return make_plan(spec, text, chunk_size), text


def timed(workers: int, layouts: int, t_max: float, chunk_size: int) -> tuple[float, float, float]:
    """(seconds, runs/s, robot-steps/s) of one sweep on a warm local cluster of `workers` processes."""
    from distributed import LocalCluster

    from fuzzyrules.study.engine import sweep
    from fuzzyrules.study.execute import Dask

    with tempfile.TemporaryDirectory() as tmp, LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
            silence_logs=logging.CRITICAL) as cluster:
        folder = Path(tmp)
        warm, text = _plan(folder, 2 * workers, t_max, 2, first=10**6)  # every worker loads the kernels
        with Dask(scheduler=cluster.scheduler_address) as executor:
            sweep(warm, text, folder / "warm", executor)
            plan, text = _plan(folder, layouts, t_max, chunk_size)
            start = time.perf_counter()
            outcome = sweep(plan, text, folder / "out", executor)
            seconds = time.perf_counter() - start
        steps = sum(s or 0 for s in outcome.runs.column("steps").to_pylist())
        return seconds, plan.runs / seconds, steps / seconds


def memory(runs: int, workers: int, t_max: float, chunk_size: int) -> None:
    """Peak RSS of this process (the client: plan, chunk files, runs.parquet, summary, figures) and of the
    largest worker process, for a sweep of `runs` runs."""
    from fuzzyrules.study.engine import sweep
    from fuzzyrules.study.execute import Dask

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        plan, text = _plan(folder, runs // 2, t_max, chunk_size)
        start = time.perf_counter()
        with Dask(workers=workers, dashboard=False) as executor:
            sweep(plan, text, folder / "out", executor)
        seconds = time.perf_counter() - start
        size = (folder / "out" / "runs.parquet").stat().st_size
    me = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"{plan.runs} runs, {len(plan.chunks)} chunks of {chunk_size}, {workers} workers: {seconds:.0f} s; "
          f"peak RSS client {me:.0f} MB, largest worker {children:.0f} MB; runs.parquet {size / 1e6:.1f} MB")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--layouts", type=int, default=96, help="random layouts (x2 variants = runs)")
    parser.add_argument("--t-max", type=float, default=4.0, help="seconds simulated per run")
    parser.add_argument("--chunk-size", type=int, default=16)
    parser.add_argument("--memory", type=int, metavar="RUNS", help="measure the peak memory of a sweep of RUNS")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba-cache"))
    print(f"cpu: {os.cpu_count()} cores; load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    if args.memory:
        memory(args.memory, args.workers, args.t_max, max(args.chunk_size, 64))
        print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        return
    results = {}
    for workers in (1, 2):
        seconds, runs, steps = timed(workers, args.layouts, args.t_max, args.chunk_size)
        results[workers] = runs
        print(f"{workers} worker{'s' if workers > 1 else ' '}: {2 * args.layouts} runs in {seconds:6.1f} s: "
              f"{runs:7.2f} runs/s, {steps:10.0f} robot-steps/s  (load {os.getloadavg()[0]:.2f})")
    print(f"2 workers / 1 worker: {results[2] / results[1]:.2f}x (target 1.8x on an otherwise idle 2-core machine)")


if __name__ == "__main__":
    main()
