"""The fuzz harness: hostile inputs for the parser, the checks, the compiler and the scenario loader.

One property for every input (README, "Robustness"): the library either accepts it or raises one of
its own errors (`FuzzyRulesError` subclasses) carrying at least one located diagnostic; compiling and
evaluating a document that loaded cleanly either works (finite outputs) or raises our error with a
message. Nothing else escapes (no RecursionError, ValueError, KeyError, ...), and no check crashes into an
"internal error" note. How much work an input costs is counted, not timed (`test_work.py`: the Python calls
that reading, checking and compiling make grow linearly with the input); an alarm only stops a real hang.

`check_rules_text` and `check_scenario_text` are the properties; the generators (`mutate`, the
hypothesis strategies, `EDGE_RULES`, `EDGE_SCENARIOS`) feed them. The pytest files run a short
derandomized sample; `FUZZ_EXAMPLES=N FUZZ_RANDOM=1` a long random one; `atheris_fuzz.py` a
coverage-guided one.
"""

from __future__ import annotations

import contextlib
import io
import math
import re
import signal
from pathlib import Path

import numpy as np
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules.errors import FuzzyRulesError
from fuzzyrules.sim.scenario import ScenarioError, loads_scenario

ROOT = Path(__file__).resolve().parents[2]
RULES_SOURCES = [p.read_text() for p in (*sorted((ROOT / "rules").glob("*.rules")),
                                         ROOT / "tests" / "cases" / "tipper.rules",
                                         ROOT / "tests" / "cases" / "hierarchy.rules")]
SCENARIO_SOURCES = [p.read_text() for p in sorted((ROOT / "scenarios").glob("*.toml"))]
SCENARIO_PATH = str(ROOT / "scenarios" / "fuzz.toml")  # beside the shipped scenarios: default rules resolve

HANG = 300
"""A SIGALRM stops an input still running after this many seconds (a hang: every input here takes well
under a second to a few), so that the run reports it instead of stalling. Not a time budget: nothing is
asserted about how long an input took."""


class Finding(Exception):
    """The property failed for one input."""


class Hang(BaseException):
    """An input ran past `HARD_LIMIT`: a BaseException, so that no `except Exception` in the code swallows it."""


# ---------------------------------------------------------------------------------------------- property


@contextlib.contextmanager
def hang_guard():
    """Stop an input that hangs (see `HANG`) with a `Hang`."""

    def expire(*_):
        raise Hang(f"input still running after {HANG} s: a hang")

    use_alarm = hasattr(signal, "SIGALRM") and signal.getsignal(signal.SIGALRM) in (signal.SIG_DFL, None)
    if use_alarm:
        previous = signal.signal(signal.SIGALRM, expire)
        signal.alarm(HANG)
    try:
        yield
    finally:
        if use_alarm:
            signal.alarm(0)
            signal.signal(signal.SIGALRM, previous)


KNOWN_BUGS: list[tuple[type, str, str]] = [
    # (exception type, message prefix, where it is tracked): tolerated by the evaluation property so that a
    # long run keeps looking for new problems; each has a strict xfail test that fails once it is fixed.
    # Empty: the two found so far (IT2 disjunctions rounding w_lo above w_hi, explain of an empty
    # controller) are fixed and tested in tests/compile/test_edge_cases.py.
]
known_bugs_seen: dict[str, int] = {}


def _known(exc: BaseException) -> bool:
    for kind, prefix, where in KNOWN_BUGS:
        if isinstance(exc, kind) and str(exc).startswith(prefix):
            known_bugs_seen[where] = known_bugs_seen.get(where, 0) + 1
            return True
    return False


def _located(diagnostics, path: str) -> bool:
    return any(d.span is not None and d.span.path == path and d.span.line >= 1 and d.span.column >= 1
               for d in diagnostics)


def _our_error(exc: BaseException, what: str, *, located: str | None = None) -> None:
    """`exc` must be a FuzzyRulesError with a message (and a located diagnostic when `located` is a path)."""
    if not isinstance(exc, FuzzyRulesError):
        raise Finding(f"{what} raised {type(exc).__name__}: {exc}") from exc
    if not exc.diagnostics or not all(d.message for d in exc.diagnostics):
        raise Finding(f"{what} raised {type(exc).__name__} without a message") from exc
    if located is not None and not _located(exc.diagnostics, located):
        raise Finding(f"{what} raised {type(exc).__name__} with no located diagnostic: {exc}") from exc


