"""Operator lines (`and`, `or`, `implication`, `aggregation`, `defuzzify`, `reduce`, `activation`) and
`when no rule fires`."""

from __future__ import annotations

import math

from lark import Tree

from fuzzyrules.dsl.builders.numbers import Symbol
from fuzzyrules.model import controller as mc
from fuzzyrules.model.controller import DefaultValue, NoFireDefault, NoFireError
from fuzzyrules.model.rules import ACTIVATIONS, COMPARISONS, Activation
from fuzzyrules.suggest import did_you_mean

MAX_RESOLUTION = 100_000
"""Largest centroid resolution: bounded time and memory (fuzzylite's default is 1000, MATLAB's 101)."""
SETTING_FIELDS = {"and": "t_norm", "or": "s_norm", "implication": "implication", "aggregation": "aggregation",
                   "defuzzify": "defuzzifier", "reduce": "reducer", "activation": "activation"}
"""Setting keyword -> the `Settings` field it sets."""


class SettingBuilding:
    """The `_Build` methods for settings (on `base.Base` and `numbers.NumberBuilding`)."""

    def setting(self, tree: Tree) -> dict[str, object]:
        key_token, value_token, args = tree.children
        key, value = str(key_token), str(value_token)
        field, allowed = {
            "and": ("t_norm", mc.T_NORMS), "or": ("s_norm", mc.S_NORMS),
            "implication": ("implication", mc.T_NORMS), "aggregation": ("aggregation", mc.S_NORMS),
            "defuzzify": ("defuzzifier", mc.DEFUZZIFIERS), "reduce": ("reducer", mc.REDUCERS),
            "activation": ("activation", ACTIVATIONS),
        }[key]
        what = {"and": "t-norm", "or": "s-norm", "implication": "implication", "aggregation": "aggregation",
                "defuzzify": "defuzzifier", "reduce": "type reducer", "activation": "activation"}[key]
        out: dict[str, object] = {}
        if value not in allowed:
            self.err(f"unknown {what} '{value}' (known: {', '.join(allowed)})", value_token,
                     did_you_mean(value, allowed), code="unknown-setting")
        elif key == "activation":
            out[field] = self.activation(value, args, tree)
            return out
        else:
            out[field] = value
        if args is not None:
            out.update(self.setting_args(key, value, args))
        return out

    def activation(self, kind: str, args: Tree | None, tree: Tree) -> Activation:
        """`activation KIND[(rules: N, threshold: T)]`, or `activation threshold(OP: T)`."""
        allowed = {"first": ("rules", "threshold"), "last": ("rules", "threshold"), "highest": ("rules",),
                   "lowest": ("rules",), "threshold": COMPARISONS}.get(kind, ())
        fields: dict[str, object] = {"kind": kind}
        for arg in (args.children if args is not None else ()):
            if arg is None:
                continue
            name, expr = str(arg.children[0]), arg.children[1]
            if name not in allowed:
                takes = f"takes {', '.join(allowed)}" if allowed else "takes no options"
                self.err(f"'activation {kind}' has no option '{name}'", arg.children[0],
                         f"'activation {kind}' {takes}", code="unknown-setting")
                continue
            v = self.number(expr)
            if v is None:
                continue
            if name == "rules":
                if v != int(v) or v < 1:
                    self.err(f"activation rules must be a whole number >= 1, got {v:g}", expr, code="parameter")
                    continue
                fields["rules"] = int(v)
            else:
                if name in COMPARISONS:
                    if "comparison" in fields:
                        self.err("'activation threshold' takes one comparison", arg.children[0], code="parameter")
                    fields["comparison"] = name
                fields["threshold"] = v
        return self.make(Activation, tree, **fields)

    def setting_args(self, key: str, value: str, tree: Tree) -> dict[str, object]:
        out: dict[str, object] = {}
        for arg in tree.children:
            if arg is None:
                continue
            name, expr = arg.children
            if key != "defuzzify" or value not in mc.INTEGRAL_DEFUZZIFIERS or str(name) not in ("resolution",
                                                                                                 "sampling"):
                self.err(f"'{key} {value}' takes no option '{name}'", name,
                         f"only 'defuzzify {' | '.join(mc.INTEGRAL_DEFUZZIFIERS)}' have options: resolution: N, "
                         f"sampling: {' | '.join(mc.SAMPLINGS)}", code="unknown-setting")
                continue
            v = self.value(expr)
            if str(name) == "resolution":
                if isinstance(v, Symbol) or not math.isfinite(v) or v != int(v) or not 2 <= v <= MAX_RESOLUTION:
                    self.err(f"{value} resolution must be a whole number from 2 to {MAX_RESOLUTION}", expr,
                             code="parameter")
                else:
                    out["resolution"] = int(v)
            else:
                if not isinstance(v, Symbol) or v.name not in mc.SAMPLINGS:
                    self.err(f"{value} sampling must be one of: {', '.join(mc.SAMPLINGS)}", expr, code="parameter")
                else:
                    out["sampling"] = v.name
        return out

    def no_fire(self, tree: Tree):
        action = tree.children[0]
        if action.data == "no_fire_error":
            return NoFireError(span=self.span(tree))
        values = []
        for d in action.children:
            node = d.children[1]
            if isinstance(node, Tree) and node.data == "named_constant" and str(node.children[0]) == "nan":
                values.append(DefaultValue(variable=self.ref(d.children[0]), value=math.nan, span=self.span(d)))
                continue
            v = self.finite(node, f"default of '{d.children[0]}'")
            values.append(DefaultValue(variable=self.ref(d.children[0]), value=v if v is not None else 0.0,
                                       span=self.span(d)))
        return NoFireDefault(values=tuple(values), span=self.span(tree))
