"""Centre-of-sets evaluation compiled by the JIT: firing, grouping, type reduction, block by block.

The numpy evaluator (``controller.py``) computes the same thing array by array; these loops do the same
IEEE operations in the same order for each point, so both give the same bits. Memberships come from
``MembershipBank`` before (its exponentials are numpy's: numpy's and libm's differ in the last bit).

Points are taken in blocks of `BLOCK`: firing, grouping and the T1 mean run with the points innermost
(independent, vectorisable); the IT2 type reducers run the block in lockstep (``typereduce/block.py``).

Layout: outputs ``o`` own items ``item_start[o]:item_start[o+1]``, sorted by ``c_lo``; item ``i`` sums the
firing of rules ``rule_index[rule_start[i]:rule_start[i+1]]`` in that order; ``c_hi`` is each output's
``c_hi`` sorted ascending and ``perm`` the items (positions within the output) in that order.
"""

from __future__ import annotations

import numpy as np

from fuzzyrules._jit import jit
from fuzzyrules.typereduce.block import interval_block, workspace

T_NORM_CODES = {"min": 0, "product": 1}
"""The t-norms the fused kernel folds itself; other t-norms fire in numpy first."""

BLOCK = 512


@jit
def _fire_block(rows, conj, t_norm, weights, weighted, start, nb, w):
    """w[r, :nb] = T_k rows[conj[r, k], start:start + nb] (times the rule weight), folded left to right."""
    width = conj.shape[1]
    for r in range(conj.shape[0]):
        first = rows[conj[r, 0]]
        if width == 1:
            for j in range(nb):
                w[r, j] = first[start + j]
        else:  # the first two conjuncts in one pass
            second = rows[conj[r, 1]]
            if t_norm == 1:
                for j in range(nb):
                    w[r, j] = first[start + j] * second[start + j]
            else:
                for j in range(nb):
                    w[r, j] = min(first[start + j], second[start + j])
        for k in range(2, width):
            row = rows[conj[r, k]]
            if t_norm == 1:
                for j in range(nb):
                    w[r, j] = w[r, j] * row[start + j]
            else:
                for j in range(nb):
                    w[r, j] = min(w[r, j], row[start + j])
        if weighted:
            for j in range(nb):
                w[r, j] = w[r, j] * weights[r]


@jit
def _group_block(w, a, m, rule_start, rule_index, nb, f):
    """f[i, :nb] = the firing of item a + i's rules, summed in rule order."""
    for i in range(m):
        s, e = rule_start[a + i], rule_start[a + i + 1]
        first = rule_index[s]
        for j in range(nb):
            f[i, j] = w[first, j]
        for q in range(s + 1, e):
            r = rule_index[q]
            for j in range(nb):
                f[i, j] += w[r, j]


@jit
def _reduce_block(w_lo, w_hi, interval_type, method, item_start, rule_start, rule_index, c_lo, c_hi, perm,
                  start, nb, buffers, y_l, y_r, fired):
    f_lo, f_hi, total, col_lo, col_hi, index, out_l, out_r, scratch = buffers
    for o in range(item_start.shape[0] - 1):
        a, b = item_start[o], item_start[o + 1]
        m = b - a
        if m == 0:  # no rule concludes this output
            for j in range(nb):
                y_l[o, start + j] = np.nan
                y_r[o, start + j] = np.nan
                fired[o, start + j] = False
            continue
        _group_block(w_lo, a, m, rule_start, rule_index, nb, f_lo)
        if interval_type:
            _group_block(w_hi, a, m, rule_start, rule_index, nb, f_hi)
        upper = f_hi if interval_type else f_lo
        for j in range(nb):
            total[j] = upper[0, j]
        for i in range(1, m):
            for j in range(nb):
                total[j] += upper[i, j]
        if not interval_type:
            for j in range(nb):
                num = f_lo[0, j] * c_lo[a]
                for i in range(1, m):
                    num += f_lo[i, j] * c_lo[a + i]
                ok = total[j] > 0
                y = num / total[j] if ok else np.nan
                y_l[o, start + j] = y
                y_r[o, start + j] = y
                fired[o, start + j] = ok
            continue
        alive = 0  # the columns that fire, compacted: the reducers assume some upper firing
        for j in range(nb):
            ok = total[j] > 0
            fired[o, start + j] = ok
            if ok:
                index[alive] = j
                alive += 1
            else:
                y_l[o, start + j] = np.nan
                y_r[o, start + j] = np.nan
        for i in range(m):
            for q in range(alive):
                col_lo[i, q] = f_lo[i, index[q]]
                col_hi[i, q] = f_hi[i, index[q]]
        if alive:
            interval_block(c_lo[a:b], c_hi[a:b], perm[a:b], col_lo[:m, :alive], col_hi[:m, :alive], alive, method,
                           out_l, out_r, scratch)
            for q in range(alive):
                y_l[o, start + index[q]] = out_l[q]
                y_r[o, start + index[q]] = out_r[q]


