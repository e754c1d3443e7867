"""A controller's centre-of-sets program as one flat table, and the batch kernel that runs a chunk in one call.

The batch path used to make three GIL-held calls a chunk (the bank's compiled pass, numpy's exp, the compiled
reduction) with numpy allocations between them, which left a second thread little to do in parallel. Here a
chunk of points runs in one `nogil` compiled call: per block of `kernel.BLOCK` points, the memberships
(`bank._fill`), numpy's own exp loop on the gaussian exponents (`numpy_exp.exp_flat`, the same bits as
`np.exp`), the heights, then `kernel.cos_block` (firing and reduction). Every point goes through the batch
path's operations in its order, so the bits are the same whatever the chunks, blocks or threads.

`pack(evaluator)` lays every table the kernels read into one float64 array (integers as their int64 bit
patterns, read back through ``table.view(np.int64)``): passing one array is the cheapest way into compiled
code, which the one-point path (``scalar.py``) needs as much as the batch. Layout: the header's scalars
(`HEADER` names them), then (offset, length) of each segment of `SEGMENTS`, then the segments, then the
one-point path's scratch (at header "scratch"; that path holds the GIL, so one call uses it at a time).
"""

from __future__ import annotations

import numpy as np

from fuzzyrules import _jit
from fuzzyrules._jit import jit
from fuzzyrules.compile import numpy_exp
from fuzzyrules.compile.bank import _fill
from fuzzyrules.compile.kernel import BLOCK, _buffers, cos_block

HEADER = ("n_in", "n_out", "n_rows", "clamp", "scaled", "g_start", "g_stop", "g_scaled", "t_norm", "weighted",
          "interval", "method", "n_rules", "width", "n_items", "items_cols", "scratch")
SEGMENTS = ("lo", "hi", "lin_rows", "lin_inputs", "a", "ab", "d", "dc", "left", "right", "height", "g_rows",
            "g_inputs", "g_mean", "g_q", "g_height", "conj_lo", "conj_hi", "weights", "item_start", "rule_start",
            "rule_index", "c_lo", "c_hi", "perm", "items", "defaults", "has_default")
INTEGER = {"lin_rows", "lin_inputs", "left", "right", "g_rows", "g_inputs", "conj_lo", "conj_hi", "item_start",
           "rule_start", "rule_index", "perm", "items", "has_default"}
SEG0 = len(HEADER)  # where the segments' (offset, length) pairs start

# segment numbers, as compile-time constants of the kernels
(LO, HI, LIN_ROWS, LIN_INPUTS, A, AB, D, DC, LEFT, RIGHT, HEIGHT, G_ROWS, G_INPUTS, G_MEAN, G_Q, G_HEIGHT, CONJ_LO,
 CONJ_HI, WEIGHTS, ITEM_START, RULE_START, RULE_INDEX, C_LO, C_HI, PERM, ITEMS, DEFAULTS, HAS_DEFAULT) = range(28)


def supported(evaluator) -> str | None:
    """Why `evaluator` has no packed program (and so neither the fused batch nor the compiled point), or None."""
    if not _jit.ENABLED:
        return "the JIT is off"
    if evaluator._general is not None:
        return "it uses fuzzylite features beyond the fast path (general evaluator)"
    if evaluator.defuzzifier != "cos":
        return f"defuzzify {evaluator.defuzzifier} (sampled sets)"
    if not evaluator._fused:
        return "rules with or / not, or a t-norm other than min and product"
    if evaluator._hedged:
        return "hedged propositions"
    if evaluator._bank._generic:
        return "membership curves other than triangles, trapezoids and gaussians"
    if not evaluator.inputs or not evaluator.outputs:
        return "no inputs or no outputs"
    if not numpy_exp.available():
        return "numpy's exp loop cannot be called from compiled code here"
    return None


