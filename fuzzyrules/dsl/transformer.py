"""Lark tree -> model `Document`, keeping a source span on every node.

Building never stops at the first problem: each one becomes a located diagnostic, and a node whose
parameters are invalid is kept unvalidated (`model_construct`) so that later checks still see it.
The builder joins one mixin a section of the language (`fuzzyrules.dsl.builders`); this module builds the
document and its controllers.
"""

from __future__ import annotations

from lark import Tree

from fuzzyrules.dsl.builders.base import Base
from fuzzyrules.dsl.builders.numbers import CONSTANTS, MAX_MAGNITUDE, NumberBuilding
from fuzzyrules.dsl.builders.rules import MAX_NESTING, RuleBuilding
from fuzzyrules.dsl.builders.settings import MAX_RESOLUTION, SETTING_FIELDS, SettingBuilding
from fuzzyrules.dsl.builders.systems import SystemBuilding
from fuzzyrules.dsl.builders.terms import TermBuilding
from fuzzyrules.dsl.builders.variables import MAX_RANGE, VariableBuilding
from fuzzyrules.errors import Diagnostic
from fuzzyrules.model.controller import Controller, NoFireError, Settings
from fuzzyrules.model.document import Document, Use

__all__ = ["CONSTANTS", "MAX_MAGNITUDE", "MAX_NESTING", "MAX_RANGE", "MAX_RESOLUTION", "transform"]


class _Build(Base, NumberBuilding, SettingBuilding, VariableBuilding, TermBuilding, RuleBuilding, SystemBuilding):
    """One pass over the tree of one file; collects diagnostics in `self.diagnostics`."""

    def document(self, tree: Tree, text: str) -> Document:
        uses, controllers, systems = [], [], []
        for item in tree.children:
            if item.data == "use":
                uses.append(Use(path=str(item.children[0])[1:-1], span=self.span(item)))
            elif item.data == "controller":
                controllers.append(self.controller(item))
            else:
                systems.append(self.system(item))
        return Document(
            path=self.path, source=text, uses=tuple(uses), controllers=tuple(controllers), systems=tuple(systems),
            span=self.span(tree),
        )

    # ------------------------------------------------------------ controllers
    def controller(self, tree: Tree) -> Controller:
        name, *items = tree.children
        settings: dict[str, object] = {}
        seen: dict[str, Tree] = {}
        no_fire = None
        inputs, outputs, body = [], [], []
        for item in items:
            kind = item.data
            if kind == "setting":
                key = str(item.children[0])
                if key in seen:
                    self.err(f"setting '{key}' is given twice in controller '{name}'", item, code="duplicate")
                seen[key] = item
                settings.update(self.setting(item))
            elif kind == "no_fire":
                if no_fire is not None:
                    self.err(f"'when no rule fires' is given twice in controller '{name}'", item, code="duplicate")
                no_fire = self.no_fire(item)
            elif kind == "input_decl":
                inputs.extend(self.variables(item, "input"))
            elif kind == "output_decl":
                outputs.extend(self.variables(item, "output"))
            elif kind == "rules_block":
                body.append(self.rules_block(item, str(name)))
            elif kind == "table":
                body.append(self.table(item))
        lines = {field: self.span(seen[key]) for key, field in SETTING_FIELDS.items() if key in seen}
        if "defuzzify" in seen:  # its options are on its line
            lines.update(resolution=lines["defuzzifier"], sampling=lines["defuzzifier"])
        return Controller(
            name=str(name), settings=self.make(Settings, tree, lines=lines, **settings),
            no_fire=no_fire or NoFireError(),
            inputs=tuple(inputs), outputs=tuple(outputs), body=tuple(body), span=self.span(name),
        )


def transform(tree: Tree, text: str, path: str) -> tuple[Document, list[Diagnostic]]:
    """Build the model of one file from its parse tree; returns it with the problems met on the way."""
    build = _Build(path)
    document = build.document(tree, text)
    return document, build.diagnostics
