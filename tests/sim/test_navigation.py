"""The robust stack on the issue-14 layout families: never a collision from a collision-free start, a clean
timeout where no path exists, less chatter than the paper's stack, and the governor's geometry.

The sample is small by default (2 layouts per family, both types, about 20 s); set FUZZYRULES_NAV_SEEDS=N for N
layouts per family (the README's figures come from `benchmarks/navigation.py --seeds 60`).
"""

from __future__ import annotations

import os

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules.robot.sensors import SensorModel
from fuzzyrules.robot.world import Worlds, clearance
from fuzzyrules.sim import robust
from fuzzyrules.sim.families import FAMILIES, layouts
from fuzzyrules.sim.loop import Options, simulate
from fuzzyrules.sim.result import TRACK
from fuzzyrules.sim.scenario import load_scenario

from ..conftest import ROOT, RULES_DIR

# one worker runs the module: its module-scoped runs are made once, not once a worker
pytestmark = pytest.mark.xdist_group("navigation")

SEEDS = int(os.environ.get("FUZZYRULES_NAV_SEEDS", "2"))


@pytest.fixture(scope="module")
def sample():
    """Every family's first SEEDS layouts, run by T1 and IT2 (one lockstep batch per shared setup)."""
    everything = [layout for family in FAMILIES for layout in layouts(family, range(SEEDS))]
    batches: dict[bool, list] = {}
    for layout in everything:
        batches.setdefault(layout.family == "noisy", []).append(layout)  # noisy has its own sensors
    runs = []
    for batch in batches.values():
        for kind in ("t1", "it2"):
            result = simulate([b.scenario for b in batch], [b.seed for b in batch], Options(kind=kind))
            runs += [(b, kind, m) for b, m in zip(batch, result.metrics)]
    return runs


def test_every_start_is_collision_free(sample):
    for layout, _, _ in sample:
        s = layout.scenario
        assert clearance(Worlds.of(s.build_world(), 1), [s.robot.start])[0] >= s.robot.radius


def test_no_collision_at_all(sample):
    hits = [(b.scenario.name, kind, m["time_of_collision"]) for b, kind, m in sample if m["collision"]]
    assert hits == []
    assert all(m["min_clearance"] >= 0 for _, _, m in sample)


def test_infeasible_layouts_end_in_a_clean_timeout(sample):
    infeasible = [(b, m) for b, _, m in sample if not b.feasible]
    assert infeasible  # corridor_60 at least
    assert all(m["outcome"] == "timeout" for _, m in infeasible)


def test_feasible_layouts_mostly_succeed(sample):
    """At least 90 % of the feasible layouts of the non-trap families succeed (issue 14's target), in the sample."""
    runs = [m for b, _, m in sample if b.feasible and not b.trap]
    assert sum(m["success"] for m in runs) >= 0.9 * len(runs), [
        (b.scenario.name, kind, m["outcome"]) for b, kind, m in sample if b.feasible and not b.trap and not m["success"]]


def _turn_flips(result, i):
    """Turn-sign flips per second and the share of reversing periods, over the tracking ticks of robot i."""
    r = result.robot(i)
    tracking = r["mode"] == TRACK
    turn = np.sign(r["wheels"][:, 0] - r["wheels"][:, 1])
    both = tracking[1:] & tracking[:-1]
    seconds = both.sum() * 0.05
    flips = np.count_nonzero((turn[1:] != turn[:-1]) & both) / seconds
    return flips, float(np.mean(r["wheels"][tracking].sum(axis=1) < 0))


def test_the_target_filter_bounds_the_tracking_chatter():
    """Fig. 13 with 3 mm of target-measurement noise: the paper's tracker flips its turn about 10 times a second
    and reverses in about a quarter of the periods; the robust stack's filtered tracker flips at most 6.5 times
    a second and never reverses."""
    s = load_scenario(ROOT / "scenarios" / "fig13_safe_circle.toml")
    seeds = [0, 1, 2, 3]
    paper = simulate([s] * 4, seeds, Options(kind="t1", preset="paper", target_noise=3.0))
    hardened = simulate([s] * 4, seeds, Options(kind="t1", target_noise=3.0))
    for i in range(4):
        (flips_paper, back_paper), (flips, back) = _turn_flips(paper, i), _turn_flips(hardened, i)
        assert flips_paper > 8.0 and back_paper > 0.15  # it chatters today
        assert flips <= 6.5 and back == 0.0 and hardened.metrics[i]["success"]


def test_the_free_distance_of_a_wall_straight_ahead():
    """Sensors 2 and 3 read d to a wall across the heading: a point of the front cones' axis lies at
    x = R cos 13 deg + d cos 10 deg, and the body (grown by 3 mm) meets it after x - sqrt(38^2 - y^2)."""
    model = robust.sensor_model(SensorModel())
    far = np.full((1, 8), model.d_max)
    assert robust.free_distance(far, model, 35.0) == (np.inf, np.inf)
    d = 20.0
    seen = far.copy()
    seen[0, 2:4] = d
    ahead, behind = robust.free_distance(seen, model, 35.0)
    y = 35 * np.sin(np.radians(13)) + d * np.sin(np.radians(10))
    x = 35 * np.cos(np.radians(13)) + d * np.cos(np.radians(10))
    axis = x - np.sqrt(38.0**2 - y**2) - 4.0
    assert 0 < ahead[0] <= axis + 1e-9 and behind[0] == np.inf  # the cone's other rays may lie nearer


def test_the_governor_keeps_the_turn_and_bounds_the_speed():
    v_r, v_l = robust.govern(np.array([60.0, 60.0]), np.array([20.0, 20.0]), np.array([0.0, 100.0]),
                             np.array([50.0, 50.0]), np.array([False, False]), 0.05, 53.0)
    assert v_r[0] == pytest.approx(20.0) and v_l[0] == pytest.approx(-20.0)  # blocked: turns in place
    assert v_r[1] == 60.0 and v_l[1] == 20.0  # free: unchanged
    v_r, v_l = robust.govern(np.array([-40.0, -40.0]), np.array([-40.0, -40.0]), np.array([100.0] * 2),
                             np.array([100.0] * 2), np.array([True, False]), 0.05, 53.0)
    assert v_r[0] == v_l[0] == -robust.V_BACK and v_r[1] == v_l[1] == 0.0  # only avoidance reverses, slowly


@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_robust_avoidance_stops_turns_in_place_and_backs_up(kind):
    ev = fuzzyrules.compile(fuzzyrules.load(RULES_DIR / "avoidance_robust.rules"), "avoidance", kind)

    def wheels(tie=1.0, **seen):
        inputs = {f"d{j}": np.array([seen.get(f"d{j}", 60.0)]) for j in range(8)}
        out = ev.evaluate({**inputs, "tie": np.array([tie])})
        return float(out["VR"][0]), float(out["VL"][0])

    vr, vl = wheels()
    # free: straight on (IT2: the front's upper membership of Med leans it a little toward the tie side)
    assert min(vr, vl) > 35 and abs(vr - vl) < 10
    vr, vl = wheels(d2=2.0, d3=2.0)
    assert vr < -30 and vl < -30  # touching ahead: backs up
    vr, vl = wheels(d2=2.0, d3=2.0, d6=2.0, d7=2.0, tie=-1.0)
    assert vr == pytest.approx(-vl, abs=2.0) and vr < -30  # boxed in front and back: turns in place, right
    vr, vl = wheels(d0=10.0, d5=10.0)
    assert 10 < min(vr, vl) and max(vr, vl) < 30 and abs(vr - vl) < 10  # walls on both sides (a corridor): slowly on
