"""Where an output universe [lo, hi] is sampled for the integral defuzzifiers (P points, dx = (hi - lo) / P).

- `midpoint` (fuzzylite): x_i = lo + (i + 1/2) dx, i = 0 .. P-1 (the midpoint rectangle rule);
- `inclusive` (MATLAB evalfis): linspace(lo, hi, P), both ends included;
- `left` (jFuzzyLogic): x_i = lo + i dx, i = 0 .. P-1 (left rectangle rule).
"""

from __future__ import annotations

import numpy as np


def sample_points(lo: float, hi: float, resolution: int, sampling: str) -> np.ndarray:
    """The (resolution,) sample points of [lo, hi] by `sampling` (see the module docstring)."""
    if sampling == "inclusive":
        return np.linspace(lo, hi, resolution)
    dx = (hi - lo) / resolution
    offset = 0.0 if sampling == "left" else 0.5
    return lo + (np.arange(resolution) + offset) * dx
