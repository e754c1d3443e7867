"""Variable declarations: names and name ranges (`ir0 .. ir7`), universes, units and an output's own lines."""

from __future__ import annotations

import math
import re

from lark import Token, Tree

from fuzzyrules.model.base import Ref
from fuzzyrules.model.variables import Variable

MAX_RANGE = 10_000
"""Most names one `a0 .. aN` range may expand to."""


class VariableBuilding:
    """The `_Build` methods for variables (on `base.Base`, `numbers`, `settings` and `terms`)."""

    def names(self, tree: Tree) -> list[Ref]:
        out: list[Ref] = []
        for item in tree.children:
            if isinstance(item, Token):
                out.append(self.ref(item))
            else:
                out.extend(self.name_range(item))
        return out

    def name_range(self, tree: Tree) -> list[Ref]:
        """`ir0 .. ir7` -> ir0, ir1, ..., ir7 (same prefix, increasing integer suffix)."""
        first, last = tree.children
        m1, m2 = re.fullmatch(r"(.*?)(\d{1,18})", str(first)), re.fullmatch(r"(.*?)(\d{1,18})", str(last))
        if m1 and m2 and m1[1] == m2[1] and int(m2[2]) - int(m1[2]) >= MAX_RANGE:
            self.err(f"name range '{first} .. {last}' has more than {MAX_RANGE} names", tree, code="range")
            return [self.ref(first)]
        if not m1 or not m2 or m1[1] != m2[1] or int(m2[2]) < int(m1[2]):
            self.err(f"bad name range '{first} .. {last}'", tree,
                     "a range is written like 'ir0 .. ir7': the same prefix and increasing numbers", code="range")
            return [self.ref(first)]
        span = self.span(tree)
        return [Ref(name=f"{m1[1]}{i}", span=span) for i in range(int(m1[2]), int(m2[2]) + 1)]

    def variables(self, tree: Tree, role: str) -> list[Variable]:
        names_tree, universe, unit, term_block = tree.children
        bounds = self.numbers(universe.children) or [0.0, 1.0]
        lo, hi = bounds
        unit_text = "/".join(str(t) for t in unit.children) if unit is not None else None
        items = term_block.children if term_block is not None else ()
        terms = tuple(self.term(t) for t in items if t.data == "term")
        options = self.variable_options([t for t in items if t.data != "term"], role)
        out = []
        for ref in self.names(names_tree):
            var = self.make(Variable, tree, name=ref.name, role=role, lo=lo, hi=hi, unit=unit_text, terms=terms,
                            **options)
            out.append(var.model_copy(update={"span": ref.span}))
        if not (math.isfinite(lo) and math.isfinite(hi)):
            self.err(f"universe of '{out[0].name}' must be finite, got [{lo:g}, {hi:g}]", universe,
                     "centroids, clamping and coverage need finite bounds", code="universe")
        elif lo > hi:
            self.err(f"universe of '{out[0].name}' is empty: lo={lo:g} > hi={hi:g}", universe,
                     "write the universe as [lo, hi] with lo < hi", code="universe")
        return out

    def variable_options(self, items: list[Tree], role: str) -> dict[str, object]:
        """An output's own lines: `defuzzify D(...)`, `aggregation S`, `lock previous`, `lock range`; an
        input's `outside clamp | extrapolate`."""
        options: dict[str, object] = {}
        seen: set[str] = set()
        for item in items:
            if item.data == "outside_option":
                what = str(item.children[0])
                if role != "input":
                    self.err("'outside' applies to inputs, not outputs", item,
                             "an output's value is clipped to its universe with 'lock range'",
                             code="unknown-setting")
                elif what not in ("clamp", "extrapolate"):
                    self.err(f"unknown outside policy '{what}'", item.children[0],
                             "write 'outside clamp' (the default) or 'outside extrapolate'",
                             code="unknown-setting")
                elif "outside" in seen:
                    self.err("'outside' is given twice for one input", item, code="duplicate")
                else:
                    seen.add("outside")
                    options["outside"] = what
                continue
            if item.data == "lock_option":
                what = str(item.children[0])
                if what not in ("previous", "range"):
                    self.err(f"unknown lock '{what}'", item.children[0], "write 'lock previous' or 'lock range'",
                             code="unknown-setting")
                    continue
                key = f"lock_{what}"
            else:
                key = str(item.children[0])
                if key not in ("defuzzify", "aggregation"):
                    self.err(f"'{key}' cannot be set on a variable", item.children[0],
                             "an output sets its own 'defuzzify' and 'aggregation'; the operators belong to "
                             "the controller or a rules block", code="unknown-setting")
                    continue
            if role != "output":
                self.err(f"'{key.replace('_', ' ')}' applies to outputs, not inputs", item,
                         "an input's own line is 'outside clamp' or 'outside extrapolate'",
                         code="unknown-setting")
                continue
            if key in seen:
                self.err(f"'{key.replace('_', ' ')}' is given twice for one output", item, code="duplicate")
            seen.add(key)
            options.update({key: True} if key.startswith("lock_") else self.setting(item))
        return options
