"""The names of fuzzylite's operators, defuzzifiers, activations and terms, and ours for each.

The tables read fuzzylite's name -> ours; `FL_OUT` turns them round for the writer (the first fuzzylite
name of each of ours). `fl_identifier` is how fuzzylite itself spells a name in rules.
"""

from __future__ import annotations

from fuzzyrules.interop.common import reverse
from fuzzyrules.model import terms as mt

T_NORMS = {"Minimum": "min", "AlgebraicProduct": "product", "BoundedDifference": "lukasiewicz",
           "DrasticProduct": "drastic", "EinsteinProduct": "einstein", "HamacherProduct": "hamacher",
           "NilpotentMinimum": "nilpotent"}
"""fuzzylite TNorm -> our t-norm (conjunction, implication)."""
S_NORMS = {"Maximum": "max", "AlgebraicSum": "probor", "BoundedSum": "bounded", "DrasticSum": "drastic",
           "EinsteinSum": "einstein", "HamacherSum": "hamacher", "NilpotentMaximum": "nilpotent",
           "UnboundedSum": "sum", "NormalizedSum": "bounded"}
"""fuzzylite SNorm -> our s-norm (disjunction, aggregation). NormalizedSum, (a + b) / max(1, a + b), is the
bounded sum min(1, a + b) on memberships."""
INTEGRAL = {"Centroid": "centroid", "Bisector": "bisector", "SmallestOfMaximum": "som",
            "MeanOfMaximum": "mom", "LargestOfMaximum": "lom"}
WEIGHTED = {("WeightedAverage", "TakagiSugeno"): "cos", ("WeightedAverage", "Tsukamoto"): "tsukamoto",
            ("WeightedSum", "TakagiSugeno"): "weighted_sum", ("WeightedSum", "Tsukamoto"): "tsukamoto_sum"}
WEIGHTED_TYPES = ("TakagiSugeno", "Tsukamoto", "Automatic")
ACTIVATIONS = {"General": "general", "First": "first", "Last": "last", "Highest": "highest",
               "Lowest": "lowest", "Proportional": "proportional", "Threshold": "threshold"}
COMPARATORS = {"<": "lt", "<=": "le", "==": "eq", "!=": "ne", ">=": "ge", ">": "gt"}
TERMS = {"Triangle": mt.Triangle, "Trapezoid": mt.Trapezoid, "Gaussian": mt.Gaussian,
         "GaussianProduct": mt.Gaussian2, "Bell": mt.Bell, "Sigmoid": mt.Sigmoid, "ZShape": mt.ZShape,
         "SShape": mt.SShape, "PiShape": mt.PiShape, "Rectangle": mt.Rectangle, "Ramp": mt.Ramp,
         "Spike": mt.Spike, "Cosine": mt.Cosine, "Concave": mt.Concave, "Binary": mt.Binary,
         "SigmoidDifference": mt.SigmoidDifference, "SigmoidProduct": mt.SigmoidProduct, "Arc": mt.Arc,
         "SemiEllipse": mt.SemiEllipse}
"""fuzzylite Term -> our shape; the parameters come in the same order (then an optional height)."""
VALUE_TERMS = ("Constant", "Linear", "Function")
"""Terms fuzzylite's weighted defuzzifiers take as Takagi-Sugeno values."""
FL_MONOTONIC = ("Arc", "Concave", "Ramp", "SShape", "Sigmoid", "ZShape")
"""Terms fuzzylite's Automatic type takes as Tsukamoto (its `is_monotonic`)."""

FL_OUT = {
    "t": reverse(T_NORMS),
    "s": reverse(S_NORMS),
    "integral": reverse(INTEGRAL),
    "weighted": {ours: " ".join(names) for ours, names in reverse(WEIGHTED).items()},
    "terms": {cls.model_fields["kind"].default: k for k, cls in TERMS.items()},
    "activation": reverse(ACTIVATIONS),
    "comparator": reverse(COMPARATORS),
}
"""Our name -> fuzzylite's, by kind (the writer's side of the tables above)."""

def fl_identifier(name: str) -> str:
    """The name fuzzylite itself uses for `name` (its `Op.as_identifier`): letters, digits and `_` kept,
    a leading digit prefixed with `_`. Rules refer to variables and terms by this name."""
    out = "".join(ch for ch in name if ch.isalnum() or ch == "_") or "_"
    return f"_{out}" if out[0].isdigit() else out
