"""MATLAB `.fis` import and export: every conformance file, hand-written errors, and tipper by hand.

The conformance files are GPL / LGPL: they are read from `../shared/conformance` at test time, never
copied here.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import fuzzyrules
from fuzzyrules.errors import ModelError
from fuzzyrules.interop.fis import read_fis, write_fis

CONFORMANCE = Path(__file__).parents[2] / ".." / "shared" / "conformance"
FILES = sorted((CONFORMANCE / "matlab-fis").rglob("*.fis")) if CONFORMANCE.is_dir() else []
REFUSED: dict[str, str] = {}  # file -> why its import must fail
needs_data = pytest.mark.skipif(not FILES, reason=f"conformance data not found at {CONFORMANCE}")


def _errors(diagnostics) -> list[str]:
    return [f"{d.span}: {d.message}" for d in diagnostics if d.severity == "error"]


def _params(path: Path):
    if path.name in REFUSED:
        return pytest.param(path, marks=pytest.mark.xfail(reason=REFUSED[path.name], strict=True), id=path.name)
    return pytest.param(path, id=path.name)


@needs_data
@pytest.mark.parametrize("path", [_params(p) for p in FILES] or [None])
def test_conformance_file_imports_checks_and_round_trips(path: Path) -> None:
    document, diagnostics = read_fis(path.read_text(), str(path))
    assert _errors(diagnostics) == []
    assert document is not None
    from fuzzyrules.interop.emit import emit_document

    loaded = fuzzyrules.read_text(emit_document(document, path.name), f"{path.stem}.rules")
    assert _errors(loaded.diagnostics) == []
    again, problems = read_fis(write_fis(document), str(path))
    assert _errors(problems) == []
    assert again.model_dump() == document.model_dump()


@needs_data
def test_tipper_matches_the_hand_derived_model() -> None:
    path = CONFORMANCE / "matlab-fis" / "mamdani" / "matlab" / "tipper.fis"
    document, _ = read_fis(path.read_text(), str(path))
    c = document.controllers[0]
    assert (c.settings.t_norm, c.settings.s_norm, c.settings.implication, c.settings.aggregation) == (
        "min", "max", "min", "max")
    assert (c.settings.defuzzifier, c.settings.resolution, c.settings.sampling) == ("centroid", 101, "inclusive")
    assert [(t.name, t.shape.mean, t.shape.sigma) for t in c.inputs[0].terms] == [
        ("poor", 0, 1.5), ("good", 5, 1.5), ("excellent", 10, 1.5)]
    assert [(t.name, t.shape.a, t.shape.b, t.shape.c, t.shape.d) for t in c.inputs[1].terms] == [
        ("rancid", 0, 0, 1, 3), ("delicious", 7, 9, 10, 10)]
    assert [(t.name, t.shape.a, t.shape.b, t.shape.c) for t in c.outputs[0].terms] == [
        ("cheap", 0, 5, 10), ("average", 10, 15, 20), ("generous", 20, 25, 30)]
    assert (c.outputs[0].lo, c.outputs[0].hi, c.no_fire.value("tip")) == (0, 30, 15)
    # The same model as the hand translation in tests/cases (apart from the no-fire policy it leaves out).
    hand = fuzzyrules.load(Path(__file__).parents[1] / "cases" / "tipper.rules").controllers[0]
    assert [r.model_dump() for r in c.rules()] == [r.model_dump() for r in hand.rules()]
    assert [v.model_dump() for v in c.inputs] == [v.model_dump() for v in hand.inputs]


@needs_data
def test_sugeno_linear_hedges_and_renames() -> None:
    path = CONFORMANCE / "matlab-fis" / "mamdani" / "octave" / "investment_portfolio.fis"
    document, diagnostics = read_fis(path.read_text(), str(path))
    rule = document.controllers[0].rules()[2]
    assert [(p.variable.name, p.hedges) for p in rule.propositions()] == [
        ("Age", ("not", "extremely")), ("Risk_Tolerance", ("not", "extremely"))]
    assert rule.weight == 0.5
    assert any(d.code == "import-rename" and d.span.line == 46 for d in diagnostics)
    path = CONFORMANCE / "matlab-fis" / "takagi-sugeno" / "matlab" / "juggler.fis"
    document, diagnostics = read_fis(path.read_text(), str(path))
    out = document.controllers[0].outputs[0]
    assert out.term_names[:3] == ("out1mf", "out1mf_2", "out1mf_3")
    linear = out.terms[0].shape
    assert (linear.kind, [c.variable.name for c in linear.coefficients]) == ("linear", ["xHit", "projectAngle"])


SYSTEM = """[System]
Name='t'
Type='mamdani'
NumInputs=1
NumOutputs=1
NumRules=1
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='x'
Range=[0 1]
NumMFs=2
MF1='lo':'trimf',[0 0 1]
MF2='hi':'trimf',[0 1 1]

[Output1]
Name='y'
Range=[0 1]
NumMFs=1
MF1='a':'trimf',[0 0.5 1]

