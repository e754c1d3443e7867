"""Closed-loop costs: the tuned file drives the robot over a training set of runs; lower is better.

A training set is every point of the noise grids (`Condition`s, the sweep's) x runs (scenario, seed): the
named scenarios x seeds, then each `[[closed_loop.random]]` block's layouts (the sweep's generators) x
seeds, or one layout per seed with `per_seed`. The cost of a candidate is the mean over its runs of `Cost`
(spec). In this process, a generation is one lockstep batch per condition (and per group of scenarios that
can share a batch): every candidate x run, one controller per candidate; `fuzzyrules.tune.cluster` sends
the same runs through the sweep engine instead. Either way the costs are the same, bit for bit: a robot's
run depends only on its scenario, seed, condition and controller.
"""

from __future__ import annotations

import itertools
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fuzzyrules.errors import FuzzyRulesError, error
from fuzzyrules.tune.spec import Cost, TuneSpec, TuneSpecError, located


@dataclass(frozen=True)
class TrainingSet:
    """What every candidate runs: each condition x each (scenario, seed), in that order."""

    conditions: tuple  # of fuzzyrules.study.plan.Condition
    runs: tuple  # of (Scenario, seed)

    def __len__(self) -> int:
        return len(self.conditions) * len(self.runs)


def run_cost(m: dict, t_max: float, cost: Cost) -> float:
    """The cost of one run's metrics (`Cost`)."""
    caught = m["time_to_capture"]
    gap = m["min_clearance"] if m["min_clearance"] is not None else 0.0
    return (cost.capture_time * (caught if caught is not None else t_max) + cost.path * m["path_total"]
            + cost.final_distance * m["final_distance"]
            + cost.collision * bool(m["collision"]) + cost.no_capture * (caught is None)
            + cost.clearance * max(0.0, cost.clearance_floor - gap))


def _shorten(s, t_max: float | None):
    if t_max is None:
        return s
    return s.model_copy(update={"control": s.control.model_copy(update={"t_max": t_max})})


def scenarios_of(spec: TuneSpec, spec_text: str, names: list[str], key: str) -> list:
    """The scenarios a closed-loop spec names (files beside the spec, or shipped names), shortened to t_max."""
    from fuzzyrules.sim.scenario import ScenarioError, load_scenario

    out, problems, sources = [], [], {spec.source: spec_text}
    for j, name in enumerate(names):
        try:
            s = load_scenario(spec.locate(name, "scenarios"))
        except ScenarioError as e:
            if not e.sources:
                problems.append(located(spec_text, spec.source, ("closed_loop", key, j), e.diagnostics[0].message,
                                        "a path relative to the spec, or a shipped name (fuzzy scenario --list)"))
            else:
                problems += e.diagnostics
                sources.update(e.sources)
            continue
        out.append(_shorten(s, spec.closed_loop.t_max))
    if problems:
        raise TuneSpecError(problems, sources)
    return out


def _generated(spec: TuneSpec, spec_text: str, blocks, key: str, seeds: range) -> list[tuple]:
    """(scenario, seed) of every run of the `[[closed_loop.random]]` blocks, as a sweep plans them."""
    from fuzzyrules.sim.scenario import ScenarioError, load_scenario
    from fuzzyrules.study.plan import Source, layout

    runs, problems, sources = [], [], {spec.source: spec_text}
    for j, block in enumerate(blocks):
        try:
            base = load_scenario(spec.resolve(block.base)) if block.base else None
        except ScenarioError as e:
            problems += e.diagnostics or [located(spec_text, spec.source, ("closed_loop", key, j, "base"),
                                                  "no such scenario file: " + str(spec.resolve(block.base)))]
            sources.update(e.sources)
            continue
        layouts = () if block.per_seed else tuple(range(block.first, block.first + block.count))
        source = Source(group=block.name or block.generator, generator=block.generator, seeds=layouts,
                        per_seed=block.per_seed, base=base, ranges=block.ranges())
        built: dict[int, object] = {}
        try:
            for lay, seed in source.layouts(seeds):
                if lay not in built:
                    built[lay] = _shorten(layout(source, lay)[0], spec.closed_loop.t_max)
                runs.append((built[lay], seed))
        except (ValueError, RuntimeError) as e:  # a generator refusing its base (e.g. t_max too short)
            problems.append(located(spec_text, spec.source, ("closed_loop", key, j), str(e)))
    if problems:
        raise TuneSpecError(problems, sources)
    return runs


def training_set(spec: TuneSpec, spec_text: str, heldout: bool = False) -> TrainingSet:
    """The training runs of a closed-loop spec, or its held-out ones (whatever is not given: the training's)."""
    from fuzzyrules.study.plan import Condition

    loop = spec.closed_loop
    names, blocks, seeds, noise = loop.scenarios, loop.random, loop.seeds, loop.noise
    names_key, blocks_key = "scenarios", "random"  # where a problem is reported
    if heldout:
        if loop.heldout_scenarios is not None:
            names, names_key = loop.heldout_scenarios, "heldout_scenarios"
        if loop.heldout_random is not None:
            blocks, blocks_key = loop.heldout_random, "heldout_random"
        seeds, noise = loop.heldout_seeds, loop.heldout_noise or noise
    seeds = range(seeds.first, seeds.first + seeds.count)
    runs = [(s, seed) for s in scenarios_of(spec, spec_text, names, names_key) for seed in seeds]
    runs += _generated(spec, spec_text, blocks, blocks_key, seeds)
    grids = [noise.sensor or [loop.sensor_noise], noise.target or [loop.target_noise],
             noise.wheel_slip or [loop.wheel_slip]]
    return TrainingSet(tuple(Condition(*v) for v in itertools.product(*grids)), tuple(runs))


