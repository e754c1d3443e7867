"""One chunk of a study through the lockstep batch simulator, as rows of `COLUMNS` (what runs.parquet holds).

`run_chunk` is the task the executors send out (in this process or to Dask workers). It never raises for
a run: when the batch fails, every run is retried alone, and a run that still raises, or ends with a
non-finite pose or path, is a row with its `error` and no metrics.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from fuzzyrules.sim.loop import Options, _avoidance_path, simulate
from fuzzyrules.study.plan import Chunk, apply, layout

COLUMNS: dict[str, str] = {
    # the run: what a researcher filters on
    "condition_index": "int32", "condition": "string", "sensor_noise": "float64", "target_noise": "float64",
    "wheel_slip": "float64", "variant_index": "int32", "variant": "string", "type": "string", "reducer": "string",
    "fou_scale": "float64", "source_index": "int32", "group": "string", "scenario": "string",
    "layout_seed": "int64", "feasible": "bool", "seed": "int64",
    # its outcome (sim/metrics.py)
    "outcome": "string", "success": "bool", "collision": "bool", "timeout": "bool",
    "path_total": "float64", "path_reactive": "float64", "path_deliberative": "float64",
    "time_to_track": "float64", "time_to_capture": "float64", "captured_while_moving": "bool",
    "time_to_finish": "float64", "time_of_collision": "float64", "min_clearance": "float64",
    "tracking_rmse": "float64", "tracking_error_after_settle": "float64", "mode_switches": "int32",
    "final_distance": "float64", "steps": "int64", "error": "string",
}
"""Column -> Arrow type of runs.parquet. Units: noise in raw IR counts, target noise and every path,
clearance and distance in mm, times in s, wheel slip a fraction; steps counts integration steps of dt."""

UNITS = {"sensor_noise": "raw counts", "target_noise": "mm", "wheel_slip": "fraction", "path_total": "mm",
         "path_reactive": "mm", "path_deliberative": "mm", "time_to_track": "s", "time_to_capture": "s",
         "time_to_finish": "s", "time_of_collision": "s", "min_clearance": "mm", "tracking_rmse": "mm",
         "tracking_error_after_settle": "mm", "final_distance": "mm", "steps": "dt steps"}

_METRICS = [k for k in list(COLUMNS)[list(COLUMNS).index("outcome"):] if k not in ("steps", "error")]


def _options(chunk: Chunk) -> Options:
    v, c = chunk.variant, chunk.condition
    return Options(kind=v.kind, fou_scale=v.fou_scale, reducer=v.reducer, sensor_noise=c.sensor_noise,
                   target_noise=c.target_noise, wheel_slip=c.wheel_slip, preset=chunk.preset)


def _head(chunk: Chunk, run: tuple, scenario, feasible) -> dict:
    k, layout_seed, seed = run
    c, v = chunk.condition, chunk.variant
    return {
        "condition_index": chunk.condition_index, "condition": c.label(),
        "sensor_noise": scenario.sensors.noise if c.sensor_noise is None else c.sensor_noise,
        "target_noise": scenario.target.measurement_noise if c.target_noise is None else c.target_noise,
        "wheel_slip": scenario.disturbances.wheel_slip if c.wheel_slip is None else c.wheel_slip,
        "variant_index": v.index, "variant": v.name, "type": v.kind, "reducer": v.reducer, "fou_scale": v.fou_scale,
        "source_index": k, "group": chunk.sources[k].group, "scenario": scenario.name,
        "layout_seed": layout_seed, "feasible": feasible, "seed": seed,
    }


def _row(head: dict, metrics: dict | None, result=None, i: int = 0, dt: float = 0.0, problem: str | None = None):
    row = {**head, **dict.fromkeys(_METRICS), "steps": None, "error": problem}
    if metrics is None:
        return row
    row.update({k: metrics[k] for k in _METRICS})
    row["steps"] = int(round(float(result.t_end[i]) / dt))
    pose = result.robot(i)["pose"]
    if not (np.isfinite(pose).all() and math.isfinite(metrics["path_total"])):
        return _row(head, None, problem="non-finite result: the pose or the path became NaN or inf")
    return row


def _describe(e: BaseException) -> str:
    diagnostics = getattr(e, "diagnostics", None)
    if diagnostics:
        return "; ".join(d.message for d in diagnostics)
    return f"{type(e).__name__}: {e}"


_LOADED: dict[str, tuple[dict[str, str], object]] = {}
"""This process's rules files: path -> (the text of every file it read, `use`d ones included; the Document)."""


def _document(path) -> object | None:
    """The checked Document of `path`, parsed once per process while none of its files changes; None when it
    does not load (the simulator then loads it itself and raises the located error for the run's row)."""
    from fuzzyrules.loader import _read_text, read

    key = str(path)
    if key in _LOADED:
        sources, document = _LOADED[key]
        if all((_read_text(Path(name))[0] or "").removeprefix("\ufeff") == text for name, text in sources.items()):
            return document
    loaded = read(path)
    if not loaded.ok:
        _LOADED.pop(key, None)
        return None
    _LOADED[key] = (loaded.sources, loaded.document)
    return loaded.document


def _batch(scenarios, seeds, options):
    # a worker runs many chunks of the same rules files: parse and check them once, not once a chunk
    documents = {}
    for s in scenarios:
        for path in (s.rules_path("attraction"), _avoidance_path(s, options.preset)):
            if str(path) not in documents and (document := _document(path)) is not None:
                documents[str(path)] = document
    result = simulate(scenarios, seeds, options, documents=documents)
    return result, scenarios[0].control.dt


def run_chunk(chunk: Chunk) -> list[dict]:
    """Simulate every run of the chunk in one lockstep batch; one row per run, in the chunk's order."""
    scenarios, heads, cache = [], [], {}
    for run in chunk.runs:
        k, layout_seed, _ = run
        if (k, layout_seed) not in cache:
            s, feasible = layout(chunk.sources[k], layout_seed)
            cache[(k, layout_seed)] = (apply(s, chunk.variant), feasible)
        s, feasible = cache[(k, layout_seed)]
        scenarios.append(s)
        heads.append(_head(chunk, run, s, feasible))
    seeds = [r[2] for r in chunk.runs]
    options = _options(chunk)
    try:
        result, dt = _batch(scenarios, seeds, options)
        return [_row(h, result.metrics[i], result, i, dt) for i, h in enumerate(heads)]
    except Exception:  # noqa: BLE001 - one bad run must not take the others down: retry each alone
        pass
    rows = []
    for s, seed, head in zip(scenarios, seeds, heads):
        try:
            result, dt = _batch([s], [seed], options)
            rows.append(_row(head, result.metrics[0], result, 0, dt))
        except Exception as e:  # noqa: BLE001 - reported in the run's row, with its scenario, variant, seed
            rows.append(_row(head, None, problem=_describe(e)))
    return rows
