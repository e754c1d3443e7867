"""IT2 output sets through the language: Mendel's Example 9-4 centroids, both as a centre-of-sets
consequent centroid (computed at compile time) and as the centroid type reduction of an aggregated set."""

from __future__ import annotations

import csv

import numpy as np
import pytest

import fuzzyrules

from ..conftest import require_conformance

MENDEL = """controller c {{
    defuzzify {defuzzify}
    input x in [0, 1] {{ all = trapezoid(0, 0, 1, 1) }}
    output y in [0, 10] {{ A = gaussian({mean}, 1) fou mean [{m1}, {m2}] }}
    rules {{ if x is all then y is A }}
}}
"""

MAMDANI = """controller c {
    defuzzify centroid(resolution: 201)
    input z in [0, 10] { lo = triangle(0, 0, 10)  hi = triangle(0, 10, 10) fou width x[0.7, 1] }
    output y in [0, 10] {
        A = gaussian(3, 1) fou mean [2.5, 3.5]
        B = triangle(4, 7, 10) fou lower scale 0.8 lag 0.1
    }
    rules {
        if z is lo then y is A
        if z is hi then y is B
    }
}
"""


def _rows():
    folder = require_conformance()
    with open(folder / "it2" / "mendel2001_example9_4_centroids.csv") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("defuzzify", ["cos", "centroid"])
def test_mendel_example_9_4_through_a_rules_file(defuzzify):
    """One rule fires fully, so [y_l, y_r] is the centroid of the output term's FOU sampled at 101 points."""
    for row in _rows():
        m1, m2 = float(row["m1"]), float(row["m2"])
        doc = fuzzyrules.loads(MENDEL.format(defuzzify=defuzzify, mean=(m1 + m2) / 2, m1=m1, m2=m2), "mendel.rules")
        ev = fuzzyrules.compile(doc, kind="it2", resolution=101, sampling="inclusive")
        y_l, y_r = ev.evaluate_interval({"x": 0.5})["y"]
        assert float(y_l) == pytest.approx(float(row["cl"]), abs=5e-6), row
        assert float(y_r) == pytest.approx(float(row["cr"]), abs=5e-6), row


def test_it2_mamdani_without_footprint_equals_t1():
    doc = fuzzyrules.loads(MAMDANI, "m.rules")
    z = np.linspace(0, 10, 41)
    t1 = fuzzyrules.compile(doc, kind="t1").evaluate({"z": z})["y"]
    it2 = fuzzyrules.compile(doc, kind="it2", fou_scale=0).evaluate({"z": z})["y"]
    assert np.array_equal(t1, it2)
    y_l, y_r = fuzzyrules.compile(doc, kind="it2").evaluate_interval({"z": z})["y"]
    assert np.all(y_l <= t1 + 1e-9) and np.all(t1 <= y_r + 1e-9)  # the T1 set lies inside the FOU
