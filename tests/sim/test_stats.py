"""Paired statistics: normal quantile, Wilson and bootstrap intervals, Wilcoxon (exact, normal), summaries."""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest

from fuzzyrules.sim import stats
from fuzzyrules.sim.stats import (
    bootstrap_ci, paired_summary, wilcoxon_signed_rank, wilson_interval, z_quantile,
)


def phi(x: float) -> float:
    return 0.5 * (1.0 + math.erf(x / math.sqrt(2.0)))


# ---------------------------------------------------------------- z_quantile


@pytest.mark.parametrize("p, z", [(0.975, 1.959963984540054), (0.5, 0.0), (0.995, 2.5758293035489004),
                                  (0.95, 1.6448536269514722), (0.9, 1.2815515655446004),
                                  (0.001, -3.090232306167813), (1e-10, -6.361340902404056)])
def test_z_quantile_known_values(p, z):
    assert z_quantile(p) == pytest.approx(z, abs=1e-9)


def test_z_quantile_inverts_the_cdf_and_is_odd():
    for p in np.r_[np.geomspace(1e-15, 0.02, 20), np.linspace(0.02, 0.98, 49)]:
        assert phi(z_quantile(p)) == pytest.approx(p, rel=1e-12)
        if p >= 1e-6:  # 1 - p is exact enough
            assert z_quantile(1 - p) == pytest.approx(-z_quantile(p), rel=1e-9, abs=1e-12)
    assert (z_quantile(0.0), z_quantile(1.0)) == (-math.inf, math.inf)
    assert math.isnan(z_quantile(1.5)) and math.isnan(z_quantile(-0.1))


# ---------------------------------------------------------------- Wilson


def test_wilson_by_hand():
    z = 1.959963984540054
    p, n = 0.8, 10
    centre = (p + z**2 / (2 * n)) / (1 + z**2 / n)
    half = z / (1 + z**2 / n) * math.sqrt(p * (1 - p) / n + z**2 / (4 * n**2))
    assert wilson_interval(8, 10) == pytest.approx((centre - half, centre + half), abs=1e-12)
    assert wilson_interval(8, 10) == pytest.approx((0.4901624715366418, 0.9433178485456247), abs=1e-12)


def test_wilson_edges_and_levels():
    lo, hi = wilson_interval(0, 20)
    assert lo == 0.0 and 0 < hi < 0.2
    lo, hi = wilson_interval(20, 20)
    assert hi == 1.0 and 0.8 < lo < 1
    assert all(math.isnan(v) for v in wilson_interval(0, 0))
    narrow, wide = wilson_interval(30, 50, level=0.9), wilson_interval(30, 50, level=0.99)
    assert wide[0] < narrow[0] < 0.6 < narrow[1] < wide[1]
    with pytest.raises(ValueError):
        wilson_interval(11, 10)


# ---------------------------------------------------------------- bootstrap


def test_bootstrap_is_deterministic_and_seeded():
    x = np.random.default_rng(1).normal(size=40)
    assert bootstrap_ci(x, seed=3) == bootstrap_ci(x, seed=3)
    assert bootstrap_ci(x, seed=3) != bootstrap_ci(x, seed=4)
    lo, hi = bootstrap_ci(x)
    assert lo < x.mean() < hi


def test_bootstrap_does_not_depend_on_the_chunk_size(monkeypatch):
    x = np.random.default_rng(2).normal(size=37)
    whole = bootstrap_ci(x, np.median, resamples=3000)
    monkeypatch.setattr(stats, "_CHUNK_ELEMENTS", 37 * 7)
    assert bootstrap_ci(x, np.median, resamples=3000) == whole


def test_bootstrap_edge_cases_and_statistics_without_axis():
    assert bootstrap_ci([4.0] * 9) == (4.0, 4.0)
    assert all(math.isnan(v) for v in bootstrap_ci([]))
    x = np.random.default_rng(5).exponential(size=25)
    by_row = bootstrap_ci(x, lambda row: float(np.mean(row)), resamples=500)
    assert by_row == pytest.approx(bootstrap_ci(x, np.mean, resamples=500), rel=1e-12)
    lo, hi = bootstrap_ci(x, np.median, level=0.5)
    wide = bootstrap_ci(x, np.median, level=0.99)
    assert wide[0] <= lo <= hi <= wide[1]


def test_bootstrap_ci_covers_the_true_mean_about_95_percent_of_the_time():
    rng = np.random.default_rng(2024)
    covered = 0
    for experiment in range(200):
        sample = rng.normal(5.0, 2.0, 40)
        lo, hi = bootstrap_ci(sample, resamples=2000, seed=experiment)
        covered += lo <= 5.0 <= hi
    assert 0.90 <= covered / 200 <= 0.99


