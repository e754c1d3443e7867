"""Diagnostics under long source lines: the excerpt is cut around the column, the caret stays under it."""

from __future__ import annotations

import io

from fuzzyrules.errors import Diagnostic, Span
from fuzzyrules_cli.text import SOURCE_WIDTH, Out, diagnostic

LINE = "".join(f"{i:04d} " for i in range(200))  # 1000 characters: '0000 0001 ...'


def rendered(column: int, width: int = 4) -> list[str]:
    out = Out(io.StringIO(), color=False, width=300)
    diagnostic(out, Diagnostic("error", "here", Span("f.rules", 1, column, 1, column + width)), {"f.rules": LINE})
    return out.stream.getvalue().splitlines()


def test_a_long_line_is_cut_around_the_column_with_the_caret_under_the_span():
    for column in (1, 2, 41, 42, 500, 923, 924, 996, 1000):
        head, source, caret = rendered(column)
        excerpt, carets = source.split(" | ", 1)[1], caret.split("| ", 1)[1]
        assert len(excerpt) <= SOURCE_WIDTH
        at = carets.index("^")
        assert excerpt[at:at + carets.count("^")] == LINE[column - 1:column - 1 + carets.count("^")]
        assert excerpt.startswith("...") == (column > 41) and excerpt.endswith("...") == (column < 924)


def test_a_short_line_is_shown_whole():
    out = Out(io.StringIO(), color=False, width=300)
    diagnostic(out, Diagnostic("error", "x", Span("f.rules", 1, 5, 1, 8)), {"f.rules": "abc defgh"})
    assert out.stream.getvalue().splitlines()[1:] == ["    1 | abc defgh", "      |     ^^^"]


def test_fuzzy_check_prints_the_first_200_diagnostics_and_counts_the_rest(tmp_path):
    from typer.testing import CliRunner

    from fuzzyrules_cli.main import MAX_SHOWN, app

    path = tmp_path / "many.rules"
    path.write_text("controller c {\n" + "".join(f"    input x{k} in [1, 0]\n" for k in range(300)) + "}\n")
    result = CliRunner().invoke(app, ["check", str(path)], env={"NO_COLOR": "1", "COLUMNS": "200"})
    assert result.exit_code == 1, result.output
    # each input: an error (empty universe) and a warning (unused), in source order: 600 in all
    assert MAX_SHOWN == 200 and result.output.count(": error: ") + result.output.count(": warning: ") == 200
    assert f"{path}: 400 more diagnostic(s) not shown (--format json lists them all)" in result.output
    assert f"{path}: 300 error(s), 300 warning(s)" in result.output
