"""Tests of the compiled controller (`fuzzyrules.compile.controller.ControllerEvaluator`).

Every expected value is derived independently of the code under test: by hand (the arithmetic is in the
comments), from a closed formula written here, or from an explicit Python sum. The checker is written
concurrently, so documents are read with `check=False`.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import CompileError, EvaluationError
from fuzzyrules.model.footprint import consequent_interval, interval_pair
from fuzzyrules.model.controller import S_NORMS, T_NORMS

ROOT = Path(__file__).resolve().parents[2]
ATTRACTION = ROOT / "rules" / "attraction.rules"
REDUCERS = ("km", "ekm", "eiasc", "exhaustive")


def load(text: str, path: str = "<test>"):
    """The document of `text`; fails on any error the parser or model builder reports."""
    loaded = fuzzyrules.read_text(text, path, check=False)
    errors = [d.message for d in loaded.diagnostics if d.severity == "error"]
    assert loaded.document is not None and not errors, errors
    return loaded.document


def build(text: str, **options):
    return fuzzyrules.compile(load(text), **options)


def value(evaluator, output: str = "y", **inputs) -> float:
    return float(evaluator.evaluate(inputs)[output])


def tri(x: float, a: float, b: float, c: float) -> float:
    """Textbook triangle with a < b < c, written independently of the library's kernels."""
    return max(0.0, min((x - a) / (b - a), (c - x) / (c - b)))


@pytest.fixture(scope="module")
def attraction():
    return load(ATTRACTION.read_text(), str(ATTRACTION))


# ==========================================================================================================
# T1 centre of sets
# ==========================================================================================================

ONE_INPUT = """
controller one {
    input x in [0, 10] {
        lo  = triangle(0, 0, 10)
        mid = triangle(0, 5, 10)
        hi  = triangle(0, 10, 10)
    }
    output y in [0, 100] { a = 10  b = 50  c = 90 }
    rules {
        if x is lo  then y is a
        if x is mid then y is b
        if x is hi  then y is c
    }
}
"""

ONE_INPUT_CASES = [
    # x      expected    lo, mid, hi memberships and the weighted average
    (0.0,    10.0),      # 1, 0, 0
    (2.5,    55 / 1.5),  # .75, .5, .25: (7.5 + 25 + 22.5) / 1.5 = 36.667
    (5.0,    50.0),      # .5, 1, .5:   (5 + 50 + 45) / 2
    (7.0,    60.0),      # .3, .6, .7:  (3 + 30 + 63) / 1.6
    (10.0,   90.0),      # 0, 0, 1
]


@pytest.mark.parametrize(("x", "expected"), ONE_INPUT_CASES)
def test_t1_one_input_centre_of_sets(x, expected):
    assert value(build(ONE_INPUT), x=x) == pytest.approx(expected, abs=1e-12)


TWO_INPUTS = """
controller two {
    and {t_norm}
    input x, z in [0, 10] {
        lo = triangle(0, 0, 10)
        hi = triangle(0, 10, 10)
    }
    output y in [-10, 10] { neg = -10  zero = 0  pos = 10 }
    rules {
        if x is lo and z is lo then y is neg
        if x is lo and z is hi then y is zero
        if x is hi and z is lo then y is zero
        if x is hi and z is hi then y is pos
    }
}
"""

TWO_INPUT_CASES = [
    # t-norm     x     z     expected      x: lo/hi, z: lo/hi, the four firings and the average
    ("min",      2.0,  6.0,  -2 / 1.4),    # .8/.2, .4/.6: .4 .6 .2 .2 -> (-4 + 2) / 1.4 = -1.4286
    ("product",  2.0,  6.0,  -2.0),        # .32 .48 .08 .12 (sum 1) -> -3.2 + 1.2 = -2
    ("min",      5.0,  5.0,  0.0),         # .5 everywhere: (-5 + 5) / 2
    ("product",  10.0, 10.0, 10.0),        # only "hi and hi" fires
    ("min",      8.0,  9.0,  7 / 1.2),     # .2/.8, .1/.9: .1 .2 .1 .8 (sum 1.2) -> (-1 + 8) / 1.2
]


@pytest.mark.parametrize(("t_norm", "x", "z", "expected"), TWO_INPUT_CASES)
def test_t1_two_inputs_centre_of_sets(t_norm, x, z, expected):
    ev = build(TWO_INPUTS.replace("{t_norm}", t_norm))
    assert value(ev, x=x, z=z) == pytest.approx(expected, abs=1e-12)


WEIGHTED = """
controller weighted {
    input x in [0, 10] { lo = triangle(0, 0, 10)  hi = triangle(0, 10, 10) }
    output y in [0, 100] { a = 20  b = 80 }
    rules {
        if x is lo then y is a
        if x is hi then y is b with 0.5
    }
}
"""

WEIGHT_CASES = [
    # x      expected       lo, hi * 0.5 and the average
    (2.5,    25 / 0.875),   # .75, .125: (15 + 10) / .875 = 28.571
    (5.0,    40.0),         # .5, .25:   (10 + 20) / .75
    (10.0,   80.0),         # 0, .5: only the weighted rule fires
]


@pytest.mark.parametrize(("x", "expected"), WEIGHT_CASES)
def test_rule_weight_scales_the_firing(x, expected):
    assert value(build(WEIGHTED), x=x) == pytest.approx(expected, abs=1e-12)


def test_rule_weight_appears_in_explain():
    e = build(WEIGHTED).explain({"x": 5.0})
    # rule 2 fires hi(5) * 0.5 = 0.25
    assert e.rules[1][2] == pytest.approx(0.25, abs=1e-15)
    assert e.rules[1][3] == pytest.approx(0.25, abs=1e-15)


