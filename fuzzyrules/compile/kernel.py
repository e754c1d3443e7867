"""Centre-of-sets evaluation compiled by the JIT: firing, grouping, type reduction, block by block.

The numpy evaluator (``controller.py``) computes the same thing array by array; these loops do the same
IEEE operations in the same order for each point, so both give the same bits. Memberships come from
``MembershipBank`` before (its exponentials are numpy's: numpy's and libm's differ in the last bit).

Points are taken in blocks of `BLOCK`: firing, grouping and the T1 mean run with the points innermost
(independent, vectorisable; each rule fires once and goes straight into the sums of the items it concludes,
so the rules' firing is never stored); the IT2 type reducers run the block in lockstep (``typereduce/block.py``).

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
SMALL = 8
"""Below this many points a block is fired point by point (see `_fire_all_small`)."""


@jit
def item_of(item_start, rule_start, rule_index, n_rules):
    """(R, O): the item (a row of the stacked item firing) rule r concludes for output o, or -1."""
    n_out = item_start.shape[0] - 1
    out = np.full((n_rules, max(1, n_out)), -1, np.int64)
    for o in range(n_out):
        for i in range(item_start[o], item_start[o + 1]):
            for q in range(rule_start[i], rule_start[i + 1]):
                out[rule_index[q], o] = i
    return out


@jit
def _fire_all(rows, conj, t_norm, weights, weighted, start, nb, item_of, n_items, t, f):
    """f[i, :nb] = the firing of item i's rules summed in rule order, for every item of every output.

    Each rule fires once: the t-norm (0 min, 1 product) of its rows ``rows[conj[r], start:start + nb]``
    folded left to right, times its weight; then it is added to the item it concludes for each output.
    Rules go in ascending order, the order numpy sums an item's rules in (from 0: x + 0 is x for x >= 0).
    The loops index row views from 0 (``row[j]``, j in range(nb)): numba then knows no index is negative,
    and the loops vectorise.
    """
    width = conj.shape[1]
    for i in range(n_items):
        for j in range(nb):
            f[np.uint64(i), np.uint64(j)] = 0.0
    if nb < SMALL:
        _fire_all_small(rows, conj, t_norm, weights, weighted, start, nb, item_of, f)
        return
    for r in range(conj.shape[0]):
        if width == 2 and not weighted and item_of.shape[1] == 2 and item_of[r, 0] >= 0 and item_of[r, 1] >= 0:
            # the paper's shape (two-input rules, two outputs): fire and add to both items in one pass; indexed
            # unsigned rather than through row views (a view per row and rule cost more than a small block)
            a, b = np.uint64(conj[r, 0]), np.uint64(conj[r, 1])
            i0, i1 = np.uint64(item_of[r, 0]), np.uint64(item_of[r, 1])
            if t_norm == 1:
                for j in range(nb):
                    v = rows[a, np.uint64(start + j)] * rows[b, np.uint64(start + j)]
                    f[i0, j] += v
                    f[i1, j] += v
            else:
                for j in range(nb):
                    v = min(rows[a, np.uint64(start + j)], rows[b, np.uint64(start + j)])
                    f[i0, j] += v
                    f[i1, j] += v
            continue
        first = rows[conj[r, 0], start:start + nb]
        if width == 1:
            for j in range(nb):
                t[j] = first[j]
        else:  # the first two conjuncts in one pass
            second = rows[conj[r, 1], start:start + nb]
            if t_norm == 1:
                for j in range(nb):
                    t[j] = first[j] * second[j]
            else:
                for j in range(nb):
                    t[j] = min(first[j], second[j])
        for k in range(2, width):
            row = rows[conj[r, k], start:start + nb]
            if t_norm == 1:
                for j in range(nb):
                    t[j] = t[j] * row[j]
            else:
                for j in range(nb):
                    t[j] = min(t[j], row[j])
        if weighted:
            w = weights[r]
            for j in range(nb):
                t[j] = t[j] * w
        for o in range(item_of.shape[1]):
            i = item_of[r, o]
            if i >= 0:
                fi = f[i]
                for j in range(nb):
                    fi[j] += t[j]


@jit
def _fire_all_small(rows, conj, t_norm, weights, weighted, start, nb, item_of, f):
    """`_fire_all` for a few points (one-point calls): the same operations, indexed directly, since making
    the row views costs more than it saves here."""
    for j in range(nb):
        for r in range(conj.shape[0]):
            t = rows[conj[r, 0], start + j]
            for k in range(1, conj.shape[1]):
                v = rows[conj[r, k], start + j]
                t = t * v if t_norm == 1 else min(t, v)
            if weighted:
                t = t * weights[r]
            for o in range(item_of.shape[1]):
                i = item_of[r, o]
                if i >= 0:
                    f[i, j] += t


@jit
def _group_block(w, start, a, m, rule_start, rule_index, nb, f):
    """f[i, :nb] = the firing ``w[:, start:start + nb]`` of item a + i's rules, summed in rule order."""
    for i in range(m):
        fi = f[i]
        s, e = rule_start[a + i], rule_start[a + i + 1]
        first = w[rule_index[s], start:start + nb]
        for j in range(nb):
            fi[j] = first[j]
        for q in range(s + 1, e):
            row = w[rule_index[q], start:start + nb]
            for j in range(nb):
                fi[j] += row[j]


