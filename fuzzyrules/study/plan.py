"""The plan of a study: its sources of scenarios, conditions and variants, and the chunks the runs go out in.

The runs are ordered conditions > variants > batch groups > sources > layouts > seeds, and a chunk is a
contiguous slice of at most `chunk_size` runs of one condition, variant and batch group (the scenarios of
one lockstep batch must share what `fuzzyrules.sim.loop.SHARED` names). Chunk keys sort in run order, so
the chunks concatenated in key order are the runs in order, whatever the chunk size. A run's result
depends only on its scenario, seed, condition and variant (the simulator's robots are independent and
their noise counter-based), so neither the chunking nor the worker that runs a chunk changes a bit of it.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass, field, replace

from pydantic import ValidationError

from fuzzyrules.errors import error
from fuzzyrules.sim.loop import SHARED
from fuzzyrules.sim.scenario import Rules, Scenario, _where, load_scenario
from fuzzyrules.study.spec import MAX_RUNS, Spec, SpecError, Variant, rules_paths, scenario_paths

CHUNK_SIZE = 128
"""Runs per chunk by default: batches large enough for the lockstep simulator to pay off, small enough that
a lost worker or a Ctrl-C costs little and that two cores share the work evenly. A lockstep tick costs
mostly per batch, not per robot: on the 2-core machine a 4-s run took 6.3 ms of CPU in chunks of 32,
3.7 ms in chunks of 128, 3.1 ms in chunks of 256 (30-s runs: 50, 28, 20 ms)."""


@dataclass(frozen=True)
class Condition:
    """One point of the noise grids; None keeps the scenario's value."""

    sensor_noise: float | None = None
    target_noise: float | None = None
    wheel_slip: float | None = None

    def label(self) -> str:
        """`noise=25 slip=0.05`, naming only what is set; `as given` when nothing is."""
        parts = [f"{k}={v:g}" for k, v in (("noise", self.sensor_noise), ("target_noise", self.target_noise),
                                            ("slip", self.wheel_slip)) if v is not None]
        return " ".join(parts) or "as given"


@dataclass(frozen=True)
class Source:
    """A scenario file, or a set of generated layouts (`generator` names `random` or a family)."""

    group: str
    scenario: Scenario | None = None
    generator: str | None = None
    seeds: tuple[int, ...] = ()  # the layouts' generator seeds; () with per_seed
    per_seed: bool = False
    base: Scenario | None = None
    ranges: tuple[tuple[str, tuple], ...] = ()  # generator 'random': (name, (lo, hi)) of the ranges given

    def layouts(self, seeds: range) -> list[tuple[int | None, int]]:
        """(layout seed or None for a file, noise seed) of every run of this source, in order."""
        if self.scenario is not None:
            return [(None, s) for s in seeds]
        if self.per_seed:
            return [(s, s) for s in seeds]
        return [(layout, s) for layout in self.seeds for s in seeds]


@dataclass(frozen=True)
class Setup:
    """A variant as the simulator takes it."""

    name: str
    index: int
    kind: str
    reducer: str | None
    fou_scale: float
    rules: dict[str, str]  # Rules field -> value (absolute paths, controller names)
    control: dict
    sliding_mode: dict


@dataclass(frozen=True)
class Chunk:
    """A slice of runs of one condition, variant and batch group: (source index, layout seed, noise seed)."""

    key: str
    condition_index: int
    condition: Condition
    variant: Setup
    preset: str
    sources: dict[int, Source]
    runs: tuple[tuple[int, int | None, int], ...]


@dataclass
class Plan:
    """Everything a study runs."""

    spec: Spec
    sources: list[Source]
    conditions: list[Condition]
    variants: list[Setup]
    seeds: range
    chunk_size: int = CHUNK_SIZE
    chunks: list[Chunk] = field(default_factory=list)
    files: list[str] = field(default_factory=list)  # every scenario and .rules file the study reads

    @property
    def runs(self) -> int:
        return sum(len(c.runs) for c in self.chunks)


def conditions(spec: Spec) -> list[Condition]:
    """The product of the noise grids (an absent grid: the scenarios' own value)."""
    n = spec.noise
    return [Condition(*v) for v in itertools.product(n.sensor or [None], n.target or [None], n.wheel_slip or [None])]


def _sources(spec: Spec) -> list[Source]:
    out = [Source(group=s.name, scenario=s) for s in map(load_scenario, scenario_paths(spec))]
    for block in spec.scenarios.random:
        base = load_scenario(spec.resolve(block.base)) if block.base else None
        seeds = () if block.per_seed else tuple(range(block.first, block.first + block.count))
        out.append(Source(group=block.name or block.generator, generator=block.generator, seeds=seeds,
                          per_seed=block.per_seed, base=base, ranges=block.ranges()))
    return out


def _setup(spec: Spec, name: str, index: int, v: Variant) -> Setup:
    rules = {which: str(path) for which, path in rules_paths(spec, v).items()}
    for key in ("attraction_controller", "avoidance_system"):
        if getattr(v, key) is not None:
            rules[key] = getattr(v, key)
    return Setup(name, index, v.type, v.reducer, v.fou_scale, rules, v.control.model_dump(exclude_none=True),
                 v.sliding_mode.model_dump(exclude_none=True))


