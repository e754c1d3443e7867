"""Numerical edge cases: each has one defined outcome (README, "Edge cases"), tested through the public API.

`fuzzyrules.loads` / `read_text`, `fuzzyrules.compile(doc, name, kind, clamp=...)` and `ev.evaluate` only:
the compiler's internals are free to change. Expected values are worked out by hand in the comments.
"""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import CompileError, EvaluationError

KINDS = ("t1", "it2")

TWO_RULES = """controller c {
    NO_FIRE
    input x in [0, 10] { lo = triangle(0, 0, 10)  hi = triangle(0, 10, 10) }
    output y in [0, 100] { a = 0 +- 5  b = 100 +- 5 }
    rules {
        if x is lo then y is a
        if x is hi then y is b
    }
}
"""


def compiled(text: str, kind: str = "t1", name: str = "c", **options):
    return fuzzyrules.compile(fuzzyrules.loads(text, "edge.rules"), name, kind, **options)


def y(ev, **inputs) -> np.ndarray:
    return ev.evaluate(inputs)["y"]


# ---------------------------------------------------------------- inputs: NaN, inf, outside the universe


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("clamp", [True, False])
def test_nan_input_is_an_error_with_or_without_clamping(kind, clamp):
    ev = compiled(TWO_RULES.replace("NO_FIRE", ""), kind, clamp=clamp)
    with pytest.raises(EvaluationError, match=r"input 'x' of 'c' is NaN \(first at row 2\)"):
        ev.evaluate({"x": np.array([1.0, 2.0, np.nan])})


@pytest.mark.parametrize("kind", KINDS)
def test_clamp_maps_inf_and_outside_values_to_the_universe_bounds(kind):
    ev = compiled(TWO_RULES.replace("NO_FIRE", ""), kind, clamp=True)
    x = np.array([-np.inf, -1e308, -1.0, 0.0, 10.0, 11.0, 1e308, np.inf])
    # at the bounds one rule fires fully: y = 0 at x <= 0, 100 at x >= 10
    np.testing.assert_array_equal(y(ev, x=x), [0, 0, 0, 0, 100, 100, 100, 100])


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("value", [np.inf, -np.inf, -1e-9, 10.000001, 1e308])
def test_without_clamp_inf_and_outside_values_are_errors(kind, value):
    ev = compiled(TWO_RULES.replace("NO_FIRE", ""), kind, clamp=False)
    with pytest.raises(EvaluationError, match=r"input 'x' of 'c' is .* at row 1, outside its universe \[0, 10\]"):
        ev.evaluate({"x": np.array([5.0, value])})
    assert y(ev, x=np.array([0.0, 10.0])).tolist() == [0.0, 100.0]  # the bounds themselves are inside


def test_clamping_applies_to_system_inputs_too():
    text = """controller p {
        input a in [0, 1] { l = triangle(0, 0, 1)  h = triangle(0, 1, 1) }
        output b in [0, 1] { z = 0  o = 1 }
        rules { if a is l then b is z  if a is h then b is o }
    }
    system s { input i in [0, 1]  layer one { c = p(a <- i) }  output o <- c.b }
    """
    doc = fuzzyrules.loads(text, "sys.rules")
    assert fuzzyrules.compile(doc, "s", "t1").evaluate({"i": np.array([-5.0, np.inf])})["o"].tolist() == [0, 1]
    with pytest.raises(EvaluationError, match="outside its universe"):
        fuzzyrules.compile(doc, "s", "t1", clamp=False).evaluate({"i": 2.0})
    with pytest.raises(EvaluationError, match="NaN"):
        fuzzyrules.compile(doc, "s", "t1").evaluate({"i": np.nan})


# ---------------------------------------------------------------- no rule fires, all rules fire equally

GAP = """controller c {
    NO_FIRE
    input x in [0, 10] { lo = triangle(0, 0, 4)  hi = triangle(6, 10, 10) }
    output y in [0, 100] { a = 0 +- 5  b = 100 +- 5 }
    rules {
        if x is lo then y is a
        if x is hi then y is b
    }
}
"""


@pytest.mark.parametrize("kind", KINDS)
def test_no_rule_fires_gives_the_default(kind):
    ev = compiled(GAP.replace("NO_FIRE", "when no rule fires: y = 42"), kind)
    # x = 5 lies in the gap (4, 6): the default; x = 2: only 'lo' fires -> a = 0
    assert y(ev, x=np.array([2.0, 5.0, 4.0, 6.0])).tolist() == [0.0, 42.0, 42.0, 42.0]


