"""Units mean something: unknown units are located errors with a suggestion, wires join one unit (no
silent conversion: the error names the conversion), and pint is imported only for units not cached."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

import fuzzyrules
from fuzzyrules import units

from ..conftest import CASES_DIR, ROOT, RULES_DIR


def errors(text: str, name: str = "units.rules"):
    return [d for d in fuzzyrules.read_text(text, name).diagnostics if d.severity == "error"]


CONTROLLER = """controller c {
    input t in [0, 400] UNIT { cold = triangle(0, 0, 400)  hot = triangle(0, 400, 400) }
    output y in [0, 1] { a = 0  b = 1 }
    rules { if t is cold then y is a
            if t is hot then y is b }
}
"""


def test_an_unknown_unit_is_located_with_a_suggestion():
    (d,) = errors(CONTROLLER.replace("UNIT", "mm/ss"))
    assert d.message == "unknown unit 'ss' in 'mm/ss' (variable 't')"
    assert (d.span.line, d.span.column, d.span.end_column) == (2, 25, 30)  # the caret under `mm/ss`
    assert d.hint == "did you mean 'mm/s'?"
    (d,) = errors(CONTROLLER.replace("UNIT", "metre_per_sec"))
    assert d.message.startswith("unknown unit")


@pytest.mark.parametrize("unit", ["mm", "mm/s", "rad", "deg", "degC", "K", "%", "m/s^2", "count"])
def test_real_units_pass(unit):
    assert errors(CONTROLLER.replace("UNIT", unit)) == []


def test_the_shipped_and_test_files_pass_the_unit_checks():
    for path in [*RULES_DIR.glob("*.rules"), *CASES_DIR.glob("*.rules")]:
        assert [d for d in fuzzyrules.read(path).diagnostics if d.code == "unit"] == [], path


SYSTEM = """controller heater {
    input temp in [0, 100] degC { cold = triangle(0, 0, 100)  hot = triangle(0, 100, 100) }
    output power in [0, 1] { low = 0  high = 1 }
    rules { if temp is cold then power is high
            if temp is hot then power is low }
}
system plant {
    input t in [LO, HI] SIGNAL
    layer one { h = heater(temp <- t) }
    output p <- h.power
}
"""


@pytest.mark.parametrize("signal, port, lo, hi, needle", [
    # x_degC = x_K - 273.15: the offset named
    ("K", "degC", 273.15, 373.15, "in K wired into input 'temp' of instance 'h' in degC: the units differ "
                                  "(degC = K - 273.15) and wires never convert"),
    ("degF", "degC", 32, 212, "(degC = 0.555556 * degF - 17.7778)"),  # (x - 32) * 5 / 9
    ("mm", "m", 0, 100, "(1 mm = 0.001 m)"),
    ("deg", "rad", 0, 90, "(1 deg = 0.0174533 rad)"),  # pi / 180
    ("mm", "s", 0, 100, "in mm wired into input 'temp' of instance 'h' in s: [length] is not [time]"),
])
def test_a_wire_between_different_units_is_an_error_naming_the_conversion(signal, port, lo, hi, needle):
    text = (SYSTEM.replace("degC", port).replace("SIGNAL", signal).replace("LO", str(lo))
            .replace("HI", str(hi)))
    found = [d for d in errors(text) if d.code == "unit"]
    assert len(found) == 1 and needle in found[0].message, found
    assert found[0].span.line == 9


def test_the_same_unit_under_two_names_is_fine():
    text = SYSTEM.replace("SIGNAL", "degree_Celsius").replace("LO", "0").replace("HI", "100")
    assert errors(text) == []


def test_conversion_factors_come_from_pint():
    got = units.lookup(["mm", "degC", "km/h"])
    assert got["mm"].conversion_to(got["mm"]) == (1.0, 0.0)
    assert units.lookup(["m/s"])["m/s"].conversion_to(got["km/h"]) == pytest.approx((3.6, 0.0))
    assert got["degC"].offset == pytest.approx(273.15)


CHECK = ("import sys, json\nsys.argv = ['fuzzy', 'check', '-q', sys.argv[1]]\n"
         "from fuzzyrules_cli.main import app\ntry:\n    app(standalone_mode=False)\nexcept SystemExit:\n    pass\n"
         "print(json.dumps('pint' in sys.modules))\n")


def test_pint_is_imported_only_for_a_unit_not_cached(tmp_path):
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache")}
    path = RULES_DIR / "attraction.rules"

    def imports_pint(file) -> bool:
        done = subprocess.run([sys.executable, "-c", CHECK, str(file)], cwd=ROOT, env=env, capture_output=True,
                              text=True)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout.splitlines()[-1])

    assert imports_pint(path) is True  # a cold cache: pint answers, and the answers are stored
    assert imports_pint(path) is False  # warm: the cache answers
    unitless = tmp_path / "plain.rules"
    unitless.write_text(CONTROLLER.replace(" UNIT", ""))
    assert imports_pint(unitless) is False