@jit
def _reduce_output(o, f_lo, f_hi, interval_type, method, a, b, c_lo, c_hi, perm, start, nb, buffers, y_l, y_r,
                   fired):
    """Output o's y_l, y_r and fired for the block, from its items' grouped firing f_lo, f_hi (m, :nb)."""
    _, _, total, col_lo, col_hi, index, out_l, out_r, scratch, num = buffers
    m = b - a
    u = np.uint64
    if not interval_type:  # T1: the weighted average, summed item by item as numpy does, total and numerator
        c = c_lo[a]        # in one pass over the items (the same sums, each row read once)
        for j in range(nb):
            v = f_lo[0, u(j)]
            total[u(j)] = v
            num[u(j)] = v * c
        for i in range(1, m):
            c = c_lo[a + i]
            for j in range(nb):
                v = f_lo[u(i), u(j)]
                total[u(j)] += v
                num[u(j)] += v * c
        for j in range(nb):
            ok = total[u(j)] > 0
            y = num[u(j)] / total[u(j)] if ok else np.nan
            y_l[u(o), u(start + j)] = y
            y_r[u(o), u(start + j)] = y
            fired[u(o), u(start + j)] = ok
        return
    for j in range(nb):  # indexed, not through row views (a view a row cost more than a small block)
        total[u(j)] = f_hi[0, u(j)]
    for i in range(1, m):
        for j in range(nb):
            total[u(j)] += f_hi[u(i), u(j)]
    alive = 0  # the columns that fire: the reducers assume some upper firing
    for j in range(nb):
        ok = total[j] > 0
        fired[o, start + j] = ok
        if ok:
            index[alive] = j
            alive += 1
        else:
            y_l[o, start + j] = np.nan
            y_r[o, start + j] = np.nan
    if alive == nb:  # all fire (the usual case): reduce in place
        interval_block(c_lo[a:b], c_hi[a:b], perm[a:b], f_lo[:m], f_hi[:m], nb, method, out_l, out_r, scratch)
        for j in range(nb):
            y_l[o, start + j] = out_l[j]
            y_r[o, start + j] = out_r[j]
        return
    for i in range(m):  # compacted copies of the firing columns
        for q in range(alive):
            col_lo[i, q] = f_lo[i, index[q]]
            col_hi[i, q] = f_hi[i, index[q]]
    if alive:
        interval_block(c_lo[a:b], c_hi[a:b], perm[a:b], col_lo[:m], col_hi[:m], alive, method, out_l, out_r,
                       scratch)
        for q in range(alive):
            y_l[o, start + index[q]] = out_l[q]
            y_r[o, start + index[q]] = out_r[q]


@jit
def _no_items(o, start, nb, y_l, y_r, fired):
    """An output no rule concludes: nan, not fired."""
    for j in range(nb):
        y_l[o, start + j] = np.nan
        y_r[o, start + j] = np.nan
        fired[o, start + j] = False


