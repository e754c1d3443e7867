"""Terms: membership shapes and their parameters, `discrete` / `linear` / `formula`, crisp values and footprints."""

from __future__ import annotations

import math

from lark import Tree

from fuzzyrules.errors import Span
from fuzzyrules.model import terms as mt
from fuzzyrules.suggest import did_you_mean


def _or_zero(v: float | None) -> float:
    """`v`, or 0 for a value already reported as invalid (unlike `v or 0.0`, it keeps -0.0)."""
    return 0.0 if v is None else v



class TermBuilding:
    """The `_Build` methods for terms (on `base.Base` and `numbers.NumberBuilding`)."""

    def term(self, tree: Tree) -> mt.Term:
        name, value, fou = tree.children
        nominal_fou = None
        if value.data == "shape":
            shape = self.shape(value)
        elif value.data == "crisp":
            shape = mt.Constant(value=_or_zero(self.finite(value.children[0], f"value of term '{name}'")),
                                span=self.span(value))
        elif value.data == "crisp_pm":
            c, _, d = value.children
            c = _or_zero(self.finite(c, f"value of term '{name}'"))
            d = _or_zero(self.finite(d, f"spread of term '{name}'"))
            if d < 0:
                self.err(f"the spread after '+-' must be >= 0, got {d:g}", value, code="parameter")
            shape = mt.Constant(value=c, span=self.span(value))
            nominal_fou = mt.IntervalFou(lo=c - abs(d), hi=c + abs(d), span=self.span(value))
        else:  # crisp_interval
            lo, hi = (self.finite(v, f"interval of term '{name}'") for v in value.children)
            lo, hi = (lo, hi) if lo is not None and hi is not None else (0.0, 0.0)
            if lo > hi:
                self.err(f"interval consequent must satisfy lo <= hi, got [{lo:g}, {hi:g}]", value, code="parameter")
            shape = mt.Constant(value=(lo + hi) / 2, span=self.span(value))
            nominal_fou = mt.IntervalFou(lo=lo, hi=hi, span=self.span(value))
        if fou is not None:
            if nominal_fou is not None or shape.kind == "constant":
                self.err(f"term '{name}' is crisp: give its interval as 'c +- d' or '[lo, hi]', not with 'fou'",
                         fou, code="fou")
            else:
                nominal_fou = self.fou(fou.children[0], str(name))
        return mt.Term(name=str(name), shape=shape, fou=nominal_fou, span=self.span(name))

    def shape(self, tree: Tree):
        name_token, *args = tree.children
        kind = str(name_token)
        args = [a for a in args if a is not None]
        special = {"discrete": self.discrete, "linear": self.linear, "formula": self.formula}.get(kind)
        if special is not None:
            return special(tree, args)
        cls = mt.MEMBERSHIP_SHAPES.get(kind)
        known = (*mt.MEMBERSHIP_SHAPES, *mt.VALUE_TERMS)
        if cls is None:
            self.err(f"unknown membership function '{kind}' (known: {', '.join(known)})",
                     name_token, did_you_mean(kind, known), code="unknown-shape")
            return mt.Constant.unchecked(value=math.nan, span=self.span(tree))
        odd = next((a for a in args if getattr(a, "data", None) in ("string_arg", "point_arg")), None)
        if odd is not None:
            self.err(f"{kind} takes numbers, not {'text' if odd.data == 'string_arg' else 'points'}", odd,
                     code="arity")
            args = [a for a in args if a is not odd]
        names = mt.positional_params(cls)
        fields: dict[str, float] = {}
        positional = [a for a in args if a is not None and getattr(a, "data", None) != "keyword_arg"]
        keywords = [a for a in args if a is not None and getattr(a, "data", None) == "keyword_arg"]
        signature = f"{kind}({', '.join(names)}[, height: h])"
        if len(positional) > len(names):
            self.err(f"{kind} takes {len(names)} parameters ({', '.join(names)}), got {len(positional)}",
                     tree, f"write {signature}", code="arity")
        for n, a in zip(names, positional):
            fields[n] = self.number(a)
        for kw in keywords:
            key, expr = kw.children
            if str(key) not in (*names, "height"):
                self.err(f"{kind} has no parameter '{key}' (known: {', '.join((*names, 'height'))})", key,
                         did_you_mean(str(key), (*names, "height")), code="arity")
            elif str(key) in fields:
                self.err(f"{kind} parameter '{key}' is given twice", key, code="arity")
            else:
                fields[str(key)] = self.number(expr)
        missing = [n for n in names if n not in fields]
        if missing:
            self.err(f"{kind} takes {len(names)} parameters ({', '.join(names)}), missing {', '.join(missing)}",
                     tree, f"write {signature}", code="arity")
        if missing or any(v is None for v in fields.values()):
            return cls.unchecked(span=self.span(tree), **{n: fields.get(n) or 0.0 for n in names})
        return self.make(cls, tree, **fields)

    def _only(self, kind: str, args: list, allowed: tuple[str, ...], hint: str) -> list:
        """The arguments of `kind` of the allowed sorts; the others are reported."""
        keep = []
        for a in args:
            sort = getattr(a, "data", "number")
            sort = sort if sort in ("string_arg", "point_arg", "keyword_arg") else "number"
            if sort in allowed:
                keep.append(a)
            else:
                self.err(f"{kind} does not take {sort.removesuffix('_arg').replace('keyword', 'a keyword')}"
                         f"{'s' if sort == 'number' else ''} here", a, hint, code="arity")
        return keep

    def discrete(self, tree: Tree, args: list):
        """`discrete((x1, mu1), (x2, mu2), ..., height: h)`."""
        hint = "write discrete((x1, mu1), (x2, mu2), ...)"
        args = self._only("discrete", args, ("point_arg", "keyword_arg"), hint)
        points, height = [], 1.0
        for a in args:
            if a.data == "keyword_arg":
                if str(a.children[0]) != "height":
                    self.err(f"discrete has no parameter '{a.children[0]}'", a.children[0], hint, code="arity")
                else:
                    height = self.number(a.children[1]) or 1.0
                continue
            pair = self.numbers(a.children)
            if pair is not None:
                points.append((pair[0], pair[1]))
        if not points:
            self.err("discrete needs at least one point (x, mu)", tree, hint, code="arity")
            return mt.Discrete.unchecked(points=((0.0, 0.0),), span=self.span(tree))
        return self.make(mt.Discrete, tree, points=tuple(points), height=height)

    def linear(self, tree: Tree, args: list):
        """`linear(c0, input1: c1, input2: c2, ...)`: c0 + c1 input1 + c2 input2 + ..."""
        hint = "write linear(constant, input: factor, ...)"
        args = self._only("linear", args, ("number", "keyword_arg"), hint)
        constants = [a for a in args if getattr(a, "data", None) != "keyword_arg"]
        if len(constants) > 1:
            self.err(f"linear takes one constant, got {len(constants)}", constants[1], hint, code="arity")
        constant = self.number(constants[0]) if constants else 0.0
        coefficients, seen = [], set()
        for a in args:
            if getattr(a, "data", None) != "keyword_arg":
                continue
            var, expr = a.children
            if str(var) in seen:
                self.err(f"linear factor of '{var}' is given twice", var, code="arity")
            seen.add(str(var))
            v = self.finite(expr, f"factor of '{var}'")
            coefficients.append(mt.Coefficient(variable=self.ref(var), value=v or 0.0, span=self.span(a)))
        return mt.Linear(constant=constant or 0.0, coefficients=tuple(coefficients), span=self.span(tree))

    def formula(self, tree: Tree, args: list):
        """`formula("text")`; the text is parsed here, so its mistakes are located in this file."""
        hint = 'write formula("sin(x) / x")'
        args = self._only("formula", args, ("string_arg",), hint)
        if len(args) != 1:
            self.err("formula takes one text", tree, hint, code="arity")
            return mt.Formula.unchecked(text="0", span=self.span(tree))
        token = args[0].children[0]
        text = str(token)[1:-1]
        from fuzzyrules.model.formula import FormulaError, parse_formula

        try:
            parse_formula(text)
        except FormulaError as e:
            start = self.span(token)
            column = start.column + 1 + e.offset if start else 1
            where = Span.point(self.path, start.line, column, max(1, e.width)) if start else None
            self.err(f"formula: {e.message}", where, e.hint, code="formula")
            return mt.Formula.unchecked(text=text, span=self.span(tree))
        return mt.Formula(text=text, span=self.span(tree))

    def interval(self, tree: Tree) -> tuple[float, float] | None:
        """`[lo, hi]` of a footprint; None when a number in it was already reported."""
        values = self.numbers(tree.children)
        if values is None:
            return None
        if values[0] > values[1]:
            self.err(f"interval must satisfy lo <= hi, got [{values[0]:g}, {values[1]:g}]", tree, code="parameter")
        return values[0], values[1]

    def fou(self, tree: Tree, term: str):
        span = self.span(tree)
        kind = tree.data
        if kind == "fou_explicit":
            return mt.ExplicitFou(lower=self.shape(tree.children[0]), upper=self.shape(tree.children[1]), span=span)
        if kind == "fou_lower_scaled":
            scale_node, lag_node = tree.children if len(tree.children) == 2 else (tree.children[0], None)
            scale = self.number(scale_node)
            if lag_node is None:
                lag = (0.0, 0.0)
            elif isinstance(lag_node, Tree) and lag_node.data == "interval":  # [left, right]: any order
                lag = tuple(self.numbers(lag_node.children) or (0.0, 0.0))
            else:
                v = self.number(lag_node) or 0.0
                lag = (v, v)
            if scale is None or not 0 < scale <= 1:
                self.err(f"lower scale of term '{term}' must lie in (0, 1], got {scale}", scale_node, code="fou")
            if not all(0 <= g < 1 for g in lag):
                self.err(f"lower lag of term '{term}' must lie in [0, 1), got {lag[0]:g}, {lag[1]:g}", tree,
                         code="fou")
            return mt.LowerScaledFou(scale=scale or 1.0, lag=lag, span=span)
        bounds = self.interval(tree.children[0])
        if bounds is None:  # a bad number, already reported: no footprint rather than follow-on errors
            return None
        cls = {"fou_sigma": mt.SigmaFou, "fou_mean": mt.MeanFou, "fou_width": mt.WidthFou}[kind]
        return cls(lo=bounds[0], hi=bounds[1], span=span)
