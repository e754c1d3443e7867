"""The plain-text renderer: rich's box and centring by hand, ANSI styles only where rich would use them."""

from __future__ import annotations

import io

import pytest

from fuzzyrules.errors import Diagnostic, Span
from fuzzyrules_cli.text import Out, diagnostic, grid_table

GRID = [["d \\ phi", "N", "Z"], ["S", "a/b", "c"], ["L", "dd", "e/ff"]]


def test_a_table_is_rich_heavy_head_box_with_cells_centred_left_first():
    # column widths 7, 3, 4; a cell of width w holding k characters gets (w - k) // 2 spaces before it
    assert grid_table(GRID, 80) == [
        "┏━━━━━━━━━┳━━━━━┳━━━━━━┓",
        "┃ d \\ phi ┃  N  ┃  Z   ┃",
        "┡━━━━━━━━━╇━━━━━╇━━━━━━┩",
        "│    S    │ a/b │  c   │",
        "│    L    │ dd  │ e/ff │",
        "└─────────┴─────┴──────┘",
    ]


def test_a_table_too_wide_is_transposed_when_that_fits():
    grid = [["r \\ c", *(f"column{k}" for k in range(6))], ["x", *"abcdef"]]
    lines = grid_table(grid, 40)  # as written 1 + 8 + 6 * 10 = 69 columns; transposed 1 + 10 + 4 = 15
    assert "c \\ r" in lines[1] and len(lines) == 2 + 1 + 6 + 1
    assert all(len(line) <= 40 for line in lines)


def test_a_table_that_fits_neither_way_folds_its_widest_cells_and_keeps_every_character():
    grid = [["a \\ b", "x" * 30, "y" * 30], ["r", "p" * 30, "q" * 30]]
    lines = grid_table(grid, 50)
    assert all(len(line) <= 50 for line in lines)
    text = "".join(lines)
    for ch in "xypq":
        assert text.count(ch) == 30


def test_styles_are_ansi_when_forced_and_absent_with_no_color(monkeypatch):
    d = Diagnostic("error", "boom", Span("f.rules", 1, 1, 1, 2), "fix it")
    monkeypatch.delenv("NO_COLOR", raising=False)
    monkeypatch.setenv("FORCE_COLOR", "1")
    forced = Out(io.StringIO())
    diagnostic(forced, d, {"f.rules": "x"})
    assert "\x1b[1;31merror:\x1b[0m boom" in forced.stream.getvalue()
    monkeypatch.setenv("NO_COLOR", "1")
    plain = Out(io.StringIO())
    diagnostic(plain, d, {"f.rules": "x"})
    assert plain.stream.getvalue() == "f.rules:1:1: error: boom\n    1 | x\n      | ^\n      = hint: fix it\n"


@pytest.mark.parametrize("columns, width", [("57", 57), ("", 80)])
def test_a_pipe_is_80_columns_wide_unless_columns_says_otherwise(monkeypatch, columns, width):
    monkeypatch.setenv("COLUMNS", columns)
    assert Out(io.StringIO()).width == width
