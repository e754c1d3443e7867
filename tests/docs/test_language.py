"""docs/language.md: its examples parse and check as it says, and it covers the whole grammar.

Every `rules` block is a whole file. One followed by a `diagnostics` block gives at least the listed
diagnostics (`LINE:COLUMN: SEVERITY: MESSAGE`); any other checks with no error and no warning. Together
the clean examples use every rule of grammar.lark, and the text names every keyword, shape and setting
value of the language.
"""

from __future__ import annotations

import re

import pytest

import fuzzyrules
from fuzzyrules.dsl.parser import parser
from fuzzyrules.editor.completion import grammar_keywords
from fuzzyrules.model.controller import DEFUZZIFIERS, REDUCERS, S_NORMS, T_NORMS
from fuzzyrules.model.rules import ACTIVATIONS, COMPARISONS, HEDGES
from fuzzyrules.model.terms import MEMBERSHIP_SHAPES, VALUE_TERMS, positional_params

from ..conftest import ROOT

DOC = (ROOT / "docs" / "language.md").read_text(encoding="utf-8")
BLOCKS = re.findall(r"^```(\w+)\n(.*?)^```", DOC, re.S | re.M)
EXAMPLES = [(body, BLOCKS[i + 1][1] if i + 1 < len(BLOCKS) and BLOCKS[i + 1][0] == "diagnostics" else None)
            for i, (kind, body) in enumerate(BLOCKS) if kind == "rules"]
CLEAN = [body for body, expected in EXAMPLES if expected is None]
BAD = [(body, expected) for body, expected in EXAMPLES if expected is not None]


def _read(body: str, folder):
    """`body` checked as a file of `folder`, beside the page's first example saved as warmth.rules."""
    (folder / "warmth.rules").write_text(CLEAN[0], encoding="utf-8")
    return fuzzyrules.read_text(body, str(folder / "example.rules"))


def _lines(loaded, folder) -> set[str]:
    return {f"{d.span.line}:{d.span.column}: {d.severity}: {d.message.replace(str(folder) + '/', '')}"
            for d in loaded.diagnostics if d.span is not None}


def test_there_are_examples_of_both_kinds():
    assert len(CLEAN) >= 10 and len(BAD) >= 14


@pytest.mark.parametrize("body", CLEAN, ids=[b.split("\n")[0][:40] for b in CLEAN])
def test_a_clean_example_checks_with_no_error_or_warning(body, tmp_path):
    problems = [d for d in _read(body, tmp_path).diagnostics if d.severity in ("error", "warning")]
    assert problems == []


@pytest.mark.parametrize(("body", "expected"), BAD, ids=[b.split("\n")[0][:40] for b, _ in BAD])
def test_each_listed_diagnostic_occurs_for_its_example(body, expected, tmp_path):
    got = _lines(_read(body, tmp_path), tmp_path)
    for line in expected.strip().split("\n"):
        assert line in got, f"{line!r} not among {sorted(got)}"


def _rule_names(tree) -> set[str]:
    names = {tree.data}
    for child in tree.children:
        if hasattr(child, "data"):
            names |= _rule_names(child)
    return names


def test_the_clean_examples_use_every_rule_of_the_grammar():
    lark = parser()
    # Every rule of the grammar under the name it leaves in a tree (its alias, or its own name unless it is
    # inlined: `?rule` with one child leaves no node). TABLE_BODY, the raw table, is checked by its rule.
    wanted = {str(r.alias or r.origin.name) for r in lark.rules
              if (r.alias or not r.options.expand1) and not r.origin.name.startswith("_")} - {"start"}
    used = set().union(*(_rule_names(lark.parse(body)) for body in CLEAN))
    missing = sorted(wanted - used)
    assert missing == [], missing


def _words_in_doc() -> set[str]:
    code = " ".join(re.findall(r"`([^`\n]+)`", DOC)) + " ".join(body for _, body in BLOCKS)
    return set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", code))


def test_every_keyword_and_setting_value_is_in_the_reference():
    values = {*T_NORMS, *S_NORMS, *DEFUZZIFIERS, *REDUCERS, *ACTIVATIONS, *COMPARISONS, *HEDGES,
              "midpoint", "inclusive", "left", "clamp", "extrapolate", "previous", "range", "pi", "e", "inf"}
    assert sorted((grammar_keywords() | values) - _words_in_doc()) == []


def test_the_shape_table_lists_every_shape_with_its_parameters():
    rows = dict(re.findall(r"^\| `(\w+)` \| ([^|]+) \|", DOC, re.M))
    for name, cls in MEMBERSHIP_SHAPES.items():
        if name != "discrete":
            assert rows[name].strip() == ", ".join(positional_params(cls)), name
    assert {"discrete", *VALUE_TERMS} <= set(rows)
