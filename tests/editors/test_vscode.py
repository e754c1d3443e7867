"""The VS Code extension's files: a well-formed manifest and TextMate grammar whose keywords and shape names
are the language's (read from grammar.lark and the model), and a highlighting that scopes a real file."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from fuzzyrules.editor.completion import grammar_keywords
from fuzzyrules.model.terms import MEMBERSHIP_SHAPES, VALUE_TERMS

from ..conftest import ROOT

VSCODE = ROOT / "editors" / "vscode"
GRAMMAR = json.loads((VSCODE / "syntaxes" / "rules.tmLanguage.json").read_text(encoding="utf-8"))
MANIFEST = json.loads((VSCODE / "package.json").read_text(encoding="utf-8"))
RULE_KEYS = {"name", "match", "captures", "patterns", "include", "begin", "end", "beginCaptures", "endCaptures"}


def _rules(node: dict):
    """Every rule of the grammar (top-level patterns, the repository and nested patterns)."""
    for rule in [*node.get("patterns", ()), *node.get("repository", {}).values()]:
        yield rule
        yield from _rules(rule)


def _flat(rules: list[dict]) -> list[dict]:
    """The match rules in the order a TextMate engine tries them (includes expanded)."""
    out = []
    for rule in rules:
        if "include" in rule:
            out += _flat([GRAMMAR["repository"][rule["include"][1:]]])
        elif "patterns" in rule:
            out += _flat(rule["patterns"])
        else:
            out.append(rule)
    return out


def test_the_manifest_wires_language_grammar_configuration_and_client():
    (language,) = MANIFEST["contributes"]["languages"]
    (grammar,) = MANIFEST["contributes"]["grammars"]
    assert language["extensions"] == [".rules"] and grammar["language"] == language["id"]
    assert grammar["scopeName"] == GRAMMAR["scopeName"] == "source.fuzzyrules"
    for relative in (grammar["path"], language["configuration"], MANIFEST["main"]):
        assert (VSCODE / relative).is_file(), relative
    json.loads((VSCODE / language["configuration"]).read_text(encoding="utf-8"))
    assert MANIFEST["contributes"]["configuration"]["properties"]["fuzzyrules.server.command"]["default"] == \
        ["fuzzy", "lsp"]
    client = (VSCODE / MANIFEST["main"]).read_text(encoding="utf-8")
    assert "vscode-languageclient/node" in client and "vscode-languageclient" in MANIFEST["dependencies"]
    assert "TransportKind.stdio" in client and "server.command" in client


def test_the_configured_server_command_exists():
    from fuzzyrules_cli.main import app

    assert "lsp" in {c.name or c.callback.__name__ for c in app.registered_commands}


def test_every_rule_is_well_formed_and_every_include_resolves():
    rules = list(_rules(GRAMMAR))
    assert rules
    for rule in rules:
        assert set(rule) <= RULE_KEYS, rule
        assert sum(k in rule for k in ("match", "include", "patterns", "begin")) == 1, rule
        if "include" in rule:
            assert rule["include"].startswith("#") and rule["include"][1:] in GRAMMAR["repository"]
        if "match" in rule:
            compiled = re.compile(rule["match"])  # these regexes are in the subset Python and Oniguruma share
            assert compiled.groups >= max(map(int, rule.get("captures", {"0": 0})))
        names = [rule.get("name", "")] + [c["name"] for c in rule.get("captures", {}).values()]
        assert all(n.endswith(".fuzzyrules") for n in names if n), names


def test_the_keywords_are_the_grammars():
    """Every keyword-scoped alternation or literal group, against the quoted words of grammar.lark."""
    words = set()
    for rule in _rules(GRAMMAR):
        scoped = [rule.get("name", "")] + [c["name"] for c in rule.get("captures", {}).values()]
        if "match" in rule and any(s.startswith(("keyword", "storage.modifier")) for s in scoped):
            for group in re.findall(r"\((?:\?:)?([a-z]+(?:\|[a-z]+)*)\)", rule["match"]):
                words.update(group.split("|"))
    assert words == set(grammar_keywords())


def test_the_shape_names_are_the_models():
    (alternatives,) = re.findall(r"\(\?:([a-z0-9_|]+)\)", GRAMMAR["repository"]["shape"]["match"])
    assert alternatives.split("|") == [*MEMBERSHIP_SHAPES, *VALUE_TERMS]


def _scopes(line: str) -> dict[str, str]:
    """token -> scope as a TextMate engine would give it: at each position the rule matching leftmost (the
    first such in order) wins, then scanning goes on after its match."""
    rules = [(re.compile(r["match"]), r) for r in _flat(GRAMMAR["patterns"])]
    out, pos = {}, 0
    while True:
        found = [(m.start(), i, m, r) for i, (rx, r) in enumerate(rules) if (m := rx.search(line, pos))]
        found = [f for f in found if f[2].end() > f[2].start()]
        if not found:
            return out
        _, _, m, rule = min(found, key=lambda f: (f[0], f[1]))
        if "captures" in rule:
            for k, capture in rule["captures"].items():
                out[m.group(int(k))] = capture["name"]
        else:
            out[m.group(0)] = rule["name"]
        pos = m.end()


@pytest.mark.parametrize(("line", "token", "scope"), [
    ("controller tipper {", "tipper", "entity.name.type.fuzzyrules"),
    ("    input service in [0, 10] {", "input", "keyword.other.declaration.fuzzyrules"),
    ("        poor = gaussian(0, 1.5)  # low", "gaussian", "support.function.shape.fuzzyrules"),
    ("        poor = gaussian(0, 1.5)  # low", "1.5", "constant.numeric.fuzzyrules"),
    ("        poor = gaussian(0, 1.5)  # low", "# low", "comment.line.number-sign.fuzzyrules"),
    ("        if x is very poor then tip is cheap", "very", "storage.modifier.hedge.fuzzyrules"),
    ("        if x is very poor then tip is cheap", "then", "keyword.control.fuzzyrules"),
    ("    table error x rate -> turn {", "x", "keyword.operator.cross.fuzzyrules"),
    ("    table error x rate -> turn {", "error", "variable.other.fuzzyrules"),
    ('use "attraction.rules"', '"attraction.rules"', "string.quoted.double.fuzzyrules"),
    ("    layer l { c = k(a <- s.y) }", "<-", "keyword.operator.fuzzyrules"),
])
def test_highlighting_scopes(line, token, scope):
    assert _scopes(line)[token] == scope


def test_a_variable_called_x_is_not_a_keyword():
    assert "x" not in _scopes("        if x is poor then y is z")
