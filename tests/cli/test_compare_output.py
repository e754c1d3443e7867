"""`fuzzy compare`'s output (issue 18, item 4): tables readable at 80 columns, a self-describing
summary.json, a figure that says something with one seed."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from fuzzyrules_cli.main import app

from ..conftest import ROOT

runner = CliRunner()
FIG13, FIG15 = (str(ROOT / "scenarios" / f) for f in ("fig13_safe_circle.toml", "fig15_sine_obstacles.toml"))


def run80(*args):
    return runner.invoke(app, list(args), env={"NO_COLOR": "1", "COLUMNS": "80"})


def test_table_1_fits_80_columns_with_whole_scenario_names(tmp_path):
    result = run80("compare", FIG13, FIG15, "--out", str(tmp_path))
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert max(map(len, lines)) <= 80 and "…" not in result.output
    assert any("fig15_sine_obstacles" in line for line in lines) and "T1 [mm]" in result.output
    groups = json.loads((tmp_path / "summary.json").read_text())
    assert [g["scenario"] for g in groups] == ["fig13_safe_circle", "fig15_sine_obstacles"]
    total = groups[1]["metrics"]["path_total"]
    assert total["unit"] == "mm" and total["difference"] == "t1 - it2" and total["lower_is_better"] is True
    (t1,), (it2,) = total["values"]["t1"], total["values"]["it2"]
    assert total["summary"]["mean_difference"] == t1 - it2 and total["summary"]["pairs"] == 1
    assert total["summary"]["mean_difference_95"] is None  # one pair: no interval
    assert groups[0]["success"]["t1"] == {"successes": 1, "runs": 1, "rate": 1.0,
                                         "wilson_95": groups[0]["success"]["t1"]["wilson_95"]}
    assert f"{(t1 - it2) / it2 * 100:.2f}" in result.output


def test_statistics_fit_80_columns(tmp_path):
    result = run80("compare", FIG13, "--seeds", "2", "--out", str(tmp_path))
    assert result.exit_code == 0, result.output
    assert max(map(len, result.output.splitlines())) <= 80 and "…" not in result.output
    assert "total path [mm]" in result.output and "over 2 paired seeds" in result.output
