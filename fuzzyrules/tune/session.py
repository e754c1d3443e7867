"""One tune from spec to files: build the problem and its evaluators, start or resume a state, run it, and
produce the outputs (the tuned file, report.json, the figures) as bytes for the caller to write."""

from __future__ import annotations

import io
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fuzzyrules.errors import FuzzyRulesError, error
from fuzzyrules.tune import objective, optimise, report
from fuzzyrules.tune.problem import build
from fuzzyrules.tune.spec import TuneSpec

CHECKPOINT = "checkpoint.pkl"
LOCAL_ONLY = "--workers and --scheduler run closed-loop tunes: a data fit runs in this process"


class TuneError(FuzzyRulesError):
    """A tune that cannot go on (a checkpoint of another spec, a start file that fails its own objective)."""


@dataclass
class Outputs:
    """The files of a finished tune (name -> content) and what to print."""

    files: dict[str, bytes | str]
    costs: dict
    summaries: dict


class Session:
    """A tune of `spec` (see `fuzzyrules.tune`)."""

    def __init__(self, spec: TuneSpec, spec_text: str, budget: int | None = None, executor=None) -> None:
        """`executor` (entered, `fuzzyrules.study.execute`): the closed loop runs through the sweep engine."""
        self.spec, self.spec_text = spec, spec_text
        self.budget = budget if budget is not None else spec.optimiser.budget
        self.problem = _build(spec, spec_text)
        if executor is not None and spec.closed_loop is None:
            raise TuneError([error(LOCAL_ONLY, code="tune")])
        self.train, self.heldout = objective.evaluators(spec, spec_text, self.problem, executor)
        self.digest = spec.digest(self.problem.text)
        self.population = optimise.population_size(self.problem.size, spec.optimiser.population)
        if spec.optimiser.method == "optuna":
            from fuzzyrules.tune.optuna_search import require

            require()  # before any evaluation
        if self.budget < self.population:
            raise TuneError([error(f"a budget of {self.budget} evaluations is less than one generation "
                                   f"({self.population} candidates)", hint="raise the budget, or set "
                                   "[optimiser] population", code="tune")])

    def costs_of(self, zs) -> list[float]:
        """A generation's costs (invalid candidates penalised, the rest in one evaluator call)."""
        return objective.generation_costs(self.problem, self.train, zs)

    def start(self) -> optimise.State:
        """A fresh state; the start file's training cost is its reference."""
        values = self.problem.values(self.problem.start)
        first = objective.candidate(self.problem, values)
        if first is None:
            raise TuneError([error(f"the start file {self.problem.path} does not pass its own checks once "
                                   "rewritten", code="tune")])
        cost = self.train.costs([first])[0]
        o = self.spec.optimiser
        return optimise.start(self.digest, self.problem.start, self.problem.bounds, o.sigma0, o.seed,
                              self.population, cost, o.method)

    def resume(self, data: bytes, where: str) -> optimise.State:
        """The state of a checkpoint of this very spec (budget aside) and rules file."""
        try:
            state = optimise.State.loads(data)
        except ValueError as e:
            raise TuneError([error(f"{where}: {e}", hint="remove it, or pass --force to start over",
                                   code="tune")]) from None
        if state.digest != self.digest:
            raise TuneError([error(f"{where} is the checkpoint of another spec or rules file",
                                   hint="use another --out, or pass --force to start over", code="tune")])
        return state

    def run(self, state: optimise.State, on_generation: Callable[[optimise.State], None] | None = None):
        return optimise.run(state, self.budget, self.costs_of, on_generation)

    def finish(self, state: optimise.State) -> Outputs:
        """Evaluate start and tuned on the training and held-out sets; the files of the result."""
        import cmaes
        import matplotlib

        import fuzzyrules

        problem = self.problem
        start_values = problem.values(problem.start)
        tuned_values = problem.values(np.asarray(state.best_z))
        start = objective.candidate(problem, start_values)
        tuned = objective.candidate(problem, tuned_values)
        costs = {"training": {"start": state.start_cost, "tuned": state.best_cost},
                 "heldout": {"start": None, "tuned": None}}
        summaries = {}
        if self.heldout is not None:
            summaries = {"heldout": {"start": self.heldout.summary(start), "tuned": self.heldout.summary(tuned)}}
            costs["heldout"] = {k: summaries["heldout"][k]["cost"] for k in ("start", "tuned")}
        name = Path(problem.path).name
        text = problem.render(tuned_values, report.header(self.spec, problem, state, costs, fuzzyrules.__version__),
                              final=True)
        final = fuzzyrules.loads(text, name)
        versions = {"fuzzyrules": fuzzyrules.__version__, "cmaes": cmaes.__version__, "numpy": np.__version__,
                    "matplotlib": matplotlib.__version__}
        if self.spec.optimiser.method == "optuna":
            import optuna

            versions["optuna"] = optuna.__version__
        content = report.report(self.spec, problem, state, start_values, tuned_values, costs, summaries, name,
                                versions, self.budget)
        title = f"{self.spec.controller} ({self.spec.kind.upper()}): {report.objective_text(self.spec)}"
        return Outputs({
            name: text,
            "report.json": json.dumps(content, indent=2) + "\n",
            "convergence.png": _png(report.convergence_figure(state, _short(title))),
            "membership.png": _png(report.membership_figure(problem, start.document, final, _short(title))),
        }, costs, summaries)


def _build(spec: TuneSpec, spec_text: str):
    """`problem.build`; when the spec's entries have problems, those of its scenarios are reported with them."""
    from fuzzyrules.errors import sort_diagnostics
    from fuzzyrules.tune.spec import TuneSpecError

    try:
        return build(spec, spec_text)
    except TuneSpecError as e:
        found, sources = list(e.diagnostics), dict(e.sources)
        if spec.closed_loop is not None:
            from fuzzyrules.tune.closed import training_set

            for heldout in (False, True):
                try:
                    training_set(spec, spec_text, heldout)
                except TuneSpecError as late:
                    found += late.diagnostics
                    sources.update(late.sources)
        raise TuneSpecError(sort_diagnostics(found), sources) from None


def _short(title: str, width: int = 100) -> str:
    """The title on at most two lines."""
    import textwrap

    return "\n".join(textwrap.wrap(title, width, max_lines=2, placeholder=" ..."))


def _png(fig) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", metadata={"Software": None})  # no version stamp: identical runs, bytes
    return buffer.getvalue()