def refuse_uses(candidates: Sequence) -> None:
    """Candidates are written to a folder of their own, where a relative `use` would not resolve."""
    if any(c.document.uses for c in candidates):
        raise FuzzyRulesError([error("a closed-loop tune of a file with 'use' is not supported yet",
                                     hint="put the used controllers into the tuned file")])


class ClosedLoop:
    """Mean run cost over a training set, a generation in this process as lockstep batches (module docstring)."""

    def __init__(self, spec: TuneSpec, training: TrainingSet) -> None:
        loop = spec.closed_loop
        self.spec, self.training, self.cost, self.role = spec, training, loop.cost, loop.role
        self._dir = tempfile.TemporaryDirectory(prefix="fuzzy-tune-")
        self._loaded: dict[str, object] = {}
        self._groups: list[list[int]] | None = None
        self.runs = len(training)

    def options(self, condition):
        from fuzzyrules.sim.loop import Options

        return Options(kind=self.spec.kind, preset=self.spec.closed_loop.preset, sensor_noise=condition.sensor_noise,
                       target_noise=condition.target_noise, wheel_slip=condition.wheel_slip)

    def rules_update(self, rules: str) -> dict:
        """The scenario's [rules] keys that make the candidate file `rules` drive the robot."""
        return {self.role: rules,
                "attraction_controller" if self.role == "attraction" else "avoidance_system": self.spec.controller}

    def _scenario(self, s, rules: Path):
        return s.model_copy(update={"rules": s.rules.model_copy(update=self.rules_update(str(rules)))})

    def _other(self, scenario) -> Path:
        """The rules file of the role not tuned (the preset's avoidance file, as the loop picks it)."""
        from fuzzyrules.sim.loop import _avoidance_path

        if self.role == "attraction":
            return _avoidance_path(scenario, self.spec.closed_loop.preset).resolve()
        return scenario.rules_path("attraction").resolve()

    def _fixed(self, path: Path):
        """The loaded file of the role not tuned, read once."""
        import fuzzyrules

        if str(path) not in self._loaded:
            self._loaded[str(path)] = fuzzyrules.load(path)
        return self._loaded[str(path)]

    def groups(self) -> list[list[int]]:
        """Indices of the training runs that can share one lockstep batch (`sim.loop.SHARED`), in order."""
        from fuzzyrules.study.plan import _shared_key

        if self._groups is None:
            by_key: dict[str, list[int]] = {}
            for j, (s, _) in enumerate(self.training.runs):
                by_key.setdefault(_shared_key(s), []).append(j)
            self._groups = list(by_key.values())
        return self._groups

    def metrics(self, candidates: Sequence) -> list[list[dict]]:
        """Per candidate, the metrics of its runs (condition-major, then the training set's runs)."""
        from fuzzyrules.sim.loop import simulate

        refuse_uses(candidates)
        scenarios, documents = [], {}
        for k, c in enumerate(candidates):
            rules = (Path(self._dir.name) / f"candidate-{k}.rules").resolve()
            rules.write_text(c.text, encoding="utf-8")  # the file the runs name
            documents[str(rules)] = c.document  # ... already loaded and checked: not read again
            scenarios.append([self._scenario(s, rules) for s, _ in self.training.runs])
        out: list[list] = [[None] * self.runs for _ in candidates]
        n = len(self.training.runs)
        for ci, condition in enumerate(self.training.conditions):
            for group in self.groups():
                batch = [(k, j) for k in range(len(candidates)) for j in group]
                if not batch:
                    continue
                for s in {str(self._other(scenarios[k][j])) for k, j in batch}:
                    documents.setdefault(s, self._fixed(Path(s)))
                result = simulate([scenarios[k][j] for k, j in batch], [self.training.runs[j][1] for _, j in batch],
                                  self.options(condition), documents=documents)
                for (k, j), m in zip(batch, result.metrics):
                    out[k][ci * n + j] = m
        return out

    def mean(self, runs: list[dict]) -> float:
        t_max = [s.control.t_max for s, _ in self.training.runs] * len(self.training.conditions)
        return float(np.mean([run_cost(m, t, self.cost) for m, t in zip(runs, t_max)]))

    def costs(self, candidates: Sequence) -> list[float]:
        return [self.mean(runs) for runs in self.metrics(candidates)]

    def summary(self, candidate) -> dict:
        runs = self.metrics([candidate])[0]
        caught = [m["time_to_capture"] for m in runs if m["time_to_capture"] is not None]
        return {"runs": len(runs), "cost": self.mean(runs),
                "success_rate": float(np.mean([m["success"] for m in runs])),
                "collisions": int(sum(m["collision"] for m in runs)),
                "captured": len(caught), "mean_time_to_capture": float(np.mean(caught)) if caught else None,
                "min_clearance": min((m["min_clearance"] for m in runs if m["min_clearance"] is not None),
                                     default=None)}
