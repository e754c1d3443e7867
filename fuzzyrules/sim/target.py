"""Moving targets with analytic derivatives, evaluated for N robots in one call.

Each robot has its own target trajectory (circle, sinusoid, line or polyline). With local time
tau = t - delay, the target waits at its first point for tau < 0, moves for 0 <= tau < duration and
stays stopped at its final point for tau >= duration (velocity 0, `stopped` true). Derived signals
(PAPER-NOTES 3.2 item 2), all shapes (N,), units mm, s, rad:

    alpha_r = atan2(ydot, xdot)   (while waiting / stopped: the heading at the start / end of the motion)
    v_r     = |pdot|
    w_r     = (xdot yddot - ydot xddot) / v_r^2      (0 where v_r = 0)
    dv_r    = (xdot xddot + ydot yddot) / v_r        (0 where v_r = 0)

A polyline's heading jumps at a corner: its true w_r is a Dirac impulse there, which is reported as 0
(every instant has w_r = 0; at the corner instant the outgoing segment is used).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fuzzyrules.control.reference import Reference


@dataclass(frozen=True)
class CircleSpec:
    """Arc of a circle at constant `speed` (mm/s), from `start_angle` (rad, polar angle about `centre`).

    Give exactly one of `sweep` (rad, >= 0) or `duration` (s, >= 0). `direction` is "ccw" or "cw".
    """

    centre: tuple[float, float]
    radius: float
    start_angle: float
    speed: float
    direction: str = "ccw"
    sweep: float | None = None
    duration: float | None = None
    delay: float = 0.0


@dataclass(frozen=True)
class SinusoidSpec:
    """x = x0 + vx tau, y = y0 + amplitude sin(2 pi (x - x0) / wavelength), until x = x_end (PAPER-NOTES S15).

    Its speed v_r = sqrt(vx^2 + ydot^2) varies along the path.
    """

    x0: float
    y0: float
    amplitude: float
    wavelength: float
    vx: float
    x_end: float
    delay: float = 0.0


@dataclass(frozen=True)
class LineSpec:
    """Straight segment from `start` to `end` at constant `speed` (mm/s)."""

    start: tuple[float, float]
    end: tuple[float, float]
    speed: float
    delay: float = 0.0


@dataclass(frozen=True)
class WaypointSpec:
    """Polyline through `points` ((x, y) mm, at least 2 distinct) at constant `speed` (mm/s)."""

    points: tuple[tuple[float, float], ...]
    speed: float
    delay: float = 0.0


Spec = CircleSpec | SinusoidSpec | LineSpec | WaypointSpec


def _f(specs, name) -> np.ndarray:
    return np.array([float(getattr(s, name)) for s in specs])


def _circle(specs):
    """Parameters of circles: sign +1 ccw / -1 cw, angular rate om = speed / R (rad/s)."""
    for s in specs:
        end = (s.sweep is None) != (s.duration is None) and min(s.sweep or 0.0, s.duration or 0.0) >= 0
        if s.radius <= 0 or s.speed <= 0 or s.direction not in ("ccw", "cw") or not end:
            raise ValueError(f"bad CircleSpec {s}: need radius, speed > 0, ccw/cw, one sweep/duration >= 0")
    p = {"cx": np.array([s.centre[0] for s in specs], float),
         "cy": np.array([s.centre[1] for s in specs], float),
         "r": _f(specs, "radius"), "th0": _f(specs, "start_angle"), "speed": _f(specs, "speed"),
         "sg": np.array([1.0 if s.direction == "ccw" else -1.0 for s in specs])}
    om = p["speed"] / p["r"]
    p["dur"] = np.array([s.sweep / o if s.duration is None else s.duration for s, o in zip(specs, om)], float)
    return p


def _circle_eval(p, i, tau):
    """Circle: theta = th0 + sg (speed/R) tau; returns (x, y, xd, yd, xdd, ydd) at local time tau (M,)."""
    r, sg, sp = p["r"][i], p["sg"][i], p["speed"][i]
    th = p["th0"][i] + sg * sp / r * tau
    c, s = np.cos(th), np.sin(th)
    return (p["cx"][i] + r * c, p["cy"][i] + r * s, -sg * sp * s, sg * sp * c,
            -sp * sp / r * c, -sp * sp / r * s)


def _sinusoid(specs):
    for s in specs:
        if s.wavelength <= 0 or s.vx == 0 or (s.x_end - s.x0) / s.vx < 0:
            raise ValueError(f"bad SinusoidSpec {s}: need wavelength > 0, vx != 0, x_end reachable at vx")
    p = {k: _f(specs, k) for k in ("x0", "y0", "amplitude", "wavelength", "vx")}
    p["dur"] = (_f(specs, "x_end") - p["x0"]) / p["vx"]
    return p


def _sinusoid_eval(p, i, tau):
    """Sinusoid: u = k vx tau, k = 2 pi / wavelength; y = y0 + A sin u, ydot = A k vx cos u,
    yddot = -A k^2 vx^2 sin u; xdot = vx, xddot = 0."""
    vx, a, k = p["vx"][i], p["amplitude"][i], 2.0 * np.pi / p["wavelength"][i]
    u = k * vx * tau
    return (p["x0"][i] + vx * tau, p["y0"][i] + a * np.sin(u), vx + 0.0 * tau, a * k * vx * np.cos(u),
            0.0 * tau, -a * k * k * vx * vx * np.sin(u))


def _waypoints(specs):
    """Polylines padded to one vertex count K by repeating the last vertex (zero-length padding segments)."""
    polys = []
    for s in specs:
        pts = np.asarray(s.points, float).reshape(-1, 2)
        keep = np.r_[True, np.any(np.diff(pts, axis=0) != 0, axis=1)]
        pts = pts[keep]
        if len(pts) < 2 or s.speed <= 0:
            raise ValueError(f"bad WaypointSpec {s}: need >= 2 distinct points and speed > 0")
        polys.append(pts)
    k = max(len(q) for q in polys)
    pts = np.stack([np.vstack([q, np.repeat(q[-1:], k - len(q), axis=0)]) for q in polys])  # (M, K, 2)
    seg = np.diff(pts, axis=1)  # (M, K-1, 2)
    length = np.hypot(seg[..., 0], seg[..., 1])
    cum = np.concatenate([np.zeros((len(polys), 1)), np.cumsum(length, axis=1)], axis=1)  # (M, K)
    unit = seg / np.where(length > 0, length, 1.0)[..., None]
    nseg = np.array([len(q) - 1 for q in polys])
    speed = _f(specs, "speed")
    total = cum[np.arange(len(polys)), nseg]
    return {"pts": pts, "unit": unit, "cum": cum, "nseg": nseg, "speed": speed, "dur": total / speed}


def _waypoints_eval(p, i, tau):
    """Polyline: arc length s = speed tau, on segment j with cum_j <= s < cum_{j+1} (the last segment at
    the end); acceleration 0."""
    s = p["speed"][i] * tau
    cum = p["cum"][i]
    j = np.minimum(np.sum(cum[:, 1:] <= s[:, None], axis=1), p["nseg"][i] - 1)
    u = p["unit"][i, j]
    pos = p["pts"][i, j] + (s - cum[np.arange(len(i)), j])[:, None] * u
    vel = p["speed"][i][:, None] * u
    return pos[:, 0], pos[:, 1], vel[:, 0], vel[:, 1], 0.0 * tau, 0.0 * tau


def _line_as_waypoints(s: LineSpec) -> WaypointSpec:
    return WaypointSpec(points=(tuple(s.start), tuple(s.end)), speed=s.speed, delay=s.delay)


_KINDS = {CircleSpec: (_circle, _circle_eval), SinusoidSpec: (_sinusoid, _sinusoid_eval),
          WaypointSpec: (_waypoints, _waypoints_eval)}


class Targets:
    """N robots' targets, grouped by kind; `at(t)` evaluates all of them at times t, shape (N,) or scalar."""

    def __init__(self, groups: list[tuple[object, dict, np.ndarray, np.ndarray]], n: int):
        self._groups, self.n = groups, n  # per kind: (evaluate, params, robot indices, delays)

    @classmethod
    def from_specs(cls, specs: Sequence[Spec]) -> Targets:
        """One spec per robot (robot i gets specs[i]); a LineSpec is a two-point polyline."""
        specs = [_line_as_waypoints(s) if isinstance(s, LineSpec) else s for s in specs]
        groups = []
        for kind, (build, evaluate) in _KINDS.items():
            idx = np.array([k for k, s in enumerate(specs) if type(s) is kind], dtype=int)
            if len(idx):
                members = [specs[k] for k in idx]
                groups.append((evaluate, build(members), idx, _f(members, "delay")))
        if sum(len(g[2]) for g in groups) != len(specs):
            raise TypeError("every spec must be a CircleSpec, SinusoidSpec, LineSpec or WaypointSpec")
        return cls(groups, len(specs))

    @property
    def duration(self) -> np.ndarray:
        """(N,) time of motion of each target (s), excluding its delay."""
        out = np.zeros(self.n)
        for _, p, idx, _ in self._groups:
            out[idx] = p["dur"]
        return out

    @property
    def end_time(self) -> np.ndarray:
        """(N,) time (s) at which each target stops: delay + duration."""
        out = self.duration
        for _, _, idx, delay in self._groups:
            out[idx] += delay
        return out

    @property
    def final_points(self) -> np.ndarray:
        """(N, 2) points (mm) where the targets stop."""
        r = self.at(math.inf)
        return np.stack([r.x, r.y], axis=1)

    def at(self, t) -> Reference:
        """Reference signals at times t (s, scalar or (N,)); see the module docstring for the formulas."""
        t = np.broadcast_to(np.asarray(t, float), (self.n,))
        cols = np.zeros((6, self.n))
        moving = np.zeros(self.n, bool)
        stopped = np.zeros(self.n, bool)
        for evaluate, p, idx, delay in self._groups:
            tau = t[idx] - delay
            dur = p["dur"]
            cols[:, idx] = evaluate(p, np.arange(len(idx)), np.clip(tau, 0.0, dur))
            moving[idx] = (tau >= 0.0) & (tau < dur)
            stopped[idx] = tau >= dur
        x, y, xd, yd, xdd, ydd = cols
        alpha = np.arctan2(yd, xd)  # heading of the motion at the clamped time: kept while waiting/stopped
        xd, yd, xdd, ydd = (np.where(moving, c, 0.0) for c in (xd, yd, xdd, ydd))
        v = np.hypot(xd, yd)
        safe = np.where(v > 0, v, 1.0)
        w = np.where(v > 0, (xd * ydd - yd * xdd) / safe**2, 0.0)
        dv = np.where(v > 0, (xd * xdd + yd * ydd) / safe, 0.0)
        return Reference(x=x, y=y, alpha=alpha, v_r=v, w_r=w, dv_r=dv, stopped=stopped, xdot=xd, ydot=yd)


def duration(spec: Spec) -> float:
    """Time of motion (s) of one spec, excluding its delay."""
    return float(Targets.from_specs([spec]).duration[0])


def _single_positions(spec: Spec, tau: np.ndarray) -> np.ndarray:
    """(n, 2) positions of one spec at local times tau (n,), clamped to [0, duration]."""
    spec = _line_as_waypoints(spec) if isinstance(spec, LineSpec) else spec
    build, evaluate = _KINDS[type(spec)]
    p = build([spec])
    x, y, *_ = evaluate(p, np.zeros(len(tau), int), np.clip(tau, 0.0, p["dur"][0]))
    return np.stack([x, y], axis=1)


def final_point(spec: Spec) -> np.ndarray:
    """(2,) point (mm) where the target stops."""
    return _single_positions(spec, np.array([math.inf]))[0]


def path_points(spec: Spec, n: int) -> np.ndarray:
    """(n, 2) points (mm) of the whole path, from the first to the final point, equally spaced in time.

    A polyline's corners are only hit when a sample falls on them; draw `spec.points` for exact corners.
    """
    return _single_positions(spec, np.linspace(0.0, duration(spec), n))
