"""IR sensor ring: layout, hand-computed cone distances, response model and inverse, noise, batching."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzyrules.robot.sensors import (
    BACK, LEFT, RIGHT, SENSOR_MOUNT, SENSOR_POINTING, SensorModel, read,
)
from fuzzyrules.robot.world import World, Worlds

OFFSET = np.array([20.0, 30.0, 40.0, 50.0, 60.0, 25.0, 35.0, 45.0])


def test_layout_constants():
    np.testing.assert_allclose(np.degrees(SENSOR_MOUNT), [68, 43, 13, -13, -43, -68, -158, 158])
    np.testing.assert_allclose(np.degrees(SENSOR_POINTING), [90, 45, 10, -10, -45, -90, 180, 180])
    assert (LEFT, RIGHT, BACK) == ((0, 1, 2), (3, 4, 5), (6, 7))
    assert sorted(LEFT + RIGHT + BACK) == list(range(8))


@pytest.mark.parametrize("n_rays", [1, 3])
def test_wall_in_front_seen_by_sensors_2_and_3(n_rays):
    x_wall = 70.0  # right wall of the arena: the line x = 70; the other walls are >= 500 mm away
    worlds = Worlds.of(World.build(arena=(-500.0, -500.0, 500.0 + x_wall, 1000.0)), 1)
    model = SensorModel(n_rays=n_rays)
    r = read(worlds, np.zeros((1, 3)), model)
    # sensor 2 at 35 mm on body angle 13 deg; rays at 10 deg (+/- 15 deg): (x_wall - x_s) / cos(beta),
    # the ray closest to the wall normal (-5 deg for the cone, 10 deg for one ray) is the shortest
    x_s = 35.0 * np.cos(np.radians(13.0))
    beta = np.radians(-5.0 if n_rays == 3 else 10.0)
    expected = (x_wall - x_s) / np.cos(beta)
    np.testing.assert_allclose(r.distance[0, [2, 3]], [expected, expected], atol=1e-9)
    np.testing.assert_allclose(r.raw[0, [2, 3]], 1100.0 * np.exp(-(expected - 10.0) / 25.0), rtol=1e-12)
    np.testing.assert_allclose(r.estimate[0, [2, 3]], expected, atol=1e-9)
    np.testing.assert_array_equal(r.distance[0, [5, 6, 7]], 100.0)  # right side and back see nothing


def test_disc_to_the_left_seen_by_sensor_0():
    x, y, a = 100.0, 50.0, 1.0
    gap, radius = 20.0, 15.0
    sensor = np.array([x, y]) + 35.0 * np.array([np.cos(a + SENSOR_MOUNT[0]), np.sin(a + SENSOR_MOUNT[0])])
    axis = np.array([np.cos(a + SENSOR_POINTING[0]), np.sin(a + SENSOR_POINTING[0])])
    cx, cy = sensor + (gap + radius) * axis  # disc centre on the sensor axis, gap mm from the sensor
    r = read(Worlds.of(World.build(circles=[(cx, cy, radius)]), 1), np.array([[x, y, a]]), SensorModel())
    # the side rays (+/- 15 deg) hit further: 35 cos 15 - sqrt(15^2 - (35 sin 15)^2) = 21.85 mm > 20 mm
    assert r.distance[0, 0] == pytest.approx(gap, abs=1e-9)
    assert r.raw[0, 0] == pytest.approx(1100.0 * np.exp(-10.0 / 25.0), rel=1e-12)  # 737.4
    assert r.estimate[0, 0] == pytest.approx(gap, abs=1e-9)
    np.testing.assert_array_equal(r.distance[0, 2:], 100.0)  # front-right and back see nothing


def test_nothing_in_range_gives_offset():
    model = SensorModel(offset=OFFSET)
    worlds = Worlds.of(World.build(circles=[(500.0, 0.0, 10.0)]), 2)
    r = read(worlds, np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 2.0]]), model)
    np.testing.assert_array_equal(r.distance, 100.0)
    np.testing.assert_array_equal(r.raw, np.broadcast_to(OFFSET, (2, 8)))
    np.testing.assert_array_equal(r.estimate, 60.0)


def test_response_values_and_range():
    model = SensorModel()
    expected = [737.3, 494.2, 331.3, 148.9]  # PAPER-NOTES 1.2
    np.testing.assert_allclose(model.response([20.0, 30.0, 40.0, 60.0]), expected, atol=0.1)
    assert model.response(0.0) == 1023.0  # saturated
    assert model.response(99.9) > 0 and model.response(100.0) == 0 and model.response(150.0) == 0


def test_response_inverse_round_trip():
    model = SensorModel(offset=OFFSET)
    d = np.linspace(14.0, 60.0, 47)[:, None] * np.ones(8)  # unsaturated even with the largest offset
    raw = model.response(d) + OFFSET
    np.testing.assert_allclose(model.estimate_distance(raw), d, atol=1e-9)


def test_estimate_clipping():
    model = SensorModel(offset=OFFSET)
    est = model.estimate_distance(np.array([[1023.0] * 8, OFFSET, OFFSET - 5.0, OFFSET + 1.0]))
    np.testing.assert_allclose(est[0], np.clip(10.0 - 25.0 * np.log((1023.0 - OFFSET) / 1100.0), 5.0, 60.0))
    np.testing.assert_array_equal(est[1:], 60.0)  # raw <= offset, and far (1 count above offset)
    assert SensorModel(d0=-20.0).estimate_distance(np.full((1, 8), 1023.0))[0, 0] == 5.0  # d_min


def test_noise_is_applied_in_raw_counts():
    worlds = Worlds.of(World.build(arena=(-500.0, -500.0, 570.0, 1000.0)), 1)
    pose = np.zeros((1, 3))
    clean = read(worlds, pose, SensorModel(offset=OFFSET, sigma=10.0))
    noise = np.linspace(-2.0, 2.0, 8)[None]
    noisy = read(worlds, pose, SensorModel(offset=OFFSET, sigma=10.0), noise)
    np.testing.assert_array_equal(noisy.distance, clean.distance)
    np.testing.assert_allclose(noisy.raw, clean.raw + 10.0 * noise, atol=1e-12)  # nothing saturates here
    np.testing.assert_allclose(noisy.estimate, SensorModel(offset=OFFSET).estimate_distance(noisy.raw))
    low = read(worlds, pose, SensorModel(sigma=10.0), np.full((1, 8), -9.0))  # clipped at 0 counts
    assert np.all(low.raw >= 0.0) and low.raw[0, 7] == 0.0


def test_batch_equals_row_by_row():
    rng = np.random.default_rng(7)
    worlds = [
        World.build(circles=[(60.0, 0.0, 15.0), (-40.0, 50.0, 10.0)], arena=(-150.0, -150.0, 300.0, 300.0)),
        World.build(rectangles=[(0.0, 60.0, 40.0, 20.0, 0.4)], arena=(-90.0, -90.0, 180.0, 180.0),
                    polygons=[[(-80, -80), (-20, -70), (-60, -20)]]),
    ]
    index = rng.integers(0, 2, 12)
    pose = rng.uniform([-60, -60, -np.pi], [60, 60, np.pi], size=(12, 3))
    noise = rng.standard_normal((12, 8))
    model = SensorModel(offset=OFFSET, sigma=25.0)
    batch = read(Worlds.stack(worlds, index), pose, model, noise)
    assert batch.distance.shape == batch.raw.shape == batch.estimate.shape == (12, 8)
    assert np.any(batch.distance < 100.0)
    for i in range(12):
        row = read(Worlds.of(worlds[index[i]], 1), pose[i : i + 1], model, noise[i : i + 1])
        for name in ("distance", "raw", "estimate"):
            np.testing.assert_array_equal(getattr(row, name), getattr(batch, name)[i : i + 1])
