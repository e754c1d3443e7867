"""What the FLL reader learns of one engine, and its assembly into a `Controller`.

fuzzylite keeps operators where we keep them differently: what most outputs (rule blocks) share becomes
the controller's line, the others their own lines (`Engine.output_settings`, `Engine.block_settings`).
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from fuzzyrules.errors import Span
from fuzzyrules.interop.common import make
from fuzzyrules.model import terms as mt
from fuzzyrules.model.base import Ref
from fuzzyrules.model.controller import (
    INTEGRAL_DEFUZZIFIERS, Controller, DefaultValue, NoFireDefault, NoFireError, Settings,
)
from fuzzyrules.model.rules import Activation, Rule, RulesBlock
from fuzzyrules.model.variables import Variable

if TYPE_CHECKING:
    from fuzzyrules.interop.fll.lines import Line, Source, Token


@dataclass
class VariableInfo:
    """What the reader learns about one variable before the controller is assembled."""

    name: str
    role: str
    span: Span
    keys: dict[str, Line]
    fl_name: str
    enabled: bool = True
    lock_range: bool = False
    lock_range_line: Line | None = None
    lock_previous: bool = False
    default: float = math.nan
    fields: dict = field(default_factory=dict)
    term_lines: list[Line] = field(default_factory=list)
    term_names: dict[str, str] = field(default_factory=dict)  # fuzzylite name -> ours
    kinds: dict[str, str] = field(default_factory=dict)  # our term name -> fuzzylite kind
    terms: list[mt.Term] = field(default_factory=list)
    defuzzifier: str | None = None
    resolution: int | None = None
    aggregation: str | None = None


@dataclass
class Block:
    head: Line
    keys: dict[str, Line]
    t_norm: str | None = None
    s_norm: str | None = None
    implication: str | None = None
    activation: Activation = field(default_factory=Activation)
    rules: list[Rule] = field(default_factory=list)
    tokens: list[list[Token]] = field(default_factory=list)  # each rule's condition tokens
    comment: str | None = None


def _key(value: object) -> object:
    """A hashable stand-in for comparing settings (an Activation node also carries its span)."""
    return value.model_dump_json() if isinstance(value, Activation) else value


def _majority(values: list) -> object:
    """The value more than half of `values` share, else None (each then keeps its own line)."""
    if not values:
        return None
    value, count = Counter(values).most_common(1)[0]
    return value if 2 * count > len(values) else None


class Engine:
    """The variables of one engine while it is read; `controller` assembles the model."""

    def __init__(self, name: str, span: Span) -> None:
        self.name, self.span = name, span
        self.all: list[VariableInfo] = []

    @property
    def inputs(self) -> list[VariableInfo]:
        return [v for v in self.all if v.role == "input"]

    @property
    def outputs(self) -> list[VariableInfo]:
        return [v for v in self.all if v.role == "output"]

    def find(self, fl_name: str) -> VariableInfo | None:
        return next((v for v in self.all if v.fl_name == fl_name), None)

    def controller(self, reader: Source, blocks: list[Block]) -> Controller:
        reader_checks(reader, blocks, self.outputs)
        self.disabled(reader, blocks)
        outputs = [v for v in self.outputs if v.enabled]
        settings, per_output = self.output_settings(outputs)
        settings.update(self.block_settings(blocks))
        built = make(Settings, None, reader.out, "settings", **settings)
        # fuzzylite clamps an input only with lock-range; otherwise its terms are evaluated where it is
        inputs = tuple(make(Variable, v.span, reader.out, f"variable '{v.name}'", terms=tuple(v.terms),
                            outside="clamp" if v.lock_range else "extrapolate", **v.fields)
                       for v in self.inputs)
        outs = tuple(make(Variable, v.span, reader.out, f"variable '{v.name}'", terms=tuple(v.terms),
                          lock_previous=v.lock_previous, lock_range=v.lock_range, **v.fields, **per_output[v.name])
                     for v in outputs)
        defaults = tuple(DefaultValue(variable=Ref(name=v.name, span=v.span), value=v.default, span=v.span)
                         for v in outputs)
        body = []
        for block in blocks:
            if block.comment:
                reader.comments[("rules", self.name, len(body))] = block.comment
            own = {}
            for key in ("t_norm", "s_norm", "implication", "activation"):
                value = getattr(block, key)
                own[key] = value if value is not None and _key(value) != _key(getattr(built, key)) else None
            body.append(RulesBlock(rules=tuple(block.rules), span=reader.line_span(block.head), **own))
        return make(Controller, self.span, reader.out, f"engine '{self.name}'", name=self.name, settings=built,
                    no_fire=NoFireDefault(values=defaults) if defaults else NoFireError(), inputs=inputs,
                    outputs=outs, body=tuple(body))

    def disabled(self, reader: Source, blocks: list[Block]) -> None:
        """Disabled outputs are left out with the consequents that set them; a disabled input in a rule
        (fuzzylite gives its propositions 0) cannot be expressed."""
        for v in self.all:
            if v.enabled:
                continue
            line = v.keys["enabled"]
            if v.role == "output":
                reader.warn(f"output '{v.name}' is disabled: it is left out, with the rules' assignments to it",
                            reader.line_span(line), "fuzzylite neither evaluates nor defuzzifies it", "fll-disabled")
            used = [r for b in blocks for r in b.rules for p in r.propositions() if p.variable.name == v.name]
            if used:
                reader.err(f"disabled {v.role} '{v.name}' is used in a rule condition, which fuzzylite then "
                           "takes as 0: fuzzyrules cannot express that", used[0].span,
                           f"enable '{v.name}' or remove the rules that test it", "fll-disabled")
            elif v.role == "input":
                reader.warn(f"input '{v.name}' is disabled and no rule tests it: it is left out",
                            reader.line_span(line), code="fll-disabled")
        gone = {v.name for v in self.all if not v.enabled}
        if not gone:
            return
        self.all = [v for v in self.all if v.enabled]
        for b in blocks:
            kept = []
            for r in b.rules:
                consequents = tuple(a for a in r.consequents if a.variable.name not in gone)
                if consequents:
                    kept.append(r.model_copy(update={"consequents": consequents}))
            b.rules = kept

    def output_settings(self, outputs: list[VariableInfo]) -> tuple[dict, dict[str, dict]]:
        """The controller's defuzzify / resolution / aggregation (the most common) and each output's own."""
        settings: dict[str, object] = {}
        defuzzifier = _majority([v.defuzzifier for v in outputs if v.defuzzifier is not None])
        if defuzzifier is not None:
            settings["defuzzifier"] = defuzzifier
            resolution = _majority([v.resolution for v in outputs if v.defuzzifier == defuzzifier and v.resolution])
            if resolution is not None:
                settings["resolution"] = resolution
        aggregations = [v.aggregation for v in outputs]
        if None not in aggregations and _majority(aggregations) is not None:
            settings["aggregation"] = _majority(aggregations)
        default = Settings()
        per_output = {}
        for v in outputs:
            own: dict[str, object] = {}
            if v.defuzzifier is not None and v.defuzzifier != settings.get("defuzzifier", default.defuzzifier):
                own["defuzzifier"] = v.defuzzifier
                if v.resolution is not None:
                    own["resolution"] = v.resolution
            elif v.resolution is not None and v.resolution != settings.get("resolution", default.resolution):
                own["defuzzifier"], own["resolution"] = v.defuzzifier, v.resolution
            if v.aggregation is not None and v.aggregation != settings.get("aggregation"):
                own["aggregation"] = v.aggregation
            per_output[v.name] = own
        return settings, per_output

    @staticmethod
    def block_settings(blocks: list[Block]) -> dict:
        """The controller's and / or / implication / activation: what most rule blocks that state one share."""
        out: dict[str, object] = {}
        for key in ("t_norm", "s_norm", "implication", "activation"):
            values = {_key(getattr(b, key)): getattr(b, key) for b in blocks if getattr(b, key) is not None}
            common = _majority([_key(getattr(b, key)) for b in blocks if getattr(b, key) is not None])
            if common is not None:
                out[key] = values[common]
        return out


