"""Data fitting recovers a controller's own parameters from its outputs after a perturbation."""

from __future__ import annotations

import numpy as np

import fuzzyrules
from fuzzyrules.tune.problem import build
from fuzzyrules.tune.session import Session
from fuzzyrules.tune.spec import loads_spec
from tests.conftest import CASES_DIR

TOLERANCE = 5e-3
"""Absolute, on each recovered number (sigma 1.5, a trapezoid corner 3, a triangle peak 15): CMA-ES with
400 evaluations gets within 6e-4 of each (seeded, so this is the same every run)."""

SPEC = """\
rules = "{rules}"
controller = "tipper"

[[param]]
path = "service.good.sigma"
bounds = [0.5, 3]

[[param]]
path = "tip.average.b"
bounds = [12, 18]

[[param]]
path = "food.rancid.d"
bounds = [1.5, 5]

[data]
csv = "train.csv"
heldout = "held.csv"

[optimiser]
budget = 400
population = 8
sigma0 = 0.1
"""


def _data(path, evaluator, seed: int) -> None:
    rng = np.random.default_rng(seed)
    service, food = rng.uniform(0, 10, 100), rng.uniform(0, 10, 100)
    tip = evaluator.evaluate({"service": service, "food": food})["tip"]
    rows = "".join(f"{float(s)!r},{float(f)!r},{float(t)!r}\n" for s, f, t in zip(service, food, tip))
    path.write_text("service,food,tip\n" + rows)


def test_recovers_the_parameters_of_the_data_generating_controller(tmp_path):
    truth = fuzzyrules.compile(fuzzyrules.load(CASES_DIR / "tipper.rules"), "tipper")
    _data(tmp_path / "train.csv", truth, 0)
    _data(tmp_path / "held.csv", truth, 1)
    spec_text = SPEC.format(rules=CASES_DIR / "tipper.rules")
    original = build(loads_spec(spec_text, str(tmp_path / "spec.toml")), spec_text)
    true_values = {original.sites[i].path: original.sites[i].value for i in original.tuned}
    perturbed = original.values(original.start + np.array([0.15, -0.12, 0.2]))  # sigma 1.875, b 14.28, d 3.7
    (tmp_path / "start.rules").write_text(original.render(perturbed, final=True))

    spec_text = SPEC.format(rules=tmp_path / "start.rules")
    session = Session(loads_spec(spec_text, str(tmp_path / "spec.toml")), spec_text)
    state = session.run(session.start())
    tuned = session.problem.parameters(session.problem.values(np.asarray(state.best_z)))
    start = session.problem.parameters(session.problem.values(session.problem.start))
    assert all(abs(start[p] - true_values[p]) > 0.1 for p in true_values)  # it did start away from the truth
    for path, value in true_values.items():
        assert abs(tuned[path] - value) < TOLERANCE, (path, tuned[path], value)
    assert state.evaluations == 400 and state.best_cost < 1e-3 < state.start_cost
    outputs = session.finish(state)
    assert outputs.costs["heldout"]["tuned"] < 1e-3 < outputs.costs["heldout"]["start"]
