"""Interval type-2 centre-of-sets type reduction (paper eqs. 4-15): dispatcher and convenience wrappers.

For M items with consequent centres ``c_i`` and firing intervals ``[w_lo_i, w_hi_i]``:

    y_l = min_{w_i in [w_lo_i, w_hi_i]} sum(c_lo_i w_i) / sum(w_i),
    y_r = max_{w_i in [w_lo_i, w_hi_i]} sum(c_hi_i w_i) / sum(w_i),   Y = (y_l + y_r) / 2   (eq. 15).

Switch convention (all methods), with ``c`` sorted ascending and ``k = Endpoint.switch`` in ``0..M``:

* y_l: items ``0..k-1`` take ``w_hi`` and items ``k..M-1`` take ``w_lo`` (``k`` is the paper's L, 1-based);
* y_r: items ``0..k-1`` take ``w_lo`` and items ``k..M-1`` take ``w_hi`` (``k`` is the paper's R, 1-based).

``y`` is always evaluated from ``switch`` by the same weighted mean, so recomputing it from the convention
gives ``y`` back. Where several ``k`` reach the optimum (ties in ``c``, zero-width intervals, items that never
fire) any of them may be returned. For M >= 2, KM, EKM and EIASC keep ``k`` in the paper's ``1..M-1`` unless
only the last (for y_l) or first (for y_r) item fires, which forces ``k = M`` (``k = 0``); for M = 1 they give
``k = 1`` (y_l) and ``k = 0`` (y_r), the item at ``w_hi`` in both. The exhaustive oracle searches ``0..M`` and
returns the smallest y_l switch among exactly tied floating-point values (the largest for y_r). Rows where
nothing fires (``sum(w_hi) == 0``) give ``y = nan``, ``switch = -1``, ``iterations = 0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .eiasc import eiasc_switch
from .exhaustive import exhaustive_switch
from .karnik_mendel import ekm_switch, km_switch, switched_mean

__all__ = [
    "METHODS",
    "Endpoint",
    "Interval",
    "centroid_interval",
    "endpoint_items",
    "left_endpoint",
    "reduce_interval",
    "right_endpoint",
]

_SEARCH = {"km": km_switch, "ekm": ekm_switch, "eiasc": eiasc_switch, "exhaustive": exhaustive_switch}
METHODS: tuple[str, ...] = tuple(_SEARCH)


@dataclass(frozen=True, slots=True, eq=False)
class Endpoint:
    """One type-reduced endpoint of a batch.

    Attributes:
        y: (N,) endpoint value, nan where nothing fires.
        switch: (N,) int switch count ``k`` in sorted order (module docstring), -1 where nothing fires.
        iterations: (N,) int switch-point searches (KM/EKM) or items switched (EIASC); 0 for exhaustive.
    """

    y: np.ndarray
    switch: np.ndarray
    iterations: np.ndarray


@dataclass(frozen=True, slots=True, eq=False)
class Interval:
    """Type-reduced interval ``[y_l, y_r]`` of a batch, from consequents in arbitrary order.

    ``left.switch`` counts positions in ``left_order`` (the stable argsort of ``c_lo``): for y_l the original
    items ``left_order[:k]`` take ``w_hi``. Likewise for y_r the items ``right_order[:k]`` (stable argsort of
    ``c_hi``) take ``w_lo``. :meth:`upper_masks` gives both as boolean masks over the original items.
    """

    y_l: np.ndarray
    y_r: np.ndarray
    left: Endpoint
    right: Endpoint
    left_order: np.ndarray
    right_order: np.ndarray

    @property
    def y(self) -> np.ndarray:
        """(N,) defuzzified output ``(y_l + y_r) / 2`` (eq. 15)."""
        return 0.5 * (self.y_l + self.y_r)

    def upper_masks(self) -> tuple[np.ndarray, np.ndarray]:
        """(N, M) boolean masks, in original item order, of the items that take ``w_hi`` for y_l and for y_r.

        Rows where nothing fires are all False.
        """
        m = self.left_order.shape[0]
        pos = np.arange(m)
        alive = (self.left.switch >= 0)[:, None]
        left = np.empty((alive.shape[0], m), dtype=bool)
        right = np.empty_like(left)
        left[:, self.left_order] = (pos < self.left.switch[:, None]) & alive
        right[:, self.right_order] = (pos >= self.right.switch[:, None]) & alive
        return left, right


def _check(c, w_lo, w_hi, method: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    if method not in _SEARCH:
        raise ValueError(f"unknown type-reduction method {method!r}, expected one of: {', '.join(METHODS)}")
    c = np.asarray(c, dtype=float)
    w_lo = np.asarray(w_lo, dtype=float)
    w_hi = np.asarray(w_hi, dtype=float)
    if c.ndim != 1 or c.shape[0] < 1:
        raise ValueError(f"expected c of shape (M,) with M >= 1, but got shape {c.shape}")
    if w_lo.ndim != 2 or w_lo.shape != w_hi.shape or w_lo.shape[1] != c.shape[0]:
        raise ValueError(
            f"expected w_lo and w_hi of shape (N, {c.shape[0]}), but got {w_lo.shape} and {w_hi.shape}"
        )
    if not (np.all(np.isfinite(c)) and np.all(np.diff(c) >= 0)):
        raise ValueError("expected a finite c sorted ascending, but got an unsorted or non-finite c")
    if not (np.all(w_lo >= 0) and np.all(w_lo <= w_hi) and np.all(np.isfinite(w_hi))):
        raise ValueError("expected finite firing intervals with 0 <= w_lo <= w_hi, but got a violation")
    return c, w_lo, w_hi


def endpoint_items(c: np.ndarray, w_lo: np.ndarray, w_hi: np.ndarray, method: str, right: bool) -> Endpoint:
    """One endpoint from items-first (M, N) firing, unchecked: the compiled evaluators' entry point."""
    m, n = w_hi.shape
    y = np.full(n, np.nan)
    switch = np.full(n, -1, dtype=np.int64)
    iterations = np.zeros(n, dtype=np.int64)
    alive = np.flatnonzero((w_hi > 0).any(axis=0))
    if alive.size:
        all_alive = alive.size == n
        lo = w_lo if all_alive else w_lo[:, alive]
        hi = w_hi if all_alive else w_hi[:, alive]
        if right:
            # max of c is -(min of -c): the mirrored left problem, its leading items are our trailing ones.
            k, its = _SEARCH[method](-c[::-1], lo[::-1], hi[::-1], right=True)
            k = m - k
            y[alive] = switched_mean(c, lo, hi, k)
        else:
            k, its = _SEARCH[method](c, lo, hi, right=False)
            y[alive] = switched_mean(c, hi, lo, k)
        switch[alive] = k
        iterations[alive] = its
    return Endpoint(y, switch, iterations)