def points(universes: dict[str, tuple[float, float]]) -> list[dict[str, np.ndarray]]:
    """Evaluation inputs: the bounds, the middle, a batch across each universe (and beyond it, clamped)."""
    out = []
    names = list(universes)
    lo = {k: universes[k][0] for k in names}
    hi = {k: universes[k][1] for k in names}
    out.append({k: np.float64(lo[k]) for k in names})
    out.append({k: np.float64(hi[k]) for k in names})
    out.append({k: np.float64(lo[k] / 2 + hi[k] / 2) for k in names})
    batch = {}
    for j, k in enumerate(names):
        grid = np.linspace(lo[k], hi[k], 9) if math.isfinite(hi[k] - lo[k]) else np.array([lo[k], hi[k]] * 4 + [0.0])
        batch[k] = np.roll(grid, j)  # different combinations of the inputs' grid points
    out.append(batch)
    out.append({k: np.array([lo[k] - 1.0, hi[k] + 1.0, -np.inf, np.inf]) for k in names})  # clamped
    return out


def check_evaluator(ev, label: str) -> int:
    """Evaluate `ev` on `points`; outputs must be finite or an EvaluationError. Returns evaluations done."""
    done = 0
    for inputs in points(ev.universes):
        try:
            outputs = ev.evaluate(inputs)
        except Exception as exc:  # noqa: BLE001  the property decides
            if not _known(exc):
                _our_error(exc, f"evaluate ({label}) at {inputs}")
            continue
        done += 1
        for name, y in outputs.items():
            y = np.asarray(y)
            if not np.all(np.isfinite(y)):
                raise Finding(f"evaluate ({label}) gave a non-finite {name}={y} at {inputs}")
        if hasattr(ev, "evaluate_interval") and ev.kind == "it2":
            try:
                bounds = ev.evaluate_interval(inputs)
            except Exception as exc:  # noqa: BLE001
                if not _known(exc):
                    _our_error(exc, f"evaluate_interval ({label})")
                continue
            for name, (y_l, y_r) in bounds.items():
                if not (np.all(np.isfinite(y_l)) and np.all(np.isfinite(y_r))):
                    raise Finding(f"evaluate_interval ({label}) gave non-finite bounds for {name}")
    return done


def render(loaded) -> None:
    """What `fuzzy check` prints (every diagnostic with its source line; the summary of a clean file)."""
    from fuzzyrules_cli.main import MAX_SHOWN
    from fuzzyrules_cli.text import Out, diagnostic, summary

    out = Out(io.StringIO(), color=False, width=100)
    try:
        for d in loaded.diagnostics[:MAX_SHOWN]:
            diagnostic(out, d, loaded.sources)
        if loaded.ok:
            summary(out, loaded.document)
    except Exception as exc:  # noqa: BLE001
        raise Finding(f"rendering raised {type(exc).__name__}: {exc}") from exc


def check_rules_text(text: str, path: str = "fuzz.rules", *, compile_too: bool = True) -> str:
    """The property for one `.rules` text; returns what happened ('syntax', 'errors', 'ok', ...)."""
    with hang_guard():
        try:
            loaded = fuzzyrules.read_text(text, path)
        except Exception as exc:  # noqa: BLE001  read_text must never raise for bad input
            raise Finding(f"read_text raised {type(exc).__name__}: {exc}") from exc
        for d in loaded.diagnostics:
            if d.code == "internal":
                raise Finding(f"a check crashed: {d.message}")
            if not d.message or d.severity not in ("error", "warning", "note"):
                raise Finding(f"malformed diagnostic {d!r}")
            if d.severity == "error" and (d.span is None or d.span.line < 1 or d.span.column < 1):
                raise Finding(f"error without a location: {d!r}")
            if d.span is not None and d.span.path == path and d.span.line > text.count("\n") + 1:
                raise Finding(f"diagnostic past the end of the text: {d!r}")
        render(loaded)
        if not loaded.ok:
            try:
                loaded.raise_for_errors()
            except Exception as exc:  # noqa: BLE001
                _our_error(exc, "raise_for_errors", located=path)
            else:
                raise Finding("a document with errors did not raise")
            return "syntax" if any(d.code == "syntax" for d in loaded.diagnostics) else "errors"
        if not compile_too:
            return "ok"
        for entity in loaded.document.entities:
            for kind in ("t1", "it2"):
                try:
                    ev = fuzzyrules.compile(loaded.document, entity.name, kind)
                except Exception as exc:  # noqa: BLE001
                    _our_error(exc, f"compile {entity.name} {kind}")
                    continue
                check_evaluator(ev, f"{entity.name} {kind}")
                middle = {k: lo / 2 + hi / 2 for k, (lo, hi) in ev.universes.items()}
                try:
                    ev.explain(middle)
                except Exception as exc:  # noqa: BLE001
                    if not _known(exc):
                        _our_error(exc, f"explain ({entity.name} {kind})")
        return "ok"


