"""Enhanced iterative algorithm with stop condition (EIASC, Wu & Nie 2011) for the left endpoint.

Starting from all lower firing, ``a = sum(c w_lo)``, ``b = sum(w_lo)``, the items are switched to their upper
firing one at a time in ascending order of ``c``:

    L <- L + 1,  a <- a + c_L (w_hi_L - w_lo_L),  b <- b + (w_hi_L - w_lo_L),  y_l = a / b,

until ``y_l <= c_{L+1}``. The right endpoint is the same loop on the mirrored problem (``reduce.py``), which
is Wu & Nie's right-hand loop run from ``R = M`` downwards. Firing arrays are (M, N), items first.
"""

from __future__ import annotations

import numpy as np

from .karnik_mendel import seq_sum, switch_bounds

__all__ = ["eiasc_switch"]


def eiasc_switch(c: np.ndarray, w_lo: np.ndarray, w_hi: np.ndarray, *, right: bool = False):
    """EIASC switch point of the left endpoint.

    Args:
        c: (M,) sorted ascending.
        w_lo: (M, N) lower firing.
        w_hi: (M, N) upper firing, each column with some positive entry.
        right: unused (the mirrored problem starts the same way).

    Returns:
        ``(k, iterations)``: (N,) switch counts ``L`` and (N,) number of items switched (equal to ``L``).
    """
    del right
    m = c.shape[0]
    _, k_max = switch_bounds(w_hi)
    a = seq_sum(w_lo * c[:, None])
    b = seq_sum(w_lo)
    d = w_hi - w_lo
    k = np.zeros(a.shape[0], dtype=np.int64)
    active = np.arange(a.shape[0])
    for step in range(1, m + 1):
        if active.size == 0:
            break
        a[active] += c[step - 1] * d[step - 1, active]
        b[active] += d[step - 1, active]
        k[active] = step
        if step == m:
            break
        a_act, b_act = a[active], b[active]
        # b only grows (d >= 0), so b == 0 means nothing weighs yet: y is undefined and the loop must go on.
        y = np.divide(a_act, b_act, out=np.full(b_act.shape, np.inf), where=b_act > 0)
        # k_max >= k_min guarantees a positive b at the forced stop.
        done = (y <= c[step]) | (step >= k_max[active])
        active = active[~done]
    return k, k.copy()
