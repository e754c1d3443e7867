"""`fuzzyrules.plot.trajectory`: trajectory and comparison figures (artists follow the run) and the GIF."""

from __future__ import annotations

import io
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from matplotlib.collections import LineCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Polygon
from PIL import Image

from fuzzyrules.plot import trajectory
from fuzzyrules.plot.trajectory import (
    GIF_MAX_FRAMES, MODE_COLORS, RUNNING, comparison_figure, gif_frames, mode_segments, save_gif,
    trajectory_figure,
)
from fuzzyrules.sim.loop import Options, simulate
from fuzzyrules.sim.result import APPROACH, ATTRACT, AVOID, COLLIDED, TRACK
from fuzzyrules.sim.scenario import load_scenario, loads_scenario

from ..conftest import ROOT

# one worker runs the module: its module-scoped runs are made once, not once a worker
pytestmark = pytest.mark.xdist_group("plot-trajectory")

FIG14 = ROOT / "scenarios" / "fig14_circle_obstacles.toml"

# Every obstacle kind (two discs, a plain and a rotated box, a polygon), on a short run.
MIXED = """
name = "mixed"
[target]
kind = "line"
start = [150.0, 150.0]
end = [300.0, 150.0]
[world]
arena = [-100.0, -100.0, 500.0, 400.0]
circles = [[120.0, 20.0, 15.0], [20.0, 130.0, 12.0]]
rectangles = [[110.0, 160.0, 30.0, 20.0], [250.0, 60.0, 40.0, 10.0, 0.5]]
polygons = [[[300.0, 200.0], [340.0, 210.0], [320.0, 250.0]]]
[control]
t_max = 3.0
"""


@pytest.fixture(scope="module")
def fig14():
    return load_scenario(FIG14)


@pytest.fixture(scope="module")
def runs(fig14):
    return {kind: simulate([fig14], [0], Options(kind=kind, preset="paper")) for kind in ("t1", "it2")}


@pytest.fixture(scope="module")
def mixed():
    s = loads_scenario(MIXED)
    return s, simulate([s], [0], Options(kind="t1", preset="paper"))


def by_gid(fig: Figure, gid: str, kind=object) -> list:
    return [a for a in fig.findobj(lambda a: a.get_gid() == gid) if isinstance(a, kind)]


def path_collection(ax) -> LineCollection:
    (lc,) = [c for c in ax.collections if c.get_gid() == "robot-path"]
    return lc


def mode_changes(mode: np.ndarray) -> np.ndarray:
    running = np.isin(mode, RUNNING)
    return np.flatnonzero((mode[1:] != mode[:-1]) & running[1:] & running[:-1]) + 1


def png(fig: Figure) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()


# ---------------------------------------------------------------- trajectory_figure


def test_obstacles_arena_and_target_path(runs, fig14):
    fig = trajectory_figure(runs["t1"], fig14)
    assert isinstance(fig, Figure)
    world = fig14.world
    obstacles = len(world.circles) + len(world.rectangles) + len(world.polygons)
    assert len(by_gid(fig, "obstacle")) == obstacles == 3
    (arena,) = by_gid(fig, "arena")
    assert arena.get_xy() == (-100.0, -100.0) and arena.get_width() == arena.get_height() == 600.0
    (path,) = by_gid(fig, "target-path", Line2D)
    np.testing.assert_allclose(path.get_xydata(), runs["t1"].target_paths[0])
    assert path.get_linestyle() != "-"  # dashed
    (start,) = by_gid(fig, "target-start", Line2D)
    (final,) = by_gid(fig, "target-final", Line2D)
    np.testing.assert_allclose(start.get_xydata()[0], (200.0, 120.0), atol=1e-9)
    np.testing.assert_allclose(final.get_xydata()[0], (200.0, 280.0), atol=1e-9)
    assert png(fig).startswith(b"\x89PNG")