def check_scenario_text(text: str, path: str = SCENARIO_PATH) -> str:
    """The property for one scenario TOML text."""
    with hang_guard():
        try:
            loads_scenario(text, path)
        except Exception as exc:  # noqa: BLE001
            if not isinstance(exc, ScenarioError):
                raise Finding(f"loads_scenario raised {type(exc).__name__}: {exc}") from exc
            _our_error(exc, "loads_scenario", located=path)
            return "error"
    return "ok"


# ---------------------------------------------------------------------------------------------- inputs

TOKEN = re.compile(r"\s+|[A-Za-z_]\w*|\d+\.?\d*(?:[eE][+-]?\d+)?|.", re.S)
NOISE = ["{", "}", "(", ")", "[", "]", ",", "/", "-", "+-", "±", "..", "<-", "->", "is", "then", "and", "or", "not",
         "very", "x", "=", ":", ".", "*", "+", "1e308", "1e309", "-1e309", "-0", "1e-320", "4.9e-324", "nan", "NaN",
         "inf", "-inf", "pi", "0", "1", "0.5", "-1", "99999999999999999999999", "é", "naïve", "e\u0301", "\u202e",
         "\u05d0\u05d1", "名前", "\x00", "\ufeff", "\r", "\r\n", "\t", "\u00a0", "\u2028", "#", "\n", '"', '"x.rules"',
         "use", "controller", "system", "input", "output", "layer", "rules", "table", "where", "when no rule fires:",
         "fou", "sigma", "width", "lower", "upper", "scale", "lag", "with", "a0 .. a99999", "\\", "'", "$", "🙂"]
BIG = ["(" * 10_000, ")" * 10_000, "not " * 10_000, "- " * 10_000, "x" * 100_000, "1" * 5_000, " " * 100_000]
ACTIONS = ("delete", "duplicate", "swap", "insert", "truncate", "number", "big")
NUMBERS = ["1e308", "1e309", "-1e309", "-0", "0", "1e-320", "5e-324", "nan", "inf", "-inf", "1e-300", "123456789e300",
           "0.0000000000000000001", "inf - inf", "0 * inf", "1e308 * 10", "1 / 3", "-(1e308 + 1e308)"]


def mutate(text: str, draw_int, draw_choice, steps: int) -> str:
    """Apply `steps` token mutations to `text` (`draw_int(lo, hi)` and `draw_choice(seq)` pick)."""
    tokens = TOKEN.findall(text) or [" "]
    for _ in range(steps):
        i = draw_int(0, len(tokens) - 1)
        action = draw_choice(ACTIONS)
        if action == "delete":
            tokens.pop(i)
        elif action == "duplicate":
            tokens.insert(i, tokens[i])
        elif action == "swap":
            j = draw_int(0, len(tokens) - 1)
            tokens[i], tokens[j] = tokens[j], tokens[i]
        elif action == "insert":
            tokens.insert(i, draw_choice(NOISE))
        elif action == "truncate":
            tokens = tokens[: max(1, i)]
        elif action == "number":  # replace a number (or any token) by an edge value
            numeric = [k for k, t in enumerate(tokens) if t[:1].isdigit()] or [i]
            tokens[draw_choice(numeric)] = draw_choice(NUMBERS)
        elif action == "big" and draw_int(0, 9) == 0:  # rarely: they cost time
            tokens.insert(i, draw_choice(BIG))
        if not tokens:
            tokens = [" "]
    return "".join(tokens)


@st.composite
def mutated(draw, sources):
    """A shipped file with 1-6 token mutations."""
    text = draw(st.sampled_from(sources))
    return mutate(text, lambda lo, hi: draw(st.integers(lo, hi)), lambda seq: draw(st.sampled_from(seq)),
                  draw(st.integers(1, 6)))


# A structure-aware generator: mostly well-formed controllers with random (often degenerate) parameters,
# so that many inputs get past the checks and reach the compiler and the evaluators.
def _num(draw, lo: float = -10.0, hi: float = 10.0) -> float:
    return draw(st.one_of(
        st.floats(lo, hi, allow_nan=False, allow_infinity=False),
        st.sampled_from([lo, hi, 0.0, -0.0, (lo + hi) / 2, 1e-320, -1e-320]),
    ))


