"""Objectives: a candidate file -> a cost; lower is better.

A candidate is the tuned text and its model, built and checked by `fuzzyrules.read_text`: one that fails
the checks (`--strict` ones when the start file passes them) is never evaluated, it costs `PENALTY`
(CMA-ES ranks candidates, so any cost above every real one would do). The costs of the valid ones come
from an `Evaluator`, which sees a whole generation at once:

- `DataFit`: a CSV of inputs and target outputs; the cost is the mean over the output columns of the RMSE
  sqrt(mean (y - t)^2) or the MAE mean |y - t|, in the outputs' units.
- closed loop (`fuzzyrules.tune.closed`): every candidate x training run as lockstep batches in this
  process, or (`fuzzyrules.tune.cluster`) through the sweep engine on a Dask cluster; the cost is the mean
  over runs of `Cost` (spec).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from fuzzyrules.errors import Span, error
from fuzzyrules.tune.problem import Problem
from fuzzyrules.tune.spec import TuneSpec, TuneSpecError, located

PENALTY = 1e12
"""The cost of a candidate that fails `fuzzy check` (never evaluated)."""


@dataclass(frozen=True)
class Candidate:
    """A tuned file: its text and its checked model."""

    text: str
    document: object


class Evaluator(Protocol):
    """Costs of a generation of valid candidates (the sweep's Dask evaluator will be one)."""

    def costs(self, candidates: Sequence[Candidate]) -> list[float]: ...

    def summary(self, candidate: Candidate) -> dict: ...


def candidate(problem: Problem, values: dict[int, float]) -> Candidate | None:
    """The candidate of these values, None if its file fails the library's checks: `fuzzy check --strict`
    (warnings too: uncovered inputs, inputs where only upper MFs fire) when the start file passes it."""
    import fuzzyrules

    text = problem.render(values)
    loaded = fuzzyrules.read_text(text, problem.path)
    if not loaded.ok or (problem.strict and loaded.diagnostics):
        return None
    return Candidate(text, loaded.document)


# ---------------------------------------------------------------- data fitting


def read_csv(path: Path, spec_text: str, spec: TuneSpec, key: str) -> dict[str, np.ndarray]:
    """Columns of a CSV file with a header line; every other line numbers only."""
    try:
        with path.open(newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise TuneSpecError([located(spec_text, spec.source, ("data", key), f"cannot read {path}: "
                                     f"{e.strerror or e}")], {spec.source: spec_text}) from None
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if len(rows) < 2:
        raise TuneSpecError([error(f"expected a header line and at least one row of numbers in {path}",
                                   Span.point(str(path), 1, 1), code="csv")])
    header = [h.strip() for h in rows[0]]
    data = np.empty((len(rows) - 1, len(header)))
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise TuneSpecError([error(f"expected {len(header)} columns ({', '.join(header)}), got {len(row)}",
                                       Span.point(str(path), n, 1), code="csv")])
        for j, cell in enumerate(row):
            try:
                data[n - 2, j] = float(cell)
            except ValueError:
                raise TuneSpecError([error(f"column '{header[j]}': expected a number, got {cell.strip()!r}",
                                           Span.point(str(path), n, 1), code="csv")]) from None
    if not np.isfinite(data).all():
        raise TuneSpecError([error(f"{path}: every value must be a finite number", Span.point(str(path), 1, 1),
                                   code="csv")])
    return {h: data[:, j] for j, h in enumerate(header)}


class DataFit:
    """RMSE or MAE of the controller's outputs against a CSV's target columns."""

    def __init__(self, spec: TuneSpec, spec_text: str, problem: Problem, key: str = "csv") -> None:
        self.spec, self.kind, self.metric = spec, spec.kind, spec.data.metric
        entity = problem.document.find(spec.controller)
        path = spec.resolve(getattr(spec.data, key))
        columns = read_csv(path, spec_text, spec, key)
        inputs = [v.name for v in entity.inputs]
        outputs = [v.name for v in entity.outputs] if entity.kind == "controller" else [
            o.name for o in entity.outputs]
        missing = [n for n in inputs if n not in columns]
        targets = [n for n in outputs if n in columns]
        if missing or not targets:
            what = (f"no column for the input(s) {', '.join(missing)}" if missing else
                    f"no column for any output ({', '.join(outputs)})")
            raise TuneSpecError([located(spec_text, spec.source, ("data", key), f"{path}: {what}",
                                         f"the header names the inputs ({', '.join(inputs)}) and outputs")],
                                {spec.source: spec_text})
        self.inputs = {n: columns[n] for n in inputs}
        self.targets = {n: columns[n] for n in targets}
        self.rows = len(next(iter(columns.values())))

    def cost_of(self, document) -> float:
        import fuzzyrules

        evaluator = fuzzyrules.compile(document, self.spec.controller, kind=self.kind)
        y = evaluator.evaluate(self.inputs)
        errors = []
        for name, target in self.targets.items():
            e = np.asarray(y[name], dtype=float) - target
            errors.append(math.sqrt(float(np.mean(e * e))) if self.metric == "rmse" else float(np.mean(np.abs(e))))
        cost = float(np.mean(errors))
        return cost if math.isfinite(cost) else PENALTY

    def costs(self, candidates: Sequence[Candidate]) -> list[float]:
        return [self.cost_of(c.document) for c in candidates]

    def summary(self, candidate: Candidate) -> dict:
        return {"rows": self.rows, "metric": self.metric, "cost": self.cost_of(candidate.document)}


def evaluators(spec: TuneSpec, spec_text: str, problem: Problem, executor=None) -> tuple[Evaluator, Evaluator | None]:
    """The training and held-out evaluators of the spec (held out: None when a data spec names no file).
    A closed loop runs in this process, or through the sweep engine on `executor` (`fuzzyrules.study.execute`)."""
    if spec.data is not None:
        train = DataFit(spec, spec_text, problem)
        return train, (DataFit(spec, spec_text, problem, "heldout") if spec.data.heldout else None)
    from fuzzyrules.tune.closed import ClosedLoop, training_set

    loop = spec.closed_loop
    training, held = training_set(spec, spec_text), training_set(spec, spec_text, heldout=True)
    seeds = range(loop.seeds.first, loop.seeds.first + loop.seeds.count)
    held_seeds = range(loop.heldout_seeds.first, loop.heldout_seeds.first + loop.heldout_seeds.count)
    overlap = set(seeds) & set(held_seeds)
    if overlap and loop.heldout_scenarios is None and loop.heldout_random is None:
        raise TuneSpecError([located(spec_text, spec.source, ("closed_loop", "heldout_seeds"),
                                     f"held-out seeds overlap the training seeds ({min(overlap)}, ...)",
                                     "held-out seeds are seeds the tuning never saw")], {spec.source: spec_text})
    if executor is None:
        return ClosedLoop(spec, training), ClosedLoop(spec, held)
    from fuzzyrules.tune.cluster import SweepLoop

    return SweepLoop(spec, training, executor), SweepLoop(spec, held, executor)


def generation_costs(problem: Problem, evaluator: Evaluator, zs: Sequence[np.ndarray]) -> list[float]:
    """Costs of a generation of coordinates: invalid candidates get `PENALTY`, the rest one evaluator call."""
    found = [candidate(problem, problem.values(z)) for z in zs]
    valid = [c for c in found if c is not None]
    costs = iter(evaluator.costs(valid))
    return [next(costs) if c is not None else PENALTY for c in found]