HEDGED = """
controller hedged {
    input x in [0, 10] { lo = triangle(0, 0, 10)  hi = triangle(0, 10, 10) }
    output y in [0, 1] { zero = 0  one = 1 }
    rules {
        if x is HEDGES hi then y is one
        if x is lo then y is zero
    }
}
"""

# Hedge formulas: not 1 - mu; very mu^2; somewhat sqrt(mu); extremely 2 mu^2 (mu <= .5), 1 - 2 (1 - mu)^2;
# seldom sqrt(mu / 2) (mu <= .5), 1 - sqrt((1 - mu) / 2). Hedges apply right to left. hi(2) = .2, hi(7) = .7.
HEDGE_CASES = [
    # hedges           x     h(mu), by hand
    ("very",           2.0,  0.04),
    ("very",           7.0,  0.49),
    ("somewhat",       2.0,  math.sqrt(0.2)),          # 0.4472
    ("somewhat",       7.0,  math.sqrt(0.7)),          # 0.8367
    ("not",            2.0,  0.8),
    ("not",            7.0,  0.3),
    ("extremely",      2.0,  0.08),                    # 2 * .04
    ("extremely",      7.0,  0.82),                    # 1 - 2 * .09
    ("seldom",         2.0,  math.sqrt(0.1)),          # 0.3162
    ("seldom",         7.0,  1 - math.sqrt(0.15)),     # 0.6127
    ("very not",       2.0,  0.64),                    # very(not .2) = .8^2
    ("not very",       2.0,  0.96),                    # not(very .2) = 1 - .04
    ("very very",      7.0,  0.2401),                  # (.7^2)^2
]


@pytest.mark.parametrize(("hedges", "x", "h"), HEDGE_CASES)
def test_hedges(hedges, x, h):
    ev = build(HEDGED.replace("HEDGES", hedges))
    e = ev.explain({"x": x})
    assert e.rules[0][2] == pytest.approx(h, abs=1e-12)
    lo = 1.0 - x / 10.0  # lo = triangle(0, 0, 10)
    # y = (1 * h + 0 * lo) / (h + lo)
    assert value(ev, x=x) == pytest.approx(h / (h + lo), abs=1e-12)


OR_NOT = """
controller ornot {
    input x, z in [0, 10] { lo = triangle(0, 0, 10)  hi = triangle(0, 10, 10) }
    output y in [0, 1] { zero = 0  one = 1 }
    rules {
        if x is lo or z is hi then y is one
        if not (x is lo and z is hi) then y is zero
        if not x is lo or not (z is lo) then y is zero
    }
}
"""


def test_or_and_negated_subexpressions():
    # x = 2: lo .8, hi .2; z = 6: lo .4, hi .6 (max / min / 1 - mu)
    e = build(OR_NOT).explain({"x": 2.0, "z": 6.0})
    firings = [r[2] for r in e.rules]
    # max(.8, .6) = .8;  1 - min(.8, .6) = .4;  max(1 - .8, 1 - .4) = .6
    np.testing.assert_allclose(firings, [0.8, 0.4, 0.6], rtol=0, atol=1e-12)
    # y = .8 / (.8 + .4 + .6)
    assert value(build(OR_NOT), x=2.0, z=6.0) == pytest.approx(0.8 / 1.8, abs=1e-12)


NORMS = """
controller norms {
    and AND
    or  OR
    input x, z in [0, 10] { lo = triangle(0, 0, 10)  hi = triangle(0, 10, 10) }
    output y in [0, 1] { zero = 0  one = 1 }
    rules {
        if x is hi and z is hi then y is one
        if x is hi or z is hi then y is one
        if x is lo then y is zero
    }
}
"""


def _t(name: str, a: float, b: float) -> float:
    """Textbook t-norms (Klement, Mesiar & Pap; fuzzylite's names)."""
    if name == "min":
        return min(a, b)
    if name == "product":
        return a * b
    if name == "lukasiewicz":
        return max(0.0, a + b - 1.0)
    if name == "drastic":
        return b if a == 1.0 else a if b == 1.0 else 0.0
    if name == "einstein":
        return a * b / (2.0 - (a + b - a * b))
    if name == "hamacher":
        return 0.0 if a == b == 0.0 else a * b / (a + b - a * b)
    if name == "nilpotent":
        return min(a, b) if a + b > 1.0 else 0.0
    raise AssertionError(name)


def _s(name: str, a: float, b: float) -> float:
    """Textbook s-norms (and the unbounded sum)."""
    if name == "max":
        return max(a, b)
    if name == "probor":
        return a + b - a * b
    if name == "bounded":
        return min(1.0, a + b)
    if name == "drastic":
        return b if a == 0.0 else a if b == 0.0 else 1.0
    if name == "einstein":
        return (a + b) / (1.0 + a * b)
    if name == "hamacher":
        return 1.0 if a * b == 1.0 else (a + b - 2.0 * a * b) / (1.0 - a * b)
    if name == "nilpotent":
        return max(a, b) if a + b < 1.0 else 1.0
    if name == "sum":
        return a + b
    raise AssertionError(name)


# (x, z) -> (a, b) = (hi(x), hi(z)) = (x / 10, z / 10)
NORM_POINTS = [(6.0, 7.0), (10.0, 3.0), (2.0, 3.0), (0.0, 4.0), (5.0, 5.0)]

# A hand check of the formulas above at (a, b) = (.6, .7), so they cannot be wrong together with the library.
HAND_T = {"min": 0.6, "product": 0.42, "lukasiewicz": 0.3, "drastic": 0.0, "einstein": 0.42 / 1.12,
          "hamacher": 0.42 / 0.88, "nilpotent": 0.6}
