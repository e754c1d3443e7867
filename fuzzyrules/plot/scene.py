"""A closed-loop run drawn on matplotlib axes: the world (obstacles, arena), the robot path coloured by mode,
switches, captures, bodies, the target's path and the metrics box; the axes' limits and size.

The robot path is a `LineCollection` with one segment per controller period, segment k (pose k to pose
k+1) coloured by the mode that commanded it, so the colour changes exactly at the pose where a switch
happened. Artists carry gids: `obstacle` (one patch per disc, rectangle and polygon), `arena`,
`target-path`, `target-start`, `target-final`, `robot-path` (the LineCollection), `switches` (one marker
per mode change between running modes), `capture` (the reactive -> deliberative switches), `release`
(deliberative -> reactive), `robot-start`, `robot-end`, `body:start`, `body:capture`, `body:end`,
`body:snapshot`, `target:snapshot`, `link:snapshot`, `metrics` (the text box).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.colors import to_rgba
from matplotlib.patches import Circle, Polygon, Rectangle
from matplotlib.transforms import offset_copy

from fuzzyrules.sim.result import APPROACH, ATTRACT, AVOID, COLLIDED, FOLLOW, TRACK, SimResult

if TYPE_CHECKING:  # annotations only: drawing needs no scenario model (a figure process imports this)
    from fuzzyrules.sim.scenario import Scenario

RUNNING = (ATTRACT, AVOID, TRACK, APPROACH, FOLLOW)
"""The modes a robot drives in (the others are terminal)."""
MODE_COLORS = {ATTRACT: "#1f77b4", AVOID: "#d62728", TRACK: "#2ca02c", APPROACH: "#9467bd", FOLLOW: "#ff7f0e"}
"""Colour of the robot path in each running mode: blue, red, green, purple, orange (follow)."""
OTHER_COLOR = "0.5"
REACTIVE, DELIBERATIVE = (ATTRACT, AVOID, FOLLOW), (TRACK, APPROACH)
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

# ---------------------------------------------------------------- data


class Run:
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
    run = Run(result, index)
    xy = run.pose[:, :2]
    return np.stack([xy[:-1], xy[1:]], axis=1), run.mode[:-1]


def color_of(mode: int):
    return MODE_COLORS.get(int(mode), OTHER_COLOR)


# ---------------------------------------------------------------- drawing


def draw_world(ax, scenario: Scenario) -> int:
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


def draw_run(ax, run: Run, scenario: Scenario, snapshots: int, mm_per_pt: float) -> dict[str, int]:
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
    colors = [to_rgba(color_of(m)) for m in run.mode[:-1]]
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
    _body(ax, run.pose[-1], radius, color_of(run.mode[-2] if n > 1 else run.mode[-1]), gid="body:end")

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


def text_box(ax, metrics: dict, where: str) -> None:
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


def axes_size(xlim, ylim, width: float, height: float) -> tuple[float, float]:
    """The largest (w, h) inches within width x height with the data's aspect (equal scales)."""
    aspect = (ylim[1] - ylim[0]) / (xlim[1] - xlim[0])
    w = min(width, height / aspect)
    return w, w * aspect


def limits(runs: Sequence[Run], scenario: Scenario, extent: str = "content"):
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


def setup_axes(ax, xlim, ylim) -> None:
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.grid(True, color="0.9", linewidth=0.6)
    ax.set_axisbelow(True)

