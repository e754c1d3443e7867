"""`read_fll`: an `.fll` text -> our model, every problem located in the `.fll`.

The reader is the sum of its sections' readers: `lines.Source` (lines, sections, values),
`variables.VariableReading`, `outputs.OutputReading` and `rules.BlockReading`; `engine.Engine`
assembles each engine's controller.
"""

from __future__ import annotations

from pathlib import PurePath

from fuzzyrules.errors import Diagnostic
from fuzzyrules.interop.common import Namer
from fuzzyrules.interop.emit import attach_comments
from fuzzyrules.interop.fll.engine import Engine
from fuzzyrules.interop.fll.lines import Section, Source
from fuzzyrules.interop.fll.names import fl_identifier
from fuzzyrules.interop.fll.outputs import OutputReading
from fuzzyrules.interop.fll.rules import BlockReading
from fuzzyrules.interop.fll.variables import VariableReading
from fuzzyrules.interop.tables import tabulate_document
from fuzzyrules.model.controller import Controller
from fuzzyrules.model.document import Document


class Reader(Source, VariableReading, OutputReading, BlockReading):
    """One pass over one `.fll` text; problems collect in `self.out`, descriptions in `self.comments`."""

    def document(self) -> Document | None:
        engines = self.sections(self.lines())
        if not engines:
            self.err("no engine in the file", self.at(1, 1), "an FLL file starts with 'Engine: NAME'", "fll-syntax")
            return None
        names = Namer("engine", self.out)
        controllers = [c for sections in engines if (c := self.engine(sections, names)) is not None]
        return Document(path=self.path, source=self.text, controllers=tuple(controllers))

    def engine(self, sections: list[Section], names: Namer) -> Controller | None:
        head = sections[0] if sections[0].kind == "Engine" else None
        raw = head.head.value if head is not None else ""
        where = self.at(head.head.number, head.head.value_column, len(raw)) if head else self.at(1, 1)
        if not raw:
            raw = fl_identifier(PurePath(self.path).stem or "engine")
            self.note(f"the engine has no name; the controller is called '{raw}' after the file", where,
                      code="fll-name")
        if fl_identifier(raw) != raw:
            self.warn(f"fuzzylite reads the name '{raw}' as '{fl_identifier(raw)}'", where, code="import-rename")
        name = names(fl_identifier(raw), where)
        if head is not None:
            description = self.single(head).get("description")
            if description is not None:
                self.comments[("controller", name)] = description.value
        engine = Engine(name, where)
        variables = Namer("variable", self.out)
        for section in sections:
            if section.kind in ("InputVariable", "OutputVariable"):
                self.variable(section, engine, variables)
        for v in engine.all:  # every variable is known by now: a Linear term names the inputs
            v.terms = self.terms(v, engine)
            if v.role == "output":
                self.output_settings(v, v.terms)
        blocks = [self.rule_block(s, engine) for s in sections if s.kind == "RuleBlock"]
        return engine.controller(self, [b for b in blocks if b is not None])


def read_fll(text: str, path: str = "<fll>") -> tuple[Document | None, list[Diagnostic]]:
    """An `.fll` text -> our model (None on errors) and every problem, located in the `.fll`.

    The model's rule blocks that form inference matrices are tables already (`tabulate_document`), so
    emitting it and reading the text back gives the same model. The engines' descriptions go along as
    comments for `emit_document`.
    """
    from fuzzyrules.checks import check

    reader = Reader(text.removeprefix("\ufeff"), path)
    document = reader.document()
    if document is None or any(d.severity == "error" for d in reader.out):
        return None, reader.out
    document = tabulate_document(document)
    problems = [d for d in check(document) if d.severity == "error"]
    if problems:
        return None, [*reader.out, *problems]
    return attach_comments(document, reader.comments), reader.out
