"""Obstacles and arenas, and the two geometric queries on them: ray casting and signed clearance.

A ``World`` is one scenario: discs, and straight edges ("segments") taken from rotated rectangles,
polygons and the four walls of an optional axis-aligned arena (the robot lives inside it). Rectangles and
polygons are solid, and are stored counter-clockwise so that a winding number tells inside from outside.
``Worlds`` stacks several worlds, padded to common sizes with masked (never hit) entries, and maps robot
``i`` to world ``index[i]``; every query is then batch-first over robots with no loop over robots.

Cost: a query pairs each of the N x R rays (or points) with each of the K = Kc + Ks padded obstacles of
its world, about 30 elementwise float64 operations per pair (N = 1000 robots, R = 24 rays, K = 114: 2.7e6
pairs, about 0.1 s on one core). Robots are processed in chunks of at most ``max_elements`` pairs (2**17
by default: about 8 MB peak, and cache-friendlier than one big chunk), so memory stays bounded for any N.
A robot's result does not depend on the other robots in its chunk. With the JIT (``fuzzyrules._jit``) both
queries run compiled, pair by pair (``kernels.py``), with the same results.
"""

from __future__ import annotations

from collections import namedtuple
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from fuzzyrules import _jit
from fuzzyrules.robot import kernels

__all__ = ["MAX_ELEMENTS", "World", "Worlds", "clearance", "ray_cast"]

MAX_ELEMENTS = 2**17  # ray/point x obstacle pairs per chunk of robots


def _frozen(a: ArrayLike, dtype: type = float) -> np.ndarray:
    out = np.array(a, dtype=dtype)
    out.setflags(write=False)
    return out


def _rectangle(cx: float, cy: float, width: float, height: float, angle: float) -> np.ndarray:
    """Corners (4, 2) [mm] of a box of size width x height centred at (cx, cy), rotated by angle, CCW."""
    if not (width > 0 and height > 0):
        raise ValueError(f"expected a rectangle with width > 0 and height > 0, but got {width} x {height}")
    local = 0.5 * np.array([[-width, -height], [width, -height], [width, height], [-width, height]])
    c, s = np.cos(angle), np.sin(angle)
    return local @ np.array([[c, s], [-s, c]]) + np.array([cx, cy])


