"""T1 controllers in pyfuzzylite and scikit-fuzzy, translated from a fuzzyrules model.

- pyfuzzylite (`import fuzzylite`, version 8: numpy-vectorised). Centre of sets with crisp consequents is a
  Takagi-Sugeno engine: `Constant` output terms, `WeightedAverage("TakagiSugeno")`, no implication, and
  aggregation None (fuzzylite 8 then sums repeated activations of a term, which is exact for a weighted
  average). Mamdani is `Centroid(resolution)` (midpoint rectangles) with the file's implication and
  aggregation. Inputs are set as arrays: `engine.input_variables[i].value = x`, then `engine.process()`.
- scikit-fuzzy has no weighted-average defuzzifier. `SkfuzzyWeightedAverage` is its membership functions
  (`trimf`, `trapmf`, `gaussmf`) evaluated on the points, with the t-norm and the weighted average in numpy:
  that, and only that, is what its weighted-average rows time. Its `control` API (Mamdani, min implication,
  max aggregation, centroid by exact integration of the sampled piecewise-linear output set) is
  `SkfuzzyMamdani`.
"""

from __future__ import annotations

import numpy as np

from benchmarks.model import FlatRule, Untranslatable, flat_rules

# -- pyfuzzylite ---------------------------------------------------------------------------------------------

def _fl_term(fl, t):
    s = t.shape
    if s.kind == "triangle":
        return fl.Triangle(t.name, s.a, s.b, s.c, s.height)
    if s.kind == "trapezoid":
        return fl.Trapezoid(t.name, s.a, s.b, s.c, s.d, s.height)
    if s.kind == "gaussian":
        return fl.Gaussian(t.name, s.mean, s.sigma, s.height)
    if s.kind == "constant":
        return fl.Constant(t.name, s.value)
    raise Untranslatable(f"term {t.name}: {s.kind} is not translated to fuzzylite")


def _rule_text(r: FlatRule) -> str:
    antecedent = f" {r.connective} ".join(f"{x} is {t}" for x, t in r.antecedent)
    return f"if {antecedent} then " + " and ".join(f"{y} is {t}" for y, t in r.consequents)


def fuzzylite_engine(controller, resolution: int | None = None):
    """A pyfuzzylite `Engine` equal to `controller` (T1): Takagi-Sugeno for `cos`, Mamdani for `centroid`.

    fuzzylite's centroid samples `resolution` midpoints: compare with fuzzyrules compiled with
    `sampling="midpoint"` and the same resolution.
    """
    import fuzzylite as fl

    st = controller.settings
    norms = {"min": fl.Minimum, "product": fl.AlgebraicProduct, "max": fl.Maximum, "sum": fl.AlgebraicSum}
    takagi_sugeno = st.defuzzifier == "cos"
    if takagi_sugeno and any(t.shape.kind != "constant" for v in controller.outputs for t in v.terms):
        raise Untranslatable("centre of sets is translated for crisp consequents only")

    def defuzzifier():
        return fl.WeightedAverage("TakagiSugeno") if takagi_sugeno else fl.Centroid(resolution or st.resolution)

    aggregation = None if takagi_sugeno else norms[st.aggregation]()
    implication = None if takagi_sugeno else norms[st.implication]()
    inputs = [fl.InputVariable(name=v.name, minimum=v.lo, maximum=v.hi, lock_range=False,
                               terms=[_fl_term(fl, t) for t in v.terms]) for v in controller.inputs]
    outputs = [fl.OutputVariable(name=v.name, minimum=v.lo, maximum=v.hi, lock_range=False, lock_previous=False,
                                 default_value=fl.nan, aggregation=aggregation, defuzzifier=defuzzifier(),
                                 terms=[_fl_term(fl, t) for t in v.terms]) for v in controller.outputs]
    engine = fl.Engine(name=controller.name, input_variables=inputs, output_variables=outputs)
    block = fl.RuleBlock(name="", conjunction=norms[st.t_norm](), disjunction=norms[st.s_norm](),
                         implication=implication, activation=fl.General(),
                         rules=[fl.Rule.create(_rule_text(r), engine) for r in flat_rules(controller)])
    engine.rule_blocks = [block]
    return engine


