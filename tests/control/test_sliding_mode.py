"""Sliding-mode tracking: eqs. 16-22 by hand, and closed-loop acceptance on the S13 circle and S15 sine.

Closed loop: exact unicycle arcs, the controller sampled every T_c (v, w held), wheels scaled together
to +-100 mm/s, L = 53 mm. Measured with the default gains over these seeds (worst case of 50 robots):
capture at 80 mm -> error < 5 mm and staying there after about 4 s (circle) / 3 s (sine); the bounds
below keep a margin.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzyrules.control.sliding_mode import (
    GAINS_20MS, GAINS_50MS, SlidingModeParams, control, sat, sliding_surface, tracking_error,
)
from fuzzyrules.robot.kinematics import saturate_wheels, step_exact, unicycle_to_wheels, wrap
from fuzzyrules.sim.target import CircleSpec, Reference, SinusoidSpec, Targets

L, WHEEL_MAX, N = 53.0, 100.0, 50
CIRCLE = CircleSpec(centre=(200.0, 200.0), radius=80.0, start_angle=-math.pi / 2, speed=20.0,
                    sweep=8 * math.pi)
SINE = SinusoidSpec(x0=150.0, y0=150.0, amplitude=40.0, wavelength=200.0, vx=20.0, x_end=750.0)
GAINS = {0.05: GAINS_50MS, 0.02: GAINS_20MS}


def path_distance(spec, xy):
    """Distance (upper bound for the sine: vertical distance) from points (..., 2) to the whole path."""
    if isinstance(spec, CircleSpec):
        return np.abs(np.hypot(xy[..., 0] - spec.centre[0], xy[..., 1] - spec.centre[1]) - spec.radius)
    k = 2 * math.pi / spec.wavelength
    return np.abs(xy[..., 1] - spec.y0 - spec.amplitude * np.sin(k * (xy[..., 0] - spec.x0)))


def initial(spec, rng, kind):
    """Targets of N robots, their clock offsets t0 (N,), and start poses (N, 3)."""
    targets = Targets.from_specs([spec] * N)
    t0 = rng.uniform(0.0, 5.0, N)
    r = targets.at(t0)
    if kind in ("capture", "any_heading"):  # 80 mm away on any side, heading at the target +-0.5 rad / anyhow
        b = rng.uniform(-math.pi, math.pi, N)
        x, y = r.x + 80.0 * np.cos(b), r.y + 80.0 * np.sin(b)
        spread = 0.5 if kind == "capture" else math.pi
        heading = np.arctan2(r.y - y, r.x - x) + rng.uniform(-spread, spread, N)
    else:  # near the reference pose: +-30 mm, +-1 rad
        x, y = r.x + rng.uniform(-30.0, 30.0, N), r.y + rng.uniform(-30.0, 30.0, N)
        heading = r.alpha + rng.uniform(-1.0, 1.0, N)
    return targets, t0, np.stack([x, y, wrap(heading)], axis=1)


def simulate(targets, t0, pose, params, tc, horizon=10.0):
    """Closed loop: times (K,), poses (K, N, 3), errors (x_e, y_e, alpha_e) (K, N) and s1, s2 (K, N)."""
    poses, errs = [], []
    for i in range(int(round(horizon / tc)) + 1):
        ref = targets.at(t0 + i * tc)
        poses.append(pose)
        err = tracking_error(pose, ref)
        errs.append(err + sliding_surface(*err, ref.v_r, params.k0))
        v, w = control(pose, ref, params)
        pose = step_exact(pose, *saturate_wheels(*unicycle_to_wheels(v, w, L), WHEEL_MAX), tc, L)
    x_e, y_e, a_e, s1, s2 = np.moveaxis(np.array(errs), 1, 0)
    return np.arange(len(poses)) * tc, np.array(poses), (x_e, y_e, a_e), s1, s2


def _ref(**kw) -> Reference:
    base = dict(x=[0.0], y=[0.0], alpha=[0.0], v_r=[20.0], w_r=[0.0], dv_r=[0.0], stopped=[False],
                xdot=[20.0], ydot=[0.0])
    return Reference(**{k: np.array(kw.get(k, v)) for k, v in base.items()})


def test_tracking_error_eq16_by_hand():
    ref = _ref(x=[3.0, 3.0], y=[4.0, 4.0], alpha=[0.5, -3.0])
    x_e, y_e, a_e = tracking_error(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, math.pi / 2]]), ref)
    np.testing.assert_allclose(x_e, [3.0, 4.0], atol=1e-12)
    np.testing.assert_allclose(y_e, [4.0, -3.0], atol=1e-12)
    np.testing.assert_allclose(a_e, [0.5, -3.0 - math.pi / 2 + 2 * math.pi])  # wrapped to (-pi, pi]


def test_control_eq22_by_hand_and_gamma_derivatives():
    p = SlidingModeParams(k0=0.02, k1=50.0, phi1=5.0, k2=2.0, phi2=0.2)
    ref = _ref(x=[10.0], y=[3.0], alpha=[0.4], v_r=[25.0], w_r=[0.3], dv_r=[-2.0])
    v, w = control(np.array([[8.0, 1.0, 0.1]]), ref, p)
    x_e, y_e, a_e = 2.0 * math.cos(0.1) + 2.0 * math.sin(0.1), -2.0 * math.sin(0.1) + 2.0 * math.cos(0.1), 0.3
    g = lambda vr, ye: math.atan(0.02 * vr * ye)  # noqa: E731
    h = 1e-6
    dg_dv, dg_dy = (g(25 + h, y_e) - g(25 - h, y_e)) / (2 * h), (g(25, y_e + h) - g(25, y_e - h)) / (2 * h)
    assert dg_dv == pytest.approx(0.02 * y_e / (1 + (0.02 * 25 * y_e) ** 2), rel=1e-8)
    assert dg_dy == pytest.approx(0.02 * 25 / (1 + (0.02 * 25 * y_e) ** 2), rel=1e-8)
    w_hand = 0.3 + dg_dv * -2.0 + dg_dy * 25 * math.sin(a_e) + 2.0 * max(-1, min(1, (a_e + g(25, y_e)) / 0.2))
    v_hand = y_e * w_hand + 25 * math.cos(a_e) + 50.0 * max(-1, min(1, x_e / 5.0))
    assert (v[0], w[0]) == pytest.approx((v_hand, w_hand), rel=1e-9)
    np.testing.assert_array_equal(sat(np.array([-3.0, 0.5, 2.0])), [-1.0, 0.5, 1.0])


@pytest.mark.parametrize("exact", [False, True])
def test_surfaces_obey_eq21_in_the_error_dynamics(exact):
    """With (17): ds1/dt = -k1 sat(s1/phi1) always; ds2/dt = -k2 sat(s2/phi2) for exact_w, or when x_e = 0."""
    rng = np.random.default_rng(3)
    n = 200
    p = SlidingModeParams(exact_w=exact)
    pose = np.c_[rng.uniform(-40, 40, (n, 2)), rng.uniform(-3, 3, n)]
    ranges = [("x", -40, 40), ("y", -40, 40), ("alpha", -3, 3), ("v_r", 5, 35), ("w_r", -1, 1),
              ("dv_r", -5, 5)]
    ref = _ref(stopped=np.zeros(n, bool), xdot=np.zeros(n), ydot=np.zeros(n),
               **{k: rng.uniform(lo, hi, n) for k, lo, hi in ranges})
    v, w = control(pose, ref, p)
    x_e, y_e, a_e = tracking_error(pose, ref)
    s1, s2 = sliding_surface(x_e, y_e, a_e, ref.v_r, p.k0)
    den = 1 + (p.k0 * ref.v_r * y_e) ** 2
    dx, dy, da = y_e * w - v + ref.v_r * np.cos(a_e), -x_e * w + ref.v_r * np.sin(a_e), ref.w_r - w
    ds2 = da + p.k0 * y_e / den * ref.dv_r + p.k0 * ref.v_r / den * dy
    np.testing.assert_allclose(dx, -p.k1 * sat(s1 / p.phi1), atol=1e-9)
    residual = ds2 + p.k2 * sat(s2 / p.phi2)
    if exact:
        ok = 1 + x_e * p.k0 * ref.v_r / den > p.w_floor
        assert ok.mean() > 0.8
        np.testing.assert_allclose(residual[ok], 0.0, atol=1e-9)
    else:
        np.testing.assert_allclose(residual, -x_e * p.k0 * ref.v_r / den * w, atol=1e-9)  # the dropped term


def test_error_model_eq17_matches_the_motion():
    targets = Targets.from_specs([SINE] * 20)
    rng = np.random.default_rng(5)
    t = rng.uniform(1.0, 10.0, 20)
    r = targets.at(t)
    pose = np.c_[r.x + rng.uniform(-20, 20, 20), r.y + rng.uniform(-20, 20, 20), rng.uniform(-3, 3, 20)]
    v, w = rng.uniform(-50, 50, 20), rng.uniform(-2, 2, 20)
    h = 1e-4
    wheels = unicycle_to_wheels(v, w, L)
    e0 = np.array(tracking_error(step_exact(pose, *wheels, -h, L), targets.at(t - h)))
    e1 = np.array(tracking_error(step_exact(pose, *wheels, h, L), targets.at(t + h)))
    x_e, y_e, a_e = tracking_error(pose, r)
    model = [y_e * w - v + r.v_r * np.cos(a_e), -x_e * w + r.v_r * np.sin(a_e), r.w_r - w]
    np.testing.assert_allclose((e1 - e0) / (2 * h), model, atol=1e-4)


@pytest.mark.parametrize("tc", [0.05, 0.02])
@pytest.mark.parametrize("spec", [CIRCLE, SINE], ids=["circle", "sine"])
def test_capture_at_80mm_tracks_within_5mm_in_5s(spec, tc):
    """The acceptance: tracking error < 5 mm within 5 s of capture (and no cutting across the path)."""
    targets, t0, pose = initial(spec, np.random.default_rng(2024), "capture")
    t, poses, _, _, _ = simulate(targets, t0, pose, GAINS[tc], tc)
    ref = np.array([(lambda r: np.c_[r.x, r.y])(targets.at(t0 + ti)) for ti in t])
    err = np.hypot(*(poses[..., :2] - ref).transpose(2, 0, 1))
    assert err[t >= 4.5].max() < 5.0
    assert err[t >= 8.0].max() < 0.1
    assert path_distance(spec, poses[t >= 4.5, :, :2]).max() < 5.0
    assert np.median(err[np.argmin(abs(t - 2.0))]) < 1.0  # most captures are done after 2 s


@pytest.mark.parametrize("spec", [CIRCLE, SINE], ids=["circle", "sine"])
def test_capture_with_any_heading_is_slower_but_converges(spec):
    """Heading not at the target: v = y_e w + ... dominates, the scaled wheels orbit the target for a while.
    Measured (50 ms): median ~3-4 s, worst ~14-18 s over 100 robots; every robot converges."""
    targets, t0, pose = initial(spec, np.random.default_rng(7), "any_heading")
    t, _, (x_e, y_e, _), _, _ = simulate(targets, t0, pose, GAINS_50MS, 0.05, horizon=25.0)
    err = np.hypot(x_e, y_e)
    assert err[t >= 20.0].max() < 5.0 and err[-1].max() < 0.1
    assert np.median(err[np.argmin(abs(t - 5.0))]) < 5.0


@pytest.mark.parametrize("tc", [0.05, 0.02])
@pytest.mark.parametrize("spec", [CIRCLE, SINE], ids=["circle", "sine"])
def test_converges_from_random_errors_and_lyapunov_decreases(spec, tc):
    """+-30 mm, +-1 rad: error < 5 mm after 3 s and < 0.1 mm after 10 s; V = y_e^2 / 2 (eq. 18) does not grow
    while |s1| <= 5 mm and |s2| <= 0.2 rad (tolerance 0.1 mm^2 per tick: the sine's changing v_r)."""
    targets, t0, pose = initial(spec, np.random.default_rng(99), "near")
    p = GAINS[tc]
    t, poses, (x_e, y_e, _), s1, s2 = simulate(targets, t0, pose, p, tc)
    err = np.hypot(x_e, y_e)
    assert err[t >= 3.0].max() < 5.0 and err[-1].max() < 0.1
    inside = (np.abs(s1) <= 5.0) & (np.abs(s2) <= 0.2)
    dV = np.diff(y_e**2 / 2, axis=0)
    assert inside[-1].all() and inside.mean() > 0.6
    assert dV[inside[:-1]].max() < 0.1


@pytest.mark.parametrize("spec", [CIRCLE, SINE], ids=["circle", "sine"])
def test_zero_error_stays_zero(spec):
    targets = Targets.from_specs([spec] * 5)
    t0 = np.linspace(0.0, 4.0, 5)
    r = targets.at(t0)
    _, _, (x_e, y_e, a_e), _, _ = simulate(targets, t0, np.c_[r.x, r.y, r.alpha], GAINS_50MS, 0.05)
    bound = 1e-9 if spec is CIRCLE else 0.05  # the circle is an exact arc; the sine's curvature changes
    assert np.abs(x_e).max() < bound and np.abs(y_e).max() < bound and np.abs(a_e).max() < 20 * bound


@pytest.mark.parametrize("spec", [CIRCLE, SINE], ids=["circle", "sine"])
def test_exact_w_also_converges(spec):
    p = SlidingModeParams(**{**GAINS_50MS.__dict__, "exact_w": True})
    targets, t0, pose = initial(spec, np.random.default_rng(2024), "capture")
    _, _, (x_e, y_e, _), _, _ = simulate(targets, t0, pose, p, 0.05)
    err = np.hypot(x_e, y_e)
    assert err[100:].max() < 5.0 and err[-1].max() < 0.1
    # where x_e = 0, exact and literal coincide; the divisor is floored at w_floor
    ref = _ref(v_r=[20.0, 20.0], y=[3.0, 3.0], x=[0.0, -300.0])
    pose0 = np.zeros((2, 3))
    (_, w_exact), (_, w_paper) = control(pose0, ref, p), control(pose0, ref, GAINS_50MS)
    assert w_exact[0] == pytest.approx(w_paper[0])
    assert w_exact[1] == pytest.approx(w_paper[1] / p.w_floor)


def test_batch_equals_row_by_row_and_stopped_target_is_finite():
    rng = np.random.default_rng(11)
    specs = [CIRCLE, SINE] * 8
    targets = Targets.from_specs(specs)
    t = rng.uniform(0.0, 40.0, len(specs))  # some targets have stopped: v_r = 0
    ref = targets.at(t)
    pose = np.c_[ref.x + rng.uniform(-50, 50, 16), ref.y + rng.uniform(-50, 50, 16), rng.uniform(-3, 3, 16)]
    for p in (GAINS_50MS, SlidingModeParams(exact_w=True)):
        v, w = control(pose, ref, p)
        assert np.isfinite(v).all() and np.isfinite(w).all()
        for i in range(len(specs)):
            vi, wi = control(pose[i:i + 1], Targets.from_specs([specs[i]]).at(t[i:i + 1]), p)
            assert (vi[0], wi[0]) == pytest.approx((v[i], w[i]), rel=1e-12, abs=1e-12)
    stopped = ref.stopped  # v_r = 0: gamma = 0, so w only aligns the heading (y_e cannot converge)
    assert stopped.any()
    _, w = control(pose, ref, GAINS_50MS)
    a_e = tracking_error(pose, ref)[2]
    np.testing.assert_allclose(w[stopped], GAINS_50MS.k2 * sat(a_e[stopped] / GAINS_50MS.phi2))
