"""Tests of compiled hierarchical systems (`fuzzyrules.compile.system.SystemEvaluator`).

Expected values are computed by hand (arithmetic in the comments). Documents are read with `check=False`
since the checker is written concurrently.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import CompileError, EvaluationError

ROOT = Path(__file__).resolve().parents[2]
HIERARCHY = ROOT / "tests" / "cases" / "hierarchy.rules"


def load(text: str, path: str = "<test>"):
    loaded = fuzzyrules.read_text(text, path, check=False)
    errors = [d.message for d in loaded.diagnostics if d.severity == "error"]
    assert loaded.document is not None and not errors, errors
    return loaded.document


@pytest.fixture(scope="module")
def hierarchy():
    return load(HIERARCHY.read_text(), str(HIERARCHY))


# sensor: near = trapezoid(0, 0, 20, 50), far = trapezoid(20, 50, 100, 100),
#   danger = (.9 near + .1 far) / (near + far).
#   On [20, 50] near + far = 1, so danger = .1 + .8 near with near = (50 - d) / 30.
#   d <= 20: .9;  d >= 50: .1;  d = 35: near .5 -> .5;  d = 31.25: near .625 -> .6;  d = 44: near .2 -> .26.
# combine (min t-norm): low = trapezoid(0, 0, .3, .7), high = trapezoid(.3, .7, 1, 1);
#   turn = (-1 min(low a, high b) + 1 min(high a, low b)) / (sum of the four cell firings).
#   a = .6: low .25, high .75;  a = .5: low .5, high .5;  a = .26 or .1: low 1, high 0;
#   a = .9: low 0, high 1.
HIERARCHY_CASES = [
    # ir0     ir1     s0.danger  s1.danger  c.turn     cells (ll, lh, hl, hh) and turn
    (10.0,    80.0,   0.9,       0.1,       1.0),      # 0 0 1 0 -> 1
    (80.0,    10.0,   0.1,       0.9,       -1.0),     # 0 1 0 0 -> -1
    (35.0,    35.0,   0.5,       0.5,       0.0),      # .5 .5 .5 .5 -> (-.5 + .5) / 2
    (31.25,   44.0,   0.6,       0.26,      0.75),     # .25 0 .75 0 -> .75 / 1
    (44.0,    35.0,   0.26,      0.5,       -0.5),     # .5 .5 0 0 -> -.5 / 1
    (35.0,    31.25,  0.5,       0.6,       -1 / 6),   # .25 .5 .25 .5 -> (-.5 + .25) / 1.5
    (0.0,     100.0,  0.9,       0.1,       1.0),      # universe bounds
]


@pytest.mark.parametrize(("ir0", "ir1", "s0", "s1", "turn"), HIERARCHY_CASES)
def test_hierarchy_signals_by_hand(hierarchy, ir0, ir1, s0, s1, turn):
    ev = fuzzyrules.compile(hierarchy)  # the file's single system
    signals = ev.evaluate_signals({"ir0": ir0, "ir1": ir1})
    assert set(signals) == {"ir0", "ir1", "s0.danger", "s1.danger", "c.turn"}
    assert float(signals["ir0"]) == ir0 and float(signals["ir1"]) == ir1
    assert float(signals["s0.danger"]) == pytest.approx(s0, abs=1e-12)
    assert float(signals["s1.danger"]) == pytest.approx(s1, abs=1e-12)
    assert float(signals["c.turn"]) == pytest.approx(turn, abs=1e-12)
    out = ev.evaluate({"ir0": ir0, "ir1": ir1})
    assert set(out) == {"turn"}
    assert float(out["turn"]) == pytest.approx(turn, abs=1e-12)


def test_hierarchy_batch_by_hand(hierarchy):
    ev = fuzzyrules.compile(hierarchy, "pair")
    ir0 = np.array([[c[0] for c in HIERARCHY_CASES]]).reshape(1, -1)
    ir1 = np.array([[c[1] for c in HIERARCHY_CASES]]).reshape(1, -1)
    signals = ev.evaluate_signals({"ir0": ir0, "ir1": ir1})
    assert all(v.shape == ir0.shape for v in signals.values())
    np.testing.assert_allclose(signals["c.turn"][0], [c[4] for c in HIERARCHY_CASES], rtol=0, atol=1e-12)


def test_stacked_sensors_equal_the_sensor_alone(hierarchy):
    # the two sensor instances are evaluated as one stacked batch; each must equal the controller alone
    rng = np.random.default_rng(7)
    ir0, ir1 = rng.uniform(0, 100, 50), rng.uniform(0, 100, 50)
    signals = fuzzyrules.compile(hierarchy, "pair").evaluate_signals({"ir0": ir0, "ir1": ir1})
    sensor = fuzzyrules.compile(hierarchy, "sensor")
    assert np.array_equal(signals["s0.danger"], sensor.evaluate({"d": ir0})["danger"])
    assert np.array_equal(signals["s1.danger"], sensor.evaluate({"d": ir1})["danger"])
    combine = fuzzyrules.compile(hierarchy, "combine")
    expected = combine.evaluate({"a": signals["s0.danger"], "b": signals["s1.danger"]})["turn"]
    assert np.array_equal(signals["c.turn"], expected)


def test_system_explain(hierarchy):
    explained = fuzzyrules.compile(hierarchy, "pair").explain({"ir0": 31.25, "ir1": 44.0})
    assert list(explained) == ["s0", "s1", "c"]
    assert explained["s0"].inputs == {"d": 31.25}
    c = explained["c"]
    assert c.inputs["a"] == pytest.approx(0.6, abs=1e-12) and c.inputs["b"] == pytest.approx(0.26, abs=1e-12)
    np.testing.assert_allclose(c.memberships["a"]["low"], (0.25, 0.25), rtol=0, atol=1e-12)
    np.testing.assert_allclose(c.memberships["a"]["high"], (0.75, 0.75), rtol=0, atol=1e-12)
    assert c.outputs["turn"].y == pytest.approx(0.75, abs=1e-12)


def test_unknown_name_is_a_compile_error(hierarchy):
    with pytest.raises(CompileError) as info:
        fuzzyrules.compile(hierarchy, "piar")
    message = info.value.diagnostics[0].message
    assert "'piar'" in message and "pair" in message


def test_missing_system_input_is_an_error(hierarchy):
    with pytest.raises(EvaluationError) as info:
        fuzzyrules.compile(hierarchy, "pair").evaluate({"ir0": 1.0})
    assert "'ir1'" in info.value.diagnostics[0].message


# ---------------------------------------------------------------------------------- a 3-layer chain

CHAIN = """
# ident: lo + hi = 1 on [0, 1], so v = (0 lo + 1 hi) / 1 = u.
controller ident {
    input u in [0, 1] { lo = triangle(0, 0, 1)  hi = triangle(0, 1, 1) }
    output v in [0, 1] { zero = 0  one = 1 }
    rules {
        if u is lo then v is zero
        if u is hi then v is one
    }
}

