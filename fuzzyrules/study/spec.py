"""Study specs: the TOML file of `fuzzy sweep`, validated by pydantic, every problem located by key path and line.

A study is the product scenarios x noise conditions x variants x seeds, and it is paired: every variant
runs every (scenario, seed) of every condition, and a robot's noise is a pure function of its seed
(`fuzzyrules.sim.noise`), so the variants see the same draws. Every key is in README ("Sweep specs").
Paths are relative to the spec file.
"""

from __future__ import annotations

import glob as globbing
from pathlib import Path
from types import SimpleNamespace
from typing import Annotated, Literal

from pydantic import BeforeValidator, Field, ValidationError, create_model, model_serializer, model_validator

from fuzzyrules import shipped
from fuzzyrules.errors import Diagnostic, FuzzyRulesError, error, sort_diagnostics
from fuzzyrules.sim.families import FAMILIES
from fuzzyrules.sim.limits import LIMITS
from fuzzyrules.sim.scenario import (
    Control, NonNegative, Number, SlidingMode, _diagnostics, _Section, _where, parse_toml,
)

README = "Sweep specs"
REDUCERS = ("km", "ekm", "eiasc", "exhaustive")
GENERATORS = ("random", *FAMILIES)
"""`random`: `fuzzyrules.sim.generate.random_scenario`; a family name: `fuzzyrules.sim.families.layout`."""
MAX_RUNS = 100_000_000
"""Most runs of one study: far beyond a week of a cluster, far below where a plan would not fit in memory."""

Count = Annotated[int, Number, Field(ge=1, le=MAX_RUNS)]
Seed = Annotated[int, Number, Field(ge=0, lt=2**63)]


class SpecError(FuzzyRulesError):
    """A sweep spec is missing, not TOML, or not a valid study."""


def _overrides(model: type[_Section], name: str) -> type[_Section]:
    """`model` with every field optional (None: the scenario's value): what a variant may override."""
    fields = {k: (f.rebuild_annotation() | None, None) for k, f in model.model_fields.items()}
    return create_model(name, __base__=_Section, **fields)


ControlOverrides = _overrides(Control, "ControlOverrides")
SlidingModeOverrides = _overrides(SlidingMode, "SlidingModeOverrides")


def _limited(name: str):
    return Annotated[float, Number, Field(ge=0, le=LIMITS[name], allow_inf_nan=False)]


RANGES = ("obstacles", "obstacle_radius", "target_speed")
"""`[[scenarios.random]]` keys of generator `random`'s ranges."""
_Discs = Annotated[int, Number, Field(ge=0, le=50)]
_Radius = Annotated[float, Number, Field(gt=0, le=100, allow_inf_nan=False)]
_Speed = Annotated[float, Number, Field(gt=0, le=200, allow_inf_nan=False)]


class Random(_Section):
    """Generated scenarios: `count` layouts from generator seeds first, first + 1, ...; or with `per_seed`
    one layout per noise seed, drawn from that seed (as `fuzzy compare random`)."""

    name: str | None = None  # the group's name in the summary (default: the generator's)
    generator: Literal[GENERATORS] = "random"
    count: Count | None = None
    first: Seed = 0
    per_seed: bool = False
    base: str | None = None  # generator 'random' only: a scenario file giving everything not drawn
    # generator 'random' only: the ranges drawn from, [lo, hi] (default: fuzzyrules.sim.generate's)
    obstacles: tuple[_Discs, _Discs] | None = None  # how many discs
    obstacle_radius: tuple[_Radius, _Radius] | None = None  # mm
    target_speed: tuple[_Speed, _Speed] | None = None  # mm/s

    @model_serializer(mode="wrap")
    def _dump(self, handler):
        """Ranges not given are left out: a study's digest is the one it had before they existed."""
        return {k: v for k, v in handler(self).items() if k not in RANGES or v is not None}

    @model_validator(mode="after")
    def _count(self):
        if self.per_seed == (self.count is not None):
            raise ValueError("give either count (layouts from seeds first, first + 1, ...) or per_seed = true")
        if self.base is not None and self.generator != "random":
            raise ValueError("base is for generator 'random' only (the families build their own layouts)")
        for name, (lo, hi) in self.ranges():
            if self.generator != "random":
                raise ValueError(f"{name} is for generator 'random' only (the families draw their own)")
            if lo > hi:
                raise ValueError(f"{name}: expected [lo, hi] with lo <= hi, got [{lo:g}, {hi:g}]")
        return self

    def ranges(self) -> tuple[tuple[str, tuple], ...]:
        """(name, (lo, hi)) of the generator ranges given, for `random_scenario`'s keywords."""
        return tuple((k, tuple(getattr(self, k))) for k in RANGES if getattr(self, k) is not None)


