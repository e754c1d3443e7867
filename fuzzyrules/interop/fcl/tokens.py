"""FCL text as tokens, and the recursive-descent reader's token-level steps (expect, names, numbers, recovery).

Keywords are case-insensitive (`Tok.key`); names keep their case. A token the grammar does not allow is
an error at it (`Syntax`), after which the reader skips to the next `;` or section.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from fuzzyrules.errors import Diagnostic, Span, error

TOKEN = re.compile(r"""(?P<ws>\s+)|(?P<comment>//[^\n]*|/\*.*?\*/|\(\*.*?\*\))
    |(?P<number>(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)
    |(?P<op>:=|\.\.|[:;(),=+\-*/^])|(?P<bad>.)""", re.DOTALL | re.VERBOSE)


@dataclass
class Tok:
    kind: str  # number | name | op | end
    text: str
    span: Span

    def key(self) -> str:
        return self.text.upper() if self.kind == "name" else self.text


class Syntax(Exception):
    """A token the grammar does not allow here; the reader skips to the next ';' or END_."""


SECTIONS = ("VAR_INPUT", "VAR_OUTPUT", "FUZZIFY", "DEFUZZIFY", "RULEBLOCK", "END_FUNCTION_BLOCK")

class Tokens:
    """One FCL text as tokens and a position in them; every problem goes to `self.out`."""

    def __init__(self, text: str, path: str) -> None:
        self.text, self.path = text, path
        self.out: list[Diagnostic] = []
        self.toks = self.lex()
        self.i = 0

    def lex(self) -> list[Tok]:
        toks, line, start = [], 1, 0
        for m in TOKEN.finditer(self.text):
            kind = m.lastgroup
            col = m.start() - start + 1
            span = Span(self.path, line, col, line, col + len(m.group()))
            if kind == "bad":
                self.out.append(error(f"unexpected character {m.group()!r}", span, code="import-syntax"))
            elif kind in ("number", "name", "op"):
                toks.append(Tok(kind, m.group(), span))
            newlines = m.group().count("\n")
            if newlines:
                line += newlines
                start = m.start() + m.group().rindex("\n") + 1
        end = Span(self.path, line, len(self.text) - start + 1, line, len(self.text) - start + 2)
        toks.append(Tok("end", "", end))
        return toks

    @property
    def tok(self) -> Tok:
        return self.toks[self.i]

    def next(self) -> Tok:
        t = self.toks[self.i]
        self.i = min(self.i + 1, len(self.toks) - 1)
        return t

    def at(self, *keys: str) -> bool:
        return self.tok.key() in keys

    def expect(self, *keys: str, what: str | None = None) -> Tok:
        if not self.at(*keys):
            found = f"'{self.tok.text}'" if self.tok.kind != "end" else "the end of the file"
            self.out.append(error(f"expected {what or ' or '.join(repr(k) for k in keys)}, but found {found}",
                                  self.tok.span, code="import-syntax"))
            raise Syntax
        return self.next()

    def name(self, what: str) -> Tok:
        if self.tok.kind != "name":
            found = f"'{self.tok.text}'" if self.tok.kind != "end" else "the end of the file"
            self.out.append(error(f"expected {what}, but found {found}", self.tok.span, code="import-syntax"))
            raise Syntax
        return self.next()

    def signed(self, what: str) -> float:
        sign = -1.0 if self.at("-") else 1.0
        if self.at("-", "+"):
            self.next()
        if self.tok.kind != "number":
            found = f"'{self.tok.text}'" if self.tok.kind != "end" else "the end of the file"
            self.out.append(error(f"expected a number for {what}, but found {found}", self.tok.span,
                                  "jFuzzyLogic's variable-valued parameters are not supported"
                                  if self.tok.kind == "name" else None, "import-syntax"))
            raise Syntax
        return sign * float(self.next().text)

    def recover(self, *ends: str) -> None:
        """Skip past the next ';' (or up to one of `ends`) after a syntax error."""
        while self.tok.kind != "end" and not self.at(";", *ends):
            self.next()
        if self.at(";"):
            self.next()
    def span_from(self, start: Tok) -> Span:
        """From the start of `start` to the end of the last token taken."""
        last = self.toks[max(self.i - 1, 0)].span
        return Span(self.path, start.span.line, start.span.column, last.end_line, last.end_column)
