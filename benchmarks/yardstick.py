"""Case 5: the engine against the fixed speed yardsticks of ../shared/bench, side by side in one run.

The yardsticks are a plain-numpy and a pure-Python implementation of one benchmark controller, written for us
as `benchmarks/yardstick.rules` (`tests/test_yardstick_controller.py` holds the outputs equal). Rows: a batch
of 1e5 (ours on one thread and on every core; numpy's `it2_km` and `it2_cos` / `t1_wa` in chunks of 2048, as
the yardsticks' README says) and one point at a time (ours through `point` and through `evaluate` of floats;
the pure-Python `scalar_it2_cos` / `scalar_t1_wa`). Every yardstick row gives ours / its rate.
"""

from __future__ import annotations

import importlib
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import fuzzyrules
from benchmarks.cases import Row, Settings, agreement, one_point_calls
from benchmarks.timing import measure
from fuzzyrules.compile import parallel

ROOT = Path(__file__).resolve().parents[1]
RULES = ROOT / "benchmarks" / "yardstick.rules"
BENCH = ROOT.parent / "shared" / "bench"
CASE_IT2, CASE_T1 = "5 IT2 KM yardstick", "5 T1 WA yardstick"
YARD_CHUNK = 2048
TOL = (1e-12, 0.0)


def _reference():
    """The yardsticks' `ref_numpy` module, or None without ../shared/bench."""
    if not BENCH.is_dir():
        return None
    sys.path.insert(0, str(BENCH))
    try:
        return importlib.import_module("ref_numpy")
    finally:
        sys.path.remove(str(BENCH))


def _chunked(fn, d, phi):
    def run(k):
        out = np.empty((k, 2))
        for s in range(0, k, YARD_CHUNK):
            out[s:s + YARD_CHUNK] = fn(d[s:min(s + YARD_CHUNK, k)], phi[s:min(s + YARD_CHUNK, k)])
        return {"VR": out[:, 0], "VL": out[:, 1]}
    return run


def _calls(fn, pts):
    """`run(k)`: fn(a, b) on the first k points, each result dropped as a control loop drops it. Keeping
    every result (a list of k tuples) made the cyclic garbage collector run over the growing list, the same
    few hundred nanoseconds a call for every engine: measured at load 4.5, 8.0x interleaved with the list,
    9.8x with the collector off, 10.6x dropping the results (T1 `point()` / `scalar_t1_wa`)."""
    def run(k):
        for a, b in pts[:k]:
            fn(a, b)
    return run


def _points_loop(fn, d, phi, cfg: Settings):
    """(timing, outputs) of `fn(d, phi)` -> (VR, VL) on one point at a time, the floats made beforehand; the
    outputs (for the agreement check) from one more, untimed pass."""
    pts = [(float(a), float(b)) for a, b in zip(d, phi)]
    timing, _ = measure(_calls(fn, pts), len(pts), cfg.repeats, cfg.budget)
    out = np.array([fn(a, b) for a, b in pts[:timing.points]])
    return timing, {"VR": out[:, 0], "VL": out[:, 1]}


def paired_ratio(ours, theirs, rounds: int = 15, budget: float = 0.05, limit: int = 50_000) -> float:
    """Median over `rounds` of (our rate / their rate), each round timing ours then theirs for about `budget`
    seconds each: interleaved, so that a machine whose load swings between rows still compares like with like.
    `ours(k)` and `theirs(k)` evaluate k <= `limit` points."""
    def rate(run, k):
        start = time.perf_counter()
        run(k)
        return k / (time.perf_counter() - start)

    ks = []
    for run in (ours, theirs):  # calibrate k to the budget once, on a warm run
        k = 8
        while k / rate(run, k) < budget / 2 and 2 * k <= limit:
            k *= 2
        ks.append(k)
    return statistics.median(rate(ours, ks[0]) / rate(theirs, ks[1]) for _ in range(rounds))


