"""The tuned file: only the tuned numbers change, it stays `fmt`- and `check --strict`-clean, and it evaluates
exactly as a model built with the same parameters set programmatically."""

from __future__ import annotations

import re

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules.dsl.format import format_text
from fuzzyrules.model.terms import IntervalFou
from fuzzyrules.tune.objective import candidate
from fuzzyrules.tune.problem import build
from fuzzyrules.tune.spec import loads_spec
from tests.conftest import RULES_DIR

SPEC = f"""\
rules = "{RULES_DIR / 'attraction.rules'}"
controller = "attraction"
kind = "it2"

[[centres]]
variables = ["d"]

[[centres]]
variables = ["phi"]
mirror = 0.0

[[widths]]
variables = ["phi"]
tie = true

[[fous]]
variables = ["d"]
tie = true

[[fous]]
variables = ["phi"]

[[centres]]
variables = ["VR"]

[[fous]]
variables = ["VR"]

[closed_loop]
scenarios = ["fig13"]
"""


@pytest.fixture(scope="module")
def problem():
    return build(loads_spec(SPEC, "spec.toml"), SPEC)


def _programmatic(document, problem, values):
    """The document with each tuned site's value set in the model itself (no text involved)."""
    by_term: dict[tuple, dict[str, float]] = {}
    for i, v in values.items():
        s = problem.sites[i]
        for var in s.variables:
            by_term.setdefault((s.controller, var, s.term), {})[s.param] = v
    controllers = []
    for c in document.controllers:
        variables = {}
        for role in ("inputs", "outputs"):
            out = []
            for var in getattr(c, role):
                terms = []
                for t in var.terms:
                    changes = by_term.get((c.name, var.name, t.name), {})
                    shape = t.shape.model_copy(update={k: v for k, v in changes.items()
                                                       if k not in ("fou.lo", "fou.hi", "spread")})
                    fou = t.fou
                    if "fou.lo" in changes or "fou.hi" in changes:
                        fou = fou.model_copy(update={k[4:]: v for k, v in changes.items() if k.startswith("fou.")})
                    if isinstance(fou, IntervalFou):  # c +- d
                        d = changes.get("spread", (t.fou.hi - t.fou.lo) / 2)
                        fou = IntervalFou(lo=shape.value - d, hi=shape.value + d)
                    terms.append(t.model_copy(update={"shape": shape, "fou": fou}))
                out.append(var.model_copy(update={"terms": tuple(terms)}))
            variables[role] = tuple(out)
        controllers.append(c.model_copy(update=variables))
    return document.model_copy(update={"controllers": tuple(controllers)})


def _numbers_removed(text: str, problem, changed: set[int]) -> str:
    """The text with the changed sites blanked: what must stay identical."""
    out, at = [], 0
    for i in sorted(changed, key=lambda i: problem.sites[i].start):
        out += [text[at:problem.sites[i].start], "#"]
        at = problem.sites[i].end
    return "".join(out + [text[at:]])


def test_start_coordinates_reproduce_the_file(problem):
    values = problem.values(problem.start)
    assert all(v == problem.sites[i].value for i, v in values.items())
    assert problem.render(values, final=True) == problem.text


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_tuned_file_evaluates_as_its_parameters(problem, seed):
    rng = np.random.default_rng(seed)
    lo, hi = problem.bounds.T
    while True:  # a candidate the search would evaluate: it passes `fuzzy check --strict`
        values = problem.values(lo + rng.uniform(0.1, 0.9, problem.size) * (hi - lo))
        if candidate(problem, values) is not None:
            break
    text = problem.render(values, "tuned for a test", final=True)
    # only the tuned numbers changed: whitespace aside (the aligned columns move), the rest is the same
    loaded = fuzzyrules.read_text(text, "tuned.rules")
    assert loaded.ok and loaded.diagnostics == []  # fuzzy check --strict: no error, no warning
    assert format_text(text) == text  # fuzzy fmt --check
    assert text.startswith("# tuned for a test\n")
    tuned = problem.__class__(problem.path, text.split("\n", 1)[1], loaded.document, [], [])
    from fuzzyrules.tune.sites import find_sites

    sites = find_sites(tuned.text, loaded.document)
    assert [s.paths for s in sites] == [s.paths for s in problem.sites]
    changed = {i for i, v in values.items() if v != problem.sites[i].value}
    assert changed
    for i, s in enumerate(sites):
        assert s.value == values.get(i, problem.sites[i].value), s.path
    squash = lambda t: re.sub(r"\s+", " ", t)  # noqa: E731
    original = squash(_numbers_removed(problem.text, problem, changed))
    assert squash(_numbers_removed(tuned.text, type("P", (), {"sites": sites}), changed)) == original
    # evaluates exactly as the same parameters set in the model
    expected = _programmatic(problem.document, problem, values)
    d, phi = np.meshgrid(np.linspace(0, 700, 41), np.linspace(-np.pi / 2, np.pi / 2, 37))
    for kind in ("t1", "it2"):
        got = fuzzyrules.compile(loaded.document, "attraction", kind=kind).evaluate({"d": d.ravel(), "phi": phi.ravel()})
        want = fuzzyrules.compile(expected, "attraction", kind=kind).evaluate({"d": d.ravel(), "phi": phi.ravel()})
        for name in ("VR", "VL"):
            np.testing.assert_array_equal(got[name], want[name])
        start = fuzzyrules.compile(problem.document, "attraction", kind=kind).evaluate({"d": d.ravel(),
                                                                                       "phi": phi.ravel()})
        assert not np.array_equal(start["VR"], got["VR"])  # the comparison can fail


def test_every_candidate_is_valid_by_construction(problem):
    """Random coordinates anywhere in the box: terms ordered, inside the universe, symmetric, footprints
    around their pivots, and the file passes its checks."""
    rng = np.random.default_rng(7)
    lo, hi = problem.bounds.T
    order = np.argsort([s.value for s in problem.sites if s.category == "location" and "d" in s.variables],
                       kind="stable")
    for _ in range(25):
        z = lo + rng.uniform(0, 1, problem.size) * (hi - lo)
        values = problem.values(z)
        doc = fuzzyrules.loads(problem.render(values))  # raises if any check fails
        c = doc.find("attraction")
        d = [v for v in c.inputs if v.name == "d"][0]
        flat = [p for t in d.terms for p in (t.shape.a, t.shape.b, t.shape.c)]
        assert np.all(np.diff(np.asarray(flat)[order]) >= 0) and min(flat) == 0 and max(flat) == 700
        phi = [v for v in c.inputs if v.name == "phi"][0]
        means = [t.shape.mean for t in phi.terms]
        np.testing.assert_allclose(means, [-m for m in means[::-1]], atol=1e-5)
        assert all(np.diff(means) > 0)
        for t in phi.terms:
            assert 0 < t.fou.lo <= t.shape.sigma * (1 + 1e-5) and t.fou.hi >= t.shape.sigma * (1 - 1e-5)
        for t in d.terms:
            assert 0 < t.fou.lo <= 1 <= t.fou.hi
        vr = [v for v in c.outputs if v.name == "VR"][0]
        assert all(np.diff([t.shape.value for t in vr.terms]) > 0)
        assert all(t.fou.lo <= t.shape.value <= t.fou.hi for t in vr.terms)