# ---------------------------------------------------------------- Wilcoxon


def enumerated_p(differences) -> tuple[float, float]:
    """min(W+, W-) and the two-sided p: the share of all 2^n sign patterns at least as far from n(n+1)/4."""
    d = [x for x in differences if x != 0]
    order = sorted(range(len(d)), key=lambda i: abs(d[i]))
    rank = {i: k + 1 for k, i in enumerate(order)}  # distinct magnitudes only
    n = len(d)
    w = sum(rank[i] for i in range(n) if d[i] > 0)
    mean = n * (n + 1) / 4
    patterns = list(itertools.product((0, 1), repeat=n))
    extreme = sum(abs(sum(k + 1 for k in range(n) if s[k]) - mean) >= abs(w - mean) for s in patterns)
    return min(w, n * (n + 1) / 2 - w), extreme / len(patterns)


@pytest.mark.parametrize("d", [
    [1.0, -2.0, 3.0, 4.0],  # W+ = 8: patterns with W+ in {0, 1, 2, 8, 9, 10}: 6/16
    [0.5, 1.5, 2.5, 3.5],  # all positive: 2/16
    [-1.0, 2.0, -3.0, 4.0],  # W+ = 6, W- = 4
    [1.0, 2.0, -3.0, -4.0],  # W+ = 3
    [3.1, -0.2, 1.7, -4.4, 2.2],
    [-1.0, -2.0, -3.0, -4.0, -5.0],  # 2/32
    [1.0, -2.0, -3.0, 4.0, 5.0],  # W+ = 10, W- = 5
    [0.3, 0.1, -0.2, 0.5, -0.4],
])
def test_exact_p_value_against_enumeration(d):
    statistic, p = wilcoxon_signed_rank(d)
    want_statistic, want_p = enumerated_p(d)
    assert statistic == want_statistic
    assert p == pytest.approx(want_p, abs=1e-15)


def test_exact_p_value_by_hand():
    assert wilcoxon_signed_rank([1.0, -2.0, 3.0, 4.0]) == (2.0, 0.375)
    assert wilcoxon_signed_rank([1.0, 2.0, 3.0, 4.0, 5.0]) == (0.0, 0.0625)


def test_zeros_are_dropped_and_nothing_left_means_no_evidence():
    without = wilcoxon_signed_rank([1.0, -2.0, 3.0, 4.0])
    assert wilcoxon_signed_rank([0.0, 1.0, -2.0, 0.0, 3.0, 4.0]) == without
    assert wilcoxon_signed_rank([0.0, 0.0]) == (0.0, 1.0)
    assert wilcoxon_signed_rank([]) == (0.0, 1.0)


def test_all_sign_patterns_of_random_small_samples():
    rng = np.random.default_rng(9)
    for n in (4, 5, 6, 8):
        for _ in range(5):
            d = rng.normal(0.4, 1.0, n)
            assert wilcoxon_signed_rank(d)[1] == pytest.approx(enumerated_p(d)[1], abs=1e-15)


def test_normal_approximation_is_close_to_exact_at_n_25():
    rng = np.random.default_rng(11)
    worst = 0.0
    for _ in range(100):
        d = rng.normal(rng.uniform(0.0, 0.8), 1.0, 25)
        exact = wilcoxon_signed_rank(d, method="exact")
        approx = wilcoxon_signed_rank(d, method="approx")
        assert exact[0] == approx[0]
        worst = max(worst, abs(exact[1] - approx[1]))
    assert worst < 0.01


def test_method_choice_and_ties():
    rng = np.random.default_rng(12)
    d = rng.normal(size=26)
    assert wilcoxon_signed_rank(d) == wilcoxon_signed_rank(d, method="approx")
    small = d[:25]
    assert wilcoxon_signed_rank(small) == wilcoxon_signed_rank(small, method="exact")
    tied = [1.0, -1.0, 2.0, 2.0, 3.0, -4.0]  # ranks 1.5, 1.5, 3.5, 3.5, 5, 6: W+ = 13.5, W- = 7.5
    statistic, p = wilcoxon_signed_rank(tied)
    assert statistic == 7.5
    n, ties = 6, (2**3 - 2) * 2
    sd = math.sqrt(n * (n + 1) * (2 * n + 1) / 24 - ties / 48)
    assert p == pytest.approx(math.erfc((abs(13.5 - 10.5) - 0.5) / sd / math.sqrt(2)), rel=1e-12)
    with pytest.raises(ValueError, match="tied"):
        wilcoxon_signed_rank(tied, method="exact")
    with pytest.raises(ValueError, match="method"):
        wilcoxon_signed_rank([1.0], method="nope")


