"""Tests of the IT2 footprints of uncertainty (`fuzzyrules.model.footprint`, `fuzzyrules.shapes.footprint`).

Expected lower/upper memberships are computed by hand from the formulas of fou.py's docstring
(k = fou_scale):

- sigma [s1, s2]:      lower sigma = s - k (s - s1), upper sigma = s + k (s2 - s)
- mean [m1, m2]:       m1' = m - k (m - m1), m2' = m + k (m2 - m); UMF flat between, LMF the lower gaussian
- width x[f1, f2]:     distances from the core scale by 1 - k (1 - f1) (lower) and 1 + k (f2 - 1) (upper)
- lower scale s lag g: UMF = nominal (height h), LMF = h s' max(0, (UMF/h - g') / (1 - g')), s' = 1 - k (1 - s), g' = k g
- explicit pair:       LMF' = N - k (N - LMF), UMF' = N + k (UMF - N), clipped to [0, 1]
- interval consequent [lo, hi] around c: [c - k (c - lo), c + k (hi - c)]
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import CompileError
from fuzzyrules.model.footprint import consequent_interval, interval_pair
from fuzzyrules.shapes import KERNELS

e = math.exp

TERMS = """
controller fous {
    input x in [-10, 20] {
        S  = gaussian(0, 1)            fou sigma [0.5, 2]
        M  = gaussian(5, 1)            fou mean [4, 6]
        WT = triangle(0, 4, 8)         fou width x[0.5, 1.5]
        WZ = trapezoid(0, 2, 4, 8)     fou width x[0.5, 1.5]
        LS = triangle(0, 4, 8)         fou lower scale 0.6
        LL = triangle(0, 4, 8)         fou lower scale 0.8 lag 0.25
        LI = triangle(0, 4, 8)         fou lower scale 0.8 lag [0.2, 0.5]
        EX = triangle(0, 4, 8)         fou lower triangle(1, 4, 7) upper triangle(-1, 4, 9)
    }
    output y in [0, 100] {
        A = 10 +- 2
        B = [40, 70]
        C = 30
    }
    rules {
        if x is S  then y is A
        if x is M  then y is A
        if x is WT then y is A
        if x is WZ then y is A
        if x is LS then y is A
        if x is LL then y is B
        if x is LI then y is B
        if x is EX then y is C
    }
}
"""
INPUT_TERMS = ("S", "M", "WT", "WZ", "LS", "LL", "LI", "EX")


@pytest.fixture(scope="module")
def document():
    loaded = fuzzyrules.read_text(TERMS, "<fous>", check=False)
    errors = [d.message for d in loaded.diagnostics if d.severity == "error"]
    assert loaded.document is not None and not errors, errors
    return loaded.document


@pytest.fixture(scope="module")
def controller(document):
    return document.find("fous")


def term(controller, name):
    variable = controller.variable("y" if name in ("A", "B", "C") else "x")
    return variable.term(name)


HAND = [
    # term  k     x      lower                     upper                    by hand
    # sigma: gaussian(0, 1), k = 1 -> sigmas .5 / 2; k = .5 -> .75 / 1.5
    ("S",   1.0,  0.0,   1.0,                      1.0),
    ("S",   1.0,  1.0,   e(-2.0),                  e(-1 / 8)),             # 1/(2 .25), 1/(2 4)
    ("S",   1.0,  2.0,   e(-8.0),                  e(-0.5)),
    ("S",   0.5,  1.0,   e(-8 / 9),                e(-2 / 9)),             # 1/(2 .5625), 1/(2 2.25)
    # mean: gaussian(5, 1), k = 1 -> means 4 / 6; k = .5 -> 4.5 / 5.5
    ("M",   1.0,  5.0,   e(-0.5),                  1.0),                   # lower: both means 1 away
    ("M",   1.0,  4.5,   e(-1.125),                1.0),                   # lower: 1.5 from 6
    ("M",   1.0,  3.0,   e(-4.5),                  e(-0.5)),               # 3 from 6, 1 from 4
    ("M",   1.0,  7.0,   e(-4.5),                  e(-0.5)),
    ("M",   0.5,  5.0,   e(-0.125),                1.0),
    ("M",   0.5,  3.0,   e(-3.125),                e(-1.125)),             # 2.5 from 5.5, 1.5 from 4.5
    # width on triangle(0, 4, 8): k = 1 -> triangle(2, 4, 6) / triangle(-2, 4, 10)
    ("WT",  1.0,  4.0,   1.0,                      1.0),
    ("WT",  1.0,  3.0,   0.5,                      5 / 6),
    ("WT",  1.0,  1.0,   0.0,                      0.5),
    ("WT",  1.0,  5.0,   0.5,                      5 / 6),
    ("WT",  1.0,  7.0,   0.0,                      0.5),
    #                k = .5 -> factors .75 / 1.25: triangle(1, 4, 7) / triangle(-1, 4, 9)
    ("WT",  0.5,  3.0,   2 / 3,                    4 / 5),
    # width on trapezoid(0, 2, 4, 8): k = 1 -> trapezoid(1, 2, 4, 6) / trapezoid(-1, 2, 4, 10)
    ("WZ",  1.0,  3.0,   1.0,                      1.0),
    ("WZ",  1.0,  1.5,   0.5,                      2.5 / 3),
    ("WZ",  1.0,  0.5,   0.0,                      0.5),
    ("WZ",  1.0,  5.0,   0.5,                      5 / 6),
    ("WZ",  1.0,  7.0,   0.0,                      0.5),
    #                k = .5 -> trapezoid(1.5, 2, 4, 7) / trapezoid(-0.5, 2, 4, 9)
    ("WZ",  0.5,  5.0,   2 / 3,                    4 / 5),
    # lower scale .6 on triangle(0, 4, 8): LMF = .6 mu; k = .5 -> s' = .8
    ("LS",  1.0,  2.0,   0.3,                      0.5),
    ("LS",  1.0,  4.0,   0.6,                      1.0),
    ("LS",  0.5,  2.0,   0.4,                      0.5),
    # lower scale .8 lag .25: LMF = .8 max(0, (mu - .25) / .75); k = .5 -> s' = .9, g' = .125
    ("LL",  1.0,  2.0,   0.8 / 3,                  0.5),                   # .8 (.25 / .75)
    ("LL",  1.0,  0.5,   0.0,                      0.125),
    ("LL",  1.0,  7.0,   0.0,                      0.25),                  # mu = lag: 0
    ("LL",  1.0,  4.0,   0.8,                      1.0),
    ("LL",  0.5,  2.0,   0.9 * 3 / 7,              0.5),                   # .9 (.375 / .875)
    # lag [.2, .5]: .2 left of the peak 4, .5 from the peak on
    ("LI",  1.0,  2.0,   0.3,                      0.5),                   # .8 (.3 / .8)
    ("LI",  1.0,  3.0,   0.55,                     0.75),                  # .8 (.55 / .8)
    ("LI",  1.0,  6.0,   0.0,                      0.5),                   # mu = .5 = right lag
    ("LI",  1.0,  5.0,   0.4,                      0.75),                  # .8 (.25 / .5)
    ("LI",  1.0,  4.0,   0.8,                      1.0),
    # explicit: N = triangle(0, 4, 8), L = triangle(1, 4, 7), U = triangle(-1, 4, 9)
    ("EX",  1.0,  2.0,   1 / 3,                    0.6),
    ("EX",  0.5,  2.0,   0.5 - 0.5 * (0.5 - 1 / 3), 0.5 + 0.5 * (0.6 - 0.5)),  # 5/12, .55
    ("EX",  0.5,  0.5,   0.0625,                   0.2125),                # N .125, L 0, U .3
    ("EX",  0.5,  8.5,   0.0,                      0.05),                  # N 0, L 0, U .1
    ("EX",  2.0,  1.0,   0.0,                      0.55),                  # N .25, L 0, U .4: 2 .4 - .25;
    #                                                                       lower 2 0 - .25 < 0 -> 0
    ("EX",  2.0,  4.0,   1.0,                      1.0),
]


@pytest.mark.parametrize(("name", "k", "x", "lower", "upper"), HAND)
def test_lower_and_upper_by_hand(controller, name, k, x, lower, upper):
    pair = interval_pair(term(controller, name), k)
    assert float(pair.lower(np.array(x))) == pytest.approx(lower, abs=1e-12)
    assert float(pair.upper(np.array(x))) == pytest.approx(upper, abs=1e-12)


@pytest.mark.parametrize(("name", "k", "x", "lower", "upper"), HAND)
def test_compiled_memberships_by_hand(document, name, k, x, lower, upper):
    # the same values through the compiled IT2 controller (explain shows the literal memberships)
    ev = fuzzyrules.compile(document, "fous", kind="it2", fou_scale=k)
    got = ev.explain({"x": x}).memberships["x"][name]
    np.testing.assert_allclose(got, (lower, upper), rtol=0, atol=1e-12)


CONSEQUENTS = [
    # term  k     interval         c -+ k d, by hand
    ("A",   1.0,  (8.0, 12.0)),    # 10 +- 2
    ("A",   0.5,  (9.0, 11.0)),
    ("A",   1.5,  (7.0, 13.0)),
    ("A",   0.0,  (10.0, 10.0)),
    ("B",   1.0,  (40.0, 70.0)),   # [40, 70] around c = 55
    ("B",   0.5,  (47.5, 62.5)),
    ("B",   0.0,  (55.0, 55.0)),
    ("C",   1.0,  (30.0, 30.0)),   # crisp, no interval
]


@pytest.mark.parametrize(("name", "k", "interval"), CONSEQUENTS)
def test_interval_consequents(controller, name, k, interval):
    assert consequent_interval(term(controller, name), k) == (pytest.approx(interval[0], abs=1e-12),
                                                               pytest.approx(interval[1], abs=1e-12))


def test_interval_consequent_centre_is_the_t1_value(controller):
    # T1 uses the centre of [40, 70] and the value of 10 +- 2
    assert term(controller, "B").shape.value == 55.0
    assert term(controller, "A").shape.value == 10.0


def test_compiled_consequent_intervals(document):
    # x = -9: only the gaussians S and M have a positive firing (tails), and both conclude A, so
    # [y_l, y_r] is A's interval: [8, 12] at k = 1 and [9, 11] at k = .5.
    for k, expected in ((1.0, (8.0, 12.0)), (0.5, (9.0, 11.0))):
        ev = fuzzyrules.compile(document, "fous", kind="it2", fou_scale=k)
        e = ev.explain({"x": -9.0})
        assert e.rules[0][3] > 0 and e.rules[1][3] > 0
        assert all(r[3] == 0.0 for r in e.rules[2:])
        lo, hi = ev.evaluate_interval({"x": -9.0})["y"]
        assert (float(lo), float(hi)) == (pytest.approx(expected[0], abs=1e-12),
                                          pytest.approx(expected[1], abs=1e-12))


GRID = np.linspace(-10, 20, 3001)
SCALES = (0.0, 0.25, 0.5, 1.0, 1.5, 2.0)


@pytest.mark.parametrize("name", INPUT_TERMS)
@pytest.mark.parametrize("k", SCALES)
def test_lower_below_upper_everywhere(controller, name, k):
    pair = interval_pair(term(controller, name), k)
    lo, hi = pair.lower(GRID), pair.upper(GRID)
    assert lo.shape == hi.shape == GRID.shape
    assert np.all(lo <= hi)
    assert np.all(lo >= 0.0) and np.all(hi <= 1.0)


@pytest.mark.parametrize("name", INPUT_TERMS)
def test_footprints_are_nested_in_fou_scale(controller, name):
    """LMF non-increasing, UMF non-decreasing in k (each formula moves monotonically away from the nominal
    shape); the monotonicity of [y_l, y_r] in fou_scale (test_controller.py) rests on this."""
    t = term(controller, name)
    pairs = [interval_pair(t, k) for k in SCALES]
    for a, b in zip(pairs, pairs[1:]):
        assert np.all(b.lower(GRID) <= a.lower(GRID) + 1e-15)
        assert np.all(b.upper(GRID) >= a.upper(GRID) - 1e-15)


@pytest.mark.parametrize("name", INPUT_TERMS)
def test_fou_scale_zero_is_the_nominal_shape(controller, name):
    t = term(controller, name)
    nominal = KERNELS[t.shape.kind](GRID, **t.shape.params())
    pair = interval_pair(t, 0.0)
    assert np.array_equal(pair.lower(GRID), nominal)
    assert np.array_equal(pair.upper(GRID), nominal)


@pytest.mark.parametrize("name", ("A", "B", "C"))
def test_fou_scale_zero_is_the_crisp_consequent(controller, name):
    t = term(controller, name)
    assert consequent_interval(t, 0.0) == (t.shape.value, t.shape.value)


def test_fou_scale_zero_compiles_to_t1(document):
    xs = np.linspace(-10, 20, 301)
    t1 = fuzzyrules.compile(document, "fous", kind="t1").evaluate({"x": xs})["y"]
    it2 = fuzzyrules.compile(document, "fous", kind="it2", fou_scale=0.0).evaluate({"x": xs})["y"]
    assert np.array_equal(t1, it2)


def test_negative_fou_scale_is_a_compile_error(document):
    with pytest.raises(CompileError):
        fuzzyrules.compile(document, "fous", kind="it2", fou_scale=-0.5)


SINGLE = """
controller single {
    when no rule fires: y = 0
    input x in [-10, 20] { T = TERM }
    output y in [0, 1] { a = 0.5 }
    rules { if x is T then y is a }
}
"""

TOO_WIDE = [
    # term                                            scaled parameter at fou_scale 3
    ("gaussian(0, 1)      fou sigma [0.5, 2]",        "lower sigma 1 - 3 (1 - .5) = -.5"),
    ("triangle(0, 4, 8)   fou width x[0.5, 1.5]",     "lower factor 1 - 3 (1 - .5) = -.5"),
    ("triangle(0, 4, 8)   fou lower scale 0.6",       "lower scale 1 - 3 (1 - .6) = -.2"),
]


# fou_scale 3 takes each footprint past its range. Either compile refuses the scale with a CompileError, or
# the memberships stay valid grades with 0 <= lower <= upper <= 1. A raw ValueError from a kernel, or a
# negative lower membership, is a bug.
@pytest.mark.parametrize(("spec", "why"), TOO_WIDE)
def test_too_large_fou_scale_is_refused_or_valid(spec, why):
    loaded = fuzzyrules.read_text(SINGLE.replace("TERM", spec), "<single>", check=False)
    assert loaded.document is not None
    try:
        ev = fuzzyrules.compile(loaded.document, "single", kind="it2", fou_scale=3.0)
    except CompileError:
        return
    for x in np.linspace(-10, 20, 61):
        lo, hi = ev.explain({"x": float(x)}).memberships["x"]["T"]
        assert 0.0 <= lo <= hi <= 1.0, (why, x, lo, hi)