def _endpoint(c: np.ndarray, w_lo: np.ndarray, w_hi: np.ndarray, method: str, right: bool) -> Endpoint:
    """(N, M) public layout -> the items-first search."""
    return endpoint_items(c, np.ascontiguousarray(w_lo.T), np.ascontiguousarray(w_hi.T), method, right)


def left_endpoint(c, w_lo, w_hi, method: str = "km") -> Endpoint:
    """Left endpoint ``y_l = min sum(c_i w_i) / sum(w_i)`` over ``w_i in [w_lo_i, w_hi_i]`` (eqs. 5-9).

    Args:
        c: (M,) lower consequent endpoints, sorted ascending (ties allowed).
        w_lo: (N, M) lower firing, ``0 <= w_lo <= w_hi``.
        w_hi: (N, M) upper firing.
        method: one of ``"km"``, ``"ekm"``, ``"eiasc"``, ``"exhaustive"``.

    Returns:
        :class:`Endpoint`; items ``0..switch-1`` take ``w_hi``, the others ``w_lo``.

    Raises:
        ValueError: unknown method, bad shapes, unsorted ``c`` or invalid firing intervals.
    """
    return _endpoint(*_check(c, w_lo, w_hi, method), method, right=False)


def right_endpoint(c, w_lo, w_hi, method: str = "km") -> Endpoint:
    """Right endpoint ``y_r = max sum(c_i w_i) / sum(w_i)`` over ``w_i in [w_lo_i, w_hi_i]`` (eqs. 10-14).

    Solved as the mirrored left problem ``-y_l(-c[::-1], w[:, ::-1])``, which follows the paper's y_r steps.

    Args:
        c: (M,) upper consequent endpoints, sorted ascending (ties allowed).
        w_lo: (N, M) lower firing, ``0 <= w_lo <= w_hi``.
        w_hi: (N, M) upper firing.
        method: one of ``"km"``, ``"ekm"``, ``"eiasc"``, ``"exhaustive"``.

    Returns:
        :class:`Endpoint`; items ``0..switch-1`` take ``w_lo``, the others ``w_hi``.

    Raises:
        ValueError: unknown method, bad shapes, unsorted ``c`` or invalid firing intervals.
    """
    return _endpoint(*_check(c, w_lo, w_hi, method), method, right=True)