def _shape(draw, lo: float, hi: float, crisp: bool) -> str:
    kind = draw(st.sampled_from(["triangle", "trapezoid", "gaussian", "gaussian2", "bell", "sigmoid", "zshape",
                                 "sshape", "pishape", "rectangle"] + ["crisp"] * (10 if crisp else 0)))
    v = sorted(_num(draw, lo, hi) for _ in range(4))
    w = (hi - lo) or 1.0
    s = draw(st.sampled_from([w / 4, w / 4, w / 10, w, 0.0, 1e-12, 1e300]))  # mostly sensible, sometimes not
    height = draw(st.sampled_from([""] * 30 + [", height: 0.5", ", height: 1", ", height: 0"]))
    fou = ""
    if kind in ("triangle", "trapezoid"):
        fou = draw(st.sampled_from(["", "", "fou width x[0.8, 1.2]", "fou width x[1, 1]", "fou width x[0.5, 10]",
                                    "fou lower scale 0.5 lag 0.2", "fou lower scale 1", "fou width x[0, 10]"]))
    elif kind == "gaussian":
        fou = draw(st.sampled_from(["", f"fou sigma [{s!r}, {s!r}]", f"fou sigma [{s / 2!r}, {s * 2!r}]",
                                    f"fou mean [{v[0]!r}, {v[1]!r}]"]))
    args = {
        "triangle": f"{v[0]!r}, {v[1]!r}, {v[2]!r}", "trapezoid": f"{v[0]!r}, {v[1]!r}, {v[2]!r}, {v[3]!r}",
        "gaussian": f"{v[1]!r}, {s!r}", "gaussian2": f"{v[0]!r}, {s!r}, {v[2]!r}, {s!r}",
        "bell": f"{v[1]!r}, {s!r}, {draw(st.sampled_from([0.5, 1, 2, 100]))}", "sigmoid": f"{v[1]!r}, {s!r}",
        "zshape": f"{v[0]!r}, {v[2]!r}", "sshape": f"{v[0]!r}, {v[2]!r}", "pishape": ", ".join(map(repr, v)),
        "rectangle": f"{v[0]!r}, {v[3]!r}",
    }
    if kind == "crisp":
        return draw(st.sampled_from([f"{v[1]!r}", f"{v[1]!r} +- {abs(s)!r}", f"[{v[0]!r}, {v[2]!r}]"]))
    return f"{kind}({args[kind]}{height}) {fou}"


@st.composite
def controllers(draw) -> str:
    """A random controller: 1-3 inputs, 1-2 outputs, random shapes, settings and rules."""
    n_in, n_out = draw(st.integers(1, 3)), draw(st.integers(1, 2))
    lines = ["controller c {"]
    for key, values in (("and", ["min", "product", "lukasiewicz", "drastic", "einstein", "hamacher", "nilpotent"]),
                        ("or", ["max", "probor", "bounded", "drastic", "einstein", "hamacher", "nilpotent", "sum"]),
                        ("implication", ["min", "product", "lukasiewicz", "drastic", "einstein", "hamacher",
                                         "nilpotent"]),
                        ("aggregation", ["max", "probor", "bounded", "drastic", "einstein", "hamacher", "nilpotent",
                                         "sum"]),
                        ("defuzzify", ["cos", "centroid", "centroid", "centroid(resolution: 2)",
                                       "centroid(sampling: inclusive)", "centroid(resolution: 7, sampling: inclusive)"]),
                        ("reduce", ["km", "ekm", "eiasc", "exhaustive"])):
        if draw(st.booleans()):
            lines.append(f"  {key} {draw(st.sampled_from(values))}")
    if draw(st.booleans()):
        lines.append("  when no rule fires: " + ", ".join(f"y{k} = 0" for k in range(n_out)))
    terms: dict[str, list[str]] = {}
    for k in range(n_in):
        lo = _num(draw, -1e3, 1e3)
        hi = draw(st.sampled_from([lo + 1.0, lo + 1.0, lo + 100.0, lo + 1e6, lo, lo + 1e-9]))
        names = [f"t{j}" for j in range(draw(st.integers(1, 4)))]
        terms[f"x{k}"] = names
        body = " ".join(f"{n} = {_shape(draw, lo, hi, False)}" for n in names)
        lines.append(f"  input x{k} in [{lo!r}, {hi!r}] {{ {body} }}")
    for k in range(n_out):
        lo = _num(draw, -100, 100)
        hi = lo + draw(st.sampled_from([1.0, 100.0, 100.0, 0.0, 1e-9]))
        names = [f"o{j}" for j in range(draw(st.integers(1, 3)))]
        terms[f"y{k}"] = names
        crisp = draw(st.booleans())  # crisp outputs for centre of sets, else shapes (Mamdani or cos)
        body = " ".join(f"{n} = {_shape(draw, lo, hi, crisp)}" for n in names)
        lines.append(f"  output y{k} in [{lo!r}, {hi!r}] {{ {body} }}")
    rules = []
    for _ in range(draw(st.integers(1, 6))):
        props = []
        for _ in range(draw(st.integers(1, 3))):
            var = f"x{draw(st.integers(0, n_in - 1))}"
            hedge = draw(st.sampled_from(["", "", "not ", "very ", "somewhat ", "extremely seldom "]))
            props.append(f"{draw(st.sampled_from(['', '', 'not ']))}{var} is {hedge}{draw(st.sampled_from(terms[var]))}")
        joined = draw(st.sampled_from([" and ", " or "])).join(props)
        outs = ", ".join(f"y{k} is {draw(st.sampled_from(terms[f'y{k}']))}" for k in range(n_out))
        weight = draw(st.sampled_from(["", "", " with 0.5", " with 0", " with 1"]))
        rules.append(f"    if {joined} then {outs}{weight}")
    lines += ["  rules {", *rules, "  }", "}"]
    return "\n".join(lines) + "\n"


