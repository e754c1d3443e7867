"""Trajectory figures of closed-loop runs (the paper's Figs. 13-15) and an animated GIF of one run.

    r = simulate([s], [0], Options(kind="t1"))
    fig = trajectory_figure(r, s, snapshots=4)          # one run: path coloured by mode, switches, bodies
    fig = comparison_figure([r1, r2], s, ["T1", "IT2"])   # panels side by side, shared limits
    save_gif(r, s, 0, "run.gif")                         # robot body, heading, target and trail

Figures are built with `matplotlib.figure.Figure` directly (no pyplot, no backend selection): the library
draws and returns them, the caller saves them. The robot path is a `LineCollection` with one segment per
controller period, segment k (pose k to pose k+1) coloured by the mode that commanded it, so the colour
changes exactly at the pose where a switch happened.

Artists carry gids: `obstacle` (one patch per disc, rectangle and polygon), `arena`, `target-path`,
`target-start`, `target-final`, `robot-path` (the LineCollection), `switches` (one marker per mode change
between running modes), `capture` (the reactive -> deliberative switches), `release` (deliberative ->
reactive), `robot-start`, `robot-end`, `body:start`, `body:capture`, `body:end`, `body:snapshot`,
`target:snapshot`, `link:snapshot`, `metrics` (the text box).
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Sequence
from contextlib import suppress
from pathlib import Path

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Polygon, Rectangle
from matplotlib.transforms import offset_copy

from fuzzyrules.plot.animation import write_gif
from fuzzyrules.sim.result import APPROACH, ATTRACT, AVOID, COLLIDED, MODES, TRACK, SimResult
from fuzzyrules.sim.scenario import Scenario

__all__ = ["GIF_MAX_FRAMES", "MODE_COLORS", "RUNNING", "comparison_figure", "gif_frames", "legend_handles",
           "mode_segments", "save_gif", "trajectory_figure"]

RUNNING = (ATTRACT, AVOID, TRACK, APPROACH)
"""The modes a robot drives in (the others are terminal)."""
MODE_COLORS = {ATTRACT: "#1f77b4", AVOID: "#d62728", TRACK: "#2ca02c", APPROACH: "#9467bd"}
"""Colour of the robot path in each running mode: blue, red, green, purple."""
OTHER_COLOR = "0.5"
REACTIVE, DELIBERATIVE = (ATTRACT, AVOID), (TRACK, APPROACH)
OBSTACLE_FACE, OBSTACLE_EDGE, WALL = "0.72", "0.35", "0.25"
TARGET_COLOR = "0.1"
CAPTURE_COLOR = "#ffbf00"
PATH_WIDTH = 2.4
DPI = 120
AXES_BOX = (7.0, 5.6)
"""Inches: the largest data area of a trajectory figure (the legend goes below, the metrics to the right)."""
PANEL_BOX = (5.2, 4.6)
"""Inches: the largest data area of one panel of a comparison figure."""
TEXT_WIDTH, TEXT_HEIGHT = 2.4, 1.3
"""Inches: the metrics box beside a trajectory figure, below each comparison panel."""
GAP = 12
"""Points from the right of a trajectory figure's axes to its metrics box."""
LABEL_SIZE = (62.0, 30.0)
"""Points: about the size of a capture label (to find a free side for it)."""
GIF_BOX, GIF_DPI = (4.6, 3.8), 80
"""Inches: the largest data area of a GIF frame; its resolution."""
GIF_MAX_FRAMES = 300


# ---------------------------------------------------------------- data


