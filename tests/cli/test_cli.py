"""The `fuzzy` command through typer's runner: exit codes and messages."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from fuzzyrules_cli.main import app

from ..conftest import CASES_DIR, RULES_DIR

runner = CliRunner()
ATTRACTION = str(RULES_DIR / "attraction.rules")
TIPPER = str(CASES_DIR / "tipper.rules")
HIERARCHY = str(CASES_DIR / "hierarchy.rules")

BAD = """controller c {
    input front in [0, 100] { near = triangle(0, 0, 50)  far = triangle(20, 100, 100) }
    output turn in [-1, 1] { left = -1  right = 1 }
    rules {
        if front is naer then turn is left
        if front is far then turn is right
    }
}
"""


def run(*args):
    return runner.invoke(app, list(args), env={"NO_COLOR": "1", "COLUMNS": "120"})


@pytest.fixture
def bad_file(tmp_path):
    path = tmp_path / "nav.rules"
    path.write_text(BAD)
    return path


def test_check_clean_file_prints_summary_and_table():
    result = run("check", ATTRACTION)
    assert result.exit_code == 0, result.output
    assert "1 controller(s)" in result.output and "35 rules" in result.output
    assert "NS/S" in result.output and "d \\ phi" in result.output


def test_check_reports_located_error_with_caret_and_hint(bad_file):
    result = run("check", str(bad_file))
    assert result.exit_code == 1, result.output
    assert f"{bad_file}:5:21: error: unknown term 'naer' for variable 'front'" in result.output
    assert "if front is naer then turn is left" in result.output
    lines = result.output.splitlines()
    at = next(i for i, line in enumerate(lines) if "if front is naer" in line)
    source, caret = lines[at], lines[at + 1]
    assert caret.index("^") == source.index("naer")
    assert "did you mean" in result.output


def test_check_json_format(bad_file):
    result = run("check", str(bad_file), "--format", "json")
    assert result.exit_code == 1, result.output
    report = json.loads(result.output)
    assert report["ok"] is False
    (first,) = [d for d in report["files"][0]["diagnostics"] if d["severity"] == "error"]
    assert (first["line"], first["column"]) == (5, 21)


def test_check_strict_fails_on_warnings(tmp_path):
    path = tmp_path / "w.rules"
    path.write_text(BAD.replace("naer", "near").replace("far = triangle(20, 100, 100)",
                                                           "far = triangle(20, 100, 100)  unused = triangle(0, 1, 2)"))
    assert run("check", str(path)).exit_code == 0
    strict = run("check", str(path), "--strict")
    assert strict.exit_code == 1, strict.output
    assert "warning" in strict.output and "unused" in strict.output


def test_check_usage_errors_exit_2():
    assert run("check").exit_code == 2
    assert run("check", ATTRACTION, "--format", "yaml").exit_code == 2


def test_check_missing_file_exits_1(tmp_path):
    result = run("check", str(tmp_path / "nope.rules"))
    assert result.exit_code == 1
    assert "no such file" in result.output


def test_eval_t1_point():
    result = run("eval", TIPPER, "--input", "service=2", "--input", "food=1")
    assert result.exit_code == 0, result.output
    assert "tip = 7.01688" in result.output  # MATLAB evalfis: 7.0169


def test_eval_it2_json_gives_interval():
    result = run("eval", ATTRACTION, "-t", "it2", "-i", "d=300", "-i", "phi=0.2", "--format", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    lo, hi = data["intervals"]["VR"]
    assert lo < data["outputs"]["VR"] < hi
    assert data["outputs"]["VR"] == pytest.approx((lo + hi) / 2, abs=1e-12)


@pytest.mark.parametrize("reducer", ["km", "ekm", "eiasc", "exhaustive"])
def test_eval_reducers_agree(reducer):
    result = run("eval", ATTRACTION, "-t", "it2", "--reducer", reducer, "-i", "d=450", "-i", "phi=-0.7",
                 "--format", "json")
    assert result.exit_code == 0, result.output
    km = run("eval", ATTRACTION, "-t", "it2", "-i", "d=450", "-i", "phi=-0.7", "--format", "json")
    assert json.loads(result.output)["outputs"]["VR"] == pytest.approx(json.loads(km.output)["outputs"]["VR"],
                                                                       abs=1e-12)


def test_eval_explain_prints_trace():
    result = run("eval", ATTRACTION, "-t", "it2", "-i", "d=300", "-i", "phi=0.2", "--explain")
    assert result.exit_code == 0, result.output
    assert "memberships" in result.output and "rules that fire" in result.output
    assert "switch points L=" in result.output


def test_eval_system_explain():
    result = run("eval", HIERARCHY, "-i", "ir0=10", "-i", "ir1=90", "--explain")
    assert result.exit_code == 0, result.output
    assert "turn = 1" in result.output
    assert "s0" in result.output and "combine" in result.output


def test_eval_csv_batch_to_file(tmp_path):
    points = tmp_path / "points.csv"
    points.write_text("service,food\n2,1\n4,5\n7,8\n")
    out = tmp_path / "out" / "tips.csv"
    result = run("eval", TIPPER, "--csv", str(points), "--out", str(out))
    assert result.exit_code == 0, result.output
    rows = out.read_text().splitlines()
    assert rows[0] == "service,food,tip"
    tips = [float(r.split(",")[2]) for r in rows[1:]]
    assert tips == pytest.approx([7.0169, 14.4585, 20.3414], abs=5e-5)
    assert [p.name for p in out.parent.iterdir()] == ["tips.csv"]  # no temporary file left behind


@pytest.mark.parametrize(
    "args,                                                   code, needle",
    [
        (["-i", "service=2"],                                   1,    "input 'food' of 'tipper' is missing"),
        (["-i", "service=2", "-i", "food=1", "-i", "x=3"],      1,    "has no input 'x'"),
        (["-i", "service=abc", "-i", "food=1"],                 2,    "expected NAME=NUMBER"),
        ([],                                                    2,    "give either --input"),
        (["-i", "service=2", "-i", "food=1", "-t", "t3"],       2,    "t3"),
        (["-i", "service=2", "-i", "food=1", "-c", "tiper"],    1,    "did you mean 'tipper'"),
    ],
)
def test_eval_errors(args, code, needle):
    result = run("eval", TIPPER, *args)
    assert result.exit_code == code, result.output
    assert needle in result.output


def test_eval_bad_csv(tmp_path):
    points = tmp_path / "p.csv"
    points.write_text("service,food\n2,x\n")
    result = run("eval", TIPPER, "--csv", str(points))
    assert result.exit_code == 1
    assert "'x' in column 'food' is not a number" in result.output


def test_installed_console_script_never_shows_a_traceback(tmp_path):
    """The real entry point (not the runner): bad input gives a diagnostic and exit 1, usage exit 2."""
    bad = tmp_path / "bad.rules"
    bad.write_text("controller c {\n  rules { if a is b c is d }\n}\n")
    cmd = [sys.executable, "-c", "from fuzzyrules_cli.main import main; main()"]
    proc = subprocess.run([*cmd, "check", str(bad)], capture_output=True, text=True, env={"NO_COLOR": "1"})
    assert proc.returncode == 1
    assert "Traceback" not in proc.stdout + proc.stderr
    assert f"{bad}:2:21: error: syntax error: a rule needs 'then'" in proc.stdout
    usage = subprocess.run([*cmd, "eval", str(bad), "-i", "x"], capture_output=True, text=True)
    assert usage.returncode == 2 and "Traceback" not in usage.stderr


def test_eval_clamps_by_default_and_refuses_with_no_clamp():
    clamped = run("eval", TIPPER, "-i", "service=12", "-i", "food=1", "--format", "json")
    at_bound = run("eval", TIPPER, "-i", "service=10", "-i", "food=1", "--format", "json")
    assert json.loads(clamped.stdout)["outputs"] == json.loads(at_bound.stdout)["outputs"]
    assert "clamped to 10" in clamped.stderr  # said, not silent
    refused = run("eval", TIPPER, "-i", "service=12", "-i", "food=1", "--no-clamp")
    assert refused.exit_code == 1 and "outside its universe [0, 10]" in refused.output
