"""Scenarios: TOML files validated by pydantic, with errors naming the file, the key path and the bad value.

Every key and its unit is documented in README ("Scenario files"). Relative paths (the `.rules` files)
are relative to the scenario file.
"""

from __future__ import annotations

import importlib.util
import math
import re
import tomllib
from pathlib import Path
from typing import Annotated, Literal, Union

from pydantic import (
    AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, field_validator, model_validator,
)

from fuzzyrules import shipped
from fuzzyrules.errors import Diagnostic, FuzzyRulesError, Span, error, sort_diagnostics
from fuzzyrules.robot.world import World as RobotWorld
from fuzzyrules.robot.world import Worlds, clearance

MAX_MAGNITUDE = 1e20
"""Largest magnitude of any number of a scenario: far beyond any real one, and far below where the squares
and products of the geometry (clearances, ray casts) overflow to inf (about 1e154)."""



def _not_bool(v):
    """TOML's true / false and strings are not numbers (pydantic would take true as 1 and "2" as 2)."""
    if isinstance(v, (bool, str)):
        raise ValueError(f"Input should be a valid number, not a {'boolean' if isinstance(v, bool) else 'string'}")
    return v


Number = BeforeValidator(_not_bool)
Point = tuple[float, float]
Positive = Annotated[float, Number, Field(gt=0, le=MAX_MAGNITUDE, allow_inf_nan=False)]
NonNegative = Annotated[float, Number, Field(ge=0, le=MAX_MAGNITUDE, allow_inf_nan=False)]
Finite = Annotated[float, Number, Field(ge=-MAX_MAGNITUDE, le=MAX_MAGNITUDE, allow_inf_nan=False)]

MAX_OBSTACLES = 1_000
"""Most obstacles (circles + rectangles + polygons) of one scenario: every sensor ray is cast against all
of them at every step, so 1,000 already take about 1 s per simulated second on a laptop core."""
MAX_POLYGON_VERTICES = 1_000
"""Most vertices of one polygon (each edge is a segment the rays are cast against)."""
MAX_STEPS = 1_000_000
"""Most integration steps of one run (t_max / dt): 10,000 s at the default dt of 10 ms."""
MAX_NESTING = 100
"""Deepest nesting of TOML arrays and inline tables (a scenario needs 3; tomllib recurses)."""


class ScenarioError(FuzzyRulesError):
    """A scenario file is missing, not TOML, or not a valid scenario."""


