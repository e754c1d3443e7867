"""The names of MATLAB's (and Octave's) methods, membership functions and hedge numbers, and ours for each.

The tables read MATLAB's name -> ours; the `*_OUT` tables turn them round for the writer (the first
MATLAB name of each of ours).
"""

from __future__ import annotations

from fuzzyrules.interop.common import reverse

MATLAB_RESOLUTION = 101
"""evalfis' default NumSamplePoints for the output universe."""

T_NORMS = {"min": "min", "prod": "product", "algebraic_product": "product", "einstein_product": "einstein",
           "hamacher_product": "hamacher", "drastic_product": "drastic", "bounded_difference": "lukasiewicz"}
"""AndMethod / ImpMethod name (MATLAB, and Octave's fuzzy-logic-toolkit) -> our t-norm."""
S_NORMS = {"max": "max", "probor": "probor", "algebraic_sum": "probor", "einstein_sum": "einstein",
           "hamacher_sum": "hamacher", "drastic_sum": "drastic", "bounded_sum": "bounded", "sum": "sum"}
"""OrMethod / AggMethod name -> our s-norm."""
DEFUZZIFIERS = {"centroid": "centroid", "bisector": "bisector", "mom": "mom", "som": "som", "lom": "lom",
                "wtaver": "cos", "wtsum": "weighted_sum"}
SUGENO_DEFUZZIFIERS = ("wtaver", "wtsum")

T_OUT = reverse(T_NORMS)
S_OUT = reverse(S_NORMS)
D_OUT = reverse(DEFUZZIFIERS)

# MATLAB MF -> (our kind, how many parameters, MATLAB parameter order as our field names).
SHAPES: dict[str, tuple[str, tuple[str, ...]]] = {
    "trimf": ("triangle", ("a", "b", "c")),
    "trapmf": ("trapezoid", ("a", "b", "c", "d")),
    "gaussmf": ("gaussian", ("sigma", "mean")),
    "gauss2mf": ("gaussian2", ("sigma1", "mean1", "sigma2", "mean2")),
    "gbellmf": ("bell", ("width", "slope", "center")),
    "sigmf": ("sigmoid", ("slope", "inflection")),
    "dsigmf": ("sigmoid_difference", ("rising", "left", "falling", "right")),
    "psigmf": ("sigmoid_product", ("rising", "left", "falling", "right")),
    "smf": ("sshape", ("a", "b")),
    "zmf": ("zshape", ("a", "b")),
    "pimf": ("pishape", ("a", "b", "c", "d")),
    "linsmf": ("ramp", ("start", "end")),
    "linzmf": ("ramp", ("end", "start")),  # 1 at a falling to 0 at b: a ramp from b up to a
}
MF_NAMES = (*SHAPES, "constant", "linear")
HEDGE_DECIMALS = {0.0: (), 0.05: ("somewhat",), 0.2: ("very",), 0.3: ("extremely",), 0.4: ("very", "very")}
"""The decimal part of a rule's term number -> hedges (Octave's fuzzy-logic-toolkit; fuzzylite reads them)."""
HEDGES_OUT = reverse(HEDGE_DECIMALS)
SHAPES_OUT = {ours: (matlab, fields) for matlab, (ours, fields) in SHAPES.items() if matlab != "linzmf"}
"""Our kind -> (MATLAB MF, its parameters); a falling ramp is written `linzmf` (see the writer)."""