HAND_S = {"max": 0.7, "probor": 0.88, "bounded": 1.0, "drastic": 1.0, "einstein": 1.3 / 1.42,
          "hamacher": 0.46 / 0.58, "nilpotent": 1.0, "sum": 1.3}


def test_norm_formulas_match_hand_values():
    assert set(HAND_T) == set(T_NORMS) and set(HAND_S) == set(S_NORMS)
    for name, v in HAND_T.items():
        assert _t(name, 0.6, 0.7) == pytest.approx(v, abs=1e-15), name
    for name, v in HAND_S.items():
        assert _s(name, 0.6, 0.7) == pytest.approx(v, abs=1e-15), name


@pytest.mark.parametrize("t_norm", T_NORMS)
@pytest.mark.parametrize(("x", "z"), NORM_POINTS)
def test_every_t_norm(t_norm, x, z):
    ev = build(NORMS.replace("AND", t_norm).replace("OR", "max"))
    a, b = x / 10.0, z / 10.0
    e = ev.explain({"x": x, "z": z})
    w_and = _t(t_norm, a, b)
    assert e.rules[0][2] == pytest.approx(w_and, abs=1e-12)
    assert e.rules[0][3] == pytest.approx(w_and, abs=1e-12)
    # the crisp output: (T(a, b) + max(a, b)) / (T(a, b) + max(a, b) + lo(x))
    w_or, lo = max(a, b), 1.0 - a
    assert value(ev, x=x, z=z) == pytest.approx((w_and + w_or) / (w_and + w_or + lo), abs=1e-12)


@pytest.mark.parametrize("s_norm", S_NORMS)
@pytest.mark.parametrize(("x", "z"), NORM_POINTS)
def test_every_s_norm(s_norm, x, z):
    ev = build(NORMS.replace("AND", "min").replace("OR", s_norm))
    a, b = x / 10.0, z / 10.0
    e = ev.explain({"x": x, "z": z})
    w_or = _s(s_norm, a, b)
    assert e.rules[1][2] == pytest.approx(w_or, abs=1e-12)
    # the crisp output: (min(a, b) + S(a, b)) / (min(a, b) + S(a, b) + lo(x))
    w_and, lo = min(a, b), 1.0 - a
    assert value(ev, x=x, z=z) == pytest.approx((w_and + w_or) / (w_and + w_or + lo), abs=1e-12)


# ==========================================================================================================
# Mamdani centroid
# ==========================================================================================================

SYMMETRIC = """
controller sym {
    defuzzify centroid(resolution: 101, sampling: inclusive)
    input x in [0, 1] { all = trapezoid(0, 0, 1, 1) }
    output y in [0, 10] { t = triangle(2, 5, 8) }
    rules { if x is all then y is t }
}
"""


@pytest.mark.parametrize("x", [0.0, 0.3, 1.0])
def test_centroid_of_symmetric_triangle_is_its_centre(x):
    # The 101 samples 0, .1, ..., 10 are symmetric about 5, and so is the triangle: the discrete centroid
    # is 5.
    assert value(build(SYMMETRIC), x=x) == pytest.approx(5.0, abs=1e-12)


MAMDANI = """
controller mam {
    implication IMPL
    aggregation AGG
    defuzzify centroid(resolution: RES, sampling: SAMPLING)
    input x in [0, 10] { lo = triangle(0, 0, 10)  hi = triangle(0, 10, 10) }
    output y in [0, 10] { p = triangle(0, 2, 6)  q = triangle(3, 6, 10)  r = triangle(0, 2, 10) }
    rules { RULES }
}
"""


def mamdani(rules: str, impl="min", agg="max", res=101, sampling="inclusive"):
    text = (MAMDANI.replace("IMPL", impl).replace("AGG", agg).replace("RES", str(res))
            .replace("SAMPLING", sampling).replace("RULES", rules))
    return build(text)


def inclusive(n: int, lo: float = 0.0, hi: float = 10.0) -> list[float]:
    return [lo + j * (hi - lo) / (n - 1) for j in range(n)]


def midpoints(n: int, lo: float = 0.0, hi: float = 10.0) -> list[float]:
    return [lo + (j + 0.5) * (hi - lo) / n for j in range(n)]


def discrete_centroid(points: list[float], mu) -> float:
    num = sum(y * mu(y) for y in points)
    den = sum(mu(y) for y in points)
    return num / den


def test_centroid_clipped_triangle_inclusive():
    # x = 5: lo fires .5; implication min clips r = triangle(0, 2, 10) at .5; 101 points 0, .1, ..., 10.
    ev = mamdani("if x is lo then y is r")
    expected = discrete_centroid(inclusive(101), lambda y: min(0.5, tri(y, 0, 2, 10)))
    assert value(ev, x=5.0) == pytest.approx(expected, abs=1e-12)
    # Sanity of the explicit sum: the clipped set is not symmetric, its centroid lies right of the peak 2.
    assert 3.5 < expected < 4.5


def test_centroid_clipped_triangle_midpoint_1000():
    ev = mamdani("if x is lo then y is r", res=1000, sampling="midpoint")
    expected = discrete_centroid(midpoints(1000), lambda y: min(0.5, tri(y, 0, 2, 10)))
    assert value(ev, x=5.0) == pytest.approx(expected, abs=1e-12)
    # x = 7.3: lo fires .27, the clip kinks fall inside sampling cells, and the two samplings differ
    mu = lambda y: min(0.27, tri(y, 0, 2, 10))  # noqa: E731
    expected = discrete_centroid(midpoints(1000), mu)
    assert value(ev, x=7.3) == pytest.approx(expected, abs=1e-12)
    assert value(mamdani("if x is lo then y is r"), x=7.3) == pytest.approx(
        discrete_centroid(inclusive(101), mu), abs=1e-12)
    assert abs(expected - discrete_centroid(inclusive(101), mu)) > 1e-6