def test_every_obstacle_kind_is_one_grey_patch(mixed):
    s, result = mixed
    fig = trajectory_figure(result, s)
    patches = by_gid(fig, "obstacle")
    assert len(patches) == 2 + 2 + 1
    assert sum(isinstance(p, Circle) for p in patches) == 2
    assert sum(isinstance(p, Polygon) for p in patches) == 3
    assert all(p.get_facecolor()[:3] == to_rgba(trajectory.OBSTACLE_FACE)[:3] for p in patches)
    rotated = [p for p in patches if isinstance(p, Polygon)][1]
    np.testing.assert_allclose(rotated.get_xy()[:4].mean(axis=0), (250.0, 60.0), atol=1e-9)


def test_path_is_a_line_collection_coloured_by_mode(runs, fig14):
    result = runs["t1"]
    r = result.robot(0)
    mode = r["mode"].astype(int)
    assert {ATTRACT, AVOID, TRACK} <= set(mode.tolist())  # the run exercises three modes
    fig = trajectory_figure(result, fig14)
    lc = path_collection(fig.axes[0])
    segments = lc.get_segments()
    assert len(segments) == len(r["t"]) - 1
    np.testing.assert_allclose(np.array(segments)[:, 0], r["pose"][:-1, :2])
    np.testing.assert_allclose(np.array(segments)[:, 1], r["pose"][1:, :2])
    expected = np.array([to_rgba(MODE_COLORS[m]) for m in mode[:-1]])
    np.testing.assert_allclose(lc.get_colors(), expected)
    # the colour changes exactly where the mode does: segment i - 1 ends at the switch pose, segment i
    # starts there
    colour_changes = np.flatnonzero(np.any(np.diff(lc.get_colors(), axis=0) != 0, axis=1)) + 1
    np.testing.assert_array_equal(colour_changes, mode_changes(mode))
    assert len({tuple(c) for c in (to_rgba(MODE_COLORS[m]) for m in (ATTRACT, AVOID, TRACK, APPROACH))}) == 4


def test_a_marker_at_every_switch_and_a_star_at_the_capture(runs, fig14):
    result = runs["t1"]
    r, metrics = result.robot(0), result.metrics[0]
    changes = mode_changes(r["mode"].astype(int))
    fig = trajectory_figure(result, fig14)
    (switches,) = by_gid(fig, "switches", Line2D)
    assert len(switches.get_xdata()) == len(changes) == metrics["mode_switches"] == 3
    np.testing.assert_allclose(switches.get_xydata(), r["pose"][changes, :2])
    (capture,) = by_gid(fig, "capture", Line2D)
    (k,) = np.flatnonzero(np.isclose(r["t"], metrics["time_to_track"]))
    np.testing.assert_allclose(capture.get_xydata(), r["pose"][[k], :2])
    assert capture.get_markersize() > 2 * switches.get_markersize()  # the capture stands out
    (label,) = by_gid(fig, "capture-label")
    assert f"{metrics['time_to_track']:.2f} s" in label.get_text()
    assert len(by_gid(fig, "release", Line2D)[0].get_xdata()) == 0


def test_bodies_at_start_capture_and_end(runs, fig14):
    result = runs["t1"]
    r = result.robot(0)
    fig = trajectory_figure(result, fig14)
    k = int(np.argmax(np.isin(r["mode"], (TRACK, APPROACH))))
    expected = {"body:start": r["pose"][0], "body:capture": r["pose"][k], "body:end": r["pose"][-1]}
    for gid, pose in expected.items():
        (body,) = by_gid(fig, gid, Circle)
        assert body.get_radius() == fig14.robot.radius
        np.testing.assert_allclose(body.get_center(), pose[:2])
    assert by_gid(fig, "body:snapshot") == []
    (start,) = by_gid(fig, "robot-start", Line2D)
    (end,) = by_gid(fig, "robot-end", Line2D)
    np.testing.assert_allclose(start.get_xydata()[0], r["pose"][0, :2])
    np.testing.assert_allclose(end.get_xydata()[0], r["pose"][-1, :2])


