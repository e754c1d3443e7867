"""Paired comparison statistics for T1 against IT2 on the same seeds (PAPER-NOTES 4.2 item 4), numpy only.

* `bootstrap_ci`: percentile bootstrap of any statistic that takes ``axis=``, vectorised over resamples.
* `wilson_interval`: the Wilson score interval of a binomial proportion (success rates).
* `wilcoxon_signed_rank`: two-sided signed-rank test of paired differences. Zeros are dropped (Wilcoxon's
  method), tied |d| get average ranks. The p-value is **exact** (the null distribution of W+ counted by
  dynamic programming over rank sums, all 2^n sign patterns) when n <= 25 and there are no ties, and
  otherwise from the **normal approximation** with the tie correction of the variance and a continuity
  correction of 1/2.
* `paired_summary`: the table row of one metric: mean and median difference with bootstrap CIs, mean relative
  difference, IT2's win rate, the Wilcoxon p-value.
* `z_quantile`: the standard normal quantile (Acklam's rational approximation, polished by one Halley step
  on `math.erfc`: about 1e-15 relative error).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Literal

import numpy as np

__all__ = ["bootstrap_ci", "paired_summary", "wilcoxon_signed_rank", "wilson_interval", "z_quantile"]

EXACT_MAX_N = 25
"""Largest number of non-zero differences for which `wilcoxon_signed_rank` computes the exact p-value."""

_CHUNK_ELEMENTS = 2**20  # resampled values held at once by `bootstrap_ci` (8 MB)

# ---------------------------------------------------------------- normal distribution

_A = (-3.969683028665376e01, 2.209460984245205e02, -2.759285104469687e02, 1.383577518672690e02,
      -3.066479806614716e01, 2.506628277459239e00)
_B = (-5.447609879822406e01, 1.615858368580409e02, -1.556989798598866e02, 6.680131188771972e01,
      -1.328068155288572e01)
_C = (-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e00, -2.549732539343734e00,
      4.374664141464968e00, 2.938163982698783e00)
_D = (7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e00, 3.754408661907416e00)
_P_LOW = 0.02425


def _norm_cdf(x: float) -> float:
    return 0.5 * math.erfc(-x / math.sqrt(2.0))


def z_quantile(p: float) -> float:
    """The x with Phi(x) = p for the standard normal Phi; -inf at 0, inf at 1, nan outside [0, 1]."""
    p = float(p)
    if not 0.0 <= p <= 1.0:
        return math.nan
    if p == 0.0:
        return -math.inf
    if p == 1.0:
        return math.inf
    if p > 0.5:  # symmetry: the lower tail is where erfc is accurate
        return -z_quantile(1.0 - p)
    if p < _P_LOW:
        q = math.sqrt(-2.0 * math.log(p))
        x = (((((_C[0] * q + _C[1]) * q + _C[2]) * q + _C[3]) * q + _C[4]) * q + _C[5]) / (
            (((_D[0] * q + _D[1]) * q + _D[2]) * q + _D[3]) * q + 1.0)
    else:
        q = p - 0.5
        r = q * q
        x = (((((_A[0] * r + _A[1]) * r + _A[2]) * r + _A[3]) * r + _A[4]) * r + _A[5]) * q / (
            ((((_B[0] * r + _B[1]) * r + _B[2]) * r + _B[3]) * r + _B[4]) * r + 1.0)
    # one Halley step on f(x) = Phi(x) - p (Acklam's refinement): relative error 1e-9 -> ~1e-15
    e = _norm_cdf(x) - p
    u = e * math.sqrt(2.0 * math.pi) * math.exp(0.5 * x * x)
    return x - u / (1.0 + 0.5 * x * u)


def _two_sided_z(level: float) -> float:
    if not 0.0 < level < 1.0:
        raise ValueError(f"expected a confidence level in (0, 1), but got {level}")
    return z_quantile(0.5 + 0.5 * level)


# ---------------------------------------------------------------- intervals


def bootstrap_ci(values: Sequence[float], stat: Callable = np.mean, *, level: float = 0.95,
                 resamples: int = 10000, seed: int = 0) -> tuple[float, float]:
    """Percentile bootstrap confidence interval of `stat` over `values`.

    Args:
        values: the sample (1-D); nan is not removed (clean it first).
        stat: a reduction called as ``stat(matrix, axis=1)`` on resample rows (np.mean, np.median, ...);
            one that takes no ``axis`` is applied row by row.
        level: confidence level.
        resamples: bootstrap replicates, drawn as index matrices of at most ~1e6 entries at a time.
        seed: for `np.random.default_rng`: the same seed gives the same interval.

    Returns:
        (lo, hi), the (1 - level)/2 and (1 + level)/2 quantiles of the replicates; (nan, nan) for no values.
    """
    x = np.asarray(values, dtype=float).reshape(-1)
    if not 0.0 < level < 1.0:
        raise ValueError(f"expected a confidence level in (0, 1), but got {level}")
    if resamples < 1:
        raise ValueError(f"expected resamples >= 1, but got {resamples}")
    n = len(x)
    if n == 0:
        return math.nan, math.nan
    rng = np.random.default_rng(seed)
    rows = max(1, _CHUNK_ELEMENTS // n)
    replicates = np.empty(resamples)
    for start in range(0, resamples, rows):
        m = min(rows, resamples - start)
        sample = x[rng.integers(0, n, size=(m, n))]
        try:
            replicates[start:start + m] = stat(sample, axis=1)
        except TypeError:
            replicates[start:start + m] = [stat(row) for row in sample]
    lo, hi = np.quantile(replicates, [0.5 - 0.5 * level, 0.5 + 0.5 * level])
    return float(lo), float(hi)


def wilson_interval(successes: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a proportion successes / n; (nan, nan) when n = 0.

        centre = (p + z^2 / 2n) / (1 + z^2 / n),  half = z sqrt(p (1 - p) / n + z^2 / 4n^2) / (1 + z^2 / n)
    """
    if n < 0 or not 0 <= successes <= n:
        raise ValueError(f"expected 0 <= successes <= n, but got {successes} of {n}")
    if n == 0:
        return math.nan, math.nan
    z = _two_sided_z(level)
    p = successes / n
    denominator = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denominator
    lo = 0.0 if successes == 0 else max(0.0, centre - half)
    hi = 1.0 if successes == n else min(1.0, centre + half)
    return lo, hi


