"""Trajectory figures of closed-loop runs (the paper's Figs. 13-15) and an animated GIF of one run.

    r = simulate([s], [0], Options(kind="t1"))
    fig = trajectory_figure(r, s, snapshots=4)          # one run: path coloured by mode, switches, bodies
    fig = comparison_figure([r1, r2], s, ["T1", "IT2"])   # panels side by side, shared limits
    save_gif(r, s, 0, "run.gif")                         # robot body, heading, target and trail


Figures are built with `matplotlib.figure.Figure` directly (no pyplot, no backend selection): the library
draws and returns them, the caller saves them. What a run looks like on the axes (path coloured by mode,
markers, bodies, the artists' gids) is `fuzzyrules.plot.scene`; the GIF is `fuzzyrules.plot.gif`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle

from fuzzyrules.plot.gif import GIF_MAX_FRAMES, gif_frames, save_gif
from fuzzyrules.plot.scene import (
    AXES_BOX, CAPTURE_COLOR, DPI, MODE_COLORS, OBSTACLE_EDGE, OBSTACLE_FACE, PANEL_BOX, PATH_WIDTH, RUNNING,
    TARGET_COLOR, TEXT_HEIGHT, TEXT_WIDTH, Run, axes_size, draw_run, draw_world, limits, mode_segments,
    setup_axes, text_box,
)
from fuzzyrules.sim.result import FOLLOW, MODES, SimResult

if TYPE_CHECKING:  # annotations only: drawing needs no scenario model (a figure process imports this)
    from fuzzyrules.sim.scenario import Scenario

__all__ = ["GIF_MAX_FRAMES", "MODE_COLORS", "RUNNING", "comparison_figure", "gif_frames", "legend_handles",
           "mode_segments", "save_gif", "trajectory_figure"]


def legend_handles(scenario: Scenario, snapshots: bool = False, follow: bool = False) -> list:
    """The legend entries of a trajectory figure: the four modes (and the robust stack's `follow` when a run
    used it), the markers and the robot body (and the snapshots)."""
    handles = [Line2D([], [], color=MODE_COLORS[m], linewidth=PATH_WIDTH, label=f"robot: {MODES[m]}")
               for m in RUNNING if follow or m != FOLLOW]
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


def _default_title(run: Run, scenario: Scenario) -> str:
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
    run = Run(result, index)
    xlim, ylim = limits([run], scenario, extent)
    w, h = axes_size(xlim, ylim, *AXES_BOX)
    fig = Figure(figsize=(w + TEXT_WIDTH + 0.9, h + 2.1), dpi=DPI, layout="constrained")
    ax = fig.add_subplot()
    draw_world(ax, scenario)
    draw_run(ax, run, scenario, snapshots, (xlim[1] - xlim[0]) / (72 * w))
    setup_axes(ax, xlim, ylim)
    fig.legend(handles=legend_handles(scenario, snapshots > 0, FOLLOW in run.mode), loc="outside lower center",
               ncols=4, fontsize=8.5, frameon=False)
    text_box(ax, run.metrics, "right")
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
    runs = [Run(r, i) for r, i in zip(results, indices)]
    xlim, ylim = limits(runs, scenario, extent)
    n = len(runs)
    w, h = axes_size(xlim, ylim, *PANEL_BOX)
    fig = Figure(figsize=((w + 0.8) * n + 0.2, h + TEXT_HEIGHT + 2.0), dpi=DPI, layout="constrained")
    grid = fig.subplots(2, n, height_ratios=[h, TEXT_HEIGHT], squeeze=False)
    axes = grid[0]
    for ax in axes[1:]:
        ax.sharex(axes[0])
        ax.sharey(axes[0])
    for ax, box, run, label in zip(axes, grid[1], runs, labels):
        draw_world(ax, scenario)
        draw_run(ax, run, scenario, snapshots, (xlim[1] - xlim[0]) / (72 * w))
        setup_axes(ax, xlim, ylim)
        ax.set_title(label, fontsize=11)
        text_box(box, run.metrics, "inside")
    for ax in axes[1:]:
        ax.set_ylabel("")
    fig.legend(handles=legend_handles(scenario, snapshots > 0, any(FOLLOW in r.mode for r in runs)),
               loc="outside lower center", ncols=min(7, 2 * n), fontsize=8.5, frameon=False)
    fig.suptitle(title if title is not None else scenario.name, fontsize=12)
    return fig