def apply(s: Scenario, v: Setup) -> Scenario:
    """The scenario as variant `v` runs it: its .rules files and overrides (validated as a whole again)."""
    if not (v.rules or v.control or v.sliding_mode):
        return s
    data = s.model_dump()
    data["rules"] = Rules.model_validate({**data["rules"], **v.rules}).model_dump()
    data["control"] = {**data["control"], **v.control}
    data["sliding_mode"] = {**data["sliding_mode"], **v.sliding_mode}
    return Scenario.model_validate({**data, "source": s.source})


def layout(source: Source, seed: int | None) -> tuple[Scenario, bool | None]:
    """The scenario of one layout, and whether the planner found it feasible (families only)."""
    if source.scenario is not None:
        return source.scenario, None
    if source.generator == "random":
        from fuzzyrules.sim.generate import random_scenario

        return random_scenario(seed, base=source.base, **dict(source.ranges)), None
    from fuzzyrules.sim.families import layout as family_layout

    found = family_layout(source.generator, seed)
    return found.scenario, found.feasible


def _first(source: Source, seeds: range) -> Scenario:
    return layout(source, source.layouts(seeds)[0][0])[0]


def _shared_key(s: Scenario) -> str:
    robot = (s.robot.wheel_base, s.robot.radius, s.robot.wheel_max)
    return json.dumps([s.model_dump(include=set(SHARED)), robot], sort_keys=True, default=str)


def make_plan(spec: Spec, text: str = "", chunk_size: int = CHUNK_SIZE) -> Plan:
    """Resolve the spec's sources and variants and cut the runs into chunks.

    A variant's overrides are checked against every source here (e.g. d_off below d_on), so that a bad
    spec is refused before any run; a generated set is checked on its first layout (the rest share
    everything but the world and the target).
    """
    if chunk_size < 1:
        raise ValueError(f"expected chunk_size >= 1, but got {chunk_size}")
    seeds = range(spec.seeds.first, spec.seeds.first + spec.seeds.count)
    sources = _sources(spec)
    variants = [_setup(spec, name, k, v) for k, (name, v) in enumerate(spec.variants.items())]
    problems, firsts = [], []
    for k, source in enumerate(sources):
        try:
            firsts.append(_first(source, seeds))
        except (ValueError, RuntimeError) as e:  # a generator refusing its base (e.g. t_max too short)
            block = k - (len(sources) - len(spec.scenarios.random))
            problems.append(error(f"scenarios.random[{block}]: {e}", _where(text, spec.source, ("scenarios", "random")),
                                  code="spec"))
    if problems:
        raise SpecError(problems, {spec.source: text})
    groups: list[dict[str, list[int]]] = []  # per variant: batch key -> source indices
    for v in variants:
        by_key: dict[str, list[int]] = {}
        for k, first in enumerate(firsts):
            try:
                by_key.setdefault(_shared_key(apply(first, v)), []).append(k)
            except ValidationError as e:
                detail = "; ".join(str(p["msg"]).removeprefix("Value error, ") for p in e.errors())
                part = tuple(str(x) for x in e.errors()[0]["loc"][:1])  # control, sliding_mode
                problems.append(error(f"variants.{v.name}: with scenario {first.name!r}: {detail}",
                                      _where(text, spec.source, ("variants", v.name, *part)), code="spec"))
        groups.append(by_key)
    if problems:
        raise SpecError(problems, {spec.source: text})
    names = [s.group for s in sources]
    if len(set(names)) < len(names):
        twice = sorted({n for n in names if names.count(n) > 1})
        raise SpecError([error(f"scenarios: two sources are named {', '.join(map(repr, twice))}",
                               _where(text, spec.source, ("scenarios",)),
                               "the summary groups runs by this name: name each [scenarios.random] table",
                               "spec")], {spec.source: text})
    plan = Plan(spec, sources, conditions(spec), variants, seeds, chunk_size)
    total = len(plan.conditions) * len(variants) * sum(len(s.layouts(seeds)) for s in sources)
    if total > MAX_RUNS:
        raise SpecError([error(f"the study has {total:,} runs: at most {MAX_RUNS:,}",
                               _where(text, spec.source, ("seeds",)), code="spec")], {spec.source: text})
    # what a chunk carries to its worker: a source without its list of layout seeds (the chunk's runs name
    # their own), else every chunk of a 100k-run study would carry all 50k seeds (150 kB, 780 times)
    carried = [replace(source, seeds=()) for source in sources]
    for c, condition in enumerate(plan.conditions):
        for v in variants:
            runs = [(k, lay, s) for members in groups[v.index].values() for k in members
                    for lay, s in sources[k].layouts(seeds)]
            starts = [0]  # a chunk never straddles two batch groups
            for members in groups[v.index].values():
                starts.append(starts[-1] + sum(len(sources[k].layouts(seeds)) for k in members))
            n = 0
            for lo, hi in itertools.pairwise(starts):
                for start in range(lo, hi, chunk_size):
                    part = tuple(runs[start:min(start + chunk_size, hi)])
                    needed = {k: carried[k] for k in {r[0] for r in part}}
                    plan.chunks.append(Chunk(f"{c:04d}-{v.index:03d}-{n:06d}", c, condition, v, spec.preset,
                                             needed, part))
                    n += 1
    plan.files = sorted({s.scenario.source for s in sources if s.scenario is not None}
                        | {s.base.source for s in sources if s.base is not None}
                        | {str(p) for f in firsts for v in variants for p in _rules_files(apply(f, v), spec)})
    return plan


def _rules_files(s: Scenario, spec: Spec) -> list:
    from fuzzyrules.sim.loop import _avoidance_path

    return [s.rules_path("attraction"), _avoidance_path(s, spec.preset)]
