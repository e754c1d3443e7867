"""The robust stack's boundary-following escape (`fuzzyrules.sim.escape`): its geometry and law, the
`[escape]` settings' located errors, a U-trap that the reactive stack cannot leave and the escape solves,
and no chatter between the modes."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzyrules.robot.sensors import SensorModel
from fuzzyrules.robot.world import Worlds, clearance
from fuzzyrules.sim import escape, robust
from fuzzyrules.sim.families import layout
from fuzzyrules.sim.loop import Options, simulate
from fuzzyrules.sim.planner import plan
from fuzzyrules.sim.result import APPROACH, FOLLOW, TRACK
from fuzzyrules.sim.scenario import Escape, ScenarioError, loads_scenario

# one worker runs the module: its module-scoped runs are made once, not once a worker
pytestmark = pytest.mark.xdist_group("escape")

MODEL = robust.sensor_model(SensorModel())
FAR = MODEL.d_max


def test_free_along_the_heading_is_the_governors_free_distance_ahead():
    """With the back pair seeing nothing, the translation along angle 0 is the governor's `ahead`."""
    rng = np.random.default_rng(3)
    estimate = np.where(rng.random((50, 8)) < 0.5, rng.uniform(0.0, FAR, (50, 8)), FAR)
    estimate[:, 6:] = FAR
    ahead, _ = robust.free_distance(estimate, MODEL, 35.0)
    assert np.array_equal(escape.free_along(estimate, MODEL, 35.0, np.zeros(50)), ahead)


def test_free_along_sees_a_wall_on_its_own_side_only():
    estimate = np.full((1, 8), FAR)
    estimate[0, 0] = 10.0  # the left side sensor (90 deg) reads a wall 10 mm away
    left = escape.free_along(estimate, MODEL, 35.0, np.array([np.pi / 2]))
    right = escape.free_along(estimate, MODEL, 35.0, np.array([-np.pi / 2]))
    # the point straight out of the sensor lies at R sin 68 deg + 10 along +y; the grown body (R + 2) meets
    # it after that minus R + 2, less STOP; the cone's other rays can only lie nearer
    axis = 35 * np.sin(np.radians(68)) + 10.0 - 37.0 - robust.STOP[0]
    assert 0 < left[0] <= axis + 1e-9 and right[0] == np.inf


def _command(side, **seen):
    estimate = np.full((1, 8), FAR)
    for key, value in seen.items():
        estimate[0, int(key[1:])] = value
    state = escape.State.start(1)
    state.side = np.array([float(side)])
    v_r, v_l = escape.command(np.array([FOLLOW]), np.zeros(1), np.zeros(1), state, estimate, np.array([np.inf]),
                              escape.Params.of([Escape()]), 35.0, 53.0)
    return (v_r[0] + v_l[0]) / 2, (v_r[0] - v_l[0]) / 53.0


@pytest.mark.parametrize("side", [1, -1])
def test_the_follower_keeps_its_boundary_at_the_clearance(side):
    params = Escape()
    near, far = params.clearance - 8.0, params.clearance + 8.0
    j = 0 if side > 0 else 5
    v, w = _command(side, **{f"d{j}": far})
    assert v == params.speed and w * side == pytest.approx(escape.K * 8.0)  # too far: turns toward it
    v, w = _command(side, **{f"d{j}": near})
    assert v == params.speed and w * side == pytest.approx(-escape.K * 8.0)  # too near: turns away
    v, w = _command(side)
    # lost: rounds the corner on the circle of radius R + c / 2 (45 mm: it turns into a 80 mm gap)
    assert w * side == pytest.approx(params.speed / (35.0 + params.clearance / 2))
    v, w = _command(side, d2=params.clearance, d3=FAR)
    assert v == 0.0 and w * side == -escape.W_AWAY  # blocked ahead: turns away in place


@pytest.mark.parametrize(
    "text, needle",
    [
        ("clearance = 60.0", "escape.clearance: Input should be less than 60"),
        ("stall = true", "escape.stall: Input should be a valid number, not a boolean"),
        ("stall = -1.0", "escape.stall: Input should be greater than 0"),
        ("min_follow = 8.0\nmax_follow = 4.0", "min_follow must be below max_follow"),
        ("speed = 1e400", "escape.speed"),
        ("side = 1", "escape.side: unknown key"),
        ("enabled = 1", "escape.enabled: Input should be a valid boolean"),
    ],
)
def test_bad_escape_settings_are_located(text, needle):
    source = f'name = "t"\n[target]\nkind = "circle"\ncenter = [200.0, 200.0]\nradius = 80.0\n[escape]\n{text}\n'
    with pytest.raises(ScenarioError) as info:
        loads_scenario(source, "bad.toml")
    found = [(d.span.line if d.span else None, d.message) for d in info.value.diagnostics]
    assert any(needle in message and line is not None and line >= 6 for line, message in found), found  # 6: [escape]


