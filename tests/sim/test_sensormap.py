"""The sensor map and its grid planner (`fuzzyrules.sim.sensormap`) on hand-made hits, its `[map]` settings'
located errors, and the robust stack's free-way rule (`fuzzyrules.sim.robust.WAY`) on a layout where the
previous stack timed out."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzyrules.robot.sensors import SensorModel
from fuzzyrules.sim import robust
from fuzzyrules.sim.families import layout
from fuzzyrules.sim.loop import Options, simulate
from fuzzyrules.sim.sensormap import SensorMap
from fuzzyrules.sim.scenario import ScenarioError, loads_scenario

START, TARGET = np.array([[0.0, 0.0]]), np.array([[300.0, 0.0]])


def _map(**kw) -> SensorMap:
    return SensorMap(START, TARGET, **{"cell": 10.0, "inflate": 25.0, "lookahead": 60.0, "replan": 0.5, **kw})


def _wall(top: float, bottom: float = -500.0) -> np.ndarray:
    """Hits every 5 mm along x = 150 from `bottom` to `top`."""
    y = np.arange(bottom, top + 1e-9, 5.0)
    return np.column_stack([np.full(len(y), 150.0), y])


def test_with_nothing_seen_the_robot_aims_at_the_target():
    m = _map()
    point, planned = m.aim(0.0, np.array([[0.0, 0.0, 0.0]]), TARGET, np.array([True]))
    assert np.array_equal(point, TARGET) and not planned[0]


def test_the_plan_goes_round_the_end_of_a_seen_wall():
    """A wall of hits across the straight way, open above y = 40: the path round its end, the blocked disc of
    radius 25 about the last hit, is at least 2 hypot(150, 65) long (through (150, 65)); the 8-neighbour
    grid lengthens a straight line by at most sqrt(4 - 2 sqrt 2) - 1 < 8.3 %; the waypoint lies up that way."""
    m = _map()
    points = _wall(40.0)
    m.mark(np.zeros(len(points), dtype=int), points)
    here = np.array([[0.0, 0.0, 0.0]])
    point, planned = m.aim(0.0, here, TARGET, np.array([True]))
    assert planned[0]
    g = m.g[0][tuple(m.cell_of(START)[0])]
    shortest = 2 * math.hypot(150.0, 65.0)
    assert shortest - 10.0 <= g <= shortest * 1.083 + 10.0  # a cell's rounding either end
    assert point[0, 1] > 0 and 0 < np.hypot(*point[0]) <= 60.0 * math.sqrt(2) + 1e-9
    # the same wall open below instead: the waypoint goes down
    m = _map()
    points = _wall(500.0, -40.0)
    m.mark(np.zeros(len(points), dtype=int), points)
    point, _ = m.aim(0.0, here, TARGET, np.array([True]))
    assert point[0, 1] < 0


def test_a_closed_wall_leaves_the_target_as_the_aim_and_replans_are_spaced():
    m = _map()
    points = _wall(500.0)
    m.mark(np.zeros(len(points), dtype=int), points)
    here = np.array([[0.0, 0.0, 0.0]])
    point, planned = m.aim(0.0, here, TARGET, np.array([True]))
    assert np.array_equal(point, TARGET) and not planned[0]  # no path in the map: as without one
    assert m.planned_at[0] == 0.0
    m.mark(np.array([0]), np.array([[100.0, 100.0]]))  # a new hit: the plan is stale, but replans wait
    m.aim(0.2, here, TARGET, np.array([True]))
    assert m.planned_at[0] == 0.0
    m.aim(0.5, here, TARGET, np.array([True]))
    assert m.planned_at[0] == 0.5


def test_a_hit_is_the_sensor_axis_point_at_its_measured_distance():
    model = robust.sensor_model(SensorModel())
    m = _map(inflate=0.0)
    estimate = np.full((1, 8), model.d_max)
    estimate[0, 2] = 30.0  # the front-left sensor (mount 13 deg, pointing 10 deg)
    m.add_hits(np.array([[0.0, 0.0, 0.0]]), estimate, model, np.array([True]))
    x = 35 * math.cos(math.radians(13)) + 30 * math.cos(math.radians(10))
    y = 35 * math.sin(math.radians(13)) + 30 * math.sin(math.radians(10))
    assert np.argwhere(m.blocked[0]).tolist() == [m.cell_of(np.array([[x, y]]))[0].tolist()]


@pytest.mark.parametrize("text, needle", [
    ("cell = 1.0", "cell"), ("enabled = 1", "enabled"), ("inflate = -3.0", "inflate"), ("replan = nan", "replan"),
])
def test_bad_map_settings_are_located(text, needle):
    source = ('name = "m"\n[target]\nkind = "line"\nstart = [0.0, 0.0]\nend = [100.0, 0.0]\nspeed = 10.0\n'
              '[robot]\nstart = [0.0, 100.0]\n[map]\n' + text + "\n")
    with pytest.raises(ScenarioError) as info:
        loads_scenario(source, "m.toml")
    found = [(d.span.line if d.span else None, d.message) for d in info.value.diagnostics]
    assert any(needle in message and line == 10 for line, message in found), found  # 10: the key's line


def test_the_free_way_lets_a_robot_beside_obstacles_attract_where_it_timed_out(monkeypatch):
    """clutter_30 seed 45, T1: with an obstacle beside the way (front or side within d_on) the previous stack
    avoided, following the arena wall away from the target, and timed out (at 60 s too); with the way toward
    the target free (WAY mm) it attracts and captures at 20.2 s. Run for 21 s."""
    lay = layout("clutter_30", 45)
    assert lay.feasible
    short = lay.scenario.model_copy(update={"control": lay.scenario.control.model_copy(update={"t_max": 21.0})})
    done = simulate([short], [lay.seed], Options(kind="t1")).metrics[0]
    monkeypatch.setattr(robust, "WAY", 0.0)  # the rule off: the previous round's stack
    before = simulate([short], [lay.seed], Options(kind="t1")).metrics[0]
    assert before["outcome"] == "timeout" and not before["collision"]
    assert done["outcome"] == "done" and done["min_clearance"] > 0, done



def test_the_map_without_scipy_is_a_located_error(monkeypatch):
    """scipy is the `map` extra: `[map] enabled = true` without it says so at the key, not mid-run."""
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "scipy" else real(name, *a))
    source = ('name = "m"\n[target]\nkind = "line"\nstart = [0.0, 0.0]\nend = [100.0, 0.0]\nspeed = 10.0\n'
              '[robot]\nstart = [0.0, 100.0]\n[map]\nenabled = true\n')
    with pytest.raises(ScenarioError) as info:
        loads_scenario(source, "m.toml")
    assert any("pip install 'fuzzyrules[map]'" in d.message for d in info.value.diagnostics)
    monkeypatch.setattr(importlib.util, "find_spec", real)
    assert loads_scenario(source, "m.toml").map.enabled