def reduce_interval(c_lo, c_hi, w_lo, w_hi, method: str = "km") -> Interval:
    """Centre-of-sets type reduction ``[y_l, y_r]`` (eq. 4) for consequents in any order.

    Args:
        c_lo: (M,) lower consequent endpoints, any order.
        c_hi: (M,) upper consequent endpoints, ``c_lo <= c_hi`` item by item.
        w_lo: (N, M) or (M,) lower firing; a 1-D firing is one row (N = 1, results still (1,) arrays).
        w_hi: same shape as ``w_lo``, upper firing.
        method: one of ``"km"``, ``"ekm"``, ``"eiasc"``, ``"exhaustive"``.

    Returns:
        :class:`Interval`; y_l uses ``c_lo`` sorted by the stable argsort ``left_order``, y_r uses ``c_hi``
        sorted by ``right_order``.

    Raises:
        ValueError: as :func:`left_endpoint`, ``c_lo``/``c_hi`` of different shapes, or ``c_lo > c_hi``.
    """
    c_lo = np.asarray(c_lo, dtype=float)
    c_hi = np.asarray(c_hi, dtype=float)
    if c_lo.shape != c_hi.shape:
        raise ValueError(f"expected c_lo and c_hi of the same shape, but got {c_lo.shape} and {c_hi.shape}")
    if not np.all(c_lo <= c_hi):
        raise ValueError("expected c_lo <= c_hi for every item, but got c_lo > c_hi (or nan)")
    w_lo = np.atleast_2d(np.asarray(w_lo, dtype=float))
    w_hi = np.atleast_2d(np.asarray(w_hi, dtype=float))
    left_order = np.argsort(c_lo, kind="stable")
    right_order = np.argsort(c_hi, kind="stable")
    left = left_endpoint(c_lo[left_order], w_lo[:, left_order], w_hi[:, left_order], method)
    right = right_endpoint(c_hi[right_order], w_lo[:, right_order], w_hi[:, right_order], method)
    return Interval(left.y, right.y, left, right, left_order, right_order)


def centroid_interval(x, mu_lo, mu_hi, method: str = "km") -> Interval:
    """Centroid ``[c_l, c_r]`` of an IT2 fuzzy set sampled at points ``x``.

    It is :func:`reduce_interval` with ``c_lo = c_hi = x`` and the membership bounds as firing:
    ``c_l = min sum(x_j theta_j) / sum(theta_j)``, ``theta_j in [mu_lo_j, mu_hi_j]``, ``c_r`` the max.

    Args:
        x: (P,) sample points, sorted ascending.
        mu_lo: (N, P) or (P,) lower membership grades.
        mu_hi: same shape, upper membership grades.
        method: one of ``"km"``, ``"ekm"``, ``"eiasc"``, ``"exhaustive"``.

    Returns:
        :class:`Interval` with ``y_l = c_l`` and ``y_r = c_r``.
    """
    return reduce_interval(x, x, mu_lo, mu_hi, method)
