"""Compiling a document that has errors (from `read`, not `load`) is a CompileError, never a crash."""

from __future__ import annotations

import pytest

import fuzzyrules

BAD = [
    "controller c { input x in [0, 1] { A = triangle(0, 2, 1) } output y in [0, 1] { B = 1 } "
    "rules { if x is A then y is B } }",
    "controller c { input x in [0, 1] { A = triangle(0, 0, 1) } output y in [0, 1] { B = 1 } "
    "rules { if x is Q then y is B } }",
    "controller c { input x in [0, 1] { A = triangle(0, 0, 1) fou lower triangle(0, 0, 2) upper gaussian(-1, 0) } "
    "output y in [0, 1] { B = 1 } rules { if x is A then y is B } }",
]


@pytest.mark.parametrize("text", BAD)
@pytest.mark.parametrize("kind", ["t1", "it2"])
def test_documents_with_errors_do_not_compile(text, kind):
    loaded = fuzzyrules.read_text(text, "t.rules")
    assert not loaded.ok
    with pytest.raises(fuzzyrules.CompileError) as info:
        fuzzyrules.compile(loaded.document, "c", kind).evaluate({"x": 0.5})
    assert info.value.diagnostics[0].severity == "error"
    assert info.value.diagnostics[0].span.line == 1
