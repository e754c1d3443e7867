"""All the membership curves a controller's literals need, evaluated for a batch at once.

A controller with T terms would cost T kernel calls per evaluation, each with numpy's fixed overhead. The
bank stacks the curves of one kind into parameter columns and evaluates them together, as a (curves, N)
array: triangles and trapezoids (shoulders included) and gaussians with sigma > 0, the shapes of almost
every controller. Any other curve (spikes, bells, sigmoids, footprints that are not a plain shape) is
evaluated by its own kernel. Each row is computed with the kernel's own formula, so the values are the
kernel's:

    triangle:  min(clip((x - a) / (b - a), 0, 1), clip((c - x) / (c - b), 0, 1)) * height
    trapezoid: min(clip((x - a) / (b - a), 0, 1), clip((d - x) / (d - c), 0, 1)) * height
    gaussian:  exp(-(x - mean)^2 / (2 sigma^2)) * height   (fuzzylite's operations, see `_gauss`)

with a vertical side (a shoulder: ``a == b``, ``c == d``) read as the closed step ``x >= a`` (``x <= d``).
With the JIT, one compiled pass (`_fill`) computes everything but the exponentials, which stay numpy's
(libm's differ in the last bit), so both paths give the same bits.

Inputs are finite here (the evaluator refuses NaN and clamps or refuses values outside the universe).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fuzzyrules import _jit
from fuzzyrules._jit import jit


@jit
def _fill(xs, out, rows, inputs, a, ab, d, dc, left_step, right_step, height, scaled, g_rows, g_inputs, g_mean,
          g_sigma):
    """The compiled part of `MembershipBank.evaluate`, with the numpy formulas.

    Linear curves (triangles, trapezoids) are finished in ``out[rows[g]]``; gaussian rows receive their
    exponent ``-(x - mean)^2 / q``, q = 2 sigma^2, which the caller exponentiates with numpy (libm's exp
    differs in the last bit).
    """
    n = xs.shape[1]
    for g in range(rows.shape[0]):
        x = xs[inputs[g]]
        row = out[rows[g]]
        ag, abg, dg, dcg, hg = a[g], ab[g], d[g], dc[g], height[g]
        if not left_step[g] and not right_step[g] and not scaled:  # the common case, branch free
            for j in range(n):
                v = x[j]
                row[j] = min(min(max((v - ag) / abg, 0.0), 1.0), min(max((dg - v) / dcg, 0.0), 1.0))
            continue
        for j in range(n):
            v = x[j]
            rise = (v >= ag) * 1.0 if left_step[g] else min(max((v - ag) / abg, 0.0), 1.0)
            fall = (v <= dg) * 1.0 if right_step[g] else min(max((dg - v) / dcg, 0.0), 1.0)
            mu = min(rise, fall)
            row[j] = mu * hg + 0.0 if scaled else mu
    for g in range(g_rows.shape[0]):  # indexed, not through row views: a view a row cost more than a small block
        v_in, v_out = np.uint64(g_inputs[g]), np.uint64(g_rows[g])
        mean, q = g_mean[g], g_sigma[g]  # q = 2 sigma^2
        for j in range(n):
            dx = xs[v_in, np.uint64(j)] - mean
            out[v_out, np.uint64(j)] = -(dx * dx) / q


def _vector_kind(shape) -> str | None:
    """The stacked formula that evaluates `shape` exactly, or None."""
    if shape is None:
        return None
    if shape.kind == "triangle" and shape.a < shape.c:  # shoulders too (a == b or b == c), not spikes
        return "triangle"
    if shape.kind == "trapezoid" and shape.a < shape.d:
        return "trapezoid"
    if shape.kind == "gaussian" and 0.0 < 2.0 * shape.sigma * shape.sigma < np.inf:  # else the kernel's cases
        return "gaussian"
    return None


@dataclass(frozen=True)
class _Stack:
    """Curves of one kind: the input row of each, and its parameters as (G, 1) columns."""

    kind: str
    rows: slice  # where the curves go in the bank's output
    inputs: np.ndarray | slice  # (G,) input index of each curve, or one input's row as a slice
    params: tuple[np.ndarray, ...]
    height: np.ndarray | None  # None when every height is 1
    steps: tuple[np.ndarray, np.ndarray] | None  # (G, 1) masks of vertical left / right sides, None if none
    per_curve: np.ndarray  # (G,) input index of each curve


class MembershipBank:
    """Evaluates curves ``(input index, shape or callable)`` at inputs stacked as (V, N).

    `evaluate` returns (curves + 1, N): row j is curve j, the last row is all ones (the padding literal).
    """

    def __init__(self, curves: list[tuple[int, object, Callable]]) -> None:
        """`curves`: (input index, shape or None, membership callable); `position[j]` is curve j's output row."""
        by_kind: dict[str, list[int]] = {}
        for j, (_, shape, _) in enumerate(curves):
            kind = _vector_kind(shape)
            if kind is not None:
                by_kind.setdefault(kind, []).append(j)
        order: list[int] = []
        stacks = []
        for kind, members in by_kind.items():
            start = len(order)
            order += members
            stacks.append(self._stack(kind, slice(start, len(order)), [curves[j][0] for j in members],
                                      [curves[j][1] for j in members]))
        stacked = set(order)
        rest = [j for j in range(len(curves)) if j not in stacked]
        self._generic = tuple((len(order) + i, curves[j][0], curves[j][2]) for i, j in enumerate(rest))
        order += rest
        self._stacks = tuple(stacks)
        self.size = len(curves)
        self.ones = len(curves)
        """The row of all ones (the padding literal of short conjunctions)."""
        self.position = np.empty(len(curves), dtype=np.intp)
        self.position[np.array(order, dtype=np.intp)] = np.arange(len(order))
        self._tables, self._gauss = self._compiled_tables()

    @staticmethod
    def _stack(kind: str, rows: slice, inputs: list[int], shapes: list) -> _Stack:
        col = lambda values: np.array(values, dtype=float)[:, None]  # noqa: E731
        heights = [s.height for s in shapes]
        height = None if all(h == 1.0 for h in heights) else col(heights)
        if kind == "gaussian":
            params = (col([s.mean for s in shapes]), col([2.0 * s.sigma * s.sigma for s in shapes]))  # q
        elif kind == "triangle":
            params = (col([s.a for s in shapes]), col([s.b - s.a for s in shapes]),
                      col([s.c for s in shapes]), col([s.c - s.b for s in shapes]))
        else:
            params = (col([s.a for s in shapes]), col([s.b - s.a for s in shapes]),
                      col([s.d for s in shapes]), col([s.d - s.c for s in shapes]))
        steps = None
        if kind != "gaussian":
            left, right = params[1] == 0, params[3] == 0
            if left.any() or right.any():
                steps = (left, right)
                params = (params[0], np.where(left, 1.0, params[1]), params[2], np.where(right, 1.0, params[3]))
        same = all(v == inputs[0] for v in inputs)
        index = slice(inputs[0], inputs[0] + 1) if same else np.array(inputs, dtype=np.intp)
        return _Stack(kind, rows, index, params, height, steps, np.array(inputs, dtype=np.intp))

    def _compiled_tables(self) -> tuple:
        """The stacks as flat arrays for `_fill`: linear curves, then gaussian ones (one row slice)."""
        lin = [st for st in self._stacks if st.kind != "gaussian"]
        gauss = [st for st in self._stacks if st.kind == "gaussian"]
        cat = lambda parts, dtype=float: np.concatenate(parts + [np.zeros(0, dtype)]).astype(dtype)  # noqa: E731
        no = [np.zeros(st.per_curve.size, dtype=bool) for st in lin]
        lin_tables = (
            cat([np.arange(st.rows.start, st.rows.stop) for st in lin], np.intp),
            cat([st.per_curve for st in lin], np.intp),
            *(cat([st.params[i].ravel() for st in lin]) for i in range(4)),
            cat([st.steps[0].ravel() if st.steps else z for st, z in zip(lin, no)], bool),
            cat([st.steps[1].ravel() if st.steps else z for st, z in zip(lin, no)], bool),
            cat([np.ones(st.per_curve.size) if st.height is None else st.height.ravel() for st in lin]),
            any(st.height is not None for st in lin),
        )
        g = gauss[0] if gauss else None  # all gaussians form one stack
        gauss_tables = (
            np.arange(g.rows.start, g.rows.stop) if g else np.zeros(0, np.intp),
            g.per_curve if g else np.zeros(0, np.intp),
            g.params[0].ravel() if g else np.zeros(0), g.params[1].ravel() if g else np.zeros(0),
        )
        return (*lin_tables, *gauss_tables), g

    def evaluate(self, xs: np.ndarray, extra: int = 0) -> np.ndarray:
        """(curves + 1 + extra, N) memberships of inputs `xs` (V, N): curve j in row `position[j]`, then the
        ones row, then `extra` rows left for the caller (hedged literals)."""
        n = xs.shape[1]
        out = np.empty((self.size + 1 + extra, n))
        if _jit.ENABLED and self._stacks:
            _fill(xs, out, *self._tables)
            if self._gauss is not None:
                g = self._gauss
                np.exp(out[g.rows], out=out[g.rows])
                if g.height is not None:
                    out[g.rows] = out[g.rows] * g.height + 0.0
        for st in self._stacks if not _jit.ENABLED else ():
            x = xs[st.inputs]
            if st.kind == "gaussian":
                mean, q = st.params
                mu = np.exp(-np.square(x - mean) / q)
            else:
                a, ab, d, dc = st.params
                # np.minimum/np.maximum: the same values as np.clip, with less overhead per call
                rise = np.minimum(np.maximum((x - a) / ab, 0.0), 1.0)
                fall = np.minimum(np.maximum((d - x) / dc, 0.0), 1.0)
                if st.steps is not None:
                    rise = np.where(st.steps[0], x >= a, rise)
                    fall = np.where(st.steps[1], x <= d, fall)
                mu = np.minimum(rise, fall)
            out[st.rows] = mu if st.height is None else mu * st.height + 0.0
        for row, v, f in self._generic:
            out[row] = f(xs[v])
        out[self.ones] = 1.0
        return out