def pack(evaluator) -> np.ndarray:
    """The flat table of `evaluator` (see the module's docstring); `supported(evaluator)` must be None."""
    bank = evaluator._bank
    g = bank._gauss
    lin_rows, lin_inputs, a, ab, d, dc, left, right, height, scaled, g_rows, g_inputs, g_mean, g_q = bank._tables
    conj_lo, conj_hi, t_norm, weights, weighted, interval, method, item_start, rule_start, rule_index, c_lo, c_hi, \
        perm, items = evaluator._fused_args
    plans = evaluator._plans
    segments = dict(
        lo=[evaluator.universes[k][0] for k in evaluator.inputs], hi=[evaluator.universes[k][1] for k in evaluator.inputs],
        lin_rows=lin_rows, lin_inputs=lin_inputs, a=a, ab=ab, d=d, dc=dc, left=left, right=right, height=height,
        g_rows=g_rows, g_inputs=g_inputs, g_mean=g_mean, g_q=g_q,
        g_height=g.height.ravel() if g is not None and g.height is not None else [],
        conj_lo=conj_lo, conj_hi=conj_hi, weights=weights, item_start=item_start, rule_start=rule_start,
        rule_index=rule_index, c_lo=c_lo, c_hi=c_hi, perm=perm, items=items,
        defaults=[np.nan if p.default is None else p.default for p in plans],
        has_default=[p.default is not None for p in plans])
    header = dict(n_in=len(evaluator.inputs), n_out=len(evaluator.outputs), n_rows=bank.size + 1,
                  clamp=evaluator.clamp, scaled=scaled, g_start=g.rows.start if g is not None else 0,
                  g_stop=g.rows.stop if g is not None else 0, g_scaled=g is not None and g.height is not None,
                  t_norm=t_norm, weighted=weighted, interval=interval, method=method, n_rules=conj_lo.shape[0],
                  width=conj_lo.shape[1], n_items=int(item_start[-1]), items_cols=items.shape[1], scratch=0)
    parts = [np.ravel(np.asarray(segments[name], dtype=np.int64 if name in INTEGER else np.float64))
             for name in SEGMENTS]
    ints = np.zeros(SEG0 + 2 * len(SEGMENTS), dtype=np.int64)
    ints[:SEG0] = [int(header[name]) for name in HEADER]
    offset = ints.size
    for k, part in enumerate(parts):
        ints[SEG0 + 2 * k: SEG0 + 2 * k + 2] = offset, part.size
        offset += part.size
    ints[HEADER.index("scratch")] = offset
    m = max(1, int(item_start[-1]))
    table = np.zeros(offset + 8 + 6 * m + header["n_in"] + header["n_rows"] + header["n_out"], dtype=np.float64)
    table.view(np.int64)[:ints.size] = ints
    for k, part in enumerate(parts):
        start = ints[SEG0 + 2 * k]
        if part.dtype == np.int64:
            table.view(np.int64)[start:start + part.size] = part
        else:
            table[start:start + part.size] = part
    return table


@jit
def floats(table, k):
    """Segment k of `table` as float64."""
    ib = table.view(np.int64)
    start = ib[SEG0 + 2 * k]
    return table[start:start + ib[SEG0 + 2 * k + 1]]


@jit
def ints(table, k):
    """Segment k of `table` as int64."""
    ib = table.view(np.int64)
    start = ib[SEG0 + 2 * k]
    return ib[start:start + ib[SEG0 + 2 * k + 1]]


def _fetch_add():
    """`fetch_add(counter, value)`: atomically counter[0] += value, returning the value before (LLVM's
    atomicrmw), so that threads can share out chunks without the GIL."""
    from numba import types
    from numba.core import cgutils
    from numba.extending import intrinsic

    @intrinsic
    def fetch_add(typingctx, counter, value):
        def codegen(context, builder, signature, args):
            ary = context.make_array(signature.args[0])(context, builder, args[0])
            pointer = cgutils.get_item_pointer(context, builder, signature.args[0], ary,
                                               [context.get_constant(types.intp, 0)])
            return builder.atomic_rmw("add", pointer, args[1], "seq_cst")

        return types.int64(counter, types.int64), codegen

    return fetch_add


