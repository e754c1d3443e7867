"""`fuzzy eval` says what it did: unwired system inputs are not asked for, clamped inputs are counted,
failing CSV rows are named, undecodable files are located by line and column."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from fuzzyrules_cli.main import app

from ..conftest import CASES_DIR

TIPPER = CASES_DIR / "tipper.rules"
runner = CliRunner()


def run(*args):
    result = runner.invoke(app, list(map(str, args)), env={"NO_COLOR": "1", "COLUMNS": "200"})
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    return result


def test_eval_of_a_system_does_not_ask_for_an_input_nothing_reads(tmp_path):
    text = (CASES_DIR / "hierarchy.rules").read_text().replace("input ir0 .. ir1", "input ir0 .. ir2")
    path = tmp_path / "three.rules"
    path.write_text(text)
    # ir0 = 3 is near (danger 0.9 -> a high), ir1 = 100 far (danger 0.1 -> b low): the table says right = 1
    result = run("eval", path, "-i", "ir0=3", "-i", "ir1=100", "--format", "json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["outputs"] == {"turn": 1.0}
    given = run("eval", path, "-i", "ir0=3", "-i", "ir1=100", "-i", "ir2=5", "--format", "json")
    assert given.exit_code == 0 and json.loads(given.stdout)["outputs"] == {"turn": 1.0}


def test_a_clamped_input_is_a_warning_on_stderr():
    result = run("eval", TIPPER, "-i", "service=15", "-i", "food=3")
    assert result.exit_code == 0
    assert result.stdout.startswith("tip = ")
    assert ("fuzzy: warning: input 'service' = 15 lies outside its universe [0, 10]: clamped to 10"
            in result.stderr)
    inside = run("eval", TIPPER, "-i", "service=10", "-i", "food=0")
    assert inside.exit_code == 0 and inside.stderr == ""  # the bounds are inside


def test_a_batch_counts_its_clamped_values(tmp_path):
    points = tmp_path / "points.csv"
    points.write_text("service,food\n1,2\n12,3\n-1,11\n")
    result = run("eval", TIPPER, "--csv", points)
    assert result.exit_code == 0
    assert "2 of 3 values of input 'service' lie outside its universe [0, 10] and were clamped (CSV lines 3, 4)" \
        in result.stderr
    assert "1 of 3 values of input 'food' lie outside its universe [0, 10] and were clamped (CSV lines 4)" \
        in result.stderr
    assert result.stdout.splitlines()[0] == "service,food,tip"


def test_the_json_of_one_point_names_the_entity_type_units_and_clamping():
    result = run("eval", TIPPER, "-i", "service=15", "-i", "food=3", "--format", "json")
    got = json.loads(result.stdout)
    assert got["entity"] == "tipper" and got["type"] == "t1"
    assert got["units"] == {"service": None, "food": None, "tip": "%"}
    assert got["clamped"] == ["input 'service' = 15 lies outside its universe [0, 10]: clamped to 10"]


GAP = """controller gap {
    input x in [0, 10] { a = triangle(0, 0, 4)  b = triangle(6, 10, 10) }
    output o in [0, 1] { lo = 0  hi = 1 }
    rules {
        if x is a then o is lo
        if x is b then o is hi
    }
}
"""


def test_failing_rows_of_a_batch_are_named_and_nothing_is_written(tmp_path):
    rules = tmp_path / "gap.rules"
    rules.write_text(GAP)
    points = tmp_path / "points.csv"
    points.write_text("x\n1\n5\n\n9\n4.5\n")  # no rule fires for 4 <= x <= 6: lines 3 and 6
    out = tmp_path / "out.csv"
    result = run("eval", rules, "--csv", points, "--out", out)
    assert result.exit_code == 1
    assert f"{points}:3: row failed (x=5): no rule of controller 'gap' fires for output 'o' at x=5" in result.stdout
    assert f"{points}:6: row failed (x=4.5)" in result.stdout
    assert f"2 of 4 rows of {points} failed; nothing was written" in result.stdout
    assert not out.exists()


def test_a_file_that_is_not_utf8_is_located_by_line_and_column(tmp_path):
    bad = tmp_path / "latin.rules"
    bad.write_bytes("controller c {\n    # café\n}\n".encode("latin-1"))
    result = run("check", bad)
    assert result.exit_code == 1
    assert (f"{bad}:2:10: error: file is not UTF-8 text: byte 0xe9 at line 2, column 10 cannot be decoded"
            in result.stdout)
    assert "in Latin-1 this byte is 'é'" in result.stdout
    points = tmp_path / "points.csv"
    points.write_bytes("service,food\n1,2\n\xe9,3\n".encode("latin-1"))
    result = run("eval", TIPPER, "--csv", points)
    assert result.exit_code == 1 and f"{points}:3:1: error: file is not UTF-8 text" in result.stdout
    for command in (["fmt", bad], ["import", bad.with_suffix(".fll")]):
        if command[0] == "import":
            command[1].write_bytes(b"Engine: caf\xe9\n")
        result = run(*command)
        assert result.exit_code == 1 and "file is not UTF-8 text: byte 0xe9 at line" in result.output, command


def test_a_scenario_reports_the_start_overlap_with_the_other_errors(tmp_path):
    scenario = tmp_path / "two.toml"
    scenario.write_text('name = "two"\n[robot]\nstart = [0.0, 0.0]\n[target]\nkind = "circle"\n'
                        'center = [200.0, 200.0]\nradius = -80.0\nspeed = 15.0\n'
                        '[world]\ncircles = [[10.0, 0.0, 30.0]]\n')
    from fuzzyrules.sim.scenario import ScenarioError, load_scenario

    try:
        load_scenario(scenario)
    except ScenarioError as e:
        messages = [d.message for d in e.diagnostics]
    else:
        raise AssertionError("the scenario loaded")
    assert messages[0] == "robot.start: the robot (radius 35 mm) at (0.0, 0.0) overlaps an obstacle or the arena " \
                          "wall (clearance -20.0 mm)"  # the disc's edge is at 10 - 30 = -20 from the centre 0
    assert messages[1].startswith("target.radius: Input should be greater than 0")
