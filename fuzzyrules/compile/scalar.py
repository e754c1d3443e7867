"""One point in one compiled call: `ControllerEvaluator.point(*values)`.

The batch path pays for dicts, input checks, numpy allocations and several Python layers around a few tens of
nanoseconds of arithmetic. Here one generic kernel (compiled once for every controller, cached on disk) reads
the controller's packed program (``fused.pack``: one array, the cheapest argument to pass) and takes the
inputs as a tuple of floats; a thin entry per output count returns the outputs as a tuple of floats. No
allocation a call (the scratch is the program's own; the entry holds the GIL, so one call uses it at a
time). The operations are the batch path's, in its order, so the numbers are the same bits:

    memberships: `bank._fill`'s formulas, numpy's exp loop, the heights (`fused.cos_chunk`'s on one point)
    T1:  y = sum_i F_i c_i / sum_i F_i   (items summed in order, as `kernel._reduce_output`)
    IT2: y = (y_l + y_r) / 2             KM: `typereduce.block`'s search written for one point (`_km`);
                                         EKM, EIASC, exhaustive: `interval_block` itself on one column

What the compiled path does not cover (`fused.supported` says why) and the points it hands back (a NaN input,
a value outside a universe with ``clamp=False``, no rule firing without a default) go through the batch path:
same numbers, same errors.
"""

from __future__ import annotations

import numpy as np

from fuzzyrules import _jit
from fuzzyrules._jit import jit
from fuzzyrules.compile import fused, numpy_exp
from fuzzyrules.compile.fused import (AB, C_HI, C_LO, CONJ_HI, CONJ_LO, DC, DEFAULTS, G_HEIGHT, G_INPUTS, G_MEAN,
                                      G_Q, G_ROWS, HAS_DEFAULT, RULE_INDEX, RULE_START, HEIGHT, HI, ITEM_START, ITEMS, LEFT, LIN_INPUTS,
                                      LIN_ROWS, LO, PERM, RIGHT, WEIGHTS, A, D, floats, ints)
from fuzzyrules.errors import EvaluationError, error
from fuzzyrules.typereduce.block import _exact_count, interval_block, workspace


U = np.uint64
"""Indexing with `U(i)`, i >= 0, spares numba's test for a negative index: in the firing loops it was a third
of their instructions (elsewhere it did not pay, measured)."""


class PointFallback(Exception):
    """Raised by the compiled point: this point needs the batch path (which explains the error, if any)."""


def unsupported(evaluator) -> str | None:
    """Why `evaluator` has no compiled one-point path, or None when it has one."""
    return fused.supported(evaluator)


@jit
def _km(c, lo, hi, order, w, k):
    """KM's endpoint search of `typereduce.block.left_switch` (method 0) for one point: item i is row
    ``order[i]`` of the (M, 1) firing `lo`, `hi`; returns the last mean, the switch count in k[0]. The
    block's steps for a block of one column, operation for operation (`_exact_count` is the block's own)."""
    m = c.shape[0]
    k_min = 1
    for i in range(m - 1, -1, -1):
        if hi[U(order[i]), 0] > 0:
            k_min = i + 1
    k_max = max(m - 1, k_min)
    mid = 0.5 * (lo[U(order[0]), 0] + hi[U(order[0]), 0])
    num = mid * c[0]
    den = mid
    for i in range(1, m):
        mid = 0.5 * (lo[U(order[i]), 0] + hi[U(order[i]), 0])
        num += mid * c[i]
        den += mid
    y = num / den
    k[0] = -1
    top = abs(c[0])
    for i in range(1, m):
        top = max(top, abs(c[i]))
    tol = 8.0 * (m + 1) * 2.220446049250313e-16 * top
    for _ in range(m + 2):
        kn, near = 0, 0
        for i in range(m):
            kn += c[i] <= y
            near += (c[i] >= y - tol) & (c[i] < y + tol)
        if near > 0:  # some c within rounding of y (rare)
            kn = _exact_count(c, lo, hi, order, 0, k, w)
        kn = min(max(kn, k_min), k_max)
        if kn == k[0]:
            break
        k[0] = kn
        wi = hi[U(order[0]), 0] if kn > 0 else lo[U(order[0]), 0]
        num = wi * c[0]
        den = wi
        for i in range(1, m):
            wi = hi[U(order[i]), 0] if i < kn else lo[U(order[i]), 0]
            num += wi * c[i]
            den += wi
        y = num / den
    return y


