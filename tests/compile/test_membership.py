"""Tests for the Type-1 membership kernels, the registry, `peak` and `support`."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from fuzzyrules import shapes as m
from fuzzyrules.shapes import KERNELS, PARAMETERS, peak, support
from tests.compile.test_fuzzylite_terms import TABLES as FUZZYLITE_TABLES
from tests.shapes.test_pyit2fls import PYIT2FLS_TABLES

inf, nan = math.inf, math.nan
e = math.exp


def check(got: np.ndarray, expected: float) -> None:
    """Exact up to rounding; nan must match nan."""
    with np.errstate(under="ignore"):  # rtol * |expected| may underflow for tiny expected values
        np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-15)


@pytest.fixture(autouse=True)
def _strict_numpy():
    """Every test runs with numpy warnings turned into errors and every floating-point flag raising.

    (The kernels silence overflow/underflow themselves; this catches invalid and divide.)
    """
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        yield


# --------------------------------------------------------------------------------------------------
# Hand-derived tables: (kernel parameters, x, expected)
# --------------------------------------------------------------------------------------------------

TRIANGLE = [
    # a    b    c    h       x       expected
    ((0,   1,   2,   1.0),   -1.0,   0.0),
    ((0,   1,   2,   1.0),    0.0,   0.0),
    ((0,   1,   2,   1.0),    0.25,  0.25),
    ((0,   1,   2,   1.0),    0.5,   0.5),
    ((0,   1,   2,   1.0),    1.0,   1.0),
    ((0,   1,   2,   1.0),    1.75,  0.25),
    ((0,   1,   2,   1.0),    2.0,   0.0),
    ((0,   1,   2,   1.0),    3.0,   0.0),
    ((0,   1,   2,   1.0),    nan,   nan),
    ((0,   1,   2,   1.0),    inf,   0.0),
    ((0,   1,   2,   1.0),   -inf,   0.0),
    ((0,   1,   2,   0.8),    0.5,   0.4),
    ((0,   1,   2,   0.8),    1.0,   0.8),
    # left shoulder a == b: mu(a) = height, only at the point a
    ((0,   0,   2,   1.0),   -0.5,   0.0),
    ((0,   0,   2,   1.0),    0.0,   1.0),
    ((0,   0,   2,   1.0),    1.0,   0.5),
    ((0,   0,   2,   1.0),    2.0,   0.0),
    ((0,   0,   2,   1.0),   -inf,   0.0),
    ((0,   0,   2,   1.0),    inf,   0.0),
    # right shoulder b == c
    ((0,   2,   2,   1.0),    0.0,   0.0),
    ((0,   2,   2,   1.0),    1.0,   0.5),
    ((0,   2,   2,   1.0),    2.0,   1.0),
    ((0,   2,   2,   1.0),    2.5,   0.0),
    ((0,   2,   2,   1.0),    inf,   0.0),
    # spike a == b == c
    ((1,   1,   1,   1.0),    1.0,   1.0),
    ((1,   1,   1,   0.5),    1.0,   0.5),
    ((1,   1,   1,   1.0),    0.999, 0.0),
    ((1,   1,   1,   1.0),    1.001, 0.0),
    ((1,   1,   1,   1.0),    nan,   nan),
    ((1,   1,   1,   1.0),    inf,   0.0),
    ((1,   1,   1,   1.0),   -inf,   0.0),
]  # fmt: skip

TRAPEZOID = [
    # a    b    c    d    h       x       expected
    ((0,   1,   3,   4,   1.0),   -1.0,   0.0),
    ((0,   1,   3,   4,   1.0),    0.0,   0.0),
    ((0,   1,   3,   4,   1.0),    0.25,  0.25),
    ((0,   1,   3,   4,   1.0),    1.0,   1.0),
    ((0,   1,   3,   4,   1.0),    2.0,   1.0),
    ((0,   1,   3,   4,   1.0),    3.0,   1.0),
    ((0,   1,   3,   4,   1.0),    3.5,   0.5),
    ((0,   1,   3,   4,   1.0),    4.0,   0.0),
    ((0,   1,   3,   4,   1.0),    5.0,   0.0),
    ((0,   1,   3,   4,   1.0),    nan,   nan),
    ((0,   1,   3,   4,   1.0),    inf,   0.0),
    ((0,   1,   3,   4,   1.0),   -inf,   0.0),
    ((0,   1,   3,   4,   0.5),    2.0,   0.5),
    ((0,   1,   3,   4,   0.5),    0.5,   0.25),
    # left shoulder a == b
    ((0,   0,   2,   4,   1.0),   -0.1,   0.0),
    ((0,   0,   2,   4,   1.0),    0.0,   1.0),
    ((0,   0,   2,   4,   1.0),    3.0,   0.5),
    ((0,   0,   2,   4,   1.0),   -inf,   0.0),
    # right shoulder c == d
    ((0,   2,   4,   4,   1.0),    1.0,   0.5),
    ((0,   2,   4,   4,   1.0),    4.0,   1.0),
    ((0,   2,   4,   4,   1.0),    4.1,   0.0),
    ((0,   2,   4,   4,   1.0),    inf,   0.0),
    # both shoulders: a crisp interval
    ((1,   1,   2,   2,   1.0),    0.99,  0.0),
    ((1,   1,   2,   2,   1.0),    1.0,   1.0),
    ((1,   1,   2,   2,   1.0),    1.5,   1.0),
    ((1,   1,   2,   2,   1.0),    2.0,   1.0),
    ((1,   1,   2,   2,   1.0),    2.01,  0.0),
    # spike
    ((1,   1,   1,   1,   1.0),    1.0,   1.0),
    ((1,   1,   1,   1,   1.0),    0.9,   0.0),
    ((1,   1,   1,   1,   1.0),    1.1,   0.0),
    ((1,   1,   1,   1,   1.0),    nan,   nan),
]  # fmt: skip

GAUSSIAN = [
    # mean  sigma  h       x        expected
    ((0,    1,     1.0),    0.0,    1.0),
    ((0,    1,     1.0),    1.0,    e(-0.5)),
    ((0,    1,     1.0),   -1.0,    e(-0.5)),
    ((0,    1,     1.0),    2.0,    e(-2.0)),
    ((0,    1,     1.0),   40.0,    0.0),
    ((0,    1,     1.0),    nan,    nan),
    ((0,    1,     1.0),    inf,    0.0),
    ((0,    1,     1.0),   -inf,    0.0),
    ((2,    0.5,   1.0),    2.5,    e(-0.5)),
    ((2,    0.5,   1.0),    1.0,    e(-2.0)),
    ((2,    0.5,   0.5),    2.0,    0.5),
    # sigma == 0: height at the mean only
    ((1,    0,     1.0),    1.0,    1.0),
    ((1,    0,     0.3),    1.0,    0.3),
    ((1,    0,     1.0),    1.0001, 0.0),
    ((1,    0,     1.0),    nan,    nan),
    ((1,    0,     1.0),    inf,    0.0),
    ((1,    0,     1.0),   -inf,    0.0),
]  # fmt: skip

GAUSSIAN2 = [
    # mean1 sigma1 mean2 sigma2 h       x       expected
    ((0,    1,     2,    0.5,   1.0),   -1.0,   e(-0.5)),
    ((0,    1,     2,    0.5,   1.0),    0.0,   1.0),
    ((0,    1,     2,    0.5,   1.0),    1.0,   1.0),
    ((0,    1,     2,    0.5,   1.0),    2.0,   1.0),
    ((0,    1,     2,    0.5,   1.0),    2.5,   e(-0.5)),
    ((0,    1,     2,    0.5,   1.0),    3.0,   e(-2.0)),
    ((0,    1,     2,    0.5,   1.0),    nan,   nan),
    ((0,    1,     2,    0.5,   1.0),    inf,   0.0),
    ((0,    1,     2,    0.5,   1.0),   -inf,   0.0),
    ((0,    1,     2,    0.5,   0.5),    1.0,   0.5),
    # mean1 > mean2 (MATLAB gauss2mf): both factors act on [mean2, mean1], peak below 1
    ((2,    1,     0,    1,     1.0),    1.0,   e(-1.0)),
    ((2,    1,     0,    1,     1.0),    0.0,   e(-2.0)),
    ((2,    1,     0,    1,     1.0),    2.0,   e(-2.0)),
    ((2,    1,     0,    1,     1.0),    3.0,   e(-4.5)),
    ((2,    1,     0,    1,     1.0),   -1.0,   e(-4.5)),
    ((2,    1,     0,    1,     1.0),    inf,   0.0),
    # a zero sigma makes that side a step, its mean inside the core
    ((0,    0,     1,    1,     1.0),   -0.001, 0.0),
    ((0,    0,     1,    1,     1.0),    0.0,   1.0),
    ((0,    0,     1,    1,     1.0),    2.0,   e(-0.5)),
    ((0,    0,     1,    1,     1.0),   -inf,   0.0),
    ((0,    1,     1,    0,     1.0),   -1.0,   e(-0.5)),
    ((0,    1,     1,    0,     1.0),    1.0,   1.0),
    ((0,    1,     1,    0,     1.0),    1.001, 0.0),
    ((0,    1,     1,    0,     1.0),    inf,   0.0),
    ((0,    0,     1,    0,     1.0),   -0.1,   0.0),
    ((0,    0,     1,    0,     1.0),    0.5,   1.0),
    ((0,    0,     1,    0,     1.0),    1.1,   0.0),
    ((1,    0,     1,    0,     1.0),    1.0,   1.0),
    ((1,    0,     1,    0,     1.0),    0.9,   0.0),
    ((3,    0,     1,    1,     1.0),    3.0,   e(-2.0)),
    ((3,    0,     1,    1,     1.0),    2.9,   0.0),
]  # fmt: skip

BELL = [
    # center width slope h       x       expected
    ((0,     1,    1,    1.0),    0.0,   1.0),
    ((0,     1,    1,    1.0),    1.0,   0.5),
    ((0,     1,    1,    1.0),   -1.0,   0.5),
    ((0,     1,    1,    1.0),    2.0,   0.2),
    ((0,     1,    1,    1.0),   -3.0,   0.1),
    ((0,     1,    1,    1.0),    nan,   nan),
    ((0,     1,    1,    1.0),    inf,   0.0),
    ((0,     1,    1,    1.0),   -inf,   0.0),
    ((1,     2,    2,    1.0),    3.0,   0.5),
    ((1,     2,    2,    1.0),    5.0,   1 / 17),
    ((1,     2,    2,    1.0),   -3.0,   1 / 17),
    ((0,     1,    0.5,  1.0),    4.0,   0.2),
    ((0,     1,    1,    0.6),    1.0,   0.3),
    # width == 0: height at the centre only
    ((1,     0,    2,    1.0),    1.0,   1.0),
    ((1,     0,    2,    1.0),    1.5,   0.0),
    ((1,     0,    2,    1.0),    nan,   nan),
    ((1,     0,    2,    1.0),    inf,   0.0),
    ((1,     0,    2,    1.0),   -inf,   0.0),
]  # fmt: skip

SIGMOID = [
    # slope  inflection h       x        expected
    ((1,     0,         1.0),    0.0,    0.5),
    ((1,     0,         1.0),    1.0,    1 / (1 + e(-1.0))),
    ((1,     0,         1.0),   -2.0,    1 / (1 + e(2.0))),
    ((1,     0,         1.0),  -700.0,   e(-700.0)),
    ((1,     0,         1.0),  1000.0,   1.0),
    ((1,     0,         1.0), -1000.0,   0.0),
    ((1,     0,         1.0),    nan,    nan),
    ((1,     0,         1.0),    inf,    1.0),
    ((1,     0,         1.0),   -inf,    0.0),
    ((1,     0,         0.5),    0.0,    0.25),
    ((-2,    1,         1.0),    1.0,    0.5),
    ((-2,    1,         1.0),    2.0,    1 / (1 + e(2.0))),
    ((-2,    1,         1.0),    inf,    0.0),
    ((-2,    1,         1.0),   -inf,    1.0),
    # huge |slope (x - c)| must not overflow
    ((1e300, 0,         1.0),    1.0,    1.0),
    ((1e300, 0,         1.0),   -1.0,    0.0),
    ((1e300, 0,         1.0),    0.0,    0.5),
    ((1,     0,         1.0),  1.7e308,  1.0),
    ((1,     0,         1.0), -1.7e308,  0.0),
    # slope == 0: flat at height / 2, also at the infinities
    ((0,     3,         1.0),    3.0,    0.5),
    ((0,     3,         1.0),    inf,    0.5),
    ((0,     3,         1.0),   -inf,    0.5),
    ((0,     3,         1.0),    nan,    nan),
]  # fmt: skip

ZSHAPE = [
    # a    b    h       x       expected
    ((0,   2,   1.0),   -1.0,   1.0),
    ((0,   2,   1.0),    0.0,   1.0),
    ((0,   2,   1.0),    0.5,   0.875),
    ((0,   2,   1.0),    1.0,   0.5),
    ((0,   2,   1.0),    1.5,   0.125),
    ((0,   2,   1.0),    2.0,   0.0),
    ((0,   2,   1.0),    3.0,   0.0),
    ((0,   2,   1.0),    nan,   nan),
    ((0,   2,   1.0),   -inf,   1.0),
    ((0,   2,   1.0),    inf,   0.0),
    ((0,   2,   0.5),    1.0,   0.25),
    # a == b: closed step down, mu(a) = height
    ((1,   1,   1.0),    0.0,   1.0),
    ((1,   1,   1.0),    1.0,   1.0),
    ((1,   1,   1.0),    1.001, 0.0),
    ((1,   1,   1.0),   -inf,   1.0),
    ((1,   1,   1.0),    inf,   0.0),
]  # fmt: skip

SSHAPE = [
    # a    b    h       x       expected
    ((0,   2,   1.0),   -1.0,   0.0),
    ((0,   2,   1.0),    0.0,   0.0),
    ((0,   2,   1.0),    0.5,   0.125),
    ((0,   2,   1.0),    1.0,   0.5),
    ((0,   2,   1.0),    1.5,   0.875),
    ((0,   2,   1.0),    2.0,   1.0),
    ((0,   2,   1.0),    3.0,   1.0),
    ((0,   2,   1.0),    nan,   nan),
    ((0,   2,   1.0),   -inf,   0.0),
    ((0,   2,   1.0),    inf,   1.0),
    ((0,   2,   0.5),    1.5,   0.4375),
    # a == b: closed step up, mu(a) = height
    ((1,   1,   1.0),    0.999, 0.0),
    ((1,   1,   1.0),    1.0,   1.0),
    ((1,   1,   1.0),    5.0,   1.0),
    ((1,   1,   1.0),    inf,   1.0),
    ((1,   1,   1.0),   -inf,   0.0),
]  # fmt: skip

PISHAPE = [
    # a    b    c    d    h       x       expected
    ((0,   2,   4,   6,   1.0),   -1.0,   0.0),
    ((0,   2,   4,   6,   1.0),    0.0,   0.0),
    ((0,   2,   4,   6,   1.0),    0.5,   0.125),
    ((0,   2,   4,   6,   1.0),    1.0,   0.5),
    ((0,   2,   4,   6,   1.0),    2.0,   1.0),
    ((0,   2,   4,   6,   1.0),    3.0,   1.0),
    ((0,   2,   4,   6,   1.0),    4.0,   1.0),
    ((0,   2,   4,   6,   1.0),    4.5,   0.875),
    ((0,   2,   4,   6,   1.0),    5.0,   0.5),
    ((0,   2,   4,   6,   1.0),    5.5,   0.125),
    ((0,   2,   4,   6,   1.0),    6.0,   0.0),
    ((0,   2,   4,   6,   1.0),    7.0,   0.0),
    ((0,   2,   4,   6,   1.0),    nan,   nan),
    ((0,   2,   4,   6,   1.0),    inf,   0.0),
    ((0,   2,   4,   6,   1.0),   -inf,   0.0),
    ((0,   2,   4,   6,   0.4),    3.0,   0.4),
    # overlapping splines: MATLAB's product smf * zmf
    ((0,   1,   1,   1,   1.0),    0.5,   0.5),
    ((0,   1,   1,   1,   1.0),    1.0,   1.0),
    ((0,   1,   1,   1,   1.0),    1.1,   0.0),
    ((1,   1,   1,   1,   1.0),    1.0,   1.0),
    ((1,   1,   1,   1,   1.0),    0.9,   0.0),
    ((1,   1,   1,   1,   1.0),    1.1,   0.0),
]  # fmt: skip

RECTANGLE = [
    # a    b    h        x       expected
    ((1,   3,   1.0),    0.999,  0.0),
    ((1,   3,   1.0),    1.0,    1.0),
    ((1,   3,   1.0),    2.0,    1.0),
    ((1,   3,   1.0),    3.0,    1.0),
    ((1,   3,   1.0),    3.001,  0.0),
    ((1,   3,   1.0),    nan,    nan),
    ((1,   3,   1.0),    inf,    0.0),
    ((1,   3,   1.0),   -inf,    0.0),
    ((1,   3,   0.25),   2.0,    0.25),
    ((2,   2,   1.0),    2.0,    1.0),
    ((2,   2,   1.0),    2.1,    0.0),
]  # fmt: skip

CONSTANT = [
    # value         x       expected
    ((0.7,),        0.0,    0.7),
    ((0.7,),        1e9,    0.7),
    ((0.7,),        inf,    0.7),
    ((0.7,),       -inf,    0.7),
    ((0.7,),        nan,    nan),
    ((-3.0,),       1.0,   -3.0),
    ((2.0,),        1.0,    2.0),
    ((0.0,),        1.0,    0.0),
]  # fmt: skip

TABLES = {
    "triangle": TRIANGLE,
    "trapezoid": TRAPEZOID,
    "gaussian": GAUSSIAN,
    "gaussian2": GAUSSIAN2,
    "bell": BELL,
    "sigmoid": SIGMOID,
    "zshape": ZSHAPE,
    "sshape": SSHAPE,
    "pishape": PISHAPE,
    "rectangle": RECTANGLE,
    "constant": CONSTANT,
}

CASES = [
    pytest.param(kind, params, x, expected, id=f"{kind}{params}@{x}")
    for kind, table in TABLES.items()
    for params, x, expected in table
]


@pytest.mark.parametrize(("kind", "params", "x", "expected"), CASES)
def test_hand_values(kind, params, x, expected):
    got = KERNELS[kind](np.array([x]), *params)
    assert got.shape == (1,) and got.dtype == np.float64
    check(got, expected)


def test_every_kind_has_a_table():
    # fuzzylite's shapes have their tables in test_fuzzylite_terms.py, PyIT2FLS's in tests/shapes
    tables = (set(TABLES), set(FUZZYLITE_TABLES), set(PYIT2FLS_TABLES))
    assert set.union(*tables) == set(KERNELS) and sum(map(len, tables)) == len(KERNELS)


@pytest.mark.parametrize("kind", list(TABLES))
def test_table_evaluated_at_once(kind):
    """All x of one parameter set in a single vectorised call agree with the single-point values."""
    by_params: dict = {}
    for params, x, expected in TABLES[kind]:
        by_params.setdefault(params, []).append((x, expected))
    for params, rows in by_params.items():
        xs, want = zip(*rows)
        check(KERNELS[kind](np.array(xs), *params), np.array(want))


def test_keyword_arguments_and_defaults():
    check(m.triangle(np.array([0.5]), a=0.0, b=1.0, c=2.0), 0.5)
    check(m.gaussian2(np.array([1.0]), mean1=0.0, sigma1=1.0, mean2=2.0, sigma2=1.0, height=0.5), 0.5)
    check(m.sigmoid(np.array([0.0]), slope=4.0, inflection=0.0), 0.5)
    check(m.constant(np.array([0.0]), value=0.25), 0.25)


# --------------------------------------------------------------------------------------------------
# Closed forms computed with the math module (independent of the numpy formulation)
# --------------------------------------------------------------------------------------------------


def math_gaussian(x, mean, sigma):
    return math.exp(-((x - mean) ** 2) / (2 * sigma**2))


def math_gaussian2(x, mean1, sigma1, mean2, sigma2):
    left = math_gaussian(x, mean1, sigma1) if x < mean1 else 1.0
    right = math_gaussian(x, mean2, sigma2) if x > mean2 else 1.0
    return left * right


def math_bell(x, center, width, slope):
    return 1 / (1 + abs((x - center) / width) ** (2 * slope))


def math_sigmoid(x, slope, inflection):
    return 1 / (1 + math.exp(-slope * (x - inflection)))


CLOSED_FORMS = [
    # kind         reference        params
    ("gaussian",   math_gaussian,   (1.5, 0.7)),
    ("gaussian",   math_gaussian,   (-3.0, 4.0)),
    ("gaussian2",  math_gaussian2,  (-1.0, 0.5, 2.0, 1.5)),
    ("gaussian2",  math_gaussian2,  (2.0, 0.8, -1.0, 1.3)),
    ("bell",       math_bell,       (0.5, 1.3, 2.5)),
    ("bell",       math_bell,       (-2.0, 0.4, 0.7)),
    ("sigmoid",    math_sigmoid,    (2.5, 0.3)),
    ("sigmoid",    math_sigmoid,    (-0.8, -1.0)),
]  # fmt: skip

XS = [-7.3, -2.0, -0.61, 0.0, 0.3, 1.0, 1.5, 2.2, 4.9, 11.0]


@pytest.mark.parametrize(("kind", "reference", "params"), CLOSED_FORMS)
@pytest.mark.parametrize("height", [1.0, 0.35])
def test_against_math_closed_form(kind, reference, params, height):
    got = KERNELS[kind](np.array(XS), *params, height)
    want = [height * reference(x, *params) for x in XS]
    np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-300)


# --------------------------------------------------------------------------------------------------
# Shapes
# --------------------------------------------------------------------------------------------------

SAMPLE_PARAMS = {
    "triangle": (0.0, 1.0, 2.0, 0.9),
    "trapezoid": (0.0, 1.0, 2.0, 3.0, 0.9),
    "gaussian": (1.0, 0.5, 0.9),
    "gaussian2": (0.5, 0.3, 1.5, 0.6, 0.9),
    "bell": (1.0, 0.5, 2.0, 0.9),
    "sigmoid": (3.0, 1.0, 0.9),
    "zshape": (0.5, 2.0, 0.9),
    "sshape": (0.5, 2.0, 0.9),
    "pishape": (0.0, 0.5, 1.5, 2.5, 0.9),
    "rectangle": (0.5, 2.0, 0.9),
    "constant": (0.4,),
}


@pytest.mark.parametrize("kind", list(TABLES))  # fuzzylite's: test_fuzzylite_terms.py
def test_shape_preserved(kind):
    kernel, params = KERNELS[kind], SAMPLE_PARAMS[kind]
    grid = np.linspace(-1.0, 3.0, 12).reshape(3, 4)
    grid[0, 0], grid[1, 1], grid[2, 2] = nan, inf, -inf

    zero_d = kernel(np.asarray(0.75), *params)
    assert isinstance(zero_d, np.ndarray) and zero_d.shape == () and zero_d.dtype == np.float64
    from_float = kernel(0.75, *params)
    assert isinstance(from_float, np.ndarray) and from_float.shape == ()
    assert from_float == zero_d

    full = kernel(grid, *params)
    assert full.shape == (3, 4) and full.dtype == np.float64
    one_by_one = np.array([kernel(np.asarray(v), *params) for v in grid.ravel()]).reshape(3, 4)
    # numpy's SIMD loops (power, exp) may round differently from the scalar path by an ulp
    np.testing.assert_allclose(full, one_by_one, rtol=4e-16, atol=0)

    assert kernel(np.zeros((2, 0, 3)), *params).shape == (2, 0, 3)
    assert kernel(np.arange(5), *params).dtype == np.float64  # integer input is converted


def test_input_not_modified_and_no_negative_zero():
    x = np.array([-5.0, 0.0, 2.0, 9.0])
    before = x.copy()
    out = m.triangle(x, 0.0, 1.0, 2.0)
    np.testing.assert_array_equal(x, before)
    assert not np.any(np.signbit(out))


# --------------------------------------------------------------------------------------------------
# Parameter validation
# --------------------------------------------------------------------------------------------------

INVALID = [
    # kind         params
    ("triangle",   (1.0, 0.0, 2.0)),
    ("triangle",   (0.0, 2.0, 1.0)),
    ("triangle",   (0.0, 1.0, 2.0, -0.1)),
    ("triangle",   (nan, 1.0, 2.0)),
    ("triangle",   (-inf, 1.0, 2.0)),
    ("trapezoid",  (0.0, 2.0, 1.0, 3.0)),
    ("gaussian",   (0.0, -1.0)),
    ("gaussian",   (inf, 1.0)),
    ("gaussian2",  (0.0, -1.0, 1.0, 1.0)),
    ("gaussian2",  (2.0, 0.0, 1.0, 0.0)),
    ("bell",       (0.0, 1.0, 0.0)),
    ("bell",       (0.0, 1.0, -2.0)),
    ("bell",       (0.0, -1.0, 2.0)),
    ("sigmoid",    (nan, 0.0)),
    ("zshape",     (2.0, 1.0)),
    ("sshape",     (2.0, 1.0)),
    ("pishape",    (0.0, 2.0, 1.0, 3.0)),
    ("rectangle",  (3.0, 1.0)),
    ("constant",   (inf,)),
]  # fmt: skip


@pytest.mark.parametrize(("kind", "params"), INVALID)
def test_invalid_parameters_rejected(kind, params):
    with pytest.raises(ValueError, match=kind):
        KERNELS[kind](np.array([0.0]), *params)
    names = [n for n in PARAMETERS[kind]][: len(params)]
    with pytest.raises(ValueError):
        support(kind, dict(zip(names, params)))


# --------------------------------------------------------------------------------------------------
# Registry, peak, support
# --------------------------------------------------------------------------------------------------


def test_registry():
    assert list(KERNELS) == [  # by family: basic, gaussians, curves, fuzzylite
        "triangle", "trapezoid", "rectangle", "constant", "gaussian", "gaussian2", "bell",
        "sigmoid", "zshape", "sshape", "pishape", "sigmoid_difference", "sigmoid_product",
        "ramp", "spike", "cosine", "concave", "binary", "arc", "semi_ellipse", "discrete", "elliptic",
    ]  # fmt: skip
    assert PARAMETERS["triangle"] == ("a", "b", "c", "height")
    assert PARAMETERS["gaussian2"] == ("mean1", "sigma1", "mean2", "sigma2", "height")
    assert PARAMETERS["constant"] == ("value",)


PEAKS = [
    # kind         params                                                       peak
    ("triangle",   {"a": 0, "b": 1, "c": 2},                                    1.0),
    ("triangle",   {"a": 0, "b": 0, "c": 2, "height": 0.5},                     0.0),
    ("triangle",   {"a": 3, "b": 3, "c": 3},                                    3.0),
    ("trapezoid",  {"a": 0, "b": 1, "c": 3, "d": 4},                            2.0),
    ("trapezoid",  {"a": 0, "b": 0, "c": 0, "d": 4},                            0.0),
    ("gaussian",   {"mean": 1.5, "sigma": 2},                                   1.5),
    ("gaussian",   {"mean": 1.5, "sigma": 0},                                   1.5),
    ("gaussian2",  {"mean1": 0, "sigma1": 1, "mean2": 2, "sigma2": 3},          1.0),
    ("gaussian2",  {"mean1": 2, "sigma1": 1, "mean2": 0, "sigma2": 1},          1.0),
    ("gaussian2",  {"mean1": 4, "sigma1": 1, "mean2": 0, "sigma2": 3},          3.6),
    ("gaussian2",  {"mean1": 4, "sigma1": 0, "mean2": 0, "sigma2": 3},          4.0),
    ("gaussian2",  {"mean1": 4, "sigma1": 1, "mean2": 0, "sigma2": 0},          0.0),
    ("bell",       {"center": -2, "width": 1, "slope": 3},                     -2.0),
    ("sigmoid",    {"slope": 2, "inflection": 1},                               inf),
    ("sigmoid",    {"slope": -2, "inflection": 1},                             -inf),
    ("sigmoid",    {"slope": 0, "inflection": 1},                               nan),
    ("zshape",     {"a": 0, "b": 1},                                           -inf),
    ("sshape",     {"a": 0, "b": 1},                                            inf),
    ("pishape",    {"a": 0, "b": 1, "c": 3, "d": 4},                            2.0),
    ("rectangle",  {"a": 1, "b": 2},                                            1.5),
    ("constant",   {"value": 0.5},                                              nan),
]  # fmt: skip


@pytest.mark.parametrize(("kind", "params", "expected"), PEAKS)
def test_peak(kind, params, expected):
    got = peak(kind, params)
    assert isinstance(got, float)
    assert got == pytest.approx(expected, rel=1e-15, abs=1e-15, nan_ok=True)


SUPPORTS = [
    # kind         params                                                       support
    ("triangle",   {"a": 0, "b": 1, "c": 2},                                    (0.0, 2.0)),
    ("triangle",   {"a": 0, "b": 0, "c": 2},                                    (0.0, 2.0)),
    ("triangle",   {"a": 3, "b": 3, "c": 3},                                    (3.0, 3.0)),
    ("trapezoid",  {"a": 0, "b": 1, "c": 3, "d": 4},                            (0.0, 4.0)),
    ("gaussian",   {"mean": 1.5, "sigma": 2},                                   (-inf, inf)),
    ("gaussian",   {"mean": 1.5, "sigma": 0},                                   (1.5, 1.5)),
    ("gaussian2",  {"mean1": 0, "sigma1": 1, "mean2": 2, "sigma2": 3},          (-inf, inf)),
    ("gaussian2",  {"mean1": 0, "sigma1": 0, "mean2": 2, "sigma2": 3},          (0.0, inf)),
    ("gaussian2",  {"mean1": 0, "sigma1": 1, "mean2": 2, "sigma2": 0},          (-inf, 2.0)),
    ("gaussian2",  {"mean1": 0, "sigma1": 0, "mean2": 2, "sigma2": 0},          (0.0, 2.0)),
    ("gaussian2",  {"mean1": 4, "sigma1": 0, "mean2": 0, "sigma2": 3},          (4.0, inf)),
    ("bell",       {"center": -2, "width": 1, "slope": 3},                      (-inf, inf)),
    ("bell",       {"center": -2, "width": 0, "slope": 3},                      (-2.0, -2.0)),
    ("sigmoid",    {"slope": 2, "inflection": 1},                               (-inf, inf)),
    ("sigmoid",    {"slope": 0, "inflection": 1},                               (-inf, inf)),
    ("zshape",     {"a": 0, "b": 1},                                            (-inf, 1.0)),
    ("sshape",     {"a": 0, "b": 1},                                            (0.0, inf)),
    ("pishape",    {"a": 0, "b": 1, "c": 3, "d": 4},                            (0.0, 4.0)),
    ("rectangle",  {"a": 1, "b": 2},                                            (1.0, 2.0)),
    ("constant",   {"value": 0.5},                                              (-inf, inf)),
    # identically zero: the empty hull (inf, -inf)
    ("constant",   {"value": 0.0},                                              (inf, -inf)),
    ("constant",   {"value": -1.0},                                             (inf, -inf)),
    ("triangle",   {"a": 0, "b": 1, "c": 2, "height": 0.0},                     (inf, -inf)),
    ("gaussian",   {"mean": 0, "sigma": 1, "height": 0.0},                      (inf, -inf)),
]  # fmt: skip


@pytest.mark.parametrize(("kind", "params", "expected"), SUPPORTS)
def test_support(kind, params, expected):
    got = support(kind, params)
    assert isinstance(got, tuple) and all(isinstance(v, float) for v in got)
    assert got == expected


def test_empty_support_constant():
    assert m.EMPTY_SUPPORT == (inf, -inf)


@pytest.mark.parametrize(
    ("kind", "params", "message"),
    [
        ("blob",      {"a": 0},                          "unknown membership kind"),
        ("triangle",  {"a": 0, "b": 1},                  "missing"),
        ("triangle",  {"a": 0, "b": 1, "c": 2, "d": 3},  "unknown parameter"),
        ("triangle",  {"a": 2, "b": 1, "c": 0},          "a <= b <= c"),
    ],
)  # fmt: skip
def test_peak_support_bad_input(kind, params, message):
    with pytest.raises(ValueError, match=message):
        peak(kind, params)
    with pytest.raises(ValueError, match=message):
        support(kind, params)


# --------------------------------------------------------------------------------------------------
# Consistency of peak / support with the kernels, and the range property
# --------------------------------------------------------------------------------------------------

COORD = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False, allow_subnormal=False)  # subnormal
# coordinates make the test's own scalar arithmetic underflow under np.errstate(all="raise")
SPREAD = st.one_of(st.just(0.0), st.floats(1e-6, 1e6))
HEIGHT = st.one_of(st.just(1.0), st.floats(0.0, 1.0))


def ordered(n):
    return st.lists(COORD, min_size=n, max_size=n).map(sorted)


def _gaussian2_params(t):
    m1, s1, m2, s2, h = t
    if m1 > m2 and s1 == 0.0 and s2 == 0.0:
        s2 = 1.0
    return {"mean1": m1, "sigma1": s1, "mean2": m2, "sigma2": s2, "height": h}


PARAM_STRATEGIES = {
    "triangle": st.tuples(ordered(3), HEIGHT).map(lambda t: dict(zip("abc", t[0]), height=t[1])),
    "trapezoid": st.tuples(ordered(4), HEIGHT).map(lambda t: dict(zip("abcd", t[0]), height=t[1])),
    "gaussian": st.builds(lambda m_, s, h: {"mean": m_, "sigma": s, "height": h}, COORD, SPREAD, HEIGHT),
    "gaussian2": st.tuples(COORD, SPREAD, COORD, SPREAD, HEIGHT).map(_gaussian2_params),
    "bell": st.builds(
        lambda c, w, s, h: {"center": c, "width": w, "slope": s, "height": h},
        COORD, SPREAD, st.floats(1e-3, 1e3), HEIGHT,
    ),
    "sigmoid": st.builds(
        lambda s, c, h: {"slope": s, "inflection": c, "height": h},
        st.one_of(st.just(0.0), st.floats(-1e6, 1e6)), COORD, HEIGHT,
    ),
    "zshape": st.tuples(ordered(2), HEIGHT).map(lambda t: dict(zip("ab", t[0]), height=t[1])),
    "sshape": st.tuples(ordered(2), HEIGHT).map(lambda t: dict(zip("ab", t[0]), height=t[1])),
    "pishape": st.tuples(ordered(4), HEIGHT).map(lambda t: dict(zip("abcd", t[0]), height=t[1])),
    "rectangle": st.tuples(ordered(2), HEIGHT).map(lambda t: dict(zip("ab", t[0]), height=t[1])),
    "constant": st.builds(lambda v: {"value": v}, st.floats(-10.0, 10.0)),
}  # fmt: skip

X_ARRAYS = hnp.arrays(
    np.float64,
    hnp.array_shapes(min_dims=0, max_dims=2, max_side=6),
    elements=st.floats(allow_nan=False, allow_infinity=False),
)

FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def test_every_kind_has_a_strategy():
    assert set(PARAM_STRATEGIES) == set(TABLES)


@pytest.mark.parametrize("kind", list(TABLES))  # fuzzylite's: test_fuzzylite_terms.py
@FAST
@given(data=st.data())
def test_values_in_range(kind, data):
    params = data.draw(PARAM_STRATEGIES[kind])
    x = data.draw(X_ARRAYS)
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        mu = KERNELS[kind](x, **params)
    assert mu.shape == x.shape
    if kind == "constant":
        assert np.all(mu == params["value"])
    else:
        assert not np.any(np.isnan(mu))
        assert np.all((mu >= 0.0) & (mu <= params["height"]))


def _eval(kind, params, x):
    return float(KERNELS[kind](np.asarray(x, dtype=np.float64), **params))


def just_outside(v, direction):
    with np.errstate(under="ignore"):  # the neighbour of 0.0 is subnormal
        return np.nextafter(v, direction)


def assert_consistent(kind, params):
    """Just outside a finite support the kernel is 0; at the peak it reaches its maximum."""
    lo, hi = support(kind, params)
    if (lo, hi) == m.EMPTY_SUPPORT:
        grid = np.linspace(-10, 10, 41)
        assert np.all(KERNELS[kind](grid, **params) <= 0.0)
    else:
        assert lo <= hi
        if math.isfinite(lo):
            assert _eval(kind, params, just_outside(lo, -inf)) == 0.0
            assert _eval(kind, params, lo - 1.0) == 0.0
        if math.isfinite(hi):
            assert _eval(kind, params, just_outside(hi, inf)) == 0.0
            assert _eval(kind, params, hi + 1.0) == 0.0
    p = peak(kind, params)
    if math.isnan(p):
        return
    height = params.get("height", 1.0)
    top = _eval(kind, params, p)  # an infinite peak evaluates the kernel's limit there
    if kind == "gaussian2" and params["mean1"] > params["mean2"]:
        s2 = params["sigma1"] ** 2 + params["sigma2"] ** 2
        assert top == pytest.approx(height * math.exp(-((params["mean1"] - params["mean2"]) ** 2) / (2 * s2)))
        lo_m, hi_m = params["mean2"], params["mean1"]
        with np.errstate(under="ignore"):  # means a few ulps apart near 0: the grid's step is subnormal
            grid = np.linspace(lo_m - (hi_m - lo_m), hi_m + (hi_m - lo_m), 201)
            assert np.all(KERNELS[kind](grid, **params) <= top * (1 + 1e-9))
    else:
        assert top == height


CONSISTENCY = [(kind, params) for kind, params, _ in PEAKS + SUPPORTS] + [
    ("triangle",   {"a": 0, "b": 2, "c": 2, "height": 0.3}),
    ("trapezoid",  {"a": 1, "b": 1, "c": 1, "d": 1}),
    ("trapezoid",  {"a": 0, "b": 1, "c": 1, "d": 5}),
    ("zshape",     {"a": 1, "b": 1, "height": 0.7}),
    ("sshape",     {"a": 1, "b": 1}),
    ("pishape",    {"a": 1, "b": 1, "c": 1, "d": 1}),
    ("pishape",    {"a": 0, "b": 1, "c": 1, "d": 1}),
    ("rectangle",  {"a": 2, "b": 2, "height": 0.5}),
    ("gaussian2",  {"mean1": 1, "sigma1": 0, "mean2": 1, "sigma2": 0}),
    # found by hypothesis: mean2 the smallest normal below mean1 = 0 (the grid of the peak check underflowed)
    ("gaussian2",  {"mean1": 0.0, "sigma1": 0.0, "mean2": -2.2250738585072014e-308, "sigma2": 1.0}),
]  # fmt: skip


@pytest.mark.parametrize(("kind", "params"), CONSISTENCY)
def test_peak_support_consistent_hand(kind, params):
    assert_consistent(kind, params)


@pytest.mark.parametrize("kind", list(TABLES))  # fuzzylite's: test_fuzzylite_terms.py
@FAST
@given(data=st.data())
def test_peak_support_consistent_random(kind, data):
    assert_consistent(kind, data.draw(PARAM_STRATEGIES[kind]))
