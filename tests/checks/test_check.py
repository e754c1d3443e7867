"""Cross-node checks: one small document per check, positions counted by hand (1-based)."""

from __future__ import annotations

import pytest

from fuzzyrules.errors import Diagnostic
from fuzzyrules.loader import read_text
from fuzzyrules.model import Controller, Document, Variable
from fuzzyrules.model import terms as mt
from fuzzyrules.checks import check

CONTROLLER = """\
controller c {
    input d in [0, 10] { near = triangle(0, 0, 6) far = triangle(4, 10, 10) }
    output y in [0, 1] { a = 0, b = 1 }
    rules {
        if d is near then y is a
        if d is far then y is b
    }
}
"""

SENSOR_AND_MIX = """\
controller sensor {
    input d in [0, 100] { near = trapezoid(0, 0, 20, 50) far = trapezoid(20, 50, 100, 100) }
    output I in [0, 1] { lo = 0, hi = 1 }
    rules {
        if d is near then I is hi
        if d is far then I is lo
    }
}
controller mix {
    input a, b in [0, 1] { lo = triangle(0, 0, 1) hi = triangle(0, 1, 1) }
    output m in [0, 1] { z = 0, o = 1 }
    rules {
        if a is lo and b is lo then m is z
        if a is hi or b is hi then m is o
    }
}
"""


def diagnostics(text: str) -> list[Diagnostic]:
    """Errors and warnings of `text` (notes dropped)."""
    return [d for d in read_text(text, "t.rules").diagnostics if d.severity != "note"]


def find(text: str, substring: str, severity: str = "error") -> Diagnostic:
    """The one diagnostic of `severity` whose message contains `substring`."""
    found = [d for d in diagnostics(text) if substring in d.message and d.severity == severity]
    assert len(found) == 1, [
        f"{d.span.line}:{d.span.column} {d.severity} {d.message}" for d in diagnostics(text)
    ]
    return found[0]


def at(d: Diagnostic) -> tuple[int, int]:
    return d.span.line, d.span.column


def test_clean_controller_has_no_problems():
    assert diagnostics(CONTROLLER) == []
    assert diagnostics(SENSOR_AND_MIX) == []


# ---------------------------------------------------------------- duplicate names


def test_duplicate_controller_points_at_the_second_and_names_the_first_line():
    d = find(CONTROLLER + CONTROLLER.replace("near", "n1").replace("far", "f1"), "duplicate controller")
    assert at(d) == (9, 12) and "'c'" in d.message and "line 1" in d.hint and d.code == "duplicate"


def test_duplicate_variable_across_inputs_and_outputs():
    text = CONTROLLER.replace("output y", "output d, y")
    d = find(text, "duplicate variable 'd'")
    assert at(d) == (3, 12) and "line 2" in d.hint and "controller 'c'" in d.message


def test_duplicate_term():
    text = CONTROLLER.replace(
        "far = triangle(4, 10, 10)", "far = triangle(4, 10, 10) near = triangle(0, 1, 2)"
    )
    d = find(text, "duplicate term 'near'")
    assert at(d) == (2, 77) and "variable 'd'" in d.message and "line 2" in d.hint


def test_duplicate_layer_instance_and_system_ports():
    text = (
        SENSOR_AND_MIX
        + """\
system s {
    input x, x in [0, 100]
    layer l { p = sensor(d <- x) }
    layer l { p = sensor(d <- x) }
    output o <- p.I, o <- p.I
}
"""
    )
    assert at(find(text, "duplicate system input 'x'")) == (18, 14)
    assert at(find(text, "duplicate layer 'l'")) == (20, 11)
    d = find(text, "duplicate instance 'p'")
    assert at(d) == (20, 15) and "line 19" in d.hint
    assert at(find(text, "duplicate system output 'o'")) == (21, 22)


# ---------------------------------------------------------------- names in rules


def test_unknown_term_lists_the_known_ones_and_suggests():
    d = find(CONTROLLER.replace("if d is near", "if d is nearr"), "unknown term 'nearr'")
    assert at(d) == (5, 17)
    assert d.message == "unknown term 'nearr' for variable 'd' (known: near, far)"
    assert d.hint == "did you mean 'near'?"