def test_centroid_implication_product():
    # product scales the set by .5, which does not move its centroid: the centroid of r itself
    ev = mamdani("if x is lo then y is r", impl="product")
    expected = discrete_centroid(inclusive(101), lambda y: 0.5 * tri(y, 0, 2, 10))
    assert expected == pytest.approx(discrete_centroid(inclusive(101), lambda y: tri(y, 0, 2, 10)), abs=1e-12)
    assert value(ev, x=5.0) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("agg", ["max", "sum"])
def test_centroid_aggregation(agg):
    # x = 3: lo fires .7 (p clipped at .7), hi fires .3 (q clipped at .3); p and q overlap on [3, 6].
    ev = mamdani("if x is lo then y is p\n if x is hi then y is q", agg=agg)

    def mu(y):
        a, b = min(0.7, tri(y, 0, 2, 6)), min(0.3, tri(y, 3, 6, 10))
        return max(a, b) if agg == "max" else a + b

    assert value(ev, x=3.0) == pytest.approx(discrete_centroid(inclusive(101), mu), abs=1e-12)


def test_centroid_max_and_sum_differ():
    y_max = value(mamdani("if x is lo then y is p\n if x is hi then y is q", agg="max"), x=3.0)
    y_sum = value(mamdani("if x is lo then y is p\n if x is hi then y is q", agg="sum"), x=3.0)
    assert abs(y_max - y_sum) > 1e-3


def test_centroid_with_crisp_output_terms_is_a_compile_error():
    text = ONE_INPUT.replace("controller one {", "controller one {\n defuzzify centroid")
    with pytest.raises(CompileError) as info:
        build(text)
    assert "crisp" in info.value.diagnostics[0].message


# ==========================================================================================================
# IT2: a 2-rule controller by hand
# ==========================================================================================================

IT2 = """
controller pair {
    input x in [0, 10] {
        lo = triangle(0, 0, 10)  fou lower scale 0.5
        hi = triangle(0, 10, 10) fou lower scale 0.5
    }
    output y in [0, 100] {
        a = 10 +- 2      # [8, 12], T1 uses 10
        b = [40, 60]     # T1 uses 50
    }
    rules {
        if x is lo then y is a
        if x is hi then y is b
    }
}
"""


def vertex_extremes(c_lo, c_hi, w_lo, w_hi) -> tuple[float, float]:
    """min / max of sum(c w) / sum(w) over the 2^M vertex choices w_i in {w_lo_i, w_hi_i} (the optimum of a
    linear-fractional program over a box lies at a vertex)."""
    lows, highs = [], []
    for choice in itertools.product(*zip(w_lo, w_hi)):
        s = sum(choice)
        if s > 0:
            lows.append(sum(c * w for c, w in zip(c_lo, choice)) / s)
            highs.append(sum(c * w for c, w in zip(c_hi, choice)) / s)
    return min(lows), max(highs)


# lower scale 0.5: the LMF is half the nominal triangle, the UMF the nominal one.
# x = 4: lo [.3, .6], hi [.2, .4]. Consequents [8, 12] and [40, 60].
#   y_l vertices (c_lo 8, 40): (.3,.2) 10.4/.5 = 20.8; (.3,.4) 18.4/.7 = 26.29; (.6,.2) 12.8/.8 = 16;
#                              (.6,.4) 20.8
#   -> y_l = 16 (rule a at its upper firing, b at its lower: L = 1)
#   y_r vertices (c_hi 12, 60): (.3,.2) 15.6/.5 = 31.2; (.3,.4) 27.6/.7 = 39.43; (.6,.2) 19.2/.8 = 24;
#                               (.6,.4) 31.2
#   -> y_r = 27.6 / .7 = 276 / 7 (a at its lower firing, b at its upper: R = 1)
# x = 7: lo [.15, .3], hi [.35, .7].
#   y_l: (.15,.35) 15.2/.5 = 30.4; (.15,.7) 29.2/.85 = 34.35; (.3,.35) 16.4/.65 = 25.23; (.3,.7) 30.4
#        -> 16.4/.65
#   y_r: (.15,.35) 22.8/.5 = 45.6; (.15,.7) 43.8/.85 = 51.53; (.3,.35) 24.6/.65 = 37.85; (.3,.7) 45.6
#        -> 43.8/.85
# x = 0: only a fires ([.5, 1]) -> [8, 12];  x = 10: only b fires -> [40, 60].
IT2_CASES = [
    # x      w_lo / w_hi of a     w_lo / w_hi of b     y_l          y_r
    (4.0,    (0.3,  0.6),         (0.2,  0.4),         16.0,        27.6 / 0.7),
    (7.0,    (0.15, 0.3),         (0.35, 0.7),         16.4 / 0.65, 43.8 / 0.85),
    (0.0,    (0.5,  1.0),         (0.0,  0.0),         8.0,         12.0),
    (10.0,   (0.0,  0.0),         (0.5,  1.0),         40.0,        60.0),
]


@pytest.mark.parametrize(("x", "fa", "fb", "y_l", "y_r"), IT2_CASES)
def test_hand_values_agree_with_vertex_enumeration(x, fa, fb, y_l, y_r):
    lo, hi = vertex_extremes((8, 40), (12, 60), (fa[0], fb[0]), (fa[1], fb[1]))
    assert (lo, hi) == (pytest.approx(y_l, abs=1e-12), pytest.approx(y_r, abs=1e-12))


