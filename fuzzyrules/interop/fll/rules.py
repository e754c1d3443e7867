"""Reading FLL rule blocks: their operators and activation, and each `rule:` line.

fuzzylite's rule language: `if ANTECEDENT then CONSEQUENT [with WEIGHT]`, `and` binding tighter than
`or`, hedges before a term, `any` ending a proposition; rules name variables and terms the way fuzzylite
spells them (`fl_identifier`), which the parser maps to the model's names.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from fuzzyrules.errors import Span
from fuzzyrules.interop.common import make
from fuzzyrules.interop.fll.engine import Block
from fuzzyrules.interop.fll.lines import Token
from fuzzyrules.interop.fll.names import ACTIVATIONS, COMPARATORS, S_NORMS, T_NORMS
from fuzzyrules.interop.reading import unknown_name
from fuzzyrules.model.base import Ref
from fuzzyrules.model.rules import HEDGES, Activation, AndExpr, Assignment, OrExpr, Proposition, Rule
from fuzzyrules.suggest import did_you_mean

if TYPE_CHECKING:
    from fuzzyrules.interop.fll.engine import Engine, VariableInfo
    from fuzzyrules.interop.fll.lines import Line, Section


class BlockReading:
    """The `Reader`'s methods for `RuleBlock:` sections (on `lines.Source`)."""

    def rule_block(self, section: Section, engine: Engine) -> Block | None:
        keys = self.single(section)
        head = section.head
        if not self.boolean(keys.get("enabled"), True):
            self.warn(f"rule block '{head.value}' is disabled: it is left out", self.line_span(head),
                      "fuzzylite does not evaluate disabled rule blocks", "fll-disabled")
            return None
        block = Block(head=head, keys=keys)
        block.t_norm = self.norm(keys.get("conjunction"), T_NORMS, "conjunction")
        block.s_norm = self.norm(keys.get("disjunction"), S_NORMS, "disjunction")
        block.implication = self.norm(keys.get("implication"), T_NORMS, "implication")
        block.activation = self.activation(keys.get("activation"), head)
        for line in section.lines:
            if line.key == "rule":
                parsed = self.rule(line, engine)
                if parsed is not None:
                    block.rules.append(parsed[0])
                    block.tokens.append(parsed[1])
        text = "rule block" + (f" '{head.value}'" if head.value else "")
        description = keys.get("description")
        block.comment = f"{text}: {description.value}" if description is not None else (
            text if head.value else None)
        return block

    def activation(self, line: Line | None, head: Line) -> Activation:
        if line is None or line.value in ("", "none"):
            where = self.value_span(line) if line is not None else self.line_span(head)
            self.warn("the rule block has no activation method; General is assumed", where,
                      "fuzzylite needs one: add 'activation: General'", "fll-activation")
            return Activation()
        (name, column), *params = line.words()
        if name not in ACTIVATIONS:
            self.out.append(unknown_name("activation", name, ACTIVATIONS, self.at(line.number, column, len(name)),
                                    "fll-name"))
            return Activation()
        kind = ACTIVATIONS[name]
        span = self.value_span(line)
        expected = {"first": 2, "last": 2, "highest": 1, "lowest": 1, "threshold": 2}.get(kind, 0)
        if params and len(params) != expected:
            self.err(f"{name} takes {expected or 'no'} parameters, got {len(params)}", span, code="fll-arity")
            return Activation(kind=kind)
        fields: dict[str, object] = {"kind": kind}
        if kind == "threshold":
            fields["comparison"] = "gt"  # fuzzylite's default comparator is '>'
        if params and kind in ("first", "last", "highest", "lowest"):
            text, column = params[0]
            if not re.fullmatch(r"\d+", text) or int(text) < 1:
                self.err(f"{name} rules must be a whole number >= 1, got '{text}'",
                         self.at(line.number, column, len(text)), code="fll-value")
            else:
                fields["rules"] = int(text)
        if params and kind in ("first", "last"):
            text, column = params[1]
            v = self.number(text, line.number, column, f"{name} threshold")
            if v is not None:
                fields["threshold"] = v
        if params and kind == "threshold":
            (op, op_column), (text, column) = params
            if op not in COMPARATORS:
                self.err(f"unknown comparator '{op}' (known: {', '.join(COMPARATORS)})",
                         self.at(line.number, op_column, len(op)), code="fll-value")
            else:
                fields["comparison"] = COMPARATORS[op]
            v = self.number(text, line.number, column, "Threshold threshold")
            if v is not None:
                fields["threshold"] = v
        return make(Activation, span, self.out, name, **fields)

    def rule(self, line: Line, engine: Engine) -> tuple[Rule, list[Token]] | None:
        """A rule and the tokens of its condition (to locate an `and` / `or` that its block cannot take)."""
        tokens = [Token(m.group(), line.number, line.value_column + m.start())
                  for m in re.finditer(r"[()]|[^\s()]+", line.value)]
        span = self.value_span(line)
        if not tokens:
            self.err("empty rule", self.line_span(line), "write 'rule: if X is A then Y is B'", "fll-rule")
            return None
        parser = RuleParser(tokens, engine, self.path, span)
        try:
            result = parser.rule()
            for message, token in parser.notes:
                self.note(message, self.at(token.line, token.column, len(token.text)))
            return result
        except RuleError as e:
            where = self.at(e.token.line, e.token.column, len(e.token.text)) if e.token is not None else span
            self.err(e.message, where, e.hint, "fll-rule")
            return None


