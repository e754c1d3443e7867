"""The elliptic membership function (PyIT2FLS `elliptic_mf`): hand values, the peer's own formula, peak and
support, the language, IT2, and the exports that have no such shape refusing it with a located error.

Hand values: mu(x) = h (1 - |(x - c) / w|^e)^(1 / e) on |x - c| <= w, 0 elsewhere.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import shapes
from fuzzyrules.export_c import generate
from fuzzyrules.interop.convert import export_document
from fuzzyrules.loader import read_text
from fuzzyrules.shapes import KERNELS, peak, support

inf, nan, sqrt = math.inf, math.nan, math.sqrt

ELLIPTIC = [
    # (center, width, exponent[, height])  x      mu
    ((0, 2, 2),                            0.0,   1.0),
    ((0, 2, 2),                            1.0,   sqrt(3) / 2),  # (1 - (1/2)^2)^(1/2)
    ((0, 2, 2),                            -1.0,  sqrt(3) / 2),  # symmetric
    ((0, 2, 2),                            2.0,   0.0),          # the end of the support
    ((0, 2, 2),                            3.0,   0.0),          # outside
    ((0, 2, 1),                            1.0,   0.5),          # exponent 1: the triangle (-2, 0, 2)
    ((0, 1, 0.5),                          0.25,  0.25),         # (1 - 0.25^0.5)^2 = 0.5^2
    ((5, 4, 3),                            7.0,   (1 - 0.125) ** (1 / 3)),  # u = 1/2, u^3 = 1/8
    ((0, 2, 2, 0.5),                       1.0,   sqrt(3) / 4),  # height scales
    ((1, 0, 2),                            1.0,   1.0),          # zero width: a spike at the centre
    ((1, 0, 2),                            1.5,   0.0),
    ((0, 2, 2),                            inf,   0.0),
    ((0, 2, 2),                            -inf,  0.0),
    ((0, 2, 2),                            nan,   nan),
]

#: The kind's value table, counted by tests/compile/test_membership.py (every kind has one).
PYIT2FLS_TABLES = {"elliptic": ELLIPTIC}


@pytest.fixture(autouse=True)
def _strict_numpy():
    """numpy warnings are errors and every floating-point flag raises (the kernels silence over/underflow)."""
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        yield


@pytest.mark.parametrize("params, x, expected", ELLIPTIC)
def test_hand_values(params, x, expected):
    got = KERNELS["elliptic"](np.array([x]), *params)
    np.testing.assert_allclose(got, [expected], rtol=1e-15, atol=0)


def test_the_peers_own_formula_bit_for_bit():
    """PyIT2FLS 0.9's `elliptic_mf(x, [center, width, exponent, height])` on its support, operation for operation."""
    pyit2fls = pytest.importorskip("pyit2fls.pyit2fls")
    rng = np.random.default_rng(15)
    for _ in range(50):
        c, w, e, h = rng.uniform(-10, 10), rng.uniform(0.1, 5), rng.uniform(0.2, 6), rng.uniform(0.1, 1)
        x = np.linspace(c - 1.5 * w, c + 1.5 * w, 301)
        with np.errstate(all="ignore"):
            want = pyit2fls.elliptic_mf(x, [c, w, e, h])
        got, inside = shapes.elliptic(x, c, w, e, height=h), np.abs(x - c) <= w
        # outside, PyIT2FLS evaluates at c + w, where rounding can make 1 - u^e < 0 and its result nan
        np.testing.assert_array_equal(got[inside], want[inside])
        assert np.all(got[~inside] == 0.0)


def test_peak_support_and_parameters():
    assert peak("elliptic", {"center": 3, "width": 2, "exponent": 1.5}) == 3.0
    assert support("elliptic", {"center": 3, "width": 2, "exponent": 1.5}) == (1.0, 5.0)
    assert support("elliptic", {"center": 3, "width": 0, "exponent": 1.5}) == (3.0, 3.0)
    assert shapes.PARAMETERS["elliptic"] == ("center", "width", "exponent", "height")
    for bad in ({"center": 0, "width": -1, "exponent": 2}, {"center": 0, "width": 1, "exponent": 0}):
        with pytest.raises(ValueError):
            KERNELS["elliptic"](np.zeros(1), **bad)


TEXT = """controller ell {
    input x in [0, 10] {
        low  = elliptic(2, 3, 1.5)
        high = elliptic(7, 3, 2.5, height: 0.8) fou lower scale 0.5
    }
    output y in [0, 1] {
        small = 0.2
        big = 0.9
    }
    rules {
        if x is low then y is small
        if x is high then y is big
    }
}
"""


def test_in_the_language_t1_and_it2():
    document = fuzzyrules.loads(TEXT)
    y = fuzzyrules.compile(document, kind="t1").evaluate({"x": 3.0})["y"]
    assert y == pytest.approx(0.2, abs=1e-12)  # only `low` fires: |3 - 7| / 3 > 1
    u = 2.5 / 3  # at x = 4.5, both: |4.5 - 2| / 3 = |4.5 - 7| / 3
    mu_low, mu_high = (1 - u ** 1.5) ** (1 / 1.5), 0.8 * (1 - u ** 2.5) ** (1 / 2.5)
    y = fuzzyrules.compile(document, kind="t1").evaluate({"x": 4.5})["y"]
    assert y == pytest.approx((0.2 * mu_low + 0.9 * mu_high) / (mu_low + mu_high), rel=1e-12)
    # IT2: high's lower MF is half its upper one; KM over the firing intervals [mu/2, mu] and [mu_low]
    lo_high = mu_high / 2
    y_l = (0.2 * mu_low + 0.9 * lo_high) / (mu_low + lo_high)  # the left point: the big consequent at its lower
    y_r = (0.2 * mu_low + 0.9 * mu_high) / (mu_low + mu_high)
    y_it2 = fuzzyrules.compile(document, kind="it2").evaluate({"x": 4.5})["y"]
    assert y_it2 == pytest.approx((y_l + y_r) / 2, rel=1e-12)


def test_bad_parameters_are_located_diagnostics():
    loaded = read_text(TEXT.replace("elliptic(2, 3, 1.5)", "elliptic(2, -3, 1.5)"), "bad.rules")
    (d,) = [d for d in loaded.diagnostics if d.severity == "error"]
    assert d.span.line == 3 and "elliptic needs width >= 0 and exponent > 0, got width=-3 exponent=1.5" in d.message


@pytest.mark.parametrize("fmt, needle", [
    ("fll", "fuzzylite has no term for elliptic (term 'low' of 'x')"),
    ("fis", "MATLAB has no membership function for elliptic (term 'low')"),
    ("fcl", "FCL has no membership function for elliptic (term 'low' of 'x')"),
])
def test_formats_without_it_refuse_it_located(fmt, needle):
    text, diagnostics = export_document(fuzzyrules.loads(TEXT), fmt)
    errors = [d for d in diagnostics if d.severity == "error"]
    assert text is None and any(needle in d.message and d.span.line == 3 for d in errors), errors


def test_c_export_refuses_it_located():
    with pytest.raises(fuzzyrules.CompileError) as info:
        generate(fuzzyrules.loads(TEXT))
    (d,) = info.value.diagnostics
    assert "C export does not support elliptic membership function of term 'low' of 'x'" in d.message
    assert d.span.line == 3
