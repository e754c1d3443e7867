"""`fuzzy tune`: deterministic for a seed, resumable from its checkpoint, closed loop, clear refusals."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import fuzzyrules
from fuzzyrules.tune.optimise import State
from fuzzyrules_cli.main import app
from tests.conftest import CASES_DIR, RULES_DIR

runner = CliRunner()
OUTPUTS = ("tipper.rules", "report.json", "convergence.png", "membership.png")


def fuzzy(*args):
    return runner.invoke(app, [str(a) for a in args], env={"NO_COLOR": "1", "COLUMNS": "150"})


@pytest.fixture(scope="module")
def tipper_spec(tmp_path_factory):
    folder = tmp_path_factory.mktemp("tipper")
    truth = fuzzyrules.compile(fuzzyrules.load(CASES_DIR / "tipper.rules"), "tipper")
    rng = np.random.default_rng(0)
    service, food = rng.uniform(0, 10, 60), rng.uniform(0, 10, 60)
    tip = 1.1 * truth.evaluate({"service": service, "food": food})["tip"] + rng.normal(0, 0.5, 60)  # tips 10 % more
    (folder / "data.csv").write_text("service,food,tip\n" + "".join(
        f"{float(s)!r},{float(f)!r},{float(t)!r}\n" for s, f, t in zip(service, food, tip)))
    spec = folder / "spec.toml"
    spec.write_text(f"""\
rules = "{CASES_DIR / 'tipper.rules'}"
controller = "tipper"

[[centres]]
variables = ["tip"]

[[widths]]
variables = ["service"]
tie = true

[data]
csv = "data.csv"
metric = "mae"

[optimiser]
budget = 30
population = 5
seed = 4
""")
    return spec


def checkpoint(folder) -> dict:
    """What a checkpoint holds, compared by value: its pickle's bytes also carry memory cmaes leaves
    uninitialised (`np.empty` of a termination history it fills as it goes), which differs between processes."""
    state = State.loads((folder / "checkpoint.pkl").read_bytes())
    cma = state.cma
    return {**{k: v for k, v in vars(state).items() if k != "cma"}, "mean": cma.mean.tolist(),
            "sigma": float(cma._sigma), "C": cma._C.tolist(), "generation_cma": cma.generation}


def _files(folder) -> dict[str, bytes]:
    return {**{name: (folder / name).read_bytes() for name in OUTPUTS}, "checkpoint": checkpoint(folder)}


def test_two_runs_give_identical_outputs(tipper_spec, tmp_path):
    a, b = fuzzy("tune", tipper_spec, "--out", tmp_path / "a"), fuzzy("tune", tipper_spec, "--out", tmp_path / "b")
    assert a.exit_code == 0, a.output
    assert b.exit_code == 0, b.output
    assert _files(tmp_path / "a") == _files(tmp_path / "b")
    report = json.loads((tmp_path / "a" / "report.json").read_text())
    assert report["optimiser"]["evaluations"] == 30 and len(report["history"]) == 6
    assert report["costs"]["training"]["tuned"] < report["costs"]["training"]["start"]
    tuned = (tmp_path / "a" / "tipper.rules").read_text()
    assert tuned.startswith("# Tuned by `fuzzy tune`") and "data fit (MAE) of data.csv" in tuned.split("\ncontroller")[0]
    assert fuzzy("check", "--strict", tmp_path / "a" / "tipper.rules").exit_code == 0
    assert fuzzy("fmt", "--check", tmp_path / "a" / "tipper.rules").exit_code == 0


def test_resumed_run_ends_as_an_uninterrupted_one(tipper_spec, tmp_path):
    whole = fuzzy("tune", tipper_spec, "--out", tmp_path / "whole")
    assert whole.exit_code == 0, whole.output
    first = fuzzy("tune", tipper_spec, "--out", tmp_path / "split", "--budget", 10)  # stops after 2 generations
    assert first.exit_code == 0, first.output
    report = json.loads((tmp_path / "split" / "report.json").read_text())
    assert report["optimiser"]["generations"] == 2
    rest = fuzzy("tune", tipper_spec, "--out", tmp_path / "split")
    assert rest.exit_code == 0, rest.output
    assert "resuming" in rest.output and "generation 2, 10 evaluations" in rest.output
    assert _files(tmp_path / "split") == _files(tmp_path / "whole")


def test_a_checkpoint_of_another_spec_is_refused(tipper_spec, tmp_path):
    assert fuzzy("tune", tipper_spec, "--out", tmp_path, "--budget", 5).exit_code == 0
    other = tipper_spec.with_name("other.toml")
    other.write_text(tipper_spec.read_text().replace("seed = 4", "seed = 5"))
    refused = fuzzy("tune", other, "--out", tmp_path)
    assert refused.exit_code == 1 and "checkpoint of another spec" in refused.output
    assert fuzzy("tune", other, "--out", tmp_path, "--force", "--budget", 5).exit_code == 0


def test_a_data_fit_refuses_the_cluster(tipper_spec, tmp_path):
    result = fuzzy("tune", tipper_spec, "--out", tmp_path, "--workers", "2")
    assert result.exit_code == 1 and "--workers and --scheduler run closed-loop tunes" in result.output
    assert not (tmp_path / "checkpoint.pkl").exists()


def test_spec_errors_are_rendered_located(tmp_path):
    spec = tmp_path / "bad.toml"
    spec.write_text(f'rules = "{CASES_DIR / "tipper.rules"}"\ncontroller = "tipper"\n\n[[widths]]\n'
                    'variables = ["srvice"]\n\n[data]\ncsv = "none.csv"\n')
    result = fuzzy("tune", spec, "--out", tmp_path / "out")
    assert result.exit_code == 1
    assert f"{spec}:5:1: error: widths.0.variables.0: no variable 'srvice'" in result.output
    assert "Traceback" not in result.output


def test_a_small_closed_loop_tune_lowers_the_training_cost_deterministically(tmp_path):
    spec = tmp_path / "loop.toml"
    spec.write_text(f"""\
rules = "{RULES_DIR / 'attraction.rules'}"
controller = "attraction"

[[centres]]
variables = ["VR"]

[closed_loop]
scenarios = ["fig13"]
seeds = {{ count = 2 }}
heldout_seeds = {{ count = 2, first = 100 }}
t_max = 2.0

[closed_loop.cost]
capture_time = 0.0
no_capture = 0.0
final_distance = 1.0

[optimiser]
budget = 8
population = 4
seed = 1
""")
    runs = [fuzzy("tune", spec, "--out", tmp_path / name) for name in ("a", "b")]
    for r in runs:
        assert r.exit_code == 0, r.output
    reports = [json.loads((tmp_path / name / "report.json").read_text()) for name in ("a", "b")]
    assert reports[0] == reports[1]
    costs = reports[0]["costs"]
    assert costs["training"]["tuned"] < costs["training"]["start"] - 1.0  # mm closer to the target, on average
    assert costs["heldout"]["tuned"] is not None
    assert (tmp_path / "a" / "attraction.rules").read_text() == (tmp_path / "b" / "attraction.rules").read_text()
