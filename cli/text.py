"""Plain-text rendering of diagnostics and of `fuzzy check`'s summary, without rich.

Every command reports bad input through `diagnostic`, and `fuzzy check` prints nothing else: importing
rich would be about 20 ms of its start-up (a tenth of it) for a few bold words and one kind of table.
Styles are ANSI escapes when the stream is a terminal, as rich decides it (`NO_COLOR` turns them off,
`FORCE_COLOR` on, `TERM=dumb` off); the tables and trees use rich's box characters, so both look alike.
"""

from __future__ import annotations

import os
import sys
import textwrap
from typing import TextIO

from fuzzyrules.errors import Diagnostic
from fuzzyrules.model.document import Document
from fuzzyrules.model.render import render_expr, render_rule, render_variable, table_cells
from fuzzyrules.model.system import Signal

_ANSI = {"bold": "1", "dim": "2", "red": "31", "green": "32", "yellow": "33", "cyan": "36"}
SEVERITY_STYLE = {"error": "bold red", "warning": "bold yellow", "note": "bold cyan"}

SOURCE_WIDTH = 120
"""Longest source excerpt shown under a diagnostic: a longer line is cut around the column (with '...')."""


class Out:
    """Lines written to a stream (stdout unless given; looked up at each write), styled on a terminal."""

    def __init__(self, stream: TextIO | None = None, *, stderr: bool = False, color: bool | None = None,
                 width: int | None = None) -> None:
        self._stream, self._stderr = stream, stderr
        self.color = _wants_color(self.stream) if color is None else color
        self.width = width or _width(self.stream)

    @classmethod
    def like(cls, console) -> Out:
        """The styling, width and standard stream of a rich `Console` (looked up at each write, so that a
        live progress bar's redirection of stdout sees the lines)."""
        return cls(stderr=console.stderr, color=console.color_system is not None, width=console.width)

    @property
    def stream(self) -> TextIO:
        return self._stream or (sys.stderr if self._stderr else sys.stdout)

    def style(self, text: str, style: str) -> str:
        """`text` in `style` ('bold red', 'dim', ...): ANSI escapes when styling, else `text` itself."""
        if not self.color or not text:
            return text
        codes = ";".join(_ANSI[word] for word in style.split())
        return f"\x1b[{codes}m{text}\x1b[0m"

    def line(self, text: str = "") -> None:
        self.stream.write(text + "\n")


def _wants_color(stream: TextIO) -> bool:
    if os.environ.get("NO_COLOR"):
        return False
    if os.environ.get("FORCE_COLOR"):
        return True
    isatty = getattr(stream, "isatty", None)
    return bool(isatty and isatty()) and os.environ.get("TERM", "") != "dumb"


def _width(stream: TextIO) -> int:
    """The terminal's width; for a file or a pipe `COLUMNS`, else 80 (as rich)."""
    columns = os.environ.get("COLUMNS", "")
    if columns.isdigit() and int(columns) > 0:
        return int(columns)
    try:
        return os.get_terminal_size(stream.fileno()).columns
    except (AttributeError, OSError, ValueError):
        return 80


def diagnostic(out: Out, d: Diagnostic, sources: dict[str, str]) -> None:
    """`file:line:col: severity: message`, the source line with a caret run under the span, the hint."""
    where = f"{d.span}: " if d.span else ""
    out.line(out.style(where, "bold") + out.style(f"{d.severity}:", SEVERITY_STYLE[d.severity]) + f" {d.message}")
    text = sources.get(d.span.path) if d.span else None
    if text is not None:
        lines = text.split("\n")
        if 1 <= d.span.line <= len(lines):
            line = lines[d.span.line - 1].replace("\t", " ")
            end = d.span.end_column if d.span.end_line == d.span.line else len(line) + 1
            width = max(1, min(end, len(line) + 1) - d.span.column)
            shown, column = _window(line, d.span.column)
            width = min(width, max(1, len(shown) + 1 - column))
            gutter = f"{d.span.line:>5} | "
            out.line(out.style(gutter, "dim") + shown)
            out.line(out.style(" " * (len(gutter) - 2) + "| ", "dim") + " " * (column - 1)
                     + out.style("^" * width, SEVERITY_STYLE[d.severity]))
    if d.hint:
        out.line(out.style("      = hint:", "dim") + f" {d.hint}")


