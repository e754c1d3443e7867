"""The table of shapes: every kind's kernel, parameters, exact peak and support and the checks of a user's
parameters, by the model's `kind` names.

A new shape is one `Shape(kernel, peak, support[, problem, order, parameter])` entry in the `SHAPES` table of
the module of its family (or of a new module listed here); everything below derives from the table.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable, Mapping

import numpy as np

from fuzzyrules.shapes import basic, curves, fuzzylite, gaussians, pyit2fls
from fuzzyrules.shapes.base import EMPTY_SUPPORT, Shape

SHAPES: dict[str, Shape] = {**basic.SHAPES, **gaussians.SHAPES, **curves.SHAPES, **fuzzylite.SHAPES,
                            **pyit2fls.SHAPES}

#: Kernels by the model's ``kind`` names.
KERNELS: dict[str, Callable[..., np.ndarray]] = {kind: s.kernel for kind, s in SHAPES.items()}

#: Each kind's parameter names, in signature order (after ``x``); ``height`` is optional (default 1).
PARAMETERS: dict[str, tuple[str, ...]] = {
    kind: tuple(inspect.signature(fn).parameters)[1:] for kind, fn in KERNELS.items()
}

_TUPLES = ("xs", "ys")  # discrete's parameters are point columns, every other one a float


def bind(kind: str, params: Mapping[str, float]) -> dict[str, float]:
    """Check `params` against `kind`'s signature and validate them like the kernel does (ValueError)."""
    if kind not in KERNELS:
        raise ValueError(f"unknown membership kind {kind!r}; known: {', '.join(KERNELS)}")
    names = PARAMETERS[kind]
    unknown = set(params) - set(names)
    if unknown:
        raise ValueError(f"{kind}: unknown parameter(s) {', '.join(sorted(unknown))}")
    missing = [n for n in names if n != "height" and n not in params]
    if missing:
        raise ValueError(f"{kind}: missing parameter(s) {', '.join(missing)}")
    p = {n: (tuple(map(float, params[n])) if n in _TUPLES else float(params[n])) for n in names if n in params}
    if "height" in names:
        p.setdefault("height", 1.0)
    KERNELS[kind](np.zeros(0), **p)  # the kernel's own validation, on an empty array
    return p


def peak(kind: str, params: Mapping[str, float]) -> float:
    """The x where the shape reaches its maximum (exact, no sampling); each family's module states its rule.

    ``+inf`` / ``-inf`` for a shape that keeps rising / falling (sigmoid, sshape, zshape, the edges), nan
    where there is no distinguished point (flat, or 0 everywhere). The kernel evaluated at a finite peak
    (or at an infinite one) gives its maximum; that is `height` except for gaussian2 with
    ``mean1 > mean2``, sigmoid_difference, sigmoid_product and discrete (``height * max(ys)``).

    Args:
        kind: A key of `KERNELS`.
        params: The kernel's parameters by name (``height`` optional).

    Raises:
        ValueError: Unknown kind, unknown/missing parameters, or parameters the kernel rejects.
    """
    p = bind(kind, params)  # first: an unknown kind is a ValueError
    return SHAPES[kind].peak(p)


def support(kind: str, params: Mapping[str, float]) -> tuple[float, float]:
    """The closed hull ``(lo, hi)`` of ``{x : mu(x) > 0}`` (exact, no sampling).

    ``-inf`` / ``inf`` for a side that never reaches 0. A shape that is 0 everywhere (``height == 0``,
    constant with ``value <= 0``, ramp / arc / binary without direction, sigmoid_difference of identical
    sigmoids, discrete with every y 0) gives `EMPTY_SUPPORT` ``(inf, -inf)``.

    Raises:
        ValueError: Unknown kind, unknown/missing parameters, or parameters the kernel rejects.
    """
    p = bind(kind, params)
    if p.get("height", 1.0) == 0.0:
        return EMPTY_SUPPORT
    return SHAPES[kind].support(p)


def problem(kind: str, params: Mapping[str, object]) -> str | None:
    """The model's message for a user's invalid parameters of `kind` (a message, or None).

    In this order, the first that fails: the shape's `order` (``triangle parameters must satisfy a <= b
    <= c, got ...``), finiteness of every number (point columns are the shape's own `problem`'s), then the
    shape's own `problem`. An unknown kind has no problem here (the model refuses it by name).
    """
    shape = SHAPES.get(kind)
    if shape is None:
        return None
    chain = [params[n] for n in shape.order]
    if any(b < a for a, b in zip(chain, chain[1:])):
        got = " ".join(f"{n}={v:g}" for n, v in zip(shape.order, chain))
        return f"{kind} parameters must satisfy {' <= '.join(shape.order)}, got {got}"
    bad = [f"{k}={v}" for k, v in params.items() if k not in _TUPLES and not math.isfinite(v)]
    if bad:
        return f"{kind} parameters must be finite numbers, got {', '.join(bad)}"
    return shape.problem(params) if shape.problem is not None else None


def parameter_problem(kind: str, name: str, value: object) -> str | None:
    """The model's message for one parameter of `kind` that is wrong on its own (`Shape.parameter`), or None.

    Such a mistake is reported beside the other parameters' (a bad height, say), before `problem` runs.
    """
    shape = SHAPES.get(kind)
    return shape.parameter(name, value) if shape is not None and shape.parameter is not None else None
