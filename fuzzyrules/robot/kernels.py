"""Ray casting and signed clearance compiled by the JIT, robot by robot and obstacle by obstacle.

The twins of ``world._cast`` and ``world._signed_distance``: the same IEEE operations in the same order on
each (ray or point, obstacle) pair, so the results are the same bits (tests check it); masked (padding)
obstacles are skipped instead of masked out. Worlds are the padded arrays of ``world.Worlds``.
"""

from __future__ import annotations

import math

import numpy as np

from fuzzyrules._jit import jit


@jit
def _inside_solid(segments, segment_mask, solid, arena, w, x, y, left_of):
    """Nonzero winding number of the solid edges around (x, y), or outside the arena."""
    up = 0
    down = 0
    for k in range(segments.shape[1]):
        if not (segment_mask[w, k] and solid[w, k]):
            continue
        ay, by = segments[w, k, 1], segments[w, k, 3]
        left = left_of[k]
        if ay <= y and by > y and left > 0:
            up += 1
        if by <= y and ay > y and left < 0:
            down += 1
    box = arena[w]
    return up != down or x <= box[0] or y <= box[1] or x >= box[2] or y >= box[3]


@jit
def _edge(segments, w, k):
    """Start point a and direction e = b - a of segment k of world w."""
    ax, ay = segments[w, k, 0], segments[w, k, 1]
    return ax, ay, segments[w, k, 2] - ax, segments[w, k, 3] - ay


@jit
def cast(circles, circle_mask, segments, segment_mask, solid, arena, index, origins, directions, max_range, out):
    """out[i, j] = first-hit distance of ray j of robot i (origins, directions (N, R, 2)), as ``world._cast``."""
    left_of = np.empty(segments.shape[1])
    for i in range(origins.shape[0]):
        w = index[i]
        for j in range(origins.shape[1]):
            ox, oy = origins[i, j, 0], origins[i, j, 1]
            dx, dy = directions[i, j, 0], directions[i, j, 1]
            t_circle = np.inf
            in_circle = False
            for k in range(circles.shape[1]):
                if not circle_mask[w, k]:
                    continue
                ocx, ocy = ox - circles[w, k, 0], oy - circles[w, k, 1]
                b = ocx * dx + ocy * dy
                r = circles[w, k, 2]
                cc = ocx * ocx + ocy * ocy - r * r
                disc = b * b - cc
                if cc <= 0:
                    in_circle = True
                if b < 0 and disc >= 0 and cc > 0:
                    t_circle = min(t_circle, cc / (math.sqrt(max(disc, 0.0)) - b))
            t_seg = np.inf
            for k in range(segments.shape[1]):
                if not segment_mask[w, k]:
                    left_of[k] = 0.0
                    continue
                ax, ay, ex, ey = _edge(segments, w, k)
                aox, aoy = ax - ox, ay - oy
                den = dx * ey - dy * ex
                tn = aox * ey - aoy * ex
                left_of[k] = tn
                if den != 0:
                    t = tn / den
                    s = (aox * dy - aoy * dx) / den
                    if t >= 0 and s >= 0 and s <= 1:
                        t_seg = min(t_seg, t)
            t = min(min(t_circle, t_seg), max_range)
            if in_circle or _inside_solid(segments, segment_mask, solid, arena, w, ox, oy, left_of):
                t = 0.0
            out[i, j] = t


@jit
def signed_distance(circles, circle_mask, segments, segment_mask, solid, arena, index, points, out):
    """out[i, j] = signed distance of point j of robot i (points (N, P, 2)), as ``world._signed_distance``."""
    left_of = np.empty(segments.shape[1])
    for i in range(points.shape[0]):
        w = index[i]
        for j in range(points.shape[1]):
            px, py = points[i, j, 0], points[i, j, 1]
            d_circle = np.inf
            for k in range(circles.shape[1]):
                if circle_mask[w, k]:
                    d_circle = min(d_circle, math.hypot(px - circles[w, k, 0], py - circles[w, k, 1]) - circles[w, k, 2])
            d_seg = np.inf
            for k in range(segments.shape[1]):
                if not segment_mask[w, k]:
                    left_of[k] = 0.0
                    continue
                ax, ay, ex, ey = _edge(segments, w, k)
                apx, apy = px - ax, py - ay
                ee = ex * ex + ey * ey
                s = (apx * ex + apy * ey) / (ee if ee > 0 else 1.0)
                s = min(max(s, 0.0), 1.0)
                d_seg = min(d_seg, math.hypot(apx - s * ex, apy - s * ey))
                left_of[k] = ex * apy - ey * apx
            inside = _inside_solid(segments, segment_mask, solid, arena, w, px, py, left_of)
            out[i, j] = min(d_circle, -d_seg if inside else d_seg)
