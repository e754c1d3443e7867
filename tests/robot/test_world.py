"""Worlds: analytic ray-cast distances and clearances, padding, batching, and a hit-on-boundary property."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from fuzzyrules.robot.world import World, Worlds, clearance, ray_cast

MAX = 1000.0


def unit(angle):
    return np.array([np.cos(angle), np.sin(angle)])


def cast(world, origin, angle, max_range=MAX, **kw):
    """Single robot, single ray."""
    o = np.asarray(origin, dtype=float).reshape(1, 1, 2)
    return float(ray_cast(Worlds.of(world, 1), o, unit(angle).reshape(1, 1, 2), max_range, **kw)[0, 0])


def clear(world, point):
    return float(clearance(Worlds.of(world, 1), np.asarray(point, dtype=float).reshape(1, 2))[0])


# --- ray casting: analytic distances ----------------------------------------------------------------

@pytest.mark.parametrize(
    "circle,                 origin,       angle,      expected",
    [
        ((100.0, 0.0, 10.0),     (0.0, 0.0),   0.0,        90.0),                      # head-on
        ((100.0, 10.0, 10.0),    (0.0, 0.0),   0.0,        100.0),                     # exact tangent
        ((100.0, 5.0, 10.0),     (0.0, 0.0),   0.0,        100.0 - np.sqrt(75.0)),     # chord
        ((100.0, 10.0 + 1e-6, 10.0), (0.0, 0.0), 0.0,      MAX),                       # just misses
        ((100.0, 0.0, 10.0),     (0.0, 0.0),   np.pi,      MAX),                       # behind the ray
        ((0.0, 0.0, 10.0),       (3.0, 4.0),   1.0,        0.0),                       # starts inside
        ((0.0, 0.0, 10.0),       (30.0, 40.0), np.arctan2(-4, -3), 40.0),              # diagonal
    ],
)
def test_ray_circle(circle, origin, angle, expected):
    assert cast(World.build(circles=[circle]), origin, angle) == pytest.approx(expected, abs=1e-9)


@pytest.mark.parametrize("theta", [0.0, 0.1, np.pi / 4, 1.2, np.pi / 2])
def test_ray_segment_at_an_angle(theta):
    # segment of the line x + y = 100 between (100, 0) and (0, 100): t = 100 / (cos + sin)
    w = World.build(polygons=[[(100.0, 0.0), (0.0, 100.0), (200.0, 200.0)]])
    assert cast(w, (0.0, 0.0), theta) == pytest.approx(100.0 / (np.cos(theta) + np.sin(theta)), abs=1e-9)


def test_ray_rotated_rectangles():
    diamond = World.build(rectangles=[(100.0, 0.0, 20.0, 20.0, np.pi / 4)])
    assert cast(diamond, (0.0, 0.0), 0.0) == pytest.approx(100.0 - 10.0 * np.sqrt(2.0), abs=1e-9)
    upright = World.build(rectangles=[(100.0, 0.0, 40.0, 10.0, np.pi / 2)])  # 10 wide in x, 40 tall in y
    assert cast(upright, (0.0, 0.0), 0.0) == pytest.approx(95.0, abs=1e-9)
    assert cast(upright, (100.0, -50.0), np.pi / 2) == pytest.approx(30.0, abs=1e-9)
    assert cast(upright, (0.0, 30.0), 0.0) == MAX  # passes above it
    box = World.build(rectangles=[(100.0, 5.0, 10.0, 10.0, 0.0)])  # x in [95, 105], y in [0, 10]
    assert cast(box, (0.0, 0.0), 0.0) == pytest.approx(95.0, abs=1e-9)  # grazes along the bottom edge


def test_ray_polygon_concave_and_inside():
    # U shape opening upwards: a ray down the notch hits the notch floor, not the outer bottom
    u_shape = [(0, 0), (90, 0), (90, 90), (60, 90), (60, 30), (30, 30), (30, 90), (0, 90)]
    w = World.build(polygons=[u_shape[::-1]])  # CW input is reordered
    assert cast(w, (45.0, 200.0), -np.pi / 2) == pytest.approx(170.0, abs=1e-9)
    assert cast(w, (-50.0, 60.0), 0.0) == pytest.approx(50.0, abs=1e-9)
    assert cast(w, (10.0, 10.0), 0.0) == 0.0  # starts inside a solid


def test_ray_arena_walls_from_inside():
    w = World.build(arena=(-100.0, -100.0, 600.0, 600.0))  # x, y in [-100, 500]
    assert cast(w, (0.0, 0.0), 0.0) == pytest.approx(500.0, abs=1e-9)
    assert cast(w, (0.0, 0.0), -np.pi / 2) == pytest.approx(100.0, abs=1e-9)
    assert cast(w, (0.0, 0.0), np.pi / 6) == pytest.approx(500.0 / np.cos(np.pi / 6), abs=1e-9)
    assert cast(w, (0.0, 0.0), 0.0, max_range=100.0) == 100.0
    assert cast(w, (-150.0, 0.0), 0.0) == 0.0  # outside the arena = inside the walls
    assert cast(w, (-150.0, 0.0), np.pi) == 0.0  # even when looking away


def test_miss_gives_max_range():
    w = World.build(circles=[(100.0, 0.0, 10.0)], rectangles=[(0.0, 100.0, 10.0, 10.0, 0.3)])
    assert cast(w, (0.0, 0.0), -2.0, max_range=77.0) == 77.0
    assert cast(World.build(), (0.0, 0.0), 0.3) == MAX


# --- clearance -----------------------------------------------------------------------------------

@pytest.mark.parametrize(
    "point,            expected",
    [
        ((30.0, 0.0),      20.0),
        ((5.0, 0.0),       -5.0),
        ((0.0, 0.0),       -10.0),
    ],
)
def test_clearance_circle(point, expected):
    assert clear(World.build(circles=[(0.0, 0.0, 10.0)]), point) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize(
    "point,            expected",
    [
        ((15.0, 0.0),      5.0),
        ((0.0, 25.0),      5.0),
        ((13.0, 24.0),     5.0),     # nearest the corner (10, 20)
        ((0.0, 0.0),       -10.0),
        ((8.0, 15.0),      -2.0),
    ],
)
def test_clearance_rotated_rectangle(point, expected):
    w = World.build(rectangles=[(0.0, 0.0, 40.0, 20.0, np.pi / 2)])  # x in [-10, 10], y in [-20, 20]
    assert clear(w, point) == pytest.approx(expected, abs=1e-9)


def test_clearance_polygon_and_arena():
    tri = World.build(polygons=[[(0.0, 0.0), (60.0, 0.0), (0.0, 60.0)]])
    assert clear(tri, (10.0, 10.0)) == pytest.approx(-10.0)
    assert clear(tri, (40.0, 40.0)) == pytest.approx(20.0 / np.sqrt(2.0))
    assert clear(tri, (-3.0, -4.0)) == pytest.approx(5.0)
    arena = World.build(arena=(-100.0, -100.0, 600.0, 600.0))
    assert clear(arena, (0.0, 0.0)) == pytest.approx(100.0)
    assert clear(arena, (-110.0, 0.0)) == pytest.approx(-10.0)
    assert clear(arena, (-103.0, -104.0)) == pytest.approx(-5.0)
    assert clear(World.build(), (0.0, 0.0)) == np.inf


def test_clearance_shapes_combine_with_min():
    w = World.build(circles=[(0.0, 0.0, 10.0)], rectangles=[(40.0, 0.0, 10.0, 10.0, 0.0)],
                    arena=(-50.0, -50.0, 200.0, 100.0))
    points = np.array([[20.0, 0.0], [0.0, 40.0], [40.0, 0.0]])
    np.testing.assert_allclose(clearance(Worlds.of(w, 3), points), [10.0, 10.0, -5.0])
    np.testing.assert_allclose(clearance(Worlds.of(w, 1), points[None]), [[10.0, 10.0, -5.0]])


# --- padding, batching, chunking -------------------------------------------------------------------

def test_padding_produces_no_hits():
    full = World.build(circles=[(100.0, 0.0, 10.0)] * 3, polygons=[[(0, 200), (10, 200), (5, 210)]] * 4,
                       arena=(-500.0, -500.0, 1000.0, 1000.0))
    worlds = Worlds.stack([World.build(), full], [0, 0, 1])
    angles = np.linspace(-np.pi, np.pi, 16, endpoint=False)
    directions = np.broadcast_to(np.stack([np.cos(angles), np.sin(angles)], -1), (3, 16, 2))
    origins = np.zeros((3, 16, 2))  # the padding rows are zeros: a leak would show up right here
    d = ray_cast(worlds, origins, directions, MAX)
    assert np.all(d[:2] == MAX)
    assert np.all(d[2] < MAX)
    c = clearance(worlds, np.zeros((3, 2)))
    assert c[0] == c[1] == np.inf and np.isfinite(c[2])


def test_batch_of_worlds_equals_each_alone():
    rng = np.random.default_rng(3)
    worlds = [
        World.build(circles=[(50.0, 0.0, 10.0)]),
        World.build(rectangles=[(0.0, 60.0, 30.0, 10.0, 0.5)], arena=(-200.0, -200.0, 400.0, 400.0)),
        World.build(polygons=[[(-60, -10), (-40, -10), (-50, 20)]], circles=[(0, -70, 5), (30, 30, 8)]),
    ]
    index = np.array([2, 0, 1, 1, 2, 0])
    origins = rng.uniform(-30, 30, size=(6, 5, 2))
    angles = rng.uniform(-np.pi, np.pi, size=(6, 5))
    directions = np.stack([np.cos(angles), np.sin(angles)], -1)
    batch = Worlds.stack(worlds, index)
    d = ray_cast(batch, origins, directions, 300.0)
    c = clearance(batch, origins[:, 0])
    for i, j in enumerate(index):
        alone = Worlds.of(worlds[j], 1)
        alone_d = ray_cast(alone, origins[i : i + 1], directions[i : i + 1], 300.0)
        np.testing.assert_array_equal(alone_d, d[i : i + 1])
        np.testing.assert_array_equal(clearance(alone, origins[i : i + 1, 0]), c[i : i + 1])
    np.testing.assert_array_equal(ray_cast(batch, origins, directions, 300.0, max_elements=1), d)


def test_bad_inputs_raise():
    with pytest.raises(ValueError, match="radii > 0"):
        World.build(circles=[(0.0, 0.0, 0.0)])
    with pytest.raises(ValueError, match="non-zero area"):
        World.build(polygons=[[(0, 0), (1, 1), (2, 2)]])
    with pytest.raises(ValueError, match="world indices"):
        Worlds.stack([World.build()], [1])


# --- property: a hit lies on an obstacle boundary ---------------------------------------------------

coord = st.floats(-150.0, 150.0)
circles = st.lists(st.tuples(coord, coord, st.floats(5.0, 40.0)), max_size=3)
size = st.floats(5.0, 60.0)
rectangles = st.lists(st.tuples(coord, coord, size, size, st.floats(-4.0, 4.0)), max_size=2)
triangles = st.lists(st.lists(st.tuples(coord, coord), min_size=3, max_size=3), max_size=1)


def _area(tri):
    (x1, y1), (x2, y2), (x3, y3) = tri
    return abs((x2 - x1) * (y3 - y1) - (x3 - x1) * (y2 - y1)) / 2


@settings(max_examples=150, deadline=None)
@example([], [], [[(0.0, 0.0), (0.0, 1.0), (-3.0, 1e-193)]], (1.0, 0.0), 0.0)  # t * den underflowed to 0
@example([(0.0, 0.0, 5.0)], [], [[(0.0, 1.0), (0.0, -1.9e-59), (3.0, 0.0)]], (-6.0, 0.0), -3.6e-163)  # by
@given(circles, rectangles, triangles, st.tuples(st.floats(-190.0, 190.0), st.floats(-190.0, 190.0)),
       st.floats(-np.pi, np.pi))
def test_hit_point_lies_on_a_boundary(circ, rects, tris, origin, angle):
    assume(all(_area(t) > 1.0 for t in tris))
    world = World.build(circles=circ, rectangles=rects, polygons=tris, arena=(-200.0, -200.0, 400.0, 400.0))
    assume(clear(world, origin) > 1e-3)  # a ray from free space
    d = cast(world, origin, angle)
    assert 0.0 < d < MAX  # the arena always closes the ray
    assert abs(clear(world, np.asarray(origin) + d * unit(angle))) < 1e-6