@jit
def _buffers(item_start, size):
    """Scratch for blocks of `size` points: (f_lo, f_hi, total, col_lo, col_hi, index, out_l, out_r, scratch,
    num): the items' firing (every output's items stacked), totals, compacted columns, the reducers'
    workspace. out_r doubles as the firing row of `_fire_all`, which is done with it before the reducers."""
    m = 1
    for o in range(item_start.shape[0] - 1):
        m = max(m, item_start[o + 1] - item_start[o])
    total = max(1, item_start[-1])
    return (np.empty((total, size)), np.empty((total, size)), np.empty(size), np.empty((m, size)),
            np.empty((m, size)), np.empty(size, np.int64), np.empty(size), np.empty(size), workspace(m, size),
            np.empty(size))


@jit
def cos_from_literals(rows, conj_lo, conj_hi, t_norm, weights, weighted, interval_type, method,
                      item_start, rule_start, rule_index, c_lo, c_hi, perm, items, y_l, y_r, fired):
    """Fire pure-conjunction rules from the membership rows `rows` (rows, N), then reduce each output.

    Rule r's lower firing folds rows ``conj_lo[r]`` with the t-norm (0 min, 1 product), its upper rows
    ``conj_hi[r]``; the padding row is all ones. `items` is `item_of(item_start, rule_start, rule_index, R)`.
    """
    n = rows.shape[1]
    buffers = _buffers(item_start, max(1, min(BLOCK, n)))  # one point needs no block-sized scratch
    for start in range(0, n, BLOCK):
        cos_block(rows, start, min(BLOCK, n - start), start, conj_lo, conj_hi, t_norm, weights, weighted,
                  interval_type, method, item_start, rule_start, rule_index, c_lo, c_hi, perm, items, buffers, y_l,
                  y_r, fired)


@jit
def cos_block(rows, start, nb, out, conj_lo, conj_hi, t_norm, weights, weighted, interval_type, method,
              item_start, rule_start, rule_index, c_lo, c_hi, perm, items, buffers, y_l, y_r, fired):
    """One block of `cos_from_literals`: the columns ``start:start + nb`` of `rows` (nb <= the buffers'
    size), their outputs written to the columns ``out:out + nb``."""
    f_lo, f_hi, t = buffers[0], buffers[1], buffers[7]
    n_items = item_start[-1]
    _fire_all(rows, conj_lo, t_norm, weights, weighted, start, nb, items, n_items, t, f_lo)
    if interval_type:
        _fire_all(rows, conj_hi, t_norm, weights, weighted, start, nb, items, n_items, t, f_hi)
    for o in range(item_start.shape[0] - 1):
        a, b = item_start[o], item_start[o + 1]
        if a == b:
            _no_items(o, out, nb, y_l, y_r, fired)
            continue
        _reduce_output(o, f_lo[a:b], f_hi[a:b], interval_type, method, a, b, c_lo, c_hi, perm, out, nb,
                       buffers, y_l, y_r, fired)


@jit
def cos_from_firing(w_lo, w_hi, interval_type, method, item_start, rule_start, rule_index, c_lo, c_hi, perm,
                    y_l, y_r, fired):
    """Reduce each output from rule firing (R, N) computed elsewhere (rules with `or`, other t-norms)."""
    n = w_lo.shape[1]
    size = max(1, min(BLOCK, n))
    buffers = _buffers(item_start, size)
    f_lo, f_hi = buffers[0], buffers[1]
    for start in range(0, n, BLOCK):
        nb = min(BLOCK, n - start)
        for o in range(item_start.shape[0] - 1):
            a, b = item_start[o], item_start[o + 1]
            if a == b:
                _no_items(o, start, nb, y_l, y_r, fired)
                continue
            _group_block(w_lo, start, a, b - a, rule_start, rule_index, nb, f_lo)
            if interval_type:
                _group_block(w_hi, start, a, b - a, rule_start, rule_index, nb, f_hi)
            _reduce_output(o, f_lo[:b - a], f_hi[:b - a], interval_type, method, a, b, c_lo, c_hi, perm, start, nb,
                           buffers, y_l, y_r, fired)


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