class _Run:
    """One robot's logged signals, the collision pose last when it collided (`SimResult.robot`)."""

    def __init__(self, result: SimResult, index: int):
        if not 0 <= index < result.n:
            raise IndexError(f"robot index {index} out of range: the result has {result.n} robot(s)")
        r = result.robot(index)
        t, pose, mode, target = r["t"], r["pose"], r["mode"].astype(int), r["target"]
        self.t, self.pose, self.mode, self.target = t, pose, mode, target
        self.metrics = result.metrics[index] if index < len(result.metrics) else {}
        paths = result.target_paths
        self.target_path = np.asarray(paths[index]) if index < len(paths) else target[:, :2]
        self.kind, self.seed = result.kind, int(result.seeds[index])

    @property
    def switches(self) -> np.ndarray:
        """Tick indices i where the mode changes between two running modes (mode[i - 1] -> mode[i])."""
        m = self.mode
        both = np.isin(m[1:], RUNNING) & np.isin(m[:-1], RUNNING)
        return np.flatnonzero((m[1:] != m[:-1]) & both) + 1

    def kind_of(self, i: int) -> str:
        before, after = self.mode[i - 1], self.mode[i]
        if before in REACTIVE and after in DELIBERATIVE:
            return "capture"
        if before in DELIBERATIVE and after in REACTIVE:
            return "release"
        return "switch"

    @property
    def captures(self) -> list[int]:
        return [int(i) for i in self.switches if self.kind_of(i) == "capture"]


def mode_segments(result: SimResult, index: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """The robot path as segments (K, 2, 2) [mm] and the mode code (K,) that drove each one."""
    run = _Run(result, index)
    xy = run.pose[:, :2]
    return np.stack([xy[:-1], xy[1:]], axis=1), run.mode[:-1]


def _color(mode: int):
    return MODE_COLORS.get(int(mode), OTHER_COLOR)


# ---------------------------------------------------------------- drawing


def _draw_world(ax, scenario: Scenario) -> int:
    """Obstacles filled grey (discs, then rectangles and polygons) and the arena walls; returns the count."""
    world = scenario.build_world()
    count = 0
    for cx, cy, r in world.circles:
        ax.add_patch(Circle((cx, cy), r, facecolor=OBSTACLE_FACE, edgecolor=OBSTACLE_EDGE, linewidth=1.0,
                            zorder=1, gid="obstacle"))
        count += 1
    for corners in world.polygons:
        ax.add_patch(Polygon(corners, closed=True, facecolor=OBSTACLE_FACE, edgecolor=OBSTACLE_EDGE,
                             linewidth=1.0, zorder=1, gid="obstacle"))
        count += 1
    if np.all(np.isfinite(world.arena)):
        x0, y0, x1, y1 = world.arena
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, edgecolor=WALL, linewidth=3.0,
                               zorder=1, gid="arena"))
    return count


def _body(ax, pose, radius: float, color, *, gid: str, alpha: float = 0.15, width: float = 1.3, zorder=2.4):
    """The robot body (a circle of its radius) with a heading stroke from the centre to the rim."""
    x, y, th = (float(v) for v in pose[:3])
    ax.add_patch(Circle((x, y), radius, facecolor=to_rgba(color, alpha), edgecolor=color, linewidth=width,
                        zorder=zorder, gid=gid))
    ax.plot([x, x + radius * math.cos(th)], [y, y + radius * math.sin(th)], color=color, linewidth=width,
            solid_capstyle="round", zorder=zorder, gid=f"heading:{gid.split(':', 1)[-1]}")


def _outlines(scenario: Scenario) -> list[np.ndarray]:
    """Points [mm] on the obstacles' outlines and inside them (to keep labels off them)."""
    world = scenario.build_world()
    out = []
    for cx, cy, r in world.circles:
        a = np.linspace(0, 2 * np.pi, 24, endpoint=False)
        out += [np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)]), np.array([[cx, cy]])]
    for corners in world.polygons:
        out += [corners, corners.mean(axis=0, keepdims=True)]
    return out


