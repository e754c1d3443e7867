"""The attraction controller in PyIT2FLS: its IT2Mamdani (centre of sets), and a hand-optimised use of it.

Antecedents are `IT2FS` with PyIT2FLS's own MFs: `tri_mf` / `trapezoid_mf` with the FOU's lower and upper
parameters (`fou width x[f1, f2]` scales the slopes about the core), and `gauss_uncert_std_lmf/umf` with
sigma [s1, s2] (`fou sigma`). Only PyIT2FLS's Python `KM_algorithm` and `EIASC_algorithm` are used: its EKM
and its C extension's KM give wrong results on some inputs.

- `api`: `IT2Mamdani(t_norm, max_s_norm, method="CoSet", algorithm=<the Python function>)`, evaluated point by
  point. Every call recomputes each rule's consequent centroid (its own KM over the consequent set) on top
  of the firing and the final reduction.
- `fast` (hand-optimised): the same MF functions evaluated once over the whole batch (they are numpy),
  firing intervals merged per consequent (sums: exact for centre of sets, as fuzzyrules does), the
  consequent centroids computed once, then one `KM_algorithm` / `EIASC_algorithm` call per point and output:
  the reduction is the part PyIT2FLS can only do one point at a time.

A crisp interval consequent [lo, hi] is the IT2 set with UMF 1 on [lo, hi] (a degenerate trapezoid) and LMF 0,
whose centroid is exactly [lo, hi]; its domain samples the output universe and contains every lo and hi.
"""

from __future__ import annotations

import warnings

import numpy as np
import pyit2fls as p2

from benchmarks.model import FlatRule, Untranslatable, flat_rules, width_pair

ALGORITHMS = {"km": p2.KM_algorithm, "eiasc": p2.EIASC_algorithm}
T_NORMS = {"product": p2.product_t_norm, "min": p2.min_t_norm}


def input_set(t, lo: float, hi: float) -> p2.IT2FS:
    """The IT2FS of an antecedent term of a variable with universe [lo, hi]."""
    shape, fou = t.shape, t.fou
    domain = np.linspace(lo, hi, 1001)
    h = shape.height
    if shape.kind in ("triangle", "trapezoid") and fou is not None and fou.kind == "width":
        lower, upper = width_pair(shape, fou)
        mf = p2.tri_mf if shape.kind == "triangle" else p2.trapezoid_mf
        return p2.IT2FS(domain, mf, [*upper, h], mf, [*lower, h])
    if shape.kind == "gaussian" and fou is not None and fou.kind == "sigma":
        params = [shape.mean, fou.lo, fou.hi, h]
        return p2.IT2FS(domain, p2.gauss_uncert_std_umf, params, p2.gauss_uncert_std_lmf, params)
    raise Untranslatable(f"term {t.name}: {shape.kind} with fou {fou and fou.kind} is not translated")


def consequent_set(lo: float, hi: float, domain: np.ndarray) -> p2.IT2FS:
    """The IT2FS whose centroid is the interval [lo, hi]: UMF 1 on [lo, hi], LMF 0."""
    return p2.IT2FS(domain, p2.trapezoid_mf, [lo, lo, hi, hi, 1.0], p2.zero_mf, [])


