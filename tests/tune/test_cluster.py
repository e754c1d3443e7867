"""The closed loop on the sweep engine's executors: the same costs as the in-process lockstep batch, bit for
bit, in slices here and on a real 2-worker local cluster; an unreachable scheduler is one line and exit 1."""

from __future__ import annotations

import json
import socket

import numpy as np
import pytest
from typer.testing import CliRunner

from fuzzyrules.study.execute import InProcess
from fuzzyrules.tune import objective
from fuzzyrules.tune.cluster import SweepLoop
from fuzzyrules.tune.session import Session
from fuzzyrules.tune.spec import loads_spec
from fuzzyrules_cli.main import app
from tests.conftest import RULES_DIR

pytestmark = pytest.mark.xdist_group("dask")
runner = CliRunner()

SPEC = f"""\
rules = "{RULES_DIR / 'attraction.rules'}"
controller = "attraction"
kind = "it2"

[[centres]]
variables = ["VR"]

[[fous]]
variables = ["d"]
tie = true

[closed_loop]
scenarios = ["fig14"]
seeds = {{ count = 3 }}
noise = {{ sensor = [10, 40], wheel_slip = [0.03] }}
t_max = 2.5

[[closed_loop.random]]
count = 2
first = 5

[closed_loop.cost]
capture_time = 0.0
no_capture = 0.0
final_distance = 1.0

[optimiser]
budget = 6
population = 3
seed = 2
"""


def fuzzy(*args):
    return runner.invoke(app, [str(a) for a in args], env={"NO_COLOR": "1", "COLUMNS": "200"})


def test_slices_of_a_generation_give_the_in_process_costs_bit_for_bit(tmp_path):
    spec = loads_spec(SPEC, str(tmp_path / "spec.toml"))
    session = Session(spec, SPEC)
    training = session.train.training
    assert len(training.conditions) == 2 and len(training.runs) == 3 + 2 * 3  # fig14 x 3 seeds, 2 layouts x 3
    rng = np.random.default_rng(0)
    lo, hi = session.problem.bounds.T
    start = session.problem.start
    candidates = [objective.candidate(session.problem, session.problem.values(
        np.clip(start + 0.15 * (hi - lo) * rng.standard_normal(len(start)), lo, hi))) for _ in range(3)]
    assert all(c is not None for c in candidates)
    here = session.train.metrics(candidates)
    sliced = SweepLoop(spec, training, InProcess(), tasks=2).metrics(candidates)  # slices of 1 and 2
    keys = ("time_to_capture", "min_clearance", "path_total", "final_distance", "collision", "success")
    assert [[{k: m[k] for k in keys} for m in runs] for runs in here] == sliced
    costs = session.train.costs(candidates)
    assert SweepLoop(spec, training, InProcess(), tasks=3).costs(candidates) == costs
    assert len(set(costs)) == 3  # three candidates, three costs: the comparison means something
    distances = [m["final_distance"] for m in here[0]]
    assert distances[:9] != distances[9:]  # the two noise levels are two different sets of runs


def test_two_workers_write_the_files_one_process_writes(tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    alone = fuzzy("tune", spec, "--out", tmp_path / "alone")
    assert alone.exit_code == 0, alone.output
    shared = fuzzy("tune", spec, "--out", tmp_path / "dask", "--workers", 2)
    assert shared.exit_code == 0, shared.output
    for name in ("attraction.rules", "report.json", "convergence.png", "membership.png"):
        assert (tmp_path / "dask" / name).read_bytes() == (tmp_path / "alone" / name).read_bytes(), name
    report = json.loads((tmp_path / "alone" / "report.json").read_text())
    assert report["costs"]["training"]["tuned"] < report["costs"]["training"]["start"]


def test_an_unreachable_scheduler_is_one_line_and_exit_1(tmp_path):
    with socket.socket() as s:  # a port nothing listens on: bound, then closed
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    result = fuzzy("tune", spec, "--out", tmp_path / "out", "--scheduler", f"tcp://127.0.0.1:{port}",
                   "--connect-timeout", 0.5)
    assert result.exit_code == 1
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith(f"error: cannot reach the Dask scheduler at tcp://127.0.0.1:{port}")
    assert not (tmp_path / "out").exists()