def _listed(v):
    """One [scenarios.random] table or an array of them."""
    return [v] if isinstance(v, dict) else v


class Scenarios(_Section):
    """What the robots drive: scenario files, shipped names, globs, generated sets."""

    files: list[str] = []
    shipped: list[str] = []
    globs: list[str] = []
    random: Annotated[list[Random], BeforeValidator(_listed)] = []


class Variant(_Section):
    """One controller setup; every variant runs the same scenarios, conditions and seeds."""

    type: Literal["t1", "it2"] = "t1"
    reducer: Literal[REDUCERS] | None = None
    fou_scale: _limited("fou_scale") = 1.0
    attraction: str | None = None  # a .rules file (relative to the spec) or a shipped name
    avoidance: str | None = None
    attraction_controller: str | None = None
    avoidance_system: str | None = None
    control: ControlOverrides = ControlOverrides()
    sliding_mode: SlidingModeOverrides = SlidingModeOverrides()


class Noise(_Section):
    """Grids of the uncertainties; an absent grid keeps every scenario's own value."""

    sensor: list[_limited("sensor_noise")] | None = Field(None, min_length=1)  # IR sigma [raw counts]
    target: list[_limited("target_noise")] | None = Field(None, min_length=1)  # target measurement sigma [mm]
    wheel_slip: list[_limited("wheel_slip")] | None = Field(None, min_length=1)  # wheel-speed error sigma


class Seeds(_Section):
    """Noise seeds first .. first + count - 1, shared by every variant (the pairing)."""

    count: Count = 1
    first: Seed = 0


class Summary(_Section):
    """The statistics of summary.csv: percentile bootstrap (seeded: the same files every time)."""

    resamples: Annotated[int, Number, Field(ge=1, le=1_000_000)] = 2000
    level: Annotated[float, Number, Field(gt=0, lt=1)] = 0.95
    seed: Seed = 0


class Spec(_Section):
    """A whole study."""

    name: str = "study"
    description: str = ""
    preset: Literal["robust", "paper"] = "robust"
    baseline: str | None = None  # a variant's name (default: the first)
    scenarios: Scenarios
    variants: dict[str, Variant] = Field(min_length=1)
    noise: Noise = Noise()
    seeds: Seeds = Seeds()
    summary: Summary = Summary()
    source: str = Field(default="<spec>", exclude=True)

    @property
    def baseline_name(self) -> str:
        return self.baseline or next(iter(self.variants))

    def resolve(self, given: str) -> Path:
        """A path relative to the spec file."""
        return (Path(self.source).parent / given).resolve()


def _rules(spec: Spec, given: str) -> Path | None:
    """A variant's .rules file: beside the spec, else a shipped one."""
    local = spec.resolve(given)
    return local if local.is_file() else shipped.rules_file(given)


def scenario_paths(spec: Spec) -> list[Path]:
    """The scenario files of the study, in order: files, shipped names, then each glob's matches sorted."""
    out = [spec.resolve(f) for f in spec.scenarios.files]
    out += [shipped.scenario_file(name) for name in spec.scenarios.shipped]
    for pattern in spec.scenarios.globs:
        out += sorted(Path(p).resolve() for p in globbing.glob(str(spec.resolve(pattern))))
    return out


def rules_paths(spec: Spec, variant: Variant) -> dict[str, Path]:
    """The .rules files a variant names (attraction, avoidance), resolved."""
    return {which: _rules(spec, getattr(variant, which)) for which in ("attraction", "avoidance")
            if getattr(variant, which) is not None}


def _strings(v) -> list[str]:
    return [x for x in v if isinstance(x, str)] if isinstance(v, list) else []


def _text(v) -> str | None:
    return v if isinstance(v, str) else None


def _table(v) -> dict:
    return v if isinstance(v, dict) else {}


