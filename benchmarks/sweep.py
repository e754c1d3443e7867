"""`fuzzy sweep`'s throughput with 1 and 2 workers, and the peak memory of a large study.

    python benchmarks/sweep.py                      # runs/s and robot-steps/s, 1 and 2 workers, the ratio
    python benchmarks/sweep.py --memory 10000       # peak RSS of a 10k-run sweep (client and workers)

The study: random layouts (`[[scenarios.random]]`), T1 and IT2, one seed, each run cut to `--t-max`
seconds (robot-steps = integration steps of 10 ms, summed over the runs). Each cluster is warmed up first
(its workers load the numba kernels from the cache), so the timed sweep measures running chunks, not
starting processes. The chunks' phase (first to last chunk) is what the workers share; the whole sweep adds
what the command does alone at the end (runs.parquet, summary, figures). The machine's load average is
printed beside the figures, and a yardstick is run in the same rounds: two plain processes running the
same chunks at once against one (no Dask): on a shared machine a ratio below 2 says as much about the
other processes as about the sweep, and the yardstick says how much.
"""

from __future__ import annotations

import argparse
import logging
import os
import resource
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba-cache"))

from fuzzyrules.study.plan import CHUNK_SIZE  # noqa: E402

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


def _cpu(executor) -> dict:
    """CPU seconds so far of this process (scheduler, nannies, client) and of each worker."""
    return {"client": time.process_time(), **executor.client.run(time.process_time)}


def _warm(t_max: float) -> None:
    """Run one small chunk of each variant here (a worker: its kernels loaded before the clock starts)."""
    from fuzzyrules.study.runs import run_chunk

    with tempfile.TemporaryDirectory() as tmp:
        warm, _ = _plan(Path(tmp), 2, t_max, 2, first=10**6)
    for chunk in warm.chunks:
        run_chunk(chunk)


def timed(workers: int, layouts: int, t_max: float, chunk_size: int) -> dict:
    """One sweep on a warm local cluster of `workers` processes, the one `fuzzy sweep` starts (`execute.Dask`).

    Times the chunks (from the first progress call to the last: what the workers share) and the whole
    sweep (plus assembling runs.parquet, the summary and the figures, which this process does alone after
    the last chunk), and the CPU seconds of this process and of the workers while the chunks ran.
    """
    from fuzzyrules.study.engine import sweep
    from fuzzyrules.study.execute import Dask

    with tempfile.TemporaryDirectory() as tmp, Dask(workers=workers, dashboard=False) as executor:
        folder = Path(tmp)
        executor.client.run(_warm, t_max)  # on every worker: each loads the T1 and the IT2 kernels
        plan, text = _plan(folder, layouts, t_max, chunk_size)
        marks: list[float] = []
        cpu: list[dict] = []

        def progress(done: int, total: int) -> None:
            if done in (0, total):
                cpu.append(_cpu(executor))
            marks.append(time.perf_counter())

        start = time.perf_counter()
        outcome = sweep(plan, text, folder / "out", executor, progress=progress)
        whole = time.perf_counter() - start
    chunks = marks[-1] - marks[0]
    steps = sum(s or 0 for s in outcome.runs.column("steps").to_pylist())
    used = {k: cpu[1][k] - cpu[0][k] for k in cpu[0]}
    return {"workers": workers, "runs": plan.runs, "chunks": len(plan.chunks), "chunk_seconds": chunks,
            "seconds": whole, "runs_per_s": plan.runs / chunks, "steps_per_s": steps / chunks,
            "whole_runs_per_s": plan.runs / whole, "client_cpu": used.pop("client"),
            "worker_cpu": sum(used.values()), "load": os.getloadavg()[0]}


def _copy(layouts: int, t_max: float, chunk_size: int, barrier, results) -> None:
    """One copy of the yardstick: every other chunk of the study (T1 and IT2 alike), run here in order."""
    from fuzzyrules.study.runs import run_chunk

    with tempfile.TemporaryDirectory() as tmp:
        plan, _ = _plan(Path(tmp), layouts, t_max, chunk_size)
    _warm(t_max)  # the kernels loaded, as in a warm worker
    barrier.wait()
    start, cpu = time.perf_counter(), time.process_time()
    for chunk in plan.chunks[::2]:
        run_chunk(chunk)
    results.put((start, time.perf_counter(), time.process_time() - cpu))