@pytest.mark.parametrize("reducer", REDUCERS)
@pytest.mark.parametrize(("x", "fa", "fb", "y_l", "y_r"), IT2_CASES)
def test_it2_two_rules_by_hand(reducer, x, fa, fb, y_l, y_r):
    ev = build(IT2, kind="it2", reducer=reducer)
    got_l, got_r = ev.evaluate_interval({"x": x})["y"]
    assert float(got_l) == pytest.approx(y_l, abs=1e-12)
    assert float(got_r) == pytest.approx(y_r, abs=1e-12)
    assert value(ev, x=x) == pytest.approx(0.5 * (y_l + y_r), abs=1e-12)  # eq. 15


@pytest.mark.parametrize("reducer", REDUCERS)
def test_reducer_set_in_the_file(reducer):
    ev = build(IT2.replace("controller pair {", f"controller pair {{\n reduce {reducer}"), kind="it2")
    assert ev.reducer == reducer
    got_l, got_r = ev.evaluate_interval({"x": 4.0})["y"]
    assert (float(got_l), float(got_r)) == (pytest.approx(16.0, abs=1e-12), pytest.approx(276 / 7, abs=1e-12))


def test_it2_pair_as_t1_uses_nominal_shapes_and_centres():
    # x = 4: lo .6, hi .4; centres 10 and 50: (6 + 20) / 1
    ev = build(IT2)
    assert value(ev, x=4.0) == pytest.approx(26.0, abs=1e-12)
    y_l, y_r = ev.evaluate_interval({"x": 4.0})["y"]
    assert float(y_l) == float(y_r) == pytest.approx(26.0, abs=1e-12)


def test_unknown_reducer_is_a_compile_error():
    with pytest.raises(CompileError) as info:
        build(IT2, kind="it2", reducer="kmm")
    assert "kmm" in info.value.diagnostics[0].message


def test_it2_hedges_map_interval_bounds():
    # x = 4: lo [.3, .6]. not swaps the bounds: [.4, .7]; very squares them: [.09, .36]
    text = IT2.replace("if x is lo then y is a", "if x is not lo then y is a\n if x is very lo then y is a")
    e = build(text, kind="it2").explain({"x": 4.0})
    assert e.rules[0][2:] == (pytest.approx(0.4, abs=1e-12), pytest.approx(0.7, abs=1e-12))
    assert e.rules[1][2:] == (pytest.approx(0.09, abs=1e-12), pytest.approx(0.36, abs=1e-12))


# ------------------------------------------------------------------------------------------- explain()


@pytest.mark.parametrize("reducer", REDUCERS)
def test_explain_two_rules_by_hand(reducer):
    e = build(IT2, kind="it2", reducer=reducer).explain({"x": 4.0})
    assert e.controller == "pair" and e.kind == "it2"
    assert e.inputs == {"x": 4.0}
    # memberships (lower, upper): lo .6 nominal -> [.3, .6]; hi .4 -> [.2, .4]
    np.testing.assert_allclose(e.memberships["x"]["lo"], (0.3, 0.6), rtol=0, atol=1e-12)
    np.testing.assert_allclose(e.memberships["x"]["hi"], (0.2, 0.4), rtol=0, atol=1e-12)
    assert [r[0] for r in e.rules] == [0, 1]
    np.testing.assert_allclose([r[2:] for r in e.rules], [(0.3, 0.6), (0.2, 0.4)], rtol=0, atol=1e-12)
    out = e.outputs["y"]
    assert out.fired
    assert out.y_l == pytest.approx(16.0, abs=1e-12)
    assert out.y_r == pytest.approx(276 / 7, abs=1e-12)
    assert out.y == pytest.approx(0.5 * (16.0 + 276 / 7), abs=1e-12)
    # items (term, c_lo, c_hi, F_lo, F_hi)
    assert [i[0] for i in out.items] == ["a", "b"]
    np.testing.assert_allclose([i[1:] for i in out.items], [(8, 12, 0.3, 0.6), (40, 60, 0.2, 0.4)],
                               rtol=0, atol=1e-12)
    # y_l: the first L = 1 item in ascending c_lo (a) takes its upper firing;
    # y_r: the items in ascending c_hi from R = 1 on (b) take their upper firing.
    assert out.switch_left == 1
    assert out.switch_right == 1


def _y_from_documented_switches(out) -> tuple[float, float]:
    """Rebuild [y_l, y_r] from an OutputTrace by its documented convention:
    switch_left L: items[0..L-1] in ascending c_lo take their upper firing for y_l;
    switch_right R: items in ascending c_hi from R on take their upper firing for y_r."""
    by_lo = sorted(out.items, key=lambda i: i[1])
    w = [i[4] if k < out.switch_left else i[3] for k, i in enumerate(by_lo)]
    y_l = sum(i[1] * wi for i, wi in zip(by_lo, w)) / sum(w)
    by_hi = sorted(out.items, key=lambda i: i[2])
    w = [i[4] if k >= out.switch_right else i[3] for k, i in enumerate(by_hi)]
    y_r = sum(i[2] * wi for i, wi in zip(by_hi, w)) / sum(w)
    return y_l, y_r


def test_explain_switches_rebuild_the_interval():
    out = build(IT2, kind="it2").explain({"x": 4.0}).outputs["y"]
    y_l, y_r = _y_from_documented_switches(out)
    assert (y_l, y_r) == (pytest.approx(out.y_l, abs=1e-12), pytest.approx(out.y_r, abs=1e-12))


