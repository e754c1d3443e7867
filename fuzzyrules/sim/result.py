"""The outcome of a batch simulation: logged signals (python-control TimeResponseData style) and metrics."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

MODES = ("attract", "avoid", "track", "approach", "done", "collided", "timeout", "follow")
"""Mode names by code; attract, avoid and follow (the robust stack's escape) are reactive, track and approach
deliberative. Follow came last so that the other codes stay."""
ATTRACT, AVOID, TRACK, APPROACH, DONE, COLLIDED, TIMEOUT, FOLLOW = range(8)
TERMINAL = (DONE, COLLIDED, TIMEOUT)


@dataclass(frozen=True, eq=False)
class SimResult:
    """Signals logged at every controller tick for N robots, and per-robot metrics.

    Attributes:
        t: (T,) tick times [s].
        pose: (T, N, 3) robot pose at the tick [mm, mm, rad].
        wheels: (T, N, 2) commanded wheel speeds (VR, VL) over the following period [mm/s].
        mode: (T, N) mode codes (`MODES`).
        target: (T, N, 3) true target pose [mm, mm, rad].
        sensors: (T, N, 8) IR distance estimates the controllers saw [mm].
        active: (T, N) bool, the robot was still running at that tick.
        outcome: (N,) final mode code: done, collided or timeout.
        metrics: one dict per robot (see `fuzzyrules.sim.metrics`).
        names: (N,) scenario names; seeds: (N,) seeds; kind: "t1" or "it2".
        target_paths: (N,) arrays (P, 2) of the whole target path, for plots.
        t_end: (N,) time of success or collision, else of the last tick [s].
    """

    t: np.ndarray
    pose: np.ndarray
    wheels: np.ndarray
    mode: np.ndarray
    target: np.ndarray
    sensors: np.ndarray
    active: np.ndarray
    outcome: np.ndarray
    metrics: list[dict]
    names: tuple[str, ...]
    seeds: np.ndarray
    kind: str
    target_paths: tuple[np.ndarray, ...] = field(default=())
    t_end: np.ndarray | None = None

    @property
    def n(self) -> int:
        """Number of robots."""
        return self.pose.shape[1]


    def robot(self, i: int) -> dict[str, np.ndarray]:
        """The logged signals of robot i, cut at its last active tick (for CSV and plots).

        A robot that collided gets one row more: the pose of the collision at its time (`t_end`), mode
        `collided`, wheels 0 (the row before holds the command that drove it in).
        """
        last = int(np.nonzero(self.active[:, i])[0].max()) + 1 if self.active[:, i].any() else 1
        out = {
            "t": self.t[:last], "pose": self.pose[:last, i], "wheels": self.wheels[:last, i],
            "mode": self.mode[:last, i], "target": self.target[:last, i], "sensors": self.sensors[:last, i],
        }
        if int(self.outcome[i]) == COLLIDED and last < len(self.t):
            t_hit = self.t[last] if self.t_end is None else self.t_end[i]
            hit = {"t": t_hit, "pose": self.pose[last, i], "wheels": np.zeros(2), "mode": COLLIDED,
                   "target": self.target[last, i], "sensors": self.sensors[last, i]}
            out = {key: np.concatenate([value, np.asarray([hit[key]], dtype=value.dtype)]) for key, value in out.items()}
        return out
