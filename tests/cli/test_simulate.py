"""`fuzzy simulate`, `fuzzy compare` and `fuzzy scenario` through typer's runner."""

from __future__ import annotations

import csv
import json

import pytest
from typer.testing import CliRunner

from fuzzyrules_cli.main import app

from ..conftest import ROOT

runner = CliRunner()
FIG13 = str(ROOT / "scenarios" / "fig13_safe_circle.toml")


def run(*args):
    return runner.invoke(app, list(args), env={"NO_COLOR": "1", "COLUMNS": "150"})


def test_simulate_writes_csv_metrics_and_figure(tmp_path):
    result = run("simulate", FIG13, "--type", "t1", "--out", str(tmp_path / "run"))
    assert result.exit_code == 0, result.output
    assert "path_total" in result.output and "done" in result.output
    files = sorted(p.name for p in (tmp_path / "run").iterdir())
    assert files == ["metrics.json", "trajectory.csv", "trajectory.png"]
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["success"] and metrics["type"] == "t1" and metrics["scenario"] == "fig13_safe_circle"
    assert metrics["units"]["path_total"] == "mm" and metrics["units"]["time_to_finish"] == "s"  # self-describing
    rows = list(csv.DictReader((tmp_path / "run" / "trajectory.csv").open()))
    assert rows[0]["mode"] == "attract" and {r["mode"] for r in rows} >= {"attract", "track"}
    assert float(rows[0]["x"]) == 0.0 and len(rows[0]) == 18
    assert (tmp_path / "run" / "trajectory.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "content,                                                   needle",
    [
        ('name = "x"\n[target]\nkind = "circle"\ncenter = [1, 2]\nradius = 80\nspeeed = 2\n', "target.speeed: unknown key"),
        ('name = "x"\n[target]\nkind = "circle"\ncenter = [1, 2]\nradius = "r"\n',          "target.radius"),
        ('name = "x"\n[rules]\nattraction = "none.rules"\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n',
                                                                                            "rules.attraction: no such file"),
        ('name = "x"\n[target]\nkind = "line"\nstart = [0, 0]\nend = [1, 1]\n[world]\ncircles = [[0, 20, 10]]\n',
                                                                                            "overlaps an obstacle"),
        ("name = [\n",                                                                      "not valid TOML"),
    ],
)
def test_bad_scenarios_exit_1_and_write_nothing(tmp_path, content, needle):
    path = tmp_path / "bad.toml"
    path.write_text(content)
    out = tmp_path / "out"
    result = run("simulate", str(path), "--out", str(out))
    assert result.exit_code == 1, result.output
    assert needle in result.output and "bad.toml:" in result.output
    assert not out.exists()


def test_simulate_missing_scenario_and_usage_errors(tmp_path):
    assert run("simulate", str(tmp_path / "none.toml")).exit_code == 1
    assert run("simulate", FIG13, "--type", "t3").exit_code == 2
    assert run("simulate", FIG13, "--seed", "-1").exit_code == 2


def test_compare_one_seed_prints_table_1(tmp_path):
    result = run("compare", FIG13, "--out", str(tmp_path))
    assert result.exit_code == 0, result.output
    assert "Table 1" in result.output and "(T1 - T2) / T2" in result.output
    runs = list(csv.DictReader((tmp_path / "runs.csv").open()))
    assert [r["type"] for r in runs] == ["t1", "it2"] and all(r["success"] == "True" for r in runs)
    t1, it2 = (float(r["path_total"]) for r in runs)
    assert f"{(t1 - it2) / it2 * 100:.2f}" in result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["compare.png", "runs.csv", "summary.csv", "summary.json"]


def test_compare_sweep_with_seeds_prints_statistics(tmp_path):
    result = run("compare", "random", "--seeds", "3", "--noise", "0,25", "--out", str(tmp_path))
    assert result.exit_code == 0, result.output
    assert "over 3 paired seeds" in result.output and "noise=25" in result.output and "noise=0" in result.output
    summary = list(csv.DictReader((tmp_path / "summary.csv").open()))
    assert {r["condition"] for r in summary} == {"noise=0 fou=1", "noise=25 fou=1"}
    assert len(list(csv.DictReader((tmp_path / "runs.csv").open()))) == 2 * 2 * 3


def test_compare_rejects_bad_sweeps():
    assert run("compare", FIG13, "--noise", "a,b").exit_code == 2
    assert run("compare", FIG13, "--fou-scale", "-1").exit_code == 2


def test_scenario_command_round_trips(tmp_path):
    out = tmp_path / "r7.toml"
    assert run("scenario", "7", "--out", str(out)).exit_code == 0
    result = run("simulate", str(out), "--out", str(tmp_path / "sim"))
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize("name, folder", [("fig13", "fig13"), ("../../etc/x y", "etc_x_y"), ("a\x00b", "a_b"),
                                          ("..", "scenario"), ("naïve", "na_ve")])
def test_the_default_output_folder_is_a_harmless_name(name, folder):
    from fuzzyrules_cli.simulate import _safe

    assert _safe(name) == folder