fetch_add = _fetch_add() if _jit.ENABLED else None


@jit
def cos_shared(table, xs, n, chunk, counter, y_l, y_r, fired):
    """`cos_chunk` on the chunks ``[c chunk, (c + 1) chunk)`` of ``range(n)``, each taken with an atomic
    ticket from counter[0]: any number of threads run this at once, GIL released, each taking the next chunk
    not yet taken until none is left; counter[1] counts the chunks done. `counter` is int64 (2,), zeros at
    the start. A thread that starts after the last chunk was taken does nothing."""
    while True:
        c = fetch_add(counter[:1], 1)
        if c * chunk >= n:
            return
        cos_chunk(table, xs, c * chunk, min(n, (c + 1) * chunk), y_l, y_r, fired)
        fetch_add(counter[1:], 1)


@jit
def cos_chunk(table, xs, start, stop, y_l, y_r, fired):
    """Centre of sets of the points ``start:stop`` of `xs` (n_in, N; validated and clamped): y_l, y_r and
    fired (n_out, N) written in those columns, block by block, in one call."""
    ib = table.view(np.int64)
    n_in, n_rows, width, n_rules, cols = ib[0], ib[2], ib[13], ib[12], ib[15]
    size = max(1, min(BLOCK, stop - start))
    x_flat, rows_flat = np.empty(n_in * size), np.empty(n_rows * size)
    call = np.empty(5, np.int64)
    item_start = ints(table, ITEM_START)
    buffers = _buffers(item_start, size)
    conj_lo = ints(table, CONJ_LO).reshape((n_rules, width))
    conj_hi = ints(table, CONJ_HI).reshape((n_rules, width))
    items = ints(table, ITEMS).reshape((n_rules, cols))
    weights, rule_start, rule_index = floats(table, WEIGHTS), ints(table, RULE_START), ints(table, RULE_INDEX)
    c_lo, c_hi, perm = floats(table, C_LO), floats(table, C_HI), ints(table, PERM)
    t_norm, weighted, interval, method = ib[8], ib[9] != 0, ib[10] != 0, ib[11]
    # the membership tables' views once a chunk: a view costs more than the arithmetic of a small block
    lin_rows, lin_inputs, a, ab = ints(table, LIN_ROWS), ints(table, LIN_INPUTS), floats(table, A), floats(table, AB)
    d, dc, left, right, height = floats(table, D), floats(table, DC), ints(table, LEFT), ints(table, RIGHT), \
        floats(table, HEIGHT)
    g_rows, g_inputs, g_mean, g_q = ints(table, G_ROWS), ints(table, G_INPUTS), floats(table, G_MEAN), \
        floats(table, G_Q)
    g_height = floats(table, G_HEIGHT)
    g_start, g_stop, scaled = ib[5], ib[6], ib[4] != 0
    for s in range(start, stop, BLOCK):
        nb = min(BLOCK, stop - s)
        x = x_flat[:n_in * nb].reshape((n_in, nb))
        for v in range(n_in):
            for j in range(nb):
                x[v, j] = xs[v, s + j]
        rows = rows_flat[:n_rows * nb].reshape((n_rows, nb))
        _fill(x, rows, lin_rows, lin_inputs, a, ab, d, dc, left, right, height, scaled, g_rows, g_inputs, g_mean,
              g_q)
        numpy_exp.exp_flat(rows.ctypes.data, g_start * nb, g_stop * nb, call)
        if ib[7]:
            for g in range(g_stop - g_start):
                h = g_height[g]
                for j in range(nb):
                    rows[g_start + g, j] = rows[g_start + g, j] * h + 0.0
        for j in range(nb):
            rows[n_rows - 1, j] = 1.0
        cos_block(rows, 0, nb, s, conj_lo, conj_hi, t_norm, weights, weighted, interval, method, item_start,
                  rule_start, rule_index, c_lo, c_hi, perm, items, buffers, y_l, y_r, fired)
