"""Moving targets: hand-computed positions, derivatives against finite differences, stop/delay, batching."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzyrules.sim.target import (
    CircleSpec, LineSpec, Reference, SinusoidSpec, Targets, WaypointSpec, duration, final_point, path_points,
)

S13 = CircleSpec(centre=(200.0, 200.0), radius=80.0, start_angle=-math.pi / 2, speed=20.0, sweep=math.pi)
S15 = SinusoidSpec(x0=150.0, y0=150.0, amplitude=40.0, wavelength=200.0, vx=20.0, x_end=450.0)
LINE = LineSpec(start=(10.0, -20.0), end=(70.0, 60.0), speed=25.0)  # length 100 mm, 4 s
ZIGZAG = WaypointSpec(points=((0.0, 0.0), (30.0, 0.0), (30.0, 40.0), (0.0, 80.0)), speed=10.0)  # 30+40+50 mm


def at1(spec, t) -> Reference:
    return Targets.from_specs([spec]).at(np.array([t], float))


def test_circle_quarter_turn_ccw_and_cw():
    quarter = (math.pi / 2) / (20.0 / 80.0)
    r = at1(S13, quarter)
    assert (r.x[0], r.y[0]) == pytest.approx((280.0, 200.0), abs=1e-9)
    assert r.alpha[0] == pytest.approx(math.pi / 2)
    cw = CircleSpec(centre=(200.0, 200.0), radius=80.0, start_angle=-math.pi / 2, speed=20.0, direction="cw",
                    sweep=math.pi)
    r = at1(cw, quarter)
    assert (r.x[0], r.y[0]) == pytest.approx((120.0, 200.0), abs=1e-9)
    assert r.alpha[0] == pytest.approx(math.pi / 2)  # moving north on the west side
    assert duration(S13) == pytest.approx(math.pi / 0.25)
    assert final_point(S13) == pytest.approx([200.0, 280.0], abs=1e-9)


@pytest.mark.parametrize("direction, sign", [("ccw", 1.0), ("cw", -1.0)])
def test_circle_rates_are_constant(direction, sign):
    spec = CircleSpec(centre=(0.0, 0.0), radius=50.0, start_angle=0.3, speed=15.0, direction=direction,
                      duration=20.0)
    r = Targets.from_specs([spec] * 7).at(np.linspace(0.0, 19.0, 7))
    np.testing.assert_allclose(r.v_r, 15.0, rtol=1e-12)
    np.testing.assert_allclose(r.w_r, sign * 15.0 / 50.0, rtol=1e-12)
    np.testing.assert_allclose(r.dv_r, 0.0, atol=1e-12)
    np.testing.assert_allclose(np.hypot(r.x, r.y), 50.0, rtol=1e-12)


def test_sinusoid_peak_line_midpoint_and_waypoint_corners():
    r = at1(S15, (200.0 / 4) / 20.0)
    assert (r.x[0], r.y[0], r.alpha[0], r.v_r[0]) == pytest.approx((200.0, 190.0, 0.0, 20.0), abs=1e-9)
    k = 2 * math.pi / 200.0
    assert r.w_r[0] == pytest.approx(-40.0 * k * k * 20.0)  # yddot / vx at the crest: curving right
    r = at1(LINE, 2.0)
    assert (r.x[0], r.y[0], r.v_r[0]) == pytest.approx((40.0, 20.0, 25.0))
    assert r.alpha[0] == pytest.approx(math.atan2(80.0, 60.0))
    for t, point, heading in [(3.0, (30.0, 0.0), math.pi / 2), (7.0, (30.0, 40.0), math.atan2(40.0, -30.0))]:
        r = at1(ZIGZAG, t)  # a corner instant: the outgoing segment, w_r = 0 (the impulse is not reported)
        assert (r.x[0], r.y[0]) == pytest.approx(point, abs=1e-9)
        assert (r.alpha[0], r.w_r[0], r.v_r[0]) == pytest.approx((heading, 0.0, 10.0))
    assert at1(ZIGZAG, 2.999).alpha[0] == pytest.approx(0.0)
    assert duration(ZIGZAG) == pytest.approx(12.0)


def _fd(targets, t, h, field):
    return (getattr(targets.at(t + h), field) - getattr(targets.at(t - h), field)) / (2 * h)


SMOOTH = [S13, S15, LINE, ZIGZAG,
          CircleSpec(centre=(-5.0, 7.0), radius=30.0, start_angle=2.0, speed=12.0, direction="cw", sweep=5.0),
          SinusoidSpec(x0=400.0, y0=0.0, amplitude=-25.0, wavelength=150.0, vx=-15.0, x_end=100.0, delay=1.0)]


def test_velocities_and_accelerations_match_central_differences():
    targets = Targets.from_specs(SMOOTH)
    t = np.array([4.1, 3.3, 1.7, 1.3, 2.2, 5.4])  # inside the motion, away from corners
    for h in (1e-2, 1e-3):
        tol = 60.0 * h * h + 1e-7  # the O(h^2) truncation error: |x'''| <= ~10 mm/s^3 here
        r = targets.at(t)
        np.testing.assert_allclose(_fd(targets, t, h, "x"), r.xdot, atol=tol)
        np.testing.assert_allclose(_fd(targets, t, h, "y"), r.ydot, atol=tol)
        np.testing.assert_allclose(_fd(targets, t, h, "v_r"), r.dv_r, atol=tol)
        dalpha = (np.angle(np.exp(1j * (targets.at(t + h).alpha - targets.at(t - h).alpha)))) / (2 * h)
        np.testing.assert_allclose(dalpha, r.w_r, atol=tol)
        # w_r = (xdot yddot - ydot xddot) / v^2 with accelerations by differences of the analytic velocity
        xdd, ydd = _fd(targets, t, h, "xdot"), _fd(targets, t, h, "ydot")
        np.testing.assert_allclose((r.xdot * ydd - r.ydot * xdd) / r.v_r**2, r.w_r, atol=tol)


def test_sinusoid_speed_varies_and_dv_matches_differences():
    targets = Targets.from_specs([S15])
    t = np.linspace(0.3, 14.7, 50)
    r = Targets.from_specs([S15] * 50).at(t)
    assert 20.0 <= r.v_r.min() < 20.5 and r.v_r.max() > 30.0  # vx at the crests, up to 32 mm/s
    h = 1e-3
    fd = np.array([(targets.at(ti + h).v_r[0] - targets.at(ti - h).v_r[0]) / (2 * h) for ti in t])
    np.testing.assert_allclose(fd, r.dv_r, atol=60.0 * h * h)


@pytest.mark.parametrize("spec", SMOOTH)
def test_target_stops_at_its_final_point(spec):
    end = spec.delay + duration(spec)
    r = Targets.from_specs([spec] * 3).at(np.array([end, end + 0.5, end + 100.0]))
    before = at1(spec, end - 1e-9)
    np.testing.assert_allclose(np.c_[r.x, r.y], np.tile(final_point(spec), (3, 1)), atol=1e-9)
    assert r.stopped.all() and not before.stopped[0]
    for field in ("v_r", "w_r", "dv_r", "xdot", "ydot"):
        assert np.all(getattr(r, field) == 0.0)
    np.testing.assert_allclose(r.alpha, before.alpha[0], atol=1e-6)  # the last heading is kept


def test_start_delay_waits_at_the_first_point():
    delayed = LineSpec(start=LINE.start, end=LINE.end, speed=LINE.speed, delay=3.0)
    r = Targets.from_specs([delayed] * 2).at(np.array([0.0, 2.9]))
    np.testing.assert_allclose(np.c_[r.x, r.y], [LINE.start, LINE.start])
    assert np.all(r.v_r == 0.0) and not r.stopped.any()
    np.testing.assert_allclose(r.alpha, math.atan2(80.0, 60.0))  # the heading it will leave with
    a, b = at1(delayed, 3.0 + 1.234), at1(LINE, 1.234)
    for field in ("x", "y", "alpha", "v_r", "xdot", "ydot"):
        assert getattr(a, field) == pytest.approx(getattr(b, field))


def test_mixed_batch_equals_each_robot_alone():
    rng = np.random.default_rng(7)
    specs = SMOOTH * 3
    t = rng.uniform(-1.0, 20.0, len(specs))
    batch = Targets.from_specs(specs).at(t)
    for i, spec in enumerate(specs):
        alone = at1(spec, t[i])
        for field in Reference.__dataclass_fields__:
            a, b = getattr(batch, field)[i], getattr(alone, field)[0]
            np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-12)
    targets = Targets.from_specs(specs)
    assert targets.at(5.0).x.shape == (len(specs),)  # a scalar time broadcasts
    np.testing.assert_allclose(targets.final_points, [final_point(s) for s in specs], atol=1e-9)
    np.testing.assert_allclose(targets.end_time, [s.delay + duration(s) for s in specs])


def test_path_points_span_the_path():
    for spec in SMOOTH:
        pts = path_points(spec, 101)
        assert pts.shape == (101, 2)
        r = at1(spec, spec.delay)
        np.testing.assert_allclose(pts[0], [r.x[0], r.y[0]], atol=1e-9)
        np.testing.assert_allclose(pts[-1], final_point(spec), atol=1e-9)
    np.testing.assert_allclose(path_points(S15, 3), [[150, 150], [300, 110], [450, 150]], atol=1e-9)


@pytest.mark.parametrize("bad", [
    CircleSpec(centre=(0.0, 0.0), radius=-1.0, start_angle=0.0, speed=1.0, sweep=1.0),
    CircleSpec(centre=(0.0, 0.0), radius=1.0, start_angle=0.0, speed=1.0),  # neither sweep nor duration
    CircleSpec(centre=(0.0, 0.0), radius=1.0, start_angle=0.0, speed=1.0, direction="up", sweep=1.0),
    SinusoidSpec(x0=0.0, y0=0.0, amplitude=1.0, wavelength=10.0, vx=1.0, x_end=-5.0),
    WaypointSpec(points=((1.0, 1.0), (1.0, 1.0)), speed=1.0),
    LineSpec(start=(0.0, 0.0), end=(1.0, 0.0), speed=0.0),
])
def test_bad_specs_are_rejected(bad):
    with pytest.raises(ValueError):
        Targets.from_specs([bad])