@jit
def _interval(method, c_lo, c_hi, perm, f_lo, f_hi, w, order, k):
    """(y_l, y_r) of one output's items at one point, every item's upper firing summed > 0; f_lo, f_hi (M, 1).
    Scratch: `w` (2 M,) float64, `order` (2 M,) and `k` (1,) int64."""
    m = c_lo.shape[0]
    if method != 0:  # the block reducer itself, on one column
        y_l, y_r = np.empty(1), np.empty(1)
        interval_block(c_lo, c_hi, perm, f_lo, f_hi, 1, method, y_l, y_r, workspace(m, 1))
        return y_l[0], y_r[0]
    cm, w = w[m:2 * m], w[:m]  # identity then the mirrored c_hi order in `order`; -c_hi mirrored in cm
    for i in range(m):
        order[i] = i
        order[m + i] = perm[m - 1 - i]
        cm[i] = -c_hi[m - 1 - i]
    y_l = _km(c_lo, f_lo, f_hi, order[:m], w, k)
    _km(cm, f_lo, f_hi, order[m:], w, k)
    kr = m - k[0]  # switched_mean(c_hi, lo, hi, perm, m - k): the right endpoint back in ascending c_hi
    wi = f_lo[U(perm[0]), 0] if kr > 0 else f_hi[U(perm[0]), 0]
    num = wi * c_hi[0]
    den = wi
    for i in range(1, m):
        wi = f_lo[U(perm[i]), 0] if i < kr else f_hi[U(perm[i]), 0]
        num += wi * c_hi[i]
        den += wi
    return y_l, num / den


@jit
def _memberships(table, ib, s, x, rows, call):
    """s[rows:rows + n_rows] = the membership rows at the one point s[x:x + n_in]: `fused.cos_chunk`'s
    formulas (`bank._fill`'s, numpy's exp loop, the heights, the ones row). Tables and scratch `s` are read
    at offsets, not through views: a view costs more than the arithmetic it serves here."""
    seg = fused.SEG0
    lin_rows, lin_inputs, n_lin = ib[seg + 2 * LIN_ROWS], ib[seg + 2 * LIN_INPUTS], ib[seg + 2 * LIN_ROWS + 1]
    a, ab, d, dc = ib[seg + 2 * A], ib[seg + 2 * AB], ib[seg + 2 * D], ib[seg + 2 * DC]
    left, right, height = ib[seg + 2 * LEFT], ib[seg + 2 * RIGHT], ib[seg + 2 * HEIGHT]
    scaled = ib[4] != 0
    for g in range(n_lin):
        v = s[x + ib[lin_inputs + g]]
        ag, abg, dg, dcg, hg = table[a + g], table[ab + g], table[d + g], table[dc + g], table[height + g]
        step_l, step_r = ib[left + g] != 0, ib[right + g] != 0
        if not step_l and not step_r and not scaled:
            mu = min(min(max((v - ag) / abg, 0.0), 1.0), min(max((dg - v) / dcg, 0.0), 1.0))
        else:
            rise = (v >= ag) * 1.0 if step_l else min(max((v - ag) / abg, 0.0), 1.0)
            fall = (v <= dg) * 1.0 if step_r else min(max((dg - v) / dcg, 0.0), 1.0)
            mu = min(rise, fall)
            mu = mu * hg + 0.0 if scaled else mu
        s[rows + ib[lin_rows + g]] = mu
    g_rows, g_inputs, n_g = ib[seg + 2 * G_ROWS], ib[seg + 2 * G_INPUTS], ib[seg + 2 * G_ROWS + 1]
    g_mean, g_q = ib[seg + 2 * G_MEAN], ib[seg + 2 * G_Q]
    for g in range(n_g):
        dx = s[x + ib[g_inputs + g]] - table[g_mean + g]
        s[rows + ib[g_rows + g]] = -(dx * dx) / table[g_q + g]
    g_start, g_stop = ib[5], ib[6]
    numpy_exp.exp_flat(s.ctypes.data + 8 * rows, g_start, g_stop, call)
    if ib[7]:
        g_height = ib[seg + 2 * G_HEIGHT]
        for g in range(g_stop - g_start):
            s[rows + g_start + g] = s[rows + g_start + g] * table[g_height + g] + 0.0
    s[rows + ib[2] - 1] = 1.0