def test_agrees_with_scipy():
    scipy_stats = pytest.importorskip("scipy.stats")
    rng = np.random.default_rng(13)
    for n, method in ((6, "exact"), (15, "exact"), (25, "exact"), (30, "approx"), (120, "approx")):
        for _ in range(5):
            d = rng.normal(0.3, 1.0, n)
            ours = wilcoxon_signed_rank(d)
            theirs = scipy_stats.wilcoxon(d, method=method, correction=True)
            assert ours[0] == pytest.approx(theirs.statistic)
            assert ours[1] == pytest.approx(theirs.pvalue, rel=1e-9)
    d = np.round(rng.normal(0.3, 1.0, 60), 1)  # many ties and some zeros
    ours = wilcoxon_signed_rank(d)
    theirs = scipy_stats.wilcoxon(d, method="approx", correction=True, zero_method="wilcox")
    assert ours == pytest.approx((theirs.statistic, theirs.pvalue), rel=1e-9)
    for successes, n in ((8, 10), (0, 7), (33, 50)):
        ci = scipy_stats.binomtest(successes, n).proportion_ci(method="wilson")
        assert wilson_interval(successes, n) == pytest.approx((ci.low, ci.high), abs=1e-12)
    assert z_quantile(0.975) == pytest.approx(scipy_stats.norm.ppf(0.975), abs=1e-14)


# ---------------------------------------------------------------- paired_summary


def test_paired_summary_by_hand():
    t1 = [10.0, 12.0, None, 9.0, 11.0, 20.0]
    it2 = [9.0, 12.0, 5.0, math.nan, 12.0, 16.0]  # pairs used: (10, 9), (12, 12), (11, 12), (20, 16)
    s = paired_summary(t1, it2, resamples=2000)
    assert (s["n"], s["dropped"]) == (4, 2)
    assert s["mean"] == pytest.approx(1.0) and s["median"] == pytest.approx(0.5)
    assert (s["mean_t1"], s["mean_it2"]) == pytest.approx((13.25, 12.25))
    assert s["relative_mean_percent"] == pytest.approx(100 * (1 / 9 + 0 - 1 / 12 + 4 / 16) / 4)
    assert (s["wins_it2"], s["losses_it2"], s["ties"]) == (2, 1, 1)
    assert s["win_rate_it2"] == pytest.approx(2.5 / 4)
    assert (s["wilcoxon_statistic"], s["p_value"]) == wilcoxon_signed_rank([1.0, 0.0, -1.0, 4.0])
    lo, hi = s["mean_ci"]
    assert -1.0 <= lo <= 1.0 <= hi <= 4.0
    json.dumps(s, allow_nan=False)


def test_paired_summary_options():
    t1, it2 = [10.0, 12.0, 9.0], [8.0, 12.0, 10.0]
    higher = paired_summary(t1, it2, lower_is_better=False, resamples=200)
    assert (higher["wins_it2"], higher["losses_it2"], higher["ties"]) == (1, 1, 1)
    by_t1 = paired_summary(t1, it2, relative_to="t1", resamples=200)
    assert by_t1["relative_mean_percent"] == pytest.approx(100 * (2 / 10 + 0 - 1 / 9) / 3)
    zero_ref = paired_summary([1.0, 2.0], [0.0, 1.0], resamples=200)
    assert zero_ref["relative_mean_percent"] is None  # it would divide by 0
    with pytest.raises(ValueError):
        paired_summary([1.0], [1.0, 2.0])


def test_paired_summary_with_nothing_or_one_pair():
    empty = paired_summary([None, 1.0], [2.0, None])
    assert empty["n"] == 0 and empty["dropped"] == 2 and empty["mean"] is None and empty["p_value"] is None
    json.dumps(empty, allow_nan=False)
    one = paired_summary([3.0], [2.0])
    assert one["n"] == 1 and one["mean"] == 1.0 and one["mean_ci"] is None and one["win_rate_it2"] == 1.0
    json.dumps(one, allow_nan=False)


def test_paired_summary_is_deterministic_and_fast_enough():
    rng = np.random.default_rng(4)
    t1, it2 = rng.normal(500, 30, 400), rng.normal(495, 30, 400)
    a = paired_summary(list(t1), list(it2))
    assert a == paired_summary(list(t1), list(it2))
    assert a["mean_ci"][0] < a["mean"] < a["mean_ci"][1]