@st.composite
def token_soup(draw) -> str:
    """Random text from the language's tokens (and hostile characters)."""
    vocabulary = NOISE + ["triangle", "gaussian", "(0, 1, 2)", "[0, 1]", "in", "x is a", "a = 1", "\n", " ", "  "]
    return "".join(draw(st.lists(st.sampled_from(vocabulary), max_size=60)))


# Scenario values: every key of the schema with hostile values.
_TOML_VALUES = ["0", "-0", "1", "-1", "1e308", "1e309", "-1e308", "1e-320", "nan", "inf", "-inf", "+inf", '"x"', '""',
                "[]", "[1, 2]", "[0.0, 0.0]", "[1, 2, 3]", "[[1, 2, 3]]", "[[0, 0], [1, 0], [0, 1]]", "true", "{}",
                "{a = 1}", "1979-05-27", '"\\u0000"', '"é\u202e"', "0x10", "1_000", "99999999999999999999"]
_SCENARIO_KEYS = {
    "": ["name", "description"],
    "rules": ["attraction", "avoidance", "attraction_controller", "avoidance_system"],
    "robot": ["start", "heading", "wheel_base", "radius", "wheel_max"],
    "sensors": ["noise", "offsets", "offset_spread", "aperture_deg", "rays", "range"],
    "target": ["kind", "center", "radius", "start_angle", "sweep", "direction", "speed", "x0", "y0", "amplitude",
               "wavelength", "vx", "x_end", "start", "end", "points", "delay", "measurement_noise"],
    "world": ["arena", "circles", "rectangles", "polygons"],
    "control": ["dt", "period", "t_max", "d_track", "release", "d_on", "d_off", "io_on", "epsilon"],
    "sliding_mode": ["k0", "k1", "phi1", "k2", "phi2", "exact_w"],
    "approach": ["k_rho", "v_max", "k_alpha"],
    "disturbances": ["wheel_slip"],
}


@st.composite
def scenarios(draw) -> str:
    """A shipped scenario with random keys set to hostile values (and sometimes unknown keys)."""
    base = draw(st.sampled_from(SCENARIO_SOURCES))
    extra = []
    for _ in range(draw(st.integers(1, 5))):
        section = draw(st.sampled_from(list(_SCENARIO_KEYS)))
        key = draw(st.sampled_from(_SCENARIO_KEYS[section] + ["unknown"]))
        value = draw(st.sampled_from(_TOML_VALUES))
        if key == "kind":
            value = draw(st.sampled_from(['"circle"', '"sinusoid"', '"line"', '"waypoints"', '"spiral"', value]))
        extra.append((section, key, value))
    out: dict[str, dict[str, str]] = {}
    for section, key, value in extra:
        out.setdefault(section, {})[key] = value
    return _replace_keys(base, out)


def _replace_keys(text: str, changes: dict[str, dict[str, str]]) -> str:
    """Set keys in TOML text: replace an existing `key = ...` line of the section, else append it."""
    lines = text.split("\n")
    for section, keys in changes.items():
        for key, value in keys.items():
            start = 0
            if section:
                header = next((i for i, line in enumerate(lines) if line.strip() == f"[{section}]"), None)
                if header is None:
                    lines += [f"[{section}]"]
                    header = len(lines) - 1
                start = header + 1
            end = next((i for i in range(start, len(lines)) if lines[i].lstrip().startswith("[")), len(lines))
            found = next((i for i in range(start, end) if re.match(rf"\s*{key}\s*=", lines[i])), None)
            if found is not None:
                lines[found] = f"{key} = {value}"
            else:
                lines.insert(end, f"{key} = {value}")
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------- fixed cases