def _u_trap():
    """The first u_trap layout whose target the planner can reach: a U between robot and target."""
    return next(lay for lay in (layout("u_trap", seed) for seed in range(20)) if lay.feasible)


CLUTTER = (0, 7)  # clutter_30 layouts where the escape runs several episodes


@pytest.fixture(scope="module")
def runs():
    """Per type, one batch: the U-trap without and with the escape, then two dense-clutter layouts."""
    lay = _u_trap()
    off = lay.scenario.model_copy(update={"escape": Escape(enabled=False)})
    clutter = [layout("clutter_30", seed) for seed in CLUTTER]
    scenarios = [off, lay.scenario] + [c.scenario for c in clutter]
    seeds = [lay.seed, lay.seed] + list(CLUTTER)
    return lay, {kind: simulate(scenarios, seeds, Options(kind=kind)) for kind in ("t1", "it2")}


@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_the_escape_solves_a_u_trap_the_reactive_stack_cannot_leave(runs, kind):
    lay, results = runs
    result = results[kind]
    without, m = result.metrics[0], result.metrics[1]
    assert without["outcome"] == "timeout" and FOLLOW not in result.mode[:, 0]
    assert m["outcome"] == "done" and m["min_clearance"] > 0, m
    mode = result.mode[:, 1]
    assert (mode == FOLLOW).any() and np.isin(mode, (TRACK, APPROACH)).any()
    # it left the boundary for good outside the box around the U's three walls
    walls = np.array(lay.scenario.world.rectangles)[:, :4]
    x0, x1 = (walls[:, 0] - walls[:, 2] / 2).min(), (walls[:, 0] + walls[:, 2] / 2).max()
    y0, y1 = (walls[:, 1] - walls[:, 3] / 2).min(), (walls[:, 1] + walls[:, 3] / 2).max()
    x, y = result.pose[np.flatnonzero(mode == FOLLOW)[-1] + 1, 1, :2]
    assert not (x0 < x < x1 and y0 < y < y1), (x, y)


def _episodes(mode, t):
    """(start, end) times of the follow episodes in one robot's mode log."""
    on = np.concatenate([[False], mode == FOLLOW, [False]])
    edges = np.flatnonzero(np.diff(on.astype(int)))
    return [(t[a], t[min(b, len(t) - 1)]) for a, b in zip(edges[::2], edges[1::2])]


def test_no_chatter_between_follow_and_the_reactive_modes(runs):
    """Between the end of a follow episode and the start of the next lie at least `stall` s (so at most one
    episode per `stall` s), in the U-trap and in dense clutter, where the escape starts several episodes."""
    _, results = runs
    stall = Escape().stall
    for result in results.values():
        assert not any(m["collision"] for m in result.metrics)
        counts = []
        for i in range(1, result.n):
            episodes = _episodes(result.mode[:, i], result.t)
            gaps = [b[0] - a[1] for a, b in zip(episodes, episodes[1:])]
            assert all(g >= stall - 1e-9 for g in gaps), gaps
            assert len(episodes) <= result.t[-1] / stall + 1
            counts.append(len(episodes))
        assert max(counts) >= 2  # the bound was put to the test


def _bay(width: float = 110.0, back: float = 10.0):
    """A bay (hand-made): two 100 mm walls `width` apart and a back wall across them; the target drives in
    and parks `back` mm (body clearance) from the back wall, 20 mm from the sides: within d_on of three walls."""
    lo, hi = 200.0 - width / 2 - 10.0, 200.0 + width / 2 + 10.0
    goal = 400.0 - 35.0 - back
    return loads_scenario(f'''name = "bay"
[robot]
start = [0.0, 200.0]
heading = 0.0
[target]
kind = "line"
start = [{goal - 60.0}, 200.0]
end = [{goal}, 200.0]
speed = 20.0
[world]
arena = [-100.0, -100.0, 600.0, 600.0]
rectangles = [[350.0, {lo}, 100.0, 20.0], [350.0, {hi}, 100.0, 20.0], [410.0, 200.0, 20.0, {width + 40.0}]]
''', "bay.toml"), (goal, 200.0)


