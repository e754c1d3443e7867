"""Rich rendering of diagnostics, documents and evaluation results. The only place that prints."""

from __future__ import annotations

from typing import TYPE_CHECKING

from rich.console import Console
from rich.markup import escape
from rich.table import Table
from rich.tree import Tree

from fuzzyrules.errors import Diagnostic
from fuzzyrules.model.document import Document
from fuzzyrules.model.render import render_expr, render_rule, render_variable, table_cells
from fuzzyrules.model.system import Signal

if TYPE_CHECKING:
    from fuzzyrules.compile.controller import Explanation

_STYLE = {"error": "bold red", "warning": "bold yellow", "note": "bold cyan"}


def diagnostic(console: Console, d: Diagnostic, sources: dict[str, str]) -> None:
    """`file:line:col: severity: message`, the source line with a caret run under the span, the hint."""
    where = f"{d.span}: " if d.span else ""
    console.print(f"[bold]{escape(where)}[/bold][{_STYLE[d.severity]}]{d.severity}:[/] {escape(d.message)}",
                  highlight=False, soft_wrap=True)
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
            console.print(f"[dim]{gutter}[/dim]{escape(shown)}", highlight=False, soft_wrap=True)
            console.print(f"[dim]{' ' * (len(gutter) - 2)}| [/dim]{' ' * (column - 1)}"
                          f"[{_STYLE[d.severity]}]{'^' * width}[/]", highlight=False, soft_wrap=True)
    if d.hint:
        console.print(f"[dim]      = hint:[/dim] {escape(d.hint)}", highlight=False, soft_wrap=True)


SOURCE_WIDTH = 120
"""Longest source excerpt shown under a diagnostic: a longer line is cut around the column (with '...')."""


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


def summary(console: Console, document: Document) -> None:
    """Counts, then every controller's variables and tables, and every system's wiring as a tree."""
    n_vars = sum(len(c.inputs) + len(c.outputs) for c in document.controllers)
    n_terms = sum(len(v.terms) for c in document.controllers for v in (*c.inputs, *c.outputs))
    n_rules = sum(len(c.rules()) for c in document.controllers)
    console.print(f"[bold green]ok[/] {escape(document.path)}: {len(document.controllers)} controller(s), "
                  f"{len(document.systems)} system(s), {n_vars} variables, {n_terms} terms, {n_rules} rules",
                  highlight=False, soft_wrap=True)
    for c in document.controllers:
        console.print(f"\n[bold]controller {escape(c.name)}[/bold]  ({len(c.rules())} rules, "
                      f"and {c.settings.t_norm}, defuzzify {c.settings.defuzzifier}, reduce {c.settings.reducer})",
                      highlight=False)
        for v in (*c.inputs, *c.outputs):
            console.print(f"  {v.role:<6} {escape(render_variable(v))}", highlight=False)
        for source in c.body:
            if source.kind == "table":
                grid = table_cells(source)
                outs = " / ".join(o.name for o in source.outputs)
                where = f" where {render_expr(source.condition)}" if source.condition is not None else ""
                console.print(f"  table {escape(source.row_variable.name)} x {escape(source.column_variable.name)}"
                              f"{escape(where)} -> {escape(outs)}", highlight=False, soft_wrap=True)
                console.print(_grid_table(grid, console.width))
            else:
                for r in source.rules:
                    console.print(f"  {escape(render_rule(r))}", highlight=False)
    for s in document.systems:
        tree = Tree(f"[bold]system {escape(s.name)}[/bold]  inputs: {escape(', '.join(s.input_names))}")
        for layer in s.layers:
            branch = tree.add(f"layer [bold]{escape(layer.name.name)}[/bold]")
            for i in layer.instances:
                wires = ", ".join(f"{w.port.name} <- {w.source if isinstance(w.source, Signal) else w.source:g}"
                                  if not isinstance(w.source, Signal) else f"{w.port.name} <- {w.source}"
                                  for w in i.wires)
                branch.add(f"{escape(i.name.name)} = {escape(i.controller.name)}({escape(wires)})")
        outs = tree.add("outputs")
        for o in s.outputs:
            outs.add(f"{escape(o.name.name)} <- {escape(str(o.source))}")
        console.print(tree)


def _grid_table(grid: list[list[str]], width: int) -> Table:
    """A rule table that fits `width` columns: as written, else transposed (rows <-> columns) if that fits,
    else with cells folded onto several lines (never cut to `…`)."""
    def needed(g: list[list[str]]) -> int:  # rich's heavy box: 1 + per column (2 padding + 1 rule)
        return 1 + sum(3 + max(len(row[j]) for row in g) for j in range(len(g[0])))

    if needed(grid) > width:
        rows, columns = (x.strip() for x in grid[0][0].split("\\", 1)) if "\\" in grid[0][0] else ("", "")
        flipped = [list(col) for col in zip(*grid)]
        flipped[0][0] = f"{columns} \\ {rows}" if rows else grid[0][0]
        if needed(flipped) < needed(grid):
            grid = flipped
    table = Table()
    for head in grid[0]:
        table.add_column(escape(head), justify="center", overflow="fold")
    for row in grid[1:]:
        table.add_row(*(escape(x) for x in row))
    return table


def explanation(console: Console, e: Explanation, title: str | None = None) -> None:
    """Memberships, firing rules and each output's reduction, as tables."""
    name = f"{title}: controller {e.controller}" if title else f"controller {e.controller}"
    console.print(f"[bold]{escape(name)}[/bold] ({e.kind}) at "
                  + ", ".join(f"{k}={v:g}" for k, v in e.inputs.items()), highlight=False)
    members = Table("variable", "term", "mu_lo", "mu_hi", title="memberships", title_justify="left")
    for var, terms in e.memberships.items():
        for term, (lo, hi) in terms.items():
            members.add_row(var, term, f"{lo:.6g}", f"{hi:.6g}")
    console.print(members)
    rules = Table("#", "rule", "w_lo", "w_hi", title="rules that fire", title_justify="left")
    for index, text, lo, hi in e.rules:
        if hi > 0:
            rules.add_row(str(index + 1), escape(text), f"{lo:.6g}", f"{hi:.6g}")
    console.print(rules)
    for name, out in e.outputs.items():
        table = Table("term", "c_lo", "c_hi", "F_lo", "F_hi", title=f"output {name}", title_justify="left")
        for term, c_lo, c_hi, f_lo, f_hi in out.items:
            table.add_row(term, f"{c_lo:.6g}", f"{c_hi:.6g}", f"{f_lo:.6g}", f"{f_hi:.6g}")
        if out.items:
            console.print(table)
        switches = ""
        if out.switch_left is not None:
            switches = f"  switch points L={out.switch_left} R={out.switch_right}"
        console.print(f"  {name}: y_l={out.y_l:.6g} y_r={out.y_r:.6g} y={out.y:.6g}{switches}"
                      + ("" if out.fired else "  (no rule fired: default)"), highlight=False)