_SMALL = """controller c {
    when no rule fires: y = 0
    input x in [0, 1] { lo = triangle(0, 0, 1)  hi = triangle(0, 1, 1) }
    output y in [0, 1] { a = 0  b = 1 }
    rules {
        if EXPR then y is a
        if x is hi then y is b
    }
}
"""


def _small(expr: str = "x is lo", **replace: str) -> str:
    text = _SMALL.replace("EXPR", expr)
    for old, new in replace.items():
        text = text.replace(old.replace("_", " "), new)
    return text


EDGE_RULES: dict[str, str] = {
    "empty": "",
    "blank": " \n\t\n",
    "comment only": "# nothing\n",
    "bom": "\ufeff" + _small(),
    "bom only": "\ufeff",
    "nul": _small().replace("{", "{\x00", 1),
    "nul only": "\x00",
    "crlf": _small().replace("\n", "\r\n"),
    "cr only": _small().replace("\n", "\r"),
    "unicode name": _small().replace("lo", "lé"),
    "cjk name": "controller 名前 { }",
    "combining char": _small().replace("lo", "lo\u0301"),
    "rtl override": _small().replace("x is lo", "x is \u202elo"),
    "rtl hebrew": _small().replace("# ", "").replace("lo", "\u05d0\u05d1"),
    "emoji": "controller 🙂 { }",
    "nbsp": _small().replace(" ", "\u00a0", 3),
    "line separator": _small().replace("\n", "\u2028"),
    "parens 10000": _small("(" * 10_000 + "x is lo" + ")" * 10_000),
    "parens 10000 unclosed": _small("(" * 10_000 + "x is lo"),
    "not 10000": _small("not " * 10_000 + "x is lo"),
    "not parens 5000": _small("not (" * 5_000 + "x is lo" + ")" * 5_000),
    "and or nested 3000": _small("(x is lo and " * 3_000 + "x is hi" + ")" * 3_000),
    "hedges 10000": _small("x is " + "very " * 10_000 + "lo"),
    "neg 10000": _small().replace("triangle(0, 0, 1)", "triangle(0, 0, " + "- " * 10_000 + "-1)"),
    "plus 10000": _small().replace("triangle(0, 0, 1)", "triangle(0, 0, " + "+" * 10_000 + "1)"),
    "sum 10000": _small().replace("triangle(0, 0, 1)", "triangle(0, 0, " + " + ".join(["0"] * 10_000) + " + 1)"),
    "number parens 10000": _small().replace("triangle(0, 0, 1)", "triangle(0, 0, " + "(" * 10_000 + "1" + ")" * 10_000 + ")"),
    "universe 1e308": _small().replace("[0, 1]", "[-1e308, 1e308]", 1),
    "universe 1e309": _small().replace("[0, 1]", "[0, 1e309]", 1),
    "universe inf": _small().replace("[0, 1]", "[-inf, inf]", 1),
    "universe nan": _small().replace("[0, 1]", "[0, nan]", 1),
    "universe inf - inf": _small().replace("[0, 1]", "[inf - inf, 1]", 1),
    "universe 0 * inf": _small().replace("[0, 1]", "[0 * inf, 1]", 1),
    "universe inf / inf": _small().replace("[0, 1]", "[0, inf / inf]", 1),
    "universe -0": _small().replace("[0, 1]", "[-0, 1]", 1),
    "universe subnormal": _small().replace("[0, 1]", "[0, 1e-320]", 1).replace("triangle(0, 1, 1)", "triangle(0, 1e-320, 1e-320)")
                          .replace("triangle(0, 0, 1)", "triangle(0, 0, 1e-320)"),
    "universe zero width": _small().replace("[0, 1]", "[1, 1]", 1),
    "universe overflowing width": _small().replace("[0, 1]", "[-1.7e308, 1.7e308]", 1)
                                  .replace("triangle(0, 0, 1)", "triangle(-1.7e308, -1.7e308, 1.7e308)")
                                  .replace("triangle(0, 1, 1)", "triangle(-1.7e308, 1.7e308, 1.7e308)"),
    "param 1e309": _small().replace("triangle(0, 0, 1)", "triangle(0, 0, 1e309)"),
    "param nan": _small().replace("triangle(0, 0, 1)", "triangle(0, nan, 1)"),
    "param inf - inf": _small().replace("triangle(0, 0, 1)", "triangle(0, inf - inf, 1)"),
    "sigma 0": _small().replace("triangle(0, 0, 1)", "gaussian(0, 0)"),
    "sigma 1e-320": _small().replace("triangle(0, 0, 1)", "gaussian(0, 1e-320)"),
    "sigma 1e308": _small().replace("triangle(0, 0, 1)", "gaussian(0, 1e308)"),
    "triangle a==b==c": _small().replace("triangle(0, 0, 1)", "triangle(0.5, 0.5, 0.5)"),
    "weight 1e309": _small("x is lo").replace("then y is a", "then y is a with 1e309"),
    "weight nan": _small("x is lo").replace("then y is a", "then y is a with nan"),
    "weight -0": _small("x is lo").replace("then y is a", "then y is a with -0"),
    "default 1e309": _small().replace("y = 0", "y = 1e309"),
    "default inf": _small().replace("y = 0", "y = -inf"),
    "crisp 1e309": _small().replace("a = 0", "a = 1e309"),
    "crisp inf - inf": _small().replace("a = 0", "a = inf - inf"),
    "spread inf": _small().replace("a = 0", "a = 0 +- inf"),
    "resolution huge": _small().replace("when", "defuzzify centroid(resolution: 1e309)\n    when"),
    "resolution 99999999999999999999": _small().replace("when", "defuzzify centroid(resolution: 99999999999999999999)\n    when"),
    "huge digit name range": "system s { input a0 .. a" + "9" * 5_000 + " in [0, 1] }",
    "huge range": "system s { input a0 .. a99999999999999999999 in [0, 1] }",
    "long digits": _small().replace("triangle(0, 0, 1)", "triangle(0, 0, 1" + "0" * 5_000 + ")"),
    "long name": _small().replace("lo", "l" * 100_000),
    "long line": _small().replace("x is lo", " or ".join(["x is lo"] * 5_000)),
    "long comment": "# " + "x" * 1_000_000 + "\n" + _small(),
    "many rules on a line": _small().replace("if x is hi then y is b", " ".join(["if x is hi then y is b"] * 2_000)),
    "unclosed table with comments": ("controller c {\n input a in [0,1] { l = triangle(0,0,1) }\n"
                                     " input b in [0,1] { l = triangle(0,0,1) }\n output y in [0,1] { z = 0 }\n"
                                     " table a x b -> y {\n" + "  # a comment line xxxxxxxxxxxxxxxxxxxxxxxxxxx\n" * 40),
    "table brace in comment": ("controller c {\n input a in [0,1] { l = triangle(0,0,1) }\n"
                               " input b in [0,1] { l = triangle(0,0,1) }\n output y in [0,1] { z = 0 }\n"
                               " table a x b -> y {\n   l  # }\n  l  z\n }\n}\n"),
    "table huge": ("controller c {\n input a in [0,1] { l = triangle(0,0,1) }\n"
                   " input b in [0,1] { l = triangle(0,0,1) }\n output y in [0,1] { z = 0 }\n"
                   " table a x b -> y {\n" + "  l" * 2_000 + "\n" + "  l" + "  z" * 2_000 + "\n }\n}\n"),
    "use missing": 'use "nowhere.rules"\n' + _small(),
    "use self": 'use "fuzz.rules"\n' + _small(),
    "use nul": 'use "a\x00b.rules"\n',
    "use directory": 'use "."\n',
    "use absolute": 'use "/proc/self/mem"\n',
    "use unicode": 'use "é\u202e.rules"\n',
    "system deep wiring": ("controller p { input a in [0, 1] { l = triangle(0, 0, 1) } output b in [0, 1] { z = 0 }\n"
                           " when no rule fires: b = 0\n rules { if a is l then b is z } }\n"
                           "system s { input i in [0, 1]\n"
                           + "".join(f" layer l{k} {{ c{k} = p(a <- {'i' if k == 0 else f'c{k - 1}.b'}) }}\n" for k in range(300))
                           + " output o <- c299.b }\n"),
    "system cycle": ("controller p { input a in [0, 1] { l = triangle(0, 0, 1) } output b in [0, 1] { z = 0 }\n"
                     " when no rule fires: b = 0\n rules { if a is l then b is z } }\n"
                     "system s { input i in [0, 1]\n layer l { c0 = p(a <- c1.b) c1 = p(a <- c0.b) }\n output o <- c0.b }\n"),
    "system constant 1e309": ("controller p { input a in [0, 1] { l = triangle(0, 0, 1) } output b in [0, 1] { z = 0 }\n"
                              " when no rule fires: b = 0\n rules { if a is l then b is z } }\n"
                              "system s { layer l { c0 = p(a <- 1e309) }\n output o <- c0.b }\n"),
    "system constant -0": ("controller p { input a in [0, 1] { l = triangle(0, 0, 1) } output b in [0, 1] { z = 0 }\n"
                           " when no rule fires: b = 0\n rules { if a is l then b is z } }\n"
                           "system s { layer l { c0 = p(a <- -0) }\n output o <- c0.b }\n"),
}


