"""MATLAB's tipper (tests/cases/tipper.rules) against published `evalfis` numbers (third-party data).

`../shared/conformance/matlab-fis/tipper_evalfis_reference.csv` (columns service, food, tip,
num_sample_points, decimals_published, source) holds MATLAB's documented outputs and two independent R
re-implementations. MATLAB's centroid is the discrete centroid over linspace(0, 30, NumSamplePoints),
both ends included (101 by default).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

import fuzzyrules

from ..conftest import require_conformance

ROOT = Path(__file__).resolve().parents[2]
TIPPER = ROOT / "tests" / "cases" / "tipper.rules"
CONFORMANCE = Path(__file__).resolve().parents[2].parent / "shared" / "conformance"
REFERENCE = CONFORMANCE / "matlab-fis" / "tipper_evalfis_reference.csv"

# MATLAB printed 4 decimals: |got - published| <= 5e-5. The R rows printed 6: half a unit of their last digit.
TOLERANCE = 5e-5


def tolerance(row: dict[str, str]) -> float:
    return 0.5 * 10.0 ** -int(row["decimals_published"]) + 1e-12


@pytest.fixture(scope="module")
def tipper():
    loaded = fuzzyrules.read_text(TIPPER.read_text(), str(TIPPER), check=False)
    errors = [d.message for d in loaded.diagnostics if d.severity == "error"]
    assert loaded.document is not None and not errors, errors
    return loaded.document


@pytest.fixture(scope="module")
def reference() -> list[dict[str, str]]:
    require_conformance()  # skips in a clone without ../shared, fails in CI
    with REFERENCE.open(newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows, f"{REFERENCE} has no rows"
    return rows


def test_every_reference_row(tipper, reference):
    failures = []
    for row in reference:
        service, food, tip = float(row["service"]), float(row["food"]), float(row["tip"])
        points = int(row["num_sample_points"])
        # the file states 101 inclusive; rows published with another sample count are evaluated with theirs
        ev = fuzzyrules.compile(tipper, "tipper", resolution=None if points == 101 else points,
                                sampling="inclusive")
        got = float(ev.evaluate({"service": service, "food": food})["tip"])
        if abs(got - tip) > tolerance(row):
            failures.append(f"({service:g}, {food:g}) @ {points}: got {got:.7f}, published {tip} "
                            f"({row['source']})")
    assert not failures, "\n".join(failures)


def test_rows_in_one_batch(tipper, reference):
    rows = [r for r in reference if int(r["num_sample_points"]) == 101]
    service = np.array([float(r["service"]) for r in rows])
    food = np.array([float(r["food"]) for r in rows])
    got = fuzzyrules.compile(tipper, "tipper").evaluate({"service": service, "food": food})["tip"]
    np.testing.assert_allclose(got, [float(r["tip"]) for r in rows], rtol=0, atol=TOLERANCE)


def test_the_file_states_matlab_sampling(tipper):
    ev = fuzzyrules.compile(tipper, "tipper")
    assert (ev.resolution, ev.sampling) == (101, "inclusive")


def test_midpoint_sampling_misses_matlab(tipper, reference):
    # The sampling rule matters: fuzzylite's midpoint rule at 1000 points gives about 7.0150 at (2, 1), not
    # MATLAB's 7.0169 (conformance README).
    key = (2.0, 1.0, 101)
    published = next(float(r["tip"]) for r in reference
                     if (float(r["service"]), float(r["food"]), int(r["num_sample_points"])) == key)
    assert published == 7.0169
    ev = fuzzyrules.compile(tipper, "tipper", resolution=1000, sampling="midpoint")
    got = float(ev.evaluate({"service": 2.0, "food": 1.0})["tip"])
    assert abs(got - published) > 1e-3
    assert got == pytest.approx(7.0150, abs=5e-5)