def test_unknown_variable_in_a_condition():
    d = find(CONTROLLER.replace("if d is near", "if dd is near"), "unknown variable 'dd'")
    assert at(d) == (5, 12) and "known inputs: d" in d.message and "did you mean 'd'" in d.hint


def test_output_in_a_condition_and_input_in_a_consequent():
    # a condition on an output reads the rules before it (chained outputs): here y's rule comes after
    text = CONTROLLER.replace("if d is near then y is a", "if y is a then d is near")
    d = find(text, "condition on output 'y' is evaluated before all the rules concluding it")
    assert at(d) == (5, 12) and "the rule at line 6 concludes it later" in d.message
    d = find(text, "input 'd' cannot be assigned")
    assert at(d) == (5, 24) and "known outputs: y" in d.message


def test_unknown_output_and_unknown_output_term():
    text = CONTROLLER.replace("then y is a", "then yy is a").replace("then y is b", "then y is bb")
    d = find(text, "unknown output 'yy'")
    assert at(d) == (5, 27) and "did you mean 'y'" in d.hint
    d = find(text, "unknown term 'bb' for variable 'y'")
    assert at(d) == (6, 31) and "(known: a, b)" in d.message


def test_hedges_are_fine():
    text = CONTROLLER.replace("if d is near", "if d is very not near and not d is somewhat far")
    assert not [d for d in diagnostics(text) if d.severity == "error"]


def test_rule_assigning_an_output_twice():
    d = find(CONTROLLER.replace("then y is a", "then y is a, y is b"), "assigns output 'y' twice")
    assert at(d) == (5, 35)


def test_output_no_rule_assigns():
    text = CONTROLLER.replace("output y in", "output y, z in")
    d = find(text, "no rule assigns output 'z'", "warning")
    assert at(d) == (3, 15) and "controller 'c'" in d.message


TABLE = """\
controller t {
    input a in [0, 1] { L = triangle(0, 0, 1) H = triangle(0, 1, 1) }
    input b in [0, 1] { L = triangle(0, 0, 1) H = triangle(0, 1, 1) }
    output y in [0, 1] { z = 0, o = 1 }
    table a x b -> y {
           L   H
        L  z   o
        H  o   z
    }
}
"""


def test_clean_table():
    assert diagnostics(TABLE) == []


def test_table_axes_must_be_inputs_and_outputs_outputs():
    text = TABLE.replace("table a x b -> y", "table y x bb -> a")
    assert at(find(text, "output 'y' cannot be used in a condition for the table rows")) == (5, 11)
    d = find(text, "unknown variable 'bb' for the table columns")
    assert at(d) == (5, 15) and "did you mean 'b'" in d.hint
    assert at(find(text, "input 'a' cannot be assigned by a rule in the table")) == (5, 21)


def test_table_unknown_terms_at_their_cells():
    text = TABLE.replace("           L   H", "           L   HH").replace(
        "        H  o   z", "        X  o   w"
    )
    assert at(find(text, "unknown term 'HH' for variable 'b'")) == (6, 16)
    assert at(find(text, "unknown term 'X' for variable 'a'")) == (8, 9)
    assert at(find(text, "unknown term 'w' for variable 'y'")) == (8, 16)


def test_table_empty_cell_is_a_coverage_hole():
    d = find(TABLE.replace("        H  o   z", "        H  o   -"), "no rule fires", "warning")
    assert at(d) == (1, 12) and "region a = 1, b = 1" in d.message


# ---------------------------------------------------------------- when no rule fires, centroid


def test_default_for_an_unknown_output_and_a_missing_one():
    text = CONTROLLER.replace("    output y", "    when no rule fires: d = 0\n    output y")
    d = find(text, "unknown output 'd' in 'when no rule fires'")
    assert at(d) == (3, 25) and "is an input" in d.message
    d = find(text, "gives no default for output(s) y")
    assert at(d) == (3, 5) and "y = VALUE" in d.hint


def test_defaults_turn_coverage_holes_into_notes():
    text = TABLE.replace("        H  o   z", "        H  o   -").replace(
        "    table", "    when no rule fires: y = 0\n    table"
    )
    assert diagnostics(text) == []
    notes = [d for d in read_text(text, "t.rules").diagnostics if d.severity == "note"]
    assert len(notes) == 1 and "no rule fires" in notes[0].message and "defaults apply" in notes[0].hint


