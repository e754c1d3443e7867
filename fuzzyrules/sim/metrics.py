"""Per-robot metrics of a simulation (PAPER-NOTES 4.1), computed from the logged signals."""

from __future__ import annotations

import numpy as np

from fuzzyrules.sim.result import APPROACH, ATTRACT, AVOID, COLLIDED, DONE, FOLLOW, MODES, TIMEOUT, TRACK, SimResult

SETTLE = 5.0
"""Seconds after entering the sliding mode from which the tracking error must stay small (the acceptance: < 5 mm)."""
CAPTURE_RADIUS = 10.0
"""mm: the target counts as caught when the robot stays this close to it ..."""
CAPTURE_DWELL = 1.0
"""... for this many seconds (or until the run succeeds at the final point). Entering the sliding mode alone is
not a capture: a robot slower than its target enters it and then trails behind."""


def capture_time(t: np.ndarray, error: np.ndarray, succeeded: bool, radius: float = CAPTURE_RADIUS,
                 dwell: float = CAPTURE_DWELL) -> float | None:
    """First tick t_c with error < radius at every tick of [t_c, t_c + dwell], None if there is none.

    The window may run past the last tick only when the run succeeded (the robot stopped on the final point).
    """
    close = error < radius
    after = np.concatenate([np.flatnonzero(~close), [len(t)]])  # first tick that is not close, from each tick
    first_far = after[np.searchsorted(after, np.arange(len(t)))]
    end = np.where(first_far < len(t), t[np.minimum(first_far, len(t) - 1)], np.inf if succeeded else t[-1])
    ok = close & (end - t >= dwell - 1e-9)
    return float(t[np.argmax(ok)]) if ok.any() else None


def _nan(x) -> float | None:
    return None if x is None or not np.isfinite(x) else float(x)


def compute_metrics(result: SimResult, path: np.ndarray, min_clearance: np.ndarray, finished_at: np.ndarray,
                    target_stops: np.ndarray, epsilon: float) -> list[dict]:
    """One JSON-ready dict per robot.

    `time_to_track` is the first entry into the sliding mode, `time_to_capture` the start of the first
    `CAPTURE_DWELL` seconds spent within `CAPTURE_RADIUS` of the true target (`capture_time`); the minimum
    clearance includes the start pose.

    Args:
        result: the logged signals.
        path: (N, 2) distance driven in the reactive and the deliberative modes [mm] (integral of |v| dt).
        min_clearance: (N,) smallest gap between the robot's body and any obstacle or wall [mm].
        finished_at: (N,) time of success or collision [s], nan otherwise.
        target_stops: (N,) time at which each target reaches its final point [s].
        epsilon: success radius [mm].
    """
    out = []
    for i in range(result.n):
        r = result.robot(i)
        t, mode, pose, target = r["t"], r["mode"], r["pose"], r["target"]
        final = int(result.outcome[i])
        tracking = mode == TRACK
        deliberative = np.isin(mode, (TRACK, APPROACH))
        track_time = float(t[np.argmax(deliberative)]) if deliberative.any() else None
        error = np.hypot(pose[:, 0] - target[:, 0], pose[:, 1] - target[:, 1])
        caught = capture_time(t, error, final == DONE)
        settled = tracking & (t >= (track_time or 0.0) + SETTLE) if track_time is not None else tracking & False
        running = mode[np.isin(mode, (ATTRACT, AVOID, TRACK, APPROACH, FOLLOW))]
        out.append({
            "scenario": result.names[i],
            "seed": int(result.seeds[i]),
            "type": result.kind,
            "outcome": MODES[final],
            "success": final == DONE,
            "collision": final == COLLIDED,
            "timeout": final == TIMEOUT,
            "path_total": float(path[i].sum()),
            "path_reactive": float(path[i, 0]),
            "path_deliberative": float(path[i, 1]),
            "time_to_track": track_time,
            "time_to_capture": caught,
            "captured_while_moving": caught is not None and caught < float(target_stops[i]),
            "capture_radius": CAPTURE_RADIUS,
            "capture_dwell": CAPTURE_DWELL,
            "time_to_finish": _nan(finished_at[i]) if final == DONE else None,
            "time_of_collision": _nan(finished_at[i]) if final == COLLIDED else None,
            "min_clearance": _nan(min_clearance[i]),
            "tracking_rmse": float(np.sqrt(np.mean(error[tracking] ** 2))) if tracking.any() else None,
            "tracking_error_after_settle": float(error[settled].max()) if settled.any() else None,
            "mode_switches": int(np.count_nonzero(np.diff(running))) if running.size else 0,
            "final_distance": float(np.hypot(*(pose[-1, :2] - target[-1, :2]))),
            "epsilon": epsilon,
        })
    return out


UNITS = {"path_total": "mm", "path_reactive": "mm", "path_deliberative": "mm", "time_to_track": "s",
         "time_to_capture": "s", "capture_radius": "mm", "capture_dwell": "s", "time_to_finish": "s",
         "time_of_collision": "s", "min_clearance": "mm", "tracking_rmse": "mm", "tracking_error_after_settle": "mm",
         "final_distance": "mm", "epsilon": "mm", "mode_switches": "count", "seed": "count"}
"""The unit of each numeric metric (metrics.json states them; the rest are names and booleans)."""
