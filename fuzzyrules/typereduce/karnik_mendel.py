"""Karnik-Mendel (KM) and enhanced Karnik-Mendel (EKM) switch-point search, items first.

Every function here solves the *left* problem on consequents sorted ascending:

    y_l = min_{w_i in [w_lo_i, w_hi_i]} sum(c_i w_i) / sum(w_i),

reached at ``w_i = w_hi_i`` for the first ``k`` items and ``w_lo_i`` for the rest (paper eqs. 5-9 with the
PAPER-NOTES 3.1 corrections). Firing arrays are (M, N): items first, the batch contiguous. The right
endpoint is solved by the dispatcher in ``reduce.py`` as the mirrored left problem ``-y_l(-c[::-1])``. The
search functions return only the switch count ``k`` and an iteration count; the dispatcher evaluates ``y``
from ``k`` with :func:`switched_mean`, so all methods report ``y`` the same way.

Sums over items are sequential (:func:`seq_sum`), in item order: ``fuzzyrules.typereduce.pointwise`` does
the same operations point by point, and the two agree bit for bit.

The search functions assume every column has some upper firing (``any(w_hi > 0)``): columns where nothing
fires are removed by the dispatcher beforehand.
"""

from __future__ import annotations

import numpy as np

__all__ = ["ekm_switch", "km_switch", "seq_sum", "switch_bounds", "switched_mean", "weighted_mean"]


def seq_sum(a: np.ndarray) -> np.ndarray:
    """Sum over the first axis, strictly in order ``((a0 + a1) + a2) + ...`` (numpy's own sum may pair terms)."""
    out = a[0].copy()
    for row in a[1:]:
        out += row
    return out


