"""What a tune leaves behind: the header of the tuned file, `report.json`, and two figures (PNG).

`convergence_figure`: the best cost so far against evaluations, with each generation's best and median.
`membership_figure`: every tuned variable before (left) and after (right), footprints shaded.
"""

from __future__ import annotations

import textwrap

import numpy as np

from fuzzyrules.tune.problem import Problem
from fuzzyrules.tune.spec import TuneSpec

METHODS = {"cmaes": "CMA-ES", "optuna": "optuna TPE"}
KEYS = {
    "parameters": "every number the tune writes: its path (and aliases, for variables declared together), "
                  "its value in the input file (start) and in the tuned file (tuned)",
    "coordinates": "the search's free coordinates (fuzzyrules.tune.params): names, box, start and tuned",
    "costs": "objective values (lower is better) of the start and the tuned file, on the training data / "
             "seeds and on the held-out ones (null when none were given)",
    "summaries": "what the held-out evaluation measured for the start and the tuned file",
    "history": "one entry per generation: evaluations so far, the generation's best and median cost, the "
               "best so far, and every candidate's cost (1e12 = rejected by the checks, never evaluated)",
}


def objective_text(spec: TuneSpec) -> str:
    """One line saying what the tune fitted against."""
    if spec.data is not None:
        held = f", held out: {spec.data.heldout}" if spec.data.heldout else ""
        return f"data fit ({spec.data.metric.upper()}) of {spec.data.csv}{held}"
    loop = spec.closed_loop
    held = loop.heldout_scenarios or loop.scenarios
    return (f"closed loop ({loop.role}, {loop.preset} preset): {', '.join(loop.scenarios)} x seeds "
            f"{loop.seeds.first}..{loop.seeds.first + loop.seeds.count - 1}; held out: {', '.join(held)} x seeds "
            f"{loop.heldout_seeds.first}..{loop.heldout_seeds.first + loop.heldout_seeds.count - 1}")


def _cost(v: float | None) -> str:
    return "n/a" if v is None else f"{v:.6g}"


def header(spec: TuneSpec, problem: Problem, state, costs: dict, version: str) -> str:
    """The comment lines (without `# `) put above the tuned file."""
    from pathlib import Path

    blocks = ", ".join(b.label for b in problem.blocks)
    lines = [
        f"Tuned by `fuzzy tune` (fuzzyrules {version}) from {Path(problem.path).name}, as {spec.kind.upper()} "
        f"controller '{spec.controller}': {problem.size} coordinates over {len(problem.tuned)} numbers: {blocks}.",
        f"Against: {objective_text(spec)}.",
        f"{METHODS[spec.optimiser.method]} seed {spec.optimiser.seed}, population {state.cma.population_size}, "
        f"{state.evaluations} "
        f"evaluations ({state.generation} generations).",
        f"Training cost: {_cost(costs['training']['start'])} (start) -> {_cost(costs['training']['tuned'])} (tuned); "
        f"held-out cost: {_cost(costs['heldout']['start'])} (start) -> {_cost(costs['heldout']['tuned'])} (tuned).",
    ]
    return "\n".join(w for line in lines for w in textwrap.wrap(line, 104, break_on_hyphens=False))


def report(spec: TuneSpec, problem: Problem, state, start: dict, tuned: dict, costs: dict, summaries: dict,
           out_name: str, versions: dict, budget: int) -> dict:
    """The JSON-ready report."""
    z_tuned = np.asarray(state.best_z)
    return {
        "about": "fuzzy tune report: what was tuned, against what, and how it went",
        "keys": KEYS,
        "versions": versions,
        "spec": {"path": spec.source, "content": spec.model_dump(mode="json")},
        "rules": {"input": problem.path, "output": out_name, "controller": spec.controller, "kind": spec.kind},
        "objective": objective_text(spec),
        "optimiser": {"method": spec.optimiser.method, "seed": spec.optimiser.seed,
                      "population": state.cma.population_size,
                      "sigma0": spec.optimiser.sigma0, "budget": budget,
                      "evaluations": state.evaluations, "generations": state.generation},
        "parameters": [{"path": problem.sites[i].path, "aliases": list(problem.sites[i].paths[1:]),
                        "start": problem.sites[i].value, "tuned": tuned.get(i, problem.sites[i].value)}
                       for i in problem.tuned],
        "coordinates": {"names": problem.names, "lo": problem.bounds[:, 0].tolist(),
                        "hi": problem.bounds[:, 1].tolist(), "start": problem.start.tolist(),
                        "tuned": z_tuned.tolist()},
        "costs": costs,
        "summaries": summaries,
        "history": state.history,
    }


def convergence_figure(state, title: str):
    """Best cost so far against evaluations (log scale when it spans decades)."""
    from matplotlib.figure import Figure

    from fuzzyrules.tune.objective import PENALTY

    fig = Figure(figsize=(7.5, 4.2), dpi=120, layout="constrained")
    ax = fig.add_subplot()
    h = state.history
    evals = [0] + [g["evaluations"] for g in h]
    ax.step(evals, [state.start_cost] + [g["best_so_far"] for g in h], where="post", color="C0", linewidth=2,
            label="best so far")
    real = [(g["evaluations"], g["best"], g["median"]) for g in h]
    ax.plot([e for e, b, _ in real if b < PENALTY], [b for _, b, _ in real if b < PENALTY], "o", color="C1",
            markersize=4, label="generation best")
    ax.plot([e for e, _, m in real if m < PENALTY], [m for _, _, m in real if m < PENALTY], "x", color="C2",
            markersize=4, label="generation median")
    ax.axhline(state.start_cost, color="0.4", linestyle="--", linewidth=1, label="start (the input file)")
    shown = [state.start_cost] + [v for _, b, m in real for v in (b, m) if v < PENALTY]
    if min(shown) > 0 and max(shown) / min(shown) > 30:
        ax.set_yscale("log")
    ax.set_xlabel("evaluations")
    ax.set_ylabel("cost (lower is better)")
    ax.set_title(title, fontsize=10)
    ax.grid(True, color="0.88", linewidth=0.6)
    ax.legend(frameon=False, fontsize=9)
    return fig


def membership_figure(problem: Problem, before, after, title: str):
    """Each tuned variable before and after, the nominal MF solid, the footprint shaded."""
    from matplotlib.figure import Figure

    from fuzzyrules.plot.membership import draw_variable

    seen: list[tuple[str, str]] = []
    for i in problem.tuned:
        s = problem.sites[i]
        if (s.controller, s.variables[0]) not in seen:
            seen.append((s.controller, s.variables[0]))
    fig = Figure(figsize=(12, 3.2 * len(seen)), dpi=110, layout="constrained")
    axes = fig.subplots(len(seen), 2, squeeze=False)
    for row, (controller, name) in enumerate(seen):
        for col, (doc, when) in enumerate(((before, "before"), (after, "after"))):
            entity = doc.find(controller)
            var = next(v for v in (*entity.inputs, *entity.outputs) if v.name == name)
            ax = axes[row, col]
            draw_variable(ax, var)
            ax.set_title(f"{controller}: {var.role} {name} ({when})", fontsize=10)
    fig.suptitle(title, fontsize=11)
    return fig
