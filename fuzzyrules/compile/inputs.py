"""Input dicts -> flat float arrays of one batch, with the universe policy applied."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from fuzzyrules.errors import EvaluationError, error
from fuzzyrules.suggest import did_you_mean

_SCALARS = (float, int, np.floating, np.integer)


def _point(inputs: Mapping[str, object], names: tuple[str, ...], universes, clamp: bool):
    """The fast path for one point given as plain numbers, or None (anything unusual takes the full path)."""
    if len(inputs) != len(names):
        return None
    values = {}
    for k in names:
        v = inputs.get(k)
        if not isinstance(v, _SCALARS) or isinstance(v, bool):
            return None
        v = float(v)
        lo, hi = universes[k]
        if not lo <= v <= hi:  # NaN and values outside the universe: the full path clamps or explains
            if v != v or not clamp:
                return None
            v = min(max(v, lo), hi)
        values[k] = np.array([v])
    return values


def prepare_inputs(inputs: Mapping[str, object], names: tuple[str, ...], universes: dict[str, tuple[float, float]],
                   clamp: bool, owner: str) -> tuple[dict[str, np.ndarray], tuple[int, ...], int]:
    """Broadcast the named inputs to one shape and flatten them to (N,) float arrays.

    Values outside a universe are clamped to it when `clamp` (the paper clips d and phi), otherwise they
    are an error; NaN is always an error (a silent NaN output is worse than a crash).

    Returns:
        (values by name, the common shape, N).
    """
    point = _point(inputs, names, universes, clamp)
    if point is not None:
        return point, (), 1
    unknown = [k for k in inputs if k not in names]
    missing = [k for k in names if k not in inputs]
    problems = [error(f"'{owner}' has no input '{k}' (inputs: {', '.join(names)})", None, did_you_mean(k, names))
                for k in unknown]
    problems += [error(f"input '{k}' of '{owner}' is missing (inputs: {', '.join(names)})") for k in missing]
    if problems:
        raise EvaluationError(problems)
    try:
        arrays = np.broadcast_arrays(*(np.asarray(inputs[k], dtype=float) for k in names))
    except (TypeError, ValueError) as e:
        raise EvaluationError([error(f"inputs of '{owner}' are not numeric arrays of one shape: {e}")]) from None
    shape = arrays[0].shape if arrays else ()
    values = {}
    for k, a in zip(names, arrays):
        flat = a.reshape(-1)
        bad = np.isnan(flat)
        if bad.any():
            raise EvaluationError([error(f"input '{k}' of '{owner}' is NaN (first at row {int(np.argmax(bad))})")])
        lo, hi = universes[k]
        if clamp:
            flat = np.clip(flat, lo, hi)
        elif ((flat < lo) | (flat > hi)).any():
            row = int(np.argmax((flat < lo) | (flat > hi)))
            raise EvaluationError([error(
                f"input '{k}' of '{owner}' is {flat[row]:g} at row {row}, outside its universe [{lo:g}, {hi:g}]",
                None, "clamp inputs to the universe (the default), or widen the universe")])
        values[k] = flat
    n = int(np.prod(shape)) if shape else 1
    return values, shape, n