class _Section(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class Rules(_Section):
    """The `.rules` files and the names of the controller and system in them.

    A path is looked up beside the scenario file, then among the shipped `.rules` files; without one, a
    scenario uses the shipped `<which>.rules` (`fuzzyrules.shipped`).
    """

    attraction: str | None = None
    avoidance: str | None = None
    attraction_controller: str = "attraction"
    avoidance_system: str = "avoidance"


class Robot(_Section):
    """Start pose and the Khepera II body (PAPER-NOTES 1)."""

    start: tuple[Finite, Finite] = (0.0, 0.0)
    heading: Finite = math.pi / 4  # rad
    wheel_base: Positive = 53.0  # mm
    radius: Positive = 35.0  # mm
    wheel_max: Positive = 100.0  # mm/s


class Sensors(_Section):
    """IR response, noise and cone (PAPER-NOTES 1.2 and 5)."""

    noise: NonNegative = 10.0  # raw counts, standard deviation
    offsets: tuple[Finite, ...] = (0.0,) * 8  # raw counts, per sensor
    offset_spread: NonNegative = 0.0  # raw counts: each seed adds uniform(-spread, spread) per sensor
    aperture_deg: NonNegative = 15.0
    rays: Annotated[int, Number, Field(ge=1, le=15)] = 3
    range: Positive = 100.0  # mm

    @field_validator("offsets")
    @classmethod
    def _eight(cls, v):
        if len(v) != 8:
            raise ValueError(f"expected 8 offsets (one per IR sensor), got {len(v)}")
        return v


class _Path(_Section):
    delay: NonNegative = 0.0  # s: the target waits at its first point
    measurement_noise: NonNegative = 0.0  # mm: standard deviation of the measured target position


class Circle(_Path):
    """An arc at constant speed, then a stop at its final point."""

    kind: Literal["circle"]
    center: tuple[Finite, Finite]
    radius: Positive
    start_angle: Finite = -math.pi / 2
    speed: Positive = 20.0
    sweep: Positive = math.pi
    direction: Literal["ccw", "cw"] = "ccw"


class Sinusoid(_Path):
    """x = x0 + vx t, y = y0 + amplitude sin(2 pi (x - x0) / wavelength), until x_end."""

    kind: Literal["sinusoid"]
    x0: Finite
    y0: Finite
    amplitude: Finite
    wavelength: Positive
    vx: Positive
    x_end: Finite

    @model_validator(mode="after")
    def _forward(self):
        if self.x_end <= self.x0:
            raise ValueError(f"x_end must be greater than x0, got x0={self.x0:g} x_end={self.x_end:g}")
        return self


class Line(_Path):
    """A straight segment at constant speed."""

    kind: Literal["line"]
    start: tuple[Finite, Finite]
    end: tuple[Finite, Finite]
    speed: Positive = 20.0

    @model_validator(mode="after")
    def _moves(self):
        if tuple(self.start) == tuple(self.end):
            raise ValueError(f"end must differ from start (a line of length 0 has no direction), got both "
                             f"{tuple(self.start)}")
        return self


class Waypoints(_Path):
    """A polyline at constant speed."""

    kind: Literal["waypoints"]
    points: Annotated[list[tuple[Finite, Finite]], Field(min_length=2)]
    speed: Positive = 20.0

    @model_validator(mode="after")
    def _moves(self):
        if len({tuple(p) for p in self.points}) < 2:
            raise ValueError(f"expected at least 2 distinct points, got every point at {tuple(self.points[0])}")
        return self


Target = Annotated[Union[Circle, Sinusoid, Line, Waypoints], Field(discriminator="kind")]


def _rectangle(v: tuple[float, ...]) -> tuple[float, ...]:
    if len(v) not in (4, 5):
        raise ValueError(f"expected [x, y, width, height] or [x, y, width, height, angle], got {len(v)} numbers")
    if not (v[2] > 0 and v[3] > 0):
        raise ValueError(f"expected width > 0 and height > 0, got {v[2]:g} x {v[3]:g}")
    return v


def _polygon(v: list[tuple[float, float]]) -> list[tuple[float, float]]:
    if len(v) > MAX_POLYGON_VERTICES:
        raise ValueError(f"a polygon has at most {MAX_POLYGON_VERTICES} vertices, got {len(v)}")
    area = 0.5 * math.fsum(x1 * y2 - x2 * y1 for (x1, y1), (x2, y2) in zip(v, v[1:] + v[:1]))
    if not area != 0:
        raise ValueError(f"expected a polygon with non-zero area, got area {area:g} (are its vertices on a line?)")
    return v


Rectangle = Annotated[tuple[Finite, ...], AfterValidator(_rectangle)]
Polygon = Annotated[list[tuple[Finite, Finite]], Field(min_length=3), AfterValidator(_polygon)]


class World(_Section):
    """Obstacles: discs [x, y, r], boxes [x, y, width, height] or [x, y, width, height, angle], polygons."""

    arena: tuple[Finite, Finite, Positive, Positive] | None = (-100.0, -100.0, 600.0, 600.0)  # x0, y0, w, h
    circles: list[tuple[Finite, Finite, Positive]] = []
    rectangles: list[Rectangle] = []
    polygons: list[Polygon] = []

    @model_validator(mode="after")
    def _not_too_many(self):
        n = len(self.circles) + len(self.rectangles) + len(self.polygons)
        if n > MAX_OBSTACLES:
            raise ValueError(f"a scenario has at most {MAX_OBSTACLES} obstacles (circles + rectangles + polygons), "
                             f"got {n}")
        return self


class Control(_Section):
    """Timing and action-selection thresholds (PAPER-NOTES 3.3, 4)."""

    dt: Positive = 0.01  # s, integration step
    period: Positive = 0.05  # s, controller period (a whole number of steps)
    t_max: Positive = 60.0  # s
    d_track: Positive = 80.0  # mm: capture distance (reactive -> sliding mode)
    release: Positive = 160.0  # mm: back to reactive if the target gets this far
    d_on: Positive = 40.0  # mm: obstacle mode on when a front/side estimate is below
    d_off: Positive = 50.0  # mm: and off when all are above
    io_on: Annotated[float, Number, Field(gt=0, le=1)] = 0.5  # obstacle mode also on when a collision index exceeds
    epsilon: Positive = 5.0  # mm: success radius around the final point

    @model_validator(mode="after")
    def _consistent(self):
        steps = self.period / self.dt
        if not math.isfinite(steps) or abs(steps - round(steps)) > 1e-9 or round(steps) < 1:
            raise ValueError(f"period must be a whole number of dt steps, got period={self.period:g} dt={self.dt:g}")
        if not self.t_max / self.dt <= MAX_STEPS:
            raise ValueError(f"t_max / dt must be at most {MAX_STEPS:,} steps, got t_max={self.t_max:g} s "
                             f"dt={self.dt:g} s")
        if self.d_off < self.d_on:
            raise ValueError(f"d_off must be >= d_on (hysteresis), got d_on={self.d_on:g} d_off={self.d_off:g}")
        if self.release <= self.d_track:
            raise ValueError(f"release must exceed d_track, got d_track={self.d_track:g} release={self.release:g}")
        return self


class SlidingMode(_Section):
    """Gains of the tracking law (eqs. 20-22, PAPER-NOTES 3.2); None keeps the library's defaults."""

    k0: Positive | None = None  # s/mm^2, inside arctan(k0 v_r y_e)
    k1: Positive | None = None  # mm/s
    phi1: Positive | None = None  # mm
    k2: Positive | None = None  # rad/s
    phi2: Positive | None = None  # rad
    exact_w: bool = False


class Approach(_Section):
    """Go-to-point for a stopped target (PAPER-NOTES 5.1)."""

    k_rho: Positive = 1.0  # 1/s
    v_max: Positive = 40.0  # mm/s
    k_alpha: Positive = 3.0  # 1/s


class Disturbances(_Section):
    """Actuation noise."""

    wheel_slip: NonNegative = 0.0  # standard deviation of a multiplicative wheel-speed error (0.05 = 5 %)


class Escape(_Section):
    """The robust stack's boundary-following escape (`fuzzyrules.sim.escape`); the paper preset ignores it."""

    enabled: Annotated[bool, Field(strict=True)] = True  # true or false, not 1
    stall: Positive = 5.0  # s without moving `progress` toward the measured target (reactive modes): follow
    progress: Positive = 15.0  # mm
    clearance: Annotated[float, Number, Field(gt=0, lt=60, allow_inf_nan=False)] = 20.0  # mm kept to the boundary
    speed: Positive = 50.0  # mm/s
    leave_margin: NonNegative = 10.0  # mm: leave once this much closer than the best distance before following
    min_follow: NonNegative = 2.0  # s: shortest episode
    max_follow: Positive = 6.0  # s: longest first episode, doubled after each one that gave up

    @model_validator(mode="after")
    def _ordered(self):
        if self.min_follow >= self.max_follow:
            raise ValueError(f"min_follow must be below max_follow, got min_follow={self.min_follow:g} "
                             f"max_follow={self.max_follow:g}")
        return self


class Map(_Section):
    """The robust stack's sensor map and grid planner (`fuzzyrules.sim.sensormap`); the paper preset ignores it."""

    enabled: Annotated[bool, Field(strict=True)] = False  # true or false, not 1 (off: it did not pay, README)
    cell: Annotated[float, Number, Field(ge=2, le=50, allow_inf_nan=False)] = 10.0  # mm, grid cell size
    inflate: Annotated[float, Number, Field(ge=0, le=100, allow_inf_nan=False)] = 25.0  # mm blocked round a hit
    lookahead: Positive = 60.0  # mm along the plan to the waypoint
    replan: Positive = 0.5  # s, shortest time between two plans of a robot

    @model_validator(mode="after")
    def _planner_installed(self):
        if self.enabled and importlib.util.find_spec("scipy") is None:
            raise ValueError("the sensor map's planner needs scipy, which is not installed: "
                             "pip install 'fuzzyrules[map]'")
        return self


class Scenario(_Section):
    """One simulation setup."""

    name: str
    description: str = ""
    rules: Rules = Rules()
    robot: Robot = Robot()
    sensors: Sensors = Sensors()
    target: Target
    world: World = World()
    control: Control = Control()
    sliding_mode: SlidingMode = SlidingMode()
    approach: Approach = Approach()
    disturbances: Disturbances = Disturbances()
    escape: Escape = Escape()
    map: Map = Map()
    source: str = Field(default="<scenario>", exclude=True)

    def build_world(self) -> RobotWorld:
        """The obstacles and arena as a `fuzzyrules.robot.world.World`."""
        boxes = [tuple(r) + (0.0,) * (5 - len(r)) for r in self.world.rectangles]
        return RobotWorld.build(circles=self.world.circles, rectangles=boxes, polygons=self.world.polygons,
                                arena=self.world.arena)

    def rules_candidates(self, which: Literal["attraction", "avoidance"]) -> list[Path]:
        """Where the `.rules` file may be, in order: beside the scenario file, then among the shipped files."""
        given = getattr(self.rules, which)
        if given is None:
            return [shipped.folder("rules") / f"{which}.rules"]
        return [(Path(self.source).parent / given).resolve(), shipped.folder("rules") / given]

    def rules_path(self, which: Literal["attraction", "avoidance"]) -> Path:
        """The `.rules` file: the first of `rules_candidates` that exists (else the first)."""
        candidates = self.rules_candidates(which)
        return next((p for p in candidates if p.is_file()), candidates[0])


# ---------------------------------------------------------------- loading


_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*")
_KINDS = ("circle", "sinusoid", "line", "waypoints")  # pydantic's tags of the [target] union, not keys


def _locate(text: str, path: str, loc: tuple) -> Span | None:
    """Best-effort position of a key path such as ('target', 'radius') in TOML text."""
    keys = [k for k in loc if isinstance(k, str) and _KEY.fullmatch(k)]  # not pydantic's union-member tags
    if not keys:
        return None
    lines = text.split("\n")
    section, start = keys[:-1], 0
    if section:
        header = re.compile(r"^\s*\[\[?\s*" + r"\s*\.\s*".join(map(re.escape, section)) + r"\s*\]")
        start = next((i for i, line in enumerate(lines) if header.match(line)), -1)
        if start < 0:
            return None
    key = re.compile(r"^\s*" + re.escape(keys[-1]) + r"\s*=")
    for i in range(start, len(lines)):
        if i > start and lines[i].lstrip().startswith("[") and section:
            break
        m = key.match(lines[i])
        if m:
            column = len(lines[i]) - len(lines[i].lstrip()) + 1
            return Span(path, i + 1, column, i + 1, column + len(keys[-1]))
    if section and start >= 0:
        return Span(path, start + 1, 1, start + 1, len(lines[start]) + 1)
    table = re.compile(r"^\s*\[\[?\s*" + r"\s*\.\s*".join(map(re.escape, keys)) + r"\s*\]")  # [target]
    for i, line in enumerate(lines):
        if table.match(line):
            return Span(path, i + 1, 1, i + 1, len(line) + 1)
    return None


def _where(text: str, path: str, loc: tuple) -> Span:
    """The position of a key path, else of its closest enclosing key or table, else the file's first line."""
    keys = tuple(k for k in loc if isinstance(k, str) and _KEY.fullmatch(k))
    for n in range(len(keys), 0, -1):
        span = _locate(text, path, keys[:n])
        if span is not None:
            return span
    return Span.point(path, 1, 1)


def _too_deep(text: str) -> tuple[int, int]:
    """(line, column) where arrays / inline tables first nest deeper than `MAX_NESTING` (strings skipped)."""
    depth, line, column, quote, comment = 0, 1, 0, "", False
    for ch in text:
        column += 1
        if ch == "\n":
            line, column, comment = line + 1, 0, False
            quote = "" if quote in ('"', "'") else quote
        elif comment:
            continue
        elif quote:
            quote = "" if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch == "#":
            comment = True
        elif ch in "[{":
            depth += 1
            if depth > MAX_NESTING:
                return line, column
        elif ch in "]}":
            depth = max(0, depth - 1)
    return 1, 1


def _diagnostics(exc: ValidationError, text: str, path: str, readme: str = "Scenario files",
                 code: str = "scenario") -> list[Diagnostic]:
    """Every validation problem located at its key path (the study spec reuses this with its README section)."""
    out = []
    for problem in exc.errors():
        loc = tuple(k for k in problem["loc"] if not isinstance(k, str) or (_KEY.fullmatch(k) and k not in _KINDS))
        key = ".".join(str(k) for k in loc) or "(top level)"
        message = str(problem["msg"]).removeprefix("Value error, ")
        if problem["type"] == "extra_forbidden":
            message = "unknown key"
        got = problem.get("input")
        shown = "" if problem["type"] in ("missing", "extra_forbidden") or isinstance(got, dict) else f", got {got!r}"
        hint = f"see README, '{readme}', for every key" if problem["type"] == "extra_forbidden" else None
        out.append(error(f"{key}: {message}{shown}", _where(text, path, loc), hint, code))
    return out


def parse_toml(text: str, path: str, failure: type[FuzzyRulesError] = ScenarioError) -> dict:
    """TOML text as a dict; raises `failure` with the problem located (line and column)."""
    try:
        return tomllib.loads(text)
    except RecursionError:
        raise failure([error(f"not valid TOML: arrays or inline tables nested more than {MAX_NESTING} deep",
                             Span.point(path, *_too_deep(text)), code="toml")], {path: text}) from None
    except ValueError as e:  # not a TOMLDecodeError: an integer of more than 4300 digits (int's own limit)
        m = re.search(r"\d{4300,}", text)
        line = text.count("\n", 0, m.start()) + 1 if m else 1
        column = m.start() - text.rfind("\n", 0, m.start()) if m else 1
        raise failure([error(f"not valid TOML: {e}".split(";")[0], Span.point(path, line, column),
                             code="toml")], {path: text}) from None
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"at line (\d+), column (\d+)", str(e))
        lines = text.rstrip().split("\n")
        span = Span.point(path, int(m[1]), int(m[2])) if m else Span.point(path, len(lines), len(lines[-1]) + 1)
        raise failure([error(f"not valid TOML: {re.split(r' [(]at ', str(e))[0]}", span, code="toml")],
                      {path: text}) from None


