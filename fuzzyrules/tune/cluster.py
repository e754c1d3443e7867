"""Closed-loop costs through the sweep engine: a generation as chunks on an executor of
`fuzzyrules.study.execute` (`Dask`: a local cluster or a running scheduler).

Each candidate's runs are cut as a sweep cuts a variant's: chunks of at most `CHUNK_SIZE` runs of one
condition and batch group, run by the sweep's task (`fuzzyrules.study.runs.run_chunk`), the candidate being
the chunk's variant. A chunk carries its candidate's text, which the worker writes to a file of its own, so
a worker needs no shared folder for the candidates (only the fixed file of the other role, e.g. the shipped
avoidance file, as a sweep's workers need their files). A run's result depends only on its scenario, seed,
condition and controller, so the costs are those of the in-process `ClosedLoop`, bit for bit.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from fuzzyrules.errors import FuzzyRulesError, error
from fuzzyrules.study.plan import CHUNK_SIZE, Chunk, Setup, Source
from fuzzyrules.tune.closed import ClosedLoop

_METRICS = ("time_to_capture", "min_clearance", "path_total", "final_distance", "collision", "success")


@dataclass(frozen=True)
class Task:
    """One chunk of one candidate: the candidate's text travels with it."""

    chunk: Chunk
    role: str
    text: str


def run_task(task: Task) -> list[dict]:
    """The rows of one chunk (`run_chunk`), its candidate written to a file of this worker's own."""
    from fuzzyrules.study.runs import run_chunk

    with tempfile.TemporaryDirectory(prefix="fuzzy-tune-") as folder:
        path = Path(folder) / "candidate.rules"
        path.write_text(task.text, encoding="utf-8")
        v = task.chunk.variant
        return run_chunk(replace(task.chunk, variant=replace(v, rules={**v.rules, task.role: str(path)})))


class SweepLoop(ClosedLoop):
    """`ClosedLoop` whose generations run as sweep chunks on `executor` (already entered)."""

    def __init__(self, spec, training, executor, chunk_size: int = CHUNK_SIZE) -> None:
        super().__init__(spec, training)
        self.executor, self.chunk_size = executor, chunk_size
        self._sources = {j: Source(group=s.name, scenario=s) for j, (s, _) in enumerate(training.runs)}
        self._calls = 0

    def _tasks(self, candidates: Sequence) -> list[tuple[int, int, Task]]:
        """(candidate, index of its first run, task) of every chunk of the generation."""
        n = len(self.training.runs)
        out = []
        for k, c in enumerate(candidates):
            setup = Setup(f"candidate-{k}", k, self.spec.kind, None, 1.0, self.rules_update(""), {}, {})
            for ci, condition in enumerate(self.training.conditions):
                for group in self.groups():
                    for start in range(0, len(group), self.chunk_size):
                        part = group[start:start + self.chunk_size]
                        runs = tuple((j, None, self.training.runs[j][1]) for j in part)
                        chunk = Chunk(f"{k:05d}-{ci:04d}-{part[0]:06d}", ci, condition, setup,
                                      self.spec.closed_loop.preset, {j: self._sources[j] for j in part}, runs)
                        out.append((k, ci * n, Task(chunk, self.role, c.text)))
        return out

    def metrics(self, candidates: Sequence) -> list[list[dict]]:
        for c in candidates:
            if c.document.uses:
                raise FuzzyRulesError([error("a closed-loop tune of a file with 'use' is not supported yet",
                                             hint="put the used controllers into the tuned file")])
        self._calls += 1
        tasks = self._tasks(candidates)
        keys = [f"tune-{os.getpid()}-{id(self):x}-{self._calls}-{i:06d}" for i in range(len(tasks))]
        where = {task.chunk.key: (k, first) for k, first, task in tasks}
        out: list[list] = [[None] * self.runs for _ in candidates]
        for task, rows in self.executor.map(run_task, [t for _, _, t in tasks], keys):
            k, first = where[task.chunk.key]
            for (j, _, _), row in zip(task.chunk.runs, rows):
                if row["error"] is not None:
                    raise FuzzyRulesError([error(f"a run failed on the cluster: scenario {row['scenario']}, "
                                                 f"seed {row['seed']}: {row['error']}", code="tune")])
                out[k][first + j] = {m: row[m] for m in _METRICS}
        return out