def _draw_run(ax, run: _Run, scenario: Scenario, snapshots: int, mm_per_pt: float) -> dict[str, int]:
    """Everything of one run but the world; returns artist counts. `mm_per_pt` is the drawing scale (for
    placing labels)."""
    radius = scenario.robot.radius
    tp = run.target_path
    ax.plot(tp[:, 0], tp[:, 1], linestyle=(0, (5, 3)), color=TARGET_COLOR, linewidth=1.3, zorder=2,
            gid="target-path")
    ax.plot(*tp[0], marker="o", markersize=8, markerfacecolor="white", markeredgecolor=TARGET_COLOR,
            markeredgewidth=1.5, linestyle="none", zorder=6, gid="target-start")
    ax.plot(*tp[-1], marker="s", markersize=11, markerfacecolor="none", markeredgecolor=TARGET_COLOR,
            markeredgewidth=1.6, linestyle="none", zorder=6, gid="target-final")

    segments = np.stack([run.pose[:-1, :2], run.pose[1:, :2]], axis=1)
    colors = [to_rgba(_color(m)) for m in run.mode[:-1]]
    ax.add_collection(LineCollection(segments, colors=colors, linewidths=PATH_WIDTH, capstyle="round",
                                     joinstyle="round", zorder=3, gid="robot-path"), autolim=False)

    # bodies: snapshots first (under), then start, capture, end
    n = len(run.t)
    snaps = np.unique(np.round(np.linspace(0, n - 1, snapshots + 2)[1:-1]).astype(int)) if snapshots else []
    for k in snaps:
        _body(ax, run.pose[k], radius, "0.5", gid="body:snapshot", alpha=0.06, width=0.8, zorder=2.2)
        ax.plot([run.pose[k, 0], run.target[k, 0]], [run.pose[k, 1], run.target[k, 1]], color="0.4",
                linewidth=0.7, zorder=2.3, gid="link:snapshot")
        ax.plot(run.target[k, 0], run.target[k, 1], marker="o", markersize=4, color=TARGET_COLOR,
                linestyle="none", zorder=5, gid="target:snapshot")
    _body(ax, run.pose[0], radius, "0.15", gid="body:start")
    captures = run.captures
    if captures:
        _body(ax, run.pose[captures[0]], radius, CAPTURE_COLOR, gid="body:capture", alpha=0.22, width=1.6)
    _body(ax, run.pose[-1], radius, _color(run.mode[-2] if n > 1 else run.mode[-1]), gid="body:end")

    switches = run.switches
    kinds = [run.kind_of(i) for i in switches]
    ax.plot(run.pose[switches, 0], run.pose[switches, 1], marker="D", markersize=5.5, linestyle="none",
            markerfacecolor="white", markeredgecolor="0.1", markeredgewidth=1.1, zorder=7, gid="switches")
    released = [i for i, k in zip(switches, kinds) if k == "release"]
    ax.plot(run.pose[released, 0], run.pose[released, 1], marker="X", markersize=11, linestyle="none",
            markerfacecolor=MODE_COLORS[ATTRACT], markeredgecolor="black", zorder=8, gid="release")
    ax.plot(run.pose[captures, 0], run.pose[captures, 1], marker="*", markersize=20, linestyle="none",
            markerfacecolor=CAPTURE_COLOR, markeredgecolor="black", markeredgewidth=1.0, zorder=8,
            gid="capture")
    crowd = np.vstack([run.pose[:, :2], tp, *_outlines(scenario)])
    for i in captures:
        (sx, sy), ha, va = _free_side(run.pose[i, :2], crowd, mm_per_pt)
        ax.annotate(f"capture\n{run.t[i]:.2f} s", run.pose[i, :2], xytext=(14 * sx, 14 * sy),
                    textcoords="offset points", fontsize=8.5, fontweight="bold", ha=ha, va=va, zorder=9,
                    gid="capture-label",
                    bbox=dict(boxstyle="round,pad=0.25", facecolor="white", edgecolor=CAPTURE_COLOR,
                              alpha=0.9))

    ax.plot(*run.pose[0, :2], marker="o", markersize=6, color="0.15", linestyle="none", zorder=8,
            gid="robot-start")
    ax.plot(*run.pose[-1, :2], marker="o", markersize=6, markerfacecolor="white", markeredgecolor="black",
            markeredgewidth=1.2, linestyle="none", zorder=8, gid="robot-end")
    if run.mode[-1] == COLLIDED:  # the pose of the hit
        ax.plot(*run.pose[-1, :2], marker="X", markersize=14, markerfacecolor="#d62728", markeredgecolor="black",
                linestyle="none", zorder=9, gid="collision")
    return {"segments": len(segments), "switches": len(switches), "captures": len(captures),
            "snapshots": len(snaps)}


