"""The canonical layout: the same model, idempotent, every comment kept, blind to whitespace."""

from __future__ import annotations

import json
import os
import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzyrules.dsl import format as layout
from fuzzyrules.dsl.format import format_text
from fuzzyrules.dsl.parser import parse_text
from fuzzyrules.dsl.transformer import _Build, transform
from fuzzyrules.errors import DslSyntaxError

from ..conftest import CASES_DIR, RULES_DIR

SHIPPED = sorted(RULES_DIR.glob("*.rules"))
CASES = sorted(CASES_DIR.glob("*.rules"))  # test inputs, some in a deliberately compact layout


def _parses(path) -> bool:
    try:
        parse_text(path.read_text(), str(path))
    except DslSyntaxError:
        return False
    return True


ERROR_CASES = [p for p in sorted((CASES_DIR / "errors").glob("*.rules")) if _parses(p)]
FILES = [*SHIPPED, *CASES, *ERROR_CASES]
SOURCES = [p.read_text() for p in (*SHIPPED, *CASES)]
STRING_OR_COMMENT = re.compile(r'"[^"\n]*"|#[^\n]*')


def model(text: str) -> tuple[str, list[str]]:
    """The document without spans (`model_dump` leaves them out), and the diagnostics without positions.

    A message quotes a table cell as written, so spaces around its `/` (which the layout removes) are dropped.
    """
    document, diagnostics = transform(parse_text(text, "t.rules"), text, "t.rules")
    dump = json.dumps(document.model_dump(warnings=False), sort_keys=True, default=repr)
    messages = [f"{d.severity} {d.message}" for d in diagnostics]
    return dump, [re.sub(r"[ \t]*/[ \t]*", "/", re.sub(r"line \d+", "line N", m)) for m in messages]


def comments(text: str) -> list[str]:
    return [m.rstrip() for m in STRING_OR_COMMENT.findall(text) if m.startswith("#")]


def code(text: str) -> str:
    """The text without comments, comment lines and blank lines before a `}` (which a comment can keep)."""
    lines = []
    for line in text.split("\n"):
        stripped = STRING_OR_COMMENT.sub(lambda m: m.group() if m.group()[0] == '"' else "", line).rstrip()
        if stripped or not line.strip():
            lines.append(stripped)
    return re.sub(r"\n\n+(?=\s*})", "\n", re.sub(r"\n\n+", "\n\n", "\n".join(lines)))


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_format_keeps_the_model_and_is_idempotent(path):
    text = path.read_text()
    formatted = format_text(text, str(path))
    assert model(formatted) == model(text)
    assert format_text(formatted) == formatted


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_every_comment_survives_in_order(path):
    text = path.read_text()
    assert comments(format_text(text)) == comments(text)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_files_are_formatted(path):
    text = path.read_text()
    assert format_text(text, str(path)) == text, f"run: fuzzy fmt --write {path}"


def test_the_table_cell_pattern_is_the_transformer_s():
    assert layout._CELL.pattern == _Build._CELL.pattern


MESSY = """\


# header
use   "other.rules"   # after use
controller   c{and product defuzzify centroid ( resolution : 101 , sampling:inclusive )
  when no rule fires : y=0,z = - 1


    input x,y..y3 in[ 0,1 ]mm / s{A=triangle(0,0,1) , B = gaussian( pi / 2 , 0.1)fou width x [0.9,1.1]
    # inside
    C= 2* pi+-1 # trailing
    D =[1,2]


    }
  output z in [-1 ,1]{ }
  output w in [0,1] { a = 1 +- .5   bb = - 20 ± 3 }
  rules{if x is very A and(y is B or not x is C)then z is a,w is b with 0.5 # r
  if x is A then z is a and w is b}
  table x x y where x is A->z/w { A B   # columns
   A  a / b  -   # row A
   B a/b   a/  b
  }
}
system s { input x in [0,1]
layer l { a0..a1=c(x<-x,y<-a.b)   bb = c(x <- - 3 , y <- a0 .. a1)}
output o<-a.z,p<-bb.w
}
# tail
"""