def test_centroid_needs_membership_functions():
    text = CONTROLLER.replace("    output y", "    defuzzify centroid\n    output y")
    found = [d for d in diagnostics(text) if "'defuzzify centroid' needs membership functions" in d.message]
    assert [at(d) for d in found] == [(4, 26), (4, 33)]
    assert "term 'a' of output 'y'" in found[0].message and "defuzzify cos" in found[0].hint
    shaped = text.replace("{ a = 0, b = 1 }", "{ a = triangle(0, 0, 1) b = triangle(0, 1, 1) }")
    assert diagnostics(shaped) == []


def test_crisp_input_term():
    d = find(CONTROLLER.replace("far = triangle(4, 10, 10)", "far = 7"), "input term 'far' of 'd' is crisp")
    assert at(d) == (2, 51)


# ---------------------------------------------------------------- footprints


def with_far(shape_and_fou: str) -> str:
    return CONTROLLER.replace("far = triangle(4, 10, 10)", f"far = {shape_and_fou}")


@pytest.mark.parametrize(
    ("far", "message"),
    [
        (
            "triangle(4, 10, 10) fou sigma [1, 2]",
            "'fou sigma' needs a gaussian term, but term 'far' is a triangle",
        ),
        ("triangle(4, 10, 10) fou mean [9, 10]", "'fou mean' needs a gaussian term"),
        (
            "gaussian(10, 3) fou width x[0.5, 2]",
            "'fou width' needs a triangle or trapezoid term, but term 'far' is",
        ),
        (
            "gaussian(10, 3) fou sigma [1, 2]",
            "sigma interval [1, 2] of term 'far' must contain its nominal sigma 3",
        ),
        ("gaussian(10, 3) fou sigma [0, 4]", "sigma interval [0, 4] of term 'far' must have lo > 0"),
        (
            "gaussian(10, 3) fou mean [8, 9]",
            "mean interval [8, 9] of term 'far' must contain its nominal mean 10",
        ),
        (
            "triangle(4, 10, 10) fou width x[1.1, 2]",
            "width factors x[1.1, 2] of term 'far' must satisfy 0 < lo",
        ),
        ("triangle(4, 10, 10) fou width x[0, 2]", "width factors x[0, 2]"),
        ("triangle(4, 10, 10) fou width x[0.5, 0.9]", "width factors x[0.5, 0.9]"),
    ],
)
def test_fou_problems_point_at_the_footprint(far, message):
    d = find(with_far(far), message)
    assert at(d) == (2, 61 + far.index("fou")) and d.code == "fou"  # at the keyword after fou


def test_valid_footprints_are_quiet():
    for far in (
        "gaussian(10, 3) fou sigma [2, 4]",
        "gaussian(10, 3) fou mean [9, 10]",
        "triangle(4, 10, 10) fou width x[0.9, 1.5]",
        "triangle(4, 10, 10) fou lower scale 0.8 lag 0.1",
        "triangle(4, 10, 10) fou lower triangle(5, 10, 10, height: 0.8) upper triangle(3, 10, 10)",
    ):
        assert diagnostics(with_far(far)) == [], far


def test_explicit_lower_above_upper_reports_the_first_x():
    d = find(
        with_far("triangle(4, 10, 10) fou lower triangle(3, 10, 10) upper triangle(4, 10, 10)"),
        "lower membership of term 'far' exceeds its upper at x=",
    )
    assert at(d) == (2, 81)
    x = float(d.message.split("x=")[1].split()[0])
    assert 3 < x <= 3.01  # the first grid point above the lower's foot (grid step 0.005)


def test_nominal_leaving_its_explicit_footprint_is_a_warning():
    d = find(
        with_far("triangle(4, 10, 10) fou lower triangle(5, 10, 10) upper triangle(4.5, 10, 10)"),
        "nominal shape of term 'far' leaves its footprint at x=",
        "warning",
    )
    assert at(d) == (2, 57)


# ---------------------------------------------------------------- placement of terms and universes