def loads_scenario(text: str, path: str = "<scenario>") -> Scenario:
    """Parse and validate scenario TOML; raises `ScenarioError` with every problem located."""
    data = parse_toml(text, path)
    data.setdefault("name", Path(path).stem)
    try:
        scenario = Scenario.model_validate({**data, "source": path})
    except ValidationError as e:  # with the start check of the sections that are valid: all problems at once
        found = _diagnostics(e, text, path) + _partial_start_problems(data, text, path)
        raise ScenarioError(sort_diagnostics(found),
                            {path: text}) from None
    problems = [error(f"rules.{which}: {problem}", _where(text, path, ("rules", which)),
                      "a path is relative to the scenario file, or names a shipped file (fuzzy scenario --list)",
                      "scenario")
                for which in ("attraction", "avoidance") if (problem := _rules_problem(scenario, which))]
    problems += _start_problems(scenario, text, path)
    if problems:
        raise ScenarioError(problems, {path: text})
    return scenario


def _rules_problem(s: Scenario, which: Literal["attraction", "avoidance"]) -> str | None:
    """Why a scenario's `.rules` file cannot be used (missing, or not a usable path), or None."""
    try:
        candidates = s.rules_candidates(which)
        if any(p.is_file() for p in candidates):
            return None
    except (OSError, ValueError, RuntimeError) as e:  # a NUL byte, a name too long, a symlink loop
        return f"not a usable path: {getattr(s.rules, which)!r} ({e})"
    return f"no such file: {' nor '.join(map(str, candidates))}"


