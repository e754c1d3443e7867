"""`read_fcl`: an FCL text -> our model, every problem located in the `.fcl`.

The reader is the sum of `tokens.Tokens` (tokens and their steps), `variables.VariableReading`,
`rules.RuleReading` and `controller.ControllerAssembly`; this module reads the file and its function blocks.
"""

from __future__ import annotations

from fuzzyrules.errors import Diagnostic, Span, error
from fuzzyrules.interop.common import Namer, identifiers
from fuzzyrules.interop.fcl.controller import ControllerAssembly
from fuzzyrules.interop.fcl.rules import RuleReading
from fuzzyrules.interop.fcl.tokens import SECTIONS, Syntax, Tokens
from fuzzyrules.interop.fcl.variables import VariableReading
from fuzzyrules.interop.reading import read_guarded
from fuzzyrules.model.controller import Controller
from fuzzyrules.model.document import Document


class Reader(Tokens, VariableReading, RuleReading, ControllerAssembly):
    """A recursive-descent reader of one FCL text; every problem goes to `self.out`."""

    def document(self) -> Document | None:
        controllers = []
        while self.tok.kind != "end":
            try:
                if not self.at("FUNCTION_BLOCK"):
                    self.expect("FUNCTION_BLOCK")
                controllers.append(self.block())
            except Syntax:
                self.recover("FUNCTION_BLOCK")
                if self.at(";"):
                    self.next()
                while self.tok.kind != "end" and not self.at("FUNCTION_BLOCK"):
                    self.next()
        if not controllers and not any(d.severity == "error" for d in self.out):
            self.out.append(error("no FUNCTION_BLOCK in this file", Span.point(self.path, 1, 1),
                                  code="import-syntax"))
        names = Namer("function block", self.out)
        controllers = [identifiers(c, self.out).model_copy(update={"name": names(c.name, c.span)})
                       for c in controllers]
        return Document(path=self.path, source=self.text, controllers=tuple(controllers))

    def block(self) -> Controller:
        start = self.expect("FUNCTION_BLOCK")
        name = self.next().text if self.tok.kind == "name" and not self.at(*SECTIONS) else "function_block"
        self.declared: dict[str, tuple[str, Span, tuple[float, float] | None]] = {}
        self.variables: dict[str, dict] = {}
        blocks: list[dict] = []
        while not self.at("END_FUNCTION_BLOCK"):
            if self.tok.kind == "end":
                self.expect("END_FUNCTION_BLOCK")
            try:
                if self.at("VAR_INPUT", "VAR_OUTPUT"):
                    self.declarations()
                elif self.at("FUZZIFY", "DEFUZZIFY"):
                    self.fuzzify()
                elif self.at("RULEBLOCK"):
                    blocks.append(self.ruleblock())
                else:
                    self.expect(*SECTIONS, what="VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or "
                                                 "END_FUNCTION_BLOCK")
            except Syntax:
                self.recover(*SECTIONS)
        self.next()
        return self.controller(name, start.span, blocks)


def read_fcl(text: str, path: str = "<fcl>") -> tuple[Document | None, list[Diagnostic]]:
    """An FCL text -> our model and every problem, located in the `.fcl` (None on errors)."""
    reader = Reader(text.removeprefix("\ufeff"), path)
    return read_guarded(reader, path, (KeyError, IndexError, ValueError, TypeError))
