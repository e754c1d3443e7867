"""Final approach to a stopped target: a go-to-point law (PAPER-NOTES 5.1), batch-first.

Once the target has stopped at its final point, the tracking law can no longer reduce the lateral
error (it needs v_r != 0, PAPER-NOTES 3.2 item 3), so the robot drives to the point instead. For poses
(x, y, alpha) and goals (x_g, y_g), units mm, s, rad:

    rho   = |(x_g - x, y_g - y)|                            (mm)
    alpha = wrap(atan2(y_g - y, x_g - x) - heading)          (rad, in (-pi, pi])
    v     = min(k_rho rho, v_max) cos(alpha)                 (mm/s; negative = reverse toward a goal behind)
    w     = k_alpha alpha                                    (rad/s)

The robot is done when rho < eps; done robots get v = w = 0. Like the tracking law, this ignores
obstacles; the caller maps (v, w) to wheels and saturates them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fuzzyrules.robot.kinematics import wrap


@dataclass(frozen=True)
class ApproachParams:
    """Gains of the go-to-point law.

    Attributes:
        k_rho: distance gain (1/s).
        v_max: forward speed limit (mm/s).
        k_alpha: bearing gain (1/s).
        eps: success radius (mm): done when rho < eps.
    """

    k_rho: float = 1.0
    v_max: float = 40.0
    k_alpha: float = 3.0
    eps: float = 5.0


def polar_error(pose: np.ndarray, goal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rho mm, alpha rad), each (N,), of goals (N, 2) seen from poses (N, 3)."""
    pose, goal = np.asarray(pose, float), np.asarray(goal, float)
    dx, dy = goal[:, 0] - pose[:, 0], goal[:, 1] - pose[:, 1]
    return np.hypot(dx, dy), wrap(np.arctan2(dy, dx) - pose[:, 2])


def done(pose: np.ndarray, goal: np.ndarray, params: ApproachParams = ApproachParams()) -> np.ndarray:
    """(N,) bool: rho < eps."""
    return polar_error(pose, goal)[0] < params.eps


def control(
    pose: np.ndarray, goal: np.ndarray, params: ApproachParams = ApproachParams()
) -> tuple[np.ndarray, np.ndarray]:
    """(v mm/s, w rad/s), each (N,), driving poses (N, 3) to goals (N, 2); zero where done."""
    rho, alpha = polar_error(pose, goal)
    moving = rho >= params.eps
    v = np.minimum(params.k_rho * rho, params.v_max) * np.cos(alpha)
    w = params.k_alpha * alpha
    return np.where(moving, v, 0.0), np.where(moving, w, 0.0)
