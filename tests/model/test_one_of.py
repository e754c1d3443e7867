"""A field of several node classes (`one_of`): instances kept, dicts built by `kind`, anything else refused."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from fuzzyrules.errors import Span
from fuzzyrules.model import Term
from fuzzyrules.model.terms import Gaussian, SigmaFou, Triangle


def test_an_instance_is_kept_as_it_is():
    shape = Triangle(a=0.0, b=1.0, c=2.0)
    assert Term(name="A", shape=shape).shape is shape


def test_a_dict_is_built_as_the_class_its_kind_names_and_validated():
    term = Term(name="A", shape={"kind": "gaussian", "mean": 1.0, "sigma": 2.0}, fou={"kind": "sigma", "lo": 0.5,
                                                                                         "hi": 1.5})
    assert term.shape == Gaussian(mean=1.0, sigma=2.0) and term.fou == SigmaFou(lo=0.5, hi=1.5)
    with pytest.raises(ValidationError, match="b"):  # the class's own validation: a triangle needs a, b, c
        Term(name="A", shape={"kind": "triangle", "a": 0.0, "c": 1.0})


@pytest.mark.parametrize("bad", [SigmaFou(lo=0.5, hi=1.5), {"kind": "hexagon"}, 3.0, None])
def test_anything_else_is_refused_naming_the_kinds(bad):
    with pytest.raises(ValidationError, match="expected one of triangle, trapezoid, gaussian"):
        Term(name="A", shape=bad)


def test_a_dump_follows_the_instance_class_without_spans():
    span = Span("f.rules", 1, 1, 1, 5)
    term = Term(name="A", shape=Triangle(a=0.0, b=1.0, c=2.0, span=span), span=span)
    assert term.model_dump() == {"name": "A", "shape": {"height": 1.0, "kind": "triangle", "a": 0.0, "b": 1.0,
                                                        "c": 2.0}, "fou": None}
