"""The compiled one-point path (`ControllerEvaluator.point`, scalar.py) and batches on threads (parallel.py).

`point` must give the batch path's numbers bit for bit, and its errors; a batch the same bits whatever the
thread count. The oracle is the batch path itself (its agreement with the exact reducer and with numpy is
tested elsewhere).
"""

from __future__ import annotations

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import _jit
from fuzzyrules.compile import numpy_exp, parallel
from fuzzyrules.compile.controller import COS_CHUNK
from fuzzyrules.errors import EvaluationError
from tests.conftest import CASES_DIR, RULES_DIR, ROOT

YARDSTICK = ROOT / "benchmarks" / "yardstick.rules"

# min t-norm, rule weights, three inputs, an input that extrapolates, a gap where no rule fires (default),
# trapezoids with shoulders and a scaled gaussian
MIXED = """
controller mixed {
    and min
    defuzzify cos
    reduce ekm
    when no rule fires: y = -1, z = 2
    input a in [0, 10] {
        lo = trapezoid(0, 0, 2, 4)    fou width x[0.8, 1.2]
        hi = triangle(6, 8, 10)       fou width x[0.8, 1.2]
    }
    input b in [-1, 1] {
        neg = gaussian(-1, 0.4, height: 0.9)  fou sigma [0.3, 0.5]
        pos = gaussian(1, 0.4)                fou sigma [0.3, 0.5]
    }
    input c in [0, 1] {
        outside extrapolate
        small = triangle(-1, 0, 1)    fou width x[0.9, 1.1]
        big = triangle(0, 1, 2)       fou width x[0.9, 1.1]
    }
    output y, z in [-5, 5] {
        n = -3 +- 0.5
        m = 0 +- 0.5
        p = [2, 3.5]
    }
    rules {
        if a is lo and b is neg and c is small then y is n, z is p with 0.5
        if a is lo and b is pos then y is m, z is m
        if a is hi and c is big then y is p, z is n
        if a is hi and b is neg and c is small then y is m with 0.25
    }
}
"""

needs_jit = pytest.mark.skipif(not _jit.ENABLED, reason="the compiled one-point path needs numba (FUZZYRULES_JIT=0)")


def _points(controller, n: int, seed: int, spill: float = 0.2) -> dict[str, np.ndarray]:
    """Uniform points reaching `spill` of each universe beyond both ends (clamped or extrapolated)."""
    rng = np.random.default_rng(seed)
    out = {}
    for v in controller.inputs:
        w = v.hi - v.lo
        x = rng.uniform(v.lo - spill * w, v.hi + spill * w, n)
        x[:4] = [v.lo, v.hi, -np.inf, np.inf]  # the bounds and beyond
        out[v.name] = x
    return out


def _same_as_batch(evaluator, controller, n=400, seed=0):
    x = _points(controller, n, seed)
    if any(v.outside == "extrapolate" for v in controller.inputs):  # +-inf extrapolated: nan memberships
        x = {k: np.where(np.isinf(v), 0.5, v) for k, v in x.items()}
    batch = evaluator.evaluate(x)
    single = np.array([evaluator.point(*(float(x[k][i]) for k in evaluator.inputs)) for i in range(n)])
    for o, name in enumerate(evaluator.outputs):
        assert np.array_equal(single[:, o], batch[name]), name  # bit for bit (nan never expected here)
    return x, batch


CASES = [(YARDSTICK, "yardstick_t1", "t1", None), (YARDSTICK, "yardstick_it2", "it2", "km"),
         (YARDSTICK, "yardstick_it2", "it2", "ekm"), (YARDSTICK, "yardstick_it2", "it2", "eiasc"),
         (YARDSTICK, "yardstick_it2", "it2", "exhaustive"), (RULES_DIR / "attraction.rules", "attraction", "t1", None),
         (RULES_DIR / "attraction.rules", "attraction", "it2", "km")]


@needs_jit
@pytest.mark.parametrize("path, name, kind, reducer", CASES)
def test_point_is_the_batch_bit_for_bit(path, name, kind, reducer):
    doc = fuzzyrules.load(path)
    evaluator = fuzzyrules.compile(doc, name, kind=kind, reducer=reducer)
    _same_as_batch(evaluator, doc.find(name))
    assert evaluator.point_unsupported is None  # the compiled path served these


@needs_jit
@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_point_min_weights_extrapolation_and_defaults(kind):
    doc = fuzzyrules.loads(MIXED)
    evaluator = fuzzyrules.compile(doc, "mixed", kind=kind)
    x, batch = _same_as_batch(evaluator, doc.find("mixed"), n=600, seed=1)
    assert evaluator.point_unsupported is None
    assert np.any(batch["y"] == -1) and np.any(batch["z"] == 2)  # some points fell in the gap: the defaults
    # evaluate of plain floats now takes the compiled path: the same values, as 0-d arrays
    got = evaluator.evaluate({"a": 3.0, "b": 0.25, "c": 1.5})
    want = evaluator.evaluate({"a": np.array([3.0]), "b": np.array([0.25]), "c": np.array([1.5])})
    assert all(got[k].shape == () and got[k] == want[k][0] for k in ("y", "z"))


