"""The closed loop of the paper's Fig. 2, for a batch of robots stepped in lockstep.

Every controller period: read the IR ring, measure the target, evaluate the attraction controller and
the avoidance hierarchy (T1 or IT2, batched over all robots), select the action with hysteresis
(PAPER-NOTES 3.3), compute the sliding-mode or final-approach command where it applies, saturate
the wheels, then integrate the exact arcs of eq. 1 over the period in steps of dt, checking for
collisions at every step. One robot is a batch of one; a robot's noise depends only on its seed.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np

import fuzzyrules
from fuzzyrules.control import approach, sliding_mode
from fuzzyrules.errors import CompileError, error
from fuzzyrules.robot.kinematics import advance, arc, saturate_wheels, unicycle_to_wheels, wrap
from fuzzyrules.robot.sensors import SensorModel, read
from fuzzyrules.robot.world import Worlds, clearance
from fuzzyrules.sim import escape, noise, robust, sensormap
from fuzzyrules.sim.limits import LIMITS
from fuzzyrules.sim.metrics import compute_metrics
from fuzzyrules.sim.result import APPROACH, ATTRACT, AVOID, COLLIDED, DONE, TIMEOUT, TRACK, SimResult
from fuzzyrules.sim.scenario import Scenario, target_spec
from fuzzyrules.sim.target import Targets, final_point, path_points

# noise streams: one per source, so that adding a source never changes another's draws
SENSOR_NOISE, TARGET_NOISE, WHEEL_SLIP, SENSOR_OFFSET = 1, 2, 3, 4
FRONT_AND_SIDES = slice(0, 6)  # sensors 0..5 trigger obstacle mode; the back pair only acts in the hierarchy


PRESETS = ("robust", "paper")
"""Navigation stacks: `paper` is the paper's method as first reproduced (bit for bit), `robust` the default."""
@dataclass(frozen=True)
class Options:
    """What a comparison sweeps, on top of the scenario: the stack, the controller type and the uncertainties."""

    kind: str = "t1"
    fou_scale: float = 1.0
    reducer: str | None = None
    sensor_noise: float | None = None  # raw counts; None: the scenario's
    target_noise: float | None = None  # mm; None: the scenario's
    wheel_slip: float | None = None  # fraction; None: the scenario's
    preset: str = "robust"


def check_options(options: Options) -> None:
    """Refuse a preset or type that does not exist and option values that are not finite or out of range."""
    problems = []
    if options.preset not in PRESETS:
        problems.append(error(f"unknown preset {options.preset!r}", hint=f"one of: {', '.join(PRESETS)}"))
    if options.kind not in ("t1", "it2"):
        problems.append(error(f"unknown controller type {options.kind!r}", hint="one of: t1, it2"))
    for name, limit in LIMITS.items():
        value = getattr(options, name)
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
            problems.append(error(f"{name.replace('_', '-')}: expected a number, got {value!r}"))
        elif not (np.isfinite(value) and 0 <= value <= limit):
            problems.append(error(f"{name.replace('_', '-')}: expected a finite number in [0, {limit:g}], "
                                  f"got {value!r}"))
    if problems:
        raise CompileError(problems)


SHARED = ("control", "sliding_mode", "approach", "disturbances", "sensors", "map")
"""Scenario sections that every scenario of one lockstep batch must share."""


def _shared(scenarios: Sequence[Scenario]) -> Scenario:
    """Scenarios of one batch must share timing, gains and robot body (they step in lockstep)."""
    first = scenarios[0]
    for s in scenarios[1:]:
        for part in SHARED:
            if getattr(s, part) != getattr(first, part):
                raise CompileError([error(f"scenarios '{first.name}' and '{s.name}' differ in [{part}]: "
                                          "one batch steps in lockstep and shares it")])
        if (s.robot.wheel_base, s.robot.radius, s.robot.wheel_max) != (
                first.robot.wheel_base, first.robot.radius, first.robot.wheel_max):
            raise CompileError([error(f"scenarios '{first.name}' and '{s.name}' have different robots")])
    return first


def _avoidance_path(s: Scenario, preset: str):
    """The scenario's avoidance rules; the robust stack's own file when the scenario names none."""
    path = s.rules_path("avoidance")
    return path.with_name(robust.RULES) if preset == "robust" and s.rules.avoidance is None else path


