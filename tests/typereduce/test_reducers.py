"""Tests of the IT2 centre-of-sets type reducers (KM, EKM, EIASC, exhaustive)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzyrules.typereduce import (
    METHODS,
    Interval,
    centroid_interval,
    left_endpoint,
    reduce_interval,
    right_endpoint,
)

# Any numpy RuntimeWarning (0/0, invalid value) is a failure.
pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")

ALL = ("km", "ekm", "eiasc", "exhaustive")
PROPERTY = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def endpoints(c, lo, hi, method):
    c = np.asarray(c, dtype=float)
    lo = np.atleast_2d(np.asarray(lo, dtype=float))
    hi = np.atleast_2d(np.asarray(hi, dtype=float))
    return left_endpoint(c, lo, hi, method), right_endpoint(c, lo, hi, method)


def atol_for(c) -> float:
    return 1e-12 * max(1.0, float(np.max(np.abs(c))))


# ----------------------------------------------------------------------------------------------------------
# hand-computed cases


@pytest.mark.parametrize("method", ALL)
def test_two_items_by_hand(method):
    # c = [1, 3], w_lo = [0.2, 0.4], w_hi = [0.6, 0.8]
    # y_l: k=1 -> (1*0.6 + 3*0.4)/(0.6 + 0.4) = 1.8 (k=0: 1.4/0.6 = 2.333, k=2: 3.0/1.4 = 2.143)
    # y_r: k=1 (item 0 lower, item 1 upper) -> (1*0.2 + 3*0.8)/(0.2 + 0.8) = 2.6, the others 2.143 and 2.333
    left, right = endpoints([1.0, 3.0], [0.2, 0.4], [0.6, 0.8], method)
    assert left.y[0] == pytest.approx(1.8, abs=1e-12)
    assert right.y[0] == pytest.approx(2.6, abs=1e-12)
    assert left.switch[0] == 1 and right.switch[0] == 1


@pytest.mark.parametrize("method", ALL)
def test_three_items_by_hand(method):
    # c = [0, 5, 10], w_lo = [0, 0.5, 0], w_hi = [1, 1, 1]
    # y_l: k=1 -> (0*1 + 5*0.5 + 10*0)/(1 + 0.5 + 0) = 5/3; k=2 -> 5/2; k=0 -> 2.5/0.5 = 5; k=3 -> 15/3 = 5
    # y_r: k=2 (items 0, 1 lower, item 2 upper) -> (0 + 2.5 + 10)/(0 + 0.5 + 1) = 25/3; k=1 -> 15/2
    left, right = endpoints([0.0, 5.0, 10.0], [0.0, 0.5, 0.0], [1.0, 1.0, 1.0], method)
    assert left.y[0] == pytest.approx(5 / 3, abs=1e-12)
    assert right.y[0] == pytest.approx(25 / 3, abs=1e-12)
    assert left.switch[0] == 1 and right.switch[0] == 2


def test_iteration_traces_by_hand():
    # c = [0, 1, 2, 3], w_lo = 0, w_hi = [1, 1, 1, 4]; y_l = 0 (k = 1), y_r = 3 (k = 3)
    c, lo, hi = [0.0, 1.0, 2.0, 3.0], [0.0] * 4, [1.0, 1.0, 1.0, 4.0]
    # KM y_l: w = [.5, .5, .5, 2], y' = 7.5/3.5 = 2.14 -> k=3, y'' = 3/3 = 1 -> k=2, y'' = 0.5 -> k=1, y'' = 0
    #         -> k=1 unchanged: 4 switch-point searches
    # KM y_r: y' = 2.14 -> R=3, w = [0, 0, 0, 4], y'' = 3 -> R=3 unchanged: 2 searches
    left, right = endpoints(c, lo, hi, "km")
    assert (left.y[0], left.switch[0], left.iterations[0]) == (0.0, 1, 4)
    assert (right.y[0], right.switch[0], right.iterations[0]) == (3.0, 3, 2)
    # EKM y_l: k0 = round(4/2.4) = 2, y = 1/2 -> k=1, y = 0 -> k=1: 2 searches
    # EKM y_r: R0 = round(4/1.7) = 2, w = [0, 0, 1, 4], y = 14/5 -> R=3, y = 3 -> R=3: 2 searches
    left, right = endpoints(c, lo, hi, "ekm")
    assert (left.y[0], left.switch[0], left.iterations[0]) == (0.0, 1, 2)
    assert (right.y[0], right.switch[0], right.iterations[0]) == (3.0, 3, 2)
    # EIASC y_l: L=1, a=0, b=1, y=0 <= c_2 = 1: stop; y_r: R=4, a=12, b=4, y=3, R=3, y >= c_3 = 2: stop
    left, right = endpoints(c, lo, hi, "eiasc")
    assert (left.y[0], left.switch[0], left.iterations[0]) == (0.0, 1, 1)
    assert (right.y[0], right.switch[0], right.iterations[0]) == (3.0, 3, 1)


@pytest.mark.parametrize("method", ALL)
def test_negative_consequents_by_hand(method):
    # c = [-3, -1], w_lo = [0.2, 0.4], w_hi = [0.6, 0.8]
    # y_l: (-3*0.6 + -1*0.4)/1.0 = -2.2 (k=0: -1/0.6 = -1.667, k=2: -2.6/1.4 = -1.857)
    # y_r: (-3*0.2 + -1*0.8)/1.0 = -1.4
    left, right = endpoints([-3.0, -1.0], [0.2, 0.4], [0.6, 0.8], method)
    assert left.y[0] == pytest.approx(-2.2, abs=1e-12)
    assert right.y[0] == pytest.approx(-1.4, abs=1e-12)


@pytest.mark.parametrize("method", ALL)
def test_tied_consequents_by_hand(method):
    # c = [1, 1, 3, 3], w_lo = [0.1, 0.2, 0.3, 0.4], w_hi = [0.5, 0.6, 0.7, 0.8]
    # y_l: c=1 items upper, c=3 items lower -> (1*1.1 + 3*0.7)/(1.1 + 0.7) = 3.2/1.8 = 16/9
    # y_r: c=1 items lower, c=3 items upper -> (1*0.3 + 3*1.5)/(0.3 + 1.5) = 4.8/1.8 = 8/3
    left, right = endpoints([1.0, 1.0, 3.0, 3.0], [0.1, 0.2, 0.3, 0.4], [0.5, 0.6, 0.7, 0.8], method)
    assert left.y[0] == pytest.approx(16 / 9, abs=1e-12)
    assert right.y[0] == pytest.approx(8 / 3, abs=1e-12)
    # all c equal: any weights give c
    left, right = endpoints([2.0, 2.0, 2.0], [0.0, 0.1, 0.3], [0.4, 0.1, 0.9], method)
    assert left.y[0] == pytest.approx(2.0, abs=1e-12) and right.y[0] == pytest.approx(2.0, abs=1e-12)


@pytest.mark.parametrize("method", ALL)
def test_single_item(method):
    left, right = endpoints([3.0], [0.2], [0.7], method)
    assert left.y[0] == pytest.approx(3.0, abs=1e-12) and right.y[0] == pytest.approx(3.0, abs=1e-12)
    assert 0 <= left.switch[0] <= 1 and 0 <= right.switch[0] <= 1
    # only the upper firing is positive
    left, right = endpoints([-7.5], [0.0], [0.3], method)
    assert left.y[0] == -7.5 and right.y[0] == -7.5
    assert left.switch[0] == 1 and right.switch[0] == 0  # the item takes w_hi in both conventions


@pytest.mark.parametrize("method", ALL)
def test_nothing_fires_gives_nan(method):
    c = [0.0, 1.0, 2.0]
    lo = np.array([[0.0, 0.0, 0.0], [0.1, 0.2, 0.0], [0.0, 0.0, 0.0]])
    hi = np.array([[0.0, 0.0, 0.0], [0.3, 0.2, 0.5], [0.0, 0.0, 0.0]])
    for end in endpoints(c, lo, hi, method):
        assert np.isnan(end.y[[0, 2]]).all() and np.isfinite(end.y[1])
        assert end.switch.tolist()[0::2] == [-1, -1] and end.switch[1] >= 0
        assert end.iterations.tolist()[0::2] == [0, 0]
    iv = reduce_interval([1.0, 0.0], [2.0, 1.0], [0.0, 0.0], [0.0, 0.0], method)
    assert np.isnan(iv.y_l[0]) and np.isnan(iv.y_r[0]) and np.isnan(iv.y[0])
    assert not iv.upper_masks()[0].any() and not iv.upper_masks()[1].any()


@pytest.mark.parametrize("method", ALL)
def test_zero_lower_firing(method):
    # w_lo = 0: y_l is the c of the first firing item, y_r the c of the last one
    c = [1.0, 2.0, 4.0]
    lo = np.zeros((3, 3))
    hi = np.array([[0.5, 1.0, 0.25], [0.0, 1.0, 0.25], [0.5, 1.0, 0.0]])
    left, right = endpoints(c, lo, hi, method)
    np.testing.assert_allclose(left.y, [1.0, 2.0, 1.0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(right.y, [4.0, 4.0, 2.0], rtol=0, atol=1e-12)
    # with w_hi_0 = 0 the switch must put item 1 on its upper firing, else 0/0
    assert left.switch[1] >= 2


@pytest.mark.parametrize("method", ALL)
def test_zero_width_equals_type1_by_hand(method):
    # w = [0.2, 0.5, 0.3], c = [-1, 2, 6]: (-0.2 + 1.0 + 1.8)/1.0 = 2.6
    left, right = endpoints([-1.0, 2.0, 6.0], [0.2, 0.5, 0.3], [0.2, 0.5, 0.3], method)
    assert left.y[0] == pytest.approx(2.6, abs=1e-12) and right.y[0] == pytest.approx(2.6, abs=1e-12)


@pytest.mark.parametrize("method", ALL)
def test_dominant_item_does_not_hide_the_optimum(method):
    # Row 0: c = [0, 1, 2], w_lo = [1e-30, 0, 0], w_hi = [1e-30, 1, 0].
    #   y_l: item 1 at its lower firing 0 leaves item 0 alone -> y_l = 0 exactly.
    #   The KM start y' = 0.5/(0.5 + 1e-30) rounds to 1.0 = c_1, and with item 1 upper y'' = 1/(1 + 1e-30)
    #   rounds to 1.0 again: comparing c_k <= fl(y) naively stops there, at 1 instead of 0.
    #   y_r: item 1 upper -> 1/(1 + 1e-30) = 1 - 1e-30, i.e. 1.0 in floating point.
    # Row 1 is its mirror image: y_l = 1 + 1e-30 -> 1.0, y_r = 2.
    c = [0.0, 1.0, 2.0]
    lo = [[1e-30, 0.0, 0.0], [0.0, 0.0, 1e-30]]
    hi = [[1e-30, 1.0, 0.0], [0.0, 1.0, 1e-30]]
    left, right = endpoints(c, lo, hi, method)
    np.testing.assert_allclose(left.y, [0.0, 1.0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(right.y, [1.0, 2.0], rtol=0, atol=1e-12)


def test_unknown_method_names_the_valid_ones():
    with pytest.raises(ValueError, match="km, ekm, eiasc, exhaustive"):
        left_endpoint([0.0, 1.0], [[0.1, 0.2]], [[0.3, 0.4]], method="wm")
    with pytest.raises(ValueError, match="km, ekm, eiasc, exhaustive"):
        reduce_interval([0.0], [1.0], [0.1], [0.3], method="KM")
    assert set(METHODS) == set(ALL)


@pytest.mark.parametrize(
    "c, lo, hi",
    [
        ([1.0, 0.0], [[0.1, 0.1]], [[0.2, 0.2]]),  # unsorted
        ([0.0, 1.0], [[0.3, 0.1]], [[0.2, 0.2]]),  # w_lo > w_hi
        ([0.0, 1.0], [[-0.1, 0.1]], [[0.2, 0.2]]),  # negative firing
        ([0.0, 1.0], [0.1, 0.1], [0.2, 0.2]),  # 1-D firing (endpoint functions want (N, M))
        ([0.0, 1.0], [[np.nan, 0.1]], [[0.2, 0.2]]),  # nan firing
    ],
)
def test_invalid_inputs_raise(c, lo, hi):
    with pytest.raises(ValueError):
        left_endpoint(c, lo, hi)


def test_reduce_interval_sorts_and_maps_back():
    # unsorted consequents: item order 2, 0, 1 by c_lo
    c_lo = np.array([1.0, 3.0, -2.0])
    c_hi = np.array([1.5, 3.0, 4.0])  # sorted by c_hi: 0, 1, 2
    lo = np.array([0.2, 0.1, 0.3])
    hi = np.array([0.6, 0.5, 0.9])
    iv = reduce_interval(c_lo, c_hi, lo, hi)
    assert isinstance(iv, Interval)
    assert iv.y_l.shape == (1,) and iv.y_r.shape == (1,)
    np.testing.assert_array_equal(iv.left_order, [2, 0, 1])
    np.testing.assert_array_equal(iv.right_order, [0, 1, 2])
    sorted_left = left_endpoint(c_lo[[2, 0, 1]], lo[None, [2, 0, 1]], hi[None, [2, 0, 1]])
    assert iv.y_l[0] == sorted_left.y[0]
    assert iv.y[0] == pytest.approx((iv.y_l[0] + iv.y_r[0]) / 2, abs=1e-15)
    # the masks select w_hi, in original order, and reproduce the endpoints
    up_l, up_r = iv.upper_masks()
    w_l = np.where(up_l[0], hi, lo)
    w_r = np.where(up_r[0], hi, lo)
    assert iv.y_l[0] == pytest.approx(float(c_lo @ w_l / w_l.sum()), abs=1e-12)
    assert iv.y_r[0] == pytest.approx(float(c_hi @ w_r / w_r.sum()), abs=1e-12)


def test_centroid_interval_of_symmetric_set_is_symmetric():
    x = np.linspace(-1.0, 1.0, 21)
    mu_hi = 1.0 - 0.5 * np.abs(x)
    mu_lo = 0.5 * mu_hi
    for method in ALL:
        iv = centroid_interval(x, mu_lo, mu_hi, method)
        assert iv.y_l[0] < 0 < iv.y_r[0]
        assert iv.y_l[0] == pytest.approx(-iv.y_r[0], abs=1e-12)
        assert iv.y[0] == pytest.approx(0.0, abs=1e-12)


# ----------------------------------------------------------------------------------------------------------
# random problems


@st.composite
def problems(draw, max_m=40, max_n=50, sort=True):
    """(c, w_lo, w_hi) with exact zeros, ties, zero-width intervals, negative universes and dead rows."""
    m = draw(st.integers(1, max_m))
    n = draw(st.integers(1, max_n))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    scale = draw(st.sampled_from([1.0, 10.0, 1000.0]))
    offset = draw(st.sampled_from([0.0, -1.0, 1.0, -5.0]))  # -5 * scale: an all-negative universe
    if draw(st.booleans()):
        c = (rng.integers(-3, 4, m) + offset) * scale  # many ties
    else:
        c = (rng.uniform(-1.0, 1.0, m) + offset) * scale
    if sort:
        c = np.sort(c)
    p_fire = draw(st.sampled_from([1.0, 0.8, 0.4, 0.1]))
    p_lo_zero = draw(st.sampled_from([0.0, 0.3, 1.0]))
    p_equal = draw(st.sampled_from([0.0, 0.3, 1.0]))
    hi = rng.uniform(0.0, 1.0, (n, m)) * (rng.random((n, m)) < p_fire)
    if draw(st.booleans()):
        hi = np.round(hi, 1)  # repeated firing values
    spread = draw(st.sampled_from([0.0, 0.0, 40.0]))
    hi = hi * 10.0 ** rng.uniform(-spread, 0.0, (n, m))  # firing over 40 decades, like far Gaussian tails
    frac = rng.uniform(0.0, 1.0, (n, m))
    frac[rng.random((n, m)) < p_lo_zero] = 0.0
    frac[rng.random((n, m)) < p_equal] = 1.0
    lo = hi * frac
    return c, lo, hi


@PROPERTY
@given(problems())
def test_methods_agree_with_exhaustive(problem):
    c, lo, hi = problem
    atol = atol_for(c)
    dead = ~(hi > 0).any(axis=1)
    ref_l, ref_r = endpoints(c, lo, hi, "exhaustive")
    for method in ("km", "ekm", "eiasc"):
        left, right = endpoints(c, lo, hi, method)
        for end, ref in ((left, ref_l), (right, ref_r)):
            np.testing.assert_array_equal(np.isnan(end.y), dead)
            np.testing.assert_allclose(end.y[~dead], ref.y[~dead], rtol=0, atol=atol)
            assert (end.switch[dead] == -1).all() and (end.iterations[dead] == 0).all()
            assert ((end.switch[~dead] >= 0) & (end.switch[~dead] <= c.size)).all()
            assert (end.iterations[~dead] >= 1).all() and (end.iterations <= c.size + 2).all()
    # the endpoints lie inside the consequent range
    alive = ~dead
    assert (ref_l.y[alive] >= c.min() - atol).all() and (ref_r.y[alive] <= c.max() + atol).all()


@PROPERTY
@given(problems(max_n=10))
def test_switch_reproduces_y(problem):
    c, lo, hi = problem
    alive = (hi > 0).any(axis=1)
    pos = np.arange(c.size)
    for method in ALL:
        left, right = endpoints(c, lo, hi, method)
        # vectorised recomputation with the documented convention (sums in item order): exact
        w_l = np.where(pos < left.switch[:, None], hi, lo)[alive]
        w_r = np.where(pos < right.switch[:, None], lo, hi)[alive]
        in_order = lambda a: np.cumsum(a, axis=1)[:, -1]  # noqa: E731  (cumsum adds strictly left to right)
        np.testing.assert_array_equal(left.y[alive], in_order(w_l * c) / in_order(w_l))
        np.testing.assert_array_equal(right.y[alive], in_order(w_r * c) / in_order(w_r))
        # independent plain-Python recomputation, correctly rounded sums
        for row in np.flatnonzero(alive):
            for end, first, rest in ((left, hi, lo), (right, lo, hi)):
                k = int(end.switch[row])
                w = [first[row, i] if i < k else rest[row, i] for i in range(c.size)]
                y = math.fsum(ci * wi for ci, wi in zip(c, w)) / math.fsum(w)
                assert abs(end.y[row] - y) <= 1e-14 * max(1.0, float(np.abs(c).max()))


def vertex_brute_force(c_lo, c_hi, lo, hi):
    """min / max over all 2^M vertex choices w_i in {w_lo_i, w_hi_i}, plain Python; None if nothing fires."""
    best_l, best_r = math.inf, -math.inf
    for choice in itertools.product((False, True), repeat=len(c_lo)):
        w = [h if up else lw for up, lw, h in zip(choice, lo, hi)]
        den = sum(w)
        if den == 0.0:
            continue
        best_l = min(best_l, sum(ci * wi for ci, wi in zip(c_lo, w)) / den)
        best_r = max(best_r, sum(ci * wi for ci, wi in zip(c_hi, w)) / den)
    return (None, None) if best_l == math.inf else (best_l, best_r)


@PROPERTY
@given(problems(max_m=8, max_n=3, sort=False), st.lists(st.sampled_from([0.0, 0.1, 1.0]), min_size=8, max_size=8))
def test_vertex_brute_force_oracle(problem, widths):
    c_lo, lo, hi = problem
    c_hi = c_lo + np.array(widths[: c_lo.size]) * max(1.0, float(np.abs(c_lo).max()))
    atol = atol_for(c_hi)
    for method in ALL:
        iv = reduce_interval(c_lo, c_hi, lo, hi, method)
        for row in range(lo.shape[0]):
            y_l, y_r = vertex_brute_force(c_lo.tolist(), c_hi.tolist(), lo[row].tolist(), hi[row].tolist())
            if y_l is None:
                assert np.isnan(iv.y_l[row]) and np.isnan(iv.y_r[row])
            else:
                assert abs(iv.y_l[row] - y_l) <= atol and abs(iv.y_r[row] - y_r) <= atol


@PROPERTY
@given(problems(sort=False), st.integers(0, 3))
def test_interval_is_ordered(problem, width_steps):
    c_lo, lo, hi = problem
    c_hi = c_lo + width_steps * 0.25 * max(1.0, float(np.abs(c_lo).max()))
    atol = atol_for(c_hi)
    for method in ALL:
        iv = reduce_interval(c_lo, c_hi, lo, hi, method)
        alive = ~np.isnan(iv.y_l)
        assert (iv.y_l[alive] <= iv.y_r[alive] + atol).all()
        np.testing.assert_array_equal(alive, ~np.isnan(iv.y_r))


@PROPERTY
@given(problems())
def test_zero_width_is_type1_weighted_average(problem):
    c, _, hi = problem
    alive = (hi > 0).any(axis=1)
    t1 = (hi[alive] * c).sum(axis=1) / hi[alive].sum(axis=1)
    for method in ALL:
        left, right = endpoints(c, hi, hi, method)
        np.testing.assert_allclose(left.y[alive], t1, rtol=0, atol=atol_for(c))
        np.testing.assert_allclose(right.y[alive], t1, rtol=0, atol=atol_for(c))


@PROPERTY
@given(problems(max_n=20), st.integers(0, 2**32 - 1))
def test_widening_the_firing_widens_the_interval(problem, seed):
    # the min (max) over a larger box of weights can only be lower (higher)
    c, lo, hi = problem
    rng = np.random.default_rng(seed)
    hi2 = hi + rng.uniform(0.0, 0.5, hi.shape) * (rng.random(hi.shape) < 0.3)
    lo2 = lo * np.where(rng.random(lo.shape) < 0.3, rng.uniform(0.0, 1.0, lo.shape), 1.0)
    alive = (hi > 0).any(axis=1)
    atol = atol_for(c)
    for method in ALL:
        left, right = endpoints(c, lo, hi, method)
        left2, right2 = endpoints(c, lo2, hi2, method)
        assert (left2.y[alive] <= left.y[alive] + atol).all()
        assert (right2.y[alive] >= right.y[alive] - atol).all()


def test_batch_rows_are_independent():
    rng = np.random.default_rng(7)
    c = np.sort(rng.uniform(-2, 2, 12))
    hi = rng.uniform(0, 1, (30, 12))
    lo = hi * rng.uniform(0, 1, (30, 12))
    for method in ALL:
        left, right = endpoints(c, lo, hi, method)
        for row in (0, 13, 29):
            one_l, one_r = endpoints(c, lo[row], hi[row], method)
            assert one_l.y[0] == left.y[row] and one_r.y[0] == right.y[row]
            assert one_l.switch[0] == left.switch[row] and one_r.switch[0] == right.switch[row]


# ----------------------------------------------------------------------------------------------------------
# third-party oracle


@pytest.mark.filterwarnings("ignore")  # PyIT2FLS's own numpy warnings are not ours
@pytest.mark.parametrize("name, method", [("KM_algorithm", "km"), ("EIASC_algorithm", "eiasc")])
def test_against_pyit2fls(name, method):
    pyit2fls = pytest.importorskip("pyit2fls")
    reference = getattr(pyit2fls, name)
    rng = np.random.default_rng(2024)
    for _ in range(150):
        m = int(rng.integers(2, 30))
        c_lo = rng.uniform(-5.0, 5.0, m)
        c_hi = c_lo + rng.uniform(0.0, 2.0, m)
        hi = rng.uniform(0.0, 1.0, m)
        lo = hi * rng.uniform(0.0, 1.0, m)
        if name == "KM_algorithm":
            lo = np.maximum(lo, 1e-3)  # its KM mishandles an all-zero lower firing; keep away from it
            hi = np.maximum(hi, lo)
        expected_l, expected_r = reference(np.column_stack([c_lo, c_hi, lo, hi]))
        iv = reduce_interval(c_lo, c_hi, lo, hi, method)
        assert abs(iv.y_l[0] - expected_l) <= 1e-12 * 5 and abs(iv.y_r[0] - expected_r) <= 1e-12 * 7
