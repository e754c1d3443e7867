"""Model -> readable `.rules` text, the last step of every importer (`fuzzy import`).

`emit_document(document, source)` writes a commented header naming the source file, then each controller
in the canonical layout of `fuzzyrules.dsl.format` (its output is a fixed point of `format_text`):
operator lines, `when no rule fires`, one block per variable (an output's own `defuzzify` / `aggregation`
/ `lock` lines first), then the rules. A rule block that forms an inference matrix is written as a
`table` (see `fuzzyrules.interop.tables`); the others as `rules { ... }` with their own operator lines.

Reading the text back gives the same model (`model_dump()` equal) when the document was already
tabulated: importers return `tabulate_document(document)` for that reason. Numbers are written as the
shortest text that reads back exactly. Systems are not written (importers make controllers only), nor an
output's own resolution / sampling without its own `defuzzify` line (the grammar has no place for them).
"""

from __future__ import annotations

import weakref
from collections.abc import Mapping

from fuzzyrules.interop.common import number
from fuzzyrules.interop.tables import tabulate_controller
from fuzzyrules.interop.writing import nested
from fuzzyrules.model import terms as mt
from fuzzyrules.model.controller import INTEGRAL_DEFUZZIFIERS, Controller, Settings
from fuzzyrules.model.document import Document
from fuzzyrules.model.render import render_fou
from fuzzyrules.model.rules import Activation, AndExpr, NotExpr, OrExpr, Proposition, Rule, RulesBlock, RuleTable
from fuzzyrules.model.variables import Variable

INDENT = "    "
TABLE_GAP, TABLE_MIN = 3, 6
"""As in `fuzzyrules.dsl.format`: a table column is 3 wider than its widest entry, at least 6."""
FOU_GAP = 2
"""As in `fuzzyrules.dsl.format`: spaces between the longest term value and the aligned `fou` clauses."""

Comments = Mapping[tuple, str]
"""Comment lines to put before an item, keyed by `("controller", name)`, `("variable", controller, name)`
or `("rules", controller, index in body)` (an importer keeps the source's descriptions this way)."""


_ATTACHED: dict[int, Comments] = {}
"""id(document) -> its comments; an entry goes with its document (as `Controller.rules` keeps expansions)."""


def attach_comments(document: Document, comments: Comments) -> Document:
    """Let `emit_document` find `comments` for `document` (the model has no place for them); returns it."""
    if comments:
        _ATTACHED[id(document)] = dict(comments)
        weakref.finalize(document, _ATTACHED.pop, id(document), None)
    return document


def emit_document(document: Document, source: str | None = None, comments: Comments | None = None) -> str:
    """`document` as `.rules` text; `source` names the file it was imported from (for the header).

    `comments` (else those attached with `attach_comments`) go before the items they name.
    """
    comments = comments if comments is not None else _ATTACHED.get(id(document), {})
    header = (f"# Imported from {source} by `fuzzy import`." if source else "# Written by fuzzyrules.")
    parts = [header + "\n"]
    for c in document.controllers:
        parts.append(_controller(tabulate_controller(c), comments))
    return "\n".join(parts)


# ---------------------------------------------------------------- controllers


def _comment_lines(text: str | None, depth: int) -> list[str]:
    if not text:
        return []
    return [f"{INDENT * depth}# {line}".rstrip() for line in text.splitlines() if line.strip()]


def _controller(c: Controller, comments: Comments) -> str:
    lines = _comment_lines(comments.get(("controller", c.name)), 0)
    lines.append(f"controller {c.name} {{")
    head = [INDENT + line for line in _settings(c)]
    if c.no_fire.kind == "default":
        defaults = ", ".join(f"{d.variable.name} = {number(d.value)}" for d in c.no_fire.values)
        head.append(f"{INDENT}when no rule fires: {defaults}")
    sections = [head] if head else []
    for v in (*c.inputs, *c.outputs):
        sections.append(_comment_lines(comments.get(("variable", c.name, v.name)), 1) + _variable(v))
    for k, source in enumerate(c.body):
        text = _table(source, 1) if isinstance(source, RuleTable) else _rules_block(source, 1)
        sections.append(_comment_lines(comments.get(("rules", c.name, k)), 1) + text)
    for k, section in enumerate(sections):
        if k:
            lines.append("")
        lines += section
    lines.append("}")
    return "\n".join(lines) + "\n"


