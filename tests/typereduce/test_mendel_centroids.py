"""Centroids of IT2 Gaussian sets with uncertain mean against Mendel (2001), Example 9-4.

Reference data: ``../shared/conformance/it2/mendel2001_example9_4_centroids.csv`` (see that folder's README,
section "IT2 CSV"): sigma = 1, x = linspace(x_min, x_max, n_points), values to 5 decimals.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from fuzzyrules.typereduce import centroid_interval

from ..conftest import require_conformance

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")

CONFORMANCE = Path(__file__).resolve().parents[2].parent / "shared" / "conformance"
CSV_PATH = CONFORMANCE / "it2" / "mendel2001_example9_4_centroids.csv"
METHODS = ("km", "ekm", "eiasc", "exhaustive")
TOLERANCE = 5e-6  # the reference is rounded to 5 decimals


def _rows() -> list:
    if not CSV_PATH.is_file():
        return [pytest.param(None, id="missing")]
    with CSV_PATH.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    return [pytest.param(row, id=f"m{row['m1']}-{row['m2']}") for row in rows]


def uncertain_mean_gaussian(x: np.ndarray, m1: float, m2: float, sigma: float):
    """(LMF, UMF) of a Gaussian with uncertain mean in [m1, m2], as the README defines them."""
    g1 = np.exp(-0.5 * ((x - m1) / sigma) ** 2)
    g2 = np.exp(-0.5 * ((x - m2) / sigma) ** 2)
    umf = np.where(x < m1, g1, np.where(x > m2, g2, 1.0))
    return np.minimum(g1, g2), umf


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("row", _rows())
def test_mendel_example_9_4(row, method):
    if row is None:
        require_conformance()  # skips in a clone without ../shared, fails in CI
    x = np.linspace(float(row["x_min"]), float(row["x_max"]), int(row["n_points"]))
    lmf, umf = uncertain_mean_gaussian(x, float(row["m1"]), float(row["m2"]), float(row["sigma"]))
    iv = centroid_interval(x, lmf, umf, method)
    assert abs(iv.y_l[0] - float(row["cl"])) <= TOLERANCE
    assert abs(iv.y_r[0] - float(row["cr"])) <= TOLERANCE
