"""Objectives: a candidate file -> a cost; lower is better.

A candidate is the tuned text and its model, built and checked by `fuzzyrules.read_text`: one that fails
the checks (`--strict` ones when the start file passes them) is never evaluated, it costs `PENALTY`
(CMA-ES ranks candidates, so any cost above every real one would do). The costs of the valid ones come from an `Evaluator`, which sees a whole generation at once:

- `DataFit`: a CSV of inputs and target outputs; the cost is the mean over the output columns of the RMSE
  sqrt(mean (y - t)^2) or the MAE mean |y - t|, in the outputs' units.
- `ClosedLoop`: every candidate x training scenario x seed as ONE lockstep batch through
  `fuzzyrules.sim.loop.simulate` (a batch may mix controllers: robots are grouped by their rules file); the
  cost is the mean over runs of `Cost` (spec). The sweep engine (issue 16) will run the same batches on a
  Dask cluster behind the same `Evaluator` interface.
"""

from __future__ import annotations

import csv
import math
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from fuzzyrules.errors import FuzzyRulesError, Span, error
from fuzzyrules.tune.problem import Problem
from fuzzyrules.tune.spec import Cost, TuneSpec, TuneSpecError, located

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


# ---------------------------------------------------------------- closed loop


def run_cost(m: dict, t_max: float, cost: Cost) -> float:
    """The cost of one run's metrics (`Cost`)."""
    caught = m["time_to_capture"]
    gap = m["min_clearance"] if m["min_clearance"] is not None else 0.0
    return (cost.capture_time * (caught if caught is not None else t_max) + cost.path * m["path_total"]
            + cost.final_distance * m["final_distance"]
            + cost.collision * bool(m["collision"]) + cost.no_capture * (caught is None)
            + cost.clearance * max(0.0, cost.clearance_floor - gap))


def scenarios_of(spec: TuneSpec, spec_text: str, names: list[str], key: str) -> list:
    """The scenarios a closed-loop spec names (files beside the spec, or shipped names), shortened to t_max."""
    from fuzzyrules import shipped
    from fuzzyrules.sim.scenario import ScenarioError, load_scenario

    out, problems, sources = [], [], {spec.source: spec_text}
    for j, name in enumerate(names):
        path = spec.resolve(name)
        if not path.is_file():
            path = shipped.find("scenarios", name) or path
        try:
            s = load_scenario(path)
        except ScenarioError as e:
            if not e.sources:
                problems.append(located(spec_text, spec.source, ("closed_loop", key, j), e.diagnostics[0].message,
                                        "a path relative to the spec, or a shipped name (fuzzy scenario --list)"))
            else:
                problems += e.diagnostics
                sources.update(e.sources)
            continue
        t_max = spec.closed_loop.t_max
        if t_max is not None:
            s = s.model_copy(update={"control": s.control.model_copy(update={"t_max": t_max})})
        out.append(s)
    if problems:
        raise TuneSpecError(problems, sources)
    return out