def _partial_start_problems(data: dict, text: str, path: str) -> list[Diagnostic]:
    """The start check when other sections are invalid but [robot] and [world] are valid (else nothing)."""
    try:
        robot, world = Robot.model_validate(data.get("robot", {})), World.model_validate(data.get("world", {}))
    except (ValidationError, TypeError, ValueError):
        return []
    return _start_problems(Scenario.model_construct(robot=robot, world=world), text, path)


def _start_problems(s: Scenario, text: str, path: str) -> list[Diagnostic]:
    """The robot must start clear of every obstacle and inside the arena."""
    try:
        world = s.build_world()
    except ValueError as e:  # the model checks what World.build checks; this is the last line of defence
        return [error(f"world: {e}", _where(text, path, ("world",)), code="scenario")]
    gap = float(clearance(Worlds.of(world, 1), [s.robot.start])[0])
    if gap < s.robot.radius:
        where = (_locate(text, path, ("robot", "start")) or _locate(text, path, ("world", "circles"))
                 or _locate(text, path, ("world", "x")) or Span.point(path, 1, 1))
        return [error(f"robot.start: the robot (radius {s.robot.radius:g} mm) at {tuple(s.robot.start)} overlaps an "
                      f"obstacle or the arena wall (clearance {gap:.1f} mm)", where, "move the start or the obstacle",
                      "scenario")]
    return []


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError([error(f"no such scenario file: {p}")]) from None
    except UnicodeDecodeError as e:
        from fuzzyrules.encoding import not_utf8

        data = p.read_bytes()
        raise ScenarioError([not_utf8(data, e, p)], {str(p): data.decode("utf-8", "replace")}) from None
    except OSError as e:
        raise ScenarioError([error(f"cannot read {p}: {e}")]) from None
    return loads_scenario(text, str(p))


def target_spec(target: Target):
    """The `fuzzyrules.sim.target` spec of a scenario's [target] table."""
    from fuzzyrules.sim import target as t

    if target.kind == "circle":
        return t.CircleSpec(centre=target.center, radius=target.radius, start_angle=target.start_angle,
                            speed=target.speed, direction=target.direction, sweep=target.sweep, delay=target.delay)
    if target.kind == "sinusoid":
        return t.SinusoidSpec(x0=target.x0, y0=target.y0, amplitude=target.amplitude, wavelength=target.wavelength,
                              vx=target.vx, x_end=target.x_end, delay=target.delay)
    if target.kind == "line":
        return t.LineSpec(start=target.start, end=target.end, speed=target.speed, delay=target.delay)
    return t.WaypointSpec(points=tuple(map(tuple, target.points)), speed=target.speed, delay=target.delay)