def _partial(data: dict, path: str, wrong: list[tuple[str, ...]]) -> SimpleNamespace:
    """What `_semantic` reads of a spec that failed validation, from its well-typed values only."""
    scenarios = _table(data.get("scenarios"))
    random = scenarios.get("random", [])
    random = [r for r in _listed(random) if isinstance(r, dict)] if isinstance(random, (list, dict)) else []
    variants = {name: SimpleNamespace(attraction=_text(_table(v).get("attraction")),
                                      avoidance=_text(_table(v).get("avoidance")))
                for name, v in _table(data.get("variants")).items()}
    variants_ok = not any(w[:1] == ("variants",) for w in wrong)  # a baseline is judged against good variants
    return SimpleNamespace(
        scenarios=SimpleNamespace(files=_strings(scenarios.get("files", [])),
                                  shipped=_strings(scenarios.get("shipped", [])),
                                  globs=_strings(scenarios.get("globs", [])),
                                  random=[SimpleNamespace(base=_text(r.get("base"))) for r in random]),
        baseline=_text(data.get("baseline")) if variants_ok else None,
        variants=variants, resolve=lambda given: (Path(path).parent / given).resolve())


def _semantic(spec: Spec, text: str, path: str) -> list[tuple[Diagnostic, tuple[str, ...]]]:
    """What pydantic cannot see: files that exist, names that refer to something.

    (diagnostic, key path) pairs: the key paths let a caller drop what pydantic already reported.
    """
    out = []

    def problem(message: str, loc: tuple, hint: str | None = None) -> None:
        d = error(message, _where(text, path, loc), hint, "spec")
        out.append((d, tuple(str(k) for k in loc)))

    for f in spec.scenarios.files:
        if not spec.resolve(f).is_file():
            problem(f"scenarios.files: no such scenario file: {spec.resolve(f)}", ("scenarios", "files"),
                    "paths are relative to the spec file")
    names = ", ".join(shipped.names("scenarios"))
    for name in spec.scenarios.shipped:
        if shipped.scenario_file(name) is None:
            problem(f"scenarios.shipped: no shipped scenario {name!r}", ("scenarios", "shipped"),
                    f"shipped scenarios: {names} (a unique prefix will do)")
    for pattern in spec.scenarios.globs:
        if not globbing.glob(str(spec.resolve(pattern))):
            problem(f"scenarios.globs: {pattern!r} matches no file", ("scenarios", "globs"),
                    "patterns are relative to the spec file")
    for k, block in enumerate(spec.scenarios.random):
        if block.base is not None and not spec.resolve(block.base).is_file():
            problem(f"scenarios.random[{k}].base: no such scenario file: {spec.resolve(block.base)}",
                    ("scenarios", "random", "base"))
    if not (spec.scenarios.files or spec.scenarios.shipped or spec.scenarios.globs or spec.scenarios.random):
        problem("scenarios: the study has no scenario", ("scenarios",),
                "give files, shipped names, globs or a [scenarios.random] table")
    if spec.baseline is not None and spec.baseline not in spec.variants:
        problem(f"baseline: no variant {spec.baseline!r}", ("baseline",), f"variants: {', '.join(spec.variants)}")
    for name, variant in spec.variants.items():
        for which in ("attraction", "avoidance"):
            given = getattr(variant, which)
            if given is not None and _rules(spec, given) is None:
                problem(f"variants.{name}.{which}: no such .rules file: {spec.resolve(given)}",
                        ("variants", name, which), "a path relative to the spec file, or a shipped name")
    return out


def loads_spec(text: str, path: str = "<spec>") -> Spec:
    """Parse and validate a spec; raises `SpecError` with every problem located."""
    data = parse_toml(text, path, SpecError)
    data.setdefault("name", Path(path).stem)
    try:
        spec = Spec.model_validate({**data, "source": path})
    except ValidationError as e:
        # all problems at once: the files and names that were given well are checked too
        wrong = [tuple(str(k) for k in err["loc"]) for err in e.errors()]
        late = [d for d, loc in _semantic(_partial(data, path, wrong), text, path)
                if not any(loc[:len(w)] == w or w[:len(loc)] == loc for w in wrong)]
        found = _diagnostics(e, text, path, README, "spec") + late
        raise SpecError(sort_diagnostics(found), {path: text}) from None
    problems = [d for d, _ in _semantic(spec, text, path)]
    if problems:
        raise SpecError(problems, {path: text})
    return spec


def load_spec(path: str | Path) -> tuple[Spec, str]:
    """Read and validate a spec file; returns the spec and its text (for the manifest)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SpecError([error(f"no such spec file: {p}")]) from None
    except (OSError, UnicodeDecodeError) as e:
        raise SpecError([error(f"cannot read {p}: {e}")]) from None
    return loads_spec(text, str(p)), text