# mix (product): firings (1-p)(1-q), (1-p)q, p(1-q), pq sum to 1,
# so m = .5 (p(1-q) + (1-p)q) + pq = (p + q) / 2.
controller mix {
    and product
    input p, q in [0, 1] { lo = triangle(0, 0, 1)  hi = triangle(0, 1, 1) }
    output m in [0, 1] { zero = 0  half = 0.5  one = 1 }
    rules {
        if p is lo and q is lo then m is zero
        if p is lo and q is hi then m is half
        if p is hi and q is lo then m is half
        if p is hi and q is hi then m is one
    }
}

system chain {
    input s in [0, 1]
    layer first  { a = ident(u <- s) }
    layer second { b = mix(p <- a.v, q <- 0.5) }
    layer third  { c = ident(u <- b.m) }
    output out <- c.v, mid <- b.m
}
"""

CHAIN_CASES = [
    # s       a.v     b.m = c.v = (s + .5) / 2
    (0.0,     0.0,    0.25),
    (0.2,     0.2,    0.35),
    (0.5,     0.5,    0.5),
    (1.0,     1.0,    0.75),
]


@pytest.mark.parametrize(("s", "a", "b"), CHAIN_CASES)
def test_three_layer_chain_with_a_constant_wire(s, a, b):
    ev = fuzzyrules.compile(load(CHAIN), "chain")
    signals = ev.evaluate_signals({"s": s})
    assert float(signals["a.v"]) == pytest.approx(a, abs=1e-12)
    assert float(signals["b.m"]) == pytest.approx(b, abs=1e-12)
    assert float(signals["c.v"]) == pytest.approx(b, abs=1e-12)
    out = ev.evaluate({"s": s})
    assert set(out) == {"out", "mid"}
    assert float(out["out"]) == pytest.approx(b, abs=1e-12)
    assert float(out["mid"]) == pytest.approx(b, abs=1e-12)


def test_chain_stages_follow_the_dependencies():
    ev = fuzzyrules.compile(load(CHAIN), "chain")
    assert [[i.name.name for i in stage] for stage in ev.stages] == [["a"], ["b"], ["c"]]


def test_chain_batch_shape():
    ev = fuzzyrules.compile(load(CHAIN), "chain")
    s = np.linspace(0, 1, 12).reshape(3, 4)
    out = ev.evaluate({"s": s})["out"]
    assert out.shape == (3, 4)
    np.testing.assert_allclose(out, (s + 0.5) / 2, rtol=0, atol=1e-12)
    assert ev.evaluate({"s": 0.3})["out"].shape == ()


def test_wiring_cycle_is_a_compile_error():
    text = CHAIN.replace("layer first  { a = ident(u <- s) }", "layer first  { a = ident(u <- c.v) }")
    with pytest.raises(CompileError) as info:
        fuzzyrules.compile(load(text), "chain")
    assert any("cycle" in d.message for d in info.value.diagnostics)


# ---------------------------------------------------------------------------------- IT2 systems

IT2_SENSORS = HIERARCHY.read_text().replace(
    "near = trapezoid(0, 0, 20, 50)", "near = trapezoid(0, 0, 20, 50) fou width x[0.8, 1.2]").replace(
    "far  = trapezoid(20, 50, 100, 100)", "far  = trapezoid(20, 50, 100, 100) fou width x[0.8, 1.2]").replace(
    "low = 0.1", "low = 0.1 +- 0.05").replace("high = 0.9", "high = 0.9 +- 0.05")


def test_it2_system_with_zero_fou_scale_is_exactly_t1():
    doc = load(IT2_SENSORS, "<it2 sensors>")
    ir0, ir1 = np.meshgrid(np.linspace(0, 100, 21), np.linspace(0, 100, 17), indexing="ij")
    t1 = fuzzyrules.compile(doc, "pair", kind="t1").evaluate_signals({"ir0": ir0, "ir1": ir1})
    for reducer in ("km", "ekm", "eiasc", "exhaustive"):
        it2 = fuzzyrules.compile(doc, "pair", kind="it2", fou_scale=0.0, reducer=reducer)
        got = it2.evaluate_signals({"ir0": ir0, "ir1": ir1})
        assert set(got) == set(t1)
        for name in t1:
            assert np.array_equal(got[name], t1[name]), (reducer, name)


def test_it2_system_by_hand():
    # width x[.8, 1.2] scales the slopes' extents (30) to 24 / 36:
    #   near: lower trapezoid(0, 0, 20, 44), upper trapezoid(0, 0, 20, 56)
    #   far:  lower trapezoid(26, 50, 100, 100), upper trapezoid(14, 50, 100, 100)
    # d = 30: near [14/24, 26/36] = [7/12, 13/18], far [4/24, 16/36] = [1/6, 4/9];
    #   low [.05, .15], high [.85, .95]
    #   y_l = (.05 4/9 + .85 7/12) / (4/9 + 7/12) = (18.65 / 36) / (37 / 36) = 18.65 / 37     (other vertices:
    #         .6722, .5452, .7000)
    #   y_r = (.15 1/6 + .95 13/18) / (1/6 + 13/18) = (12.8 / 18) / (16 / 18) = .8
    #         (other vertices: .6041, .7722, .6452)
    # d = 10: only near fires ([1, 1]): [.85, .95] -> .9.   T1 at d = 30: .1 + .8 (20 / 30).
    doc = load(IT2_SENSORS, "<it2 sensors>")
    t1 = fuzzyrules.compile(doc, "pair").evaluate_signals({"ir0": 30.0, "ir1": 10.0})
    it2 = fuzzyrules.compile(doc, "pair", kind="it2").evaluate_signals({"ir0": 30.0, "ir1": 10.0})
    assert float(t1["s0.danger"]) == pytest.approx(0.1 + 0.8 * 20 / 30, abs=1e-12)
    assert float(it2["s0.danger"]) == pytest.approx(0.5 * (18.65 / 37 + 0.8), abs=1e-12)
    assert float(it2["s1.danger"]) == pytest.approx(0.9, abs=1e-12)
    sensor = fuzzyrules.compile(doc, "sensor", kind="it2")
    lo, hi = sensor.evaluate_interval({"d": 30.0})["danger"]
    assert (float(lo), float(hi)) == (pytest.approx(18.65 / 37, abs=1e-12), pytest.approx(0.8, abs=1e-12))


def test_it2_system_mirror():
    # the two sensors are identical: swapping the inputs maps c.turn to its mirror (combine's table is
    # antisymmetric: turn(a, b) = -turn(b, a))
    doc = load(IT2_SENSORS, "<it2 sensors>")
    ev = fuzzyrules.compile(doc, "pair", kind="it2")
    ir0, ir1 = np.meshgrid(np.linspace(0, 100, 11), np.linspace(0, 100, 11), indexing="ij")
    here = ev.evaluate({"ir0": ir0, "ir1": ir1})["turn"]
    there = ev.evaluate({"ir0": ir1, "ir1": ir0})["turn"]
    np.testing.assert_allclose(here, -there, rtol=0, atol=1e-12)