EDGE_SCENARIOS: dict[str, str] = {
    "empty": "",
    "bom": "\ufeff" + SCENARIO_SOURCES[0],
    "nul": SCENARIO_SOURCES[0].replace("\n", "\n\x00", 1),
    "nul in string": 'name = "a\\u0000b"\n[target]\nkind = "line"\nstart = [0, 0]\nend = [100, 100]\n',
    "unicode name": 'name = "naïve e\u0301 \u202e 名前 🙂"\n[target]\nkind = "line"\nstart = [0, 0]\nend = [100, 100]\n',
    "only target": '[target]\nkind = "line"\nstart = [0, 0]\nend = [100, 100]\n',
    "nan radius": '[target]\nkind = "circle"\ncenter = [200, 200]\nradius = nan\n',
    "inf speed": '[target]\nkind = "circle"\ncenter = [200, 200]\nradius = 80\nspeed = inf\n',
    "1e309 (inf) start": '[robot]\nstart = [1e309, 0]\n[target]\nkind = "line"\nstart = [0, 0]\nend = [100, 100]\n',
    "1e308 start": '[robot]\nstart = [1e308, 1e308]\n[target]\nkind = "line"\nstart = [0, 0]\nend = [100, 100]\n',
    "1e308 arena": '[world]\narena = [-1e308, -1e308, 1e308, 1e308]\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "1e308 circle": '[world]\ncircles = [[1e308, 1e308, 1e308]]\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "1e-320 dt": '[control]\ndt = 1e-320\nperiod = 0.05\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "tiny period": '[control]\ndt = 5e-324\nperiod = 5e-324\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "-0 heading": '[robot]\nheading = -0.0\n[target]\nkind = "line"\nstart = [0, 0]\nend = [100, 100]\n',
    "huge int": '[sensors]\nrays = 99999999999999999999\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "huge rays": '[sensors]\nrays = 1000000000\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "huge t_max": '[control]\nt_max = 1e308\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "huge waypoints": '[target]\nkind = "waypoints"\npoints = [' + ", ".join(f"[{i}, {i}]" for i in range(20_000)) + "]\n",
    "deep array": "x = " + "[" * 5_000 + "]" * 5_000 + "\n",
    "deep inline table": "x = " + "{a = " * 2_000 + "1" + "}" * 2_000 + "\n",
    "long line": "name = \"" + "x" * 1_000_000 + "\"\n[target]\nkind = \"line\"\nstart = [0, 0]\nend = [1, 1]\n",
    "long key": "x" * 100_000 + " = 1\n",
    "degenerate polygon": '[world]\npolygons = [[[0, 300], [0, 300], [0, 300]]]\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "zero-area rectangle angle inf": ('[world]\nrectangles = [[300, 300, 1, 1, inf]]\n'
                                      '[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n'),
    "rules nul path": '[rules]\nattraction = "a\\u0000.rules"\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "rules directory": '[rules]\nattraction = "."\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "rules huge path": '[rules]\nattraction = "' + "a/" * 5_000 + 'x.rules"\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "5000-digit integer": '[target]\nkind = "circle"\ncenter = [200, 200]\nradius = ' + "1" * 5_000 + "\n",
    "duplicate table": '[target]\nkind = "line"\n[target]\nkind = "line"\n',
    "target not a table": 'target = 1\n',
    "target array of tables": '[[target]]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "offsets nan": '[sensors]\noffsets = [nan, 0, 0, 0, 0, 0, 0, 0]\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
    "line start == end": '[target]\nkind = "line"\nstart = [100, 100]\nend = [100, 100]\n',
    "waypoints equal": '[target]\nkind = "waypoints"\npoints = [[100, 100], [100, 100]]\n',
    "sinusoid amplitude 1e308": ('[target]\nkind = "sinusoid"\nx0 = 0\ny0 = 0\namplitude = 1e308\nwavelength = 1e-320\n'
                                 'vx = 1e308\nx_end = 1e308\n'),
}
