"""CMA-ES over a problem's coordinates, one generation at a time, with a checkpoint after each.

The state (`State`) holds the `cmaes.CMA` object itself (it pickles, random generator included), the
evaluations spent and the history, so that a run resumed from any checkpoint ends exactly where an
uninterrupted one does. The budget counts evaluations: whole generations are run while one more fits,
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
          start_cost: float) -> State:
    """A fresh state around x0 (the file as written), which is the best so far."""
    from cmaes import CMA

    cma = CMA(mean=np.asarray(x0, dtype=float), sigma=sigma0, bounds=bounds, seed=seed, population_size=population)
    return State(digest, cma, start_cost, best_z=list(map(float, x0)), best_cost=start_cost)


def generations_left(state: State, budget: int) -> int:
    """Whole generations that still fit in the budget."""
    return max(0, (budget - state.evaluations) // state.cma.population_size)


def step(state: State, costs_of: Callable[[Sequence[np.ndarray]], list[float]]) -> State:
    """One generation: ask, evaluate all at once, tell, record."""
    cma = state.cma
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
        if on_generation is not None:
            on_generation(state)
    return state