[Rules]
1, 1 (1) : 1
"""


def _fis(replace: str, by: str) -> str:
    assert replace in SYSTEM
    return SYSTEM.replace(replace, by)


@pytest.mark.parametrize("text, line, column, words", [
    (_fis("'trimf',[0 0 1]", "'trimff',[0 0 1]"), 17, 10, "unknown membership function 'trimff'"),
    (_fis("'trimf',[0 0 1]", "'trimf',[0 1]"), 17, 10, "trimf needs 3 parameters"),
    (_fis("'trimf',[0 0 1]", "'trimf',[1 0 0]"), 17, 10, "must satisfy a <= b <= c"),
    (_fis("'trimf',[0 0 1]", "'trimf',[0 x 1]"), 17, 21, "expected a number"),
    (_fis("AndMethod='min'", "AndMethod='minimum'"), 7, 11, "unknown AndMethod 'minimum'"),
    (_fis("Type='mamdani'", "Type='tsk'"), 3, 6, "unknown Type"),
    (_fis("Range=[0 1]\nNumMFs=2", "Range=[1 0]\nNumMFs=2"), 15, 7, "Range of 'x' is empty"),
    (_fis("Range=[0 1]\nNumMFs=2", "Range=[0]\nNumMFs=2"), 15, 7, "Range needs 2 numbers"),
    (_fis("1, 1 (1) : 1", "3, 1 (1) : 1"), 27, 1, "no term 3 in input 'x'"),
    (_fis("1, 1 (1) : 1", "1 1, 1 (1) : 1"), 27, 1, "rule gives 2 input term number(s)"),
    (_fis("1, 1 (1) : 1", "1, 1 (1) : 3"), 27, 12, "connective must be 1 (AND) or 2 (OR)"),
    (_fis("1, 1 (1) : 1", "1, 1 (2) : 1"), 27, 7, "weight must lie in [0, 1]"),
    (_fis("1, 1 (1) : 1", "1, -1 (1) : 1"), 27, 4, "negated consequent"),
    (_fis("1, 1 (1) : 1", "1 1 1"), 27, 1, "cannot read this rule"),
    (_fis("NumMFs=1\n", "NumMFs=1\nthis is not a key\n"), 24, 1, "cannot read this line"),
    (_fis("MF1='a':'trimf',[0 0.5 1]", "MF1='a':'constant',[0.5]"), 24, 9, "Sugeno output function"),
    ("Name='x'\n", 1, 1, "text before the [System] section"),
])
def test_errors_are_located(text: str, line: int, column: int, words: str) -> None:
    document, diagnostics = read_fis(text, "t.fis")
    assert document is None
    hits = [d for d in diagnostics if d.severity == "error" and words in d.message]
    assert hits, [d.message for d in diagnostics]
    assert (hits[0].span.line, hits[0].span.column) == (line, column)


def test_every_error_is_reported_at_once() -> None:
    text = _fis("'trimf',[0 0 1]", "'trimff',[0 0 1]").replace("AndMethod='min'", "AndMethod='minimum'")
    _, diagnostics = read_fis(text, "t.fis")
    assert len(_errors(diagnostics)) == 2


def test_sugeno_defaults_and_note() -> None:
    text = (_fis("Type='mamdani'", "Type='sugeno'").replace("DefuzzMethod='centroid'", "DefuzzMethod='wtaver'")
            .replace("MF1='a':'trimf',[0 0.5 1]", "MF1='a':'linear',[2 1]"))
    document, diagnostics = read_fis(text, "t.fis")
    c = document.controllers[0]
    assert (c.settings.defuzzifier, c.settings.aggregation) == ("cos", None)
    assert c.outputs[0].terms[0].shape.constant == 1
    assert any(d.severity == "note" and "mean range value" in d.message for d in diagnostics)
    assert "'linear',[2 1]" in write_fis(document)


@pytest.mark.parametrize("rules, words", [
    ("defuzzify centroid\n input x in [0, 1] { a = spike(0.5, 1) }", "no membership function for spike"),
    ("input x in [0, 1] { a = triangle(0, 0.5, 1) }\n rules { if x is seldom a then y is b }", "hedge 'seldom'"),
    ("input x in [0, 1] { a = triangle(0, 0.5, 1) }\n rules { and product if x is a then y is b }",
     "rules block sets its own t-norm"),
    # no MATLAB or Octave name for the nilpotent minimum: these were an internal KeyError
    ("and nilpotent\n input x in [0, 1] { a = triangle(0, 0.5, 1) }", "and 'nilpotent' has no MATLAB name"),
    ("implication nilpotent\n input x in [0, 1] { a = triangle(0, 0.5, 1) }",
     "implication 'nilpotent' has no MATLAB name"),
])
def test_what_fis_cannot_say_is_refused(rules: str, words: str) -> None:
    text = ("controller c {\n defuzzify centroid(resolution: 101, sampling: inclusive)\n"
            " when no rule fires: y = 0.5\n" + rules.replace("defuzzify centroid\n", "") +
            "\n output y in [0, 1] { b = triangle(0, 0.5, 1) }\n" +
            (" rules { if x is a then y is b }\n" if "rules" not in rules else "") + "}")
    document = fuzzyrules.read_text(text, "c.rules", check=False).document
    with pytest.raises(ModelError) as caught:
        write_fis(document)
    assert any(words in d.message for d in caught.value.diagnostics), caught.value.diagnostics
