"""Sweep specs: what they accept, and every mistake located at its key path and line."""

from __future__ import annotations

import pytest

from fuzzyrules.study.plan import make_plan
from fuzzyrules.study.spec import SpecError, load_spec, loads_spec

from .helpers import SPEC, write_study


def problems(text: str, path: str = "spec.toml") -> list[tuple[int, str]]:
    with pytest.raises(SpecError) as e:
        loads_spec(text, path)
    return [(d.span.line if d.span else 0, d.message) for d in e.value.diagnostics]


def test_the_study_is_the_product_of_scenarios_conditions_variants_and_seeds(tmp_path):
    spec, text = load_spec(write_study(tmp_path))
    plan = make_plan(spec, text, chunk_size=3)
    assert [c.label() for c in plan.conditions] == ["noise=0", "noise=40"]
    assert [v.name for v in plan.variants] == ["t1", "it2"] and spec.baseline_name == "t1"
    assert [s.group for s in plan.sources] == ["short", "fig14_circle_obstacles"]
    assert plan.runs == 2 * 2 * 2 * 2
    # chunks never mix conditions or variants; every (condition, variant) sees the same (scenario, seed) runs
    runs = {}
    for c in plan.chunks:
        runs.setdefault((c.condition_index, c.variant.index), []).extend(c.runs)
    assert len(runs) == 4 and all(r == runs[(0, 0)] for r in runs.values())
    assert runs[(0, 0)] == [(0, None, 3), (0, None, 4), (1, None, 3), (1, None, 4)]
    assert [c.key for c in plan.chunks] == sorted(c.key for c in plan.chunks)


def test_random_sets_count_and_per_seed(tmp_path):
    text = SPEC.replace('shipped = ["fig14"]', 'shipped = ["fig14"]\n[[scenarios.random]]\ncount = 3\nfirst = 10\n'
                        '[[scenarios.random]]\nname = "drawn"\nper_seed = true\n')
    spec, text = load_spec(write_study(tmp_path, text))
    plan = make_plan(spec, text)
    counted, drawn = plan.sources[2:]
    assert counted.layouts(plan.seeds) == [(lay, s) for lay in (10, 11, 12) for s in (3, 4)]
    assert drawn.layouts(plan.seeds) == [(3, 3), (4, 4)]
    assert plan.runs == 2 * 2 * (2 + 2 + 6 + 2)


@pytest.mark.parametrize("text, line, needle", [
    ('[scenarios]\nshipped = ["fig13"]\n[variants.a]\ntype = "t3"\n', 4,
     "variants.a.type: Input should be 't1' or 'it2'"),
    ('[scenarios]\nshipped = ["fig13"]\n[variants.a]\nfou_scale = -1\n', 4, "variants.a.fou_scale"),
    ('[scenarios]\nshipped = ["fig13"]\n[variants.a.control]\nd_onn = 3\n', 4, "variants.a.control.d_onn: unknown key"),
    ('[scenarios]\nshipped = ["fig13"]\n[variants.a]\n[noise]\nsensor = [0, "x"]\n', 5, "noise.sensor.1"),
    ('[scenarios]\nshipped = ["fig13"]\n[variants.a]\n[seeds]\ncount = 0\n', 5, "seeds.count"),
    ('[scenarios]\nrandom = { per_seed = true, count = 3 }\n[variants.a]\n', 2, "give either count"),
    ('[scenarios]\nshipped = ["fig99"]\n[variants.a]\n', 2, "no shipped scenario 'fig99'"),
    ('[scenarios]\nfiles = ["none.toml"]\n[variants.a]\n', 2, "no such scenario file"),
    ('[scenarios]\nglobs = ["nothing/*.toml"]\n[variants.a]\n', 2, "matches no file"),
    ('baseline = "b"\n[scenarios]\nshipped = ["fig13"]\n[variants.a]\n', 1, "baseline: no variant 'b'"),
    ('[scenarios]\nshipped = ["fig13"]\n[variants.a]\nattraction = "nope.rules"\n', 4, "no such .rules file"),
    ('[scenarios]\nshipped = ["fig13"]\n', 1, "variants: Field required"),
    ("[scenarios\n", 1, "not valid TOML"),
])
def test_mistakes_are_located(tmp_path, text, line, needle):
    found = problems(text, str(tmp_path / "spec.toml"))
    assert any(needle in message and at == line for at, message in found), found


def test_an_override_that_breaks_a_scenario_is_refused_before_any_run(tmp_path):
    text = SPEC.replace("control = { t_max = 2.0 }\n", "control = { t_max = 2.0, d_on = 60, d_off = 50 }\n", 1)
    spec, text = load_spec(write_study(tmp_path, text))
    with pytest.raises(SpecError) as e:
        make_plan(spec, text)
    found = [(d.span.line, d.message) for d in e.value.diagnostics]
    header = text.splitlines().index("[variants.t1]") + 2  # its control = { ... }
    assert [line for line, _ in found] == [header, header]  # one per scenario of the study
    assert "variants.t1: with scenario 'short': d_off must be >= d_on" in found[0][1]


def test_a_wrong_value_and_a_missing_file_are_reported_together(tmp_path):
    text = ('[scenarios]\nfiles = ["missing.toml"]\nshipped = ["fig99"]\n\n[seeds]\ncount = "many"\n\n'
            '[variants.a]\ntype = "t1"\navoidance = "nowhere.rules"\n\n[variants.b]\ntype = "t3"\n')
    found = problems(text, str(tmp_path / "spec.toml"))
    assert [line for line, _ in found] == [2, 3, 6, 10, 13], found  # sorted by position, one each
    assert "no such scenario file" in found[0][1] and "no shipped scenario 'fig99'" in found[1][1]
    assert "seeds.count" in found[2][1] and "no such .rules file" in found[3][1] and "variants.b.type" in found[4][1]


def test_a_value_given_badly_is_not_also_reported_as_missing(tmp_path):
    # scenarios is not a table: pydantic says so, and "the study has no scenario" would only repeat it
    found = problems('scenarios = 3\nbaseline = "a"\n\n[variants.a]\ntype = "t9"\n', str(tmp_path / "spec.toml"))
    assert len(found) == 2 and all("no scenario" not in m and "no variant" not in m for _, m in found), found
