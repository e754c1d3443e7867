"""Tests of the kernels for fuzzylite's shapes, their peak/support, and the Tsukamoto inverses.

Every expected value is derived by hand from the equation in the kernel's docstring (which is
fuzzylite's); the comment beside each row shows the arithmetic.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from fuzzyrules import shapes as m
from fuzzyrules.shapes import EMPTY_SUPPORT, KERNELS, peak, support
from fuzzyrules.shapes.fuzzylite import EDGES
from fuzzyrules.compile.tsukamoto import INVERTIBLE, inverse

inf, nan = math.inf, math.nan
e, sqrt = math.exp, math.sqrt


def check(got: np.ndarray, expected) -> None:
    """Exact up to rounding; nan must match nan."""
    with np.errstate(under="ignore"):
        np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-15)


@pytest.fixture(autouse=True)
def _strict_numpy():
    """numpy warnings are errors and every floating-point flag raises (the kernels silence over/underflow)."""
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        yield


# --------------------------------------------------------------------------------------------------
# Hand-derived tables: (positional kernel parameters, x, expected)
# --------------------------------------------------------------------------------------------------

RAMP = [
    # start end  h      x      expected
    ((0, 4, 1.0),     -1.0,   0.0),            # before start
    ((0, 4, 1.0),      0.0,   0.0),            # (0 - 0) / 4
    ((0, 4, 1.0),      1.0,   0.25),           # (1 - 0) / 4
    ((0, 4, 1.0),      2.0,   0.5),            # 2 / 4
    ((0, 4, 1.0),      4.0,   1.0),            # at end
    ((0, 4, 1.0),      5.0,   1.0),            # flat beyond end
    ((0, 4, 1.0),      inf,   1.0),
    ((0, 4, 1.0),     -inf,   0.0),
    ((0, 4, 1.0),      nan,   nan),
    ((0, 4, 0.5),      2.0,   0.25),           # 0.5 * 2 / 4
    ((4, 0, 1.0),      1.0,   0.75),           # falling: (4 - 1) / (4 - 0)
    ((4, 0, 1.0),      0.0,   1.0),
    ((4, 0, 1.0),     -3.0,   1.0),
    ((4, 0, 1.0),      4.0,   0.0),
    ((4, 0, 1.0),      6.0,   0.0),
    ((4, 0, 1.0),      inf,   0.0),
    ((4, 0, 1.0),     -inf,   1.0),
    ((1, 1, 1.0),      1.0,   0.0),            # no direction: 0 everywhere (fuzzylite: nan)
    ((1, 1, 1.0),      0.0,   0.0),
]  # fmt: skip

SPIKE = [
    # center width h   x      expected
    ((0, 10, 1.0),     0.0,   1.0),            # exp(-10 * 0 / 10)
    ((0, 10, 1.0),     1.0,   e(-1)),          # exp(-10 * 1 / 10)
    ((0, 10, 1.0),    -2.0,   e(-2)),          # exp(-10 * 2 / 10)
    ((0, 10, 0.5),     1.0,   0.5 * e(-1)),
    ((0, 10, 1.0),     inf,   0.0),
    ((0, 10, 1.0),    -inf,   0.0),
    ((0, 10, 1.0),     nan,   nan),
    ((3, 2, 1.0),      3.5,   e(-2.5)),        # exp(-10 * 0.5 / 2)
    ((1, 0, 1.0),      1.0,   1.0),            # zero width: a spike (fuzzylite: nan at the centre)
    ((1, 0, 1.0),      1.5,   0.0),
    ((1, 0, 0.4),      1.0,   0.4),
]  # fmt: skip

COSINE = [
    # center width h   x        expected
    ((0, 4, 1.0),      0.0,     1.0),          # (1 + cos 0) / 2
    ((0, 4, 1.0),      1.0,     0.5),          # (1 + cos(2 pi 1 / 4)) / 2 = (1 + 0) / 2
    ((0, 4, 1.0),      2 / 3,   0.75),         # (1 + cos(pi / 3)) / 2 = (1 + 1/2) / 2
    ((0, 4, 1.0),      2.0,     0.0),          # (1 + cos pi) / 2: the edge, included
    ((0, 4, 1.0),     -2.0,     0.0),
    ((0, 4, 1.0),      2.5,     0.0),          # outside [c - w/2, c + w/2]
    ((0, 4, 1.0),      inf,     0.0),
    ((0, 4, 1.0),     -inf,     0.0),
    ((0, 4, 1.0),      nan,     nan),
    ((0, 4, 0.5),      1.0,     0.25),
    ((1, 0, 1.0),      1.0,     1.0),          # zero width: a spike (fuzzylite: division by zero)
    ((1, 0, 1.0),      1.1,     0.0),
]  # fmt: skip

CONCAVE = [
    # infl end h      x      expected
    ((2, 4, 1.0),     2.0,   0.5),             # increasing: (4 - 2) / ((4 - 2) + (4 - 2)) = 2 / 4
    ((2, 4, 1.0),     0.0,   1 / 3),           # 2 / (2 + 4)
    ((2, 4, 1.0),     3.0,   2 / 3),           # 2 / (2 + 1)
    ((2, 4, 1.0),   -96.0,   2 / 102),         # 2 / (2 + 100): the tail never reaches 0
    ((2, 4, 1.0),     4.0,   1.0),             # at end
    ((2, 4, 1.0),     5.0,   1.0),             # flat beyond end
    ((2, 4, 1.0),     inf,   1.0),
    ((2, 4, 1.0),    -inf,   0.0),
    ((2, 4, 1.0),     nan,   nan),
    ((2, 4, 0.6),     2.0,   0.3),
    ((4, 2, 1.0),     4.0,   0.5),             # decreasing: (4 - 2) / ((4 - 2) + (4 - 2))
    ((4, 2, 1.0),    10.0,   0.2),             # 2 / (2 + 8)
    ((4, 2, 1.0),     2.0,   1.0),
    ((4, 2, 1.0),     0.0,   1.0),
    ((4, 2, 1.0),     inf,   0.0),
    ((4, 2, 1.0),    -inf,   1.0),
    ((3, 3, 1.0),     3.0,   1.0),             # inflection == end: 0 / (0 + d) = 0 except at end
    ((3, 3, 1.0),     2.0,   0.0),
    ((3, 3, 1.0),     4.0,   0.0),
]  # fmt: skip

BINARY = [
    # start dir h     x      expected
    ((5, 10, 1.0),    5.0,   1.0),             # x >= start, start included
    ((5, 10, 1.0),    4.9,   0.0),
    ((5, 10, 1.0),    inf,   1.0),
    ((5, 10, 1.0),   -inf,   0.0),
    ((5, 10, 1.0),    nan,   nan),
    ((5, 10, 0.7),    6.0,   0.7),
    ((5, 0, 1.0),     5.0,   1.0),             # x <= start
    ((5, 0, 1.0),     6.0,   0.0),
    ((5, 0, 1.0),    -inf,   1.0),
    ((5, 5, 1.0),     5.0,   0.0),             # no direction: 0 (as fuzzylite)
]  # fmt: skip

S2, S4 = 1 / (1 + e(-2)), 1 / (1 + e(-4))      # s(2), s(4) with s(z) = 1 / (1 + exp(-z))

SIGMOID_DIFFERENCE = [
    # left rise fall right h     x     expected
    ((0, 2, 2, 2, 1.0),          1.0,  math.tanh(1.0)),    # s(2) - s(-2) = tanh(2 / 2)
    ((0, 2, 2, 2, 1.0),          0.0,  0.5 - (1 - S4)),    # s(0) - s(-4) = 1/2 - (1 - s(4))
    ((0, 2, 2, 2, 1.0),          2.0,  S4 - 0.5),          # s(4) - s(0)
    ((0, 2, 2, 2, 0.5),          1.0,  0.5 * math.tanh(1.0)),
    ((0, 2, 2, 2, 1.0),          inf,  0.0),               # 1 - 1
    ((0, 2, 2, 2, 1.0),         -inf,  0.0),               # 0 - 0
    ((0, 2, 2, 2, 1.0),          nan,  nan),
    ((2, 2, 2, 0, 1.0),          1.0,  math.tanh(1.0)),    # |s(-2) - s(2)|: the absolute value
    ((0, 0, 2, 0, 1.0),          0.0,  0.0),               # zero slope: |1/2 - s(0)|
    ((0, 0, 2, 0, 1.0),          inf,  0.5),               # |1/2 - 1|
    ((0, 0, 2, 0, 1.0),         -inf,  0.5),               # |1/2 - 0|
]  # fmt: skip

SIGMOID_PRODUCT = [
    # left rise fall right h     x     expected
    ((0, 2, -2, 2, 1.0),         1.0,  S2 * S2),           # s(2) * s(-2 (1 - 2)) = s(2)^2
    ((0, 2, -2, 2, 1.0),         0.0,  0.5 * S4),          # s(0) * s(4)
    ((0, 2, -2, 2, 0.5),         1.0,  0.5 * S2 * S2),
    ((0, 2, -2, 2, 1.0),         inf,  0.0),               # 1 * 0
    ((0, 2, -2, 2, 1.0),        -inf,  0.0),               # 0 * 1
    ((0, 2, -2, 2, 1.0),         nan,  nan),
    ((0, 0, 2, 0, 1.0),          inf,  0.5),               # zero slope: 1/2 * 1 (fuzzylite: nan)
    ((0, 0, 2, 0, 1.0),         -inf,  0.0),               # 1/2 * 0
    ((0, 0, 2, 0, 1.0),          0.0,  0.25),              # 1/2 * 1/2
]  # fmt: skip

ARC = [
    # start end h    x      expected
    ((0, 2, 1.0),    0.0,   0.0),              # circle centred on 2, radius 2: sqrt(1 - ((0 - 2) / 2)^2)
    ((0, 2, 1.0),    1.0,   sqrt(0.75)),       # sqrt(1 - (1/2)^2)
    ((0, 2, 1.0),    0.4,   0.6),              # sqrt(1 - 0.8^2)
    ((0, 2, 1.0),    2.0,   1.0),              # at end
    ((0, 2, 1.0),    3.0,   1.0),              # flat beyond end
    ((0, 2, 1.0),   -1.0,   0.0),              # before start
    ((0, 2, 1.0),    inf,   1.0),
    ((0, 2, 1.0),   -inf,   0.0),
    ((0, 2, 1.0),    nan,   nan),
    ((0, 2, 0.5),    1.0,   0.5 * sqrt(0.75)),
    ((2, 0, 1.0),    1.0,   sqrt(0.75)),       # falling: centred on 0, sqrt(1 - (1/2)^2)
    ((2, 0, 1.0),    1.6,   0.6),              # sqrt(1 - 0.8^2)
    ((2, 0, 1.0),    0.0,   1.0),
    ((2, 0, 1.0),   -5.0,   1.0),
    ((2, 0, 1.0),    2.0,   0.0),
    ((2, 0, 1.0),    3.0,   0.0),
    ((2, 0, 1.0),    inf,   0.0),
    ((2, 0, 1.0),   -inf,   1.0),
    ((1, 1, 1.0),    1.0,   0.0),              # no direction: 0 (as fuzzylite)
]  # fmt: skip

SEMI_ELLIPSE = [
    # start end h    x      expected
    ((0, 4, 1.0),    2.0,   1.0),              # r = 2, c = 2: sqrt(1 - 0^2)
    ((0, 4, 1.0),    1.0,   sqrt(0.75)),       # sqrt(1 - (1/2)^2)
    ((0, 4, 1.0),    3.2,   0.8),              # sqrt(1 - 0.6^2)
    ((0, 4, 1.0),    0.0,   0.0),              # the ends
    ((0, 4, 1.0),    4.0,   0.0),
    ((0, 4, 1.0),   -1.0,   0.0),
    ((0, 4, 1.0),    inf,   0.0),
    ((0, 4, 1.0),   -inf,   0.0),
    ((0, 4, 1.0),    nan,   nan),
    ((0, 4, 0.3),    2.0,   0.3),
    ((1, 1, 1.0),    1.0,   1.0),              # start == end: a spike (fuzzylite: 0 / 0)
    ((1, 1, 1.0),    1.5,   0.0),
]  # fmt: skip

D3 = ((0.0, 2.0, 4.0), (0.0, 1.0, 0.5))
DJUMP = ((0.0, 1.0, 1.0, 2.0), (0.0, 1.0, 0.5, 0.5))
DONE = ((3.0,), (0.4,))

DISCRETE = [
    # xs, ys, h          x      expected
    ((*D3, 1.0),        -1.0,   0.0),          # first y holds before the first x
    ((*D3, 1.0),         0.0,   0.0),
    ((*D3, 1.0),         1.0,   0.5),          # 0 + (1 - 0) (1 - 0) / (2 - 0)
    ((*D3, 1.0),         2.0,   1.0),
    ((*D3, 1.0),         3.0,   0.75),         # 1 + (0.5 - 1) (3 - 2) / (4 - 2)
    ((*D3, 1.0),         4.0,   0.5),
    ((*D3, 1.0),         9.0,   0.5),          # last y holds after the last x
    ((*D3, 1.0),         inf,   0.5),
    ((*D3, 1.0),        -inf,   0.0),
    ((*D3, 1.0),         nan,   nan),
    ((*D3, 0.5),         3.0,   0.375),        # 0.5 * 0.75
    ((*DJUMP, 1.0),      1.0,   0.5),          # repeated x: the last of those points holds
    ((*DJUMP, 1.0),      0.5,   0.5),          # 0 + 1 * 0.5 / 1
    ((*DJUMP, 1.0),      1.5,   0.5),
    ((*DONE, 1.0),       -7.0,  0.4),          # one point: constant
    ((*DONE, 1.0),       nan,   nan),          # (numpy.interp alone would give 0.4)
]  # fmt: skip

TABLES = {
    "ramp": RAMP,
    "spike": SPIKE,
    "cosine": COSINE,
    "concave": CONCAVE,
    "binary": BINARY,
    "sigmoid_difference": SIGMOID_DIFFERENCE,
    "sigmoid_product": SIGMOID_PRODUCT,
    "arc": ARC,
    "semi_ellipse": SEMI_ELLIPSE,
    "discrete": DISCRETE,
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


@pytest.mark.parametrize("kind", list(TABLES))
def test_table_evaluated_at_once(kind):
    """All x of one parameter set in one vectorised call, as a 2-d array, agree with the table."""
    by_params: dict = {}
    for params, x, expected in TABLES[kind]:
        by_params.setdefault(params, []).append((x, expected))
    for params, rows in by_params.items():
        xs, want = zip(*rows)
        check(KERNELS[kind](np.array(xs), *params), np.array(want))
        got = KERNELS[kind](np.array(xs).reshape(1, -1).repeat(2, axis=0), *params)
        assert got.shape == (2, len(xs))
        check(got, np.array([want, want]))


SAMPLE = {
    "ramp": {"start": 0, "end": 1},
    "spike": {"center": 0, "width": 1},
    "cosine": {"center": 0, "width": 1},
    "concave": {"inflection": 0, "end": 1},
    "binary": {"start": 0, "direction": 1},
    "sigmoid_difference": {"left": 0, "rising": 3, "falling": 3, "right": 1},
    "sigmoid_product": {"left": 0, "rising": 3, "falling": -3, "right": 1},
    "arc": {"start": 0, "end": 1},
    "semi_ellipse": {"start": 0, "end": 1},
    "discrete": {"xs": (0, 1), "ys": (0, 1)},
}


@pytest.mark.parametrize("kind", list(SAMPLE))
def test_shape_preserved_and_scalar(kind):
    for shape in [(), (0,), (3,), (2, 3), (2, 0, 4)]:
        x = np.linspace(-1.0, 2.0, math.prod(shape) or 1)[: math.prod(shape)].reshape(shape)
        mu = KERNELS[kind](x, **SAMPLE[kind])
        assert mu.shape == x.shape and mu.dtype == np.float64
    assert KERNELS[kind](0.5, **SAMPLE[kind]).shape == ()  # a Python float gives a 0-d array


def test_registry_and_parameters():
    for kind in TABLES:
        assert kind in KERNELS and m.PARAMETERS[kind][-1] == "height"
    assert m.PARAMETERS["discrete"] == ("xs", "ys", "height")
    assert m.PARAMETERS["sigmoid_difference"] == ("left", "rising", "falling", "right", "height")


INVALID = [
    ("spike",        (0, -1)),                 # negative width
    ("cosine",       (0, -1)),
    ("semi_ellipse", (2, 1)),                  # start > end
    ("ramp",         (0, nan)),                # not finite
    ("arc",          (inf, 1)),
    ("concave",      (0, 1, -0.5)),            # negative height
    ("discrete",     ((0, 1), (0,))),          # xs and ys of different lengths
    ("discrete",     ((), ())),                # no point
    ("discrete",     ((1, 0), (0, 1))),        # decreasing x
    ("discrete",     ((0, 1), (0, 1.5))),      # y above 1
    ("discrete",     ((0, inf), (0, 1))),
]  # fmt: skip


@pytest.mark.parametrize(("kind", "params"), INVALID)
def test_invalid_parameters_rejected(kind, params):
    with pytest.raises(ValueError, match=kind):
        KERNELS[kind](np.array([0.0]), *params)


# --------------------------------------------------------------------------------------------------
# peak and support
# --------------------------------------------------------------------------------------------------

PEAK_SUPPORT = [
    # kind                 params                                              peak    support
    ("ramp",               {"start": 0, "end": 4},                             inf,    (0, inf)),
    ("ramp",               {"start": 4, "end": 0, "height": 0.5},              -inf,   (-inf, 4)),
    ("ramp",               {"start": 1, "end": 1},                             nan,    EMPTY_SUPPORT),
    ("spike",              {"center": 1, "width": 2},                          1,      (-inf, inf)),
    ("spike",              {"center": 1, "width": 0},                          1,      (1, 1)),
    ("cosine",             {"center": 1, "width": 4},                          1,      (-1, 3)),
    ("cosine",             {"center": 1, "width": 0},                          1,      (1, 1)),
    ("concave",            {"inflection": 2, "end": 4},                        inf,    (-inf, inf)),
    ("concave",            {"inflection": 4, "end": 2},                        -inf,   (-inf, inf)),
    ("concave",            {"inflection": 3, "end": 3},                        3,      (3, 3)),
    ("binary",             {"start": 5, "direction": 10},                      inf,    (5, inf)),
    ("binary",             {"start": 5, "direction": 0},                       -inf,   (-inf, 5)),
    ("binary",             {"start": 5, "direction": 5},                       nan,    EMPTY_SUPPORT),
    ("arc",                {"start": 0, "end": 2},                             inf,    (0, inf)),
    ("arc",                {"start": 2, "end": 0},                             -inf,   (-inf, 2)),
    ("arc",                {"start": 1, "end": 1},                             nan,    EMPTY_SUPPORT),
    ("semi_ellipse",       {"start": 0, "end": 4},                             2,      (0, 4)),
    ("semi_ellipse",       {"start": 1, "end": 1},                             1,      (1, 1)),
    ("discrete",           {"xs": (0, 2, 4), "ys": (0, 1, 0.5)},               2,      (0, inf)),
    ("discrete",           {"xs": (0, 1, 2, 3), "ys": (0, 1, 1, 0)},           1.5,    (0, 3)),   # plateau middle
    ("discrete",           {"xs": (0, 1, 5), "ys": (0, 0, 0.3)},               inf,    (1, inf)),
    ("discrete",           {"xs": (0, 1), "ys": (1, 0)},                       -inf,   (-inf, 1)),
    ("discrete",           {"xs": (0, 1), "ys": (0, 0)},                       nan,    EMPTY_SUPPORT),
    ("sigmoid_product",    {"left": 0, "rising": 2, "falling": 3, "right": 5}, inf,    (-inf, inf)),  # increasing
    ("sigmoid_product",    {"left": 0, "rising": -1, "falling": -1, "right": 0}, -inf, (-inf, inf)),
    ("sigmoid_product",    {"left": 0, "rising": 0, "falling": 0, "right": 3}, nan,    (-inf, inf)),  # flat 1/4
    ("sigmoid_difference", {"left": 1, "rising": 2, "falling": 2, "right": 1}, nan,    EMPTY_SUPPORT),  # identical
    ("sigmoid_difference", {"left": 0, "rising": 0, "falling": 0, "right": 3}, nan,    EMPTY_SUPPORT),
    ("sigmoid_difference", {"left": 0, "rising": 2, "falling": -2, "right": 0}, inf,   (-inf, inf)),  # -1 .. 1
]  # fmt: skip


@pytest.mark.parametrize(("kind", "params", "want_peak", "want_support"), PEAK_SUPPORT)
def test_peak_and_support(kind, params, want_peak, want_support):
    got = peak(kind, params)
    assert (math.isnan(got) and math.isnan(want_peak)) or got == want_peak
    assert support(kind, params) == want_support


@pytest.mark.parametrize(("kind", "params", "where"), [
    # symmetric bumps: the maximiser is the midpoint of the inflections
    ("sigmoid_product",    {"left": 0, "rising": 2, "falling": -2, "right": 2},          1.0),
    ("sigmoid_difference", {"left": 0, "rising": 2, "falling": 2, "right": 2},           1.0),
    ("sigmoid_difference", {"left": 4.75, "rising": 10, "falling": 10, "right": 5.25},   5.0),
    ("sigmoid_product",    {"left": 0.167, "rising": 30, "falling": -30, "right": 0.5},  0.3335),
])  # fmt: skip
def test_numeric_peaks(kind, params, where):
    assert peak(kind, params) == pytest.approx(where, abs=1e-7)


def test_sigmoid_peaks_beat_a_fine_grid():
    """The all_terms.fll sigmoids (asymmetric slopes): no grid point is higher than the peak."""
    for kind, params in [("sigmoid_difference", (4.75, 10.0, 30.0, 5.25)),
                         ("sigmoid_product", (5.25, 20.0, -10.0, 5.75))]:
        p = peak(kind, dict(zip(("left", "rising", "falling", "right"), params)))
        grid = np.linspace(3.0, 8.0, 100001)
        top = KERNELS[kind](np.array(p), *params)
        assert 4.5 < p < 6.0 and np.all(KERNELS[kind](grid, *params) <= top * (1 + 1e-12))


# --------------------------------------------------------------------------------------------------
# Properties
# --------------------------------------------------------------------------------------------------

COORD = st.floats(-1e4, 1e4, allow_nan=False, allow_infinity=False, allow_subnormal=False)
SPREAD = st.one_of(st.just(0.0), st.floats(1e-3, 1e4))
SLOPE = st.one_of(st.just(0.0), st.floats(1e-3, 1e3), st.floats(-1e3, -1e-3))
HEIGHT = st.one_of(st.just(1.0), st.floats(0.0, 1.0))


def _points(data):
    n = data.draw(st.integers(1, 6))
    xs = sorted(data.draw(st.lists(COORD, min_size=n, max_size=n)))
    ys = data.draw(st.lists(st.floats(0.0, 1.0), min_size=n, max_size=n))
    return {"xs": tuple(xs), "ys": tuple(ys)}


def draw_params(kind, data) -> dict:
    h = data.draw(HEIGHT)
    two = lambda a, b, s1=COORD, s2=COORD: {a: data.draw(s1), b: data.draw(s2), "height": h}  # noqa: E731
    if kind in ("ramp", "arc"):
        return two("start", "end")
    if kind in ("spike", "cosine"):
        return two("center", "width", COORD, SPREAD)
    if kind == "concave":
        return two("inflection", "end")
    if kind == "binary":
        return two("start", "direction")
    if kind == "semi_ellipse":
        lo, hi = sorted((data.draw(COORD), data.draw(COORD)))
        return {"start": lo, "end": hi, "height": h}
    if kind == "discrete":
        return {**_points(data), "height": h}
    return {"left": data.draw(COORD), "rising": data.draw(SLOPE), "falling": data.draw(SLOPE),
            "right": data.draw(COORD), "height": h}


X_ARRAYS = hnp.arrays(np.float64, hnp.array_shapes(min_dims=0, max_dims=2, max_side=6),
                      elements=st.floats(allow_nan=False, allow_infinity=True))
FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@pytest.mark.parametrize("kind", list(TABLES))
@FAST
@given(data=st.data())
def test_values_in_range(kind, data):
    params, x = draw_params(kind, data), data.draw(X_ARRAYS)
    mu = KERNELS[kind](x, **params)
    assert mu.shape == x.shape and not np.any(np.isnan(mu))
    assert np.all((mu >= 0.0) & (mu <= params["height"]))


@pytest.mark.parametrize("kind", ["ramp", "arc", "concave", "binary"])
@FAST
@given(data=st.data())
def test_edges_are_monotonic(kind, data):
    params = draw_params(kind, data)
    lo, hi = params[EDGES[kind][0]], params[EDGES[kind][1]]
    x = np.sort(np.concatenate([np.array(data.draw(st.lists(COORD, min_size=2, max_size=30))), [lo, hi, -inf, inf]]))
    mu = KERNELS[kind](x, **params)
    steps = np.diff(mu)
    if lo < hi:
        assert np.all(steps >= 0.0)
    elif lo > hi:
        assert np.all(steps <= 0.0)


def _eval(kind, params, x):
    return float(KERNELS[kind](np.float64(x), **params))


@pytest.mark.parametrize("kind", list(TABLES))
@FAST
@given(data=st.data())
def test_peak_support_consistent(kind, data):
    """Just outside a finite support the kernel is 0; no sample lies above the value at the peak."""
    params = draw_params(kind, data)
    lo, hi = support(kind, params)
    spread = [v for k, v in params.items() if k != "height" for v in (v if isinstance(v, tuple) else (v,))]
    grid = np.linspace(min(spread) - 50.0, max(spread) + 50.0, 2001)
    mu = KERNELS[kind](grid, **params)
    if (lo, hi) == EMPTY_SUPPORT:
        assert np.all(mu == 0.0)
        return
    with np.errstate(under="ignore"):
        if math.isfinite(lo):
            assert _eval(kind, params, np.nextafter(lo, -inf)) == 0.0 and _eval(kind, params, lo - 1.0) == 0.0
        if math.isfinite(hi):
            assert _eval(kind, params, np.nextafter(hi, inf)) == 0.0 and _eval(kind, params, hi + 1.0) == 0.0
    p = peak(kind, params)
    if math.isnan(p):
        assert np.all(mu == mu[0])  # flat
        return
    top = _eval(kind, params, p)
    if kind == "discrete" and len(set(params["xs"])) < len(params["xs"]):
        top = params["height"] * max(params["ys"])  # at a jump the maximum may be a limit only
    assert np.all(mu <= top * (1 + 1e-9) + 1e-300)
    if kind not in ("sigmoid_difference", "sigmoid_product", "discrete"):
        assert top == params["height"]


# --------------------------------------------------------------------------------------------------
# Tsukamoto
# --------------------------------------------------------------------------------------------------

W = np.array([0.0, 0.25, 0.5, 0.75, 1.0])

TSUKAMOTO = [
    # kind      params                                  w        expected x
    ("ramp",    {"start": 0, "end": 4},                 W,       [0.0, 1.0, 2.0, 3.0, 4.0]),   # 0 + 4 w
    ("ramp",    {"start": 0.6, "end": 0.4},             [0.5],   [0.5]),                       # 0.6 - 0.2 * 0.5
    ("ramp",    {"start": 0, "end": 4, "height": 0.5},  [0.25, 1.0], [2.0, 8.0]),              # 4 w / h, not clipped
    ("ramp",    {"start": 0, "end": 4},                 [-0.5],  [-2.0]),                      # linear outside too
    ("sshape",  {"a": 0, "b": 4},                       W,       [0.0, 4 * sqrt(1 / 8), 2.0, 4 - 4 * sqrt(1 / 8), 4.0]),
    ("sshape",  {"a": 0, "b": 4},                       [-0.1, 1.1], [nan, nan]),              # sqrt of a negative
    ("zshape",  {"a": 0, "b": 4},                       W,       [4.0, 4 - 4 * sqrt(1 / 8), 2.0, 4 * sqrt(1 / 8), 0.0]),
    ("sigmoid", {"slope": 2, "inflection": 1},          [0.5, 1 / (1 + e(-2))], [1.0, 2.0]),   # 1 - log(1/w - 1) / 2
    ("sigmoid", {"slope": 2, "inflection": 1},          [0.0, 1.0], [-inf, inf]),              # log(inf), log(0)
    ("sigmoid", {"slope": -2, "inflection": 1},         [0.0, 1.0], [inf, -inf]),
    ("sigmoid", {"slope": 2, "inflection": 1},          [1.5, -0.5], [nan, nan]),
    ("concave", {"inflection": 2, "end": 4},            [0.5, 1.0, 2 / 102], [2.0, 4.0, -96.0]),  # 1 * (2 - 4) / w + 8 - 2
    ("concave", {"inflection": 2, "end": 4},            [0.0],   [-inf]),
    ("concave", {"inflection": 4, "end": 2},            [0.5, 0.2, 0.0], [4.0, 10.0, inf]),    # (4 - 2) / w + 4 - 4
    ("concave", {"inflection": 3, "end": 3},            [0.5, 0.0], [3.0, nan]),               # 0 / w + 3; 0 / 0
    ("arc",     {"start": 0, "end": 2},                 [0.0, 0.6, 1.0], [0.0, 0.4, 2.0]),     # 2 - sqrt(4 - (2 w)^2)
    ("arc",     {"start": 2, "end": 0},                 [0.0, 0.6, 1.0], [2.0, 1.6, 0.0]),     # 0 + sqrt(4 - (2 w)^2)
    ("ramp",    {"start": 0, "end": 4},                 [nan],   [nan]),
]  # fmt: skip


@pytest.mark.parametrize(("kind", "params", "w", "expected"), TSUKAMOTO)
def test_tsukamoto_hand_values(kind, params, w, expected):
    got = inverse(kind, params, np.array(w, dtype=float))
    assert got.shape == np.shape(w)
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12)


def test_tsukamoto_shapes_and_errors():
    assert inverse("ramp", {"start": 0, "end": 1}, 0.5).shape == ()
    assert inverse("ramp", {"start": 0, "end": 1}, np.zeros((2, 3))).shape == (2, 3)
    with pytest.raises(ValueError, match="not monotonic"):
        inverse("triangle", {"a": 0, "b": 1, "c": 2}, W)
    with pytest.raises(ValueError, match="expects parameters"):
        inverse("ramp", {"start": 0}, W)
    with pytest.raises(ValueError, match="height > 0"):
        inverse("ramp", {"start": 0, "end": 1, "height": 0.0}, W)


def _monotonic_part(kind, params):
    """(lo, hi) inside which `kind` is strictly monotonic and well conditioned, for the round trip."""
    if kind in ("ramp", "arc"):
        s, t = params["start"], params["end"]
        return min(s, t), max(s, t)
    if kind in ("sshape", "zshape"):
        a, b = params["a"], params["b"]
        return a + 0.02 * (b - a), b - 0.02 * (b - a)
    if kind == "sigmoid":
        c, k = params["inflection"], abs(params["slope"])
        return c - 10.0 / k, c + 10.0 / k
    i, t = params["inflection"], params["end"]  # concave: from 20 spans out to the end
    return (t - 20 * (t - i), t) if i < t else (t, t + 20 * (i - t))


def _draw_monotonic(kind, data):
    h = data.draw(st.floats(0.05, 1.0))
    a = data.draw(st.floats(-1e3, 1e3))
    gap = data.draw(st.floats(1e-2, 1e3))
    sign = data.draw(st.sampled_from([1.0, -1.0]))
    if kind in ("ramp", "arc"):
        return {"start": a, "end": a + sign * gap, "height": h}
    if kind in ("sshape", "zshape"):
        return {"a": a, "b": a + gap, "height": h}
    if kind == "sigmoid":
        return {"slope": sign * data.draw(st.floats(1e-2, 1e2)), "inflection": a, "height": h}
    return {"inflection": a, "end": a + sign * gap, "height": h}


@pytest.mark.parametrize("kind", ["ramp", "sshape", "zshape", "sigmoid", "concave", "arc"])
@FAST
@given(data=st.data())
def test_tsukamoto_inverts_the_membership(kind, data):
    params = _draw_monotonic(kind, data)
    lo, hi = _monotonic_part(kind, params)
    x = np.linspace(lo, hi, 41)
    back = inverse(kind, params, KERNELS[kind](x, **params))
    scale = hi - lo
    if kind == "arc":  # sqrt(1 - u^2) is flat at its end: round-off in mu costs sqrt(eps) in x there
        keep = np.abs(x - params["end"]) > 0.1 * scale
        x, back = x[keep], back[keep]
    np.testing.assert_allclose(back, x, rtol=0, atol=1e-7 * scale + 1e-9)


def test_every_invertible_kind_is_a_kernel():
    from fuzzyrules.model.terms import MONOTONIC_SHAPES

    assert set(MONOTONIC_SHAPES) <= set(INVERTIBLE) <= set(KERNELS)


# --------------------------------------------------------------------------------------------------
# Through the DSL: every new shape parses, checks and compiles
# --------------------------------------------------------------------------------------------------

SHAPES_RULES = """
controller shapes {
    input x in [0, 10] {
        R  = ramp(2, 4)
        RF = ramp(4, 2, height: 0.8)
        SP = spike(5, 2)
        CO = cosine(5, 4)
        CC = concave(3, 5)
        BI = binary(5, 10)
        SD = sigmoid_difference(3, 4, 4, 7)
        SQ = sigmoid_product(3, 4, -4, 7)
        AR = arc(2, 6)            fou lower scale 0.8
        SE = semi_ellipse(2, 8)   fou lower semi_ellipse(3, 7) upper semi_ellipse(1, 9)
        DI = discrete((0, 0), (5, 1), (10, 0.5))
    }
    output y in [0, 10] {
        LO = triangle(0, 2, 4)
        MID = triangle(3, 5, 7)
        HI = triangle(6, 8, 10)
    }
    rules {
        if x is R then y is LO
        if x is RF then y is MID
        if x is SP then y is HI
        if x is CO then y is LO
        if x is CC then y is MID
        if x is BI then y is HI
        if x is SD then y is LO
        if x is SQ then y is MID
        if x is AR then y is HI
        if x is SE then y is LO
        if x is DI then y is MID
    }
    defuzzify centroid
}
"""


@pytest.fixture(scope="module")
def shapes_document():
    import fuzzyrules

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        loaded = fuzzyrules.read_text(SHAPES_RULES, "<shapes>")
    assert loaded.document is not None
    assert not [d.message for d in loaded.diagnostics if d.severity == "error"]
    return loaded.document


@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_new_shapes_compile_and_evaluate(shapes_document, kind):
    import fuzzyrules

    evaluator = fuzzyrules.compile(shapes_document, "shapes", kind)
    y = evaluator.evaluate({"x": np.array([0.5, 3.0, 5.0, 9.0])})["y"]
    assert y.shape == (4,) and np.all(np.isfinite(y)) and np.all((y >= 0) & (y <= 10))


@pytest.mark.parametrize("shape", ["ramp(2, 4)", "concave(3, 5)", "sigmoid_product(3, 4, -4, 7)",
                                   "discrete((0, 0), (5, 1), (10, 0.5))", "cosine(5, 4)"])
def test_one_symmetric_consequent_gives_its_centre(shape):
    """One rule into the symmetric triangle(3, 5, 7): clipped at any level, its centroid stays 5."""
    import fuzzyrules

    text = (f"controller c {{ input x in [0, 10] {{ A = {shape} }} output y in [0, 10] {{ M = triangle(3, 5, 7) }} "
            "rules { if x is A then y is M } defuzzify centroid }")
    loaded = fuzzyrules.read_text(text, "<one>")
    assert not [d.message for d in loaded.diagnostics if d.severity == "error"]
    y = fuzzyrules.compile(loaded.document, "c").evaluate({"x": np.array([4.0, 5.0, 6.0])})["y"]
    np.testing.assert_allclose(y, 5.0, rtol=1e-9)


def test_footprints_that_need_another_shape_are_explained():
    from fuzzyrules.model.footprint import footprint_problem
    from fuzzyrules.model import terms as mt

    ramp = mt.Ramp(start=0, end=1)
    width = mt.Term(name="R", shape=ramp, fou=mt.WidthFou(lo=0.5, hi=1.5))
    assert "needs a triangle or trapezoid" in footprint_problem(width, 1.0)
    sigma = mt.Term(name="R", shape=ramp, fou=mt.SigmaFou(lo=0.5, hi=1.5))
    assert "needs a gaussian" in footprint_problem(sigma, 1.0)
    lower = mt.Term(name="D", shape=mt.Discrete(points=((0, 0), (1, 1))), fou=mt.LowerScaledFou(scale=0.5))
    assert footprint_problem(lower, 1.0) is None and footprint_problem(lower, 1.5) is None