def test_snapshots_pair_the_body_with_the_target_at_the_same_instant(runs, fig14):
    result = runs["it2"]
    r = result.robot(0)
    fig = trajectory_figure(result, fig14, snapshots=3, title="custom")
    bodies = by_gid(fig, "body:snapshot", Circle)
    dots = by_gid(fig, "target:snapshot", Line2D)
    links = by_gid(fig, "link:snapshot", Line2D)
    assert len(bodies) == len(dots) == len(links) == 3
    ticks = [int(np.flatnonzero(np.all(np.isclose(r["pose"][:, :2], b.get_center()), axis=1))[0])
             for b in bodies]
    assert ticks == sorted(ticks) and 0 < ticks[0] and ticks[-1] < len(r["t"]) - 1
    for k, dot, link in zip(ticks, dots, links):
        np.testing.assert_allclose(dot.get_xydata()[0], r["target"][k, :2])
        np.testing.assert_allclose(link.get_xydata(), [r["pose"][k, :2], r["target"][k, :2]])
    assert fig.axes[0].get_title() == "custom"
    with pytest.raises(ValueError, match="snapshots"):
        trajectory_figure(result, fig14, snapshots=-1)


def test_axes_in_mm_equal_aspect_and_metrics_box(runs, fig14):
    result = runs["t1"]
    m = result.metrics[0]
    fig = trajectory_figure(result, fig14)
    ax = fig.axes[0]
    assert ax.get_aspect() == 1.0
    assert "mm" in ax.get_xlabel() and "mm" in ax.get_ylabel()
    assert "T1" in ax.get_title() and fig14.name in ax.get_title()
    (box,) = by_gid(fig, "metrics")
    text = box.get_text()
    for needle in (m["outcome"], f"{m['path_total']:.1f}", f"{m['path_reactive']:.1f}",
                   f"{m['path_deliberative']:.1f}", f"{m['time_to_track']:.2f} s",
                   f"{m['min_clearance']:.1f}"):
        assert needle in text
    # the view holds the whole run and the target's path
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    everything = np.vstack([result.robot(0)["pose"][:, :2], result.target_paths[0]])
    x, y = everything.T
    assert np.all((x > x0) & (x < x1) & (y > y0) & (y < y1))
    whole = trajectory_figure(result, fig14, extent="arena").axes[0]
    assert whole.get_xlim()[0] < -100 < 500 < whole.get_xlim()[1]
    with pytest.raises(ValueError, match="extent"):
        trajectory_figure(result, fig14, extent="everything")
    with pytest.raises(IndexError):
        trajectory_figure(result, fig14, index=1)


def test_a_collision_pose_ends_the_path(runs, fig14):
    result = runs["t1"]
    k = 100  # pretend the robot hit something during tick k
    active, mode = result.active.copy(), result.mode.copy()
    active[k + 1:], mode[k + 1:] = False, COLLIDED
    crashed = replace(result, active=active, mode=mode, outcome=np.array([COLLIDED]))
    segments, modes = mode_segments(crashed)
    assert len(segments) == k + 1
    np.testing.assert_allclose(segments[-1, 1], result.pose[k + 1, 0, :2])
    assert modes[-1] == result.mode[k, 0]
    fig = trajectory_figure(crashed, fig14)
    assert len(path_collection(fig.axes[0]).get_segments()) == k + 1


# ---------------------------------------------------------------- comparison_figure


def test_comparison_has_one_panel_per_run_with_shared_limits(runs, fig14):
    results = [runs["t1"], runs["it2"]]
    fig = comparison_figure(results, fig14, ["(a) T1-FLS", "(b) IT2-FLS"], title="Fig. 14")
    panels = [ax for ax in fig.axes if any(c.get_gid() == "robot-path" for c in ax.collections)]
    assert len(panels) == len(results)
    assert [ax.get_title() for ax in panels] == ["(a) T1-FLS", "(b) IT2-FLS"]
    assert panels[0].get_xlim() == panels[1].get_xlim() and panels[0].get_ylim() == panels[1].get_ylim()
    assert all(ax.get_aspect() == 1.0 for ax in panels)
    for ax, result in zip(panels, results):
        assert len(path_collection(ax).get_segments()) == len(result.robot(0)["t"]) - 1
        assert sum(p.get_gid() == "obstacle" for p in ax.patches) == 3
        (switches,) = [line for line in ax.lines if line.get_gid() == "switches"]
        assert len(switches.get_xdata()) == result.metrics[0]["mode_switches"]
    assert len(by_gid(fig, "metrics")) == 2
    assert fig.get_suptitle() == "Fig. 14"
    assert png(fig).startswith(b"\x89PNG")


