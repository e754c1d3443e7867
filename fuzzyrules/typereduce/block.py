"""The type reducers on a block of points in lockstep, as loops for the JIT (see ``fuzzyrules._jit``).

These are the numpy searches of ``karnik_mendel.py``, ``eiasc.py`` and ``exhaustive.py`` written out with the
points innermost: every point goes through the same IEEE operations in the same order as in numpy, so a
jitted evaluator and the numpy one agree bit for bit. A point whose search has stopped is left alone while
the others go on (numpy's shrinking set of active columns). Firing blocks are (M, B) with the first `nb`
columns in use, every column with some upper firing; ``c`` is sorted ascending.
"""

from __future__ import annotations

import numpy as np

from fuzzyrules._jit import jit

CODES = {"km": 0, "ekm": 1, "eiasc": 2, "exhaustive": 3}
"""Method name -> the integer the kernels take."""


@jit
def switched_mean(c, first, rest, k, nb, y, ws):
    """y[j] = mean with items ``0..k[j]-1`` weighted by `first`, the others by `rest` (eqs. 8-9)."""
    m = c.shape[0]
    num, den = ws[4], ws[5]
    for j in range(nb):
        w = first[0, j] if k[j] > 0 else rest[0, j]
        num[j] = w * c[0]
        den[j] = w
    for i in range(1, m):
        for j in range(nb):
            w = first[i, j] if i < k[j] else rest[i, j]
            num[j] += w * c[i]
            den[j] += w
    for j in range(nb):
        y[j] = num[j] / den[j]


@jit
def _bounds(hi, nb, k_min, k_max):
    m = hi.shape[0]
    for j in range(nb):
        k_min[j] = 1  # np.argmax of an all-False column is 0
    for i in range(m - 1, -1, -1):
        for j in range(nb):
            if hi[i, j] > 0:
                k_min[j] = i + 1
    for j in range(nb):
        k_max[j] = max(m - 1, k_min[j])


@jit
def _iterate(c, lo, hi, nb, y, k, k_min, k_max, ekm, a0, b0, p, q, active, w):
    """``karnik_mendel._iterate`` for a block: relocate k from y until no point's k changes.

    The points still moving are kept in a shrinking index list, as numpy keeps its active columns.
    """
    m = c.shape[0]
    top = abs(c[0])
    for i in range(1, m):
        top = max(top, abs(c[i]))
    tol = 8.0 * (m + 1) * 2.220446049250313e-16 * top
    for j in range(nb):
        active[j] = j
    n_active = nb
    for _ in range(m + 2):
        if n_active == 0:
            break
        kept = 0
        for q_ in range(n_active):
            j = active[q_]
            yj = y[j]
            kn, below, above = 0, 0, 0
            for i in range(m):
                kn += c[i] <= yj
                below += c[i] < yj - tol
                above += c[i] < yj + tol
            if below < above:  # some c within rounding of y: decide from the sign of the exact pull
                for i in range(m):
                    if k[j] < 0:
                        w[i] = 0.5 * (lo[i, j] + hi[i, j])
                    else:
                        w[i] = hi[i, j] if i < k[j] else lo[i, j]
                kn = 0
                for i in range(m):
                    pull = 0.0
                    for jj in range(m):
                        pull += (c[i] - c[jj]) * w[jj]
                    if pull <= 0:
                        kn += 1
            kn = min(max(kn, k_min[j]), k_max[j])
            if kn == k[j]:
                continue
            k[j] = kn
            if ekm:
                y[j] = (a0[j] + p[kn, j]) / (b0[j] + q[kn, j])
            else:
                first = hi[0, j] if kn > 0 else lo[0, j]
                num = first * c[0]
                den = first
                for i in range(1, m):
                    wi = hi[i, j] if i < kn else lo[i, j]
                    num += wi * c[i]
                    den += wi
                y[j] = num / den
            active[kept] = j
            kept += 1
        n_active = kept


