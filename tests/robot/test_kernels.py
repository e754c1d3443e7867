"""The compiled ray casting and clearance give the numpy versions' bits."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzyrules import _jit
from fuzzyrules.robot.world import World, Worlds, clearance, ray_cast

pytestmark = pytest.mark.skipif(not _jit.ENABLED, reason="numba is not installed (or FUZZYRULES_JIT=0)")


def _worlds():
    a = World.build(circles=[(100, 50, 30), (-80, 20, 15)], rectangles=[(0, -100, 60, 40, 0.3)],
                    polygons=[[(200, 200), (260, 210), (230, 280)]], arena=(-400, -400, 800, 800))
    b = World.build(circles=[(0, 0, 50)])
    c = World.build(rectangles=[(50, 50, 100, 20, -1.0), (-50, 0, 30, 30, 0.0)])
    return Worlds.stack([a, b, c], np.arange(60) % 3)


def test_ray_cast_matches_numpy_bit_for_bit(monkeypatch):
    worlds = _worlds()
    rng = np.random.default_rng(0)
    origins = rng.uniform(-450, 450, (60, 24, 2))
    origins[:5, :, :] = rng.uniform(-5, 5, (5, 24, 2)) + [0, -100]  # inside the rotated box
    angle = rng.uniform(-np.pi, np.pi, (60, 24))
    directions = np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    compiled = ray_cast(worlds, origins, directions, 500.0)
    monkeypatch.setattr(_jit, "ENABLED", False)
    np.testing.assert_array_equal(compiled, ray_cast(worlds, origins, directions, 500.0))
    assert (compiled[:5] == 0).any() and (compiled == 500.0).any() and ((compiled > 0) & (compiled < 500)).any()


def test_clearance_matches_numpy_bit_for_bit(monkeypatch):
    worlds = _worlds()
    points = np.random.default_rng(1).uniform(-450, 450, (60, 50, 2))
    compiled = clearance(worlds, points)
    monkeypatch.setattr(_jit, "ENABLED", False)
    np.testing.assert_array_equal(compiled, clearance(worlds, points))
    assert (compiled < 0).any() and (compiled > 0).any()
