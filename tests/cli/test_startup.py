"""What the `fuzzy` command imports before it works, and the shipped files it knows by name.

Start-up time itself is measured in benchmarks/startup.py (ratios against yardsticks); here only *what*
is imported, which does not depend on the machine: a fresh interpreter runs the command and lists the
modules it ended up with.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from fuzzyrules import shipped
from fuzzyrules_cli.main import app

from ..conftest import ROOT

HEAVY = ("numba", "matplotlib", "scipy", "fuzzyrules.compile.controller", "fuzzyrules.sim.loop",
         "fuzzyrules.sim.scenario", "fuzzyrules.interop", "fuzzyrules.export_c", "fuzzyrules.plot",
         "dask", "distributed", "pyarrow", "fuzzyrules.study")
MODEL = ("numpy", "pydantic", "lark", "fuzzyrules.model", "fuzzyrules.dsl")
runner = CliRunner()


def modules_after(*args: str) -> set[str]:
    """The top modules and fuzzyrules packages imported by `fuzzy ARGS` in a fresh interpreter."""
    code = ("import sys, json\n"
            f"sys.argv = ['fuzzy', *{list(args)!r}]\n"
            "from fuzzyrules_cli.main import app\n"
            "try:\n    app(standalone_mode=False)\nexcept SystemExit:\n    pass\n"
            "print(json.dumps(sorted(sys.modules)))\n")
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return set(json.loads(done.stdout.splitlines()[-1]))


def loaded(modules: set[str], names) -> list[str]:
    return [n for n in names if any(m == n or m.startswith(n + ".") for m in modules)]


@pytest.mark.parametrize("args", [["--help"], ["--version"], ["simulate", "--help"], ["check", "--help"]])
def test_help_and_version_import_neither_the_engine_nor_the_model(args):
    modules = modules_after(*args)
    own = HEAVY + tuple(m for m in MODEL if m != "pydantic")  # typer itself imports pydantic for a command's help
    assert loaded(modules, own) == []
    if args in (["--help"], ["--version"]):
        assert loaded(modules, MODEL) == []


def test_check_imports_the_model_but_not_numba_the_compiler_the_simulator_or_matplotlib():
    modules = modules_after("check", "rules/attraction.rules")
    assert loaded(modules, MODEL) == list(MODEL)
    assert loaded(modules, HEAVY) == []
    assert loaded(modules, ("rich",)) == []  # its output is plain text (fuzzyrules_cli.text)


def test_fmt_imports_no_engine():
    assert loaded(modules_after("fmt", "--check", "rules/attraction.rules"), HEAVY) == []


# ---------------------------------------------------------------- shipped files by name


def run(*args):
    return runner.invoke(app, list(args), env={"NO_COLOR": "1", "COLUMNS": "150"})


def test_scenario_list_shows_every_shipped_scenario_and_controller():
    result = run("scenario", "--list")
    assert result.exit_code == 0, result.output
    for path in [*(ROOT / "scenarios").glob("*.toml"), *(ROOT / "rules").glob("*.rules")]:
        assert path.stem in result.output


def test_a_shipped_scenario_by_name_or_prefix_prints_its_file():
    text = (ROOT / "scenarios" / "fig14_circle_obstacles.toml").read_text()
    for name in ("fig14", "fig14_circle_obstacles", "fig14_circle_obstacles.toml"):
        result = run("scenario", name)
        assert result.exit_code == 0 and result.stdout == text, (name, result.output)


@pytest.mark.parametrize("name", ["fig1", "fig99", "nowhere"])  # ambiguous, unknown, unknown
def test_an_unknown_or_ambiguous_scenario_name_lists_the_shipped_ones(name, tmp_path):
    result = run("simulate", name, "--out", str(tmp_path / "x"))
    assert result.exit_code == 1
    assert f"no such scenario file or shipped scenario: {name}" in result.output
    assert "fig13_safe_circle, fig14_circle_obstacles, fig15_sine_obstacles" in result.output
    assert not (tmp_path / "x").exists()
    scenario = run("scenario", name)
    assert scenario.exit_code == 2 and "expected a seed" in scenario.output


def test_check_and_eval_take_a_shipped_controller_by_name():
    checked = run("check", "attraction", "avoidance")
    assert checked.exit_code == 0 and "controller attraction" in checked.output and "system avoidance" in checked.output
    evaluated = run("eval", "attraction", "-i", "d=100", "-i", "phi=0.1", "--format", "json")
    by_path = run("eval", str(ROOT / "rules" / "attraction.rules"), "-i", "d=100", "-i", "phi=0.1", "--format", "json")
    assert evaluated.exit_code == 0 and evaluated.stdout == by_path.stdout


def test_a_file_in_the_current_folder_wins_over_a_shipped_name(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "attraction").write_text("controller mine { }\n")
    result = run("check", "attraction")
    assert "controller mine" in result.output or result.exit_code == 1  # our file, not the shipped one
    assert "controller attraction" not in result.output


def test_the_shipped_folders_are_the_repository_folders_in_a_checkout():
    assert shipped.folder("rules") == ROOT / "rules" and shipped.folder("scenarios") == ROOT / "scenarios"
    assert shipped.find("scenarios", "fig1") is None  # three match: ambiguous
    assert shipped.find("rules", "attraction.rules") == ROOT / "rules" / "attraction.rules"