def _uses(c: Controller, kind: type) -> bool:
    """Whether any antecedent of `c` has an `and` (AndExpr) or `or` (OrExpr); every table cell is an and."""
    if kind is AndExpr and any(isinstance(s, RuleTable) for s in c.body):
        return True
    stack = [r.antecedent for s in c.body if isinstance(s, RulesBlock) for r in s.rules]
    while stack:
        e = stack.pop()
        if isinstance(e, kind):
            return True
        stack.extend(e.operands if isinstance(e, (AndExpr, OrExpr)) else [e.operand] if isinstance(e, NotExpr)
                     else [])
    return False


def _settings(c: Controller) -> list[str]:
    """The controller's operator lines: those that differ from the defaults, or that its rules use."""
    s, default = c.settings, Settings()
    integral = any(s.for_output(v).defuzzifier in INTEGRAL_DEFUZZIFIERS for v in c.outputs)
    out = []
    if s.t_norm != default.t_norm or _uses(c, AndExpr):
        out.append(f"and {s.t_norm}")
    if s.s_norm != default.s_norm or _uses(c, OrExpr):
        out.append(f"or {s.s_norm}")
    if s.implication != default.implication or integral:
        out.append(f"implication {s.implication}")
    if s.aggregation is not None:
        out.append(f"aggregation {s.aggregation}")
    out.append(f"defuzzify {_defuzzifier(s.defuzzifier, s.resolution, s.sampling)}")
    if s.reducer != default.reducer:
        out.append(f"reduce {s.reducer}")
    if s.activation != default.activation:
        out.append(f"activation {_activation(s.activation)}")
    return out


def _defuzzifier(name: str, resolution: int | None, sampling: str | None) -> str:
    """`centroid(resolution: 200)`: a sampled defuzzifier states its resolution when it has one."""
    if name not in INTEGRAL_DEFUZZIFIERS:
        return name
    args = []
    if resolution is not None:
        args.append(f"resolution: {resolution}")
    if sampling is not None and sampling != "midpoint":
        args.append(f"sampling: {sampling}")
    return f"{name}({', '.join(args)})" if args else name


def _activation(a: Activation) -> str:
    if a.kind in ("first", "last"):
        return f"{a.kind}(rules: {a.rules}, threshold: {number(a.threshold)})"
    if a.kind in ("highest", "lowest"):
        return f"{a.kind}(rules: {a.rules})"
    if a.kind == "threshold":
        return f"threshold({a.comparison}: {number(a.threshold)})"
    return a.kind


# ---------------------------------------------------------------- variables and terms


def _variable(v: Variable) -> list[str]:
    head = f"{INDENT}{v.role} {v.name} in [{number(v.lo)}, {number(v.hi)}]" + (f" {v.unit}" if v.unit else "")
    items = []
    if v.defuzzifier is not None:
        items.append(f"defuzzify {_defuzzifier(v.defuzzifier, v.resolution, v.sampling)}")
    if v.aggregation is not None:
        items.append(f"aggregation {v.aggregation}")
    if v.lock_previous:
        items.append("lock previous")
    if v.lock_range:
        items.append("lock range")
    if v.outside != "clamp":
        items.append(f"outside {v.outside}")
    items += _terms(v.terms)
    if not items:
        return [head]
    return [head + " {", *(INDENT * 2 + item for item in items), INDENT + "}"]


def _terms(terms) -> list[str]:
    """Term lines aligned as `fuzzy fmt` aligns them: the `=` in one column, and the `fou` clauses in one
    column `FOU_GAP` after the longest value that has one."""
    values, fous = [], []
    for t in terms:
        interval = t.fou is not None and t.fou.kind == "interval"
        values.append(f"[{number(t.fou.lo)}, {number(t.fou.hi)}]" if interval else shape_text(t.shape))
        fous.append(_fou(t.fou) if t.fou is not None and not interval else "")
    width = max((len(t.name) for t in terms), default=0)
    fou_at = max((len(v) for v, f in zip(values, fous) if f), default=0) + FOU_GAP
    return [f"{t.name.ljust(width)} = " + (f"{v.ljust(fou_at)}{f}" if f else v)
            for t, v, f in zip(terms, values, fous)]