def _evaluators(scenarios: Sequence[Scenario], options: Options, *, documents: Mapping | None = None):
    """Compiled controllers, one per distinct rules file, and the robots using each; a file in `documents`
    (path -> its loaded `Document`) is not read again."""
    documents = documents or {}
    groups: dict[tuple, list[int]] = {}
    for i, s in enumerate(scenarios):
        key = (s.rules_path("attraction"), s.rules.attraction_controller, _avoidance_path(s, options.preset),
               s.rules.avoidance_system)
        groups.setdefault(key, []).append(i)
    compiled: dict[tuple, object] = {}  # one evaluator per (file, controller): groups share it (`_by_controller`)

    def evaluator(path, name):
        if (str(path), name) not in compiled:
            compiled[str(path), name] = fuzzyrules.compile(documents.get(str(path)) or fuzzyrules.load(path), name,
                                                           kind=options.kind, fou_scale=options.fou_scale,
                                                           reducer=options.reducer)
        return compiled[str(path), name]

    return [(evaluator(att_path, att_name), evaluator(avo_path, avo_name), np.array(robots))
            for (att_path, att_name, avo_path, avo_name), robots in groups.items()]


def _by_controller(controllers, part: int) -> list:
    """(controller, its robots) for each distinct controller of `controllers`' groups (by identity): a controller
    that several groups share (the avoidance system when only attraction differs) runs once over all its robots.
    Robots are independent, so this changes no bit; it saves one evaluation per extra group and tick."""
    merged: dict[int, tuple] = {}
    for group in controllers:
        merged.setdefault(id(group[part]), (group[part], []))[1].append(group[2])
    return [(c, np.sort(np.concatenate(robots))) for c, robots in merged.values()]