def _free_side(point: np.ndarray, crowd: np.ndarray, mm_per_pt: float, size=LABEL_SIZE, gap: float = 14.0):
    """The diagonal (sx, sy) in {-1, 1}^2 from `point` whose label box (`size` points, `gap` points off the
    point) covers the fewest `crowd` points [mm]; and the matching text alignment."""
    best = None
    for sx, sy in ((1, -1), (1, 1), (-1, -1), (-1, 1)):
        near = point + gap * mm_per_pt * np.array([sx, sy])
        far = near + mm_per_pt * np.array([sx * size[0], sy * size[1]])
        lo, hi = np.minimum(near, far), np.maximum(near, far)
        score = int(np.count_nonzero(np.all((crowd >= lo) & (crowd <= hi), axis=1)))
        if best is None or score < best[0]:
            best = (score, (sx, sy))
    sx, sy = best[1]
    return (sx, sy), "left" if sx > 0 else "right", "bottom" if sy > 0 else "top"


def _metrics_text(metrics: dict) -> str:
    def mm(key):
        v = metrics.get(key)
        return "n/a" if v is None else f"{v:.1f} mm"

    outcome = metrics.get("outcome", "?")
    capture = metrics.get("time_to_track", metrics.get("time_to_capture"))  # the switch the figure marks
    if capture is None:
        captured = "never"
    else:
        stopped = not metrics.get("captured_while_moving", True)
        captured = f"{capture:.2f} s" + (" (target stopped)" if stopped else "")
    lines = [
        f"outcome: {outcome}",
        f"path: {mm('path_total')}",
        f"  reactive {mm('path_reactive')}",
        f"  deliberative {mm('path_deliberative')}",
        f"capture: {captured}",
        f"min clearance: {mm('min_clearance')}",
        f"mode switches: {metrics.get('mode_switches', 'n/a')}",
    ]
    if metrics.get("time_to_finish") is not None:
        lines.insert(1, f"finished at {metrics['time_to_finish']:.2f} s")
    return "\n".join(lines)


def _text_box(ax, metrics: dict, where: str) -> None:
    """The metrics box: "right" of the plot axes `ax`, level with its top (the figure is made wide enough), or
    "inside" `ax`, an axis-off axes below a comparison panel that reserves the room, at its top left."""
    if where == "right":
        xy, transform = (1.0, 1.0), offset_copy(ax.transAxes, ax.figure, x=GAP, units="points")
    else:
        ax.set_axis_off()
        xy, transform = (0.0, 1.0), ax.transAxes
    ax.text(*xy, _metrics_text(metrics), transform=transform, ha="left", va="top", fontsize=8.5,
            family="monospace", gid="metrics", clip_on=False,
            bbox=dict(boxstyle="round,pad=0.4", facecolor="white", edgecolor="0.6"))


def _axes_size(xlim, ylim, width: float, height: float) -> tuple[float, float]:
    """The largest (w, h) inches within width x height with the data's aspect (equal scales)."""
    aspect = (ylim[1] - ylim[0]) / (xlim[1] - xlim[0])
    w = min(width, height / aspect)
    return w, w * aspect


def _limits(runs: Sequence[_Run], scenario: Scenario, extent: str = "content"):
    """(xlim, ylim): the content (paths, target path, obstacles, bodies) plus a margin, cut just outside the
    arena walls; with `extent` "arena", the whole arena (and any content outside it)."""
    if extent not in ("content", "arena"):
        raise ValueError(f"extent must be 'content' or 'arena', got {extent!r}")
    radius = scenario.robot.radius
    world = scenario.build_world()
    pts = [np.vstack([r.pose[:, :2] - radius, r.pose[:, :2] + radius, r.target_path]) for r in runs]
    centres, radii = world.circles[:, :2], world.circles[:, 2:]
    pts += [centres - radii, centres + radii, *world.polygons]
    allp = np.vstack([p for p in pts if len(p)])
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    margin = max(25.0, 0.06 * float(np.max(hi - lo)))
    lo, hi = lo - margin, hi + margin
    if np.all(np.isfinite(world.arena)):
        pad = 10.0
        if extent == "arena":
            lo = np.minimum(lo + margin, world.arena[:2] - pad)
            hi = np.maximum(hi - margin, world.arena[2:] + pad)
        else:
            lo = np.maximum(lo, world.arena[:2] - pad)
            hi = np.minimum(hi, world.arena[2:] + pad)
    return (float(lo[0]), float(hi[0])), (float(lo[1]), float(hi[1]))