@jit
def left_switch(c, lo, hi, nb, method, right, k, ws, iws, ws2, wm):
    """k[:nb] = the switch counts of the left endpoint (method numbered as in `CODES`).

    Scratch (no allocation per call): `ws` (9, B) and `iws` (3, B) rows, `ws2` (2, M + 1, B), `wm` (M,).
    """
    m = c.shape[0]
    k_min, k_max = iws[0], iws[1]
    _bounds(hi, nb, k_min, k_max)
    y = ws[0]
    if method == 0:  # KM: start from the midpoints
        num, den = ws[1], ws[2]
        for j in range(nb):
            mid = 0.5 * (lo[0, j] + hi[0, j])
            num[j] = mid * c[0]
            den[j] = mid
        for i in range(1, m):
            for j in range(nb):
                mid = 0.5 * (lo[i, j] + hi[i, j])
                num[j] += mid * c[i]
                den[j] += mid
        for j in range(nb):
            y[j] = num[j] / den[j]
            k[j] = -1
        _iterate(c, lo, hi, nb, y, k, k_min, k_max, False, num, den, ws2[0], ws2[1], iws[2], wm)
        return
    a0, b0 = ws[1], ws[2]
    for j in range(nb):
        a0[j] = lo[0, j] * c[0]
        b0[j] = lo[0, j]
    for i in range(1, m):
        for j in range(nb):
            a0[j] += lo[i, j] * c[i]
            b0[j] += lo[i, j]
    if method == 1:  # EKM: prefix sums of c (w_hi - w_lo) and (w_hi - w_lo)
        k0 = m - int(np.floor(m / 1.7 + 0.5)) if right else int(np.floor(m / 2.4 + 0.5))
        p, q = ws2[0], ws2[1]
        for j in range(nb):
            p[0, j] = 0.0
            q[0, j] = 0.0
        for i in range(m):
            for j in range(nb):
                d = hi[i, j] - lo[i, j]
                p[i + 1, j] = d * c[i] if i == 0 else p[i, j] + d * c[i]
                q[i + 1, j] = d if i == 0 else q[i, j] + d
        for j in range(nb):
            k[j] = min(max(k0, k_min[j]), k_max[j])
            y[j] = (a0[j] + p[k[j], j]) / (b0[j] + q[k[j], j])
        _iterate(c, lo, hi, nb, y, k, k_min, k_max, True, a0, b0, p, q, iws[2], wm)
        return
    if method == 2:  # EIASC: switch items to their upper firing one at a time
        active = iws[2]
        for j in range(nb):
            active[j] = j
        n_active = nb
        for step in range(1, m + 1):
            kept = 0
            for q_ in range(n_active):
                j = active[q_]
                d = hi[step - 1, j] - lo[step - 1, j]
                a0[j] += c[step - 1] * d
                b0[j] += d
                k[j] = step
                if step < m:
                    yj = a0[j] / b0[j] if b0[j] > 0 else np.inf
                    if not (yj <= c[step] or step >= k_max[j]):
                        active[kept] = j
                        kept += 1
            n_active = kept
            if n_active == 0:
                break
        return
    # exhaustive: y_k = (P_hi[k] + S_lo[k]) / (Q_hi[k] + T_lo[k]) for every k; suffixes summed from the end
    s, t = ws2[0], ws2[1]
    for j in range(nb):
        s[m, j] = 0.0
        t[m, j] = 0.0
    for i in range(m - 1, -1, -1):
        for j in range(nb):
            s[i, j] = lo[i, j] * c[i] if i == m - 1 else s[i + 1, j] + lo[i, j] * c[i]
            t[i, j] = lo[i, j] if i == m - 1 else t[i + 1, j] + lo[i, j]
    ph, qh, best = ws[6], ws[7], ws[8]
    for j in range(nb):
        ph[j] = 0.0
        qh[j] = 0.0
    for kk in range(m + 1):
        if kk > 0:
            for j in range(nb):
                ph[j] = hi[0, j] * c[0] if kk == 1 else ph[j] + hi[kk - 1, j] * c[kk - 1]
                qh[j] = hi[0, j] if kk == 1 else qh[j] + hi[kk - 1, j]
        for j in range(nb):
            den = qh[j] + t[kk, j]
            yk = (ph[j] + s[kk, j]) / den if den > 0 else np.inf
            if kk == 0 or yk < best[j]:
                best[j] = yk
                k[j] = kk


@jit
def interval_block(c_lo, c_hi, perm, lo, hi, nb, method, y_l, y_r, scratch):
    """y_l[:nb], y_r[:nb] of a block whose columns all fire; items sorted by `c_lo`, `perm` orders them by
    `c_hi` (given sorted) for y_r, which is solved as the mirrored left problem.

    `scratch` is the tuple `workspace(M, B)` returns, reused across calls.
    """
    ws, iws, ws2, wm, cm, lm, hm = scratch
    m = c_lo.shape[0]
    k = iws[3]
    left_switch(c_lo, lo, hi, nb, method, False, k, ws, iws, ws2, wm)
    switched_mean(c_lo, hi, lo, k, nb, y_l, ws)
    for i in range(m):
        cm[i] = -c_hi[m - 1 - i]
        src = perm[m - 1 - i]
        for j in range(nb):
            lm[i, j] = lo[src, j]
            hm[i, j] = hi[src, j]
    left_switch(cm[:m], lm[:m], hm[:m], nb, method, True, k, ws, iws, ws2, wm)
    for j in range(nb):
        k[j] = m - k[j]
    for i in range(m):  # back to ascending c_hi: y_r = switched_mean(c_hi, lo, hi, k)
        src = perm[i]
        for j in range(nb):
            lm[i, j] = lo[src, j]
            hm[i, j] = hi[src, j]
    switched_mean(c_hi, lm[:m], hm[:m], k, nb, y_r, ws)


@jit
def workspace(m, b):
    """Scratch for `interval_block` with up to `m` items and `b` points: allocate once, reuse."""
    return (np.empty((9, b)), np.empty((4, b), np.int64), np.empty((2, m + 1, b)), np.empty(m),
            np.empty(m), np.empty((m, b)), np.empty((m, b)))