def fuzzylite_evaluate(engine, inputs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Vectorised evaluation: every input an array of the same shape (or a float)."""
    for v in engine.input_variables:
        v.value = np.asarray(inputs[v.name], dtype=float)
    engine.process()
    return {v.name: np.asarray(v.value) for v in engine.output_variables}


# -- scikit-fuzzy --------------------------------------------------------------------------------------------

def _sk_mf(t, x: np.ndarray) -> np.ndarray:
    import skfuzzy as fuzz

    s = t.shape
    if s.kind == "triangle":
        return s.height * fuzz.trimf(x, [s.a, s.b, s.c])
    if s.kind == "trapezoid":
        return s.height * fuzz.trapmf(x, [s.a, s.b, s.c, s.d])
    if s.kind == "gaussian":
        return s.height * fuzz.gaussmf(x, s.mean, s.sigma)
    raise Untranslatable(f"term {t.name}: {s.kind} is not translated to scikit-fuzzy")


class SkfuzzyWeightedAverage:
    """Centre of sets (T1 weighted average of crisp consequents) from skfuzzy's MFs and numpy."""

    def __init__(self, controller) -> None:
        st = controller.settings
        if st.defuzzifier != "cos" or st.t_norm not in ("product", "min"):
            raise Untranslatable("weighted average with product or min t-norm only")
        self.t_norm = np.multiply if st.t_norm == "product" else np.minimum
        self.terms = {(v.name, t.name): t for v in controller.inputs for t in v.terms}
        self.rules = flat_rules(controller)
        if any(r.connective != "and" for r in self.rules):
            raise Untranslatable("only 'and' rules are translated")
        self.values = {v.name: {t.name: t.shape.value for t in v.terms} for v in controller.outputs}

    def evaluate(self, inputs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """inputs: 1-D arrays (skfuzzy's MFs take 1-D arrays) -> {output: (n,)}."""
        mu = {key: _sk_mf(t, np.asarray(inputs[key[0]], dtype=float)) for key, t in self.terms.items()}
        num = {y: 0.0 for y in self.values}
        den = {y: 0.0 for y in self.values}
        for r in self.rules:
            w = mu[r.antecedent[0]]
            for key in r.antecedent[1:]:
                w = self.t_norm(w, mu[key])
            for y, t in r.consequents:
                num[y] = num[y] + w * self.values[y][t]
                den[y] = den[y] + w
        return {y: num[y] / den[y] for y in self.values}


class SkfuzzyMamdani:
    """skfuzzy's control API: `Antecedent` / `Consequent` on sampled universes, `Rule`, `ControlSystemSimulation`.

    Antecedent memberships are interpolated on their universe (`input_points` samples), the output set is
    sampled at `output_points` (both ends included) and upsampled at the cut points before its centroid.
    The simulation runs with `cache=False`: benchmark points never repeat, and its cache is a list search.
    """

    def __init__(self, controller, input_points: int = 1001, output_points: int = 1000) -> None:
        import skfuzzy.control as ctrl

        st = controller.settings
        if (st.defuzzifier, st.t_norm, st.s_norm, st.implication, st.aggregation) != ("centroid", "min", "max",
                                                                                        "min", "max"):
            raise Untranslatable("scikit-fuzzy's control API is min/max Mamdani with min implication only")
        variables = {}
        for v in controller.inputs:
            variables[v.name] = ctrl.Antecedent(np.linspace(v.lo, v.hi, input_points), v.name)
        for v in controller.outputs:
            variables[v.name] = ctrl.Consequent(np.linspace(v.lo, v.hi, output_points), v.name,
                                                defuzzify_method="centroid")
        for v in (*controller.inputs, *controller.outputs):
            for t in v.terms:
                variables[v.name][t.name] = _sk_mf(t, variables[v.name].universe)
        rules = []
        for r in flat_rules(controller):
            antecedent = variables[r.antecedent[0][0]][r.antecedent[0][1]]
            for x, t in r.antecedent[1:]:
                antecedent = (antecedent & variables[x][t]) if r.connective == "and" else (antecedent | variables[x][t])
            rules.append(ctrl.Rule(antecedent, [variables[y][t] for y, t in r.consequents]))
        self.inputs, self.outputs = controller.input_names, controller.output_names
        system = ctrl.ControlSystem(rules)
        # one simulation per input kind: a simulation that saw array inputs refuses scalars afterwards
        self.scalar = ctrl.ControlSystemSimulation(system, cache=False)
        self.batch = ctrl.ControlSystemSimulation(system, cache=False)

    def evaluate(self, inputs: dict[str, np.ndarray | float]) -> dict[str, np.ndarray]:
        """One point (floats) or an array of points (its array inputs: a Python loop inside skfuzzy)."""
        simulation = self.batch if np.ndim(inputs[self.inputs[0]]) else self.scalar
        for name in self.inputs:
            simulation.input[name] = inputs[name]
        simulation.compute()
        return {y: np.asarray(simulation.output[y]) for y in self.outputs}
