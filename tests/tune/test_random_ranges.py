"""`[[scenarios.random]]` (and `[[closed_loop.random]]`) with the generator's ranges: they shape the layouts,
bad ones are located, and a spec without them keeps its digest (the ranges are left out of its dump)."""

from __future__ import annotations

import pytest

from fuzzyrules.sim.generate import random_scenario
from fuzzyrules.study.plan import make_plan
from fuzzyrules.study.spec import SpecError, loads_spec
from fuzzyrules.tune.closed import training_set
from fuzzyrules.tune.spec import loads_spec as loads_tune_spec
from tests.conftest import RULES_DIR

STUDY = """\
[scenarios]
[[scenarios.random]]
count = 3
first = 7
{extra}
[variants.t1]
type = "t1"
"""


def test_the_ranges_shape_the_layouts_and_the_defaults_change_nothing(tmp_path):
    for seed in (7, 8, 9):
        plain, same = random_scenario(seed), random_scenario(seed, obstacles=(2, 6), obstacle_radius=(10.0, 25.0),
                                                                 target_speed=(8.0, 12.0))
        assert plain == same  # the defaults are the module's constants: every earlier layout is unchanged
        bare = random_scenario(seed, obstacles=(0, 0), target_speed=(13.0, 13.0))
        assert bare.world.circles == [] and plain.world.circles
        speed = bare.target.vx if bare.target.kind == "sinusoid" else bare.target.speed
        assert speed == 13.0
        big = random_scenario(seed, obstacles=(3, 3), obstacle_radius=(40.0, 40.0))
        assert all(r == 40.0 for _, _, r in big.world.circles)
    spec = loads_spec(STUDY.format(extra="obstacles = [0, 0]\ntarget_speed = [13, 13]"), str(tmp_path / "s.toml"))
    plan = make_plan(spec)
    assert plan.sources[0].ranges == (("obstacles", (0, 0)), ("target_speed", (13.0, 13.0)))
    tune = loads_tune_spec(f"""\
rules = "{RULES_DIR / 'attraction.rules'}"
controller = "attraction"
[[centres]]
variables = ["VR"]
[closed_loop]
[[closed_loop.random]]
count = 2
obstacles = [0, 0]
""", str(tmp_path / "t.toml"))
    runs = training_set(tune, "").runs
    assert len(runs) == 2 * 8 and all(s.world.circles == [] for s, _ in runs)


def test_a_spec_without_ranges_dumps_as_before(tmp_path):
    dumped = loads_spec(STUDY.format(extra=""), str(tmp_path / "s.toml")).model_dump(mode="json")
    assert dumped["scenarios"]["random"] == [{"name": None, "generator": "random", "count": 3, "first": 7,
                                              "per_seed": False, "base": None}]


@pytest.mark.parametrize(("extra", "line", "message"), [
    ("obstacles = [5, 2]", 1, "scenarios.random.0: obstacles: expected [lo, hi] with lo <= hi, got [5, 2]"),
    ("target_speed = [0, 10]", 5, "scenarios.random.0.target_speed.0: Input should be greater than 0"),
    ('generator = "clutter_6"\nobstacle_radius = [5, 9]', 1,
     "scenarios.random.0: obstacle_radius is for generator 'random' only"),
])
def test_bad_ranges_are_located(tmp_path, extra, line, message):
    """(The sweep's locator puts a problem of a whole [[scenarios.random]] table at [scenarios].)"""
    with pytest.raises(SpecError) as e:
        loads_spec(STUDY.format(extra=extra), str(tmp_path / "s.toml"))
    (d,) = e.value.diagnostics
    assert d.span.line == line and d.message.startswith(message), (d.span.line, d.message)
