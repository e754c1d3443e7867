"""Invalid tune specs: every problem reported at once, each at its key's line."""

from __future__ import annotations

import pytest

from fuzzyrules.tune.problem import build, loads_spec
from fuzzyrules.tune.spec import TuneSpecError
from tests.conftest import CASES_DIR, RULES_DIR


def _errors(text: str, path: str) -> list[tuple[int, str]]:
    with pytest.raises(TuneSpecError) as e:
        spec = loads_spec(text, path)
        build(spec, text)
    return [(d.span.line, d.message) for d in e.value.diagnostics]


def test_schema_errors_are_located_by_key_path_and_line(tmp_path):
    text = f"""\
rules = "{CASES_DIR / 'tipper.rules'}"
controller = "tipper"

[[centres]]
variables = ["tip"]

[[centres]]
variables = ["service"]
mirorr = 5.0

[data]
csv = "x.csv"
metric = "r2"

[optimiser]
sigma0 = 3
"""
    got = _errors(text, str(tmp_path / "spec.toml"))
    assert got == [
        (9, "centres.1.mirorr: unknown key"),
        (13, "data.metric: Input should be 'rmse' or 'mae', got 'r2'"),
        (16, "optimiser.sigma0: Input should be less than or equal to 1, got 3"),
    ]


def test_realisation_errors_are_located_all_at_once(tmp_path):
    text = f"""\
rules = "{RULES_DIR / 'attraction.rules'}"
controller = "attraction"

[[centres]]
variables = ["d", "dd"]

[[centres]]
variables = ["d"]
mirror = 300.0

[[widths]]
variables = ["phi"]
bounds = [0.5, 0.9]

[[param]]
path = "phi.Z.sigma"
bounds = [0.3, 0.5]

[[fous]]
variables = ["VR"]
tie = true

[[param]]
path = "VL.S.value"
bounds = [0, 50]

[closed_loop]
scenarios = ["fig13"]
"""
    got = _errors(text, str(tmp_path / "spec.toml"))
    assert got == [
        (5, "centres.0.variables.1: no variable 'dd' in controller 'attraction' (known: d, phi, VR, VL)"),
        (9, "centres.1.mirror: centres(d): the universe [0, 700] is not symmetric around 300"),
        (13, "widths.0.bounds: widths(phi): bounds are factors of the start with 0 < lo <= 1 <= hi and lo < hi, "
             "got [0.5, 0.9]"),
        (17, "param.0.bounds: param(attraction.phi.Z.sigma): the start value 0.22 is outside the bounds [0.3, 0.5]"),
    ]


def test_a_number_tuned_twice_and_syntax_errors(tmp_path):
    text = f"""\
rules = "{RULES_DIR / 'attraction.rules'}"
controller = "attraction"

[[centres]]
variables = ["VR"]

[[param]]
path = "VL.S.value"
bounds = [0, 50]

[closed_loop]
scenarios = ["fig13"]
"""
    got = _errors(text, str(tmp_path / "spec.toml"))
    # VR and VL are declared together: VL.S.value is VR.S.value, which centres(VR) already tunes
    assert got == [(7, "param.0: attraction.VR.S.value is already tuned by centres(VR)")]
    bad = _errors('rules = "x.rules"\ncontroller = [1,\n', str(tmp_path / "spec.toml"))
    assert len(bad) == 1 and bad[0][1].startswith("not valid TOML")


def test_one_objective_and_something_to_tune(tmp_path):
    text = f'rules = "{CASES_DIR / "tipper.rules"}"\ncontroller = "tipper"\n'
    got = _errors(text, str(tmp_path / "spec.toml"))
    assert got == [(1, "(top level): give one objective: a [data] table or a [closed_loop] table")]


def test_schema_and_realisation_errors_come_together(tmp_path):
    text = f"""\
rules = "{RULES_DIR / 'attraction.rules'}"
controller = "attraction"

[[centres]]
variables = ["dd"]

[[widths]]
variables = ["phi"]
bounds = [0.5, -1]

[[fous]]
variables = ["VR"]
max = 2.0

[closed_loop]
scenarios = ["fig14"]
noise = {{ sensor = [-1, 10] }}
"""
    got = _errors(text, str(tmp_path / "spec.toml"))
    assert got == [
        (5, "centres.0.variables.0: no variable 'dd' in controller 'attraction' (known: d, phi, VR, VL)"),
        (9, "widths.0.bounds.1: Input should be greater than 0, got -1"),
        (13, "fous.0.max: fous(VR): a footprint starts wider (3) than max 2"),
        (17, "closed_loop.noise.sensor.0: Input should be greater than or equal to 0, got -1"),
    ]


def test_noise_grids_and_random_layouts_are_located(tmp_path):
    text = f"""\
rules = "{RULES_DIR / 'attraction.rules'}"
controller = "attraction"

[[centres]]
variables = ["VR"]

[closed_loop]
scenarios = ["fig14"]
noise = {{ wheel_slpi = [0.1] }}

[[closed_loop.random]]
count = 0
generator = "nope"

[[closed_loop.random]]
per_seed = true
count = 3
"""
    got = _errors(text, str(tmp_path / "spec.toml"))
    assert [line for line, _ in got] == [9, 12, 13, 15]
    assert got[0][1] == "closed_loop.noise.wheel_slpi: unknown key"
    assert got[1][1] == "closed_loop.random.0.count: Input should be greater than or equal to 1, got 0"
    assert got[2][1].startswith("closed_loop.random.0.generator: Input should be 'random', 'open', ")
    assert got[3][1].startswith("closed_loop.random.1: give either count (layouts from seeds first")


def test_one_noise_level_or_a_grid_and_something_to_drive(tmp_path):
    head = f'rules = "{RULES_DIR / "attraction.rules"}"\ncontroller = "attraction"\n[[centres]]\nvariables = ["VR"]\n'
    got = _errors(head + '[closed_loop]\nscenarios = ["fig14"]\nsensor_noise = 5\nnoise = { sensor = [1, 2] }\n',
                  str(tmp_path / "a.toml"))
    assert got == [(5, "closed_loop: give sensor_noise (one level) or noise.sensor (a grid), not both")]
    got = _errors(head + "[closed_loop]\nt_max = 5\n", str(tmp_path / "b.toml"))
    assert got == [(5, "closed_loop: no training scenario: give scenarios or [[closed_loop.random]] tables")]


def test_the_rules_file_is_beside_the_spec_or_shipped(tmp_path):
    """`rules` is found as a scenario's [rules] are: beside the spec first, then among the shipped files;
    a name that is neither is located at `rules`, with a hint naming both places."""
    spec = loads_spec('rules = "attraction"\ncontroller = "attraction"\n[[centres]]\nvariables = ["d"]\n'
                      '[closed_loop]\nscenarios = ["fig14"]\n', str(tmp_path / "spec.toml"))
    assert spec.rules_path() == RULES_DIR / "attraction.rules"
    (tmp_path / "attraction").write_text((RULES_DIR / "attraction.rules").read_text())
    assert spec.rules_path() == tmp_path / "attraction"  # a file beside the spec wins
    text = 'rules = "attractoin"\ncontroller = "attraction"\n[[centres]]\nvariables = ["d"]\n'
    with pytest.raises(TuneSpecError) as e:
        build(loads_spec(text, str(tmp_path / "spec.toml")), text)
    (problem,) = [d for d in e.value.diagnostics if d.message.startswith("rules:")]
    assert problem.span.line == 1 and problem.message.startswith("rules: no such file")
    assert "shipped" in problem.hint