@needs_jit
def test_point_hands_back_what_the_batch_path_explains():
    doc = fuzzyrules.load(YARDSTICK)
    evaluator = fuzzyrules.compile(doc, "yardstick_t1", kind="t1", clamp=False)
    assert evaluator.point(350.0, 0.0) == tuple(float(v) for v in evaluator.evaluate({"d": 350.0, "phi": 0.0}).values())
    with pytest.raises(EvaluationError, match="outside its universe"):
        evaluator.point(701.0, 0.0)
    with pytest.raises(EvaluationError, match="NaN"):
        evaluator.point(float("nan"), 0.0)
    with pytest.raises(EvaluationError, match="takes 2 values"):
        evaluator.point(1.0)
    assert evaluator.point(350, 0) == evaluator.point(350.0, 0.0)  # integers are numbers too
    gap = fuzzyrules.loads("controller g { input x in [0, 10] { a = triangle(0, 1, 2) } output y in [0, 1] "
                           "{ one = 1 } rules { if x is a then y is one } }")
    lonely = fuzzyrules.compile(gap, "g")
    assert lonely.point(1.0) == (1.0,)
    with pytest.raises(EvaluationError, match="no rule of controller 'g' fires"):
        lonely.point(5.0)


@pytest.mark.parametrize("path, name, why", [(CASES_DIR / "tipper.rules", "tipper", "defuzzify centroid")])
def test_point_falls_back_where_it_has_no_compiled_path(path, name, why):
    doc = fuzzyrules.load(path)
    evaluator = fuzzyrules.compile(doc, name)
    values = (3.0, 7.0)
    want = evaluator.evaluate(dict(zip(evaluator.inputs, values)))
    assert evaluator.point(*values) == tuple(float(want[k]) for k in evaluator.outputs)
    assert why in evaluator.point_unsupported or not _jit.ENABLED


@needs_jit
def test_numpy_exp_loop_gives_numpy_bits():
    assert numpy_exp.available()
    x = -np.random.default_rng(5).uniform(0, 40, 1000).reshape(-1, 1)
    got = x.copy()
    numpy_exp.exp_inplace(got, 0, x.shape[0], np.empty(5, np.int64))
    assert np.array_equal(got, np.exp(x))


@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_batches_are_the_same_bits_whatever_the_thread_count(kind):
    doc = fuzzyrules.load(RULES_DIR / "attraction.rules")
    evaluator = fuzzyrules.compile(doc, "attraction", kind=kind)
    x = _points(doc.find("attraction"), 3 * COS_CHUNK + 17, 3)
    results = []
    for n in (1, 2, 3):
        evaluator.threads = n
        results.append(evaluator.evaluate_interval(x))
    for other in results[1:]:
        for name in evaluator.outputs:
            assert all(np.array_equal(a, b) for a, b in zip(results[0][name], other[name]))


def test_thread_settings(monkeypatch):
    monkeypatch.setenv("FUZZYRULES_THREADS", "3")
    assert parallel.threads() == 3
    monkeypatch.setenv("FUZZYRULES_THREADS", "zero")
    with pytest.raises(ValueError, match="FUZZYRULES_THREADS"):
        parallel.threads()
    monkeypatch.delenv("FUZZYRULES_THREADS")
    assert parallel.threads() == parallel.cores()
    parallel.set_threads(2)
    try:
        assert parallel.threads() == 2
        with pytest.raises(ValueError):
            parallel.set_threads(0)
    finally:
        parallel.set_threads(None)
    seen = []
    parallel.run_chunks(10, 3, lambda part: seen.append((part.start, part.stop)), 2)
    assert sorted(seen) == [(0, 3), (3, 6), (6, 9), (9, 10)]


@needs_jit
@pytest.mark.parametrize("path, name, kind, reducer", CASES + [(None, "mixed", "t1", None), (None, "mixed", "it2", None)])
def test_fused_batch_is_the_three_call_batch_bit_for_bit(path, name, kind, reducer):
    """The one-call chunks (fused.py), on 1, 2 and 3 threads, against the bank's pass + numpy's exp +
    `kernel.cos_from_literals` (the batch path before them, kept for controllers without a packed program)."""
    doc = fuzzyrules.load(path) if path is not None else fuzzyrules.loads(MIXED)
    fused_ev = fuzzyrules.compile(doc, name, kind=kind, reducer=reducer)
    plain = fuzzyrules.compile(doc, name, kind=kind, reducer=reducer)
    plain._packed = None  # no program: the three-call path
    x = _points(doc.find(name), 2 * COS_CHUNK + 999, 7)
    if any(v.outside == "extrapolate" for v in doc.find(name).inputs):
        x = {k: np.where(np.isinf(v), 0.5, v) for k, v in x.items()}
    want = plain.evaluate_interval(x)
    assert fused_ev._program() is not None
    for n in (1, 2, 3):
        fused_ev.threads = n
        got = fused_ev.evaluate_interval(x)
        for out in fused_ev.outputs:
            assert all(np.array_equal(a, b) for a, b in zip(got[out], want[out])), (n, out)


def test_shared_work_does_not_wait_for_a_helper_that_never_started():
    """run_shared returns once `finished()` holds, without waiting for helpers; a helper that starts late
    finds the work taken (here: the caller takes every ticket; the helpers are held until it has returned)."""
    import threading

    gate = threading.Event()
    tickets = iter(range(5))
    done: list[int] = []
    lock = threading.Lock()

    def work():
        if threading.current_thread() is not threading.main_thread():
            gate.wait()  # a helper that gets no core before the caller is done
        while True:
            with lock:
                t = next(tickets, None)
            if t is None:
                return
            done.append(t)

    parallel.run_shared(work, 3, lambda: len(done) == 5)
    assert sorted(done) == [0, 1, 2, 3, 4]
    gate.set()