@jit
def _buffers(item_start, size):
    """Scratch of `_reduce_block` for blocks of `size` points: item firing, totals, compacted columns."""
    m = 1
    for o in range(item_start.shape[0] - 1):
        m = max(m, item_start[o + 1] - item_start[o])
    return (np.empty((m, size)), np.empty((m, size)), np.empty(size), np.empty((m, size)), np.empty((m, size)),
            np.empty(size, np.int64), np.empty(size), np.empty(size), workspace(m, size))


@jit
def cos_from_literals(rows, conj_lo, conj_hi, t_norm, weights, weighted, interval_type, method,
                      item_start, rule_start, rule_index, c_lo, c_hi, perm, y_l, y_r, fired):
    """Fire pure-conjunction rules from the membership rows `rows` (rows, N), then reduce each output.

    Rule r's lower firing folds rows ``conj_lo[r]`` with the t-norm (0 min, 1 product), its upper rows
    ``conj_hi[r]``; the padding row is all ones.
    """
    n_rules, n = conj_lo.shape[0], rows.shape[1]
    size = max(1, min(BLOCK, n))  # one point needs no block-sized scratch
    w_lo, w_hi = np.empty((n_rules, size)), np.empty((n_rules, size))
    buffers = _buffers(item_start, size)
    for start in range(0, n, BLOCK):
        nb = min(BLOCK, n - start)
        _fire_block(rows, conj_lo, t_norm, weights, weighted, start, nb, w_lo)
        if interval_type:
            _fire_block(rows, conj_hi, t_norm, weights, weighted, start, nb, w_hi)
        _reduce_block(w_lo, w_hi, interval_type, method, item_start, rule_start, rule_index, c_lo, c_hi, perm,
                      start, nb, buffers, y_l, y_r, fired)


@jit
def cos_from_firing(w_lo, w_hi, interval_type, method, item_start, rule_start, rule_index, c_lo, c_hi, perm,
                    y_l, y_r, fired):
    """Reduce each output from rule firing (R, N) computed elsewhere (rules with `or`, other t-norms)."""
    n_rules, n = w_lo.shape
    size = max(1, min(BLOCK, n))
    b_lo, b_hi = np.empty((n_rules, size)), np.empty((n_rules, size))
    buffers = _buffers(item_start, size)
    for start in range(0, n, BLOCK):
        nb = min(BLOCK, n - start)
        for r in range(n_rules):
            for j in range(nb):
                b_lo[r, j] = w_lo[r, start + j]
                b_hi[r, j] = w_hi[r, start + j]
        _reduce_block(b_lo, b_hi, interval_type, method, item_start, rule_start, rule_index, c_lo, c_hi, perm,
                      start, nb, buffers, y_l, y_r, fired)


IMPLICATION_CODES = {"min": 0, "product": 1}
AGGREGATION_CODES = {"max": 0, "sum": 1, "probor": 2}
"""The implications and aggregations the Mamdani kernel knows; others run in numpy."""


@jit
def centroid_t1(w, term_of, mf, x, implication, aggregation, y, fired):
    """T1 Mamdani: y[n] = sum_p a(x_p) x_p / sum_p a(x_p), a = S_r T(w[r, n], mf[term_of[r]]), sums in x order.

    `w` holds the firing (R, N) of the rules concluding this output (in rule order, `term_of` their terms).
    """
    n_rules, n_points = w.shape
    agg = np.empty(x.shape[0])
    for n in range(n_points):
        for r in range(n_rules):
            wr = w[r, n]
            row = mf[term_of[r]]
            for p in range(x.shape[0]):
                a = min(wr, row[p]) if implication == 0 else wr * row[p]
                if r == 0:
                    agg[p] = a
                elif aggregation == 0:
                    agg[p] = max(agg[p], a)
                elif aggregation == 1:
                    agg[p] = agg[p] + a
                else:
                    agg[p] = agg[p] + a - agg[p] * a
        num = agg[0] * x[0]
        den = agg[0]
        for p in range(1, x.shape[0]):
            num += agg[p] * x[p]
            den += agg[p]
        ok = den > 0
        fired[n] = ok
        y[n] = num / den if ok else np.nan
