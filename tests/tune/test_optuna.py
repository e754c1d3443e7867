"""`--optimizer optuna`: deterministic for a seed, resumed exactly, lowers the cost; without optuna, one
clear line and exit 1."""

from __future__ import annotations

import importlib.util
import json

import pytest

from fuzzyrules.tune.optimise import State

from .test_command import fuzzy, tipper_spec  # noqa: F401 - the fixture

FILES = ("tipper.rules", "report.json", "convergence.png", "membership.png")


def _files(folder) -> dict:
    state = State.loads((folder / "checkpoint.pkl").read_bytes())
    return {**{name: (folder / name).read_bytes() for name in FILES}, "trials": state.cma.trials,
            "best": (state.best_z, state.best_cost)}


def test_optuna_is_deterministic_resumable_and_improves(tipper_spec, tmp_path):  # noqa: F811
    pytest.importorskip("optuna")
    whole = fuzzy("tune", tipper_spec, "--out", tmp_path / "whole", "--optimizer", "optuna")
    assert whole.exit_code == 0, whole.output
    again = fuzzy("tune", tipper_spec, "--out", tmp_path / "again", "--optimizer", "optuna")
    assert again.exit_code == 0, again.output
    assert _files(tmp_path / "again") == _files(tmp_path / "whole")
    first = fuzzy("tune", tipper_spec, "--out", tmp_path / "split", "--optimizer", "optuna", "--budget", 10)
    assert first.exit_code == 0, first.output
    rest = fuzzy("tune", tipper_spec, "--out", tmp_path / "split", "--optimizer", "optuna")
    assert rest.exit_code == 0 and "generation 2, 10 evaluations" in rest.output, rest.output
    assert _files(tmp_path / "split") == _files(tmp_path / "whole")
    report = json.loads((tmp_path / "whole" / "report.json").read_text())
    assert report["optimiser"]["method"] == "optuna" and report["optimiser"]["evaluations"] == 30
    assert report["costs"]["training"]["tuned"] < report["costs"]["training"]["start"]
    trials = State.loads((tmp_path / "whole" / "checkpoint.pkl").read_bytes()).cma.trials
    assert len(trials) == 31  # the start and 30 evaluations, each inside the box
    assert "optuna TPE seed 4" in (tmp_path / "whole" / "tipper.rules").read_text()
    # a checkpoint of the other optimiser is another spec
    refused = fuzzy("tune", tipper_spec, "--out", tmp_path / "whole")
    assert refused.exit_code == 1 and "checkpoint of another spec" in refused.output


def test_without_optuna_one_clear_line(tipper_spec, tmp_path, monkeypatch):  # noqa: F811
    find = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "optuna" else find(name, *a))
    result = fuzzy("tune", tipper_spec, "--out", tmp_path, "--optimizer", "optuna")
    assert result.exit_code == 1
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert lines == ["error: optuna is not installed: pip install optuna (or choose [optimiser] method = \"cmaes\", "
                     "the default)"]
    assert not (tmp_path / "checkpoint.pkl").exists()
    bad = fuzzy("tune", tipper_spec, "--out", tmp_path, "--optimizer", "nevergrad")
    assert bad.exit_code == 1 and "--optimizer: expected cmaes or optuna, got 'nevergrad'" in bad.output
