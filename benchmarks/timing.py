"""Timing (medians of repeats with `time.perf_counter`) and the machine's description."""

from __future__ import annotations

import importlib.metadata
import os
import platform
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Timing:
    """`points` evaluated per repeat, the median wall and process CPU times of the repeats [s], the rate.

    On a shared machine cpu_seconds / seconds well below 1 means the process waited for a core: its rate
    is then pessimistic.
    """

    points: int
    seconds: float
    repeats: int
    cpu_seconds: float = float("nan")

    @property
    def rate(self) -> float:
        """Evaluations per second."""
        return self.points / self.seconds


def measure(run: Callable[[int], object], available: int, repeats: int, budget: float,
            probe: int = 10, fixed: bool = False) -> tuple[Timing, object]:
    """Time `run(k)` (evaluates the first k of `available` points) and return its last result too.

    Unless `fixed` (then every repeat evaluates all `available` points), calibration calls on growing
    prefixes (also the warm-up) pick k, the points that one repeat of about `budget` seconds evaluates, at
    most `available`. A slow peer is thus timed on a prefix of the same points: its rate holds for the whole
    batch as long as its cost is linear in the points, as it is for loops over points and for large
    vectorised batches.
    """
    k = min(probe, available)
    while True:
        start = time.perf_counter()
        run(k)
        spent = time.perf_counter() - start
        if fixed or k == available or spent >= budget / 4:
            break
        k = min(available, k * max(2, int(budget / 4 / max(spent, 1e-9))))
    if not fixed:
        k = int(min(available, max(k, k * budget / max(spent, 1e-9))))
    else:
        k = available
    times, cpu, result = [], [], None
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        result = run(k)
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return Timing(k, statistics.median(times), repeats, statistics.median(cpu)), result


def cpu_model() -> str:
    """The CPU model name from /proc/cpuinfo (or the platform's processor string)."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def version(distribution: str) -> str | None:
    """The installed version of a distribution, or None."""
    try:
        return importlib.metadata.version(distribution)
    except importlib.metadata.PackageNotFoundError:
        return None


def machine_info() -> dict:
    """CPU, cores, load, python, numpy and every benchmarked library's version."""
    usable = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    blas = {k: os.environ[k] for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE", "OMP_NUM_THREADS") if k in os.environ}
    return {
        "cpu": cpu_model(), "cores": os.cpu_count(), "usable_cores": usable,
        "load_average": [round(x, 2) for x in os.getloadavg()] if hasattr(os, "getloadavg") else None,
        "python": platform.python_version(), "platform": platform.platform(), "numpy": np.__version__,
        "fuzzyrules": version("fuzzyrules"), "pyit2fls": version("pyit2fls"), "pyfuzzylite": version("pyfuzzylite"),
        "scikit-fuzzy": version("scikit-fuzzy"), "networkx": version("networkx"), "blas_environment": blas,
    }
