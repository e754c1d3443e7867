"""The robust navigation stack (issue 14): what the `robust` preset adds to the paper's loop.

* **Near-range sensing.** The IR response saturates only at contact (d0 = -0.8 mm: raw 1023 at 1 mm) and the
  estimates are clipped to [0, 60] mm instead of [5, 60], so touching and 12 mm away no longer read the same.
  Each sensor is a cone of at least +/-30 degrees cast with 5 rays: with +/-15 degrees the corner of a
  passage narrower than the body fell between the front and the diagonal cones until it touched.
* **A safety governor** on every mode's command. Each sensor j at body position o_j reads d_j; the obstacle
  lies on the sensor's cone at that distance, p = o_j + d_j u for u one of 5 directions across the cone. For a
  translation along the heading (body x axis) the body of radius R, grown by MARGIN_j, first meets p after

      s(p) = p_x - sqrt((R + MARGIN_j)^2 - p_y^2)   when |p_y| < R + MARGIN_j and p_x > 0 (else never),

  and the free distance ahead is F = min over the front and side sensors (0-5) and their cone directions of
  s(p) - STOP_j; behind, B likewise from the back pair (6, 7) with x mirrored. The governor keeps the turn
  rate w of the command and bounds its speed v so that one controller period never uses more than a fraction
  of it:

      -min(GAIN B / Tc, V_BACK) <= v <= GAIN F / Tc       (v = 0 when a bound is negative).

  A command that also turns (w != 0) moves the body along an arc, not along the heading: over one period
  the heading turns by D = w Tc and the body's displacement is the chord at D / 2 from the heading, the arc
  bulging at most s |D| / 8 beside it (s its length). So F is also taken along the chord (the same rule with
  the seen points rotated by -D / 2: `free_along`) and B along the chord reversed, at pi + D / 2; the bulge
  lies within the GAIN margin while |D| < 8 (1 - GAIN). Without it a turn swept the body sideways into an
  obstacle 1-3 mm beside it that the heading's free distance ignored.
  A disc that turns in place sweeps no new area, so a blocked robot still turns. Only avoidance reverses, and
  slowly: the ring barely sees the rear quarters (120-150 degrees), and the tracking and approach laws, which
  reverse toward a target behind, tore into obstacles there; they turn in place or wait instead.
* **Hand-back.** Tracking and final approach return to avoidance when the front is blocked (F < D_BLOCK) and
  the target lies beyond the obstacle, and avoidance returns to tracking (not to attraction) when the target
  is still within the capture distance.
* **Dwell.** Avoidance lasts at least `DWELL` s once entered (against mode chatter).
* **A free way.** An obstacle is no reason to avoid while the way toward the target is free: it lies within
  90 degrees of the heading and the body could translate toward it by min(WAY, d) (`free_along` at the
  target's bearing), unless a front or side sensor read below the escape's NEAR within its HUG s (hugging an
  obstacle, where a box corner between the cones' rays reads several mm too far). Attraction starts (or goes
  on) beside a wall or disc instead of avoidance following the boundary away from the target; the governor
  bounds its command as any other.
* **A target filter** for the sliding mode: x^_k = p_k + a (z_k - p_k), with the prediction
  p_k = x^_{k-1} + v_ref Tc from the reference velocity, so a constant motion has no lag.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from fuzzyrules.robot.sensors import SensorModel

D0, D_MIN = -0.8, 0.0  # mm: the near-range response
APERTURE, RAYS = np.radians(30.0), 5  # at least this wide a cone, this many rays (no blind wedge between cones)
# Per sensor 0..7: the body is grown by MARGIN for the governor, which stops a translation STOP short of the
# first obstacle point. A ray hit is only one point of an obstacle whose nearest part may lie between the rays:
# 3 / 4 mm for the diagonal and front cones (1 / 2 mm let a disc at 56 degrees through); the side cones see
# what the body passes at a grazing angle: 3 / 4 mm there stalled the robot beside a wall 5 mm away, 1 / 1 mm
# let T1 slide into discs at -88 degrees (5 of 1,020 layouts), 2 / 1.5 mm neither, over 240 layouts.
MARGIN = np.array([2.0, 3.0, 3.0, 3.0, 3.0, 2.0, 2.0, 2.0])
STOP = np.array([1.5, 4.0, 4.0, 4.0, 4.0, 1.5, 2.0, 2.0])
GAIN = 0.5  # of the free distance used per controller period
V_BACK = 20.0  # mm/s: the fastest reverse, and only avoidance reverses (the ring is nearly blind at 120-150 deg)
D_BLOCK = 15.0  # mm: tracking hands back to avoidance when the free distance ahead is below
DWELL = 0.5  # s: shortest avoidance episode
WAY = 40.0  # mm: the free translation toward the target that makes an obstacle beside the way no reason to avoid
# (25 and 60 mm were worse on clutter_30, 60 by 4 layouts of 41); 0 turns the rule off
FILTER = 0.1  # weight of a new target measurement
RULES = "avoidance_robust.rules"


def sensor_model(model: SensorModel) -> SensorModel:
    """The scenario's sensor model with the near-range response and cones of at least +/-30 degrees."""
    return replace(model, d0=D0, d_min=D_MIN, aperture=max(model.aperture, APERTURE), n_rays=max(model.n_rays, RAYS))