def _window(line: str, column: int) -> tuple[str, int]:
    """The part of `line` shown under a diagnostic at `column`, and the column within it (both 1-based)."""
    if len(line) <= SOURCE_WIDTH:
        return line, column
    start = max(0, column - 1 - SOURCE_WIDTH // 3)
    if start + SOURCE_WIDTH - 3 >= len(line):  # near the end: show the end of the line
        start = len(line) - (SOURCE_WIDTH - 3)
    head = "..." if start > 0 else ""
    room = SOURCE_WIDTH - len(head)
    tail = "..." if start + room < len(line) else ""
    return head + line[start:start + room - len(tail)] + tail, column - start + len(head)


def summary(out: Out, document: Document) -> None:
    """Counts, then every controller's variables and tables, and every system's wiring as a tree."""
    n_vars = sum(len(c.inputs) + len(c.outputs) for c in document.controllers)
    n_terms = sum(len(v.terms) for c in document.controllers for v in (*c.inputs, *c.outputs))
    n_rules = sum(len(c.rules()) for c in document.controllers)
    out.line(out.style("ok", "bold green") + f" {document.path}: {len(document.controllers)} controller(s), "
             f"{len(document.systems)} system(s), {n_vars} variables, {n_terms} terms, {n_rules} rules")
    for c in document.controllers:
        out.line()
        out.line(out.style(f"controller {c.name}", "bold") + f"  ({len(c.rules())} rules, and {c.settings.t_norm}, "
                 f"defuzzify {c.settings.defuzzifier}, reduce {c.settings.reducer})")
        for v in (*c.inputs, *c.outputs):
            out.line(f"  {v.role:<6} {render_variable(v)}")
        for source in c.body:
            if source.kind == "table":
                outs = " / ".join(o.name for o in source.outputs)
                where = f" where {render_expr(source.condition)}" if source.condition is not None else ""
                out.line(f"  table {source.row_variable.name} x {source.column_variable.name}{where} -> {outs}")
                for row in grid_table(table_cells(source), out.width):
                    out.line(out.style(row, "bold") if row.startswith("┃") else row)
            else:
                for r in source.rules:
                    out.line(f"  {render_rule(r)}")
    for s in document.systems:
        branches = []
        for layer in s.layers:
            wired = [f"{i.name.name} = {i.controller.name}(" + ", ".join(_wire(w) for w in i.wires) + ")"
                     for i in layer.instances]
            branches.append((f"layer {out.style(layer.name.name, 'bold')}", wired))
        branches.append(("outputs", [f"{o.name.name} <- {o.source}" for o in s.outputs]))
        out.line(out.style(f"system {s.name}", "bold") + f"  inputs: {', '.join(s.input_names)}")
        for k, (head, leaves) in enumerate(branches):
            guide = "    " if k == len(branches) - 1 else "│   "
            out.line(("└── " if guide == "    " else "├── ") + head)
            for j, leaf in enumerate(leaves):
                more = "    " if j == len(leaves) - 1 else "│   "
                # a long wiring wraps at spaces, under its own start, so the tree keeps to the width
                lines = textwrap.wrap(leaf, max(20, out.width - 8), break_long_words=False) or [""]
                out.line(guide + ("└── " if more == "    " else "├── ") + lines[0])
                for rest in lines[1:]:
                    out.line(guide + more + rest)


def _wire(w) -> str:
    return f"{w.port.name} <- {w.source}" if isinstance(w.source, Signal) else f"{w.port.name} <- {w.source:g}"


def grid_table(grid: list[list[str]], width: int) -> list[str]:
    """A rule table's lines in rich's heavy-head box, centred cells, that fit `width` columns: as written,
    else transposed (rows <-> columns) if that is narrower, else with cells folded onto several lines."""
    if _needed(_widths(grid)) > width:
        rows, columns = (x.strip() for x in grid[0][0].split("\\", 1)) if "\\" in grid[0][0] else ("", "")
        flipped = [list(col) for col in zip(*grid)]
        flipped[0][0] = f"{columns} \\ {rows}" if rows else grid[0][0]
        if _needed(_widths(flipped)) < _needed(_widths(grid)):
            grid = flipped
    widths = _widths(grid)
    while _needed(widths) > width and max(widths) > 1:  # fold the widest column by one character
        widths[widths.index(max(widths))] -= 1

    def rule(left: str, fill: str, cross: str, right: str) -> str:
        return left + cross.join(fill * (w + 2) for w in widths) + right

    def cells(row: list[str], bar: str) -> list[str]:
        folded = [[text[i:i + w] for i in range(0, len(text), w)] or [""] for text, w in zip(row, widths)]
        height = max(len(f) for f in folded)
        return [bar + bar.join(f" {_centre(f[k] if k < len(f) else '', w)} " for f, w in zip(folded, widths)) + bar
                for k in range(height)]

    lines = [rule("┏", "━", "┳", "┓"), *cells(grid[0], "┃"), rule("┡", "━", "╇", "┩")]
    for row in grid[1:]:
        lines += cells(row, "│")
    return [*lines, rule("└", "─", "┴", "┘")]


def _widths(grid: list[list[str]]) -> list[int]:
    return [max(len(row[j]) for row in grid) for j in range(len(grid[0]))]


def _needed(widths: list[int]) -> int:
    """Columns of the box: one rule, then per column two spaces of padding and one rule."""
    return 1 + sum(3 + w for w in widths)


def _centre(text: str, width: int) -> str:
    left = (width - len(text)) // 2
    return " " * left + text + " " * (width - len(text) - left)