# ---------------------------------------------------------------- Wilcoxon


def _ranks(a: np.ndarray) -> np.ndarray:
    """Ranks 1..n of a, ties given the average of the ranks they span."""
    order = np.argsort(a, kind="stable")
    s = a[order]
    first = np.r_[True, s[1:] != s[:-1]]
    group = np.cumsum(first) - 1
    starts = np.flatnonzero(first)
    ends = np.r_[starts[1:], len(s)]  # exclusive
    average = (starts + ends + 1) / 2.0  # mean of ranks starts+1 .. ends
    out = np.empty(len(a))
    out[order] = average[group]
    return out


def _signed_rank_counts(n: int) -> np.ndarray:
    """counts[w] = number of subsets of {1..n} with sum w, i.e. of sign patterns with W+ = w (2^n in all)."""
    counts = np.zeros(n * (n + 1) // 2 + 1, dtype=np.int64)
    counts[0] = 1
    for k in range(1, n + 1):
        counts[k:] = counts[k:] + counts[:-k].copy()
    return counts


def wilcoxon_signed_rank(differences: Sequence[float],
                         method: Literal["auto", "exact", "approx"] = "auto") -> tuple[float, float]:
    """Two-sided Wilcoxon signed-rank test of the paired differences (H0: symmetric about 0).

    Zeros (and nan) are dropped first (Wilcoxon's method); n counts the rest. Ranks of |d|, average ranks
    for ties; W+ and W- are the rank sums of the positive and negative differences.

    Args:
        differences: d_i = a_i - b_i.
        method: "exact" (n <= 25 and no ties: the exact null distribution of W+, by dynamic programming over
            rank sums), "approx" (normal approximation: mean n(n+1)/4, variance n(n+1)(2n+1)/24 minus
            sum(t^3 - t)/48 over tie groups of size t, continuity correction 1/2) or "auto" (exact when it
            applies, else approx).

    Returns:
        (statistic, p_value): statistic = min(W+, W-) (as scipy.stats.wilcoxon reports it); for no non-zero
        difference (0.0, 1.0).
    """
    d = np.asarray(differences, dtype=float).reshape(-1)
    d = d[~np.isnan(d) & (d != 0.0)]
    n = len(d)
    if n == 0:
        return 0.0, 1.0
    ranks = _ranks(np.abs(d))
    w_plus = float(ranks[d > 0].sum())
    total = n * (n + 1) / 2.0
    statistic = min(w_plus, total - w_plus)
    _, tie_sizes = np.unique(np.abs(d), return_counts=True)
    ties = bool(np.any(tie_sizes > 1))
    if method == "auto":
        method = "exact" if n <= EXACT_MAX_N and not ties else "approx"
    if method == "exact":
        if ties:
            raise ValueError("the exact Wilcoxon distribution needs differences without tied magnitudes")
        if n > 60:
            raise ValueError(f"exact Wilcoxon p-values are computed for n <= 60 only, but got n = {n}")
        counts = _signed_rank_counts(n)
        p = 2.0 * float(counts[: int(round(statistic)) + 1].sum()) / 2.0**n
        return statistic, min(1.0, p)
    if method != "approx":
        raise ValueError(f"expected method 'auto', 'exact' or 'approx', but got {method!r}")
    mean = total / 2.0
    variance = n * (n + 1) * (2 * n + 1) / 24.0 - float(np.sum(tie_sizes**3 - tie_sizes)) / 48.0
    if variance <= 0:
        return statistic, 1.0
    z = max(abs(w_plus - mean) - 0.5, 0.0) / math.sqrt(variance)
    return statistic, min(1.0, math.erfc(z / math.sqrt(2.0)))


# ---------------------------------------------------------------- summary


def _number(v) -> float:
    if v is None:
        return math.nan
    try:
        return float(v)
    except (TypeError, ValueError):
        raise TypeError(f"expected a number or None, but got {v!r}") from None


def _json(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def paired_summary(t1: Sequence[float | None], it2: Sequence[float | None], *,
                   relative_to: Literal["it2", "t1"] = "it2", lower_is_better: bool = True,
                   level: float = 0.95, resamples: int = 10000, seed: int = 0) -> dict:
    """One metric of T1 and IT2 on the same seeds, summarised as a JSON-ready dict.

    Pairs where either value is None or nan are dropped. With d = t1 - it2 over the n pairs used:

    * n, dropped: pairs used and left out.
    * mean_t1, mean_it2: the means of each member.
    * mean, mean_ci, median, median_ci: of d, with percentile bootstrap CIs at `level`.
    * relative_mean_percent: mean of 100 (t1 - it2) / ref over the pairs, ref = it2 (or t1 with
      ``relative_to="t1"``); None if a ref is 0.
    * wins_it2, losses_it2, ties: pairs where IT2 is better (it2 < t1 when `lower_is_better`, it2 > t1
      otherwise), worse, equal; win_rate_it2 = (wins + ties / 2) / n.
    * wilcoxon_statistic, p_value: `wilcoxon_signed_rank(d)` (two-sided; exact or normal, see there).

    Undefined figures (no pairs, one pair for a CI) are None.
    """
    if len(t1) != len(it2):
        raise ValueError(f"paired samples must have the same length, but got {len(t1)} and {len(it2)}")
    if relative_to not in ("it2", "t1"):
        raise ValueError(f"expected relative_to 'it2' or 't1', but got {relative_to!r}")
    a = np.array([_number(v) for v in t1], dtype=float)
    b = np.array([_number(v) for v in it2], dtype=float)
    keep = ~(np.isnan(a) | np.isnan(b))
    a, b = a[keep], b[keep]
    n = len(a)
    d = a - b
    out: dict = {"n": n, "dropped": int(len(keep) - n)}
    if n == 0:
        return {**out, "mean_t1": None, "mean_it2": None, "mean": None, "mean_ci": None, "median": None,
                "median_ci": None, "relative_mean_percent": None, "wins_it2": 0, "losses_it2": 0, "ties": 0,
                "win_rate_it2": None, "wilcoxon_statistic": None, "p_value": None}
    ci = {}
    for name, stat in (("mean", np.mean), ("median", np.median)):
        lo, hi = bootstrap_ci(d, stat, level=level, resamples=resamples, seed=seed)
        ci[name] = (_json(lo), _json(hi)) if n > 1 else None
    ref = b if relative_to == "it2" else a
    relative = _json(100.0 * float(np.mean(d / ref))) if np.all(ref != 0) else None
    better = (b < a) if lower_is_better else (b > a)
    worse = (b > a) if lower_is_better else (b < a)
    wins, losses = int(better.sum()), int(worse.sum())
    ties = n - wins - losses
    statistic, p = wilcoxon_signed_rank(d)
    return {**out, "mean_t1": _json(float(a.mean())), "mean_it2": _json(float(b.mean())),
            "mean": _json(float(d.mean())), "mean_ci": ci["mean"], "median": _json(float(np.median(d))),
            "median_ci": ci["median"], "relative_mean_percent": relative, "wins_it2": wins,
            "losses_it2": losses, "ties": ties, "win_rate_it2": (wins + 0.5 * ties) / n,
            "wilcoxon_statistic": statistic, "p_value": p}