def _setup_axes(ax, xlim, ylim) -> None:
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.grid(True, color="0.9", linewidth=0.6)
    ax.set_axisbelow(True)


def legend_handles(scenario: Scenario, snapshots: bool = False) -> list:
    """The legend entries of a trajectory figure: the four modes, the markers and the robot body (and the
    snapshots)."""
    handles = [Line2D([], [], color=MODE_COLORS[m], linewidth=PATH_WIDTH, label=f"robot: {MODES[m]}")
               for m in RUNNING]
    handles += [
        Line2D([], [], linestyle=(0, (5, 3)), color=TARGET_COLOR, linewidth=1.3, label="target path"),
        Line2D([], [], marker="o", markersize=8, markerfacecolor="white", markeredgecolor=TARGET_COLOR,
               markeredgewidth=1.5, linestyle="none", label="target start"),
        Line2D([], [], marker="s", markersize=11, markerfacecolor="none", markeredgecolor=TARGET_COLOR,
               markeredgewidth=1.6, linestyle="none", label="target final point"),
        Line2D([], [], marker="o", markersize=6, color="0.15", linestyle="none", label="robot start"),
        Line2D([], [], marker="o", markersize=6, markerfacecolor="white", markeredgecolor="black",
               linestyle="none", label="robot end"),
        Line2D([], [], marker="D", markersize=5.5, markerfacecolor="white", markeredgecolor="0.1",
               linestyle="none", label="mode switch"),
        Line2D([], [], marker="*", markersize=15, markerfacecolor=CAPTURE_COLOR, markeredgecolor="black",
               linestyle="none", label="capture (reactive \u2192 sliding mode)"),
        Line2D([], [], marker="o", markersize=13, markerfacecolor=to_rgba("0.15", 0.18),
               markeredgecolor="0.15", linestyle="none",
               label=f"robot body (r = {scenario.robot.radius:g} mm)"),
        Rectangle((0, 0), 1, 1, facecolor=OBSTACLE_FACE, edgecolor=OBSTACLE_EDGE, label="obstacle"),
    ]
    if snapshots:
        handles.append(Line2D([], [], color="0.4", linewidth=0.7, marker="o", markersize=4,
                              markerfacecolor=TARGET_COLOR, markeredgecolor=TARGET_COLOR, markevery=[1],
                              label="snapshot: body — target at that instant"))
    return handles


def _default_title(run: _Run, scenario: Scenario) -> str:
    return f"{scenario.name}: {run.kind.upper()}-FLS, seed {run.seed}"


def trajectory_figure(result: SimResult, scenario: Scenario, index: int = 0, *, title: str | None = None,
                      snapshots: int = 0, extent: str = "content") -> Figure:
    """One run like the paper's Figs. 13-15.

    Obstacles filled grey and the arena walls as a frame; the target's whole path dashed with its start and
    final points; the robot path coloured by mode (attract, avoid, track, approach); a marker at every mode
    switch, a star at each capture (reactive -> deliberative); the robot body at the start, the capture and
    the end, and `snapshots` more bodies evenly spaced in time, each joined by a thin line to the target's
    position at the same instant; a text box with `result.metrics[index]`. Equal aspect, axes in mm. `extent`
    "content" frames what the run visits and the obstacles (walls beyond it are off view), "arena" the
    whole arena.

    Raises:
        IndexError: `index` is not a robot of `result`.
        ValueError: `snapshots` < 0, or an unknown `extent`.
    """
    if snapshots < 0:
        raise ValueError(f"snapshots must be >= 0, got {snapshots}")
    run = _Run(result, index)
    xlim, ylim = _limits([run], scenario, extent)
    w, h = _axes_size(xlim, ylim, *AXES_BOX)
    fig = Figure(figsize=(w + TEXT_WIDTH + 0.9, h + 2.1), dpi=DPI, layout="constrained")
    ax = fig.add_subplot()
    _draw_world(ax, scenario)
    _draw_run(ax, run, scenario, snapshots, (xlim[1] - xlim[0]) / (72 * w))
    _setup_axes(ax, xlim, ylim)
    fig.legend(handles=legend_handles(scenario, snapshots > 0), loc="outside lower center", ncols=4,
               fontsize=8.5, frameon=False)
    _text_box(ax, run.metrics, "right")
    ax.set_title(title if title is not None else _default_title(run, scenario), fontsize=11)
    return fig


