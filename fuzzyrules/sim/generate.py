"""Random scenarios from a seed (PAPER-NOTES 4.2 item 3 and 5.1), and a TOML writer for scenarios.

`random_scenario(seed)` draws, with `np.random.default_rng(seed)` (a scenario is built once, not per step):

* the target path, by rejection sampling of whole parameter sets (at most `TARGET_TRIES`):
  a **circle** (centre in [100, 380]^2 mm, radius 60-100 mm, uniform start angle, ccw or cw, sweep pi..1.5 pi,
  speed 8-12 mm/s), a **sinusoid** (x0 in [0, 200], y0 in [100, 400] mm, amplitude 20-50 mm of either sign,
  wavelength 150-250 mm, vx 8-12 mm/s, x range 250-350 mm) or a **line** (start in [0, 400]^2 mm, uniform
  direction, length 250-350 mm, speed 8-12 mm/s); the kind is drawn first, with probabilities `KIND_WEIGHTS`,
  then its parameters until a draw passes. A draw is kept when its motion lasts between `MIN_DURATION` (20 s:
  the robot, cruising at 40-80 mm/s, captures it while it moves) and t_max - `END_TIME` (time left to finish
  after the stop), every point of the path is at least `MIN_START_GAP` from the robot's start (there is a
  reactive phase before capture), its first point is at most `MAX_FIRST_POINT` from the start, and it lies in
  `PATH_BOX`. The target's `delay` and `measurement_noise` come from `base.target`.
* the robot: start (0, 0), heading uniform in [-pi, pi); its body from `base.robot`.
* the arena: the shipped one, [-100, -100, 600, 600], grown (to a multiple of 10 mm) where the path needs it
  so the whole target path is at least `PATH_WALL_GAP` (60 mm) inside the walls.
* 2-6 disc obstacles of radius 10-25 mm, drawn one at a time by rejection sampling (at most `OBSTACLE_TRIES`
  candidates each, centres uniform in the bounding box of the start and the target path grown by
  `OBSTACLE_SPREAD`, where the robot drives), each kept only if, with robot radius R (35 mm):
  its centre is >= `PATH_GAP` + r + R from the target path (the tracking phase never touches an obstacle),
  >= `START_GAP` + r + R from the start, the disc is >= 3 R (1.5 robot diameters) from every arena wall, and
  its gap to every disc already placed is either >= 3 R (passable) or negative (they overlap: a wall).
  An obstacle that cannot be placed is left out, and the description says so.
* everything else (rules, sensors, control, gains, disturbances) from `base` (default: `Scenario` defaults),
  so that random scenarios of one base share what a lockstep batch must share. The world's boxes and
  polygons are not kept: the generated world is the arena and the discs.

Distances to the path use `fuzzyrules.sim.target.path_points` (`PATH_SAMPLES` points) with a slack of the
largest spacing between samples, so they hold for the continuous path too.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable

import numpy as np
from pydantic import BaseModel

from fuzzyrules.sim.scenario import Scenario, target_spec
from fuzzyrules.sim.target import duration, path_points

__all__ = ["random_scenario", "random_scenarios", "to_toml"]

KIND_WEIGHTS = {"circle": 0.4, "sinusoid": 0.4, "line": 0.2}
SPEED = (8.0, 12.0)  # mm/s (the sinusoid's vx)
MIN_DURATION = 20.0  # s
END_TIME = 20.0  # s: t_max - duration of motion, at least
MIN_START_GAP = 150.0  # mm: every path point this far from the start
MAX_FIRST_POINT = 450.0  # mm: the target starts at most this far from the robot
PATH_BOX = (-40.0, 540.0)  # mm: the path lies in this square (x and y)
DEFAULT_ARENA = (-100.0, -100.0, 600.0, 600.0)
PATH_WALL_GAP = 60.0  # mm
OBSTACLES = (2, 6)
OBSTACLE_RADIUS = (10.0, 25.0)  # mm
PATH_GAP = 40.0  # mm, plus r + robot radius
START_GAP = 60.0  # mm, plus r + robot radius
OBSTACLE_SPREAD = 80.0  # mm
TARGET_TRIES = 200
OBSTACLE_TRIES = 256
PATH_SAMPLES = 2000
_BATCH = 64  # obstacle candidates drawn at once


# ---------------------------------------------------------------- target


def _draw_target(rng: np.random.Generator, kind: str, speed: tuple[float, float] = SPEED) -> dict:
    u = rng.uniform
    if kind == "circle":
        return {"kind": "circle", "center": (u(100.0, 380.0), u(100.0, 380.0)), "radius": u(60.0, 100.0),
                "start_angle": u(-math.pi, math.pi), "direction": "ccw" if rng.random() < 0.5 else "cw",
                "sweep": u(math.pi, 1.5 * math.pi), "speed": u(*speed)}
    if kind == "sinusoid":
        x0 = u(0.0, 200.0)
        sign = 1.0 if rng.random() < 0.5 else -1.0
        return {"kind": "sinusoid", "x0": x0, "y0": u(100.0, 400.0), "amplitude": sign * u(20.0, 50.0),
                "wavelength": u(150.0, 250.0), "vx": u(*speed), "x_end": x0 + u(250.0, 350.0)}
    start = np.array([u(0.0, 400.0), u(0.0, 400.0)])
    angle, length = u(-math.pi, math.pi), u(250.0, 350.0)
    end = start + length * np.array([math.cos(angle), math.sin(angle)])
    return {"kind": "line", "start": tuple(map(float, start)), "end": tuple(map(float, end)),
            "speed": u(*speed)}


def _target(rng: np.random.Generator, base: Scenario, speed=SPEED) -> tuple[dict, np.ndarray, float, int]:
    """A target table that passes the checks, its path samples, its duration, and how many draws it took."""
    start = np.zeros(2)  # the robot starts at (0, 0)
    longest = base.control.t_max - END_TIME
    if longest < MIN_DURATION:
        raise ValueError(f"control.t_max = {base.control.t_max:g} s is too short for random scenarios: "
                         f"need >= {MIN_DURATION + END_TIME:g} s")
    kinds, weights = list(KIND_WEIGHTS), np.array(list(KIND_WEIGHTS.values()))
    extra = {"delay": base.target.delay, "measurement_noise": base.target.measurement_noise}
    kind = kinds[rng.choice(len(kinds), p=weights / weights.sum())]  # drawn once: kinds keep their weights
    for tries in range(1, TARGET_TRIES + 1):
        table = {**_draw_target(rng, kind, speed), **extra}
        spec = target_spec(Scenario.model_validate({"name": "probe", "target": table}).target)
        seconds = duration(spec)
        if not MIN_DURATION <= seconds <= longest:
            continue
        points = path_points(spec, PATH_SAMPLES)
        gaps = np.hypot(*(points - start).T)
        if gaps.min() < MIN_START_GAP or gaps[0] > MAX_FIRST_POINT:
            continue
        if points.min() < PATH_BOX[0] or points.max() > PATH_BOX[1]:
            continue
        return table, points, seconds, tries
    raise RuntimeError(f"no {kind} target path passed the checks in {TARGET_TRIES} draws")  # pragma: no cover


def _arena(points: np.ndarray, slack: float) -> tuple[float, float, float, float]:
    """The default arena, grown to multiples of 10 mm so the path stays PATH_WALL_GAP + slack inside."""
    x0, y0, w, h = DEFAULT_ARENA
    lo = np.minimum([x0, y0], np.floor((points.min(axis=0) - PATH_WALL_GAP - slack) / 10.0) * 10.0)
    hi = np.maximum([x0 + w, y0 + h], np.ceil((points.max(axis=0) + PATH_WALL_GAP + slack) / 10.0) * 10.0)
    return float(lo[0]), float(lo[1]), float(hi[0] - lo[0]), float(hi[1] - lo[1])


# ---------------------------------------------------------------- obstacles


def _obstacles(rng: np.random.Generator, count: int, points: np.ndarray, slack: float, arena, robot: float,
               radius: tuple[float, float] = OBSTACLE_RADIUS):
    """Up to `count` discs (x, y, r) placed by rejection sampling; see the module docstring for the rules."""
    x0, y0, w, h = arena
    wall = 3.0 * robot  # 1.5 robot diameters
    region_lo = np.minimum(points.min(axis=0), 0.0) - OBSTACLE_SPREAD
    region_hi = np.maximum(points.max(axis=0), 0.0) + OBSTACLE_SPREAD
    placed: list[tuple[float, float, float]] = []
    for _ in range(count):
        for _batch in range(OBSTACLE_TRIES // _BATCH):
            r = rng.uniform(*radius, _BATCH)
            c = rng.uniform(region_lo, region_hi, (_BATCH, 2))
            ok = (c[:, 0] - r - x0 >= wall) & (x0 + w - c[:, 0] - r >= wall)
            ok &= (c[:, 1] - r - y0 >= wall) & (y0 + h - c[:, 1] - r >= wall)
            ok &= np.hypot(c[:, 0], c[:, 1]) >= START_GAP + r + robot
            for px, py, pr in placed:
                gap = np.hypot(c[:, 0] - px, c[:, 1] - py) - r - pr
                ok &= (gap >= wall) | (gap < 0)
            for k in np.flatnonzero(ok):  # the path test is the costly one: only on the survivors
                if np.hypot(*(points - c[k]).T).min() >= PATH_GAP + r[k] + robot + slack:
                    placed.append((float(c[k, 0]), float(c[k, 1]), float(r[k])))
                    break
            else:
                continue
            break
    return placed


# ---------------------------------------------------------------- scenarios


def random_scenario(seed: int, *, base: Scenario | None = None, obstacles: tuple[int, int] = OBSTACLES,
                    obstacle_radius: tuple[float, float] = OBSTACLE_RADIUS,
                    target_speed: tuple[float, float] = SPEED) -> Scenario:
    """A valid random scenario named `random-<seed>`, the same for the same seed (and base and ranges).

    Args:
        seed: a non-negative integer, fed to `np.random.default_rng`.
        base: where everything that is not drawn comes from (default: `Scenario` defaults, shipped rules).
        obstacles, obstacle_radius, target_speed: the ranges drawn from (defaults: the module's constants;
            with them, the layouts are those of every earlier version).

    Returns:
        The scenario; its `source` is the base's, so relative `.rules` paths still resolve.
    """
    seed = int(seed)
    rng = np.random.default_rng(seed)
    if base is None:
        base = Scenario.model_validate({"name": "base", "target": {"kind": "circle", "center": (200.0, 200.0),
                                                                   "radius": 80.0}})
    table, points, seconds, _ = _target(rng, base, tuple(target_speed))
    slack = float(np.hypot(*np.diff(points, axis=0).T).max())
    arena = _arena(points, slack)
    heading = float(rng.uniform(-math.pi, math.pi))
    wanted = int(rng.integers(obstacles[0], obstacles[1] + 1))
    circles = _obstacles(rng, wanted, points, slack, arena, base.robot.radius, tuple(obstacle_radius))

    shape = {"circle": "circle of radius {radius:.0f} mm about ({c[0]:.0f}, {c[1]:.0f}), {direction}, "
                       "sweep {sweep:.2f} rad, {speed:.1f} mm/s",
             "sinusoid": "sinusoid from x = {x0:.0f} to {x_end:.0f} mm about y = {y0:.0f}, "
                         "amplitude {amplitude:.0f} mm, wavelength {wavelength:.0f} mm, vx {vx:.1f} mm/s",
             "line": "line from ({start[0]:.0f}, {start[1]:.0f}) to ({end[0]:.0f}, {end[1]:.0f}), "
                     "{speed:.1f} mm/s"}
    what = shape[table["kind"]].format(c=table.get("center"), **table)
    description = (f"random scenario (seed {seed}; the layout is generated, not the paper's): target on a "
                   f"{what}, moving {seconds:.1f} s; {len(circles)} disc obstacles")
    if len(circles) < wanted:
        description += (f" ({wanted} drawn, {wanted - len(circles)} could not be placed in "
                        f"{OBSTACLE_TRIES} tries each)")
    data = base.model_dump()
    data.update(name=f"random-{seed}", description=description, target=table, source=base.source,
                robot={**data["robot"], "start": (0.0, 0.0), "heading": heading},
                world={"arena": arena, "circles": circles, "rectangles": [], "polygons": []})
    return Scenario.model_validate(data)


def random_scenarios(seeds: Iterable[int], *, base: Scenario | None = None) -> list[Scenario]:
    """`random_scenario(seed, base=base)` for every seed, in order."""
    return [random_scenario(int(s), base=base) for s in seeds]


# ---------------------------------------------------------------- TOML


_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(k: str) -> str:
    return k if _BARE.match(k) else _string(k)


def _string(s: str) -> str:
    out = []
    for ch in s:
        if ch == "\\":
            out.append("\\\\")
        elif ch == '"':
            out.append('\\"')
        elif ch in "\n\t\r":
            out.append({"\n": "\\n", "\t": "\\t", "\r": "\\r"}[ch])
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)  # shortest repr: reads back bit for bit
    if isinstance(v, str):
        return _string(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} {v!r} to TOML")


def _fields(model: BaseModel):
    """(name, value) of the written fields: `kind` first, then in declaration order; excluded ones omitted."""
    fields = type(model).model_fields
    names = sorted((n for n, f in fields.items() if not f.exclude), key=lambda n: n != "kind")
    for name in names:
        value = getattr(model, name)
        if value is None:
            if fields[name].default is not None:
                raise ValueError(f"{type(model).__name__}.{name} = None cannot be written to TOML "
                                 f"(TOML has no null, and leaving it out means {fields[name].default!r})")
            continue  # left out: reads back as the default, None
        yield name, value


def _table(lines: list[str], header: str | None, model: BaseModel) -> None:
    items = list(_fields(model))
    if header is not None:
        lines += ["", f"[{header}]"]
    lines += [f"{_key(k)} = {_value(v)}" for k, v in items if not isinstance(v, BaseModel)]
    for k, v in items:
        if isinstance(v, BaseModel):
            _table(lines, _key(k) if header is None else f"{header}.{_key(k)}", v)


def to_toml(scenario: Scenario) -> str:
    """The scenario as a TOML file that `loads_scenario` reads back equal (its `source` is not written).

    Every key is written, defaults included (the file does not depend on the defaults of a later version), in
    a stable order: name and description, then the sections in the order `Scenario` declares them. Floats are
    written by `repr`, so they read back bit for bit. Optional keys that are None are left out; a None whose
    default is not None (`world.arena = None`) cannot be written and raises ValueError.
    """
    lines = [f"# scenario '{scenario.name}', written by fuzzyrules.sim.generate.to_toml"]
    _table(lines, None, scenario)
    return "\n".join(lines) + "\n"