def ceiling(copies: int, layouts: int, t_max: float, chunk_size: int) -> dict:
    """The yardstick of the 2-worker ratio: `copies` plain processes (no Dask, no files) running the same
    chunks at once. 2 x (1 copy's time) / (2 copies' time) is what this machine gives two independent
    processes right now: 2.0 on two idle cores, less when other processes take CPU or the cores slow down
    together."""
    import multiprocessing

    ctx = multiprocessing.get_context("spawn")
    barrier, results = ctx.Barrier(copies), ctx.Queue()
    procs = [ctx.Process(target=_copy, args=(layouts, t_max, chunk_size, barrier, results)) for _ in range(copies)]
    for proc in procs:
        proc.start()
    got = [results.get() for _ in procs]
    for proc in procs:
        proc.join()
    return {"seconds": max(g[1] for g in got) - min(g[0] for g in got), "cpu": sum(g[2] for g in got),
            "load": os.getloadavg()[0]}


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
    parser.add_argument("--layouts", type=int, default=2048, help="random layouts (x2 variants = runs; in chunks "
                        "of 128: 32 chunks, enough that the last ones barely unbalance 2 workers)")
    parser.add_argument("--t-max", type=float, default=4.0, help="seconds simulated per run")
    parser.add_argument("--chunk-size", type=int, default=CHUNK_SIZE)
    parser.add_argument("--rounds", type=int, default=2, help="alternated 1-worker and 2-worker sweeps")
    parser.add_argument("--memory", type=int, metavar="RUNS", help="measure the peak memory of a sweep of RUNS")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    print(f"cpu: {os.cpu_count()} cores; load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    if args.memory:
        memory(args.memory, args.workers, args.t_max, args.chunk_size)
        print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        return
    results: dict[int, list[dict]] = {1: [], 2: []}
    machine: list[float] = []
    for _ in range(args.rounds):  # alternated, so that a change of the machine's load hits both
        one, two = (ceiling(n, args.layouts, args.t_max, args.chunk_size) for n in (1, 2))
        machine.append(2 * one["seconds"] / two["seconds"])
        print(f"yardstick, plain processes on every other chunk: 1 copy {one['seconds']:.1f} s ({one['cpu']:.1f} s "
              f"CPU), 2 copies at once {two['seconds']:.1f} s ({two['cpu']:.1f} s CPU): the machine gives two "
              f"processes {machine[-1]:.2f}x (load {two['load']:.2f})", flush=True)
        for workers in (1, 2):
            r = timed(workers, args.layouts, args.t_max, args.chunk_size)
            results[workers].append(r)
            print(f"{workers} worker{'s' if workers > 1 else ' '}: {r['runs']} runs in {r['chunks']} chunks: "
                  f"chunks {r['chunk_seconds']:6.1f} s, {r['runs_per_s']:7.2f} runs/s, {r['steps_per_s']:9.0f} "
                  f"robot-steps/s; whole sweep {r['seconds']:6.1f} s ({r['whole_runs_per_s']:.2f} runs/s); CPU "
                  f"while the chunks ran: workers {r['worker_cpu']:.1f} s, this process {r['client_cpu']:.2f} s "
                  f"(load {r['load']:.2f})", flush=True)
    chunk_ratios = [b["runs_per_s"] / a["runs_per_s"] for a, b in zip(results[1], results[2])]
    whole_ratios = [b["whole_runs_per_s"] / a["whole_runs_per_s"] for a, b in zip(results[1], results[2])]
    print(f"2 workers / 1 worker, runs/s while the chunks ran: {' '.join(f'{x:.2f}' for x in chunk_ratios)} "
          f"(median {statistics.median(chunk_ratios):.2f}x); whole sweep: {statistics.median(whole_ratios):.2f}x "
          "(target 1.8x on an otherwise idle 2-core machine)")
    print(f"the machine's own 2-process ratio in the same rounds: {' '.join(f'{x:.2f}' for x in machine)} "
          f"(median {statistics.median(machine):.2f}x); the sweep's share of it: "
          f"{statistics.median(chunk_ratios) / statistics.median(machine):.0%}")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")

if __name__ == "__main__":
    main()
