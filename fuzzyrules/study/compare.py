"""`fuzzy compare`: T1 against IT2 on the same scenarios and seeds, a preset of the study engine.

The comparison is a study with the variants T1 and IT2 (one pair per fou_scale), the noise grids of the
command line and one source per scenario ('random': one random layout per seed, drawn from that seed),
run by `fuzzyrules.study.engine.in_memory`: in this process, one lockstep batch per condition, variant and
batch group, nothing on disk. With one seed the report is the paper's Table 1; with many, paired
statistics (PAPER-NOTES 4.2): path length alone rewards late capture, so the reactive path, the capture
time and the clearance are compared beside it.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from fuzzyrules.sim.scenario import Scenario
from fuzzyrules.sim.stats import paired_summary, wilson_interval
from fuzzyrules.study.plan import Condition as Noise
from fuzzyrules.study.plan import conditions as noise_grid
from fuzzyrules.study.spec import Spec

COMPARED = ("path_total", "path_reactive", "path_deliberative", "time_to_capture", "min_clearance")
"""Metrics summarised per pair; lower is better for all but min_clearance."""


@dataclass(frozen=True)
class Condition:
    """One point of a sweep; None keeps the scenario's value."""

    sensor_noise: float | None = None
    target_noise: float | None = None
    wheel_slip: float | None = None
    fou_scale: float = 1.0

    def label(self) -> str:
        """`noise=25 fou=1`, naming only what was set."""
        parts = [f"{k}={v:g}" for k, v in (("noise", self.sensor_noise), ("target_noise", self.target_noise),
                                            ("slip", self.wheel_slip)) if v is not None]
        return " ".join(parts + [f"fou={self.fou_scale:g}"])


def conditions(noise=None, target_noise=None, wheel_slip=None, fou_scale=None) -> list[Condition]:
    """The full grid of the given sweeps (each a list of values, or None)."""
    grid = itertools.product(noise or [None], target_noise or [None], wheel_slip or [None], fou_scale or [1.0])
    return [Condition(*values) for values in grid]


@dataclass
class Report:
    """Every run's metrics, and per (scenario, condition) the paired summaries."""

    runs: list[dict] = field(default_factory=list)
    groups: list[dict] = field(default_factory=list)
    seeds: int = 0


def _grid(values) -> list | None:
    distinct = list(dict.fromkeys(values))
    return None if distinct == [None] else distinct


def preset_spec(scenarios: Sequence[Scenario | str], seeds: Sequence[int], sweep: Sequence[Condition],
                preset: str = "robust") -> Spec:
    """The study of a comparison: variants `t1@FOU` and `it2@FOU` for every fou_scale of the sweep."""
    seeds = list(seeds)
    if seeds != list(range(seeds[0], seeds[0] + len(seeds))):
        raise ValueError("a comparison's seeds are consecutive")
    files = [s.source for s in scenarios if s != "random"]
    random = [{"name": "random", "per_seed": True}] if "random" in scenarios else []
    variants = {f"{kind}@{f:g}": {"type": kind, "fou_scale": f} for f in dict.fromkeys(c.fou_scale for c in sweep)
                for kind in ("t1", "it2")}
    noise = {"sensor": _grid(c.sensor_noise for c in sweep), "target": _grid(c.target_noise for c in sweep),
             "wheel_slip": _grid(c.wheel_slip for c in sweep)}
    return Spec.model_validate({"name": "compare", "preset": preset, "scenarios": {"files": files, "random": random},
                                "variants": variants, "noise": {k: v for k, v in noise.items() if v},
                                "seeds": {"count": len(seeds), "first": seeds[0]}})


def compare(scenarios: Sequence[Scenario | str], seeds: Sequence[int], sweep: Sequence[Condition],
            progress: Callable[[int, int], None] | None = None, preset: str = "robust") -> Report:
    """Run T1 and IT2 on every scenario ('random': one random scenario per seed) and condition.

    Returns:
        The runs and, per scenario and condition, success rates and paired summaries of `COMPARED`.
        `progress` is called with (runs done, runs in all).
    """
    from fuzzyrules.study.engine import in_memory

    spec = preset_spec(scenarios, seeds, sweep, preset)
    table = in_memory(spec, progress=progress).to_pylist()
    names = [s if s == "random" else s.name for s in scenarios]
    by: dict[tuple, list[dict]] = {}
    for row in table:
        noise = (row["condition_index"], row["variant"].split("@")[1])
        by.setdefault((noise, row["group"], row["type"]), []).append(row)
    report = Report(seeds=len(seeds))
    grid = noise_grid(spec)
    for c in sweep:
        key = (grid.index(Noise(c.sensor_noise, c.target_noise, c.wheel_slip)), f"{c.fou_scale:g}")
        for name in names:
            pair = {kind: by[(key, name, kind)] for kind in ("t1", "it2")}
            for kind in ("t1", "it2"):
                report.runs += [{"group": name, "condition": c.label(), **_metrics(r)} for r in pair[kind]]
            report.groups.append(_group(name, c, pair["t1"], pair["it2"]))
    return report


_DROPPED = ("condition_index", "condition", "variant_index", "variant", "source_index", "group", "layout_seed",
            "feasible")


def _metrics(row: dict) -> dict:
    """A run as compare's runs.csv shows it: scenario, seed, type first."""
    first = {k: row[k] for k in ("scenario", "seed", "type")}
    return {**first, **{k: v for k, v in row.items() if k not in first and k not in _DROPPED}}


def _group(name: str, condition: Condition, t1: list[dict], it2: list[dict]) -> dict:
    """Success rates, and paired statistics over the seeds where both types succeeded."""
    n = len(t1)
    both = [(a, b) for a, b in zip(t1, it2) if a["success"] and b["success"]]
    out = {"scenario": name, "condition": condition.label(), "seeds": n, "pairs": len(both)}
    for kind, runs in (("t1", t1), ("it2", it2)):
        wins = sum(bool(m["success"]) for m in runs)
        out[f"success_{kind}"] = (wins, n, *wilson_interval(wins, n))
        out[f"collisions_{kind}"] = sum(bool(m["collision"]) for m in runs)
    for metric in COMPARED:
        a = [p[0][metric] for p in both]
        b = [p[1][metric] for p in both]
        out[metric] = paired_summary(a, b, lower_is_better=metric != "min_clearance") if both else None
        out[f"{metric}_values"] = (a, b)
    return out