def test_term_never_positive_on_its_universe():
    d = find(with_far("triangle(10, 12, 14)"), "term 'far' of 'd' is 0 everywhere on its universe [0, 10]",
             "warning")
    assert at(d) == (2, 51) and "support [10, 14]" in d.message


def test_peak_outside_the_universe_is_a_warning_but_a_shoulder_is_fine():
    d = find(
        with_far("triangle(4, 11, 12)"),
        "peak of term 'far' (x=11) lies outside the universe [0, 10]",
        "warning",
    )
    assert at(d) == (2, 51)
    assert diagnostics(with_far("trapezoid(4, 10, 12, 12)")) == []
    assert diagnostics(with_far("sshape(4, 10)")) == []


def test_zero_width_universe():
    text = CONTROLLER.replace("output y in [0, 1]", "output y in [1, 1]")
    d = find(text, "universe of 'y' has zero width: [1, 1]", "warning")
    assert at(d) == (3, 12)


def test_crisp_output_value_outside_its_universe():
    d = find(
        CONTROLLER.replace("b = 1 }", "b = 2 }"), "value 2 of term 'b' lies outside the universe", "warning"
    )
    assert at(d) == (3, 33)


# ---------------------------------------------------------------- unused things


def test_unused_terms_and_inputs():
    text = CONTROLLER.replace("output y", "input e in [0, 1] { lo = triangle(0, 0, 1) }\n    output y")
    text = text.replace("{ a = 0, b = 1 }", "{ a = 0, b = 1, c = 2 }").replace(
        "far = triangle(4, 10, 10)", "far = triangle(4, 10, 10) mid = triangle(2, 5, 8)"
    )
    assert at(find(text, "input 'e' of controller 'c' is not used by any rule", "warning")) == (3, 11)
    assert at(find(text, "term 'mid' of input 'd' is never used", "warning")) == (2, 77)
    assert at(find(text, "term 'c' of output 'y' is never used", "warning")) == (4, 40)
    assert not [d for d in diagnostics(text) if "'lo'" in d.message]  # no term warnings for an unused input


def test_shared_terms_are_unused_only_when_no_variable_uses_them():
    text = SENSOR_AND_MIX.replace("if a is hi or b is hi", "if a is hi or a is hi")
    assert not [d for d in diagnostics(text) if "never used" in d.message]
    text = SENSOR_AND_MIX.replace("{ z = 0, o = 1 }", "{ z = 0, o = 1, q = 0.5 }")
    assert at(find(text, "term 'q' of output 'm' is never used", "warning")) == (11, 40)


# ---------------------------------------------------------------- repeated rules


def test_duplicate_rule_even_with_operands_swapped():
    text = SENSOR_AND_MIX.replace(
        "if a is hi or b is hi then m is o",
        "if a is hi or b is hi then m is o\n        if b is lo and a is lo then m is z",
    )
    d = find(text, "duplicate rule in controller 'mix'", "warning")
    assert at(d) == (15, 9) and "line 13" in d.hint


def test_contradictory_rules_between_a_table_and_a_rule():
    text = TABLE.replace("    }\n}", "    }\n    rules { if b is L and a is H then y is z }\n}")
    d = find(text, "rule contradicts the rule at line 8", "warning")
    assert at(d) == (10, 13) and "'y' is 'z' here and 'o' there" in d.message and "line 8" in d.hint


# ---------------------------------------------------------------- systems

SYSTEM = (
    SENSOR_AND_MIX
    + """\
system s {
    input x0, x1 in [0, 100]
    layer sensors { s0 = sensor(d <- x0) s1 = sensor(d <- x1) }
    layer top { t = mix(a <- s0.I, b <- s1.I) }
    output out <- t.m
}
"""
)


def test_clean_system():
    assert diagnostics(SYSTEM) == []


def test_unknown_controller_suggests_a_visible_name():
    d = find(SYSTEM.replace("s1 = sensor(", "s1 = sensr("), "unknown controller 'sensr'")
    assert at(d) == (19, 47) and "(known: sensor, mix)" in d.message and "did you mean 'sensor'" in d.hint


