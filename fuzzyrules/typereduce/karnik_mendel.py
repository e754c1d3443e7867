"""Karnik-Mendel (KM) and enhanced Karnik-Mendel (EKM) switch-point search.

Every function here solves the *left* problem on consequents sorted ascending:

    y_l = min_{w_i in [w_lo_i, w_hi_i]} sum(c_i w_i) / sum(w_i),

reached at ``w_i = w_hi_i`` for the first ``k`` items and ``w_lo_i`` for the rest (paper eqs. 5-9 with the
PAPER-NOTES 3.1 corrections). The right endpoint is solved by the dispatcher in ``reduce.py`` as the mirrored
left problem ``-y_l(-c[::-1])``. The search functions return only the switch count ``k`` and an iteration
count; the dispatcher evaluates ``y`` from ``k`` with :func:`switched_mean`, so all methods report ``y`` the
same way.

The search functions assume every row has some upper firing (``any(w_hi > 0)``): rows where nothing fires are
removed by the dispatcher beforehand.
"""

from __future__ import annotations

import numpy as np

__all__ = ["ekm_switch", "km_switch", "switch_bounds", "switched_mean", "weighted_mean"]


def weighted_mean(c: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Weighted mean along the item axis, ``sum(c w) / sum(w)`` (eq. 6).

    Args:
        c: (M,) consequent centres.
        w: (N, M) nonnegative weights, every row with a positive sum.

    Returns:
        (N,) array.
    """
    return (w * c).sum(axis=-1) / w.sum(axis=-1)


def switched_mean(c: np.ndarray, w_first: np.ndarray, w_rest: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Mean with items ``0..k-1`` weighted by ``w_first``, items ``k..M-1`` by ``w_rest`` (eqs. 8-9).

    Args:
        c: (M,) consequent centres.
        w_first: (N, M) weights of the leading items (``w_hi`` for y_l, ``w_lo`` for y_r).
        w_rest: (N, M) weights of the trailing items.
        k: (N,) int switch counts in ``0..M``.

    Returns:
        (N,) array. The caller guarantees a positive denominator (see :func:`switch_bounds`).
    """
    lead = np.arange(c.shape[0]) < k[:, None]
    return weighted_mean(c, np.where(lead, w_first, w_rest))


def switch_bounds(w_hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Range ``[k_min, k_max]`` of switch counts searched for the left endpoint.

    The paper searches ``1 <= k <= M-1``. Two corrections keep the denominator of eq. 9 positive: with ``f``
    the first item whose upper firing is positive, ``k >= f+1`` (so item ``f`` takes ``w_hi``), and ``k = M``
    is allowed when only the last item fires. Neither loses the optimum: items before ``f`` weigh nothing
    either way, and the smallest firing consequent can only pull the minimum down.

    Args:
        w_hi: (N, M) upper firing, every row with some positive entry.

    Returns:
        ``(k_min, k_max)``, two (N,) int arrays with ``1 <= k_min <= k_max <= M``.
    """
    m = w_hi.shape[-1]
    k_min = np.argmax(w_hi > 0, axis=-1) + 1
    return k_min, np.maximum(m - 1, k_min)


def _iterate(
    c: np.ndarray, y: np.ndarray, k: np.ndarray, evaluate, weights, k_min: np.ndarray, k_max: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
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
        evaluate: ``evaluate(rows, k_rows) -> y_rows``, eq. 9 for the given rows and switch counts.
        weights: ``weights(rows, k_rows) -> (len(rows), M)`` weights that produced ``y[rows]``.
        k_min: (N,) lower bounds of k from :func:`switch_bounds`.
        k_max: (N,) upper bounds of k.

    Returns:
        ``(k, iterations)``, iterations counting the switch-point searches of each row.
    """
    m = c.shape[0]
    # Bound on the rounding error of a weighted mean of M terms, in units of max |c|.
    tol = 8.0 * (m + 1) * np.finfo(float).eps * float(np.max(np.abs(c)))
    diff = c[:, None] - c[None, :]  # diff[i, j] = c_i - c_j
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
            rows = active[near]
            k_new[near] = (weights(rows, k[rows]) @ diff.T <= 0).sum(axis=-1)
        k_new = np.clip(k_new, k_min[active], k_max[active])
        iterations[active] += 1
        moved = k_new != k[active]
        active = active[moved]
        k[active] = k_new[moved]
        y[active] = evaluate(active, k[active])
    return k, iterations


def _switched_weights(w_lo: np.ndarray, w_hi: np.ndarray):
    """``weights(rows, k_rows)`` for :func:`_iterate`: eq. 8 weights, KM's initial midpoints where k = -1."""

    def weights(rows: np.ndarray, k_rows: np.ndarray) -> np.ndarray:
        lead = np.arange(w_hi.shape[1]) < k_rows[:, None]
        w = np.where(lead, w_hi[rows], w_lo[rows])
        start = k_rows < 0
        w[start] = 0.5 * (w_lo[rows[start]] + w_hi[rows[start]])
        return w

    return weights


def km_switch(c: np.ndarray, w_lo: np.ndarray, w_hi: np.ndarray, *, right: bool = False):
    """Karnik-Mendel switch point of the left endpoint (paper steps 1-5).

    Step 1: ``w_i = (w_lo_i + w_hi_i)/2``, ``y' = sum(c w)/sum(w)``. Step 2: find ``k`` with
    ``c_k <= y' <= c_{k+1}``. Step 3: ``w_i = w_hi_i`` for ``i <= k``, ``w_lo_i`` otherwise; ``y''`` = eq. 9.
    Step 4: stop when ``k`` is unchanged, else ``y' = y''`` and go to step 2.

    Args:
        c: (M,) sorted ascending.
        w_lo: (N, M) lower firing.
        w_hi: (N, M) upper firing, each row with some positive entry.
        right: unused (KM starts the same way for both endpoints).

    Returns:
        ``(k, iterations)``: (N,) switch counts and (N,) number of switch-point searches (>= 2, the last
            confirms).
    """
    del right
    k_min, k_max = switch_bounds(w_hi)
    y = weighted_mean(c, 0.5 * (w_lo + w_hi))
    k = np.full(y.shape[0], -1, dtype=np.int64)

    def evaluate(rows: np.ndarray, kr: np.ndarray) -> np.ndarray:
        return switched_mean(c, w_hi[rows], w_lo[rows], kr)

    return _iterate(c, y, k, evaluate, _switched_weights(w_lo, w_hi), k_min, k_max)


def ekm_switch(c: np.ndarray, w_lo: np.ndarray, w_hi: np.ndarray, *, right: bool = False):
    """Enhanced KM (Wu & Mendel 2009) switch point of the left endpoint.

    Starts from ``k = round(M/2.4)`` (y_l) or, for the mirrored right problem, ``k = M - round(M/1.7)``, and
    updates the sums incrementally: ``a_k = sum(c w_lo) + sum_{i<k} c_i (w_hi_i - w_lo_i)``, likewise ``b_k``,
    ``y = a_k / b_k``, so a move of ``k`` costs O(1) per row after one O(M) prefix sum.

    Args:
        c: (M,) sorted ascending.
        w_lo: (N, M) lower firing.
        w_hi: (N, M) upper firing, each row with some positive entry.
        right: the arrays are the mirrored problem of a right endpoint (selects the initial k).

    Returns:
        ``(k, iterations)``: (N,) switch counts and (N,) number of switch-point searches (>= 1).
    """
    m = c.shape[0]
    k_min, k_max = switch_bounds(w_hi)
    # MATLAB-style round half up, as in Wu & Mendel's listing.
    k0 = m - int(np.floor(m / 1.7 + 0.5)) if right else int(np.floor(m / 2.4 + 0.5))
    k = np.clip(np.full(w_hi.shape[0], k0, dtype=np.int64), k_min, k_max)
    d = w_hi - w_lo
    zero = np.zeros((d.shape[0], 1))
    # Prefix sums telescope the incremental update a' = a + sum_{k..k'} c (w_hi - w_lo) against a fixed base,
    # so no rounding drifts over the iterations, and b stays a sum of nonnegative terms (> 0 for k >= k_min).
    p = np.concatenate([zero, np.cumsum(d * c, axis=-1)], axis=-1)
    q = np.concatenate([zero, np.cumsum(d, axis=-1)], axis=-1)
    a0 = (w_lo * c).sum(axis=-1)
    b0 = w_lo.sum(axis=-1)

    def evaluate(rows: np.ndarray, kr: np.ndarray) -> np.ndarray:
        return (a0[rows] + p[rows, kr]) / (b0[rows] + q[rows, kr])

    y = evaluate(np.arange(k.shape[0]), k)
    return _iterate(c, y, k, evaluate, _switched_weights(w_lo, w_hi), k_min, k_max)