class RuleError(Exception):
    def __init__(self, message: str, token: Token | None, hint: str | None = None) -> None:
        super().__init__(message)
        self.message, self.token, self.hint = message, token, hint


class RuleParser:
    """`if ANTECEDENT then CONSEQUENT [with WEIGHT]` with fuzzylite's precedence (`and` over `or`)."""

    def __init__(self, tokens: list[Token], engine: Engine, path: str, span: Span) -> None:
        self.tokens, self.engine, self.path, self.span = tokens, engine, path, span
        self.pos = 0
        self.stop = len(tokens)
        self.notes: list[tuple[str, Token]] = []  # (message, where): for the reader to report

    def peek(self) -> Token | None:
        return self.tokens[self.pos] if self.pos < self.stop else None

    def take(self, what: str) -> Token:
        token = self.peek()
        if token is None:
            last = self.tokens[self.stop - 1] if self.stop else None
            raise RuleError(f"expected {what} after '{last.text if last else 'if'}'", last)
        self.pos += 1
        return token

    def ref(self, token: Token) -> Ref:
        return Ref(name=token.text, span=Span.point(self.path, token.line, token.column, len(token.text)))

    def rule(self) -> tuple[Rule, list[Token]]:
        words = [t.text for t in self.tokens]
        if not words or words[0] != "if":
            raise RuleError("a rule starts with 'if'", self.tokens[0] if self.tokens else None)
        if "then" not in words:
            raise RuleError("rule has no 'then'", self.tokens[-1])
        then = words.index("then")
        with_at = words.index("with", then) if "with" in words[then:] else len(words)
        antecedent_tokens = self.tokens[1:then]
        self.pos, self.stop = 1, then
        if not antecedent_tokens:
            raise RuleError("rule has no condition", self.tokens[then])
        antecedent = self.disjunction()
        if self.pos < self.stop:
            raise RuleError(f"unexpected '{self.tokens[self.pos].text}'", self.tokens[self.pos],
                             "expected 'and', 'or' or 'then'")
        self.pos, self.stop = then + 1, with_at
        consequents = self.consequents()
        weight = 1.0
        if with_at < len(words):
            rest = self.tokens[with_at + 1:]
            if len(rest) != 1:
                raise RuleError("'with' takes one weight", rest[1] if rest else self.tokens[with_at])
            try:
                weight = float(rest[0].text)
            except ValueError:
                raise RuleError(f"rule weight must be a number, got '{rest[0].text}'", rest[0]) from None
            if not 0 <= weight <= 1:
                raise RuleError(f"rule weight must lie in [0, 1], got {rest[0].text}", rest[0])
        rule = Rule(antecedent=antecedent, consequents=tuple(consequents), weight=weight, span=self.span)
        return rule, antecedent_tokens

    def disjunction(self):
        operands = [self.conjunction()]
        while (t := self.peek()) is not None and t.text == "or":
            self.pos += 1
            operands.append(self.conjunction())
        return operands[0] if len(operands) == 1 else OrExpr(operands=tuple(_flat(operands, OrExpr)))

    def conjunction(self):
        operands = [self.atom()]
        while (t := self.peek()) is not None and t.text == "and":
            self.pos += 1
            operands.append(self.atom())
        return operands[0] if len(operands) == 1 else AndExpr(operands=tuple(_flat(operands, AndExpr)))

    def atom(self):
        token = self.take("a variable or '('")
        if token.text == "(":
            inner = self.disjunction()
            close = self.take("')'")
            if close.text != ")":
                raise RuleError(f"expected ')', but found '{close.text}'", close)
            return inner
        var = self.engine.find(token.text)
        if var is None:
            names = [v.fl_name for v in self.engine.all]
            raise RuleError(f"unknown variable '{token.text}' (known: {', '.join(names)})", token,
                             did_you_mean(token.text, names))
        is_ = self.take("'is'")
        if is_.text != "is":
            raise RuleError(f"expected 'is', but found '{is_.text}'", is_)
        hedges = []
        while (t := self.peek()) is not None and t.text in HEDGES:
            self.pos += 1
            hedges.append(t.text)
            if t.text == "any":  # as in fuzzylite, `any` ends the proposition
                return Proposition(variable=self.var_ref(var, token), term=None, hedges=tuple(hedges),
                                   span=self.ref(token).span)
        term = self.take("a term")
        return Proposition(variable=self.var_ref(var, token), term=self.term(var, term), hedges=tuple(hedges),
                           span=self.ref(token).span)

    def var_ref(self, var: VariableInfo, token: Token) -> Ref:
        return Ref(name=var.name, span=self.ref(token).span)

    def term(self, var: VariableInfo, token: Token) -> Ref:
        name = var.term_names.get(token.text)
        if name is None:
            known = list(var.term_names)
            raise RuleError(f"unknown term '{token.text}' of variable '{var.fl_name}' (known: "
                             f"{', '.join(known) or 'none'})", token, did_you_mean(token.text, known))
        return Ref(name=name, span=self.ref(token).span)

    def consequents(self) -> list[Assignment]:
        out = []
        while True:
            token = self.take("an output variable")
            var = self.engine.find(token.text)
            if var is None or var.role != "output":
                names = [v.fl_name for v in self.engine.outputs]
                raise RuleError(f"'{token.text}' is not an output variable (known: {', '.join(names)})", token,
                                 did_you_mean(token.text, names))
            is_ = self.take("'is'")
            if is_.text != "is":
                raise RuleError(f"expected 'is', but found '{is_.text}'", is_)
            term = self.take("a term")
            hedges = []
            while term.text in HEDGES:
                if term.text == "any":
                    raise RuleError("'any' cannot modify a consequent", term)
                hedges.append(term.text)
                term = self.take("a term")
            # fuzzylite applies a consequent's hedges to the rule's degree and keeps the result for the
            # conclusions after it (Consequent.modify): spelled out, each carries the hedges before it too.
            carried = tuple(hedges) + (out[-1].hedges if out else ())
            if out and out[-1].hedges:
                self.notes.append((f"fuzzylite applies the hedges of a conclusion to the later conclusions of the "
                                   f"rule too: '{var.fl_name} is {' '.join(carried)} {term.text}' says so", token))
            out.append(Assignment(variable=self.var_ref(var, token), term=self.term(var, term), hedges=carried,
                                  span=self.ref(token).span))
            nxt = self.peek()
            if nxt is None:
                return out
            if nxt.text != "and":
                raise RuleError(f"expected 'and' or 'with', but found '{nxt.text}'", nxt)
            self.pos += 1


def _flat(operands: list, kind: type) -> list:
    """`(a and b) and c` as `a and b and c`: fuzzylite folds left, T(T(a, b), c), so only a leading group of
    the same operator merges; `a and (b and c)`, T(a, T(b, c)), keeps its group (the norms are associative
    only in exact arithmetic, and not at all with degrees above 1)."""
    first = operands[0]
    return [*(first.operands if isinstance(first, kind) else [first]), *operands[1:]]

