"""Completion contexts, each on a buffer whose last parse is `PAIR` (what the server keeps while typing)."""

import pytest

from fuzzyrules.editor.completion import complete, grammar_keywords
from fuzzyrules.editor.service import analyze
from tests.editor.test_service import PAIR, SENSOR, TEXT


def labels(text, line, prefix, document):
    """The labels proposed with the cursor after `prefix`, typed as line `line` of `text`."""
    lines = text.split("\n")
    lines[line] = prefix
    return [c.label for c in complete("\n".join(lines), line, len(prefix), document)]


@pytest.fixture(scope="module")
def fan():
    return analyze(TEXT, "fan.rules").document


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    folder = tmp_path_factory.mktemp("pair")
    (folder / "sensor.rules").write_text(SENSOR)
    return analyze(PAIR, str(folder / "pair.rules")).document


def test_terms_of_the_variable_after_is_then_hedges(fan):
    assert labels(TEXT, 10, "        if temp is ", fan)[:2] == ["cold", "hot"]
    assert labels(TEXT, 10, "        if temp is very h", fan)[:2] == ["cold", "hot"]
    assert labels(TEXT, 10, "        if temp is cold then speed is ", fan)[:2] == ["slow", "fast"]
    assert "very" in labels(TEXT, 10, "        if temp is ", fan)


def test_variables_after_if_and_then(fan):
    assert labels(TEXT, 10, "        if ", fan) == ["temp", "speed"]  # an output too: chained outputs
    assert labels(TEXT, 10, "        if temp is cold and (", fan) == ["temp", "speed"]
    assert labels(TEXT, 10, "        if temp is cold then ", fan) == ["speed"]


def test_shapes_after_a_term_name_with_snippets(fan):
    proposals = complete(TEXT.replace("cold = triangle(0, 10, 20)", "warm = "), 2, len("        warm = "), fan)
    by_label = {c.label: c for c in proposals}
    assert by_label["triangle"].snippet == "triangle(${1:a}, ${2:b}, ${3:c})"
    assert by_label["gaussian"].detail == "gaussian(mean, sigma)"
    assert {"linear", "formula", "discrete", "sigmoid"} <= set(by_label)


def test_operators_after_a_setting_keyword(fan):
    assert labels(TEXT, 1, "    defuzzify ", fan)[:3] == ["cos", "centroid", "bisector"]
    assert "product" in labels(TEXT, 1, "    and ", fan) and "probor" in labels(TEXT, 1, "    or ", fan)
    assert "km" in labels(TEXT, 1, "    reduce ", fan)


def test_keywords_by_place(fan):
    assert labels(TEXT, 14, "c", fan) == ["controller", "system", "use"]
    assert {"input", "output", "rules", "table"} <= set(labels(TEXT, 5, "    ", fan))
    assert labels(TEXT, 10, "        ", fan) == ["if"]
    assert labels(TEXT, 10, "        # if temp is ", fan) == []  # a comment


def test_table_cells_complete_by_column(pair):
    assert labels(PAIR, 7, "              l", pair) == ["low", "high"]        # header: b's terms
    assert labels(PAIR, 8, "        h", pair) == ["low", "high"]              # row label: a's terms
    assert labels(PAIR, 8, "        low   ", pair) == ["left", "none", "right"]  # first output, turn
    assert labels(PAIR, 8, "        low   none / ", pair) == ["no", "yes"]   # second output, go


def test_system_wiring(pair):
    assert labels(PAIR, 15, "    layer decision { d = ", pair) == ["both", "sensor"]
    assert labels(PAIR, 15, "    layer decision { c = both(a <- ", pair) == ["ir", "s.danger", "c.turn", "c.go"]
    assert labels(PAIR, 16, "    output turn <- c.", pair) == ["turn", "go"]
    assert labels(PAIR, 15, "    layer decision { c = both(a <- s.danger, ", pair) == ["a", "b"]


def test_the_grammar_keywords_are_read_from_the_grammar():
    words = grammar_keywords()
    assert {"controller", "system", "use", "if", "then", "is", "table", "where", "fou", "layer"} <= words
    assert {"and", "defuzzify", "activation", "very", "any"} <= words  # keyword terminals' alternatives
    assert "NAME" not in words and "triangle" not in words


def test_a_buffer_that_never_parsed_still_gets_shapes_and_keywords():
    text = "controller c {\n    input x in [0, 1] {\n        a = \n"
    assert "triangle" in [c.label for c in complete(text, 2, len("        a = "), None)]
    assert "input" in [c.label for c in complete(text + "    \n", 3, 4, None)]
    assert [c.label for c in complete("", 0, 0, None)] == ["controller", "system", "use"]