def yardstick_case(cfg: Settings) -> list[Row]:
    """IT2 KM and T1 weighted average on the yardstick controller: ours, numpy's, pure Python's."""
    ref = _reference()
    if ref is None:
        return [Row(CASE_IT2, "yardsticks", "-", note=f"skipped: {BENCH} not found")]
    import system as yard  # the yardsticks' controller data (on sys.path while ref_numpy imported it)

    d, phi = yard.sample_points(cfg.batch, cfg.seed)
    x = {"d": d, "phi": phi}
    doc = fuzzyrules.load(RULES)
    rows: list[Row] = []
    for case, name, kind, batch_refs, scalar_ref in (
            (CASE_IT2, "yardstick_it2", "it2", (("numpy it2_km", ref.it2_km), ("numpy it2_cos (exact)", ref.it2_cos)),
             ("pure Python scalar_it2_cos", ref.scalar_it2_cos)),
            (CASE_T1, "yardstick_t1", "t1", (("numpy t1_wa", ref.t1_wa),), ("pure Python scalar_t1_wa", ref.scalar_t1_wa))):
        ours = fuzzyrules.compile(doc, name, kind=kind, reducer="km" if kind == "it2" else None)
        ours.point(float(d[0]), float(phi[0]))  # compile (or load) the one-point path before the clock
        cores = parallel.cores()
        out = None
        for n in sorted({1, cores}):
            ours.threads = n
            timing, out = measure(lambda k: ours.evaluate({"d": d[:k], "phi": phi[:k]}), cfg.batch, cfg.repeats,
                                  cfg.budget, fixed=True)
            rows.append(Row(case, f"fuzzyrules {kind}, {n} thread{'s' * (n > 1)}", "batch", timing,
                            note="ours: evaluate() of the whole batch"))
        ours.threads = None
        for engine, fn in batch_refs:
            timing, got = measure(_chunked(fn, d, phi), cfg.batch, cfg.repeats, cfg.budget)
            row = Row(case, engine, "batch", timing, note=f"yardstick (../shared/bench), chunks of {YARD_CHUNK}")
            agreement(row, got, out, TOL)
            rows.append(row)
        t_point, got_point = _points_loop(ours.point, d, phi, cfg)
        t_eval, got_eval = one_point_calls(ours.evaluate, {"d": d[:20_000], "phi": phi[:20_000]}, cfg)
        for engine, timing, got in ((f"fuzzyrules {kind} point()", t_point, got_point),
                                    (f"fuzzyrules {kind} evaluate(floats)", t_eval, got_eval)):
            row = Row(case, engine, "single", timing, note="ours, one point per call")
            agreement(row, got, out, (0.0, 0.0))  # bit for bit against the batch
            rows.append(row)
        engine, fn = scalar_ref
        timing, got = _points_loop(fn, d, phi, cfg)
        row = Row(case, engine, "single", timing, note="yardstick (../shared/bench), one point per call")
        agreement(row, got, out, TOL)
        pts = [(float(a), float(b)) for a, b in zip(d[:50_000], phi[:50_000])]
        row.extra["paired_ratio"] = paired_ratio(_calls(ours.point, pts), _calls(fn, pts))
        rows.append(row)
        for engine, fn in batch_refs:
            ours.threads = 1
            one = paired_ratio(lambda k: ours.evaluate({"d": d[:k], "phi": phi[:k]}), _chunked(fn, d, phi), 9, 0.2,
                               cfg.batch)
            ours.threads = None
            every = paired_ratio(lambda k: ours.evaluate({"d": d[:k], "phi": phi[:k]}), _chunked(fn, d, phi), 9, 0.2,
                               cfg.batch)
            next(r for r in rows if r.engine == engine).extra["paired_ratio"] = (one, every)
    _ratios(rows)
    return rows


def _ratios(rows: list[Row]) -> None:
    """Each yardstick row's ratio: our best rate of the same mode (batch: every core; single: point()) / its."""
    for case in {r.case for r in rows}:
        mine = [r for r in rows if r.case == case and r.engine.startswith("fuzzyrules")]
        for r in rows:
            if r.case != case or r.engine.startswith("fuzzyrules") or r.timing is None:
                continue
            best = max((m for m in mine if m.mode == r.mode), key=lambda m: m.timing.rate)
            r.reference, r.ratio = best.engine, best.timing.rate / r.timing.rate


def summary(rows: list[Row]) -> list[str]:
    """One line per (our row, yardstick row) pair of a mode: the same-run ratios the targets are stated in."""
    lines = []
    for case in sorted({r.case for r in rows if r.timing is not None}):
        here = [r for r in rows if r.case == case and r.timing is not None]
        for mode in ("batch", "single"):
            yards = [r for r in here if r.mode == mode and not r.engine.startswith("fuzzyrules")]
            for mine in (r for r in here if r.mode == mode and r.engine.startswith("fuzzyrules")):
                parts = ", ".join(f"{mine.timing.rate / y.timing.rate:.1f}x {y.engine}" for y in yards)
                lines.append(f"{case}: {mine.engine}: {parts}")
        for y in (r for r in here if "paired_ratio" in r.extra):
            paired = y.extra["paired_ratio"]
            what = (f"1 thread {paired[0]:.1f}x, every core {paired[1]:.1f}x" if isinstance(paired, tuple)
                    else f"point() {paired:.1f}x")
            lines.append(f"{case}: interleaved (median of paired rounds) vs {y.engine}: {what}")
    return lines
