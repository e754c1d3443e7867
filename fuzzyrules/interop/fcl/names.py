"""The names of FCL's (jFuzzyLogic's) methods, membership functions and functions, and ours for each.

The tables read FCL's name -> ours; the `*_OUT` tables turn them round for the writer.
"""

from __future__ import annotations

from fuzzyrules.interop.common import reverse

JFUZZY_RESOLUTION = 1000
AND_METHODS = {"MIN": ("min", "max"), "PROD": ("product", "probor"), "BDIF": ("lukasiewicz", "bounded"),
               "DMIN": ("drastic", "drastic"), "NIPMIN": ("nilpotent", "nilpotent"),
               "HAMACHER": ("hamacher", "einstein")}
"""`AND : X` -> (t-norm, the s-norm jFuzzyLogic pairs with it)."""
OR_METHODS = {"MAX": ("min", "max"), "ASUM": ("product", "probor"), "BSUM": ("lukasiewicz", "bounded"),
              "DMAX": ("drastic", "drastic"), "NIPMAX": ("nilpotent", "nilpotent"),
              "EINSTEIN": ("hamacher", "einstein")}
ACT_METHODS = {"MIN": "min", "PROD": "product"}
ACCU_METHODS = {"MAX": "max", "BSUM": "bounded", "PROBOR": "probor", "SUM": "sum"}
DEFUZZ_METHODS = {"COG": "centroid", "COGS": "cos", "COGF": "cos", "COA": "bisector", "MM": "mom", "LM": "som",
                  "RM": "lom"}
FUNCTIONS = {"SIN": "sin", "COS": "cos", "TAN": "tan", "EXP": "exp", "LN": "log", "LOG": "log10", "ABS": "abs"}
"""jFuzzyLogic FUNCTION names -> our formula's."""
SHAPES = {"TRIAN": ("triangle", ("a", "b", "c")), "TRAPE": ("trapezoid", ("a", "b", "c", "d")),
          "GAUSS": ("gaussian", ("mean", "sigma")), "GAUSS2": ("gaussian2", ("mean1", "sigma1", "mean2", "sigma2")),
          "GBELL": ("bell", ("width", "slope", "center")), "SIGM": ("sigmoid", ("slope", "inflection")),
          "DSIGM": ("sigmoid_difference", ("rising", "left", "falling", "right")),
          "COSINE": ("cosine", ("net_max", "center"))}
"""FCL MF -> (our kind, FCL parameter order as our field names; COSINE's net_max is half our width)."""

SHAPES_OUT = {ours: (fcl, fields) for fcl, (ours, fields) in SHAPES.items()}
AND_OUT = reverse(AND_METHODS)
"""(t-norm, s-norm) -> the `AND : X` that sets both."""
ACT_OUT = reverse(ACT_METHODS)
ACCU_OUT = reverse(ACCU_METHODS)
DEFUZZ_OUT = reverse(DEFUZZ_METHODS)
FUNCTIONS_OUT = reverse(FUNCTIONS)
