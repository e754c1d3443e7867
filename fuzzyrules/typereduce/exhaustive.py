"""Exact switch-point oracle: evaluate every switch count ``k = 0..M`` with prefix sums and keep the best.

For the left endpoint (c sorted ascending)

    y_l = min_k (P_hi[k] + S_lo[k]) / (Q_hi[k] + T_lo[k]),

with prefix sums ``P_hi[k] = sum_{i<k} c_i w_hi_i``, ``Q_hi[k] = sum_{i<k} w_hi_i`` and suffix sums
``S_lo[k] = sum_{i>=k} c_i w_lo_i``, ``T_lo[k] = sum_{i>=k} w_lo_i``. Switch counts with a zero denominator
are skipped. The cost is O(N M) time and memory, with no iteration. Firing arrays are (M, N), items first.
"""

from __future__ import annotations

import numpy as np

from .karnik_mendel import prefix

__all__ = ["exhaustive_switch"]


def suffix(v: np.ndarray) -> np.ndarray:
    """(M, N) -> (M+1, N): row k holds ``sum_{i>=k} v_i``, summed from the end."""
    # Summed from the end, not as total - prefix, so that no cancellation enters the oracle.
    return prefix(v[::-1])[::-1]


def exhaustive_switch(c: np.ndarray, w_lo: np.ndarray, w_hi: np.ndarray, *, right: bool = False):
    """Exhaustive switch point of the left endpoint.

    Args:
        c: (M,) sorted ascending.
        w_lo: (M, N) lower firing.
        w_hi: (M, N) upper firing, each column with some positive entry.
        right: unused.

    Returns:
        ``(k, iterations)``: (N,) switch counts in ``0..M`` (the smallest ``k`` among exact floating-point
        ties of the minimum) and (N,) zeros.
    """
    del right
    num = prefix(w_hi * c[:, None]) + suffix(w_lo * c[:, None])
    den = prefix(w_hi) + suffix(w_lo)
    y = np.divide(num, den, out=np.full(num.shape, np.inf), where=den > 0)
    k = np.argmin(y, axis=0)
    return k, np.zeros(k.shape[0], dtype=np.int64)
