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