def simulate(scenarios: Sequence[Scenario], seeds: Sequence[int], options: Options = Options(),
             progress: Callable[[float, float], None] | None = None, documents: Mapping | None = None) -> SimResult:
    """Simulate robot i in `scenarios[i]` with noise seed `seeds[i]`, all in lockstep.

    Args:
        scenarios: N scenarios sharing [control], [sliding_mode], [approach], [sensors], [disturbances].
        seeds: N seeds (same seed, same noise: bit-identical results, whatever the rest of the batch).
        options: controller type, fou_scale and uncertainty overrides.
        progress: called with (t, t_max) after every controller period.
        documents: rules files already loaded (path -> `Document`), e.g. a tune's candidates.

    Returns:
        The logged signals and the metrics of every robot.
    """
    check_options(options)
    scenarios = list(scenarios)
    n = len(scenarios)
    seeds = np.asarray(seeds, dtype=np.uint64).reshape(n)
    setup = _shared(scenarios)
    c, body = setup.control, setup.robot
    sigma = setup.sensors.noise if options.sensor_noise is None else options.sensor_noise
    target_sigma = np.array([s.target.measurement_noise if options.target_noise is None else options.target_noise
                             for s in scenarios])
    slip = setup.disturbances.wheel_slip if options.wheel_slip is None else options.wheel_slip
    offsets = np.asarray(setup.sensors.offsets) + setup.sensors.offset_spread * (
        2 * noise.uniform(seeds, SENSOR_OFFSET, 0, 8) - 1)
    model = SensorModel(sigma=sigma, offset=offsets, aperture=np.radians(setup.sensors.aperture_deg),
                        n_rays=setup.sensors.rays, range_max=setup.sensors.range, radius=body.radius)
    hardened = options.preset == "robust"
    if hardened:
        model = robust.sensor_model(model)
    avoid_since = np.zeros(n)  # robust: when the current avoidance episode began [s]
    filtered = None  # robust: the filtered target position (N, 2)
    stuck = escape.State.start(n)  # robust: the boundary-following escape's bookkeeping
    escaping = escape.Params.of([s.escape for s in scenarios])
    smc = sliding_mode.SlidingModeParams(**{k: v for k, v in setup.sliding_mode.model_dump().items()
                                            if v is not None})
    goto = approach.ApproachParams(**setup.approach.model_dump())
    worlds = Worlds.stack([s.build_world() for s in scenarios], np.arange(n))
    specs = [target_spec(s.target) for s in scenarios]
    targets = Targets.from_specs(specs)
    finals = np.array([final_point(spec) for spec in specs])
    # `_evaluators(scenarios, options)` is also a seam (tests swap in C controllers): documents only when given
    controllers = (_evaluators(scenarios, options, documents=documents) if documents
                   else _evaluators(scenarios, options))
    attractions, avoidances = _by_controller(controllers, 0), _by_controller(controllers, 1)

    pose = np.array([[*s.robot.start, s.robot.heading] for s in scenarios], dtype=float)
    first = targets.at(np.zeros(n))
    mapping = setup.map
    charted = (sensormap.SensorMap(pose[:, :2], np.column_stack([first.x, first.y]), mapping.cell,
                                   mapping.inflate, mapping.lookahead, mapping.replan)
               if hardened and mapping.enabled else None)  # robust: the sensor map (`fuzzyrules.sim.sensormap`)
    mode = np.full(n, ATTRACT)
    tie = np.ones(n)
    substeps = int(round(c.period / c.dt))
    ticks = int(np.ceil(c.t_max / c.period))
    log = _Log(ticks + 1, n)
    path = np.zeros((n, 2))  # reactive, deliberative [mm]
    everyone = np.arange(n)
    min_clearance = clearance(worlds, pose[:, :2]) - body.radius  # the start pose counts too
    finished_at = np.full(n, np.nan)

    for k in range(ticks + 1):
        t = k * c.period
        ref = targets.at(np.full(n, t))
        readings = read(worlds, pose, model, noise.normal(seeds, SENSOR_NOISE, k, 8) if sigma > 0 else None)
        estimate = readings.estimate
        seen = noise.normal(seeds, TARGET_NOISE, k, 2) * target_sigma[:, None]
        dx, dy = ref.x + seen[:, 0] - pose[:, 0], ref.y + seen[:, 1] - pose[:, 1]
        distance = np.hypot(dx, dy)
        bearing = wrap(np.arctan2(dy, dx) - pose[:, 2])
        aim = bearing  # robust with `[map] enabled`: toward the sensor map's waypoint
        if charted is not None:
            running = (mode != DONE) & (mode != COLLIDED) & (mode != TIMEOUT)
            charted.add_hits(pose, estimate, model, running)
            point, _ = charted.aim(t, pose, np.column_stack([pose[:, 0] + dx, pose[:, 1] + dy]),
                                running & np.isin(mode, (ATTRACT, AVOID)))
            aim = wrap(np.arctan2(point[:, 1] - pose[:, 1], point[:, 0] - pose[:, 0]) - pose[:, 2])
        side = np.where(aim >= 0, 1.0, -1.0)
        tie = np.where(mode == AVOID, tie, side)  # latched at the start of an obstacle episode

        fuzzy_wheels = np.zeros((n, 4))  # VR_a, VL_a, VR_o, VL_o
        danger = np.zeros(n)
        for attraction, robots in attractions:
            att = attraction.evaluate({"d": distance[robots], "phi": np.clip(aim[robots], -np.pi / 2, np.pi / 2)})
            fuzzy_wheels[robots, :2] = np.column_stack([att["VR"], att["VL"]])
        for avoidance, robots in avoidances:
            inputs = {f"d{j}": estimate[robots, j] for j in range(8)}
            signals = avoidance.evaluate_signals({**inputs, "tie": tie[robots]})
            fuzzy_wheels[robots, 2:] = np.column_stack([signals["w.VR"], signals["w.VL"]])
            danger[robots] = np.max([signals[f"s{j}.I"] for j in range(6)], axis=0)

        running = (mode != DONE) & (mode != COLLIDED) & (mode != TIMEOUT)
        near = np.hypot(pose[:, 0] - finals[:, 0], pose[:, 1] - finals[:, 1])
        if hardened:
            ahead, behind = robust.free_distance(estimate, model, body.radius)
            before = mode
            toward = robust.free_along(estimate, model, body.radius, aim)  # the free way (robust.WAY)
            # not while hugging an obstacle (a front or side reading below escape.NEAR within escape.HUG s), as
            # the escape's approach rule: a box corner between the cones' rays reads several mm too far there
            way = ((robust.WAY > 0) & (np.abs(aim) <= np.pi / 2) & (toward >= np.minimum(robust.WAY, distance))
                   & (t - stuck.near_at >= escape.HUG))
            mode = _select_robust(mode, running, estimate[:, FRONT_AND_SIDES].min(axis=1), danger, distance,
                                  ref.stopped, near, c, ahead, t - avoid_since, way)
            mode = escape.select(stuck, mode, running, t, pose, distance, bearing, estimate, model, body.radius,
                                 escaping, ahead, ref.stopped, c.d_track)
            avoid_since = np.where((mode == AVOID) & (before != AVOID), t, avoid_since)
        else:
            mode = _select(mode, running, estimate[:, FRONT_AND_SIDES].min(axis=1), danger, distance, ref.stopped,
                           near, c)
        finished_at = np.where((mode == DONE) & np.isnan(finished_at), t, finished_at)

        measured = replace(ref, x=ref.x + seen[:, 0], y=ref.y + seen[:, 1])  # the controllers see the measurement
        if hardened:
            filtered = robust.filter_target(filtered, np.column_stack([measured.x, measured.y]),
                                            np.column_stack([ref.xdot, ref.ydot]), c.period)
            measured = replace(measured, x=filtered[:, 0], y=filtered[:, 1])
        v_r, v_l = _command(mode, pose, measured, finals, fuzzy_wheels, smc, goto, body.wheel_base)
        if hardened:
            v_r, v_l = escape.command(mode, v_r, v_l, stuck, estimate, ahead, escaping, body.radius, body.wheel_base)
        v_r, v_l = saturate_wheels(v_r, v_l, body.wheel_max)
        if hardened:
            v_r, v_l = robust.govern(v_r, v_l, ahead, behind, mode == AVOID, c.period, body.wheel_base,
                                     lambda angle: robust.free_along(estimate, model, body.radius, angle))
        if slip > 0:
            factor = 1 + slip * noise.normal(seeds, WHEEL_SLIP, k, 2)
            v_r, v_l = v_r * factor[:, 0], v_l * factor[:, 1]
        moving = (mode != DONE) & (mode != COLLIDED) & (mode != TIMEOUT)
        v_r, v_l = np.where(moving, v_r, 0.0), np.where(moving, v_l, 0.0)
        log.record(k, t, pose, (v_r, v_l), mode, ref, estimate, running)
        if k == ticks or not moving.any():
            break
        phase = ((mode == TRACK) | (mode == APPROACH)).astype(int)  # np.isin's bits, a tenth of its calls
        speed = np.abs(v_r + v_l) / 2
        chord, theta = arc(v_r, v_l, c.dt, body.wheel_base)  # step_exact's part that the period's steps share
        for step in range(substeps):
            pose = np.where(moving[:, None], advance(pose, chord, theta), pose)
            path[everyone, phase] += np.where(moving, speed * c.dt, 0.0)  # one index per robot: np.add.at's sums
            gap = clearance(worlds, pose[:, :2]) - body.radius
            min_clearance = np.minimum(min_clearance, np.where(moving, gap, np.inf))
            hit = moving & (gap < 0)
            mode = np.where(hit, COLLIDED, mode)
            finished_at = np.where(hit & np.isnan(finished_at), t + (step + 1) * c.dt, finished_at)
            moving &= ~hit
        if progress is not None:
            progress(min(t + c.period, c.t_max), c.t_max)
    outcome = np.where(np.isin(mode, (DONE, COLLIDED)), mode, TIMEOUT)
    result = log.result(scenarios, seeds, options.kind, outcome, [path_points(spec, 400) for spec in specs],
                        np.where(np.isnan(finished_at), log.t[log.last], finished_at))
    metrics = compute_metrics(result, path, min_clearance, finished_at, targets.duration + np.array(
        [s.target.delay for s in scenarios]), c.epsilon)
    return SimResult(**{**result.__dict__, "metrics": metrics})