def shape_text(shape) -> str:
    """A term's value as written in `.rules`: `triangle(0, 5, 10)`, `3.5`, `linear(1, x: 2)`, `formula("...")`."""
    kind = shape.kind
    if kind == "constant":
        return number(shape.value)
    if kind == "linear":
        args = [number(shape.constant)] + [f"{c.variable.name}: {number(c.value)}" for c in shape.coefficients]
        return f"linear({', '.join(args)})"
    if kind == "formula":
        return f'formula("{shape.text}")'
    if kind == "discrete":
        args = [f"({number(x)}, {number(y)})" for x, y in shape.points]
    else:
        args = [number(getattr(shape, n)) for n in mt.positional_params(type(shape))]
    if shape.height != 1.0:
        args.append(f"height: {number(shape.height)}")
    return f"{kind}({', '.join(args)})"


def _fou(f) -> str:
    return render_fou(f, num=number, shape=shape_text)


# ---------------------------------------------------------------- rules and tables


def expr_text(e, parent: type | None = None) -> str:
    """An antecedent; parentheses wherever the model nests (so the text reads back as the same tree)."""
    if isinstance(e, Proposition):
        words = [e.variable.name, "is", *e.hedges] + ([e.term.name] if e.term is not None else [])
        return " ".join(words)
    if isinstance(e, NotExpr):
        inner = expr_text(e.operand)
        return f"not {inner}" if isinstance(e.operand, (Proposition, NotExpr)) else f"not ({inner})"
    word = "and" if isinstance(e, AndExpr) else "or"
    text = f" {word} ".join(expr_text(o, type(e)) for o in e.operands)
    return f"({text})" if nested(e, parent) else text


def rule_text(rule: Rule) -> str:
    """`if ... then out is term, ... [with w]`."""
    then = ", ".join(" ".join((a.variable.name, "is", *a.hedges, a.term.name)) for a in rule.consequents)
    weight = f" with {number(rule.weight)}" if rule.weight != 1.0 else ""
    return f"if {expr_text(rule.antecedent)} then {then}{weight}"


def _rules_block(block: RulesBlock, depth: int) -> list[str]:
    pad = INDENT * (depth + 1)
    lines = []
    for key, value in (("and", block.t_norm), ("or", block.s_norm), ("implication", block.implication)):
        if value is not None:
            lines.append(f"{pad}{key} {value}")
    if block.activation is not None:
        lines.append(f"{pad}activation {_activation(block.activation)}")
    lines += [pad + rule_text(r) for r in block.rules]
    if not lines:
        return [f"{INDENT * depth}rules {{}}"]
    return [f"{INDENT * depth}rules {{", *lines, f"{INDENT * depth}}}"]


def _table(table: RuleTable, depth: int) -> list[str]:
    outputs = " / ".join(o.name for o in table.outputs)
    where = f" where {expr_text(table.condition)}" if table.condition is not None else ""
    head = f"{INDENT * depth}table {table.row_variable.name} x {table.column_variable.name}{where} -> {outputs} {{"
    header = [c.name for c in table.columns]
    rows = [(row.label.name, ["/".join(t.name for t in cell) if cell else "-" for cell in row.cells])
            for row in table.rows]
    label_width = max([TABLE_MIN, *(len(label) + TABLE_GAP for label, _ in rows)])
    cell_width = max([TABLE_MIN, *(len(s) + TABLE_GAP for s in header),
                      *(len(s) + TABLE_GAP for _, cells in rows for s in cells)])
    pad = INDENT * (depth + 1)
    lines = [pad + ("".ljust(label_width) + "".join(c.ljust(cell_width) for c in header)).rstrip()]
    lines += [pad + (label.ljust(label_width) + "".join(c.ljust(cell_width) for c in cells)).rstrip()
              for label, cells in rows]
    return [head, *lines, f"{INDENT * depth}}}"]
