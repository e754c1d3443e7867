"""The reference a controller tracks: the target's pose and motion at one instant (the simulator's targets
produce it; `sliding_mode` and `approach` consume it)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Reference:
    """Reference signals of N targets at one instant; every field is an (N,) array.

    x, y (mm); alpha = heading alpha_r (rad); v_r (mm/s), w_r (rad/s), dv_r (mm/s^2); stopped (bool, past the
    final point); xdot, ydot (mm/s).
    """

    x: np.ndarray
    y: np.ndarray
    alpha: np.ndarray
    v_r: np.ndarray
    w_r: np.ndarray
    dv_r: np.ndarray
    stopped: np.ndarray
    xdot: np.ndarray
    ydot: np.ndarray
