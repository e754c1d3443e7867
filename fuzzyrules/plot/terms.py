"""How each term kind is drawn: a curve mu(x), a stem at a crisp value, or an expression of the inputs.

- every membership shape, `discrete` (piecewise linear through its points) and a `formula` that is a
  membership function of `x` (an input's term, or an output's under a sampled defuzzifier) are curves,
  sampled on the variable's grid;
- a constant consequent is a stem at its value (with its interval band under IT2);
- a `linear` consequent (c0 + sum c_i x_i) and a `formula` consequent (a value computed from the
  inputs) are not functions of the output's x at all: they are listed as expressions.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from fuzzyrules.model.controller import INTEGRAL_DEFUZZIFIERS, Controller
from fuzzyrules.model.terms import Term
from fuzzyrules.model.variables import Variable

Drawing = Literal["curve", "stem", "expression"]


def formulas_are_memberships(controller: Controller, variable: Variable) -> bool:
    """Whether a `formula` term of `variable` is a membership function of x (else a consequent value)."""
    if variable.role == "input":
        return True
    return controller.settings.for_output(variable).defuzzifier in INTEGRAL_DEFUZZIFIERS


def drawing(term: Term, formulas_mf: bool = True) -> Drawing:
    """How `term` is drawn (`formulas_mf`: a formula term is a membership function of x)."""
    kind = term.shape.kind
    if kind == "constant":
        return "stem"
    if kind == "linear" or (kind == "formula" and not formulas_mf):
        return "expression"
    return "curve"


def curve(term: Term, x: np.ndarray) -> np.ndarray:
    """The nominal membership of a curve term at the points x (a formula's undefined points are nan)."""
    if term.shape.kind == "formula":
        from fuzzyrules.model.formula import evaluate, parse_formula

        with np.errstate(all="ignore"):
            return np.broadcast_to(np.asarray(evaluate(parse_formula(term.shape.text), {"x": x}), dtype=float),
                                   x.shape)
    from fuzzyrules.model.footprint import nominal

    return nominal(term.shape)(x)


def landmarks(shape) -> list[float]:
    """The x values where a curve's shape changes (added to the sampling grid): its float parameters, a
    discrete term's point abscissae; none for a formula."""
    if shape.kind == "discrete":
        return [float(p[0]) for p in shape.points]
    if shape.kind in ("formula", "linear"):
        return []
    return [float(v) for k, v in shape.params().items() if k != "height" and isinstance(v, (int, float))]


def expression(term: Term) -> str:
    """A consequent as text: `5 + 1 service + 0.5 food` for a linear one, the formula for a formula."""
    shape = term.shape
    if shape.kind == "formula":
        return shape.text
    if shape.kind == "constant":
        return f"{shape.value:g}"
    parts = [f"{shape.constant:g}"] if shape.constant or not shape.coefficients else []
    for c in shape.coefficients:
        sign = "-" if c.value < 0 else "+"
        factor = f"{abs(c.value):g} " if abs(c.value) != 1 else ""
        parts.append(f"{sign} {factor}{c.variable.name}" if parts else
                     f"{'-' if c.value < 0 else ''}{factor}{c.variable.name}")
    return " ".join(parts)