def _select(mode, running, nearest, danger, distance, stopped, near_final, c) -> np.ndarray:
    """Action selection with hysteresis (PAPER-NOTES 3.3) for the running robots."""
    obstacle_on = (nearest < c.d_on) | (danger > c.io_on)
    obstacle_off = nearest > c.d_off
    deliberative = np.isin(mode, (TRACK, APPROACH))
    new = mode.copy()
    # reactive: avoid obstacles first; capture the target when close and no obstacle is in the way
    new = np.where((mode == ATTRACT) & obstacle_on, AVOID, new)
    new = np.where((mode == AVOID) & obstacle_off, ATTRACT, new)
    capture = (new == ATTRACT) & (distance < c.d_track) & ~obstacle_on
    new = np.where(capture, TRACK, new)
    # deliberative: stay (the target's path is safe) unless the target gets away
    new = np.where(deliberative & (distance > c.release), ATTRACT, new)
    new = np.where((new == TRACK) & stopped, APPROACH, new)
    new = np.where(stopped & (near_final < c.epsilon), DONE, new)
    return np.where(running, new, mode)


def _select_robust(mode, running, nearest, danger, distance, stopped, near_final, c, ahead, avoiding,
                   way) -> np.ndarray:
    """The paper's selection with the robust stack's hand-back, dwell and free way (`fuzzyrules.sim.robust`);
    `way` (N,) bool: the way toward the target (the aim) is free, so an obstacle beside it is no reason to avoid."""
    obstacle_on = ((nearest < c.d_on) | (danger > c.io_on)) & ~way
    obstacle_off = ((nearest > c.d_off) | way) & (avoiding >= robust.DWELL)
    deliberative = np.isin(mode, (TRACK, APPROACH))
    blocked = (ahead < robust.D_BLOCK) & (distance > ahead + robust.D_BLOCK)  # an obstacle before the target
    new = mode.copy()
    new = np.where((mode == ATTRACT) & obstacle_on, AVOID, new)
    new = np.where(deliberative & blocked, AVOID, new)
    resume = (mode == AVOID) & obstacle_off
    new = np.where(resume, np.where(distance < c.d_track, TRACK, ATTRACT), new)
    capture = (new == ATTRACT) & (distance < c.d_track) & ~obstacle_on
    new = np.where(capture, TRACK, new)
    new = np.where(np.isin(new, (TRACK, APPROACH)) & (distance > c.release), ATTRACT, new)
    new = np.where((new == TRACK) & stopped, APPROACH, new)
    new = np.where(stopped & (near_final < c.epsilon), DONE, new)
    return np.where(running, new, mode)