UNFIRED_TERM = """
controller unfired {
    input x in [0, 10] {
        lo  = triangle(0, 0, 10)  fou lower scale 0.5
        hi  = triangle(0, 10, 10) fou lower scale 0.5
        far = triangle(9, 10, 10)
    }
    output y in [-100, 100] {
        b = [40, 60]
        z = -50 +- 1
        a = 10 +- 2
    }
    rules {
        if x is lo  then y is a
        if x is hi  then y is b
        if x is far then y is z
    }
}
"""


def test_explain_switches_with_an_unfired_term_follow_the_documented_convention():
    # Same point as the 2-rule case (x = 4: [y_l, y_r] = [16, 276/7]), plus a term z = [-51, -49] whose rule
    # does not fire (far(4) = 0). By hand, over the fired items (a, b): L = 1, R = 1.
    out = build(UNFIRED_TERM, kind="it2").explain({"x": 4.0}).outputs["y"]
    assert out.y_l == pytest.approx(16.0, abs=1e-12) and out.y_r == pytest.approx(276 / 7, abs=1e-12)
    assert sorted(i[0] for i in out.items) == ["a", "b"]
    assert (out.switch_left, out.switch_right) == (1, 1)
    y_l, y_r = _y_from_documented_switches(out)
    assert (y_l, y_r) == (pytest.approx(16.0, abs=1e-12), pytest.approx(276 / 7, abs=1e-12))


def test_explain_with_an_unfired_term_gives_the_hand_interval():
    for reducer in REDUCERS:
        out = build(UNFIRED_TERM, kind="it2", reducer=reducer).explain({"x": 4.0}).outputs["y"]
        assert out.y_l == pytest.approx(16.0, abs=1e-12), reducer
        assert out.y_r == pytest.approx(276 / 7, abs=1e-12), reducer


def test_explain_rejects_a_batch():
    with pytest.raises(EvaluationError):
        build(IT2, kind="it2").explain({"x": np.array([1.0, 2.0])})


# ==========================================================================================================
# IT2 on rules/attraction.rules
# ==========================================================================================================

D_GRID = np.linspace(0, 700, 15)
PHI_GRID = np.linspace(-np.pi / 2, np.pi / 2, 13)
POINTS = [(50.0, 0.1), (175.0, -0.4), (260.0, 0.7), (430.0, -1.2), (600.0, 1.5), (700.0, 0.0)]


def grid():
    d, phi = np.meshgrid(D_GRID, PHI_GRID, indexing="ij")
    return {"d": d, "phi": phi}


def test_fou_scale_zero_is_exactly_t1(attraction):
    t1 = fuzzyrules.compile(attraction, "attraction", kind="t1").evaluate(grid())
    for reducer in REDUCERS:
        it2 = fuzzyrules.compile(attraction, "attraction", kind="it2", fou_scale=0.0, reducer=reducer)
        got = it2.evaluate(grid())
        for out in ("VR", "VL"):
            assert np.array_equal(got[out], t1[out]), (reducer, out)
        lo, hi = it2.evaluate_interval(grid())["VR"]
        assert np.array_equal(lo, t1["VR"]) and np.array_equal(hi, t1["VR"])


@pytest.mark.parametrize("reducer", REDUCERS)
def test_tiny_fou_scale_is_close_to_t1(attraction, reducer):
    # continuity at fou_scale 0: the footprints and consequent intervals shrink linearly with the scale
    t1 = fuzzyrules.compile(attraction, "attraction", kind="t1").evaluate(grid())
    it2 = fuzzyrules.compile(attraction, "attraction", kind="it2", fou_scale=1e-9, reducer=reducer)
    got = it2.evaluate(grid())
    intervals = it2.evaluate_interval(grid())
    for out in ("VR", "VL"):
        np.testing.assert_allclose(got[out], t1[out], rtol=0, atol=1e-6)
        np.testing.assert_allclose(intervals[out][0], t1[out], rtol=0, atol=1e-6)
        np.testing.assert_allclose(intervals[out][1], t1[out], rtol=0, atol=1e-6)


SCALES = (0.0, 0.5, 1.0, 1.5)


def test_attraction_footprints_are_nested(attraction):
    """Premise of the monotonicity theorem below: for width and sigma FOUs the LMF decreases and the UMF
    increases pointwise with fou_scale (narrower / wider triangles, smaller / larger sigma), and the
    consequent intervals c -+ k d widen."""
    c = attraction.find("attraction")
    for var in c.inputs:
        xs = np.linspace(var.lo, var.hi, 2001)
        for term in var.terms:
            assert term.fou.kind in ("width", "sigma")
            pairs = [interval_pair(term, k) for k in SCALES]
            lows = [p.lower(xs) for p in pairs]
            ups = [p.upper(xs) for p in pairs]
            for k in range(len(SCALES) - 1):
                assert np.all(lows[k + 1] <= lows[k] + 1e-15), (var.name, term.name, SCALES[k + 1])
                assert np.all(ups[k + 1] >= ups[k] - 1e-15), (var.name, term.name, SCALES[k + 1])
    for var in c.outputs:
        for term in var.terms:
            ivs = [consequent_interval(term, k) for k in SCALES]
            assert all(a[0] >= b[0] and a[1] <= b[1] for a, b in zip(ivs, ivs[1:])), term.name