@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_a_target_parked_in_a_bay_is_approached_and_captured(kind, monkeypatch):
    """The reactive stack only avoids near the bay (obstacles within d_on all round the parked target) and times
    out; the escape's approach rule (a stopped target within the capture distance, the way to it free) drives
    in. Before that rule the escape's boundary follower timed out here too (T1 and IT2). (The free way of
    `robust.WAY` drives in without the escape too: the reactive stack here is the one without it.)"""
    s, goal = _bay()
    world = s.build_world()
    assert plan(world, s.robot.start, goal, 35.0).feasible
    gap = float(clearance(Worlds.of(world, 1), np.array([[goal]]))[0][0]) - 35.0
    assert gap == pytest.approx(10.0)  # the parked target's body clearance: the back wall
    off = s.model_copy(update={"escape": Escape(enabled=False)})
    with monkeypatch.context() as patch:
        patch.setattr(robust, "WAY", 0.0)
        without = simulate([off], [0], Options(kind=kind)).metrics[0]
        result = simulate([s], [0], Options(kind=kind))
    m = result.metrics[0]
    assert without["outcome"] == "timeout" and not without["collision"]
    assert m["outcome"] == "done" and m["min_clearance"] > 0, m
    assert APPROACH in result.mode[:, 0]
    end = result.pose[-1, 0, :2]
    assert np.hypot(*(end - np.array(goal))) < s.control.epsilon


def test_the_governor_bounds_a_turning_command_along_its_chord():
    """A command turning at w drives an arc whose chord lies at w Tc / 2 from the heading: the governor asks
    `along` for the free translation there (and at pi + w Tc / 2 reversing) and bounds the speed by it."""
    asked = []

    def along(angle):
        asked.append(np.array(angle))
        return np.where(np.abs(angle) > 1e-12, 2.0, np.inf)  # 2 mm free along any chord but the heading's

    period, base = 0.05, 53.0
    v_r, v_l = robust.govern(np.array([60.0, 40.0]), np.array([40.0, 40.0]), np.array([100.0, 100.0]),
                             np.array([100.0, 100.0]), np.array([False, False]), period, base, along)
    w = 20.0 / base  # robot 0 turns: v 50, w = (60 - 40) / 53
    np.testing.assert_allclose(asked[0], [w * period / 2, 0.0])
    v0 = (v_r[0] + v_l[0]) / 2
    assert v0 == pytest.approx(robust.GAIN * 2.0 / period) and (v_r[0] - v_l[0]) / base == pytest.approx(w)
    assert v_r[1] == v_l[1] == 40.0  # straight: the heading's free distance (100 mm) allows it
    asked.clear()
    tight = lambda angle: asked.append(np.array(angle)) or np.full(len(angle), 1.0)  # noqa: E731 (1 mm free)
    v_r, v_l = robust.govern(np.array([-10.0]), np.array([-20.0]), np.array([100.0]), np.array([100.0]),
                             np.array([True]), period, base, tight)
    np.testing.assert_allclose(asked[-1], [np.pi + 10.0 / base * period / 2])  # reversing: the chord behind
    assert (v_r[0] + v_l[0]) / 2 == pytest.approx(-robust.GAIN * 1.0 / period)  # -15 bounded to -10 mm/s


def test_a_robot_wedged_between_discs_does_not_stand_still():
    """clutter_30 seed 15, T1: the robot wedged between discs with its front free read as a passage, where
    the escape does not start, and stood still in avoidance for 54 s (wheels 0, 0). A passage now needs the
    robot to creep (CREEP mm within `stall` s); wedged, it escapes."""
    lay = layout("clutter_30", 15)
    result = simulate([lay.scenario], [lay.seed], Options(kind="t1"))
    still = (np.abs(result.wheels[:, 0]).sum(axis=1) < 1e-9) & result.active[:, 0]
    longest, run = 0, 0
    for s in still:
        run = run + 1 if s else 0
        longest = max(longest, run)
    period = lay.scenario.control.period
    assert longest * period <= Escape().stall + 1.0, longest * period
    assert FOLLOW in result.mode[:, 0] and not result.metrics[0]["collision"]
