"""Run a study: plan it, run the chunks that are missing on an executor, store each as it finishes, then
assemble runs.parquet, summary.csv, the figures and manifest.json.

The one code path of `fuzzy sweep` (a Dask cluster, chunk files in DIR) and `fuzzy compare` (in this
process, chunks in memory). The library reports progress through a callback and never prints.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

from fuzzyrules.errors import error
from fuzzyrules.study import manifest as manifests
from fuzzyrules.study.plan import Plan, make_plan
from fuzzyrules.study.runs import run_chunk
from fuzzyrules.study.spec import Spec
from fuzzyrules.study.store import FolderStore, MemoryStore, StudyError, write_atomic
from fuzzyrules.study.task import run_into


@dataclass
class Failure:
    """A run that raised or ended non-finite."""

    condition: str
    group: str
    scenario: str
    variant: str
    seed: int
    error: str


@dataclass
class Outcome:
    """What a study did: its plan, the chunks run now and before, the failures, the files written."""

    plan: Plan
    ran: int = 0  # chunks run by this call
    resumed: int = 0  # chunks found done
    failures: list[Failure] = field(default_factory=list)
    files: list[Path] = field(default_factory=list)
    runs: object = None  # the Arrow table of every run
    summary: list[dict] = field(default_factory=list)


class FailFast(StudyError):
    """--fail-fast: a run failed, and the study stopped."""


def _failures(rows) -> list[Failure]:
    return [Failure(r["condition"], r["group"], r["scenario"], r["variant"], r["seed"], r["error"])
            for r in rows if r["error"] is not None]


def _task(store, digest: str):
    """What runs a chunk: into a folder, the worker writes the chunk's file itself (`task.run_into`); into
    memory, its rows come back."""
    if isinstance(store, FolderStore):
        return partial(run_into, folder=str(store.folder.resolve()), digest=digest)
    return run_chunk


def execute(plan: Plan, store, executor, *, force: bool = False, fail_fast: bool = False,
            progress: Callable[[int, int], None] | None = None, digest: str | None = None) -> Outcome:
    """Run the plan's missing chunks on `executor`, each stored as it finishes; returns the outcome so far.

    `progress(runs done, runs in all)` is called once at the start (counting resumed chunks) and after each
    chunk. With `fail_fast`, the first failed run cancels the rest and raises `FailFast`.
    """
    digest = digest or manifests.digest(plan)
    store.prepare(digest, plan.chunk_size, force)
    done = store.done()
    todo = [c for c in plan.chunks if c.key not in done]
    outcome = Outcome(plan, resumed=len(plan.chunks) - len(todo))
    finished = plan.runs - sum(len(c.runs) for c in todo)
    if progress is not None:
        progress(finished, plan.runs)
    for chunk, result in executor.map(_task(store, digest), todo, [f"chunk-{digest[:10]}-{c.key}" for c in todo]):
        failed_rows = store.receive(chunk, result)
        outcome.ran += 1
        finished += len(chunk.runs)
        if progress is not None:
            progress(finished, plan.runs)
        if fail_fast and (failed := _failures(failed_rows)):
            executor.cancel()
            f = failed[0]
            raise FailFast([error(f"run failed: scenario {f.scenario}, variant {f.variant}, seed {f.seed} "
                                  f"({f.condition}): {f.error}",
                                  hint="the finished chunks are kept: the same command resumes")])
    return outcome


def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def sweep(plan: Plan, text: str, out: Path, executor, *, force: bool = False, fail_fast: bool = False,
          progress: Callable[[int, int], None] | None = None) -> Outcome:
    """The whole study (`make_plan`) into `out`: chunks under out/chunks/, then runs.parquet, summary.csv,
    differences.png, noise.png and manifest.json, each written atomically. Resumes what `out` holds of the
    same study."""
    from fuzzyrules.study import figures
    from fuzzyrules.study.summary import summarise, to_csv

    spec = plan.spec
    store = FolderStore(out)
    outcome = execute(plan, store, executor, force=force, fail_fast=fail_fast, progress=progress)
    keys = [c.key for c in plan.chunks]
    runs_path = store.assemble(keys)
    outcome.runs = store.runs(keys)
    failed = outcome.runs.filter(outcome.runs.column("error").is_valid()).to_pylist()
    outcome.failures = _failures(failed)
    s = spec.summary
    outcome.summary = summarise(outcome.runs, [v.name for v in plan.variants], spec.baseline_name,
                                level=s.level, resamples=s.resamples, seed=s.seed)
    files = {"summary.csv": to_csv(outcome.summary).encode(),
             "differences.png": figures.differences(outcome.summary, spec.baseline_name, s.level),
             "noise.png": figures.against_noise(outcome.summary, s.level)}
    digests = {name: _sha(data) for name, data in files.items()}
    digests["runs.parquet"] = manifests.file_digest(runs_path)
    manifest = manifests.manifest(plan, text, digests, len(failed))
    files["manifest.json"] = (json.dumps(manifest, indent=1) + "\n").encode()
    for name, data in files.items():
        write_atomic(out / name, data)
    outcome.files = [runs_path] + [out / name for name in files]
    return outcome


def in_memory(spec: Spec, text: str = "", *, chunk_size: int | None = None,
              progress: Callable[[int, int], None] | None = None):
    """The runs of a study, run in this process with the chunks in memory (`fuzzy compare`); an Arrow table.

    Without `chunk_size`, one chunk per condition, variant and batch group: one lockstep batch each.
    """
    from fuzzyrules.study.execute import InProcess

    plan = make_plan(spec, text, chunk_size or 10**9)
    store = MemoryStore()
    execute(plan, store, InProcess(), progress=progress, digest="memory")
    return store.runs([c.key for c in plan.chunks])