def comparison_figure(results: Sequence[SimResult], scenario: Scenario, labels: Sequence[str], *,
                      title: str | None = None, indices: Sequence[int] | None = None,
                      snapshots: int = 0, extent: str = "content") -> Figure:
    """Several runs on `scenario` (e.g. T1 and IT2, same seed) side by side, one panel each, shared limits.

    Panel i draws robot `indices[i]` (default 0) of `results[i]`, titled `labels[i]`, with its metrics
    below it; one legend for all panels. `snapshots` and `extent` as in `trajectory_figure`.

    Raises:
        IndexError: an index is not a robot of its result.
        ValueError: no result, `labels` / `indices` not one per result, `snapshots` < 0, an unknown `extent`.
    """
    results = list(results)
    if not results:
        raise ValueError("comparison_figure needs at least one result")
    if len(labels) != len(results):
        raise ValueError(f"expected one label per result ({len(results)}), got {len(labels)}")
    indices = [0] * len(results) if indices is None else list(indices)
    if len(indices) != len(results):
        raise ValueError(f"expected one index per result ({len(results)}), got {len(indices)}")
    if snapshots < 0:
        raise ValueError(f"snapshots must be >= 0, got {snapshots}")
    runs = [_Run(r, i) for r, i in zip(results, indices)]
    xlim, ylim = _limits(runs, scenario, extent)
    n = len(runs)
    w, h = _axes_size(xlim, ylim, *PANEL_BOX)
    fig = Figure(figsize=((w + 0.8) * n + 0.2, h + TEXT_HEIGHT + 2.0), dpi=DPI, layout="constrained")
    grid = fig.subplots(2, n, height_ratios=[h, TEXT_HEIGHT], squeeze=False)
    axes = grid[0]
    for ax in axes[1:]:
        ax.sharex(axes[0])
        ax.sharey(axes[0])
    for ax, box, run, label in zip(axes, grid[1], runs, labels):
        _draw_world(ax, scenario)
        _draw_run(ax, run, scenario, snapshots, (xlim[1] - xlim[0]) / (72 * w))
        _setup_axes(ax, xlim, ylim)
        ax.set_title(label, fontsize=11)
        _text_box(box, run.metrics, "inside")
    for ax in axes[1:]:
        ax.set_ylabel("")
    fig.legend(handles=legend_handles(scenario, snapshots > 0), loc="outside lower center",
               ncols=min(7, 2 * n), fontsize=8.5, frameon=False)
    fig.suptitle(title if title is not None else scenario.name, fontsize=12)
    return fig


# ---------------------------------------------------------------- animation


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
    run = _Run(result, index)
    frames = gif_frames(len(run.t), int(every))
    radius = scenario.robot.radius

    xlim, ylim = _limits([run], scenario)
    w, h = _axes_size(xlim, ylim, *GIF_BOX)
    fig = Figure(figsize=(w + 0.8, h + 1.2), dpi=GIF_DPI, layout="constrained")
    ax = fig.add_subplot()
    _draw_world(ax, scenario)
    tp = run.target_path
    ax.plot(tp[:, 0], tp[:, 1], linestyle=(0, (5, 3)), color=TARGET_COLOR, linewidth=1.0, alpha=0.6, zorder=2)
    ax.plot(*tp[-1], marker="s", markersize=9, markerfacecolor="none", markeredgecolor=TARGET_COLOR, zorder=2)
    _setup_axes(ax, xlim, ylim)
    ax.set_title(f"{scenario.name}: {run.kind.upper()}-FLS", fontsize=10)
    modes = [Line2D([], [], color=MODE_COLORS[m], linewidth=PATH_WIDTH, label=MODES[m]) for m in RUNNING]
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
    colors = np.array([to_rgba(_color(m)) for m in run.mode[:-1]]).reshape(-1, 4)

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
        color = _color(mode if mode in RUNNING else run.mode[k - 1] if k else mode)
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
