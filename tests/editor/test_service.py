"""The editor functions on small buffers, positions worked out by hand (0-based, as LSP counts)."""

from fuzzyrules.editor.service import Range, analyze, definition, formatted, hover, whole

TEXT = """\
controller fan {
    input temp in [0, 40] degC {
        cold = triangle(0, 10, 20)
        hot  = gaussian(30, 5)
    }
    output speed in [0, 100] % {
        slow = 20
        fast = 80
    }
    rules {
        if temp is cold then speed is slow
        if temp is hot then speed is fast
    }
}
"""


def test_a_clean_file_has_no_diagnostics_and_indexes_its_names():
    a = analyze(TEXT, "fan.rules")
    assert a.diagnostics == []
    names = [(o.span.line, o.target.kind, o.target.name) for o in a.occurrences]
    assert (11, "term", "cold") in names and (11, "output", "speed") in names and (1, "controller", "fan") in names


def test_hover_on_a_term_gives_its_shape_parameters_and_universe():
    a = analyze(TEXT, "fan.rules")
    rng, text = hover(a, 11, 20)  # `hot` in `if temp is hot`
    assert rng == Range(11, 19, 11, 22)
    assert "`hot` of input `temp` in [0, 40] degC" in text
    assert "gaussian(30, 5)" in text and "mean = 30, sigma = 5" in text


def test_hover_on_a_variable_lists_its_terms():
    _, text = hover(analyze(TEXT, "fan.rules"), 1, 12)
    assert "**input** `temp` in [0, 40] degC" in text
    assert "- `cold` = `triangle(0, 10, 20)`" in text and "- `hot` = `gaussian(30, 5)`" in text


def test_a_cursor_just_after_a_name_still_finds_it_and_blank_space_finds_nothing():
    a = analyze(TEXT, "fan.rules")
    assert hover(a, 10, 22)[0] == Range(10, 19, 10, 23)  # right after `cold`
    assert hover(a, 10, 0) is None


def test_definition_of_terms_and_variables():
    a = analyze(TEXT, "fan.rules")
    assert definition(a, 10, 20) == ("fan.rules", Range(2, 8, 2, 12))    # cold -> its declaration
    assert definition(a, 11, 37) == ("fan.rules", Range(7, 8, 7, 12))    # fast -> the output's term
    assert definition(a, 11, 29) == ("fan.rules", Range(5, 11, 5, 16))   # speed -> the output


def test_diagnostics_carry_range_severity_and_hint():
    a = analyze(TEXT.replace("temp is cold", "temp is cld"), "fan.rules")
    (d,) = [d for d in a.diagnostics if d.severity == "error"]
    assert d.range == Range(10, 19, 10, 22)
    assert "cld" in d.message and "hint: did you mean 'cold'?" in d.message
    assert d.related[0].message == "hint: did you mean 'cold'?"


def test_a_syntax_error_is_one_located_diagnostic_and_no_index():
    a = analyze("controller c {\n    input x [0, 1] { }\n}\n", "c.rules")
    assert a.document is None and a.occurrences == []
    (d,) = a.diagnostics
    assert d.severity == "error" and d.range.line == 1 and "universe" in d.message


SENSOR = """\
controller sensor {
    input d in [0, 1] { near = ramp(1, 0)  far = ramp(0, 1) }
    output danger in [0, 1] { low = 0.1  high = 0.9 }
    rules {
        if d is near then danger is high
        if d is far then danger is low
    }
}
"""
PAIR = """\
use "sensor.rules"
controller both {
    input a in [0, 1] { low = ramp(1, 0)  high = ramp(0, 1) }
    input b in [0, 1] { low = ramp(1, 0)  high = ramp(0, 1) }
    output turn in [-1, 1] { left = -1  none = 0  right = 1 }
    output go in [0, 1] { no = 0  yes = 1 }
    table a x b -> turn / go {
              low         high
        low   none / yes  left/no
        high  right / no  none / yes
    }
}
system pair {
    input ir in [0, 1]
    layer sensors { s = sensor(d <- ir) }
    layer decision { c = both(a <- s.danger, b <- ir) }
    output turn <- c.turn
}
"""


