"""One point in one compiled call: `ControllerEvaluator.point(*values)`, compiled per controller.

The batch path pays for dicts, input checks, numpy allocations and several Python layers around a few
microseconds of arithmetic. Here a controller's tables (membership parameters, literal rows, consequent
items, centroids, defaults) are captured once in a jitted closure that takes the inputs as a tuple of floats
and returns the outputs as a tuple of floats: memberships (the bank's own compiled pass, then numpy's own exp
loop on the gaussian exponents, see `numpy_exp`), rule firing and the reduction. The operations are the batch
path's, in its order, so the numbers are the same bits:

    T1:  y = sum_i F_i c_i / sum_i F_i   (items summed in order, as `kernel._reduce_output`)
    IT2: y = (y_l + y_r) / 2             (`kernel.cos_from_literals` itself, on one point)

The closure is cached on disk (numba keys it by the captured tables). What the compiled path does not
cover (`unsupported` says which) and the points it hands back (a NaN input, a value outside a universe with
``clamp=False``, no rule firing without a default) go through the batch path: same numbers, same errors.
"""

from __future__ import annotations

import numpy as np

from fuzzyrules import _jit
from fuzzyrules._jit import jit
from fuzzyrules.compile import numpy_exp
from fuzzyrules.compile.bank import _fill
from fuzzyrules.compile.kernel import cos_from_literals
from fuzzyrules.errors import EvaluationError, error


class PointFallback(Exception):
    """Raised by the compiled point: this point needs the batch path (which explains the error, if any)."""


def unsupported(evaluator) -> str | None:
    """Why `evaluator` has no compiled one-point path, or None when it has one."""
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


def build(evaluator):
    """The compiled entry point of `evaluator`: a callable taking the inputs as a tuple of floats and
    returning the outputs as a tuple of floats (or raising `PointFallback`)."""
    from numba import types

    bank = evaluator._bank
    g = bank._gauss
    g_start, g_stop = (g.rows.start, g.rows.stop) if g is not None else (0, 0)
    g_scaled = g is not None and g.height is not None
    g_height = g.height.ravel().copy() if g_scaled else np.ones(0)
    lo = np.array([evaluator.universes[k][0] for k in evaluator.inputs])
    hi = np.array([evaluator.universes[k][1] for k in evaluator.inputs])
    defaults = np.array([np.nan if p.default is None else p.default for p in evaluator._plans])
    has_default = np.array([p.default is not None for p in evaluator._plans])
    tables = (evaluator.clamp, lo, hi, bank.size + 1, *bank._tables, g_start, g_stop, g_scaled, g_height,
              *evaluator._fused_args, defaults, has_default)
    values = types.UniTuple(types.float64, len(evaluator.inputs))
    kernel = _closure(*tables)
    kernel.compile((values,))
    return kernel.overloads[(values,)].entry_point  # called directly: no dispatch on the argument types


def _memberships(values, clamp, lo, hi, n_rows, lin_rows, lin_inputs, a, ab, d, dc, left, right, height, scaled,
                 g_rows, g_inputs, g_mean, g_q, g_start, g_stop, g_scaled, g_height):
    """(n_rows, 1) membership rows of one point: `MembershipBank.evaluate` on one column, the inputs under
    the batch path's universe policy (`inputs.prepare_matrix`)."""
    n_in = lo.shape[0]
    x = np.empty((n_in, 1))
    for v in range(n_in):
        value = values[v]
        if value != value:
            raise PointFallback()
        if value < lo[v] or value > hi[v]:
            if not clamp:
                raise PointFallback()
            value = min(max(value, lo[v]), hi[v])
        x[v, 0] = value
    rows = np.empty((n_rows, 1))
    _fill(x, rows, lin_rows, lin_inputs, a, ab, d, dc, left, right, height, scaled, g_rows, g_inputs, g_mean, g_q)
    numpy_exp.exp_inplace(rows, g_start, g_stop, np.empty(5, np.int64))
    if g_scaled:
        for j in range(g_stop - g_start):
            rows[g_start + j, 0] = rows[g_start + j, 0] * g_height[j] + 0.0
    rows[n_rows - 1, 0] = 1.0
    return rows


_memberships_jit = jit(_memberships)


def _closure(clamp, lo, hi, n_rows, lin_rows, lin_inputs, a, ab, d, dc, left, right, height, scaled, g_rows,
                g_inputs, g_mean, g_q, g_start, g_stop, g_scaled, g_height, conj_lo, conj_hi, t_norm, weights,
                weighted, interval, method, item_start, rule_start, rule_index, c_lo, c_hi, perm, items, defaults,
                has_default):
    """The jitted point of one controller: every argument is a constant of its compiled code (which lets LLVM
    fold the sizes and branches of the reducers: a generic kernel taking the tables is 3-4x slower here)."""
    from numba.np.unsafe.ndarray import to_fixed_tuple

    n_out, width = defaults.shape[0], conj_lo.shape[1]

    @jit
    def point(values):
        rows = _memberships_jit(values, clamp, lo, hi, n_rows, lin_rows, lin_inputs, a, ab, d, dc, left, right,
                                height, scaled, g_rows, g_inputs, g_mean, g_q, g_start, g_stop, g_scaled, g_height)
        y = np.empty(n_out)
        if interval:  # IT2: the batch kernel itself on one point
            y_l, y_r = np.empty((n_out, 1)), np.empty((n_out, 1))
            fired = np.empty((n_out, 1), np.bool_)
            cos_from_literals(rows, conj_lo, conj_hi, t_norm, weights, weighted, interval, method, item_start,
                              rule_start, rule_index, c_lo, c_hi, perm, items, y_l, y_r, fired)
            for o in range(n_out):
                if fired[o, 0]:
                    y[o] = 0.5 * (y_l[o, 0] + y_r[o, 0])
                elif has_default[o]:
                    y[o] = 0.5 * (defaults[o] + defaults[o])
                else:
                    raise PointFallback()
            return to_fixed_tuple(y, n_out)
        # T1: kernel._fire_all_small, then the weighted average of kernel._reduce_output
        f = np.zeros(max(1, item_start[n_out]))
        for r in range(conj_lo.shape[0]):
            t = rows[conj_lo[r, 0], 0]
            for k in range(1, width):
                u = rows[conj_lo[r, k], 0]
                t = t * u if t_norm == 1 else min(t, u)
            if weighted:
                t = t * weights[r]
            for o in range(n_out):
                i = items[r, o]
                if i >= 0:
                    f[i] += t
        for o in range(n_out):
            first, end = item_start[o], item_start[o + 1]
            total, num = -1.0, 0.0
            if end > first:
                total = f[first]
                num = f[first] * c_lo[first]
                for i in range(first + 1, end):
                    total += f[i]
                    num += f[i] * c_lo[i]
            if total > 0:
                y[o] = num / total
            elif has_default[o]:
                y[o] = defaults[o]
            else:
                raise PointFallback()
        return to_fixed_tuple(y, n_out)

    return point


def evaluate_point(entry, inputs, names: tuple[str, ...], outputs: tuple[str, ...]) -> dict | None:
    """`evaluate` of one point given as plain numbers through the compiled entry point, or None (the batch
    path then takes it: arrays, missing or unknown names, a point the compiled path hands back)."""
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
    """(point, entry, why): `evaluator.point`, the compiled entry point (None without one) and why not."""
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
    entry = build(evaluator)

    def point(*values):
        try:
            return entry(values)
        except (PointFallback, TypeError, ValueError):  # a point to explain, or not a tuple of numbers
            return slow(values)

    return point, entry, None
