"""Tree -> model: values, expansions (ranges, tables, multi-output declarations) and spans."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from fuzzyrules import read_text
from fuzzyrules.model.rules import AndExpr, NotExpr, OrExpr, Proposition

ROOT = Path(__file__).resolve().parents[2]


def build(text: str):
    loaded = read_text(text, "t.rules", check=False)
    return loaded.document, loaded.diagnostics


def test_attraction_file_builds_the_paper_table():
    doc, diagnostics = build((ROOT / "rules" / "attraction.rules").read_text())
    assert diagnostics == []
    (c,) = doc.controllers
    assert c.input_names == ("d", "phi") and c.output_names == ("VR", "VL")
    phi = c.variable("phi")
    assert phi.lo == pytest.approx(-math.pi / 2) and phi.unit == "rad"
    assert phi.term("NM").shape.mean == pytest.approx(-math.pi / 3)
    assert (phi.term("Z").fou.lo, phi.term("Z").fou.hi) == (0.17, 0.27)
    assert c.variable("VR").unit == "mm/s"
    ns = c.variable("VL").term("NS")
    assert (ns.shape.value, ns.fou.lo, ns.fou.hi) == (-20, -23, -17)
    rules = c.rules()
    assert len(rules) == 35
    # row L, column PS: VR is VF, VL is F (5th cell of the 4th row)
    r = rules[3 * 7 + 4]
    assert [p.term.name for p in r.propositions()] == ["L", "PS"]
    assert [(a.variable.name, a.term.name) for a in r.consequents] == [("VR", "VF"), ("VL", "F")]
    assert (r.span.line, r.span.column) == (43, 47)


def test_spans_point_at_names():
    doc, _ = build("controller c {\n  input speed in [0, 1] {\n    slow = triangle(0, 0, 1)\n  }\n}\n")
    var = doc.controllers[0].inputs[0]
    assert (var.span.line, var.span.column, var.span.end_column) == (2, 9, 14)
    term = var.terms[0]
    assert (term.span.line, term.span.column) == (3, 5)
    assert (term.shape.span.line, term.shape.span.column) == (3, 12)


def test_expressions_and_hedges():
    doc, diagnostics = build("""controller c {
        input a in [0, 1] { X = triangle(0, 0, 1) }
        input b in [0, 1] { Y = triangle(0, 1, 1) }
        output y in [0, 1] { Z = 0.5 }
        rules { if a is very not X and not (b is Y or a is somewhat X) then y is Z with 0.25 }
    }""")
    assert diagnostics == []
    (rule,) = doc.controllers[0].rules()
    assert rule.weight == 0.25
    top = rule.antecedent
    assert isinstance(top, AndExpr)
    first, second = top.operands
    assert isinstance(first, Proposition) and first.hedges == ("very", "not")
    assert isinstance(second, NotExpr) and isinstance(second.operand, OrExpr)


def test_constant_expressions():
    doc, diagnostics = build("controller c { input x in [-2*pi, (1 + 2) / 4e1] { A = gaussian(-pi/6, 0.5 * 0.5) } }")
    assert diagnostics == []
    x = doc.controllers[0].inputs[0]
    assert (x.lo, x.hi) == (pytest.approx(-2 * math.pi), pytest.approx(0.075))
    assert x.terms[0].shape.sigma == 0.25


def test_multi_output_declaration_shares_terms():
    doc, _ = build("controller c { output VR, VL in [-1, 1] mm/s { A = 0 B = [0.1, 0.3] } }")
    vr, vl = doc.controllers[0].outputs
    assert (vr.name, vl.name) == ("VR", "VL") and vr.terms == vl.terms
    b = vr.term("B")
    assert (b.shape.value, b.fou.lo, b.fou.hi) == (pytest.approx(0.2), 0.1, 0.3)


def test_every_fou_kind_builds():
    doc, diagnostics = build("""controller c { input x in [0, 10] {
        A = gaussian(5, 1) fou sigma [0.5, 2]
        B = gaussian(5, 1) fou mean [4, 6]
        C = trapezoid(1, 2, 3, 4) fou width x[0.5, 1.5]
        D = triangle(0, 5, 10) fou lower scale 0.8 lag 0.1
        E = triangle(0, 5, 10) fou lower scale 0.9 lag [0.1, 0.2]
        F = triangle(1, 5, 9) fou lower triangle(2, 5, 8, height: 0.9) upper triangle(0, 5, 10)
    } }""")
    assert diagnostics == []
    kinds = {t.name: t.fou.kind for t in doc.controllers[0].inputs[0].terms}
    assert kinds == dict(A="sigma", B="mean", C="width", D="lower", E="lower", F="explicit")
    terms = doc.controllers[0].inputs[0].terms
    assert terms[3].fou.lag == (0.1, 0.1) and terms[4].fou.lag == (0.1, 0.2)
    assert terms[5].fou.lower.height == 0.9


def test_system_ranges_expand():
    doc, diagnostics = build("""system s {
        input ir0 .. ir3 in [0, 100] mm
        layer one { s0 .. s3 = sensor(d <- ir0 .. ir3, gain <- -2) }
        layer two { g = group(a <- s0.I, b <- s3.I) }
        output I <- g.I
    }""")
    assert diagnostics == []
    (s,) = doc.systems
    assert s.input_names == ("ir0", "ir1", "ir2", "ir3")
    first = s.layers[0].instances
    assert [i.name.name for i in first] == ["s0", "s1", "s2", "s3"]
    assert [str(i.wire("d").source) for i in first] == ["ir0", "ir1", "ir2", "ir3"]
    assert [i.wire("gain").source for i in first] == [-2.0] * 4
    assert str(s.layers[1].instances[0].wire("b").source) == "s3.I"
    assert s.output_names == ("I",)


@pytest.mark.parametrize(
    "text,                                                                          line, column, needle",
    [
        ("controller c { input x in [0, 1] { A = triangel(0, 1, 2) } }",             1,    40,     "unknown membership function 'triangel'"),
        ("controller c { input x in [0, 1] { A = triangle(0, 2, 1) } }",             1,    40,     "a <= b <= c, got a=0 b=2 c=1"),
        ("controller c { input x in [0, 1] { A = triangle(0, 1) } }",                1,    40,     "missing c"),
        ("controller c { input x in [0, 1] { A = triangle(0, 1, 2, 3) } }",          1,    40,     "takes 3 parameters"),
        ("controller c { input x in [0, 1] { A = triangle(0, 1, 2, hight: 1) } }",   1,    58,     "no parameter 'hight'"),
        ("controller c { input x in [0, 1] { A = gaussian(pie, 1) } }",              1,    49,     "unknown constant 'pie'"),
        ("controller c { input x in [1, 0] }",                                       1,    27,     "universe of 'x' is empty"),
        ("controller c { and prod }",                                                1,    20,     "unknown t-norm 'prod'"),
        ("controller c { reduce kmm }",                                              1,    23,     "unknown type reducer 'kmm'"),
        ("controller c { defuzzify centroid(resolution: 1.5) }",                     1,    47,     "whole number from 2"),
        ("controller c { output y in [0, 1] { A = 1 fou sigma [1, 2] } }",           1,    43,     "is crisp"),
        ("controller c { rules { if a is b then c is d with 2 } }",                  1,    46,     "weight must lie in [0, 1]"),
        ("system s { input a3 .. a1 in [0, 1] }",                                    1,    18,     "bad name range"),
        ("controller c { table a x b -> y { B1 B2\n A1 x } }",                        2,    2,      "has 1 cell, expected 2"),
    ],
)
def test_build_errors_are_located(text, line, column, needle):
    _, diagnostics = build(text)
    matching = [d for d in diagnostics if needle in d.message]
    assert matching, [d.message for d in diagnostics]
    d = matching[0]
    assert (d.span.line, d.span.column) == (line, column), d


def test_table_cell_arity_errors():
    _, diagnostics = build("controller c { table a x b -> y / z {\n  B1  B2\n  A1  p/q  r\n} }")
    messages = [(d.span.line, d.span.column, d.message) for d in diagnostics]
    assert messages == [(3, 12, "table cell 'r' has 1 term, expected 2 (y / z)")]


def test_all_problems_are_reported_at_once():
    _, diagnostics = build("""controller c {
        and prod
        input x in [0, 1] { A = triangle(1, 0, 2)  B = bell(0, 1, -1) }
        reduce kmm
    }""")
    assert [d.span.line for d in diagnostics] == [2, 3, 3, 4]


def test_non_finite_resolution_is_a_diagnostic_not_a_crash():
    _, diagnostics = build("controller c { defuzzify centroid(resolution: inf) }")
    assert [d.message for d in diagnostics] == ["centroid resolution must be a whole number from 2 to 100000"]


def test_per_side_lag_may_decrease():
    doc, diagnostics = build("controller c { input x in [0, 10] { A = triangle(0, 5, 10) fou lower scale 0.9 lag [0.75, 0] } }")
    assert diagnostics == []
    assert doc.controllers[0].inputs[0].terms[0].fou.lag == (0.75, 0.0)


@pytest.mark.parametrize(
    "text,                                                                                  label",
    [
        ("controller c { output y in [0, 1] { a = 0 } rules { if d is near y is a } }",      "needs 'then'"),
        ("controller c {\n rules {\n if a is b then c is d\n if a is b c is d } }",            "needs 'then'"),
        ("system s { input x in [0, 1] layer l { a = c(x = y) } }",                          "'PORT <- SIGNAL'"),
        ("controller c { input x in [0, 1] { A = triangle(0, 0, 1) }\n",                     "'}' is missing"),
        ("controller c { input x in [0 1] { } }",                                            "'[lo, hi]'"),
    ],
)
def test_friendly_syntax_messages_at_any_depth(text, label):
    from fuzzyrules.dsl.parser import parse_text
    from fuzzyrules.errors import DslSyntaxError

    with pytest.raises(DslSyntaxError) as info:
        parse_text(text, "t.rules")
    assert label in info.value.diagnostics[0].message


def test_table_condition_joins_every_cell():
    doc, diagnostics = build("""controller c {
        input a in [0, 1] { L = triangle(0, 0, 1)  H = triangle(0, 1, 1) }
        input b in [0, 1] { L = triangle(0, 0, 1)  H = triangle(0, 1, 1) }
        input g in [0, 1] { L = triangle(0, 0, 1)  H = triangle(0, 1, 1) }
        output y in [0, 1] { lo = 0.1  hi = 0.9 }
        table a x b where g is H -> y {
               L   H
            L  lo  hi
            H  hi  -
        }
    }""")
    assert diagnostics == []
    rules = doc.controllers[0].rules()
    assert len(rules) == 3
    assert [[(p.variable.name, p.term.name) for p in r.propositions()] for r in rules][0] == [
        ("a", "L"), ("b", "L"), ("g", "H")]


def test_sizes_are_bounded():
    _, diagnostics = build("controller c { defuzzify centroid(resolution: 10001000) }")
    assert [d.message for d in diagnostics] == ["centroid resolution must be a whole number from 2 to 100000"]
    _, diagnostics = build("system s { input a0 .. a99999999 in [0, 1] }")
    assert [d.message for d in diagnostics] == ["name range 'a0 .. a99999999' has more than 10000 names"]