def _at(text: str, line: int, fragment: str, offset: int = 0) -> tuple[int, int]:
    """The 0-based position of `fragment` (plus `offset`) on line `line` of `text`."""
    return line, text.split("\n")[line].index(fragment) + offset


def _def(text: str, line: int, fragment: str, width: int) -> Range:
    line, character = _at(text, line, fragment)
    return Range(line, character, line, character + width)


def test_definitions_across_a_used_file_and_in_tables_and_wiring(tmp_path):
    (tmp_path / "sensor.rules").write_text(SENSOR)
    path = str(tmp_path / "pair.rules")
    a = analyze(PAIR, path)
    assert [d for d in a.diagnostics if d.severity == "error"] == []
    sensor = str(tmp_path / "sensor.rules")
    assert definition(a, *_at(PAIR, 0, '"sensor')) == (sensor, Range(0, 0, 0, 0))       # the `use`d file
    assert definition(a, *_at(PAIR, 14, "sensor(")) == (sensor, Range(0, 11, 0, 17))     # its controller
    assert definition(a, *_at(PAIR, 14, "ir)")) == (path, _def(PAIR, 13, "ir", 2))       # <- ir: system input
    assert definition(a, *_at(PAIR, 15, "s.danger")) == (path, _def(PAIR, 14, "s =", 1))  # the instance s
    assert definition(a, *_at(PAIR, 15, "danger")) == (sensor, _def(SENSOR, 2, "danger", 6))  # its output
    assert definition(a, *_at(PAIR, 9, "/ no", 2)) == (path, _def(PAIR, 5, "no", 2))     # `right / no`: go's
    assert definition(a, *_at(PAIR, 8, "/no", 1)) == (path, _def(PAIR, 5, "no", 2))      # `left/no`
    assert definition(a, *_at(PAIR, 8, "none")) == (path, _def(PAIR, 4, "none", 4))      # turn's term
    assert definition(a, *_at(PAIR, 7, "high")) == (path, _def(PAIR, 3, "high", 4))      # header: b's term
    assert definition(a, *_at(PAIR, 9, "high")) == (path, _def(PAIR, 2, "high", 4))      # row label: a's term
    assert definition(a, *_at(PAIR, 16, "turn", 10)) == (path, _def(PAIR, 4, "turn", 4))  # c.turn: both's


def test_problems_of_a_used_file_show_at_the_top_located_in_their_file(tmp_path):
    (tmp_path / "sensor.rules").write_text(SENSOR.replace("danger is high", "danger is hihg"))
    a = analyze(PAIR, str(tmp_path / "pair.rules"))
    (d,) = [d for d in a.diagnostics if d.severity == "error"]
    assert d.range == Range(0, 0, 0, 0) and d.message.startswith(f"{tmp_path / 'sensor.rules'}:5:")
    assert d.related[0].path == str(tmp_path / "sensor.rules") and d.related[0].range.line == 4


def test_formatting_is_fmt_and_a_broken_buffer_is_left_alone():
    messy = "controller c {\n  input x in [0,1] {a=ramp(0,1)}\n  output y in [0, 1] { b = 1 }\n" \
            "  rules { if x is a then y is b }\n}\n"
    assert formatted(messy, "c.rules") == (
        "controller c {\n    input x in [0, 1] {\n        a = ramp(0, 1)\n    }\n"
        "    output y in [0, 1] {\n        b = 1\n    }\n"
        "    rules {\n        if x is a then y is b\n    }\n}\n")
    assert formatted("controller c {", "c.rules") is None
    assert whole("a\nbc\n") == Range(0, 0, 2, 0) and whole("a\nbc") == Range(0, 0, 1, 2)
