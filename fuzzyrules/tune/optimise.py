"""CMA-ES over a problem's coordinates, one generation at a time, with a checkpoint after each.

The state (`State`) holds the `cmaes.CMA` object itself, the evaluations spent and the history. A CMA
pickles without its random generator (cmaes' `__getstate__` drops `_rng`, an unpickled one draws from a fresh
unseeded generator), so each generation reseeds it (`reseed_rng`, public) from the run's seed and the
generation's number. A CMA also pickles its covariance as one triangle (made exactly symmetric again when
loaded, which changes the last bits of what it samples next), so every run goes on from its own checkpoint
after each generation (`run`): a run resumed from any checkpoint ends exactly where an uninterrupted one
does, bit for bit. The budget counts evaluations: whole generations are run while one more fits,
so a run spends at most `budget` (the start's own evaluation, the reference cost, is not counted).
"""

from __future__ import annotations

import pickle
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

FORMAT = 1
"""Checkpoint format version."""


@dataclass
class State:
    """Everything a run needs to go on."""

    digest: str
    cma: object
    start_cost: float
    seed: int = 0
    evaluations: int = 0
    generation: int = 0
    best_z: list[float] = field(default_factory=list)
    best_cost: float = float("inf")
    history: list[dict] = field(default_factory=list)

    def dumps(self) -> bytes:
        """The checkpoint's bytes."""
        return pickle.dumps({"format": FORMAT, **self.__dict__}, protocol=pickle.HIGHEST_PROTOCOL)

    @classmethod
    def loads(cls, data: bytes) -> State:
        """A state from checkpoint bytes (ValueError if they are not a checkpoint of this format)."""
        try:
            content = pickle.loads(data)  # noqa: S301 - the user's own output folder
        except Exception as e:  # noqa: BLE001 - any unreadable file is "not a checkpoint"
            raise ValueError(f"not a checkpoint ({type(e).__name__})") from None
        if not isinstance(content, dict) or content.pop("format", None) != FORMAT:
            raise ValueError("a checkpoint of another format")
        return cls(**content)


def population_size(n: int, given: int | None) -> int:
    """CMA-ES's default 4 + floor(3 ln n), or the spec's."""
    return given if given is not None else 4 + int(3 * np.log(max(n, 1)))


def start(digest: str, x0: np.ndarray, bounds: np.ndarray, sigma0: float, seed: int, population: int,
          start_cost: float, method: str = "cmaes") -> State:
    """A fresh state around x0 (the file as written), which is the best so far. `method`: `cmaes`, or
    `optuna` (`fuzzyrules.tune.optuna_search`: its TPE sampler; the state's `cma` is then that search)."""
    if method == "optuna":
        from fuzzyrules.tune.optuna_search import OptunaSearch, require

        require()
        search = OptunaSearch(x0, bounds, start_cost, population)
        state = State(digest, search, start_cost, seed, best_z=list(map(float, x0)), best_cost=start_cost)
        return State.loads(state.dumps())
    from cmaes import CMA

    cma = CMA(mean=np.asarray(x0, dtype=float), sigma=sigma0, bounds=bounds, seed=seed, population_size=population)
    state = State(digest, cma, start_cost, seed, best_z=list(map(float, x0)), best_cost=start_cost)
    return State.loads(state.dumps())


def generation_seed(seed: int, generation: int) -> int:
    """The random seed of one generation's samples (a 32-bit mix of the run's seed and the generation)."""
    return (seed * 0x9E3779B1 + generation * 0x85EBCA77 + 1) % 2**32


def generations_left(state: State, budget: int) -> int:
    """Whole generations that still fit in the budget."""
    return max(0, (budget - state.evaluations) // state.cma.population_size)


def step(state: State, costs_of: Callable[[Sequence[np.ndarray]], list[float]]) -> State:
    """One generation: ask, evaluate all at once, tell, record."""
    cma = state.cma
    cma.reseed_rng(generation_seed(state.seed, state.generation))
    zs = [cma.ask() for _ in range(cma.population_size)]
    costs = [float(c) for c in costs_of(zs)]
    cma.tell(list(zip(zs, costs)))
    k = int(np.argmin(costs))
    state.evaluations += len(zs)
    state.generation += 1
    if costs[k] < state.best_cost:
        state.best_cost, state.best_z = costs[k], list(map(float, zs[k]))
    state.history.append({"generation": state.generation, "evaluations": state.evaluations,
                          "best": costs[k], "median": float(np.median(costs)), "best_so_far": state.best_cost,
                          "costs": costs})
    return state


def run(state: State, budget: int, costs_of: Callable[[Sequence[np.ndarray]], list[float]],
        on_generation: Callable[[State], None] | None = None) -> State:
    """Generations until the budget is spent; `on_generation` (the checkpoint) after each."""
    for _ in range(generations_left(state, budget)):
        step(state, costs_of)
        state = State.loads(state.dumps())  # on from the checkpoint itself, as a resumed run goes on
        if on_generation is not None:
            on_generation(state)
    return state