def _ccw(vertices: ArrayLike) -> np.ndarray:
    """Vertices (V, 2) of a simple polygon, reordered counter-clockwise (shoelace area > 0)."""
    v = np.array(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
        raise ValueError(f"expected a polygon of at least 3 (x, y) vertices, but got shape {v.shape}")
    area = 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
    if not area != 0:
        raise ValueError(f"expected a polygon with non-zero area, but got area {area}")
    return v if area > 0 else v[::-1].copy()


def _edges(v: np.ndarray) -> np.ndarray:
    """Closed polygon (V, 2) -> segments (V, 4) [x1, y1, x2, y2]."""
    return np.concatenate([v, np.roll(v, -1, axis=0)], axis=1)


@dataclass(frozen=True, eq=False)
class World:
    """One scenario's obstacles, as read-only arrays [mm].

    Attributes:
        circles: (Kc, 3) discs ``(cx, cy, r)``.
        segments: (Ks, 4) edges ``(x1, y1, x2, y2)``: rectangle and polygon edges (CCW), then arena walls.
        solid_edge: (Ks,) bool, True for rectangle/polygon edges (they count in the inside test).
        arena: (4,) ``(x0, y0, x1, y1)`` of the arena, ``(-inf, -inf, inf, inf)`` when there is none.
        polygons: CCW corner arrays (V, 2) of the rectangles then the polygons (for drawing).
    """

    circles: np.ndarray
    segments: np.ndarray
    solid_edge: np.ndarray
    arena: np.ndarray
    polygons: tuple[np.ndarray, ...]

    @classmethod
    def build(
        cls,
        circles: Sequence[Sequence[float]] = (),
        rectangles: Sequence[Sequence[float]] = (),
        polygons: Sequence[ArrayLike] = (),
        arena: Sequence[float] | None = None,
    ) -> World:
        """Build a world from shape lists.

        Args:
            circles: ``(cx, cy, r)`` each, r > 0 [mm].
            rectangles: ``(cx, cy, width, height, angle)`` each [mm, mm, mm, mm, rad] (rotated boxes).
            polygons: vertex lists ``[(x, y), ...]`` of simple polygons, either orientation [mm].
            arena: ``(x0, y0, width, height)`` of the walled axis-aligned arena [mm], or None.

        Returns:
            The world.
        """
        disc = np.array(circles, dtype=float).reshape(-1, 3)
        if not np.all(disc[:, 2] > 0):
            raise ValueError(f"expected circle radii > 0, but got {disc[:, 2].tolist()}")
        shapes = [_rectangle(*r) for r in rectangles] + [_ccw(p) for p in polygons]
        walls, box = np.zeros((0, 4)), np.array([-np.inf, -np.inf, np.inf, np.inf])  # no arena
        if arena is not None:
            x0, y0, w, h = (float(a) for a in arena)
            if not (w > 0 and h > 0):
                raise ValueError(f"expected an arena with width > 0 and height > 0, but got {w} x {h}")
            box = np.array([x0, y0, x0 + w, y0 + h])
            walls = _edges(np.array([[x0, y0], [x0 + w, y0], [x0 + w, y0 + h], [x0, y0 + h]]))
        edges = [_edges(v) for v in shapes]
        n_solid = sum(len(e) for e in edges)
        segments = np.concatenate([*edges, walls])
        return cls(
            circles=_frozen(disc),
            segments=_frozen(segments.reshape(-1, 4)),
            solid_edge=_frozen(np.arange(len(segments)) < n_solid, bool),
            arena=_frozen(box),
            polygons=tuple(_frozen(v) for v in shapes),
        )


@dataclass(frozen=True, eq=False)
class Worlds:
    """A batch of W worlds padded to common sizes, and the world of each of N robots.

    Attributes:
        circles: (W, Kc, 3) discs; padding rows are zeros with ``circle_mask`` False.
        circle_mask: (W, Kc) bool, True for real discs.
        segments: (W, Ks, 4) edges; padding rows are zeros with ``segment_mask`` False.
        segment_mask: (W, Ks) bool, True for real edges.
        solid_edge: (W, Ks) bool, True for rectangle/polygon edges (False for walls and padding).
        arena: (W, 4) ``(x0, y0, x1, y1)``, infinite when a world has no arena.
        index: (N,) int, robot ``i`` lives in world ``index[i]``.
    """

    circles: np.ndarray
    circle_mask: np.ndarray
    segments: np.ndarray
    segment_mask: np.ndarray
    solid_edge: np.ndarray
    arena: np.ndarray
    index: np.ndarray

    @classmethod
    def stack(cls, worlds: Sequence[World], index: ArrayLike) -> Worlds:
        """Pad and stack ``worlds``; robot i lives in ``worlds[index[i]]``.

        Args:
            worlds: W >= 1 worlds.
            index: (N,) ints in [0, W).

        Returns:
            The batch; Kc, Ks are the largest counts (at least 1, so reductions never see an empty axis).
        """
        index = np.asarray(index, dtype=np.intp).reshape(-1)
        if not worlds or np.any((index < 0) | (index >= len(worlds))):
            raise ValueError(f"expected world indices in [0, {len(worlds)}), but got {index.tolist()}")
        kc = max(1, *(len(w.circles) for w in worlds))
        ks = max(1, *(len(w.segments) for w in worlds))
        circles, circle_mask = np.zeros((len(worlds), kc, 3)), np.zeros((len(worlds), kc), bool)
        segments, segment_mask = np.zeros((len(worlds), ks, 4)), np.zeros((len(worlds), ks), bool)
        solid = np.zeros((len(worlds), ks), bool)
        for j, w in enumerate(worlds):  # loop over scenarios, done once per batch
            circles[j, : len(w.circles)], circle_mask[j, : len(w.circles)] = w.circles, True
            segments[j, : len(w.segments)], segment_mask[j, : len(w.segments)] = w.segments, True
            solid[j, : len(w.segments)] = w.solid_edge
        return cls(
            circles=_frozen(circles), circle_mask=_frozen(circle_mask, bool),
            segments=_frozen(segments), segment_mask=_frozen(segment_mask, bool),
            solid_edge=_frozen(solid, bool), arena=_frozen([w.arena for w in worlds]),
            index=_frozen(index, np.intp),
        )

    @classmethod
    def of(cls, world: World, n: int) -> Worlds:
        """N robots in the same world: ``Worlds.stack([world], zeros(n))``."""
        return cls.stack([world], np.zeros(n, dtype=np.intp))

    @property
    def n(self) -> int:
        """Number of robots N."""
        return len(self.index)


# Per-robot obstacle components, each (n, 1, K) to broadcast against (n, P, 1) points: discs (cx, cy, r) and
# their mask, segments a + s e (ax, ay, ex, ey; end y "by") with their mask and solid flags, the arena box.
_Obstacles = namedtuple("_Obstacles", "cx cy r circle ax ay by ex ey segment solid box")


def _obstacles(worlds: Worlds, idx: np.ndarray) -> _Obstacles:
    c, s = worlds.circles[idx][:, None], worlds.segments[idx][:, None]
    return _Obstacles(
        c[..., 0], c[..., 1], c[..., 2], worlds.circle_mask[idx][:, None], s[..., 0], s[..., 1], s[..., 3],
        s[..., 2] - s[..., 0], s[..., 3] - s[..., 1], worlds.segment_mask[idx][:, None],
        worlds.solid_edge[idx][:, None], worlds.arena[idx][:, None],
    )


def _chunked(fn: Callable[..., np.ndarray], worlds: Worlds, arrays: list[np.ndarray], max_elements: int):
    """Apply ``fn(obstacles, *arrays)`` to chunks of robots holding at most ``max_elements`` pairs."""
    n, width = len(worlds.index), arrays[0].shape[1] * (worlds.circles.shape[1] + worlds.segments.shape[1])
    step = max(1, max_elements // max(1, width))
    parts = [fn(_obstacles(worlds, worlds.index[s : s + step]), *(a[s : s + step] for a in arrays))
             for s in range(0, max(n, 1), step)]  # n = 0: one empty chunk
    return np.concatenate(parts)


def _inside_solid(ob: _Obstacles, px: np.ndarray, py: np.ndarray, left: np.ndarray) -> np.ndarray:
    """(n, P) True when p is inside a rectangle/polygon or outside the arena.

    Inside a solid means a nonzero winding number of its CCW edges: +1 per edge crossing p's horizontal
    upwards with p on its left (``left = e x (p - a) > 0``), -1 per edge crossing downwards with p on its
    right. ``px``, ``py``: (n, P, 1); ``left``: (n, P, Ks).
    """
    # compare with the stored end y, not ay + ey: neighbouring edges must agree on their shared vertex
    up = ob.solid & (ob.ay <= py) & (ob.by > py) & (left > 0)
    down = ob.solid & (ob.by <= py) & (ob.ay > py) & (left < 0)
    inside = np.count_nonzero(up, axis=-1) != np.count_nonzero(down, axis=-1)
    x, y, box = px[..., 0], py[..., 0], ob.box
    return inside | (x <= box[..., 0]) | (y <= box[..., 1]) | (x >= box[..., 2]) | (y >= box[..., 3])


def _signed_distance(ob: _Obstacles, p: np.ndarray) -> np.ndarray:
    """Signed distance (n, P) [mm] of points p (n, P, 2) to the obstacles ``ob``."""
    px, py = p[..., 0, None], p[..., 1, None]  # (n, P, 1)
    d_circle = np.where(ob.circle, np.hypot(px - ob.cx, py - ob.cy) - ob.r, np.inf).min(axis=-1)
    apx, apy = px - ob.ax, py - ob.ay  # p - a, (n, P, Ks)
    ee = ob.ex * ob.ex + ob.ey * ob.ey
    s = np.clip((apx * ob.ex + apy * ob.ey) / np.where(ee > 0, ee, 1.0), 0.0, 1.0)  # nearest point a + s e
    d_seg = np.where(ob.segment, np.hypot(apx - s * ob.ex, apy - s * ob.ey), np.inf).min(axis=-1)
    inside = _inside_solid(ob, px, py, ob.ex * apy - ob.ey * apx)
    return np.minimum(d_circle, np.where(inside, -d_seg, d_seg))


def clearance(worlds: Worlds, points: ArrayLike, *, max_elements: int = MAX_ELEMENTS) -> np.ndarray:
    """Signed distance from each robot's point to the nearest obstacle surface of its world.

    ``c = min(min_k (|p - c_k| - r_k), +/- min_j dist(p, segment_j))``, the segment term negative when p
    is inside a rectangle/polygon (nonzero winding number) or outside the arena. Exact outside
    obstacles; inside overlapping solids the depth is that of the nearest edge. A robot disc collides when
    ``clearance(centre) < radius``. +inf for a world without obstacles.

    Args:
        worlds: the batch of N robots' worlds.
        points: (N, 2) or (N, P, 2) [mm].
        max_elements: chunk size in point x obstacle pairs (memory bound).

    Returns:
        (N,) or (N, P) [mm].
    """
    p = np.asarray(points, dtype=float)
    q = p[:, None] if p.ndim == 2 else p
    if _jit.ENABLED:
        out = np.empty(q.shape[:2])
        kernels.signed_distance(*_arrays(worlds), np.ascontiguousarray(q), out)
    else:
        out = _chunked(_signed_distance, worlds, [q], max_elements)
    return out[:, 0] if p.ndim == 2 else out


def _cast(ob: _Obstacles, o: np.ndarray, d: np.ndarray, max_range: float) -> np.ndarray:
    """First-hit distances (n, R) of rays o + t d, (n, R, 2) each, against the obstacles ``ob``."""
    ox, oy, dx, dy = o[..., 0, None], o[..., 1, None], d[..., 0, None], d[..., 1, None]  # (n, R, 1)
    ocx, ocy = ox - ob.cx, oy - ob.cy  # |oc + t d|^2 = r^2  <=>  t^2 + 2 b t + cc = 0
    b = ocx * dx + ocy * dy
    cc = ocx * ocx + ocy * ocy - ob.r * ob.r
    disc = b * b - cc
    hit = ob.circle & (b < 0) & (disc >= 0) & (cc > 0)
    # near root as cc / (sqrt(disc) - b): no cancellation; masked entries may divide by ~0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t_circle = np.where(hit, cc / (np.sqrt(np.maximum(disc, 0.0)) - b), np.inf).min(axis=-1)
    in_circle = np.any(ob.circle & (cc <= 0), axis=-1)
    aox, aoy = ob.ax - ox, ob.ay - oy  # o + t d = a + s e:  t = (a - o) x e / den,  s = (a - o) x d / den
    den = dx * ob.ey - dy * ob.ex
    tn = aox * ob.ey - aoy * ob.ex  # also e x (o - a): > 0 when o is left of the edge
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # parallel (den = 0): masked below
        t, s = tn / den, (aox * dy - aoy * dx) / den  # divide, not multiply: tn * den can underflow to 0
    hit = ob.segment & (den != 0) & (t >= 0) & (s >= 0) & (s <= 1)
    t_seg = np.where(hit, t, np.inf).min(axis=-1)
    t = np.minimum(np.minimum(t_circle, t_seg), max_range)
    return np.where(in_circle | _inside_solid(ob, ox, oy, tn), 0.0, t)


def ray_cast(
    worlds: Worlds, origins: ArrayLike, directions: ArrayLike, max_range: float, *,
    max_elements: int = MAX_ELEMENTS,
) -> np.ndarray:
    """Distance along each ray to the first obstacle surface, ``min(t*, max_range)``.

    For a disc, t* is the near root of ``|o + t u - c|^2 = r^2``; for a segment ``a + s (b - a)``,
    ``t* = ((a - o) x e) / (u x e)`` with ``s in [0, 1]`` (parallel segments are skipped: their
    neighbours are hit). A ray starting inside a disc, rectangle or polygon, or outside the arena, gives 0.

    Args:
        worlds: the batch of N robots' worlds.
        origins: (N, R, 2) ray origins [mm].
        directions: (N, R, 2) unit vectors.
        max_range: value returned when nothing is hit [mm].
        max_elements: chunk size in ray x obstacle pairs (memory bound).

    Returns:
        (N, R) distances in [0, max_range] [mm].
    """
    o, d = np.asarray(origins, dtype=float), np.asarray(directions, dtype=float)
    if _jit.ENABLED:
        out = np.empty(o.shape[:2])
        kernels.cast(*_arrays(worlds), np.ascontiguousarray(o), np.ascontiguousarray(d), float(max_range), out)
        return out
    return _chunked(lambda ob, x, u: _cast(ob, x, u, max_range), worlds, [o, d], max_elements)


def _arrays(worlds: Worlds) -> tuple[np.ndarray, ...]:
    """The padded world arrays the compiled kernels take (``kernels.py``)."""
    return (worlds.circles, worlds.circle_mask, worlds.segments, worlds.segment_mask, worlds.solid_edge,
            worlds.arena, worlds.index)
