"""An animated GIF of one closed-loop run: the robot body and heading, the target, the trail coloured by mode."""

from __future__ import annotations

import math
import os
import tempfile
from contextlib import suppress
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle

from fuzzyrules.plot.animation import write_gif
from fuzzyrules.plot.scene import (
    MODE_COLORS, OTHER_COLOR, PATH_WIDTH, RUNNING, TARGET_COLOR, Run, axes_size, color_of, draw_world, limits,
    setup_axes,
)
from fuzzyrules.sim.result import FOLLOW, MODES, SimResult

if TYPE_CHECKING:  # annotations only: drawing needs no scenario model (a figure process imports this)
    from fuzzyrules.sim.scenario import Scenario

GIF_BOX, GIF_DPI = (4.6, 3.8), 80
"""Inches: the largest data area of a GIF frame; its resolution."""
GIF_MAX_FRAMES = 300


def gif_frames(length: int, every: int, max_frames: int = GIF_MAX_FRAMES) -> np.ndarray:
    """Tick indices of the frames: every `every`-th tick (more when needed to stay within `max_frames`),
    always including the last tick."""
    if length < 1:
        return np.zeros(0, dtype=int)
    step = max(int(every), math.ceil(length / max(1, max_frames - 1)))
    frames = np.arange(0, length, step)
    if frames[-1] != length - 1:
        frames = np.append(frames, length - 1)
    return frames


def save_gif(result: SimResult, scenario: Scenario, index: int, path, *, fps: float = 20,
             every: int = 2, progress=None) -> Path:
    """Animate robot `index`: its body and heading, the target, and the trail coloured by mode.

    One frame every `every` controller ticks (subsampled further to at most `GIF_MAX_FRAMES` frames), played
    at `fps` frames per second, drawn by blitting (`fuzzyrules.plot.animation`) to a temporary file beside
    `path` and then renamed over it: `path` is either the complete GIF or untouched, never partial.
    `progress` is called with (frames done, frames).

    Returns:
        `path` as a Path.

    Raises:
        IndexError: `index` is not a robot of `result`.
        ValueError: `fps` <= 0 or `every` < 1.
    """
    if not (fps > 0 and math.isfinite(fps)):
        raise ValueError(f"fps must be a positive number, got {fps}")
    if int(every) != every or every < 1:
        raise ValueError(f"every must be an integer >= 1, got {every}")
    path = Path(path)
    run = Run(result, index)
    frames = gif_frames(len(run.t), int(every))
    radius = scenario.robot.radius

    xlim, ylim = limits([run], scenario)
    w, h = axes_size(xlim, ylim, *GIF_BOX)
    fig = Figure(figsize=(w + 0.8, h + 1.2), dpi=GIF_DPI, layout="constrained")
    ax = fig.add_subplot()
    draw_world(ax, scenario)
    tp = run.target_path
    ax.plot(tp[:, 0], tp[:, 1], linestyle=(0, (5, 3)), color=TARGET_COLOR, linewidth=1.0, alpha=0.6, zorder=2)
    ax.plot(*tp[-1], marker="s", markersize=9, markerfacecolor="none", markeredgecolor=TARGET_COLOR, zorder=2)
    setup_axes(ax, xlim, ylim)
    ax.set_title(f"{scenario.name}: {run.kind.upper()}-FLS", fontsize=10)
    modes = [Line2D([], [], color=MODE_COLORS[m], linewidth=PATH_WIDTH, label=MODES[m]) for m in RUNNING
             if m != FOLLOW or FOLLOW in run.mode]
    fig.legend(handles=modes, loc="outside lower center", ncols=4, fontsize=8, frameon=False)

    trail = LineCollection([], linewidths=2.0, capstyle="round", zorder=3)
    ax.add_collection(trail, autolim=False)
    body = Circle((0, 0), radius, facecolor=to_rgba(OTHER_COLOR, 0.2), edgecolor=OTHER_COLOR, linewidth=1.5,
                  zorder=5)
    ax.add_patch(body)
    (heading,) = ax.plot([], [], color="black", linewidth=1.5, zorder=6)
    (target,) = ax.plot([], [], marker="o", markersize=6, color=TARGET_COLOR, linestyle="none", zorder=6)
    clock = ax.text(0.02, 0.98, "", transform=ax.transAxes, ha="left", va="top", fontsize=8.5,
                    family="monospace", zorder=9,
                    bbox=dict(boxstyle="round,pad=0.3", facecolor="white", edgecolor="0.7", alpha=0.9))
    segments = np.stack([run.pose[:-1, :2], run.pose[1:, :2]], axis=1)
    colors = np.array([to_rgba(color_of(m)) for m in run.mode[:-1]]).reshape(-1, 4)

    def grow(previous: int, k: int) -> list:
        """The trail's segments since the last frame, drawn into the background once."""
        if k <= previous:
            return []
        trail.set_segments(segments[previous:k])
        trail.set_color(colors[previous:k])
        return [trail]

    def draw(k: int) -> None:
        x, y, th = run.pose[k]
        mode = int(run.mode[k])
        color = color_of(mode if mode in RUNNING else run.mode[k - 1] if k else mode)
        body.set_center((x, y))
        body.set_edgecolor(color)
        body.set_facecolor(to_rgba(color, 0.2))
        heading.set_data([x, x + radius * math.cos(th)], [y, y + radius * math.sin(th)])
        target.set_data([run.target[k, 0]], [run.target[k, 1]])
        clock.set_text(f"t = {run.t[k]:6.2f} s\n{MODES[mode]}")

    draw(0)
    fig.draw_without_rendering()  # settle the constrained layout once, then freeze it for every frame
    fig.set_layout_engine("none")

    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".gif", dir=path.parent)
    os.close(fd)
    try:
        write_gif(fig, tmp, frames, draw, [body, heading, target, clock], grow=grow, fps=fps, progress=progress)
        os.replace(tmp, path)
    except BaseException:
        with suppress(OSError):
            os.unlink(tmp)
        raise
    return path