def test_comparison_of_three_and_bad_arguments(runs, fig14):
    fig = comparison_figure([runs["t1"], runs["it2"], runs["t1"]], fig14, ["a", "b", "c"])
    panels = [ax for ax in fig.axes if any(c.get_gid() == "robot-path" for c in ax.collections)]
    assert len(panels) == 3
    assert len({ax.get_xlim() for ax in panels}) == 1 and len({ax.get_ylim() for ax in panels}) == 1
    with pytest.raises(ValueError, match="label"):
        comparison_figure([runs["t1"], runs["it2"]], fig14, ["only one"])
    with pytest.raises(ValueError, match="at least one"):
        comparison_figure([], fig14, [])


# ---------------------------------------------------------------- save_gif


def test_gif_frames_subsample_and_keep_the_last_tick():
    np.testing.assert_array_equal(gif_frames(10, 3), [0, 3, 6, 9])
    np.testing.assert_array_equal(gif_frames(11, 3), [0, 3, 6, 9, 10])
    many = gif_frames(100_000, 1)
    assert len(many) <= GIF_MAX_FRAMES and many[0] == 0 and many[-1] == 99_999
    assert len(gif_frames(1, 2)) == 1


def test_save_gif_writes_an_animated_gif(runs, fig14, tmp_path):
    target = tmp_path / "run.gif"
    out = save_gif(runs["t1"], fig14, 0, target, fps=10, every=30)
    assert out == target and target.read_bytes().startswith(b"GIF8")
    with Image.open(target) as im:
        assert im.n_frames == len(gif_frames(len(runs["t1"].robot(0)["t"]), 30)) > 1
        assert im.info["duration"] == 100
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.gif"]  # no temporary file left
    with pytest.raises(ValueError, match="every"):
        save_gif(runs["t1"], fig14, 0, target, every=0)
    with pytest.raises(ValueError, match="fps"):
        save_gif(runs["t1"], fig14, 0, target, fps=0)


@pytest.mark.parametrize("stage", ["finish", "frame"])
def test_a_failing_writer_leaves_no_partial_file(runs, fig14, tmp_path, monkeypatch, stage):
    def half_written(self, fp, *args, **kwargs):  # the file is opened and partly written, then the disk fails
        with open(fp, "wb") as f:
            f.write(b"GIF89a partial")
        raise OSError("disk full")

    def broken_frame(self, *args, **kwargs):
        raise RuntimeError("renderer failed")

    if stage == "finish":
        monkeypatch.setattr(Image.Image, "save", half_written)
    else:
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        monkeypatch.setattr(FigureCanvasAgg, "restore_region", broken_frame)  # fails while drawing a frame
    fresh, old = tmp_path / "new.gif", tmp_path / "old.gif"
    old.write_bytes(b"previous animation")
    for target in (fresh, old):
        with pytest.raises((OSError, RuntimeError, IndexError)):
            save_gif(runs["t1"], fig14, 0, target, every=100)
    assert not fresh.exists()
    assert old.read_bytes() == b"previous animation"  # untouched
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.gif"]


def test_importing_selects_no_backend_and_no_pyplot():
    code = ("import sys, matplotlib, fuzzyrules.plot.trajectory; "
            "print('matplotlib.pyplot' in sys.modules, matplotlib.rcParams._get_backend_or_none())")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "None"] and out.stderr == ""
