"""Sliding-mode trajectory tracking (paper eqs. 16-22, with the PAPER-NOTES 3.2 corrections), batch-first.

Tracking error in the robot frame (eq. 16), robot pose (x, y, alpha), reference (x_r, y_r, alpha_r):

    x_e =  cos(alpha) (x_r - x) + sin(alpha) (y_r - y)        (mm, ahead of the robot)
    y_e = -sin(alpha) (x_r - x) + cos(alpha) (y_r - y)        (mm, to its left)
    alpha_e = wrap(alpha_r - alpha)                            (rad, in (-pi, pi])

Surfaces (eq. 20), with the hidden gain k0 made explicit (PAPER-NOTES 3.2 item 5):

    s1 = x_e,   s2 = alpha_e + gamma,   gamma = arctan(k0 v_r y_e)

Control (eq. 22; w first, because v depends on it), sat(z) = clip(z, -1, 1):

    w = w_r + dgamma/dv_r dv_r + dgamma/dy_e v_r sin(alpha_e) + k2 sat(s2 / phi2)
    v = y_e w + v_r cos(alpha_e) + k1 sat(s1 / phi1)

    dgamma/dv_r = k0 y_e / (1 + (k0 v_r y_e)^2),   dgamma/dy_e = k0 v_r / (1 + (k0 v_r y_e)^2)

With `exact_w`, w is divided by max(1 + x_e dgamma/dy_e, w_floor): the exact solution of eq. 21, which the
paper drops (valid once x_e = 0). On s2 = 0, V = y_e^2 / 2 (eq. 18) has dV/dt = -v_r y_e sin(gamma) <= 0 when
x_e = 0 and v_r >= 0. On the manifold (s1 = s2 = 0) |dy_e/dt| = v_r |sin gamma| < v_r: a robot that reaches it
with a large lateral offset needs at least |y_e| / v_r to close it, so the gains must close the range first.

The caller maps (v, w) to wheels and must saturate them by scaling both together (curvature kept,
`fuzzyrules.robot.kinematics.saturate_wheels`): the commands exceed the wheel limit on purpose while far from
the target, which makes the robot drive at the target before it turns. Clipping each wheel separately
breaks the law (the robot runs away, with these gains and with the PAPER-NOTES ones alike).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fuzzyrules.robot.kinematics import wrap
from fuzzyrules.control.reference import Reference


@dataclass(frozen=True)
class SlidingModeParams:
    """Gains of eq. 22: gamma = arctan(k0 v_r y_e).

    Attributes:
        k0: gain inside the arctan (s/mm^2); the paper's literal formula is k0 = 1 in mm.
        k1: longitudinal reaching speed (mm/s); phi1: boundary layer of s1 (mm).
        k2: heading reaching rate (rad/s); phi2: boundary layer of s2 (rad).
        exact_w: divide w by max(1 + x_e dgamma/dy_e, w_floor) (PAPER-NOTES 3.2 item 4).
        w_floor: lower bound of that divisor (dimensionless).
        wrap_s2: wrap s2 to (-pi, pi] (it is an angle: the robot turns the short way to the desired
            heading alpha_r + gamma; the manifold s2 = 0 is unchanged). False = the paper's literal sum,
            which lies in (-3 pi / 2, 3 pi / 2) and can turn the long way.

    Defaults (`GAINS_50MS`, controller period Tc = 50 ms; `GAINS_20MS` only raises k0 to 0.04): the
    boundary layers are wide, so near the manifold the law is linear with rates k1/phi1 = 10 /s and
    k2/phi2 = 5 /s (k1 Tc / phi1 = 0.5, k2 Tc / phi2 = 0.25 at 50 ms); k1 and k2 lie above what the wheels
    (+-100 mm/s) can give, which only matters through the curvature-keeping wheel scaling. k0 = 0.05 chatters
    at 50 ms. Measured on the S13 circle and the S15 sine after a capture at 80 mm, heading at the target
    +-0.5 rad: error < 5 mm after a median 1.2 s, at worst 4 s (circle) / 3 s (sine), then ~0.01 mm. The
    PAPER-NOTES 5 gains (k1 = 50, phi1 = 5, k2 = 2, phi2 = 0.2) need up to 6.4 s.
    """

    k0: float = 0.02
    k1: float = 400.0
    phi1: float = 40.0
    k2: float = 8.0
    phi2: float = 1.6
    exact_w: bool = False
    w_floor: float = 0.2
    wrap_s2: bool = False


GAINS_50MS = SlidingModeParams()
GAINS_20MS = SlidingModeParams(k0=0.04)


def sat(z) -> np.ndarray:
    """Unit saturation clip(z, -1, 1): the boundary-layer replacement of sign(z)."""
    return np.clip(z, -1.0, 1.0)


def tracking_error(pose: np.ndarray, ref: Reference) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eq. 16: (x_e, y_e, alpha_e), each (N,), from pose (N, 3) = (x mm, y mm, alpha rad)."""
    pose = np.asarray(pose, float)
    c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
    dx, dy = ref.x - pose[:, 0], ref.y - pose[:, 1]
    return c * dx + s * dy, -s * dx + c * dy, wrap(ref.alpha - pose[:, 2])


def sliding_surface(
    x_e: np.ndarray, y_e: np.ndarray, alpha_e: np.ndarray, v_r: np.ndarray, k0: float, wrap_s2: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 20: s1 = x_e (mm), s2 = alpha_e + arctan(k0 v_r y_e) (rad, wrapped if `wrap_s2`); all (N,)."""
    s2 = alpha_e + np.arctan(k0 * v_r * y_e)
    return np.asarray(x_e, float), wrap(s2) if wrap_s2 else s2


def control(
    pose: np.ndarray, ref: Reference, params: SlidingModeParams = GAINS_50MS
) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 22: (v mm/s, w rad/s), each (N,), for poses (N, 3) tracking `ref` (fields (N,))."""
    x_e, y_e, alpha_e = tracking_error(pose, ref)
    s1, s2 = sliding_surface(x_e, y_e, alpha_e, ref.v_r, params.k0, params.wrap_s2)
    z = params.k0 * ref.v_r * y_e
    den = 1.0 + z * z
    dg_dv = params.k0 * y_e / den
    dg_dy = params.k0 * ref.v_r / den
    w = ref.w_r + dg_dv * ref.dv_r + dg_dy * ref.v_r * np.sin(alpha_e) + params.k2 * sat(s2 / params.phi2)
    if params.exact_w:
        w = w / np.maximum(1.0 + x_e * dg_dy, params.w_floor)
    v = y_e * w + ref.v_r * np.cos(alpha_e) + params.k1 * sat(s1 / params.phi1)
    return v, w