def weighted_mean(c: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Weighted mean over the items, ``sum(c w) / sum(w)`` (eq. 6); `w` is (M, N), each column positive."""
    return seq_sum(w * c[:, None]) / seq_sum(w)


def switched_mean(c: np.ndarray, w_first: np.ndarray, w_rest: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Mean with items ``0..k-1`` weighted by `w_first`, items ``k..M-1`` by `w_rest` (eqs. 8-9).

    Args:
        c: (M,) consequent centres.
        w_first: (M, N) weights of the leading items (``w_hi`` for y_l, ``w_lo`` for y_r).
        w_rest: (M, N) weights of the trailing items.
        k: (N,) int switch counts in ``0..M``.
    """
    lead = np.arange(c.shape[0])[:, None] < k[None, :]
    return weighted_mean(c, np.where(lead, w_first, w_rest))


def switch_bounds(w_hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Range ``[k_min, k_max]`` of switch counts searched for the left endpoint.

    The paper searches ``1 <= k <= M-1``. Two corrections keep the denominator of eq. 9 positive: with ``f``
    the first item whose upper firing is positive, ``k >= f+1`` (so item ``f`` takes ``w_hi``), and ``k = M``
    is allowed when only the last item fires. Neither loses the optimum: items before ``f`` weigh nothing
    either way, and the smallest firing consequent can only pull the minimum down.

    Returns:
        ``(k_min, k_max)``, two (N,) int arrays with ``1 <= k_min <= k_max <= M``.
    """
    m = w_hi.shape[0]
    k_min = np.argmax(w_hi > 0, axis=0) + 1
    return k_min, np.maximum(m - 1, k_min)


def near_tolerance(c: np.ndarray) -> float:
    """Bound on the rounding error of a weighted mean of M terms, in units of max |c|."""
    return 8.0 * (c.shape[0] + 1) * np.finfo(float).eps * float(np.max(np.abs(c)))


def _iterate(c, y, k, evaluate, weights, k_min, k_max):
    """Shared KM/EKM loop: relocate k from the current y until k stops changing (step 5, exact and finite).

    Step 2 finds ``k`` with ``c_k <= y <= c_{k+1}`` as the count of ``c <= y``: every item with ``c_i <= y``
    takes ``w_hi``, which keeps the denominator positive under ties. Where some ``c_i`` is within rounding of
    ``fl(y)`` the comparison is made exactly instead, from the sign of ``sum_j (c_i - c_j) w_j = (c_i - y)
    sum_j w_j``: the items with ``c_j = c_i`` drop out of that sum, so an item that dominates the denominator
    can no longer round ``y`` onto its own ``c`` and hide on which side the others pull (a false fixed point,
    or a 2-cycle, with firing strengths spread over more than 1e16).

    Args:
        c: (M,) sorted ascending.
        y: (N,) current means, updated in place.
        k: (N,) current switch counts (-1 before the first search), updated in place.
        evaluate: ``evaluate(cols, k_cols) -> y_cols``, eq. 9 for the given columns and switch counts.
        weights: ``weights(cols, k_cols) -> (M, len(cols))`` weights that produced ``y[cols]``.
        k_min, k_max: (N,) bounds of k from :func:`switch_bounds`.

    Returns:
        ``(k, iterations)``, iterations counting the switch-point searches of each column.
    """
    m = c.shape[0]
    tol = near_tolerance(c)
    iterations = np.zeros(k.shape[0], dtype=np.int64)
    active = np.arange(k.shape[0])
    # KM changes k at most M times; the guard only stops a floating-point cycle between tied switch points.
    for _ in range(m + 2):
        if active.size == 0:
            break
        y_act = y[active]
        k_new = np.searchsorted(c, y_act, side="right")
        near = np.flatnonzero(np.searchsorted(c, y_act - tol, side="left") < np.searchsorted(c, y_act + tol))
        if near.size:
            cols = active[near]
            w = weights(cols, k[cols])
            pull = np.zeros((m, cols.size))  # pull[i] = sum_j (c_i - c_j) w_j, summed in j order
            for j in range(m):
                pull += (c - c[j])[:, None] * w[j][None, :]
            k_new[near] = (pull <= 0).sum(axis=0)
        k_new = np.clip(k_new, k_min[active], k_max[active])
        iterations[active] += 1
        moved = k_new != k[active]
        active = active[moved]
        k[active] = k_new[moved]
        y[active] = evaluate(active, k[active])
    return k, iterations


def _switched_weights(w_lo: np.ndarray, w_hi: np.ndarray):
    """``weights(cols, k_cols)`` for :func:`_iterate`: eq. 8 weights, KM's initial midpoints where k = -1."""

    def weights(cols: np.ndarray, k_cols: np.ndarray) -> np.ndarray:
        lead = np.arange(w_hi.shape[0])[:, None] < k_cols[None, :]
        w = np.where(lead, w_hi[:, cols], w_lo[:, cols])
        start = k_cols < 0
        if start.any():
            w[:, start] = 0.5 * (w_lo[:, cols[start]] + w_hi[:, cols[start]])
        return w

    return weights


def km_switch(c: np.ndarray, w_lo: np.ndarray, w_hi: np.ndarray, *, right: bool = False):
    """Karnik-Mendel switch point of the left endpoint (paper steps 1-5).

    Step 1: ``w_i = (w_lo_i + w_hi_i)/2``, ``y' = sum(c w)/sum(w)``. Step 2: find ``k`` with
    ``c_k <= y' <= c_{k+1}``. Step 3: ``w_i = w_hi_i`` for ``i <= k``, ``w_lo_i`` otherwise; ``y''`` = eq. 9.
    Step 4: stop when ``k`` is unchanged, else ``y' = y''`` and go to step 2.

    Args:
        c: (M,) sorted ascending.
        w_lo: (M, N) lower firing.
        w_hi: (M, N) upper firing, each column with some positive entry.
        right: unused (KM starts the same way for both endpoints).

    Returns:
        ``(k, iterations)``: (N,) switch counts and (N,) number of switch-point searches (>= 2, the last
        confirms).
    """
    del right
    k_min, k_max = switch_bounds(w_hi)
    y = weighted_mean(c, 0.5 * (w_lo + w_hi))
    k = np.full(y.shape[0], -1, dtype=np.int64)

    def evaluate(cols: np.ndarray, kc: np.ndarray) -> np.ndarray:
        return switched_mean(c, w_hi[:, cols], w_lo[:, cols], kc)

    return _iterate(c, y, k, evaluate, _switched_weights(w_lo, w_hi), k_min, k_max)


def ekm_start(m: int, right: bool) -> int:
    """EKM's initial switch count: ``round(M/2.4)`` for y_l, ``M - round(M/1.7)`` for the mirrored y_r."""
    # MATLAB-style round half up, as in Wu & Mendel's listing.
    return m - int(np.floor(m / 1.7 + 0.5)) if right else int(np.floor(m / 2.4 + 0.5))


def prefix(v: np.ndarray) -> np.ndarray:
    """(M, N) -> (M+1, N): row k holds ``sum_{i<k} v_i``, summed in order."""
    return np.concatenate([np.zeros((1, v.shape[1])), np.cumsum(v, axis=0)], axis=0)


def ekm_switch(c: np.ndarray, w_lo: np.ndarray, w_hi: np.ndarray, *, right: bool = False):
    """Enhanced KM (Wu & Mendel 2009) switch point of the left endpoint.

    Starts from :func:`ekm_start` and updates the sums incrementally: ``a_k = sum(c w_lo) + sum_{i<k} c_i
    (w_hi_i - w_lo_i)``, likewise ``b_k``, ``y = a_k / b_k``, so a move of ``k`` costs O(1) per column after
    one O(M) prefix sum.

    Args:
        c: (M,) sorted ascending.
        w_lo: (M, N) lower firing.
        w_hi: (M, N) upper firing, each column with some positive entry.
        right: the arrays are the mirrored problem of a right endpoint (selects the initial k).

    Returns:
        ``(k, iterations)``: (N,) switch counts and (N,) number of switch-point searches (>= 1).
    """
    k_min, k_max = switch_bounds(w_hi)
    k = np.clip(np.full(w_hi.shape[1], ekm_start(c.shape[0], right), dtype=np.int64), k_min, k_max)
    d = w_hi - w_lo
    # Prefix sums telescope the incremental update a' = a + sum_{k..k'} c (w_hi - w_lo) against a fixed base,
    # so no rounding drifts over the iterations, and b stays a sum of nonnegative terms (> 0 for k >= k_min).
    p = prefix(d * c[:, None])
    q = prefix(d)
    a0 = seq_sum(w_lo * c[:, None])
    b0 = seq_sum(w_lo)

    def evaluate(cols: np.ndarray, kc: np.ndarray) -> np.ndarray:
        return (a0[cols] + p[kc, cols]) / (b0[cols] + q[kc, cols])

    y = evaluate(np.arange(k.shape[0]), k)
    return _iterate(c, y, k, evaluate, _switched_weights(w_lo, w_hi), k_min, k_max)
