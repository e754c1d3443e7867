"""The grammar and the syntax-error translation: positions are asserted explicitly."""

from __future__ import annotations

import pytest

from fuzzyrules.dsl.parser import parse_text
from fuzzyrules.dsl.syntax_examples import SYNTAX_EXAMPLES
from fuzzyrules.errors import DslSyntaxError

MINIMAL = """\
controller c {
    input x in [0, 1] { A = triangle(0, 0, 1) }
    output y in [0, 1] { B = 1 }
    rules { if x is A then y is B }
}
"""


def syntax_error(text: str):
    with pytest.raises(DslSyntaxError) as info:
        parse_text(text, "t.rules")
    (diagnostic,) = info.value.diagnostics
    return diagnostic


def test_minimal_file_parses_with_positions():
    tree = parse_text(MINIMAL, "t.rules")
    controller = tree.children[0]
    assert controller.data == "controller"
    assert (controller.meta.line, controller.meta.column) == (1, 1)
    input_decl = controller.children[1]
    assert input_decl.data == "input_decl"
    assert (input_decl.meta.line, input_decl.meta.column) == (2, 5)


def test_empty_file_and_comment_only_file_parse():
    assert parse_text("", "t.rules").children == []
    assert parse_text("# nothing here\n\n   # still nothing\n", "t.rules").children == []


@pytest.mark.parametrize(
    "text,                                                              line, column, needle",
    [
        ("controller c {\n    input x in [0, 1] { A triangle(0, 1, 2) }\n}", 2,     27,     "'NAME = shape(parameters)'"),
        ("controller c {\n  rules { if a is b c is d }\n}",                  2,     21,     "needs 'then'"),
        ("controller c {\n  rules { if a is b then c d }\n}",                2,     28,     "'OUTPUT is TERM'"),
        ("controller c {\n  input x { }\n}",                                 2,     11,     "needs its universe"),
        ("controller c {\n  input x in [0, 1] {",                            2,     22,     "'}' is missing"),
        ("input x in [0, 1]",                                                1,     1,      "'controller NAME"),
        ("system s {\n  layer l { a = c(x = y) }\n}",                        2,     21,     "'PORT <- SIGNAL'"),
    ],
)
def test_syntax_errors_are_located_and_friendly(text, line, column, needle):
    d = syntax_error(text)
    assert (d.span.line, d.span.column) == (line, column), d
    assert needle in d.message
    assert d.span.path == "t.rules"
    assert d.severity == "error"


def test_unlabelled_syntax_error_lists_what_was_expected():
    d = syntax_error("controller c { and product product }")
    assert d.message.startswith("syntax error: unexpected 'product'")
    assert (d.span.line, d.span.column) == (1, 28)


def test_unexpected_character_is_reported_at_its_column():
    d = syntax_error("controller c { input x in [0, 1] { A = triangle(0, 1, 2) $ } }")
    assert "'$'" in d.message
    assert (d.span.line, d.span.column) == (1, 58)


@pytest.mark.parametrize("label", sorted(SYNTAX_EXAMPLES))
def test_every_friendly_label_matches_its_own_examples(label):
    for example in SYNTAX_EXAMPLES[label]:
        assert syntax_error(example).message == f"syntax error: {label}", example


@pytest.mark.parametrize(
    "name",
    ["x", "rule", "error", "no", "lower", "upper", "sigma", "mean", "width", "scale", "fires", "when_"],
)
def test_contextual_keywords_remain_usable_as_names(name):
    text = f"controller c {{ input {name} in [0, 1] {{ A = triangle(0, 0, 1) }} output y in [0, 1] {{ B = 1 }}" \
           f" rules {{ if {name} is A then y is B }} }}"
    parse_text(text, "t.rules")
