"""Closed-loop costs on the sweep engine's executors (`fuzzyrules.study.execute`: `Dask`, a local cluster or
a running scheduler; `InProcess`).

A generation is cut into as many tasks as the cluster has workers, each a contiguous slice of the
candidates, and each task is the in-process lockstep batch of its slice (`ClosedLoop.metrics`: every
candidate of the slice x every training run, one batch per noise level). Why not the sweep's own chunk
task (one variant per chunk of 32 runs)? A lockstep batch costs mostly per tick, not per robot: as
sweep chunks, a 16 x 32 generation took 3.3x as long on two workers as one batch of 512 in process
(`python -m benchmarks.tune --workers 2 --short 25`), so the slices stay as large as the workers allow. A task carries its candidates' texts, which the worker
reads itself, so workers need no shared folder for the candidates (only the fixed file of the other role,
e.g. the shipped avoidance file, as a sweep's workers need theirs). A run depends only on its scenario,
seed, condition and controller, so the costs are those of the in-process `ClosedLoop`, bit for bit.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

from fuzzyrules.tune.closed import ClosedLoop, TrainingSet, refuse_uses

_METRICS = ("time_to_capture", "min_clearance", "path_total", "final_distance", "collision", "success")
"""What the costs and summaries read of a run's metrics (all that travels back)."""


@dataclass(frozen=True)
class Task:
    """A slice of a generation: the spec, the training set and the candidates' texts."""

    spec: object
    training: TrainingSet
    texts: tuple[str, ...]
    first: int  # the index of the slice's first candidate in the generation


@dataclass(frozen=True)
class _Candidate:
    """A candidate read again on the worker (as `objective.Candidate`: its text and its model)."""

    text: str
    document: object


def run_task(task: Task) -> list[list[dict]]:
    """Per candidate of the slice, the metrics of its runs, as `ClosedLoop.metrics` gives them."""
    import fuzzyrules

    candidates = [_Candidate(text, fuzzyrules.read_text(text, f"candidate-{task.first + k}.rules").document)
                  for k, text in enumerate(task.texts)]
    runs = ClosedLoop(task.spec, task.training).metrics(candidates)
    return [[{m: r[m] for m in _METRICS} for r in rows] for rows in runs]


class SweepLoop(ClosedLoop):
    """`ClosedLoop` whose generations run as tasks on `executor` (already entered)."""

    def __init__(self, spec, training, executor, tasks: int | None = None) -> None:
        super().__init__(spec, training)
        self.executor, self.tasks = executor, tasks
        self._calls = 0

    def metrics(self, candidates: Sequence) -> list[list[dict]]:
        if not candidates:
            return []
        refuse_uses(candidates)  # here, before any task goes out
        self._calls += 1
        n = max(1, min(len(candidates), self.tasks or self.executor.workers or 1))
        bounds = [len(candidates) * i // n for i in range(n + 1)]
        tasks = [Task(self.spec, self.training, tuple(c.text for c in candidates[lo:hi]), lo)
                 for lo, hi in zip(bounds, bounds[1:]) if hi > lo]
        keys = [f"tune-{os.getpid()}-{id(self):x}-{self._calls}-{t.first:05d}" for t in tasks]
        out: list = [None] * len(candidates)
        for task, runs in self.executor.map(run_task, tasks, keys):
            out[task.first:task.first + len(runs)] = runs
        return out
