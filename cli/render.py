"""Rich rendering of evaluation results (`fuzzy eval --explain`). Diagnostics and `fuzzy check`'s summary:
`fuzzyrules_cli.text`, which does without rich."""

from __future__ import annotations

from typing import TYPE_CHECKING

from rich.console import Console
from rich.markup import escape
from rich.table import Table

if TYPE_CHECKING:
    from fuzzyrules.compile.controller import Explanation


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
