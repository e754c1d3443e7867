"""Karnik-Mendel (KM) and enhanced Karnik-Mendel (EKM) switch-point search.

Every function here solves the *left* problem on consequents sorted ascending:

    y_l = min_{w_i in [w_lo_i, w_hi_i]} sum(c_i w_i) / sum(w_i),

reached at ``w_i = w_hi_i`` for the first ``k`` items and ``w_lo_i`` for the rest (paper eqs. 5-9 with the
PAPER-NOTES 3.1 corrections). The right endpoint is solved by the dispatcher in ``reduce.py`` as the mirrored left
problem ``-y_l(-c[::-1])``. The search functions return only the switch count ``k`` and an iteration count; the
dispatcher evaluates ``y`` from ``k`` with :func:`switched_mean`, so all methods report ``y`` the same way.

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
    """Weighted mean with items ``0..k-1`` weighted by ``w_first`` and items ``k..M-1`` by ``w_rest`` (eqs. 8-9).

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

    The paper searches ``1 <= k <= M-1``. Two corrections keep the denominator of eq. 9 positive: with ``f`` the
    first item whose upper firing is positive, ``k >= f+1`` (so item ``f`` takes ``w_hi``), and ``k = M`` is allowed
    when only the last item fires. Neither loses the optimum: items before ``f`` weigh nothing either way, and the
    smallest firing consequent can only pull the minimum down.

    Args:
        w_hi: (N, M) upper firing, every row with some positive entry.

    Returns:
        ``(k_min, k_max)``, two (N,) int arrays with ``1 <= k_min <= k_max <= M``.
    """
    m = w_hi.shape[-1]
    k_min = np.argmax(w_hi > 0, axis=-1) + 1
    return k_min, np.maximum(m - 1, k_min)


def _locate(c: np.ndarray, y: np.ndarray, k_min: np.ndarray, k_max: np.ndarray) -> np.ndarray:
    """Switch point with ``c_k <= y <= c_{k+1}`` (eqs. 7, 12), as the count of ``c <= y``, clipped to the bounds."""
    # The largest such k: every item with c_i <= y takes w_hi, which keeps the denominator positive under ties.
    return np.clip(np.searchsorted(c, y, side="right"), k_min, k_max)


def _iterate(
    c: np.ndarray, y: np.ndarray, k: np.ndarray, evaluate, k_min: np.ndarray, k_max: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Shared KM/EKM loop: relocate k from the current y until k stops changing (step 5, exact and finite).

    ``evaluate(rows, k_rows)`` returns the new y of the given rows. Returns ``(k, iterations)``, where iterations
    counts the switch-point searches of each row.

    Before a row stops, items at ``w_hi`` whose ``c`` equals ``y`` to rounding are tried at ``w_lo``. In exact
    arithmetic this never helps (the KM fixed point is the minimum), but when such an item dominates the
    denominator, ``fl(y)`` rounds onto its ``c`` and hides that dropping it lowers ``y`` by O(1): a false fixed
    point. Adding weight is harmless (it moves y by at most ``|c_i - y|``), so only that direction is checked.
    """
    m = c.shape[0]
    # Bound on the rounding error of a weighted mean of M terms, relative to max |c|.
    tol = 4.0 * (m + 1) * np.finfo(float).eps * float(np.max(np.abs(c)))
    iterations = np.zeros(k.shape[0], dtype=np.int64)
    active = np.arange(k.shape[0])
    # KM changes k at most M times; the guard only stops a floating-point cycle between tied switch points.
    for _ in range(m + 2):
        if active.size == 0:
            break
        k_new = _locate(c, y[active], k_min[active], k_max[active])
        iterations[active] += 1
        moved = k_new != k[active]
        done = active[~moved]
        active = active[moved]
        k[active] = k_new[moved]
        y[active] = evaluate(active, k[active])
        k_alt = np.clip(np.searchsorted(c, y[done] - tol, side="left"), k_min[done], k[done])
        retry = k_alt < k[done]
        if retry.any():
            rows, k_try = done[retry], k_alt[retry]
            y_try = evaluate(rows, k_try)
            better = y_try < y[rows]
            rows, k_try = rows[better], k_try[better]
            k[rows], y[rows] = k_try, y_try[better]
            active = np.concatenate([active, rows])
    return k, iterations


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
        ``(k, iterations)``: (N,) switch counts and (N,) number of switch-point searches (>= 2, the last confirms).
    """
    del right
    k_min, k_max = switch_bounds(w_hi)
    y = weighted_mean(c, 0.5 * (w_lo + w_hi))
    k = np.full(y.shape[0], -1, dtype=np.int64)
    return _iterate(c, y, k, lambda rows, kr: switched_mean(c, w_hi[rows], w_lo[rows], kr), k_min, k_max)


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
    # so no rounding drifts over the iterations and b stays a sum of nonnegative terms (positive for k >= k_min).
    p = np.concatenate([zero, np.cumsum(d * c, axis=-1)], axis=-1)
    q = np.concatenate([zero, np.cumsum(d, axis=-1)], axis=-1)
    a0 = (w_lo * c).sum(axis=-1)
    b0 = w_lo.sum(axis=-1)

    def evaluate(rows: np.ndarray, kr: np.ndarray) -> np.ndarray:
        return (a0[rows] + p[rows, kr]) / (b0[rows] + q[rows, kr])

    return _iterate(c, evaluate(np.arange(k.shape[0]), k), k, evaluate, k_min, k_max)