class PyIT2FLSController:
    """One controller of a document, built in PyIT2FLS, for one type reduction algorithm ("km" | "eiasc")."""

    def __init__(self, controller, algorithm: str = "km") -> None:
        if controller.settings.defuzzifier != "cos":
            raise Untranslatable("only centre-of-sets controllers are translated to PyIT2FLS")
        self.algorithm = ALGORITHMS[algorithm]
        self.t_norm = T_NORMS[controller.settings.t_norm]
        self.inputs = controller.input_names
        self.outputs = controller.output_names
        self.rules: list[FlatRule] = flat_rules(controller)
        if any(r.connective != "and" for r in self.rules):
            raise Untranslatable("only 'and' rules are translated to PyIT2FLS")
        self.sets = {(v.name, t.name): input_set(t, v.lo, v.hi) for v in controller.inputs for t in v.terms}

        self.mamdani = p2.IT2Mamdani(self.t_norm, p2.max_s_norm, method="CoSet", algorithm=self.algorithm)
        consequents = {}
        for v in controller.outputs:
            bounds = {t.name: (t.fou.lo, t.fou.hi) if t.fou is not None else (t.shape.value,) * 2 for t in v.terms}
            domain = np.unique(np.concatenate([np.linspace(v.lo, v.hi, 201), np.ravel(list(bounds.values()))]))
            consequents[v.name] = {name: consequent_set(lo, hi, domain) for name, (lo, hi) in bounds.items()}
            self.mamdani.add_output_variable(v.name)
        for name in self.inputs:
            self.mamdani.add_input_variable(name)
        for r in self.rules:
            self.mamdani.add_rule([(x, self.sets[x, t]) for x, t in r.antecedent],
                                  [(y, consequents[y][t]) for y, t in r.consequents])

        # hand-optimised: one row per distinct consequent term, its centroid computed once by the peer
        self.groups: dict[str, list[str]] = {}
        self.centroids: dict[str, np.ndarray] = {}
        for y in self.outputs:
            names = sorted({t for r in self.rules for out, t in r.consequents if out == y})
            self.groups[y] = names
            self.centroids[y] = np.array([p2.Centroid(consequents[y][n], self.algorithm, consequents[y][n].domain)
                                          for n in names])

    # -- the library's own API --------------------------------------------------------------------------

    def evaluate_api(self, point: dict[str, float]) -> dict[str, tuple[float, float]]:
        """`IT2Mamdani.evaluate` at one point: {output: (y_l, y_r)}."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            tr = self.mamdani.evaluate(point)
        return {y: (float(tr[y][0]), float(tr[y][1])) for y in self.outputs}

    # -- hand-optimised ---------------------------------------------------------------------------------

    def firing(self, inputs: dict[str, np.ndarray]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Lower and upper firing per output and consequent term, (n, m) each, from the peer's MFs and t-norm."""
        memo: dict[tuple[str, str], tuple[np.ndarray, np.ndarray]] = {}
        for key, s in self.sets.items():
            x = np.asarray(inputs[key[0]], dtype=float)
            memo[key] = (s.lmf(x, s.lmf_params), s.umf(x, s.umf_params))
        n = np.asarray(inputs[self.inputs[0]]).shape
        out = {y: (np.zeros((len(self.groups[y]),) + n), np.zeros((len(self.groups[y]),) + n)) for y in self.outputs}
        for r in self.rules:
            lo, hi = 1.0, 1.0
            for key in r.antecedent:
                lo, hi = self.t_norm(lo, memo[key][0]), self.t_norm(hi, memo[key][1])
            for y, t in r.consequents:
                j = self.groups[y].index(t)
                out[y][0][j] += lo
                out[y][1][j] += hi
        return {y: (lo.T, hi.T) for y, (lo, hi) in out.items()}

    def reduce(self, y: str, lo: np.ndarray, hi: np.ndarray) -> tuple[float, float]:
        """The peer's type reduction of one point: lo, hi (m,) firing per consequent term."""
        c = self.centroids[y]
        return self.algorithm(np.column_stack([c[:, 0], c[:, 1], lo, hi]))

    def evaluate_fast(self, inputs: dict[str, np.ndarray]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Hand-optimised batch: {output: (y_l (n,), y_r (n,))}."""
        fired = self.firing({k: np.atleast_1d(v) for k, v in inputs.items()})
        out = {}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for y, (lo, hi) in fired.items():
                bounds = np.array([self.reduce(y, lo[i], hi[i]) for i in range(lo.shape[0])], dtype=float)
                out[y] = (bounds[:, 0], bounds[:, 1])
        return out

    def evaluate_fast_point(self, point: dict[str, float]) -> dict[str, float]:
        """Hand-optimised, one point: {output: (y_l + y_r) / 2}."""
        fired = self.firing(point)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return {y: p2.crisp(self.reduce(y, lo, hi)) for y, (lo, hi) in fired.items()}


def membership_mismatch(controller, samples: int = 2001) -> float:
    """Largest |peer - fuzzyrules| over lower and upper MFs of every input term, on a grid of each universe."""
    from fuzzyrules.model.footprint import interval_pair

    worst = 0.0
    for v in controller.inputs:
        x = np.linspace(v.lo, v.hi, samples)
        for t in v.terms:
            s, ours = input_set(t, v.lo, v.hi), interval_pair(t, 1.0)
            worst = max(worst, float(np.max(np.abs(s.lmf(x, s.lmf_params) - ours.lower(x)))),
                        float(np.max(np.abs(s.umf(x, s.umf_params) - ours.upper(x)))))
    return worst