@pytest.mark.parametrize("kind", KINDS)
def test_no_rule_fires_is_an_error_without_a_default(kind):
    loaded = fuzzyrules.read_text(GAP.replace("NO_FIRE", ""), "gap.rules")
    assert loaded.ok  # the coverage hole is a warning, located at the controller
    [hole] = [d for d in loaded.diagnostics if d.code == "coverage"]
    assert hole.severity == "warning" and "no rule fires in controller 'c' for x=5" in hole.message
    ev = fuzzyrules.compile(loaded.document, "c", kind)
    assert y(ev, x=2.0) == 0.0
    with pytest.raises(EvaluationError, match="no rule of controller 'c' fires for output 'y' at x=5"):
        ev.evaluate({"x": np.array([2.0, 5.0])})


EQUAL = """controller c {
    input x in [0, 10] { all = trapezoid(0, 0, 10, 10) }
    output y in [0, 100] { a = 10 +- 4  b = 30 +- 2  c = 80 }
    rules {
        if x is all then y is a
        if x is all then y is b
        if x is all then y is c
    }
}
"""


def test_all_rules_firing_equally_average_their_consequents():
    x = np.linspace(0, 10, 11)
    # T1: every firing is 1: (10 + 30 + 80) / 3 = 40
    np.testing.assert_allclose(y(compiled(EQUAL, "t1"), x=x), 40.0, rtol=0, atol=1e-12)
    # IT2: every firing interval is [1, 1]: y_l = (6 + 28 + 80) / 3 = 38, y_r = (14 + 32 + 80) / 3 = 42
    it2 = compiled(EQUAL, "it2")
    y_l, y_r = it2.evaluate_interval({"x": x})["y"]
    np.testing.assert_allclose(y_l, 38.0, atol=1e-12)
    np.testing.assert_allclose(y_r, 42.0, atol=1e-12)
    np.testing.assert_allclose(y(it2, x=x), 40.0, atol=1e-12)


# ---------------------------------------------------------------- zero-width universes


def test_a_zero_width_input_universe_is_a_warning_and_every_input_clamps_to_it():
    text = """controller c {
        input x in [1, 1] { at = triangle(0, 1, 2) }
        output y in [0, 10] { a = 7 }
        rules { if x is at then y is a }
    }"""
    loaded = fuzzyrules.read_text(text, "zero.rules")
    assert loaded.ok
    [w] = [d for d in loaded.diagnostics if d.severity == "warning"]
    assert w.message == "universe of 'x' has zero width: [1, 1]" and (w.span.line, w.span.column) == (2, 15)
    for kind in KINDS:
        ev = fuzzyrules.compile(loaded.document, "c", kind)
        assert y(ev, x=np.array([-5.0, 1.0, np.inf])).tolist() == [7.0, 7.0, 7.0]
        with pytest.raises(EvaluationError, match="outside its universe"):
            fuzzyrules.compile(loaded.document, "c", kind, clamp=False).evaluate({"x": 1.5})


def test_a_zero_width_output_universe_gives_its_only_value():
    text = """controller c {
        input x in [0, 1] { l = triangle(0, 0, 1)  h = triangle(0, 1, 1) }
        output y in [3, 3] { a = 3 }
        rules { if x is l then y is a  if x is h then y is a }
    }"""
    loaded = fuzzyrules.read_text(text, "zero.rules")
    assert loaded.ok and [d.message for d in loaded.diagnostics if d.severity != "note"] == [
        "universe of 'y' has zero width: [3, 3]"]
    for kind in KINDS:
        assert y(fuzzyrules.compile(loaded.document, "c", kind), x=np.linspace(0, 1, 5)).tolist() == [3.0] * 5


def test_a_term_outside_a_zero_width_universe_is_a_located_warning():
    # fuzzylite accepts such a term (its membership is 0): a warning, and no rule fires
    loaded = fuzzyrules.read_text(TWO_RULES.replace("NO_FIRE", "").replace("[0, 10]", "[20, 20]"), "zero.rules")
    zero = [d for d in loaded.diagnostics if "0 everywhere" in d.message]
    assert loaded.ok and len(zero) == 2 and all(d.severity == "warning" and d.span.line == 3 for d in zero)
    assert "term 'lo' of 'x' is 0 everywhere on its universe [20, 20]" in zero[0].message
    with pytest.raises(EvaluationError, match="no rule of controller 'c' fires for output 'y' at x=20"):
        fuzzyrules.compile(loaded.document, "c", "t1").evaluate({"x": 20.0})


def test_an_empty_universe_is_an_error():
    loaded = fuzzyrules.read_text(TWO_RULES.replace("NO_FIRE", "").replace("[0, 10]", "[10, 0]"), "empty.rules")
    assert any(d.message == "universe of 'x' is empty: lo=10 > hi=0" for d in loaded.diagnostics)


