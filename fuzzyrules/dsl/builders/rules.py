"""Rules blocks, rules, antecedents (with their nesting limit) and rule tables."""

from __future__ import annotations

import re

from lark import Token, Tree

from fuzzyrules.errors import Span
from fuzzyrules.model.base import Ref
from fuzzyrules.model.rules import (
    AndExpr, Assignment, NotExpr, OrExpr, Proposition, Rule, RulesBlock, RuleTable, TableRow,
)

MAX_NESTING = 100
"""Deepest `not` / `and` / `or` nesting of a rule's antecedent (parentheses alone do not count): deeper
expressions are refused with a located diagnostic instead of exhausting Python's stack in the checks
and the compiler."""


class RuleBuilding:
    """The `_Build` methods for rules and tables (on `base.Base`, `numbers` and `settings`)."""

    _BLOCK_SETTINGS = {"and": "t_norm", "or": "s_norm", "implication": "implication", "activation": "activation"}

    def rules_block(self, tree: Tree, controller: str) -> RulesBlock:
        """A `rules { ... }` block; its operator lines apply to its rules only."""
        rules, settings, seen = [], {}, set()
        for item in tree.children:
            if item.data == "rule":
                rules.append(self.rule(item))
                continue
            key = str(item.children[0])
            if key not in self._BLOCK_SETTINGS:
                self.err(f"'{key}' cannot be set in a rules block", item.children[0],
                         f"a rules block sets {', '.join(self._BLOCK_SETTINGS)}; set '{key}' in the controller "
                         "or on an output", code="unknown-setting")
                continue
            if key in seen:
                self.err(f"setting '{key}' is given twice in a rules block of '{controller}'", item, code="duplicate")
            seen.add(key)
            settings.update(self.setting(item))
        return RulesBlock(rules=tuple(rules), span=self.span(tree), **settings)

    def rule(self, tree: Tree) -> Rule:
        antecedent, *rest = tree.children
        weight = 1.0
        consequents = []
        for node in rest:
            if node is None:
                continue
            if node.data == "weight":
                w = self.number(node.children[0])
                if w is None or not 0 <= w <= 1:
                    got = "not a number" if w is None else f"{w:g}"
                    self.err(f"rule weight must lie in [0, 1], got {got}", node, code="parameter")
                else:
                    weight = w
            else:
                var, *hedges, term = node.children
                hedges = tuple(str(h) for h in hedges)
                if "any" in hedges:
                    self.err("'any' cannot modify a consequent", node, "hedges of a consequent modify the rule's "
                             "degree: not, very, somewhat, extremely, seldom", code="syntax")
                consequents.append(Assignment(variable=self.ref(var), term=self.ref(term), hedges=hedges,
                                              span=self.span(node)))
        return Rule(antecedent=self.expr(antecedent), consequents=tuple(consequents), weight=weight,
                    span=self.span(tree))

    def expr(self, tree: Tree, depth: int = 0):
        """An antecedent; parentheses (single-operand and / or nodes) are unwrapped without recursion.

        Nesting deeper than `MAX_NESTING` is reported at the node where it exceeds the limit, and that
        subtree is replaced by its first proposition, so the model stays shallow.
        """
        while tree.data in ("or_expr", "and_expr") and len(tree.children) == 1:
            tree = tree.children[0]
        kind = tree.data
        if kind == "proposition":
            var, *hedges, term = tree.children
            hedges = tuple(str(h) for h in hedges)
            if term is None and "any" not in hedges:
                self.err(f"'{var} is {' '.join(hedges)}' needs a term", tree,
                         f"write '{var} is {' '.join(hedges)} TERM'; only 'any' stands without one", code="syntax")
            return Proposition(variable=self.ref(var), term=self.ref(term) if term is not None else None,
                               hedges=hedges, span=self.span(tree))
        if depth >= MAX_NESTING:
            self.err(f"expression nested too deeply (more than {MAX_NESTING} levels of not / and / or)", tree,
                     "split the rule into several rules, or remove redundant 'not not'", code="nesting")
            return self.expr(next(tree.find_data("proposition")))
        if kind == "not_expr":
            return NotExpr(operand=self.expr(tree.children[0], depth + 1), span=self.span(tree))
        operands = tuple(self.expr(c, depth + 1) for c in tree.children)
        cls = AndExpr if kind == "and_expr" else OrExpr
        return cls(operands=operands, span=self.span(tree))

    # ------------------------------------------------------------ tables
    _CELL = re.compile(r"[A-Za-z_]\w*(?:[ \t]*/[ \t]*[A-Za-z_]\w*)*|-|\S+")

    def table(self, tree: Tree) -> RuleTable:
        row_var, col_var, condition, *outputs, body = tree.children
        outputs = tuple(self.ref(o) for o in outputs)
        condition = self.expr(condition.children[0]) if condition is not None else None
        lines = self.table_lines(body)
        columns: tuple[Ref, ...] = ()
        rows = []
        if not lines:
            self.err(f"table '{row_var} x {col_var}' has no header line of column terms", body,
                     f"the first line lists the terms of '{col_var}', then one line per term of '{row_var}'",
                     code="table")
        else:
            header, *row_lines = lines
            columns = tuple(Ref(name=text, span=span) for text, span in header)
            for bad in (c for c in columns if not re.fullmatch(r"[A-Za-z_]\w*", c.name)):
                self.err(f"table header must list terms of '{col_var}', got '{bad.name}'", bad.span, code="table")
            for cells in row_lines:
                rows.append(self.table_row(cells, columns, outputs, str(row_var), str(col_var)))
        return RuleTable(row_variable=self.ref(row_var), column_variable=self.ref(col_var), outputs=outputs,
                         columns=columns, rows=tuple(rows), condition=condition, span=self.span(tree))

    def table_lines(self, body: Token) -> list[list[tuple[str, Span]]]:
        """The body's non-empty lines as (token text, span) lists; comments dropped, braces removed."""
        text = str(body)[1:-1]
        out = []
        for offset, line_text in enumerate(text.split("\n")):
            line_text = line_text.split("#", 1)[0]
            line = body.line + offset
            base = body.column + 1 if offset == 0 else 1  # the first line starts right after '{'
            cells = [(m.group(), Span(self.path, line, base + m.start(), line, base + m.end()))
                     for m in self._CELL.finditer(line_text)]
            if cells:
                out.append(cells)
        return out

    def table_row(self, cells, columns, outputs, row_var: str, col_var: str) -> TableRow:
        (label_text, label_span), *rest = cells
        label = Ref(name=label_text, span=label_span)
        row_span = Span(label_span.path, label_span.line, label_span.column, rest[-1][1].end_line,
                        rest[-1][1].end_column) if rest else label_span
        if len(rest) != len(columns):
            names = ", ".join(c.name for c in columns)
            cells_word = "cell" if len(rest) == 1 else "cells"
            self.err(f"table row '{label_text}' has {len(rest)} {cells_word}, expected {len(columns)} "
                     f"(one per column: {names})",
                     row_span, f"each row lists the row term of '{row_var}', then one cell per term of '{col_var}'",
                     code="table")
        parsed = []
        for text, span in rest:
            if text == "-":
                parsed.append(())
                continue
            parts = [p.strip() for p in text.split("/")]
            if not all(re.fullmatch(r"[A-Za-z_]\w*", p) for p in parts):
                self.err(f"bad table cell '{text}'", span,
                         f"a cell lists one term per output ({' / '.join(o.name for o in outputs)}), or '-' for no rule",
                         code="table")
                parsed.append(())
                continue
            if len(parts) != len(outputs):
                self.err(f"table cell '{text}' has {len(parts)} {'term' if len(parts) == 1 else 'terms'}, expected {len(outputs)} "
                         f"({' / '.join(o.name for o in outputs)})", span, code="table")
            parsed.append(tuple(Ref(name=p, span=span) for p in parts))
        return TableRow(label=label, cells=tuple(parsed), cell_spans=tuple(s for _, s in rest), span=row_span)