@jit
def _fire(table, ib, s, rows, f_lo, f_hi):
    """s[U(f_lo:f_lo + n_items)] = each item's rules' lower firing summed in rule order (IT2: at f_hi, the
    upper firing), as `kernel._fire_all` sums them: from 0.0, rules ascending, each rule fired once and added
    to the item it concludes for each output (``items``, the program's `kernel.item_of`). Rule by rule, the
    products are independent and the items' sums interleave; item by item (rule_index order), one chain of
    dependent additions ran the length of all the rules' firing. At offsets as `_memberships`."""
    seg = fused.SEG0
    width, t_norm, n_rules, n_items, cols = ib[U(13)], ib[U(8)], ib[U(12)], ib[U(14)], ib[U(15)]
    conj_lo, conj_hi, weights = ib[U(seg + 2 * CONJ_LO)], ib[U(seg + 2 * CONJ_HI)], ib[U(seg + 2 * WEIGHTS)]
    items = ib[U(seg + 2 * ITEMS)]
    weighted, interval = ib[U(9)] != 0, ib[U(10)] != 0
    for i in range(n_items):
        s[U(f_lo + i)] = 0.0
        s[U(f_hi + i)] = 0.0
    if width == 2 and not weighted and t_norm == 1 and cols == 2 and not interval:  # T1's usual rules
        for r in range(n_rules):
            at = U(conj_lo + 2 * r)
            t = s[U(rows + ib[at])] * s[U(rows + ib[at + U(1)])]
            i0, i1 = ib[U(items + 2 * r)], ib[U(items + 2 * r + 1)]
            if i0 >= 0:
                s[U(f_lo + i0)] += t
            if i1 >= 0:
                s[U(f_lo + i1)] += t
        return
    for r in range(n_rules):
        at = r * width
        t = s[U(rows + ib[U(conj_lo + at)])]
        for k in range(1, width):
            v = s[U(rows + ib[U(conj_lo + at + k)])]
            t = t * v if t_norm == 1 else min(t, v)
        if weighted:
            t = t * table[U(weights + r)]
        u = 0.0
        if interval:
            u = s[U(rows + ib[U(conj_hi + at)])]
            for k in range(1, width):
                v = s[U(rows + ib[U(conj_hi + at + k)])]
                u = u * v if t_norm == 1 else min(u, v)
            if weighted:
                u = u * table[U(weights + r)]
        for o in range(cols):
            i = ib[U(items + r * cols + o)]
            if i >= 0:
                s[U(f_lo + i)] += t
                s[U(f_hi + i)] += u


@jit
def point_values(values, table):
    """The outputs (n_out,) of one point `values` (a tuple of floats) of the program `table`; raises
    `PointFallback` for what the batch path must take (and explain). Tables are read at their offsets, not
    through views (a view costs more than the arithmetic it serves here)."""
    ib = table.view(np.int64)
    seg = fused.SEG0
    n_in, n_out, n_rows, n_items = ib[0], ib[1], ib[2], ib[14]
    m_all = max(1, n_items)
    # scratch: [0:5] the exp loop's call and [5] KM's switch count (int64), [8:8 + 2 m] the items' order
    # (int64), then x, rows, f_lo, f_hi, w (2 m), y
    x = 8 + 2 * m_all
    rows = x + n_in
    f_lo = rows + n_rows
    f_hi = f_lo + m_all
    w = f_hi + m_all
    y = w + 2 * m_all
    s = table[ib[16]:]  # the program's scratch (fused.pack sized it): no allocation a call
    iv = s.view(np.int64)
    lo, hi = ib[seg + 2 * LO], ib[seg + 2 * HI]
    for v in range(n_in):
        value = values[v]
        if value != value:
            raise PointFallback()
        if value < table[lo + v] or value > table[hi + v]:
            if not ib[3]:
                raise PointFallback()
            value = min(max(value, table[lo + v]), table[hi + v])
        s[x + v] = value
    _memberships(table, ib, s, x, rows, iv)
    interval = ib[10] != 0
    _fire(table, ib, s, rows, f_lo, f_hi)
    upper = f_hi if interval else f_lo
    item_start, c_lo = ib[seg + 2 * ITEM_START], ib[seg + 2 * C_LO]
    defaults, has_default = ib[seg + 2 * DEFAULTS], ib[seg + 2 * HAS_DEFAULT]
    for o in range(n_out):
        first, end = ib[item_start + o], ib[item_start + o + 1]
        total = -1.0
        if end > first:  # the totals and means of kernel._reduce_output, item by item
            total = s[upper + first]
            for i in range(first + 1, end):
                total += s[upper + i]
        if total > 0:
            if interval:
                m = end - first
                y_l, y_r = _interval(ib[11], floats(table, C_LO)[first:end], floats(table, C_HI)[first:end],
                                     ints(table, PERM)[first:end], s[f_lo + first:f_lo + end].reshape((m, 1)),
                                     s[f_hi + first:f_hi + end].reshape((m, 1)), s[w:w + 2 * m], iv[8:8 + 2 * m],
                                     iv[5:6])
                s[y + o] = 0.5 * (y_l + y_r)
            else:
                num = s[f_lo + first] * table[c_lo + first]
                for i in range(first + 1, end):
                    num += s[f_lo + i] * table[c_lo + i]
                s[y + o] = num / total
        elif ib[has_default + o]:
            d = table[defaults + o]
            s[y + o] = 0.5 * (d + d) if interval else d
        else:
            raise PointFallback()
    return s[y:y + n_out]


