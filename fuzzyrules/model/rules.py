"""Rules: `if ... then ...` lines and inference tables, which expand to the same `Rule`s."""

from typing import Literal

from pydantic import Field

from fuzzyrules.model.base import Node, Ref, one_of

ACTIVATIONS = ("general", "first", "last", "highest", "lowest", "proportional", "threshold")
COMPARISONS = ("lt", "le", "eq", "ne", "ge", "gt")


class Activation(Node):
    """Which rules of a block take part (fuzzylite's activation methods).

    `general`: every rule; `first` / `last`: the first / last `rules` rules (in order) firing at least
    `threshold`; `highest` / `lowest`: the `rules` rules firing most / least (above 0); `proportional`:
    every rule, firings divided by their sum; `threshold`: the rules whose firing compares to `threshold`
    by `comparison` (lt, le, eq, ne, ge, gt).
    """

    kind: Literal["general", "first", "last", "highest", "lowest", "proportional", "threshold"] = "general"
    rules: int = 1
    threshold: float = 0.0
    comparison: Literal["lt", "le", "eq", "ne", "ge", "gt"] = "ge"

HEDGES = ("not", "very", "somewhat", "extremely", "seldom", "any")
"""Hedges a proposition may carry, applied right to left (`very not Z` is very(not(Z))). `any` is 1 whatever
the input (fuzzylite's Any); `x is any` needs no term."""


class Proposition(Node):
    """`variable is [hedges] term`; `term` is None only in `variable is any`.

    `variable` may be an output of the same controller declared in it (fuzzylite's chained outputs): the
    proposition's degree is then that term's activation, aggregated over the rules before this one.
    """

    kind: Literal["is"] = "is"
    variable: Ref
    term: Ref | None
    hedges: tuple[str, ...] = ()


class AndExpr(Node):
    """A conjunction; evaluated with the controller's t-norm."""

    kind: Literal["and"] = "and"
    operands: "tuple[Expr, ...]"


class OrExpr(Node):
    """A disjunction; evaluated with the controller's s-norm."""

    kind: Literal["or"] = "or"
    operands: "tuple[Expr, ...]"


class NotExpr(Node):
    """The standard complement 1 - mu of a sub-expression."""

    kind: Literal["not"] = "not"
    operand: "Expr"


Expr = one_of(Proposition, AndExpr, OrExpr, NotExpr)
# AndExpr, OrExpr and NotExpr refer to Expr before it exists (quoted): their validators are built on first use
# (`Node` defers every build), when the module namespace holds it.


class Assignment(Node):
    """A consequent `output is [hedges] term`: the hedges (right to left) modify the rule's firing for this
    output before implication (fuzzylite's consequent hedges)."""

    variable: Ref
    term: Ref
    hedges: tuple[str, ...] = ()


class Rule(Node):
    """One rule: antecedent, consequents (one or more outputs) and a weight in [0, 1]."""

    antecedent: Expr
    consequents: tuple[Assignment, ...]
    weight: float = 1.0

    def propositions(self) -> list[Proposition]:
        """Every `variable is term` of the antecedent, left to right."""
        out: list[Proposition] = []

        def walk(e: Expr) -> None:
            if isinstance(e, Proposition):
                out.append(e)
            elif isinstance(e, NotExpr):
                walk(e.operand)
            else:
                for o in e.operands:
                    walk(o)

        walk(self.antecedent)
        return out


class RulesBlock(Node):
    """A `rules { ... }` block; its own operator lines (`and`, `or`, `implication`, `activation`) override
    the controller's for its rules (fuzzylite's rule blocks)."""

    kind: Literal["rules"] = "rules"
    rules: tuple[Rule, ...]
    t_norm: str | None = None
    s_norm: str | None = None
    implication: str | None = None
    activation: Activation | None = None


class TableRow(Node):
    """One row of a table: the row term and one cell per column; a cell lists one term per output, or is empty."""

    label: Ref
    cells: tuple[tuple[Ref, ...], ...]
    cell_spans: tuple[object, ...] = Field(default=(), exclude=True, repr=False)


class RuleTable(Node):
    """`table rows x columns -> out1 / out2 { ... }`: a 2-D inference matrix, one rule per non-empty cell."""

    kind: Literal["table"] = "table"
    row_variable: Ref
    column_variable: Ref
    outputs: tuple[Ref, ...]
    columns: tuple[Ref, ...]
    rows: tuple[TableRow, ...]
    condition: Expr | None = None

    def rules(self) -> tuple[Rule, ...]:
        """The table as rules: `if row is R and column is C [and condition] then out_k is cell_k`, by rows."""
        # The propositions of a row's label and of each column are built once and shared by the cells. The
        # parts come from this validated table and none of these classes has an invariant, so the nodes are
        # constructed without validation: the same nodes, without building four validators on first use and
        # validating every rule again at each expansion (about 10 ms of `fuzzy check`'s start-up).
        rules = []
        columns = [Proposition.model_construct(variable=self.column_variable, term=c, span=c.span)
                   for c in self.columns]
        for row in self.rows:
            label = Proposition.model_construct(variable=self.row_variable, term=row.label, span=row.label.span)
            for j, cell in enumerate(row.cells):
                if not cell or j >= len(self.columns):
                    continue
                span = row.cell_spans[j] if j < len(row.cell_spans) else row.span
                operands = (label, columns[j])
                if self.condition is not None:
                    operands += (self.condition,)
                antecedent = AndExpr.model_construct(operands=operands, span=span)
                consequents = tuple(Assignment.model_construct(variable=out, term=term, span=term.span)
                                    for out, term in zip(self.outputs, cell))
                rules.append(Rule.model_construct(antecedent=antecedent, consequents=consequents, span=span))
        return tuple(rules)


RuleSource = one_of(RulesBlock, RuleTable)
