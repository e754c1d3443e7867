"""Constant expressions in a `.rules` file: numbers, pi, e, inf, + - * / and parentheses."""

from __future__ import annotations

import math
from dataclasses import dataclass

from lark import Token, Tree

from fuzzyrules.errors import Span
from fuzzyrules.suggest import did_you_mean

CONSTANTS = {"pi": math.pi, "e": math.e, "inf": math.inf}
MAX_MAGNITUDE = 1e300
"""Largest magnitude of a number in a file: sums and differences of such numbers stay finite in evaluation."""
_OPERATORS = {"add": "+", "sub": "-", "mul": "*", "div": "/"}


@dataclass(frozen=True)
class Symbol:
    """A bare name met where a number is expected (a setting value such as `midpoint`)."""

    name: str
    span: Span



class NumberBuilding:
    """The `_Build` methods for numbers (on `base.Base`)."""

    def value(self, node: Tree | Token) -> float | Symbol:
        """Evaluate a constant expression (numbers, pi, e, inf, + - * /, parentheses).

        A bare name is returned as a `Symbol` (a setting value such as `midpoint`); inside arithmetic it
        is an unknown constant. The evaluation is iterative, so a sum of 10,000 terms or `- - - ... 1`
        needs no recursion. NaN means the problem was already reported.
        """
        if isinstance(node, Token):
            return float(node)
        if node.data == "number":  # the common cases first: a number, a negative number
            return float(node.children[0])
        if node.data == "neg" and isinstance(node.children[0], Tree) and node.children[0].data == "number":
            return -float(node.children[0].children[0])
        if node.data == "named_constant":
            return self._constant(node)
        done: dict[int, float] = {}
        stack: list[tuple[Tree | Token, bool]] = [(node, False)]
        while stack:
            n, expanded = stack.pop()
            if isinstance(n, Token):
                done[id(n)] = float(n)
                continue
            kind = n.data
            if kind == "number":
                done[id(n)] = float(n.children[0])
                continue
            if kind == "named_constant":
                v = self._constant(n)
                done[id(n)] = math.nan if isinstance(v, Symbol) and self._unknown(v) else v
                continue
            children = [c for c in n.children if not (isinstance(c, Token) and c.type == "PLUS_MINUS")]
            if not expanded:
                stack.append((n, True))
                stack.extend((c, False) for c in reversed(children))
                continue
            args = [done.pop(id(c)) for c in children]
            done[id(n)] = self._apply(kind, args, n)
        return done[id(node)]

    def _constant(self, node: Tree) -> float | Symbol:
        token = node.children[0]
        if str(token) in CONSTANTS:
            return CONSTANTS[str(token)]
        return Symbol(str(token), self.span(token))

    def _unknown(self, v: Symbol) -> bool:
        self.err(f"unknown constant '{v.name}' (known: {', '.join(CONSTANTS)})", v.span,
                 did_you_mean(v.name, CONSTANTS), code="unknown-constant")
        return True

    def _apply(self, kind: str, args: list[float], node: Tree) -> float:
        """One arithmetic step; NaN operands (already reported) give NaN, a new NaN is reported here."""
        if any(math.isnan(a) for a in args):
            return math.nan
        if kind == "neg":
            return -args[0]
        if kind in ("add", "sub", "mul"):
            a, b = args
            result = a + b if kind == "add" else a - b if kind == "sub" else a * b
        elif kind == "div":
            a, b = args
            if b == 0:
                self.err("division by zero in a constant expression", node, code="number")
                return math.nan
            result = a / b
        else:
            return args[0]  # unary plus, a parenthesised expression or a `?` rule with one child
        if math.isnan(result):
            self.err(f"constant expression is not a number ({a:g} {_OPERATORS[kind]} {b:g})", node,
                     "inf - inf, 0 * inf and inf / inf have no value", code="number")
        return result

    def number(self, node: Tree | Token) -> float | None:
        """A numeric value; a bare name is reported as an unknown constant. None: already reported.

        A finite number beyond `MAX_MAGNITUDE` is an error here (inf is left to the caller, which knows
        what the number is for: a universe bound, a shape parameter, ...).
        """
        v = self.value(node)
        if isinstance(v, Symbol):
            self._unknown(v)
            return None
        if math.isnan(v):
            return None
        if math.isfinite(v) and abs(v) > MAX_MAGNITUDE:
            self.err(f"number {v:g} is too large: magnitudes above {MAX_MAGNITUDE:g} overflow in evaluation", node,
                     "rescale the variable (use other units)", code="number")
            return None
        return v

    def finite(self, node: Tree | Token, what: str) -> float | None:
        """A number that must be finite (a crisp value, a default, a spread); inf is reported."""
        v = self.number(node)
        if v is not None and not math.isfinite(v):
            self.err(f"{what} must be a finite number, got {v:g}", node, code="number")
            return None
        return v

    def numbers(self, nodes) -> list[float] | None:
        values = [self.number(n) for n in nodes]
        return None if any(v is None for v in values) else values