def _cone(model: SensorModel) -> tuple[np.ndarray, np.ndarray]:
    """Sensor origins (8, 2) on the body and directions (8, K, 2) of the cone's axis and edges, body frame."""
    origin = model.radius * np.stack([np.cos(model.mount), np.sin(model.mount)], axis=-1)
    spread = np.linspace(-model.aperture, model.aperture, 5)
    angle = model.pointing[:, None] + spread[None, :]
    return origin, np.stack([np.cos(angle), np.sin(angle)], axis=-1)


def free_distance(estimate: np.ndarray, model: SensorModel, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """(ahead, behind), each (N,) [mm]: how far the body may translate along +/- its heading (module docstring)."""
    origin, direction = _cone(model)
    p = origin[None, :, None, :] + estimate[:, :, None, None] * direction[None]  # (N, 8, K, 2)
    seen = estimate < model.d_max - 1e-9  # a sensor at its far limit saw nothing

    def along(px, py, sensors):
        reach = (radius + MARGIN[sensors])[None, :, None]
        inside = (np.abs(py) < reach) & (px > 0) & seen[:, sensors, None]
        s = px - np.sqrt(np.maximum(reach * reach - py * py, 0.0)) - STOP[sensors][None, :, None]
        return np.where(inside, s, np.inf).min(axis=(1, 2))

    front, back = slice(0, 6), slice(6, 8)
    ahead = along(p[:, front, :, 0], p[:, front, :, 1], front)
    behind = along(-p[:, back, :, 0], p[:, back, :, 1], back)
    return ahead, behind


def free_along(estimate: np.ndarray, model: SensorModel, radius: float, angle: np.ndarray) -> np.ndarray:
    """(N,) [mm]: how far the body may translate along body angle `angle` (N,), by `free_distance`'s rule on
    the points the cones of all eight sensors saw, rotated by -angle."""
    origin, direction = _cone(model)
    p = origin[None, :, None, :] + estimate[:, :, None, None] * direction[None]  # (N, 8, K, 2)
    c, s = np.cos(angle)[:, None, None], np.sin(angle)[:, None, None]
    px, py = c * p[..., 0] + s * p[..., 1], -s * p[..., 0] + c * p[..., 1]
    seen = (estimate < model.d_max - 1e-9)[:, :, None]
    reach = (radius + MARGIN)[None, :, None]
    inside = (np.abs(py) < reach) & (px > 0) & seen
    gap = px - np.sqrt(np.maximum(reach * reach - py * py, 0.0)) - STOP[None, :, None]
    return np.where(inside, gap, np.inf).min(axis=(1, 2))


def govern(v_r, v_l, ahead, behind, reverse, period: float, wheel_base: float, along=None):
    """Wheel speeds with the forward / backward speed bounded by the free distances, turn rate kept.

    `reverse` (N,) bool: the robots allowed to back up (at most `V_BACK`); the others turn in place instead.
    `along(angle)`, when given, is the free translation along body angle `angle` (N,) (`free_along` on this
    tick's readings): the bounds then also hold along the chord of the arc a turning command drives.
    """
    v, w = (v_r + v_l) / 2, (v_r - v_l) / wheel_base
    if along is not None:
        half = w * period / 2
        turning = half != 0
        if turning.any():
            ahead = np.where(turning, np.minimum(ahead, along(half)), ahead)
            behind = np.where(turning & reverse & (v < 0), np.minimum(behind, along(np.pi + half)), behind)
    top = np.maximum(GAIN * ahead / period, 0.0)
    bottom = -np.where(reverse, np.clip(GAIN * behind / period, 0.0, V_BACK), 0.0)
    v = np.clip(v, bottom, top)
    return v + w * wheel_base / 2, v - w * wheel_base / 2


def filter_target(previous: np.ndarray | None, measured: np.ndarray, velocity: np.ndarray, period: float):
    """x^_k = p_k + FILTER (z_k - p_k), p_k = x^_{k-1} + v_ref Tc; the first estimate is the measurement."""
    if previous is None:
        return measured
    predicted = previous + velocity * period
    return predicted + FILTER * (measured - predicted)
