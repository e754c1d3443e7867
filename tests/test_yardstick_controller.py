"""benchmarks/yardstick.rules is the speed yardsticks' controller: our outputs equal theirs on a grid.

The yardsticks (a plain-numpy and a pure-Python implementation) sit in ../shared/bench, beside the checkout:
skipped in a clone without it, a failure in CI.
"""

from __future__ import annotations

import importlib
import os
import sys

import numpy as np
import pytest

import fuzzyrules
from tests.conftest import ROOT, SHARED

BENCH = SHARED / "bench"
RULES = ROOT / "benchmarks" / "yardstick.rules"
TOL = 1e-12  # outputs in [-0.25, 1.25]; the formulas differ in rounding only (exp(-t k) vs exp(-t / q))


@pytest.fixture(scope="module")
def ref():
    """The yardsticks' `ref_numpy` module (it imports `system` from its own folder)."""
    if not BENCH.is_dir():
        if os.environ.get("CI"):
            pytest.fail(f"CI must check the benchmark controller, but {BENCH} is missing")
        pytest.skip("../shared/bench not found: the speed yardsticks sit only beside the CI checkout")
    sys.path.insert(0, str(BENCH))
    try:
        return importlib.import_module("ref_numpy")
    finally:
        sys.path.remove(str(BENCH))


def _grid():
    d, phi = np.meshgrid(np.linspace(0, 700, 41), np.linspace(-np.pi / 2, np.pi / 2, 37))
    return d.ravel(), phi.ravel()


def test_t1_weighted_average_equals_the_yardsticks(ref):
    d, phi = _grid()
    ours = fuzzyrules.compile(fuzzyrules.load(RULES), "yardstick_t1", kind="t1").evaluate({"d": d, "phi": phi})
    want = ref.t1_wa(d, phi)
    np.testing.assert_allclose(ours["VR"], want[:, 0], rtol=0, atol=TOL)
    np.testing.assert_allclose(ours["VL"], want[:, 1], rtol=0, atol=TOL)
    for i in range(0, d.size, 97):  # the pure-Python one-point path
        vr, vl = ref.scalar_t1_wa(float(d[i]), float(phi[i]))
        assert abs(ours["VR"][i] - vr) <= TOL and abs(ours["VL"][i] - vl) <= TOL


@pytest.mark.parametrize("reducer", ["km", "ekm", "eiasc", "exhaustive"])
def test_it2_centre_of_sets_equals_the_yardsticks(ref, reducer):
    d, phi = _grid()
    ours = fuzzyrules.compile(fuzzyrules.load(RULES), "yardstick_it2", kind="it2", reducer=reducer)
    got = ours.evaluate({"d": d, "phi": phi})
    exact, km = ref.it2_cos(d, phi), ref.it2_km(d, phi)
    for o, name in enumerate(("VR", "VL")):
        np.testing.assert_allclose(got[name], exact[:, o], rtol=0, atol=TOL)
        np.testing.assert_allclose(got[name], km[:, o], rtol=0, atol=TOL)
    for i in range(0, d.size, 97):
        vr, vl = ref.scalar_it2_cos(float(d[i]), float(phi[i]))
        assert abs(got["VR"][i] - vr) <= TOL and abs(got["VL"][i] - vl) <= TOL


def test_the_consequent_intervals_are_the_yardsticks_centroids(ref):
    """The file's interval consequents are system.py's consequent_centroids(), to the last bit."""
    controller = fuzzyrules.load(RULES).find("yardstick_it2")
    written = np.array([[t.fou.lo, t.fou.hi] for t in controller.variable("VR").terms])
    assert np.array_equal(written, ref.CENT)