CANONICAL = """\
# header
use "other.rules"  # after use
controller c {
    and product
    defuzzify centroid(resolution: 101, sampling: inclusive)
    when no rule fires: y = 0, z = -1

    input x, y .. y3 in [0, 1] mm/s {
        A = triangle(0, 0, 1)
        B = gaussian(pi/2, 0.1)  fou width x[0.9, 1.1]
        # inside
        C = 2*pi +- 1  # trailing
        D = [1, 2]
    }
    output z in [-1, 1] {}
    output w in [0, 1] {
        a  =   1 +- .5
        bb = -20 ± 3
    }
    rules {
        if x is very A and (y is B or not x is C) then z is a, w is b with 0.5  # r
        if x is A then z is a and w is b
    }
    table x x y where x is A -> z / w {
              A     B  # columns
        A     a/b   -  # row A
        B     a/b   a/b
    }
}
system s {
    input x in [0, 1]
    layer l {
        a0 .. a1 = c(x <- x, y <- a.b)
        bb       = c(x <- -3, y <- a0 .. a1)
    }
    output o <- a.z, p <- bb.w
}
# tail
"""


def test_a_messy_file_gets_the_canonical_layout():
    assert format_text(MESSY) == CANONICAL
    assert model(CANONICAL) == model(MESSY)


def test_comments_inside_a_line_go_before_it_and_trailing_ones_line_up():
    text = ("controller c { input # a\n x in [0, 1] # b\n { A = triangle(0, # c\n 1, 2) # d\n , B = 1 # e\n"
            " } # f\n table x x y -> z # g\n { # h\n A B\n A a b }  # i\n}")
    assert format_text(text) == """\
controller c {
    # a
    # b
    input x in [0, 1] {
        # c
        A = triangle(0, 1, 2)  # d
        B = 1                  # e
    }  # f
    # g
    table x x y -> z {  # h
              A     B
        A     a     b
    }  # i
}
"""


@pytest.mark.parametrize(
    "text,                                   expected",
    [
        ("",                                     ""),
        ("\n\n  # only a comment  \n\n",         "# only a comment\n"),
        ("controller c {}",                      "controller c {}\n"),
        ("controller c {\n\n\n}",                "controller c {}\n"),
        ("controller c { # why\n}",              "controller c {  # why\n}\n"),
        ("controller c {\n# later\n}",           "controller c {\n    # later\n}\n"),
        ("controller c {\r\n  and min\r\n}\r\n", "controller c {\n    and min\n}\n"),
    ],
)
def test_edge_cases(text, expected):
    assert format_text(text) == expected


@pytest.mark.parametrize(
    "written,                                           canonical",
    [
        ("A = triangle(-pi/2, 2 * pi, 1e-3)",             "A = triangle(-pi/2, 2*pi, 1e-3)"),
        ("A = triangle(0 + 1, (1 - .5) / 2, + - 1)",      "A = triangle(0 + 1, (1 - .5)/2, + -1)"),
        ("A = gaussian(0, 1) fou lower scale 0.5 lag[ 0.1 , 0.2 ]",
         "A = gaussian(0, 1)  fou lower scale 0.5 lag [0.1, 0.2]"),
        ("A = gaussian(0, 1, height : 0.5)",              "A = gaussian(0, 1, height: 0.5)"),
    ],
)
def test_expressions_keep_their_tokens_and_get_canonical_spaces(written, canonical):
    text = f"controller c {{ input x in [0, 1] {{ {written} }} }}"
    assert format_text(text).split("\n")[2].strip() == canonical
    assert model(format_text(text)) == model(text)


def test_a_syntax_error_raises_located_diagnostics():
    with pytest.raises(DslSyntaxError) as info:
        format_text("controller c {\n  rules { if a is b c is d }\n}\n", "bad.rules")
    (d,) = info.value.diagnostics
    assert (d.span.path, d.span.line, d.span.column) == ("bad.rules", 2, 21)
    assert "needs 'then'" in d.message


# ---------------------------------------------------------------- whitespace and comment perturbations
def _tokens(text: str):
    return layout._tokens(layout._parser().parse(text))


