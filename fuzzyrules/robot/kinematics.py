"""Differential-drive (unicycle) kinematics of the Khepera II, paper eq. (1).

The state of robot ``i`` is its pose ``x[i] = (x, y, alpha)`` [mm, mm, rad] and its input the wheel
speeds ``u[i] = (V_R, V_L)`` [mm/s]:

    v = (V_R + V_L) / 2,   w = (V_R - V_L) / L,
    xdot = v cos(alpha),   ydot = v sin(alpha),   alphadot = w.

Every function is batch-first (leading axis = robot) and broadcasts; there is no loop over robots.
``step_exact`` integrates one zero-order-hold interval exactly (a circular arc), so a simulation with
piecewise-constant wheel speeds has no integration error at all.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "RobotParams", "f", "saturate_wheels", "step_exact", "unicycle_to_wheels", "wheel_to_unicycle", "wrap",
]


@dataclass(frozen=True)
class RobotParams:
    """Physical parameters of a Khepera II (PAPER-NOTES section 1).

    Attributes:
        wheel_base: distance L between the wheels [mm].
        radius: body radius; the robot is a disc of this radius for collisions [mm].
        wheel_max: wheel-speed saturation, ``|V_R|, |V_L| <= wheel_max`` [mm/s].
    """

    wheel_base: float = 53.0
    radius: float = 35.0
    wheel_max: float = 100.0


def wrap(angle: ArrayLike) -> np.ndarray:
    """Wrap angles to (-pi, pi]: ``wrap(a) = pi - ((pi - a) mod 2 pi)``.

    Args:
        angle: any shape [rad].

    Returns:
        Same shape [rad], in (-pi, pi]; ``wrap(pi) == pi`` and ``wrap(-pi) == pi``.
    """
    a = np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), 2.0 * np.pi)
    return np.where(a <= -np.pi, a + 2.0 * np.pi, a)  # mod may round up to exactly 2 pi


def wheel_to_unicycle(v_r: ArrayLike, v_l: ArrayLike, L: float) -> tuple[np.ndarray, np.ndarray]:
    """Wheel speeds to unicycle speeds: ``v = (V_R + V_L)/2``, ``w = (V_R - V_L)/L``.

    Args:
        v_r: right wheel speed, e.g. (N,) [mm/s].
        v_l: left wheel speed, broadcastable with ``v_r`` [mm/s].
        L: wheel base [mm].

    Returns:
        ``(v, w)``: forward speed [mm/s] and turn rate [rad/s], the broadcast shape.
    """
    v_r, v_l = np.asarray(v_r, dtype=float), np.asarray(v_l, dtype=float)
    return 0.5 * (v_r + v_l), (v_r - v_l) / L


def unicycle_to_wheels(v: ArrayLike, w: ArrayLike, L: float) -> tuple[np.ndarray, np.ndarray]:
    """Unicycle speeds to wheel speeds: ``V_R = v + w L/2``, ``V_L = v - w L/2``.

    Args:
        v: forward speed, e.g. (N,) [mm/s].
        w: turn rate, broadcastable with ``v`` [rad/s].
        L: wheel base [mm].

    Returns:
        ``(v_r, v_l)`` [mm/s], the broadcast shape.
    """
    v, w = np.asarray(v, dtype=float), np.asarray(w, dtype=float)
    return v + 0.5 * L * w, v - 0.5 * L * w


def saturate_wheels(v_r: ArrayLike, v_l: ArrayLike, wheel_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Scale both wheels by one factor so that ``max(|V_R|, |V_L|) <= wheel_max``.

    ``k = wheel_max / max(|V_R|, |V_L|, wheel_max)``; ``(k V_R, k V_L)`` keeps the ratio V_R/V_L, hence
    the curvature w/v of the path, and leaves commands already within the limit unchanged.

    Args:
        v_r: right wheel speed, e.g. (N,) [mm/s].
        v_l: left wheel speed, broadcastable with ``v_r`` [mm/s].
        wheel_max: saturation, > 0 [mm/s].

    Returns:
        ``(v_r, v_l)`` saturated [mm/s], the broadcast shape.
    """
    v_r, v_l = np.asarray(v_r, dtype=float), np.asarray(v_l, dtype=float)
    k = wheel_max / np.maximum(np.maximum(np.abs(v_r), np.abs(v_l)), wheel_max)
    return k * v_r, k * v_l


def f(t: float, x: ArrayLike, u: ArrayLike, params: RobotParams) -> np.ndarray:
    """Right-hand side of eq. (1), python-control style: xdot = v cos a, ydot = v sin a, adot = w.

    Args:
        t: time [s] (unused: the system is time-invariant).
        x: poses (N, 3) [mm, mm, rad].
        u: wheel speeds (N, 2) ``(V_R, V_L)`` [mm/s], used as given (not saturated).
        params: the robot; only ``wheel_base`` is used.

    Returns:
        (N, 3) ``(v cos alpha, v sin alpha, w)`` [mm/s, mm/s, rad/s].
    """
    x, u = np.asarray(x, dtype=float), np.asarray(u, dtype=float)
    v, w = wheel_to_unicycle(u[..., 0], u[..., 1], params.wheel_base)
    return np.stack([v * np.cos(x[..., 2]), v * np.sin(x[..., 2]), w], axis=-1)


def step_exact(pose: ArrayLike, v_r: ArrayLike, v_l: ArrayLike, dt: float, L: float) -> np.ndarray:
    """Exact pose after ``dt`` with wheel speeds held constant (a circular arc, a line when w = 0).

    With ``theta = w dt`` and ``s = sin(theta/2) / (theta/2)`` (s = 1 at theta = 0):

        x' = x + v dt s cos(alpha + theta/2),   y' = y + v dt s sin(alpha + theta/2),
        alpha' = wrap(alpha + theta).

    This is the closed-form arc ``x' = x + (v/w)(sin(alpha + theta) - sin alpha)``, ... rewritten with
    the half-angle identities, so it has no 0/0 and no cancellation near w = 0 (``np.sinc`` is exact
    at 0 and accurate to rounding for tiny theta).

    Args:
        pose: (N, 3) [mm, mm, rad].
        v_r: right wheel speed (N,) or scalar [mm/s], used as given (saturate first).
        v_l: left wheel speed (N,) or scalar [mm/s].
        dt: time step [s].
        L: wheel base [mm].

    Returns:
        (N, 3) new poses [mm, mm, rad], heading in (-pi, pi].
    """
    return advance(pose, *arc(v_r, v_l, dt, L))


def arc(v_r: ArrayLike, v_l: ArrayLike, dt: float, L: float) -> tuple[np.ndarray, np.ndarray]:
    """The pose-independent part of `step_exact`: ``(chord, theta) = (v dt s, w dt)``, the same for every step
    of a period with the same wheel speeds (the simulator computes it once a period)."""
    v, w = wheel_to_unicycle(v_r, v_l, L)
    theta = w * dt
    return v * dt * np.sinc(theta / (2.0 * np.pi)), theta  # np.sinc(x) = sin(pi x) / (pi x)


def advance(pose: ArrayLike, chord: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """`step_exact` from its `arc`: ``x' = x + chord cos(alpha + theta/2)``, ... (the same operations)."""
    pose = np.asarray(pose, dtype=float)
    mid = pose[..., 2] + 0.5 * theta
    return np.stack(
        [pose[..., 0] + chord * np.cos(mid), pose[..., 1] + chord * np.sin(mid), wrap(pose[..., 2] + theta)],
        axis=-1,
    )
