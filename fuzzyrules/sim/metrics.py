"""Per-robot metrics of a simulation (PAPER-NOTES 4.1), computed from the logged signals."""

from __future__ import annotations

import numpy as np

from fuzzyrules.sim.result import APPROACH, AVOID, ATTRACT, COLLIDED, DONE, MODES, TIMEOUT, TRACK, SimResult

SETTLE = 5.0
"""Seconds after capture from which the tracking error must stay small (the acceptance: < 5 mm)."""


def _nan(x) -> float | None:
    return None if x is None or not np.isfinite(x) else float(x)


def compute_metrics(result: SimResult, path: np.ndarray, min_clearance: np.ndarray, finished_at: np.ndarray,
                    target_stops: np.ndarray, epsilon: float) -> list[dict]:
    """One JSON-ready dict per robot.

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
        captured = np.isin(mode, (TRACK, APPROACH))
        capture_time = float(t[np.argmax(captured)]) if captured.any() else None
        error = np.hypot(pose[:, 0] - target[:, 0], pose[:, 1] - target[:, 1])
        settled = tracking & (t >= (capture_time or 0.0) + SETTLE) if capture_time is not None else tracking & False
        running = mode[np.isin(mode, (ATTRACT, AVOID, TRACK, APPROACH))]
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
            "time_to_capture": capture_time,
            "captured_while_moving": capture_time is not None and capture_time < float(target_stops[i]),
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
