"""Unicycle kinematics: exact arcs, wrapping, saturation, and the RK4 limit of f."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzyrules.robot.kinematics import (
    RobotParams, f, saturate_wheels, step_exact, unicycle_to_wheels, wheel_to_unicycle, wrap,
)

L = 53.0


def rk4(pose, u, dt, n, params):
    """Classical RK4 of f with the input held constant."""
    x = np.array(pose, dtype=float)
    h = dt / n
    for _ in range(n):
        k1 = f(0.0, x, u, params)
        k2 = f(0.0, x + 0.5 * h * k1, u, params)
        k3 = f(0.0, x + 0.5 * h * k2, u, params)
        k4 = f(0.0, x + h * k3, u, params)
        x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def test_params_defaults():
    p = RobotParams()
    assert (p.wheel_base, p.radius, p.wheel_max) == (53.0, 35.0, 100.0)


@pytest.mark.parametrize(
    "angle,         expected",
    [
        (0.0,           0.0),
        (np.pi,         np.pi),
        (-np.pi,        np.pi),
        (3 * np.pi,     np.pi),
        (2 * np.pi,     0.0),
        (-1e-20,        -1e-20),
        (7.0,           7.0 - 2 * np.pi),
        (-7.0,          -7.0 + 2 * np.pi),
    ],
)
def test_wrap(angle, expected):
    assert wrap(angle) == pytest.approx(expected, abs=1e-15)


def test_wrap_range_dense():
    a = wrap(np.linspace(-50, 50, 100001))
    assert np.all(a > -np.pi) and np.all(a <= np.pi)


def test_wheel_unicycle_round_trip():
    v, w = wheel_to_unicycle(np.array([60.0, -20.0]), np.array([40.0, 20.0]), L)
    np.testing.assert_allclose(v, [50.0, 0.0])
    np.testing.assert_allclose(w, [20.0 / L, -40.0 / L])
    v_r, v_l = unicycle_to_wheels(v, w, L)
    np.testing.assert_allclose(v_r, [60.0, -20.0])
    np.testing.assert_allclose(v_l, [40.0, 20.0])


def test_saturation_keeps_ratio_and_limit():
    v_r, v_l = np.array([200.0, 50.0, -300.0, 0.0, 100.0]), np.array([100.0, 40.0, 150.0, 0.0, -100.0])
    s_r, s_l = saturate_wheels(v_r, v_l, 100.0)
    np.testing.assert_allclose(np.maximum(np.abs(s_r), np.abs(s_l)), [100.0, 50.0, 100.0, 0.0, 100.0])
    np.testing.assert_allclose(s_r * v_l, s_l * v_r)  # same ratio V_R / V_L
    np.testing.assert_array_equal(s_r[[1, 3, 4]], v_r[[1, 3, 4]])  # within the limit: untouched


def test_f_shape_and_values():
    x = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, np.pi / 2]])
    u = np.array([[60.0, 40.0], [10.0, 10.0]])
    expected = [[50.0, 0.0, 20.0 / L], [0.0, 10.0, 0.0]]
    np.testing.assert_allclose(f(0.0, x, u, RobotParams()), expected, atol=1e-12)


def test_exact_arc_matches_hand_circle():
    # V_R = 60, V_L = 40: v = 50 mm/s, w = 20/53 rad/s, radius R = v/w = 132.5 mm, CCW.
    x0, y0, a0, dt = 10.0, -5.0, 0.3, 2.0
    R, w = 132.5, 20.0 / L
    cx, cy = x0 - R * np.sin(a0), y0 + R * np.cos(a0)  # centre to the left of the heading
    a1 = a0 + w * dt
    pose = step_exact(np.array([[x0, y0, a0]]), 60.0, 40.0, dt, L)
    np.testing.assert_allclose(pose[0], [cx + R * np.sin(a1), cy - R * np.cos(a1), a1], atol=1e-12)


def test_straight_line_and_spin():
    pose = np.array([[0.0, 0.0, np.pi / 3], [5.0, 5.0, 1.0]])
    out = step_exact(pose, np.array([50.0, 30.0]), np.array([50.0, -30.0]), 0.5, L)
    np.testing.assert_allclose(out[0], [12.5, 25.0 * np.sin(np.pi / 3), np.pi / 3], atol=1e-12)
    np.testing.assert_allclose(out[1], [5.0, 5.0, 1.0 + 60.0 / L * 0.5], atol=1e-12)


def test_near_zero_turn_rate_is_continuous():
    out = step_exact(np.zeros((3, 3)), np.array([50.0, 50.0 + 1e-9, 50.0 + 1e-6]), np.full(3, 50.0), 1.0, L)
    # small-w arc: x ~ v t, y ~ v w t^2 / 2, exact to second order
    for i, v_r in enumerate([50.0, 50.0 + 1e-9, 50.0 + 1e-6]):
        dv = v_r - 50.0  # the representable difference
        v, w = 50.0 + dv / 2, dv / L
        np.testing.assert_allclose(out[i], [v, v * w / 2, w], rtol=1e-12, atol=1e-15)


def test_heading_is_wrapped():
    out = step_exact(np.array([[0.0, 0.0, 3.0]]), 100.0, -100.0, 1.0, L)
    assert -np.pi < out[0, 2] <= np.pi
    assert out[0, 2] == pytest.approx(wrap(3.0 + 200.0 / L))


def test_many_small_steps_equal_one_big_step():
    rng = np.random.default_rng(0)
    pose = rng.uniform([-100, -100, -np.pi], [100, 100, np.pi], size=(6, 3))
    v_r, v_l = rng.uniform(-100, 100, 6), rng.uniform(-100, 100, 6)
    v_r[0] = v_l[0]  # include a straight line
    big = step_exact(pose, v_r, v_l, 5.0, L)
    small = pose
    for _ in range(500):
        small = step_exact(small, v_r, v_l, 0.01, L)
    np.testing.assert_allclose(small[:, :2], big[:, :2], atol=1e-9)
    np.testing.assert_allclose(wrap(small[:, 2] - big[:, 2]), 0.0, atol=1e-9)


def test_rk4_converges_to_exact():
    pose = np.array([[0.0, 0.0, 0.2], [10.0, 20.0, -1.0]])
    u = np.array([[80.0, 20.0], [-30.0, 60.0]])
    exact = step_exact(pose, u[:, 0], u[:, 1], 1.0, L)
    errors = []
    for n in (10, 20):
        approx = rk4(pose, u, 1.0, n, RobotParams())
        errors.append(np.max(np.abs(approx[:, :2] - exact[:, :2])))
        np.testing.assert_allclose(wrap(approx[:, 2] - exact[:, 2]), 0.0, atol=1e-12)
    assert errors[1] < 1e-5
    assert errors[0] / errors[1] > 12  # fourth order: halving h divides the error by ~16


def test_batch_equals_row_by_row():
    rng = np.random.default_rng(1)
    pose = rng.uniform([-100, -100, -np.pi], [100, 100, np.pi], size=(20, 3))
    v_r, v_l = rng.uniform(-150, 150, 20), rng.uniform(-150, 150, 20)
    s_r, s_l = saturate_wheels(v_r, v_l, 100.0)
    batch = step_exact(pose, s_r, s_l, 0.05, L)
    for i in range(20):
        r_i, l_i = saturate_wheels(v_r[i : i + 1], v_l[i : i + 1], 100.0)
        np.testing.assert_array_equal(step_exact(pose[i : i + 1], r_i, l_i, 0.05, L), batch[i : i + 1])


def test_arc_once_then_advance_is_step_exact_bit_for_bit():
    # the simulator computes the arc once a period and advances every step with it
    from fuzzyrules.robot.kinematics import advance, arc

    rng = np.random.default_rng(3)
    pose = rng.normal(size=(50, 3)) * [100.0, 100.0, 3.0]
    v_r, v_l = rng.normal(size=50) * 60, rng.normal(size=50) * 60
    v_l[:10] = v_r[:10]  # straight: theta = 0
    chord, theta = arc(v_r, v_l, 0.01, 53.0)
    stepped = advanced = pose
    for _ in range(5):
        stepped, advanced = step_exact(stepped, v_r, v_l, 0.01, 53.0), advance(advanced, chord, theta)
        assert stepped.tobytes() == advanced.tobytes()