def _command(mode, pose, ref, finals, fuzzy_wheels, smc, goto, wheel_base):
    """Wheel speeds of each robot's mode: fuzzy attraction or avoidance, sliding mode, final approach."""
    v, w = sliding_mode.control(pose, ref, smc)
    smc_r, smc_l = unicycle_to_wheels(v, w, wheel_base)
    v, w = approach.control(pose, finals, goto)
    app_r, app_l = unicycle_to_wheels(v, w, wheel_base)
    # one mode per robot, so these nested wheres are np.select's choice (at a third of its cost on small batches)
    attract, avoid, track, near = mode == ATTRACT, mode == AVOID, mode == TRACK, mode == APPROACH
    v_r = np.where(attract, fuzzy_wheels[:, 0], np.where(avoid, fuzzy_wheels[:, 2],
                                                         np.where(track, smc_r, np.where(near, app_r, 0.0))))
    v_l = np.where(attract, fuzzy_wheels[:, 1], np.where(avoid, fuzzy_wheels[:, 3],
                                                         np.where(track, smc_l, np.where(near, app_l, 0.0))))
    return v_r, v_l


class _Log:
    """Preallocated per-tick arrays."""

    def __init__(self, ticks: int, n: int) -> None:
        self.t = np.zeros(ticks)
        self.pose = np.zeros((ticks, n, 3))
        self.wheels = np.zeros((ticks, n, 2))
        self.mode = np.zeros((ticks, n), dtype=np.int8)
        self.target = np.zeros((ticks, n, 3))
        self.sensors = np.zeros((ticks, n, 8))
        self.active = np.zeros((ticks, n), dtype=bool)
        self.last = 0

    def record(self, k, t, pose, wheels, mode, ref, estimate, running) -> None:
        self.t[k], self.pose[k], self.mode[k], self.sensors[k], self.active[k] = t, pose, mode, estimate, running
        self.wheels[k] = np.column_stack(wheels)
        self.target[k] = np.column_stack([ref.x, ref.y, ref.alpha])
        self.last = k

    def result(self, scenarios, seeds, kind, outcome, target_paths, t_end) -> SimResult:
        end = self.last + 1
        return SimResult(t=self.t[:end], pose=self.pose[:end], wheels=self.wheels[:end], mode=self.mode[:end],
                         target=self.target[:end], sensors=self.sensors[:end], active=self.active[:end],
                         outcome=outcome, metrics=[], names=tuple(s.name for s in scenarios), seeds=seeds, kind=kind,
                         target_paths=tuple(target_paths), t_end=t_end)