@pytest.mark.parametrize("reducer", REDUCERS)
def test_interval_widens_with_fou_scale(attraction, reducer):
    """Theorem: with nested FOUs (test above) and a monotone t-norm (product), the firing intervals and the
    consequent intervals at a larger fou_scale contain those at a smaller one, so the feasible set of the
    min / max defining y_l / y_r grows: y_l is non-increasing and y_r non-decreasing in fou_scale."""
    d = np.array([p[0] for p in POINTS])
    phi = np.array([p[1] for p in POINTS])
    ys = []
    for k in SCALES:
        ev = fuzzyrules.compile(attraction, "attraction", kind="it2", fou_scale=k, reducer=reducer)
        ys.append(ev.evaluate_interval({"d": d, "phi": phi}))
    for out in ("VR", "VL"):
        for k in range(len(SCALES) - 1):
            lo0, hi0 = ys[k][out]
            lo1, hi1 = ys[k + 1][out]
            assert np.all(lo1 <= lo0 + 1e-12), (out, SCALES[k + 1], lo0, lo1)
            assert np.all(hi1 >= hi0 - 1e-12), (out, SCALES[k + 1], hi0, hi1)
        # and it really widens: at fou_scale 1.5 every point has y_r - y_l > 6 (at least the +-3 consequents)
        lo, hi = ys[-1][out]
        assert np.all(hi - lo > 6.0)


@pytest.mark.parametrize("reducer", REDUCERS)
def test_crisp_output_lies_in_the_interval(attraction, reducer):
    ev = fuzzyrules.compile(attraction, "attraction", kind="it2", reducer=reducer)
    y = ev.evaluate(grid())
    iv = ev.evaluate_interval(grid())
    for out in ("VR", "VL"):
        lo, hi = iv[out]
        assert np.all(lo <= y[out]) and np.all(y[out] <= hi)
        assert np.all(lo < hi)