def _tuple_entry(n_out: int):
    """The jitted `(values, table) -> tuple of n_out floats`: a module-level function per output count for
    up to `len(_BY_OUTPUTS)` outputs (cached on disk like any kernel), else a closure (compiled per process)."""
    from numba.np.unsafe.ndarray import to_fixed_tuple

    def entry(values, table):
        return to_fixed_tuple(point_values(values, table), n_out)

    return jit(entry, nogil=False)


if _jit.ENABLED:
    from numba.np.unsafe.ndarray import to_fixed_tuple

    # hold the GIL: one call at a time uses the program's scratch
    def _outputs_1(values, table):
        return to_fixed_tuple(point_values(values, table), 1)

    def _outputs_2(values, table):
        return to_fixed_tuple(point_values(values, table), 2)

    def _outputs_3(values, table):
        return to_fixed_tuple(point_values(values, table), 3)

    def _outputs_4(values, table):
        return to_fixed_tuple(point_values(values, table), 4)

    _BY_OUTPUTS = {k + 1: jit(f, nogil=False) for k, f in enumerate((_outputs_1, _outputs_2, _outputs_3, _outputs_4))}
else:
    _BY_OUTPUTS = {}


def _entry(n_in: int, n_out: int):
    """The compiled entry `(values, table) -> tuple of n_out floats` for `n_in` inputs (one per arity)."""
    from numba import types

    entry = _BY_OUTPUTS[n_out] if n_out in _BY_OUTPUTS else _tuple_entry(n_out)
    signature = (types.UniTuple(types.float64, n_in), types.float64[::1])
    entry.compile(signature)
    return entry.overloads[signature].entry_point  # called directly: no dispatch on the argument types


_ENTRIES: dict[tuple[int, int], object] = {}


def evaluate_point(entry, inputs, names: tuple[str, ...], outputs: tuple[str, ...]) -> dict | None:
    """`evaluate` of one point given as plain numbers through the compiled entry point (a callable of the
    values' tuple), or None (the batch path then takes it: arrays, missing or unknown names, a point the
    compiled path hands back)."""
    if type(inputs) is not dict or len(inputs) != len(names):
        return None
    values = []
    for k in names:
        v = inputs.get(k)
        if not isinstance(v, (float, int)) or isinstance(v, bool):
            return None
        values.append(float(v))
    try:
        ys = entry(tuple(values))
    except PointFallback:
        return None
    return {k: np.asarray(y) for k, y in zip(outputs, ys)}


def point_function(evaluator):
    """(point, entry, why): `evaluator.point`, the compiled entry of the values' tuple (None without one) and
    why not."""
    names, outputs = evaluator.inputs, evaluator.outputs

    def slow(values):
        if len(values) != len(names):
            raise EvaluationError([error(f"'{evaluator.name}'.point takes {len(names)} values, in the order "
                                         f"{', '.join(names)}; got {len(values)}")])
        out = evaluator.evaluate(dict(zip(names, values)))
        return tuple(float(out[k]) for k in outputs)

    why = unsupported(evaluator)
    if why is not None:
        def point(*values):
            return slow(values)

        return point, None, why
    arity = (len(names), len(outputs))
    if arity not in _ENTRIES:
        _ENTRIES[arity] = _entry(*arity)
    compiled, table = _ENTRIES[arity], evaluator._program()

    def point(*values):
        try:
            return compiled(values, table)
        except (PointFallback, TypeError, ValueError):  # a point to explain, or not a tuple of numbers
            return slow(values)

    return point, lambda values: compiled(values, table), None