class ClosedLoop:
    """Mean run cost over scenarios x seeds, a generation as one lockstep batch (module docstring)."""

    def __init__(self, spec: TuneSpec, scenarios: list, seeds: Sequence[int]) -> None:
        from fuzzyrules.sim.loop import Options

        loop = spec.closed_loop
        self.spec, self.scenarios, self.seeds, self.cost = spec, scenarios, list(seeds), loop.cost
        self.options = Options(kind=spec.kind, preset=loop.preset, sensor_noise=loop.sensor_noise,
                               target_noise=loop.target_noise, wheel_slip=loop.wheel_slip)
        self.role = loop.role
        self._dir = tempfile.TemporaryDirectory(prefix="fuzzy-tune-")
        self._loaded: dict[str, object] = {}
        self.runs = len(scenarios) * len(self.seeds)

    def _scenario(self, s, rules: Path):
        update = {self.role: str(rules)}
        update["attraction_controller" if self.role == "attraction" else "avoidance_system"] = self.spec.controller
        return s.model_copy(update={"rules": s.rules.model_copy(update=update)})

    def _other(self, scenario) -> Path:
        """The rules file of the role not tuned (the preset's avoidance file, as the loop picks it)."""
        from fuzzyrules.sim.loop import _avoidance_path

        if self.role == "attraction":
            return _avoidance_path(scenario, self.options.preset).resolve()
        return scenario.rules_path("attraction").resolve()

    def _fixed(self, path: Path):
        """The loaded file of the role not tuned, read once."""
        import fuzzyrules

        if str(path) not in self._loaded:
            self._loaded[str(path)] = fuzzyrules.load(path)
        return self._loaded[str(path)]

    def metrics(self, candidates: Sequence[Candidate]) -> list[list[dict]]:
        """Per candidate, the metrics of its runs (scenario-major, then seed)."""
        from fuzzyrules.sim.loop import simulate

        batch, seeds, documents = [], [], {}
        for k, c in enumerate(candidates):
            if c.document.uses:
                raise FuzzyRulesError([error("a closed-loop tune of a file with 'use' is not supported yet",
                                             hint="put the used controllers into the tuned file")])
            rules = (Path(self._dir.name) / f"candidate-{k}.rules").resolve()
            rules.write_text(c.text, encoding="utf-8")  # the file the runs name (and a sweep would ship)
            documents[str(rules)] = c.document  # ... already loaded and checked: not read again
            for s in self.scenarios:
                scenario = self._scenario(s, rules)
                batch += [scenario] * len(self.seeds)
                seeds += self.seeds
                other = self._other(scenario)
                documents.setdefault(str(other), self._fixed(other))
        if not batch:
            return []
        result = simulate(batch, seeds, self.options, documents=documents)
        return [result.metrics[k * self.runs:(k + 1) * self.runs] for k in range(len(candidates))]

    def _mean(self, runs: list[dict]) -> float:
        t_max = {s.name: s.control.t_max for s in self.scenarios}
        return float(np.mean([run_cost(m, t_max[m["scenario"]], self.cost) for m in runs]))

    def costs(self, candidates: Sequence[Candidate]) -> list[float]:
        return [self._mean(runs) for runs in self.metrics(candidates)]

    def summary(self, candidate: Candidate) -> dict:
        runs = self.metrics([candidate])[0]
        caught = [m["time_to_capture"] for m in runs if m["time_to_capture"] is not None]
        return {"runs": len(runs), "cost": self._mean(runs),
                "success_rate": float(np.mean([m["success"] for m in runs])),
                "collisions": int(sum(m["collision"] for m in runs)),
                "captured": len(caught), "mean_time_to_capture": float(np.mean(caught)) if caught else None,
                "min_clearance": min((m["min_clearance"] for m in runs if m["min_clearance"] is not None),
                                     default=None)}


def evaluators(spec: TuneSpec, spec_text: str, problem: Problem) -> tuple[Evaluator, Evaluator | None]:
    """The training and held-out evaluators of the spec (held out: None when a data spec names no file)."""
    if spec.data is not None:
        train = DataFit(spec, spec_text, problem)
        return train, (DataFit(spec, spec_text, problem, "heldout") if spec.data.heldout else None)
    loop = spec.closed_loop
    scenarios = scenarios_of(spec, spec_text, loop.scenarios, "scenarios")
    held = scenarios_of(spec, spec_text, loop.heldout_scenarios, "heldout_scenarios") \
        if loop.heldout_scenarios else scenarios
    seeds = range(loop.seeds.first, loop.seeds.first + loop.seeds.count)
    held_seeds = range(loop.heldout_seeds.first, loop.heldout_seeds.first + loop.heldout_seeds.count)
    overlap = set(seeds) & set(held_seeds)
    if overlap and not loop.heldout_scenarios:
        raise TuneSpecError([located(spec_text, spec.source, ("closed_loop", "heldout_seeds"),
                                     f"held-out seeds overlap the training seeds ({min(overlap)}, ...)",
                                     "held-out seeds are seeds the tuning never saw")], {spec.source: spec_text})
    return ClosedLoop(spec, scenarios, seeds), ClosedLoop(spec, held, held_seeds)


def generation_costs(problem: Problem, evaluator: Evaluator, zs: Sequence[np.ndarray]) -> list[float]:
    """Costs of a generation of coordinates: invalid candidates get `PENALTY`, the rest one evaluator call."""
    found = [candidate(problem, problem.values(z)) for z in zs]
    valid = [c for c in found if c is not None]
    costs = iter(evaluator.costs(valid))
    return [next(costs) if c is not None else PENALTY for c in found]
