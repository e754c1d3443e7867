"""What every builder of the model stands on: the file's path, its diagnostics, spans and validated nodes."""

from __future__ import annotations

from lark import Token, Tree
from pydantic import ValidationError

from fuzzyrules.errors import Diagnostic, Span, error
from fuzzyrules.model.base import Ref


class Base:
    """One pass over the tree of one file; collects diagnostics in `self.diagnostics`."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.diagnostics: list[Diagnostic] = []

    # ------------------------------------------------------------ spans and small helpers
    def span(self, node: Tree | Token) -> Span | None:
        if isinstance(node, Token):
            if node.line is None:
                return None
            return Span(self.path, node.line, node.column, node.end_line, node.end_column)
        meta = node.meta
        if getattr(meta, "empty", True):
            return None
        return Span(self.path, meta.line, meta.column, meta.end_line, meta.end_column)

    def ref(self, token: Token) -> Ref:
        return Ref(name=str(token), span=self.span(token))

    def err(self, message: str, where: Tree | Token | Span | None, hint: str | None = None, code: str = "") -> None:
        span = where if isinstance(where, Span) or where is None else self.span(where)
        self.diagnostics.append(error(message, span, hint, code))

    def make(self, cls: type, where: Tree | Token, **fields):
        """Build a validated node; on failure report every validation message and keep it unvalidated."""
        span = self.span(where)
        try:
            return cls(span=span, **fields)
        except ValidationError as exc:
            for problem in exc.errors():
                message = str(problem["msg"]).removeprefix("Value error, ")
                self.err(message, span, code="parameter")
            return cls.unchecked(span=span, **fields)

