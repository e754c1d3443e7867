"""optuna as the optimiser (`[optimiser] method = "optuna"`, `fuzzy tune --optimizer optuna`): its TPE sampler
(multivariate) over the box of the coordinates, a generation of `population_size` trials asked at once.

optuna is optional: `require()` says how to install it. The state is the list of evaluated trials
(coordinates and cost), the start among them; each generation builds an in-memory study of those trials
with a sampler seeded from the run's seed and the generation (TPE keeps no state but its random
generator), so a resumed run samples exactly what an uninterrupted one does. It offers the interface
`optimise.step` drives (`population_size`, `reseed_rng`, `ask`, `tell`), as `cmaes.CMA` does.
"""

from __future__ import annotations

import numpy as np

from fuzzyrules.errors import FuzzyRulesError, error

MISSING = "optuna is not installed: pip install optuna (or choose [optimiser] method = \"cmaes\", the default)"


def require() -> None:
    """Refuse with a clear message when optuna is not installed."""
    import importlib.util

    if importlib.util.find_spec("optuna") is None:
        raise FuzzyRulesError([error(MISSING, code="tune")])


class OptunaSearch:
    """TPE over `bounds`, one generation at a time; picklable (plain lists)."""

    def __init__(self, x0, bounds, start_cost: float, population_size: int) -> None:
        self.bounds = np.asarray(bounds, dtype=float).tolist()
        self.population_size = population_size
        self.trials: list[tuple[list[float], float]] = [(list(map(float, x0)), float(start_cost))]
        self._seed = 0
        self._asked: list = []
        self._study = None

    def reseed_rng(self, seed: int) -> None:
        self._seed, self._study = int(seed), None

    def _distributions(self) -> dict:
        from optuna.distributions import FloatDistribution

        return {f"z{i:03d}": FloatDistribution(lo, hi) for i, (lo, hi) in enumerate(self.bounds)}

    def _ensure(self):
        import optuna

        if self._study is None:
            optuna.logging.set_verbosity(optuna.logging.WARNING)
            sampler = optuna.samplers.TPESampler(seed=self._seed, multivariate=True,
                                                 n_startup_trials=self.population_size, constant_liar=False)
            study = optuna.create_study(direction="minimize", sampler=sampler)
            spaces = self._distributions()
            names = list(spaces)
            study.add_trials([optuna.trial.create_trial(params=dict(zip(names, z)), distributions=spaces, value=v)
                              for z, v in self.trials])
            self._study, self._asked = study, []
        return self._study

    def ask(self) -> np.ndarray:
        trial = self._ensure().ask(self._distributions())
        self._asked.append(trial)
        return np.array([trial.params[name] for name in self._distributions()], dtype=float)

    def tell(self, pairs) -> None:
        for trial, (z, cost) in zip(self._asked, pairs):
            self._study.tell(trial, float(cost))
            self.trials.append((list(map(float, z)), float(cost)))
        self._asked = []
        self._study = None  # the next generation starts from the trials alone, as a resumed one does

    def __getstate__(self) -> dict:
        return {"bounds": self.bounds, "population_size": self.population_size, "trials": self.trials,
                "_seed": self._seed, "_asked": [], "_study": None}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