def test_instancing_a_system():
    text = SYSTEM + "system u {\n    layer l { i = s() }\n}\n"
    d = find(text, "'s' is a system: only controllers can be instanced")
    assert at(d) == (24, 19)


def test_unknown_port_and_unconnected_input():
    text = SYSTEM.replace("t = mix(a <- s0.I, b <- s1.I)", "t = mix(a <- s0.I, c <- s1.I)")
    d = find(text, "controller 'mix' has no input 'c' (known: a, b)")
    assert at(d) == (20, 36)
    d = find(text, "input 'b' of instance 't' (controller 'mix') is not connected")
    assert at(d) == (20, 17) and "b <- SIGNAL" in d.hint


def test_unknown_signals():
    text = SYSTEM.replace("(d <- x1)", "(d <- xx1)").replace("b <- s1.I", "b <- s2.I").replace("t.m", "t.n")
    d = find(text, "unknown system input 'xx1' in system 's' (known: x0, x1)")
    assert at(d) == (19, 59) and "did you mean" in d.hint
    d = find(text, "unknown instance 's2' in system 's' (known: s0, s1, t)")
    assert at(d) == (20, 41)
    d = find(text, "controller 'mix' of instance 't' has no output 'n' (known: m)")
    assert at(d) == (21, 19)
    assert at(find(text, "system input 'x1' of 's' is not used", "warning")) == (18, 15)


def test_wiring_cycle_lists_the_cycle():
    text = SYSTEM.replace("s1 = sensor(d <- x1)", "s1 = mix(a <- t.m, b <- s0.I)").replace("x0, x1", "x0")
    d = find(text, "wiring cycle in system 's': s1 -> t -> s1")
    assert at(d) == (19, 51) and d.code == "cycle"


def test_reading_from_a_later_layer():
    text = SYSTEM.replace("s1 = sensor(d <- x1)", "s1 = mix(a <- t.m, b <- s0.I)").replace("x0, x1", "x0")
    d = find(text, "instance 's1' in layer 'sensors' reads 't.m' from the later layer 'top'")
    assert at(d) == (19, 51)


def test_mismatched_ranges_are_warnings():
    text = SYSTEM.replace("x0, x1 in [0, 100]", "x0, x1 in [0, 200]").replace("a <- s0.I", "a <- 0.5")
    text = text.replace("output I in [0, 1]", "output I in [0, 2]")
    d = find(
        text, "signal 'x0' in [0, 200] does not fit input 'd' of controller 'sensor' in [0, 100]", "warning"
    )
    assert at(d) == (19, 33)
    d = find(text, "signal 's1.I' in [0, 2] does not fit input 'b' of controller 'mix' in [0, 1]", "warning")
    assert at(d) == (20, 35)
    bad = text.replace("a <- 0.5", "a <- -3")
    d = find(bad, "constant -3 lies outside the universe of input 'a' of controller 'mix'", "warning")
    assert at(d) == (20, 25)


def test_names_from_used_documents_are_visible(tmp_path):
    (tmp_path / "lib.rules").write_text(SENSOR_AND_MIX)
    main = tmp_path / "main.rules"
    main.write_text(
        'use "lib.rules"\n' + SYSTEM[len(SENSOR_AND_MIX) :].replace("sensor(d <- x1)", "sensr(d <- x1)")
    )
    from fuzzyrules.loader import read

    found = [d for d in read(main).diagnostics if d.severity != "note"]
    assert len(found) == 1 and "unknown controller 'sensr'" in found[0].message
    assert "did you mean 'sensor'" in found[0].hint and found[0].span.path == str(main)


# ---------------------------------------------------------------- robustness


def test_check_never_raises_on_unvalidated_nodes():
    bad_shape = mt.Triangle.model_construct(a=5.0, b=1.0, c=0.0)
    term = mt.Term.model_construct(name="t", shape=bad_shape, fou=mt.SigmaFou(lo=1, hi=2))
    var = Variable.model_construct(name="x", role="input", lo=3.0, hi=1.0, terms=(term,))
    ctrl = Controller.model_construct(name="c", inputs=(var,), outputs=(), body=())
    result = check(Document(path="t.rules", controllers=(ctrl,)))
    assert all(d.code != "internal" for d in result)
    assert check(Document(path="t.rules")) == []