# ---------------------------------------------------------------- degenerate membership functions

DEGENERATE = """controller c {
    when no rule fires: y = -1
    input x in [0, 10] {
        spike  = triangle(5, 5, 5)        # a == b == c: 1 at x = 5 only
        needle = gaussian(2, 0)           # sigma 0: 1 at x = 2 only
        wall   = trapezoid(8, 8, 9, 10)   # a == b: a vertical left side, 1 on [8, 9]
        box    = rectangle(3, 3)          # a == b: 1 at x = 3 only
    }
    output y in [0, 100] { s = 10  n = 20  w = 30  b = 40 }
    rules {
        if x is spike then y is s
        if x is needle then y is n
        if x is wall then y is w
        if x is box then y is b
    }
}
"""


@pytest.mark.parametrize("kind", KINDS)
def test_degenerate_shapes_are_spikes_and_vertical_sides(kind):
    loaded = fuzzyrules.read_text(DEGENERATE, "degenerate.rules")
    assert loaded.ok, loaded.diagnostics
    ev = fuzzyrules.compile(loaded.document, "c", kind)
    x = np.array([5.0, 5.0 + 1e-9, 2.0, 2.0 - 1e-9, 3.0, 8.0, 8.0 - 1e-9, 9.0, 9.5, 0.0])
    # 9.5: the wall falls from 1 at 9 to 0 at 10 -> 0.5, only rule -> 30
    np.testing.assert_array_equal(y(ev, x=x), [10, -1, 20, -1, 40, 30, -1, 30, 30, -1])


def test_a_spike_output_term_is_a_check_error_not_a_nan():
    text = DEGENERATE.replace("output y in [0, 100] { s = 10  n = 20  w = 30  b = 40 }",
                              "output y in [0, 100] { s = triangle(50, 50, 50)  n = 20  w = 30  b = 40 }")
    loaded = fuzzyrules.read_text(text, "spike.rules")
    [e] = [d for d in loaded.diagnostics if d.severity == "error"]
    assert e.message.startswith("output term 's' of 'y' is 0 at all 1000 samples of its universe [0, 100]")
    assert (e.span.line, e.span.column) == (9, 28)


# ---------------------------------------------------------------- IT2 with LMF = UMF is T1

FOU_POINT = """controller c {
    and product
    reduce REDUCER
    input x in [-1, 1] {
        n = gaussian(-0.5, 0.3) fou sigma [0.3, 0.3]
        z = gaussian(0, 0.3)    fou sigma [0.3, 0.3]
        p = gaussian(0.5, 0.3)  fou sigma [0.3, 0.3]
    }
    input v in [0, 1] {
        slow = triangle(0, 0, 1) fou width x[1, 1]
        fast = triangle(0, 1, 1) fou width x[1, 1]
    }
    output y in [-10, 10] { l = -7  m = 1  h = 9 }
    table x x v -> y {
             slow  fast
        n    l     m
        z    m     h
        p    h     l
    }
}
"""


@pytest.mark.parametrize("reducer", ["km", "ekm", "eiasc", "exhaustive"])
def test_it2_with_lower_equal_to_upper_gives_the_t1_output(reducer):
    doc = fuzzyrules.loads(FOU_POINT.replace("REDUCER", reducer), "point.rules")
    x, v = np.meshgrid(np.linspace(-1, 1, 41), np.linspace(0, 1, 11))
    t1 = fuzzyrules.compile(doc, "c", "t1").evaluate({"x": x, "v": v})["y"]
    it2 = fuzzyrules.compile(doc, "c", "it2")
    np.testing.assert_allclose(it2.evaluate({"x": x, "v": v})["y"], t1, rtol=0, atol=1e-12)
    y_l, y_r = it2.evaluate_interval({"x": x, "v": v})["y"]
    np.testing.assert_allclose(y_l, t1, rtol=0, atol=1e-12)
    np.testing.assert_allclose(y_r, t1, rtol=0, atol=1e-12)


# ---------------------------------------------------------------- a 10,000-rule controller


def big_table(n: int = 100) -> str:
    """Two inputs with n triangles each, a full n x n table: n^2 rules, 2n - 1 crisp outputs (O_k = k)."""
    step = 1.0 / (n - 1)
    terms = "\n".join(f"        T{i} = triangle({(i - 1) * step:.12g}, {i * step:.12g}, {(i + 1) * step:.12g})"
                      for i in range(n))
    outs = " ".join(f"O{k} = {k}" for k in range(2 * n - 1))
    header = "          " + " ".join(f"T{j:<5}" for j in range(n))
    rows = "\n".join(f"    T{i:<5} " + " ".join(f"O{i + j:<5}" for j in range(n)) for i in range(n))
    return (f"controller big {{\n    and product\n    input a in [0, 1] {{\n{terms}\n    }}\n"
            f"    input b in [0, 1] {{\n{terms}\n    }}\n    output y in [0, {2 * n - 2}] {{ {outs} }}\n"
            f"    table a x b -> y {{\n{header}\n{rows}\n    }}\n}}\n")


