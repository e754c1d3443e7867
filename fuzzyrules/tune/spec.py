"""Tune specs: TOML validated by pydantic; every problem located by key path and line, as scenario files are.

Relative paths (the `.rules` file, CSVs, scenario files) are relative to the spec; a scenario may also name a
shipped one (`fig13`). README ("fuzzy tune") documents every key.
"""

from __future__ import annotations

import hashlib
import json
import re
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, model_validator

from fuzzyrules.errors import Diagnostic, FuzzyRulesError, Span, error, sort_diagnostics
from fuzzyrules.sim.scenario import Finite, NonNegative, Positive, _where
from fuzzyrules.study.spec import Noise, Random, _listed

Count = Annotated[int, Field(ge=1, le=1_000_000)]
SECTIONS = ("centres", "widths", "fous", "param")
"""The arrays of tables that name free parameters."""


class TuneSpecError(FuzzyRulesError):
    """A tune spec is missing, not TOML, or not a valid spec."""


class _Section(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class _Select(_Section):
    controller: str | None = None  # default: the spec's
    variables: Annotated[list[str], Field(min_length=1)]
    terms: list[str] | None = None  # default: every term


class CentresEntry(_Select):
    """The locations of the terms of `variables`, ordered by positive increments."""

    mirror: Finite | None = None


class WidthsEntry(_Select):
    """The widths (sigmas, ...) of the terms of `variables`, as factors of the start in `bounds`."""

    bounds: tuple[Positive, Positive] = (0.5, 2.0)
    tie: bool = False


class FousEntry(_Select):
    """The footprints of the terms of `variables`, by non-negative spreads up to `max`."""

    max: Positive | None = None
    symmetric: bool | None = None  # default: as they start
    tie: bool = False


class ParamEntry(_Section):
    """One number by its path `controller.variable.term.parameter` (or `variable.term.parameter`)."""

    path: str
    bounds: tuple[Finite, Finite]


class Data(_Section):
    """Data fitting: CSV files with a header naming the inputs and the target outputs."""

    csv: str
    heldout: str | None = None
    metric: Literal["rmse", "mae"] = "rmse"


class Seeds(_Section):
    count: Count = 8
    first: Annotated[int, Field(ge=0, le=2**63)] = 0


class Cost(_Section):
    """Cost of one run; the mean over runs is the objective.

    cost = capture_time t_c + path L + final_distance d_end + collision [collided] + no_capture [not caught]
    + clearance max(0, clearance_floor - min clearance), t_c the time to capture (t_max when not caught)
    [s], L the path driven [mm], d_end the robot's distance to the target at the end [mm].
    """

    capture_time: NonNegative = 1.0  # per s
    path: NonNegative = 0.0  # per mm
    final_distance: NonNegative = 0.0  # per mm
    collision: NonNegative = 1000.0  # a hard penalty per collided run
    no_capture: NonNegative = 100.0  # per run that never caught the target
    clearance_floor: NonNegative = 0.0  # mm
    clearance: NonNegative = 10.0  # per mm below the floor


class ClosedLoop(_Section):
    """Closed loop: the tuned file drives the robot (as its attraction controller or avoidance system).

    The training runs: (scenarios and random layouts) x seeds x every point of the noise grids, the
    vocabulary of sweep specs (`[[closed_loop.random]]` as `[[scenarios.random]]`, `noise` as `[noise]`)."""

    role: Literal["attraction", "avoidance"] = "attraction"
    scenarios: list[str] = []
    random: Annotated[list[Random], BeforeValidator(_listed)] = []
    seeds: Seeds = Seeds()
    noise: Noise = Noise()
    heldout_scenarios: list[str] | None = None  # default: the training scenarios
    heldout_random: Annotated[list[Random], BeforeValidator(_listed)] | None = None  # default: the training's
    heldout_seeds: Seeds = Seeds(count=8, first=1_000_000)
    heldout_noise: Noise | None = None  # default: the training's
    t_max: Positive | None = None  # s: shortens every scenario
    preset: Literal["robust", "paper"] = "robust"
    sensor_noise: NonNegative | None = None  # one level; `noise` gives grids
    target_noise: NonNegative | None = None
    wheel_slip: NonNegative | None = None
    cost: Cost = Cost()

    @model_validator(mode="after")
    def _consistent(self):
        if not (self.scenarios or self.random):
            raise ValueError("no training scenario: give scenarios or [[closed_loop.random]] tables")
        for one, grid in (("sensor_noise", "sensor"), ("target_noise", "target"), ("wheel_slip", "wheel_slip")):
            if getattr(self, one) is not None and getattr(self.noise, grid) is not None:
                raise ValueError(f"give {one} (one level) or noise.{grid} (a grid), not both")
        return self


class Optimiser(_Section):
    method: Literal["cmaes", "optuna"] = "cmaes"  # optuna: its TPE sampler, when optuna is installed
    budget: Annotated[int, Field(ge=1, le=10_000_000)] = 200  # evaluations
    population: Annotated[int, Field(ge=2, le=10_000)] | None = None  # default: CMA-ES's 4 + 3 ln n
    sigma0: Annotated[float, Field(gt=0, le=1)] = 0.2
    seed: Annotated[int, Field(ge=0, le=2**31 - 1)] = 0


class TuneSpec(_Section):
    """One tuning problem."""

    rules: str
    controller: str
    kind: Literal["t1", "it2"] = "t1"
    centres: list[CentresEntry] = []
    widths: list[WidthsEntry] = []
    fous: list[FousEntry] = []
    param: list[ParamEntry] = []
    data: Data | None = None
    closed_loop: ClosedLoop | None = None
    optimiser: Optimiser = Optimiser()
    source: str = Field(default="<spec>", exclude=True)

    @model_validator(mode="after")
    def _one_objective(self):
        if (self.data is None) == (self.closed_loop is None):
            raise ValueError("give one objective: a [data] table or a [closed_loop] table")
        if not any(getattr(self, s) for s in SECTIONS):
            raise ValueError("nothing to tune: add [[centres]], [[widths]], [[fous]] or [[param]] entries")
        return self

    def resolve(self, given: str) -> Path:
        """A path relative to the spec file."""
        return (Path(self.source).parent / given).resolve()

    def locate(self, given: str, kind: Literal["rules", "scenarios"]) -> Path:
        """A file relative to the spec, else the shipped one of that name (`attraction`, `fig14`), as a
        scenario's `[rules]` are found; the spec-relative path if neither exists."""
        from fuzzyrules import shipped

        here = self.resolve(given)
        return here if here.is_file() else (shipped.find(kind, given) or here)

    def rules_path(self) -> Path:
        """The `.rules` file to tune (`locate`)."""
        return self.locate(self.rules, "rules")

    def digest(self, rules_text: str) -> str:
        """What a checkpoint must match to be resumed: the spec but its budget, and the rules file's text."""
        data = self.model_dump(mode="json")
        data["optimiser"].pop("budget")
        blob = json.dumps(data, sort_keys=True) + "\0" + rules_text
        return hashlib.sha256(blob.encode()).hexdigest()


# ---------------------------------------------------------------- locating


def where(text: str, path: str, loc: tuple) -> Span:
    """The line of a key path; `("centres", 1, "mirror")` is looked for in the second `[[centres]]` table,
    `("closed_loop", "random", 0, "count")` in the first `[[closed_loop.random]]`."""
    keys = list(loc)
    n = next((i for i, k in enumerate(keys) if isinstance(k, int)), 0)  # `[[closed_loop.random]]`: 2 keys
    if n >= 1 and all(isinstance(k, str) for k in keys[:n]):
        table = r"\s*\.\s*".join(re.escape(k) for k in keys[:n])
        header = re.compile(r"^\s*\[\[\s*" + table + r"\s*\]\]")
        lines = text.split("\n")
        starts = [i for i, line in enumerate(lines) if header.match(line)]
        if keys[n] < len(starts):
            first = starts[keys[n]]
            rest = [k for k in keys[n + 1:] if isinstance(k, str)]
            key = re.compile(r"^\s*" + re.escape(rest[0]) + r"\s*=") if rest else None
            for i in range(first + 1, len(lines)):
                if lines[i].lstrip().startswith("["):
                    break
                if key is not None and key.match(lines[i]):
                    column = len(lines[i]) - len(lines[i].lstrip()) + 1
                    return Span(path, i + 1, column, i + 1, column + len(rest[0]))
            return Span(path, first + 1, 1, first + 1, len(lines[first]) + 1)
    return _where(text, path, tuple(k for k in keys if isinstance(k, str)))


def located(text: str, path: str, loc: tuple, message: str, hint: str | None = None) -> Diagnostic:
    """An error at the key path `loc`, its message prefixed by the path."""
    key = ".".join(str(k) for k in loc) or "(top level)"
    return error(f"{key}: {message}", where(text, path, loc), hint, "tune-spec")


def _diagnostics(exc: ValidationError, text: str, path: str) -> list[Diagnostic]:
    out = []
    for problem in exc.errors():
        loc = tuple(problem["loc"])
        message = str(problem["msg"]).removeprefix("Value error, ")
        if problem["type"] == "extra_forbidden":
            message = "unknown key"
        got = problem.get("input")
        shown = "" if problem["type"] in ("missing", "extra_forbidden") or isinstance(got, dict) else f", got {got!r}"
        hint = "see README, 'fuzzy tune', for every key" if problem["type"] == "extra_forbidden" else None
        out.append(located(text, path, loc, f"{message}{shown}", hint))
    return out


def loads_spec(text: str, path: str = "<spec>", realise: Callable | None = None) -> TuneSpec:
    """Parse and validate a tune spec; raises `TuneSpecError` with every problem located. With `realise`
    (`problem.build`), the problems it finds in the entries given well come with the schema's."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"at line (\d+), column (\d+)", str(e))
        span = Span.point(path, int(m[1]), int(m[2])) if m else Span.point(path, 1, 1)
        raise TuneSpecError([error(f"not valid TOML: {re.split(r' [(]at ', str(e))[0]}", span, code="toml")],
                            {path: text}) from None
    except (ValueError, RecursionError) as e:
        raise TuneSpecError([error(f"not valid TOML: {e}", Span.point(path, 1, 1), code="toml")],
                            {path: text}) from None
    try:
        return TuneSpec.model_validate({**data, "source": path})
    except ValidationError as e:
        found, sources = _diagnostics(e, text, path), {path: text}
        partial = _partial(data, path, [tuple(p["loc"]) for p in e.errors()]) if realise else None
        if partial is not None:  # all problems at once: the entries given well are realised too
            try:
                realise(partial, text)
            except FuzzyRulesError as late:
                found += late.diagnostics
                sources.update(late.sources)
        raise TuneSpecError(sort_diagnostics(found), sources) from None


def _partial(data: dict, path: str, wrong: list[tuple]) -> TuneSpec | None:
    """The spec of the tables that passed validation (the rules file, the controller and the entries that
    are well given, a stand-in objective), for `problem.build` to report what it finds in them; None when
    the rules file or the controller is itself wrong."""
    top = {w[0] for w in wrong if w}
    if not isinstance(data, dict) or {"rules", "controller", "kind"} & top or not wrong:
        return None
    kept = {k: data[k] for k in ("rules", "controller", "kind") if k in data}
    for section in SECTIONS:
        entries = data.get(section)
        if not isinstance(entries, list) or (section,) in wrong:
            continue
        bad = {w[1] for w in wrong if len(w) > 1 and w[0] == section}
        kept[section] = [entry for k, entry in enumerate(entries) if k not in bad]
    if not any(kept.get(section) for section in SECTIONS):
        return None
    try:
        return TuneSpec.model_validate({**kept, "data": {"csv": "-"}, "source": path})
    except ValidationError:
        return None


def load_spec(path: str | Path, realise: Callable | None = None) -> tuple[TuneSpec, str]:
    """Read and validate a spec file: (spec, its text); `realise` as for `loads_spec`."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise TuneSpecError([error(f"no such tune spec: {p}", code="io")]) from None
    except (OSError, UnicodeDecodeError) as e:
        raise TuneSpecError([error(f"cannot read {p}: {e}", code="io")]) from None
    return loads_spec(text, str(p), realise), text