@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_attraction_is_mirror_symmetric(attraction, kind):
    # The table reads the same backwards with VR and VL swapped, and the phi terms are mirror images:
    # VR(d, phi) = VL(d, -phi).
    ev = fuzzyrules.compile(attraction, "attraction", kind=kind)
    g = grid()
    here = ev.evaluate(g)
    there = ev.evaluate({"d": g["d"], "phi": -g["phi"]})
    np.testing.assert_allclose(here["VR"], there["VL"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(here["VL"], there["VR"], rtol=0, atol=1e-12)
    if kind == "it2":
        a, b = ev.evaluate_interval(g), ev.evaluate_interval({"d": g["d"], "phi": -g["phi"]})
        np.testing.assert_allclose(a["VR"][0], b["VL"][0], rtol=0, atol=1e-12)
        np.testing.assert_allclose(a["VR"][1], b["VL"][1], rtol=0, atol=1e-12)


def test_attraction_t1_by_hand(attraction):
    # d = 350 (M = 1, every other d term 0), phi = 0 (Z = 1; PS, NS = exp(-(pi/6)^2 / (2 .22^2)), and so on).
    # Row M reads NS/M S/F M/F F/F F/M F/S M/NS (NL..PL): VR centres -20 20 40 60 60 60 40,
    # VL centres 40 60 60 60 40 20 -20.
    mu = [math.exp(-((k * math.pi / 6) ** 2) / (2 * 0.22**2)) for k in (-3, -2, -1, 0, 1, 2, 3)]
    vr_centres = [-20, 20, 40, 60, 60, 60, 40]
    vl_centres = [40, 60, 60, 60, 40, 20, -20]
    expected_vr = sum(m * c for m, c in zip(mu, vr_centres)) / sum(mu)
    expected_vl = sum(m * c for m, c in zip(mu, vl_centres)) / sum(mu)
    got = fuzzyrules.compile(attraction, "attraction").evaluate({"d": 350.0, "phi": 0.0})
    assert float(got["VR"]) == pytest.approx(expected_vr, abs=1e-12)
    assert float(got["VL"]) == pytest.approx(expected_vl, abs=1e-12)


# ==========================================================================================================
# Batch semantics, input errors, clamping, no rule firing
# ==========================================================================================================


def test_scalar_inputs_give_0d_arrays():
    out = build(TWO_INPUTS.replace("{t_norm}", "min")).evaluate({"x": 2.0, "z": 6.0})
    assert isinstance(out["y"], np.ndarray) and out["y"].shape == ()
    lo, hi = build(IT2, kind="it2").evaluate_interval({"x": 4.0})["y"]
    assert lo.shape == () and hi.shape == ()


def test_shaped_inputs_give_shaped_outputs():
    ev = build(TWO_INPUTS.replace("{t_norm}", "product"))
    x = np.arange(12, dtype=float).reshape(3, 4) * (10 / 11)
    z = x[::-1, ::-1].copy()
    out = ev.evaluate({"x": x, "z": z})["y"]
    assert out.shape == (3, 4)
    # product t-norm: firings (1-a)(1-b), (1-a)b, a(1-b), ab with a = x/10, b = z/10 (sum 1),
    # so y = 10 (ab - (1-a)(1-b))
    a, b = x / 10, z / 10
    np.testing.assert_allclose(out, 10 * (a * b - (1 - a) * (1 - b)), rtol=0, atol=1e-12)
    lo, hi = build(IT2, kind="it2").evaluate_interval({"x": x})["y"]
    assert lo.shape == hi.shape == (3, 4)


def test_scalar_broadcasts_against_an_array():
    ev = build(TWO_INPUTS.replace("{t_norm}", "product"))
    x = np.array([[0.0, 2.0, 4.0], [6.0, 8.0, 10.0]])
    out = ev.evaluate({"x": x, "z": 6.0})["y"]
    assert out.shape == (2, 3)
    a, b = x / 10, 0.6
    np.testing.assert_allclose(out, 10 * (a * b - (1 - a) * (1 - b)), rtol=0, atol=1e-12)


def _random_points(n=64):
    rng = np.random.default_rng(12345)
    return rng.uniform(0, 700, n), rng.uniform(-np.pi / 2, np.pi / 2, n)


@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_batch_equals_row_by_row_to_rounding(attraction, kind):
    ev = fuzzyrules.compile(attraction, "attraction", kind=kind)
    d, phi = _random_points()
    batch = ev.evaluate_interval({"d": d, "phi": phi})
    for i in range(d.size):
        single = ev.evaluate_interval({"d": d[i], "phi": phi[i]})
        for out in ("VR", "VL"):
            for j in (0, 1):
                assert float(single[out][j]) == pytest.approx(float(batch[out][j][i]), abs=1e-12)


@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_batch_equals_row_by_row_bit_for_bit(attraction, kind):
    ev = fuzzyrules.compile(attraction, "attraction", kind=kind)
    d, phi = _random_points()
    batch = ev.evaluate({"d": d, "phi": phi})
    rows = {out: np.array([float(ev.evaluate({"d": d[i], "phi": phi[i]})[out]) for i in range(d.size)])
            for out in ("VR", "VL")}
    for out in ("VR", "VL"):
        assert np.array_equal(batch[out], rows[out]), out


def _mamdani_batch_and_rows():
    ev = mamdani("if x is lo then y is p\n if x is hi then y is q")
    x = np.linspace(0, 10, 23)
    return ev.evaluate({"x": x})["y"], np.array([float(ev.evaluate({"x": v})["y"]) for v in x])


def test_batch_equals_row_by_row_to_rounding_mamdani():
    batch, rows = _mamdani_batch_and_rows()
    np.testing.assert_allclose(batch, rows, rtol=0, atol=1e-12)


def test_batch_equals_row_by_row_bit_for_bit_mamdani():
    batch, rows = _mamdani_batch_and_rows()
    assert np.array_equal(batch, rows)


def _message(info) -> str:
    return info.value.diagnostics[0].message


def test_missing_input_is_an_error():
    with pytest.raises(EvaluationError) as info:
        build(TWO_INPUTS.replace("{t_norm}", "min")).evaluate({"x": 1.0})
    assert "'z'" in _message(info) and "missing" in _message(info)


def test_unknown_input_is_an_error():
    with pytest.raises(EvaluationError) as info:
        build(TWO_INPUTS.replace("{t_norm}", "min")).evaluate({"x": 1.0, "z": 2.0, "w": 3.0})
    assert "'w'" in _message(info)


@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_nan_input_is_an_error(kind):
    with pytest.raises(EvaluationError) as info:
        ev = build(TWO_INPUTS.replace("{t_norm}", "min"), kind=kind)
        ev.evaluate({"x": np.array([1.0, np.nan]), "z": 2.0})
    assert "'x'" in _message(info) and "NaN" in _message(info)


CLAMP_CASES = [
    # x       bound
    (-5.0,    0.0),
    (-1e9,    0.0),
    (15.0,    10.0),
    (np.inf,  10.0),
]


@pytest.mark.parametrize(("x", "bound"), CLAMP_CASES)
@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_out_of_universe_inputs_are_clamped(x, bound, kind):
    ev = build(IT2, kind=kind)
    assert float(ev.evaluate({"x": x})["y"]) == float(ev.evaluate({"x": bound})["y"])


@pytest.mark.parametrize("x", [-5.0, 15.0])
def test_out_of_universe_inputs_raise_without_clamp(x):
    ev = build(IT2, kind="it2", clamp=False)
    with pytest.raises(EvaluationError) as info:
        ev.evaluate({"x": np.array([4.0, x])})
    assert "'x'" in _message(info) and "outside" in _message(info)
    assert float(ev.evaluate({"x": 10.0})["y"]) == pytest.approx(50.0, abs=1e-12)  # the bound itself is fine


NO_FIRE = """
controller gap {
    WHEN
    input x in [0, 10] { lo = triangle(0, 0, 4)  hi = triangle(8, 10, 10) }
    output y in [0, 100] { a = 10 +- 1  b = 90 +- 1 }
    rules {
        if x is lo then y is a
        if x is hi then y is b
    }
}
"""


@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_no_rule_fires_gives_the_default(kind):
    ev = build(NO_FIRE.replace("WHEN", "when no rule fires: y = -1"), kind=kind)
    # x = 1: only lo fires -> 10 (IT2: [9, 11]); x = 6: nothing fires -> -1; x = 9: only hi -> 90
    got = ev.evaluate({"x": np.array([1.0, 6.0, 9.0])})["y"]
    np.testing.assert_allclose(got, [10.0, -1.0, 90.0], rtol=0, atol=1e-12)
    lo, hi = ev.evaluate_interval({"x": 6.0})["y"]
    assert float(lo) == float(hi) == -1.0


@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_no_rule_fires_with_the_error_policy(kind):
    ev = build(NO_FIRE.replace("WHEN", ""), kind=kind)
    assert float(ev.evaluate({"x": 1.0})["y"]) == pytest.approx(10.0, abs=1e-12)
    with pytest.raises(EvaluationError) as info:
        ev.evaluate({"x": np.array([1.0, 6.0])})
    message = _message(info)
    assert "'gap'" in message and "x=6" in message


def test_no_rule_fires_with_the_explicit_error_policy():
    ev = build(NO_FIRE.replace("WHEN", "when no rule fires: error"))
    with pytest.raises(EvaluationError) as info:
        ev.evaluate({"x": 5.5})
    assert "'gap'" in _message(info) and "x=5.5" in _message(info)