def _gaps(text: str) -> list[tuple[int, int]]:
    """The (start, end) of the whitespace-and-comment gap before each token and at the end."""
    ends = [0] + [t.end_pos for t in _tokens(text)]
    starts = [t.start_pos for t in _tokens(text)] + [len(text)]
    return list(zip(ends, starts, strict=True))


SPACES = ["", " ", "  ", "\t", "   \t "]
BREAKS = [" ", "\n", "  \n\t", "\n        ", "\t"]


def _respace_body(body: str, spaces: list[str]) -> str:
    """A table body with other spaces between cells and around `/` (its lines kept)."""
    lines = []
    for k, line in enumerate(body[1:-1].split("\n")):
        code_part, hash_, comment = line.partition("#")
        cells = [m.group() for m in layout._CELL.finditer(code_part)]
        cells = [c.replace("/", " / ") if k % 2 and layout._TERM_CELL.fullmatch(c) else c for c in cells]
        pad = spaces[k % len(spaces)] or " "
        lines.append(pad + pad.join(cells) + (f"{pad}#{comment}" if hash_ else ""))
    return "{" + "\n".join(lines) + "}"


@st.composite
def respaced(draw):
    """A source file with other spaces between tokens, and line breaks where there were none."""
    text = draw(st.sampled_from(SOURCES))
    choices = draw(st.lists(st.integers(0, 4), min_size=1, max_size=8))
    every = draw(st.integers(1, 4))
    pieces, previous = [], 0
    for k, ((start, end), token) in enumerate(zip(_gaps(text), [*_tokens(text), None], strict=True)):
        gap = text[start:end]
        choice = choices[k % len(choices)]
        if k % every == 0 and "#" not in gap and "\n" not in gap:
            gap = BREAKS[choice]
        elif k % every == 0:
            gap = SPACES[choice] + gap + SPACES[(choice + 1) % len(SPACES)]
        pieces.append(text[previous:start] + gap)
        if token is not None and token.type == "TABLE_BODY":
            pieces.append(_respace_body(str(token), [SPACES[c] for c in choices]))
            previous = token.end_pos
        else:
            previous = end
    pieces.append(text[previous:])
    return text, "".join(pieces)


@st.composite
def commented(draw):
    """A source file with comments added where whitespace may be: between tokens and in table bodies."""
    text = draw(st.sampled_from(SOURCES))
    points = draw(st.lists(st.integers(0, len(text)), min_size=1, max_size=6, unique=True))
    tokens = [(t.start_pos, t.end_pos, t.type == "TABLE_BODY") for t in _tokens(text)]
    out = text
    for n, at in enumerate(sorted(points, reverse=True)):  # from the end: earlier positions stay valid
        in_body = any(a < at < b for a, b, body in tokens if body)
        in_token = any(a < at < b for a, b, body in tokens if not body)
        before = out[out.rfind("\n", 0, at) + 1:at]
        after = out[at:_line_end(out, at)]
        if in_token or "#" in before or not (before.strip() or after.strip()):
            continue  # inside a token or a comment, or on a blank line
        if before.strip() and not after.strip():
            note = f" # added {n}"  # at the end of a line
        elif not before.strip() or not in_body:
            note = f"# added {n}\n"  # at the start of a line, or between tokens
        else:
            continue  # inside a table row: a line break there would split it
        out = out[:at] + note + out[at:]
    return text, out


def _line_end(text: str, at: int) -> int:
    end = text.find("\n", at)
    return len(text) if end < 0 else end


FEW = settings(max_examples=int(os.environ.get("FMT_EXAMPLES", "30")), deadline=None, derandomize=True,
               suppress_health_check=[HealthCheck.too_slow])


@FEW
@given(respaced())
def test_whitespace_between_tokens_does_not_change_the_layout(case):
    original, perturbed = case
    assert format_text(perturbed) == format_text(original)


@FEW
@given(commented())
def test_added_comments_are_kept_and_change_nothing_else(case):
    original, perturbed = case
    formatted = format_text(perturbed)
    assert comments(formatted) == comments(perturbed)
    assert code(formatted) == code(format_text(original))
    assert model(formatted) == model(original)
    assert format_text(formatted) == formatted
