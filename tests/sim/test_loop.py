"""The closed loop on the paper's scenarios: acceptance of issue 4, determinism, T1 = IT2 at zero FOU."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzyrules.sim.loop import Options, simulate
from fuzzyrules.sim.result import APPROACH, AVOID, TRACK
from fuzzyrules.sim.scenario import load_scenario, target_spec
from fuzzyrules.sim.target import path_points

from ..conftest import ROOT

# one worker runs the module: its module-scoped runs are made once, not once a worker
pytestmark = pytest.mark.xdist_group("sim-loop")

PAPER = ("fig13_safe_circle", "fig14_circle_obstacles", "fig15_sine_obstacles")


@pytest.fixture(scope="module")
def scenarios():
    return [load_scenario(ROOT / "scenarios" / f"{name}.toml") for name in PAPER]


@pytest.fixture(scope="module", params=["paper", "robust"])
def runs(scenarios, request):
    """The three paper scenarios in one lockstep batch, per controller type (seed 0, the scenarios' noise), under
    the paper's preset and under the robust default."""
    return {kind: simulate(scenarios, [0, 0, 0], Options(kind=kind, preset=request.param)) for kind in ("t1", "it2")}


@pytest.mark.parametrize("kind", ["t1", "it2"])
@pytest.mark.parametrize("index", range(3), ids=PAPER)
def test_paper_scenarios_succeed_and_capture_while_moving(runs, kind, index):
    m = runs[kind].metrics[index]
    assert m["success"] and not m["collision"], m
    assert m["captured_while_moving"], m
    assert m["min_clearance"] > 5.0, m


@pytest.mark.parametrize("kind", ["t1", "it2"])
@pytest.mark.parametrize("index", range(3), ids=PAPER)
def test_after_capture_the_robot_follows_the_target_path(runs, scenarios, kind, index):
    """Tracking error below 5 mm within 5 s of capture, and the robot on the target's path (no cutting)."""
    result, m = runs[kind], runs[kind].metrics[index]
    assert m["tracking_error_after_settle"] is not None and m["tracking_error_after_settle"] < 5.0, m
    r = result.robot(index)
    settled = (r["mode"] == TRACK) & (r["t"] >= m["time_to_capture"] + 5.0)
    assert settled.sum() > 20  # at least a second of tracking after settling
    path = path_points(target_spec(scenarios[index].target), 20000)
    robot = r["pose"][settled, :2]
    gap = np.min(np.hypot(robot[:, None, 0] - path[None, :, 0], robot[:, None, 1] - path[None, :, 1]), axis=1)
    assert gap.max() < 5.0


def test_modes_progress_from_reactive_to_deliberative(runs):
    for result in runs.values():
        for i in range(3):
            mode = result.robot(i)["mode"]
            first = int(np.argmax(np.isin(mode, (TRACK, APPROACH))))
            assert first > 0 and np.all(np.isin(mode[first:], (TRACK, APPROACH, 4)))  # 4: done


def test_path_length_integrates_the_driven_distance(runs):
    """The metric integrates |v| dt; the chords between logged poses are a lower bound within 2 %."""
    for result in runs.values():
        for i in range(3):
            pose = result.robot(i)["pose"]
            chords = np.hypot(*np.diff(pose[:, :2], axis=0).T).sum()
            total = result.metrics[i]["path_total"]
            assert chords <= total * 1.0001 and chords > 0.98 * total


def test_same_seed_same_bits_and_batch_independence(scenarios):
    options = Options(kind="it2", sensor_noise=25.0, target_noise=1.0, wheel_slip=0.02)
    first = simulate([scenarios[1]], [5], options)
    again = simulate([scenarios[1]], [5], options)
    assert np.array_equal(first.pose, again.pose) and first.metrics == again.metrics
    batch = simulate([scenarios[1]] * 3, [4, 5, 6], options)
    steps = len(first.t)
    assert np.array_equal(batch.pose[:steps, 1], first.pose[:, 0])
    other = simulate([scenarios[1]], [6], options)
    assert not np.array_equal(other.pose[: min(len(other.t), steps), 0], first.pose[: min(len(other.t), steps), 0])


def test_it2_without_footprint_gives_the_t1_trajectory(scenarios):
    t1 = simulate([scenarios[2]], [1], Options(kind="t1", sensor_noise=10.0))
    it2 = simulate([scenarios[2]], [1], Options(kind="it2", fou_scale=0.0, sensor_noise=10.0))
    assert np.array_equal(t1.pose, it2.pose) and np.array_equal(t1.mode, it2.mode)


def test_a_collision_stops_the_robot_and_is_reported():
    from fuzzyrules.sim.scenario import loads_scenario

    text = """name = "wall-ahead"
[robot]
heading = 0.0
[target]
kind = "line"
start = [300.0, 0.0]
end = [400.0, 0.0]
[world]
circles = [[45.0, 0.0, 8.0]]   # 2 mm from the body at the start, dead ahead
"""
    s = loads_scenario(text, str(ROOT / "scenarios" / "inline.toml"))
    result = simulate([s], [0], Options(kind="t1", preset="paper"))  # the robust stack does not hit it
    m = result.metrics[0]
    assert m["outcome"] == "collided" and m["collision"] and not m["success"]
    assert 0 < m["time_of_collision"] < 1.0 and m["min_clearance"] < 0
    after = result.pose[~result.active[:, 0], 0]  # ticks logged after the collision: the robot stays put
    assert len(after) >= 1 and np.all(after == after[0])
    assert np.hypot(*(after[0, :2] - [45.0, 0.0])) < 8.0 + 35.0  # the body overlaps the disc


@pytest.mark.skipif(not __import__("fuzzyrules")._jit.ENABLED, reason="numba is not installed: one path only")
def test_compiled_and_numpy_simulations_are_bit_identical(scenarios, monkeypatch):
    from fuzzyrules import _jit

    options = Options(kind="it2", sensor_noise=25.0, wheel_slip=0.02)
    short = scenarios[1].model_copy(update={"control": scenarios[1].control.model_copy(update={"t_max": 12.0})})
    compiled = simulate([short, scenarios[2].model_copy(update={"control": short.control})], [3, 4], options)
    monkeypatch.setattr(_jit, "ENABLED", False)
    reference = simulate([short, scenarios[2].model_copy(update={"control": short.control})], [3, 4], options)
    assert np.array_equal(compiled.pose, reference.pose) and np.array_equal(compiled.mode, reference.mode)
    assert np.array_equal(compiled.sensors, reference.sensors) and compiled.metrics == reference.metrics
    assert (compiled.mode == AVOID).any()  # an obstacle episode was part of it
