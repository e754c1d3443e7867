"""Static coverage analysis: hand-built cases with known answers, and a property test against sampling."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzyrules.shapes import KERNELS
from fuzzyrules.loader import read_text
from fuzzyrules.checks.coverage import Piece, analyze, pieces


def controller(text: str):
    loaded = read_text(text, "t.rules", check=False)
    assert not [d for d in loaded.diagnostics if d.severity == "error"], loaded.diagnostics
    return loaded.document.controllers[0]


def regions(text: str, kind: str = "no-fire", output: str | None = None) -> list[str]:
    """The described regions of one kind, in order."""
    return [r.describe() for r in analyze(controller(text)).of_kind(kind, output)]


def one_input(terms: str, rules: str, universe: str = "[0, 5]", settings_: str = "") -> str:
    return f"""controller c {{
    {settings_}
    input x in {universe} {{ {terms} }}
    output y in [0, 1] {{ a = 0, b = 1 }}
    rules {{ {rules} }}
}}"""


# ---------------------------------------------------------------- pieces


def test_pieces_are_points_and_open_intervals():
    assert pieces([1, 3, 3, 7], 0, 5) == [
        Piece(0, 0, 0),
        Piece(0, 1, 0.5),
        Piece(1, 1, 1),
        Piece(1, 3, 2),
        Piece(3, 3, 3),
        Piece(3, 5, 4),
        Piece(5, 5, 5),
    ]
    assert pieces([2], 2, 2) == [Piece(2, 2, 2)]
    inf = float("inf")
    unbounded = pieces([0], -inf, inf)
    assert [(p.lo, p.hi) for p in unbounded] == [(-inf, 0), (0, 0), (0, inf)]
    assert all(p.lo < p.x < p.hi for p in unbounded if not p.is_point)


# ---------------------------------------------------------------- hand-built cases


def test_full_coverage_has_no_region():
    text = one_input(
        "L = triangle(0, 0, 5) M = triangle(0, 2.5, 5) H = triangle(0, 5, 5)",
        "if x is L then y is a  if x is M then y is b  if x is H then y is b",
    )
    assert regions(text) == []
    assert [d for d in read_text(text, "t.rules").diagnostics if d.code == "coverage"] == []


def test_hole_between_two_triangles_is_closed():
    text = one_input(
        "A = triangle(0, 1, 2) B = triangle(3, 4, 5)", "if x is A then y is a  if x is B then y is b"
    )
    # both feet are zeros, and so are the universe ends
    assert regions(text) == ["x=0 (region x = 0)", "x=2.5 (region x in [2, 3])", "x=5 (region x = 5)"]
    inner = one_input(
        "A = triangle(0, 1, 2) B = triangle(3, 4, 5)",
        "if x is A then y is a  if x is B then y is b",
        "[0.5, 4.5]",
    )
    assert regions(inner) == ["x=2.5 (region x in [2, 3])"]
    warned = [d for d in read_text(inner, "t.rules").diagnostics if d.code == "coverage"]
    assert (
        len(warned) == 1
        and warned[0].severity == "warning"
        and (warned[0].span.line, warned[0].span.column) == (1, 12)
    )
    assert warned[0].message == "no rule fires in controller 'c' for x=2.5 (region x in [2, 3])"
    assert "when no rule fires" in warned[0].hint


def test_shoulders_are_closed_at_their_point():
    text = one_input(
        "A = triangle(0, 0, 2) B = triangle(2, 5, 5)", "if x is A then y is a  if x is B then y is b"
    )
    assert regions(text) == ["x=2 (region x = 2)"]
    text = one_input(
        "A = trapezoid(0, 0, 2, 2) B = trapezoid(2, 2, 5, 5)", "if x is A then y is a  if x is B then y is b"
    )
    assert regions(text) == []


def test_empty_table_cell_makes_a_hole():
    text = """controller t {
    input a, b in [0, 10] { L = trapezoid(0, 0, 4, 6) H = trapezoid(4, 6, 10, 10) }
    output y in [0, 1] { z = 0, o = 1 }
    table a x b -> y {
           L  H
        L  z  o
        H  o  -
    }
}"""
    assert regions(text) == ["a=8, b=8 (region a in [6, 10], b in [6, 10])"]


def test_not_maps_positive_to_not_full():
    # not A is 0 exactly where A is full: on the closed core of the rectangle
    assert regions(one_input("A = rectangle(2, 4)", "if x is not A then y is a", "[0, 10]")) == [
        "x=3 (region x in [2, 4])"
    ]
    assert regions(one_input("A = triangle(0, 2.5, 5)", "if not (x is A) then y is a")) == [
        "x=2.5 (region x = 2.5)"
    ]
    # a term of height < 1 is never full, so its complement is positive everywhere
    assert regions(one_input("A = triangle(0, 2.5, 5, height: 0.9)", "if x is not A then y is a")) == []
    # double negation and other hedges keep the term's own zeros
    assert regions(one_input("A = triangle(0, 2.5, 5)", "if x is very not not A then y is a")) == [
        "x=0 (region x = 0)",
        "x=5 (region x = 5)",
    ]


def test_gaussians_never_leave_a_gap_even_where_they_underflow():
    text = one_input(
        "A = gaussian(0, 0.1) B = gaussian(1000, 1)",
        "if x is A then y is a  if x is B then y is b",
        "[0, 1000]",
    )
    assert (
        float(KERNELS["gaussian"](500.0, mean=0, sigma=0.1)) == 0.0
    )  # the value underflows, the set does not
    assert regions(text) == []
    text = one_input("A = gaussian(0, 0.1)", "if x is very A then y is a", "[0, 1000]")
    assert regions(text) == []


def test_zero_weight_rules_never_fire():
    text = one_input(
        "A = triangle(0, 0, 5) B = triangle(0, 5, 5)", "if x is A then y is a  if x is B then y is b with 0"
    )
    assert regions(text) == ["x=5 (region x = 5)"]


def test_three_inputs():
    text = """controller c3 {
    input a, b, c in [0, 10] { L = trapezoid(0, 0, 4, 6) H = trapezoid(4, 6, 10, 10) }
    output y in [0, 1] { z = 0, o = 1 }
    rules {
        if a is L then y is z
        if a is H and b is L then y is o
        if a is H and b is H and c is L then y is o
    }
}"""
    assert regions(text) == ["a=8, b=8, c=8 (region a in [6, 10], b in [6, 10], c in [6, 10])"]
    text = text.replace("if a is L then y is z", "if a is L and c is H then y is z")
    assert regions(text) == [
        "a=2, b=5, c=2 (region a in [0, 4], b anywhere, c in [0, 4])",
        "a=8, b=8, c=8 (region a in [6, 10], b in [6, 10], c in [6, 10])",
    ]


def test_holes_of_one_output_only():
    text = """controller two {
    input x in [0, 10] { L = triangle(0, 0, 10) H = triangle(0, 10, 10) }
    output u, v in [0, 1] { z = 0, o = 1 }
    rules {
        if x is L then u is z, v is o
        if x is H then u is o
    }
}"""
    assert regions(text) == []
    assert regions(text, "output", "v") == ["x=10 (region x = 10)"]
    assert regions(text, "output", "u") == []
    messages = [d.message for d in read_text(text, "t.rules").diagnostics if d.code == "coverage"]
    assert messages == ["no rule for output 'v' fires in controller 'two' for x=10 (region x = 10)"]


def test_at_most_five_regions_are_reported_then_a_count():
    terms = " ".join(f"T{k} = triangle({2 * k}, {2 * k + 0.5}, {2 * k + 1})" for k in range(8))
    rules = " ".join(f"if x is T{k} then y is a" for k in range(8))
    text = one_input(terms, rules, "[0.25, 14.75]")
    assert len(regions(text)) == 7
    found = [d for d in read_text(text, "t.rules").diagnostics if d.code == "coverage"]
    assert sorted(d.severity for d in found) == ["note"] + ["warning"] * 5
    assert [d.message for d in found if d.severity == "note"] == ["and 2 more such regions in controller 'c'"]


def test_approximate_t_norms_say_so():
    text = """controller c {
    and lukasiewicz
    input a, b in [0, 1] { L = triangle(0, 0, 1) H = triangle(0, 1, 1) }
    output y in [0, 1] { z = 0, o = 1 }
    rules { if a is L and b is L then y is z  if a is H or b is H then y is o }
}"""
    notes = analyze(controller(text)).notes
    assert len(notes) == 1 and "approximate" in notes[0] and "lukasiewicz" in notes[0]
    assert analyze(controller(text.replace("and lukasiewicz", "and product"))).notes == []


def test_drastic_conjunction_needs_all_but_one_operand_full():
    text = """controller c {
    and drastic
    input a, b in [0, 2] { A = triangle(0, 1, 2) }
    output y in [0, 1] { z = 0 }
    rules { if a is A and b is A then y is z }
}"""
    # positive only where one operand is 1: on the cross a = 1 or b = 1 (minus the universe ends)
    holes = analyze(controller(text)).of_kind("no-fire")

    def uncovered(a, b):
        return any(r.contains({"a": a, "b": b}) for r in holes)

    assert uncovered(0.5, 0.5) and uncovered(1.5, 1.5) and uncovered(1, 0) and uncovered(0, 1)
    assert not uncovered(1, 0.5) and not uncovered(1.5, 1) and not uncovered(1, 1)


def test_too_many_cells_is_a_note():
    text = one_input(
        "A = triangle(0, 1, 2) B = triangle(3, 4, 5)", "if x is A then y is a  if x is B then y is b"
    )
    result = analyze(controller(text), max_cells=5)
    assert not result.checked and result.regions == []
    assert "not checked" in result.notes[0] and "11 cells" in result.notes[0] and "x 11" in result.notes[0]


def test_unknown_names_are_skipped():
    loaded = read_text(
        one_input("A = triangle(0, 0, 5)", "if x is A then y is a  if x is Q then y is b"), "t.rules"
    )
    assert sorted(d.code for d in loaded.diagnostics if d.severity != "note") == ["coverage", "unknown-term"]


# ---------------------------------------------------------------- interval type-2


def test_width_footprint_creates_an_upper_only_region():
    text = one_input(
        "A = trapezoid(0, 0, 1, 2) fou width x[0.5, 1.5]  B = trapezoid(2, 3, 4, 4) fou width x[0.5, 1.5]",
        "if x is A then y is a  if x is B then y is b",
        "[0, 4]",
    )
    assert regions(text) == ["x=2 (region x = 2)"]
    assert regions(text, "upper-only") == ["x=2.25 (region x in [1.5, 2.5])"]
    found = [d for d in read_text(text, "t.rules").diagnostics if "only upper firing" in d.message]
    assert len(found) == 1 and found[0].severity == "warning"


def test_lagged_lower_membership_uses_its_level_crossings():
    text = one_input(
        "A = triangle(0, 0, 4) fou lower scale 0.9 lag [0.2, 0.5] "
        "B = triangle(0, 4, 4) fou lower scale 1 lag [0.75, 0.8]",
        "if x is A then y is a  if x is B then y is b",
        "[0, 4]",
    )
    assert regions(text) == []
    # lower A > 0 where 1 - x/4 > 0.5 (x < 2); lower B > 0 where x/4 > 0.75 (x > 3)
    assert regions(text, "upper-only") == ["x=2.5 (region x in [2, 3])"]


def test_not_swaps_lower_and_upper():
    text = one_input(
        "A = triangle(2, 5, 8) fou lower triangle(3, 5, 7, height: 0.8) upper triangle(1, 5, 9)",
        "if x is not A then y is a",
        "[0, 10]",
    )
    assert regions(text) == ["x=5 (region x = 5)"]
    # upper(not A) = 1 - lower(A) >= 0.2 everywhere; lower(not A) = 1 - upper(A) is 0 at 5
    assert regions(text, "upper-only") == ["x=5 (region x = 5)"]


def test_sigma_footprints_leave_no_upper_only_region():
    text = one_input(
        "A = gaussian(0, 1) fou sigma [0.5, 2]  B = gaussian(5, 1) fou sigma [0.5, 2]",
        "if x is A then y is a  if x is B then y is b",
    )
    assert regions(text) == [] and regions(text, "upper-only") == []


# ---------------------------------------------------------------- property: analysis == dense sampling

STEP = (
    0.5  # every shape parameter is a multiple of STEP, so every hole holds a sample point or is a breakpoint
)


@st.composite
def controllers(draw):
    n_inputs = draw(st.integers(1, 2))
    inputs = []
    for _ in range(n_inputs):
        terms = []
        for _ in range(draw(st.integers(1, 3))):
            abc = sorted(draw(st.lists(st.integers(-4, 24), min_size=3, max_size=3)))
            terms.append(tuple(v * STEP for v in abc))
        inputs.append(terms)
    rules = []
    for _ in range(draw(st.integers(1, 5))):
        props = []
        for i, terms in enumerate(inputs):
            if n_inputs == 1 or draw(st.booleans()) or (i == n_inputs - 1 and not props):
                props.append(
                    (i, draw(st.integers(0, len(terms) - 1)), draw(st.booleans()) and draw(st.booleans()))
                )
        rules.append((props, draw(st.sampled_from(["and", "or"]))))
    return inputs, rules


def _text(inputs, rules) -> str:
    decl = "\n".join(
        f"    input x{i} in [0, 10] {{ "
        + " ".join(f"T{k} = triangle({a:g}, {b:g}, {c:g})" for k, (a, b, c) in enumerate(terms))
        + " }"
        for i, terms in enumerate(inputs)
    )
    body = "\n".join(
        "        if "
        + f" {op} ".join(f"x{i} is {'not ' if neg else ''}T{k}" for i, k, neg in props)
        + " then y is a"
        for props, op in rules
    )
    return f"controller p {{\n{decl}\n    output y in [0, 1] {{ a = 0 }}\n    rules {{\n{body}\n    }}\n}}\n"


def _fires(inputs, rules, point: list[np.ndarray]) -> np.ndarray:
    """Whether any rule fires at the points (min / max), from the kernels directly."""
    any_fire = np.zeros(np.broadcast_shapes(*(p.shape for p in point)), dtype=bool)
    for props, op in rules:
        strength = np.full_like(any_fire, 1.0 if op == "and" else 0.0, dtype=float)
        for i, k, neg in props:
            a, b, c = inputs[i][k]
            mu = KERNELS["triangle"](point[i], a=a, b=b, c=c)
            strength = (np.minimum if op == "and" else np.maximum)(strength, 1.0 - mu if neg else mu)
        any_fire |= strength > 0
    return any_fire


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(controllers())
def test_analysis_agrees_with_dense_sampling(case):
    inputs, rules = case
    result = analyze(controller(_text(inputs, rules)))
    holes = result.of_kind("no-fire")
    samples = np.arange(0, 2001 if len(inputs) == 1 else 201) / (200 if len(inputs) == 1 else 20)
    grid = np.meshgrid(*([samples] * len(inputs)), indexing="ij")
    zero = ~_fires(inputs, rules, grid)
    assert bool(holes) == bool(zero.any())
    for region in holes:  # every example input really makes every rule's firing 0
        example = [np.array(region.example[f"x{i}"]) for i in range(len(inputs))]
        assert not _fires(inputs, rules, example)
    inside = np.zeros_like(zero)
    for region in holes:  # and the regions cover exactly the sampled zeros
        mask = np.ones_like(zero)
        for i, g in enumerate(grid):
            b = region.bounds[f"x{i}"]
            if not b.anywhere:
                mask &= ((g > b.lo) | (b.closed_lo & (g == b.lo))) & (
                    (g < b.hi) | (b.closed_hi & (g == b.hi))
                )
        inside |= mask
    assert np.array_equal(inside, zero)


@pytest.mark.parametrize("universe", ["[0, 10]", "[-5, 15]"])
def test_examples_lie_inside_their_regions(universe):
    text = one_input(
        "A = triangle(0, 1, 2) B = triangle(3, 4, 5) C = triangle(7, 8, 9)",
        "if x is A then y is a  if x is B then y is b  if x is C then y is b",
        universe,
    )
    for region in analyze(controller(text)).regions:
        assert region.contains(region.example)


@st.composite
def it2_controllers(draw):
    terms = []
    for _ in range(draw(st.integers(1, 3))):
        abc = sorted(draw(st.lists(st.integers(-4, 24), min_size=3, max_size=3)))
        lo, hi = draw(st.sampled_from([0.5, 1.0])), draw(st.sampled_from([1.0, 1.5, 2.0]))
        terms.append((tuple(v * STEP for v in abc), (lo, hi)))
    rules = [
        (draw(st.integers(0, len(terms) - 1)), draw(st.booleans())) for _ in range(draw(st.integers(1, 4)))
    ]
    return terms, rules


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(it2_controllers())
def test_upper_only_regions_agree_with_dense_sampling(case):
    from fuzzyrules.model.footprint import interval_pair

    terms, rules = case
    decl = " ".join(
        f"T{k} = triangle({a:g}, {b:g}, {c:g}) fou width x[{lo:g}, {hi:g}]"
        for k, ((a, b, c), (lo, hi)) in enumerate(terms)
    )
    body = "  ".join(f"if x is {'not ' if neg else ''}T{k} then y is a" for k, neg in rules)
    ctrl = controller(one_input(decl, body, "[0, 10]"))
    xs = np.arange(0, 2001) / 200
    pairs = [interval_pair(t) for t in ctrl.inputs[0].terms]
    lower = np.zeros_like(xs, dtype=bool)
    upper = np.zeros_like(xs, dtype=bool)
    for k, neg in rules:  # lower(not A) = 1 - upper(A), upper(not A) = 1 - lower(A)
        lo_mu, up_mu = pairs[k].lower(xs), pairs[k].upper(xs)
        lower |= (1.0 - up_mu if neg else lo_mu) > 0
        upper |= (1.0 - lo_mu if neg else up_mu) > 0
    expected = upper & ~lower
    found = analyze(ctrl).of_kind("upper-only")
    inside = np.array([any(r.contains({"x": float(x)}) for r in found) for x in xs])
    assert np.array_equal(inside, expected)


def test_a_sigmoid_is_never_full_even_where_it_rounds_to_one():
    text = one_input("S = sigmoid(5, 10)", "if x is not S then y is a", "[0, 100]")
    assert float(KERNELS["sigmoid"](100.0, slope=10, inflection=5)) == 1.0
    assert regions(text) == []
    assert regions(one_input("G = gaussian(2, 1)", "if x is not G then y is a")) == ["x=2 (region x = 2)"]