def test_a_10000_rule_table_loads_compiles_and_evaluates_in_bounded_memory():
    text = big_table(100)
    tracemalloc.start()
    try:
        loaded = fuzzyrules.read_text(text, "big.rules")
        assert loaded.ok, loaded.diagnostics[:3]
        assert len(loaded.document.controllers[0].rules()) == 10_000
        evaluators = {kind: fuzzyrules.compile(loaded.document, "big", kind) for kind in KINDS}
        rng = np.random.default_rng(0)
        a, b = rng.uniform(0, 1, 1000), rng.uniform(0, 1, 1000)
        out = {kind: ev.evaluate({"a": a, "b": b})["y"] for kind, ev in evaluators.items()}
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    # the table is linear: the output is (i + j) interpolated, i.e. 99 (a + b) exactly (up to rounding)
    for kind in KINDS:
        np.testing.assert_allclose(out[kind], 99 * (a + b), atol=1e-9)
    assert peak < 1024 * 2**20, "10,000 rules must load, compile and evaluate in well under 1 GiB"


# ---------------------------------------------------------------- IT2 Mamdani with rounding in the s-norm

ROUNDING = """controller c {
    or SNORM
    defuzzify centroid
    input x0 in [0, 1] { t0 = gaussian(0, 0.25) }
    input x1 in [0, 1] { t0 = gaussian(0, 0.25) }
    input x2 in [0, 1] { t0 = gaussian(0, 0.25) fou sigma [0.125, 0.5] }
    output y in [0, 10] { o = rectangle(0, 10) }
    rules { if x0 is t0 or x1 is t0 or x2 is t0 then y is o }
}
"""
@pytest.mark.parametrize("s_norm", [
    "max", "einstein", "bounded", "sum",
    "probor", "hamacher",  # these used to round w_lo above w_hi near full firing (now kept in order)
])
def test_it2_mamdani_disjunctions_near_full_firing_evaluate(s_norm):
    ev = compiled(ROUNDING.replace("SNORM", s_norm), "it2")
    x0, x1, x2 = np.meshgrid([0.0, 0.05, 0.5], [0.0, 0.05, 0.5], np.linspace(0, 1, 21))
    # the output set is the rectangle cut at the firing: its centroid is the middle, 5, wherever a rule fires
    np.testing.assert_allclose(ev.evaluate({"x0": x0, "x1": x1, "x2": x2})["y"], 5.0, atol=1e-9)


# ---------------------------------------------------------------- an empty controller

@pytest.mark.parametrize("kind", KINDS)
def test_an_empty_controller_evaluates_to_nothing(kind):
    ev = compiled("controller r {}", kind, name="r")
    assert ev.evaluate({}) == {}


@pytest.mark.parametrize("kind", KINDS)
def test_an_empty_controller_explains_nothing(kind):
    assert not compiled("controller r {}", kind, name="r").explain({}).rules


def test_a_huge_sigma_is_a_flat_gaussian_not_an_overflow():
    from fuzzyrules.shapes import gaussian

    np.testing.assert_array_equal(gaussian(np.array([-1e200, 0.0, 5.0, 1e200]), 0.0, 1e300), [1.0, 1.0, 1.0, 1.0])


def test_a_sampled_set_left_empty_is_no_firing_not_a_nan():
    # `far` is 0 at every sample of y's universe (a warning under som): where only its rule fires, the
    # set is empty, and the no-fire policy applies (here: the error), never a silent nan
    text = """controller c {
    input x in [0, 10] { lo = triangle(0, 0, 6)  hi = triangle(4, 10, 10) }
    output y in [0, 1] {
        defuzzify som
        mid = triangle(0, 0.5, 1)
        far = triangle(5, 6, 7)
    }
    rules {
        if x is lo then y is mid
        if x is hi then y is far
    }
}
"""
    loaded = fuzzyrules.read_text(text, "empty.rules")
    assert loaded.ok and any("0 everywhere on its universe" in d.message for d in loaded.diagnostics)
    ev = fuzzyrules.compile(loaded.document, "c")
    assert ev.evaluate({"x": 0.0})["y"] == pytest.approx(0.5, abs=1e-3)
    with pytest.raises(EvaluationError, match="no rule of controller 'c' fires for output 'y' at x=10"):
        ev.evaluate({"x": 10.0})