def reader_checks(reader: Source, blocks: list[Block], outputs: list[VariableInfo]) -> None:
    """What fuzzylite would refuse at evaluation: an `and` / `or` under `none`, an implication missing
    where a rule sets a sampled output."""
    integral = {v.name for v in outputs if v.defuzzifier in INTEGRAL_DEFUZZIFIERS}
    for b in blocks:
        for rule, tokens in zip(b.rules, b.tokens, strict=True):
            for word, key, what in (("and", "t_norm", "conjunction"), ("or", "s_norm", "disjunction")):
                token = next((t for t in tokens if t.text == word), None)
                if token is not None and getattr(b, key) is None:
                    reader.err(f"rule uses '{word}', but its rule block has no {what}",
                               reader.at(token.line, token.column, len(word)),
                               f"set '{what}:' in the rule block (e.g. {what}: "
                               f"{'Minimum' if word == 'and' else 'Maximum'})", "fll-operator")
            sampled = [a.variable.name for a in rule.consequents if a.variable.name in integral]
            if sampled and b.implication is None:
                line = b.keys.get("implication")
                reader.err(f"rule sets '{sampled[0]}' (a sampled defuzzifier), but its rule block has no implication",
                           reader.value_span(line) if line is not None else reader.line_span(b.head),
                           "set 'implication: Minimum' in the rule block", "fll-operator")
                break

