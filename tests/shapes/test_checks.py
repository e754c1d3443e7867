"""The user's parameter checks are the shapes package's: `problem` (order, finiteness, the shape's own rule,
in that order) and `parameter_problem` (one parameter on its own); the model's `_Shape` only asks them.

Messages by hand; a test-only shape shows that a `Shape` entry alone decides what its model class refuses,
and where pydantic locates it (a field, or the whole shape).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import pytest
from pydantic import ValidationError

from fuzzyrules.model import terms as mt
from fuzzyrules.shapes import Shape, parameter_problem, problem
from fuzzyrules.shapes import registry


def test_order_is_checked_first_then_finiteness_then_the_shapes_own_rule():
    assert problem("triangle", {"height": 1.0, "a": 1.0, "b": 0.0, "c": math.nan}) == (
        "triangle parameters must satisfy a <= b <= c, got a=1 b=0 c=nan")
    assert problem("triangle", {"height": 1.0, "a": 0.0, "b": 1.0, "c": math.inf}) == (
        "triangle parameters must be finite numbers, got c=inf")
    assert problem("spike", {"height": 1.0, "center": math.nan, "width": -1.0}) == (
        "spike parameters must be finite numbers, got center=nan")
    assert problem("spike", {"height": 1.0, "center": 0.0, "width": -1.0}) == "spike width must be >= 0, got -1"
    assert problem("triangle", {"height": 1.0, "a": 0.0, "b": 0.0, "c": 1.0}) is None
    assert problem("no such kind", {"a": 1.0}) is None


def test_discrete_checks_its_point_columns_itself():
    assert problem("discrete", {"xs": (0.0, math.nan), "ys": (2.0, 0.5), "height": 1.0}) == (
        "discrete points must be finite numbers")
    assert problem("discrete", {"xs": (), "ys": (), "height": 1.0}) == "discrete needs at least one point (x, mu)"
    assert problem("discrete", {"xs": (1.0, 0.0), "ys": (2.0, 0.5), "height": 1.0}) == (
        "discrete points must be given in non-decreasing x")
    assert problem("discrete", {"xs": (0.0, 1.0), "ys": (2.0, -1.0), "height": 1.0}) == (
        "discrete memberships must lie in [0, 1], got (0, 2), (1, -1)")


def test_a_parameter_wrong_on_its_own():
    assert parameter_problem("gaussian", "sigma", -0.5) == "gaussian sigma must be >= 0, got -0.5"
    assert parameter_problem("gaussian", "sigma", 0.0) is None
    assert parameter_problem("gaussian", "mean", -1.0) is None
    assert parameter_problem("gaussian2", "sigma1", -1.0) is None  # gaussian2 checks its sigmas together


class _Wedge(mt._Shape):
    """A test-only shape: its checks are only those of its `Shape` entry."""

    kind: Literal["wedge"] = "wedge"
    lo: float
    hi: float
    slope: float


def _wedge(x, lo, hi, slope, height=1.0):
    return np.where((np.asarray(x) >= lo) & (np.asarray(x) <= hi), height, 0.0)


@pytest.fixture
def wedge(monkeypatch):
    entry = Shape(_wedge, peak=lambda p: p["lo"], support=lambda p: (p["lo"], p["hi"]), order=("lo", "hi"),
                  problem=lambda p: "wedge slope must be > 0" if p["slope"] <= 0 else None,
                  parameter=lambda name, v: "wedge hi must not be 7" if name == "hi" and v == 7 else None)
    monkeypatch.setitem(registry.SHAPES, "wedge", entry)
    return _Wedge


def _errors(cls, **fields):
    with pytest.raises(ValidationError) as e:
        cls(**fields)
    return [(p["loc"], str(p["msg"]).removeprefix("Value error, ")) for p in e.value.errors()]


def test_a_new_shape_entry_alone_decides_what_its_model_class_refuses(wedge):
    assert wedge(lo=0, hi=1, slope=1).params() == {"height": 1.0, "lo": 0.0, "hi": 1.0, "slope": 1.0}
    assert _errors(wedge, lo=2, hi=1, slope=0) == [((), "wedge parameters must satisfy lo <= hi, got lo=2 hi=1")]
    assert _errors(wedge, lo=0, hi=1, slope=math.inf) == [((), "wedge parameters must be finite numbers, got slope=inf")]
    assert _errors(wedge, lo=0, hi=1, slope=0) == [((), "wedge slope must be > 0")]
    # a parameter wrong on its own is located at its field, beside the height's mistake; the rest waits
    assert _errors(wedge, lo=9, hi=7, slope=0, height=2) == [
        (("height",), "height must lie in (0, 1], got 2"), (("hi",), "wedge hi must not be 7")]


def test_the_model_classes_hold_fields_only():
    """No shape class adds a validator of its own: the checks stand once, in `fuzzyrules.shapes`."""
    base = mt._Shape.__pydantic_decorators__
    for kind, cls in mt.MEMBERSHIP_SHAPES.items():
        d = cls.__pydantic_decorators__
        assert set(d.model_validators) == set(base.model_validators), kind
        assert set(d.field_validators) == set(base.field_validators), kind
        assert kind in registry.SHAPES
