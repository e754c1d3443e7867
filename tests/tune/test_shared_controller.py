"""A tune's batch mixes candidate attraction files over one avoidance file: the loop evaluates the shared
avoidance system once per tick over all robots, and every robot's run is bit for bit its run alone."""

from __future__ import annotations

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules.sim.loop import Options, simulate
from fuzzyrules.sim.scenario import load_scenario

from ..conftest import ROOT


def _scenario(rules, t_max=4.0):
    s = load_scenario(ROOT / "scenarios" / "fig14_circle_obstacles.toml")
    s = s.model_copy(update={"control": s.control.model_copy(update={"t_max": t_max})})
    return s.model_copy(update={"rules": s.rules.model_copy(update={"attraction": str(rules)})})


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """The shipped attraction file and two variants (other distance and bearing terms: other trajectories)."""
    folder = tmp_path_factory.mktemp("candidates")
    text = (ROOT / "rules" / "attraction.rules").read_text()
    variants = [text, text.replace("triangle(0, 175, 350)", "triangle(0, 120, 350)"),
                text.replace("gaussian(-pi/6, 0.22)", "gaussian(-pi/5, 0.25)").replace(
                    "gaussian(pi/6, 0.22)", "gaussian(pi/5, 0.25)")]
    paths = []
    for k, v in enumerate(variants):
        paths.append((folder / f"candidate-{k}.rules").resolve())
        paths[-1].write_text(v)
    return paths


class _Counting:
    """A compiled controller that counts its batched calls."""

    calls: list = []

    def __init__(self, inner) -> None:
        self.inner = inner

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def evaluate(self, inputs):
        _Counting.calls.append(("evaluate", len(next(iter(inputs.values())))))
        return self.inner.evaluate(inputs)

    def evaluate_signals(self, inputs):
        _Counting.calls.append(("signals", len(next(iter(inputs.values())))))
        return self.inner.evaluate_signals(inputs)


@pytest.mark.parametrize("preset", ["paper", "robust"])
def test_a_mixed_batch_runs_each_robot_as_alone(files, preset):
    options = Options(kind="it2", preset=preset, sensor_noise=20.0, target_noise=2.0, wheel_slip=0.02)
    order = [0, 1, 2, 1, 0, 2]
    seeds = [3, 4, 5, 6, 7, 8]
    batch = simulate([_scenario(files[k]) for k in order], seeds, options)
    trajectories = {tuple(batch.pose[:, i, 0]) for i in range(len(order))}
    assert len(trajectories) == len(order)  # six different runs: the comparison below means something
    for i, (k, seed) in enumerate(zip(order, seeds)):
        alone = simulate([_scenario(files[k])], [seed], options)
        steps = len(alone.t)
        assert np.array_equal(batch.pose[:steps, i], alone.pose[:, 0])
        assert np.array_equal(batch.wheels[:steps, i], alone.wheels[:, 0])
        assert batch.metrics[i] == alone.metrics[0]


def test_the_shared_avoidance_system_runs_once_per_tick(files, monkeypatch):
    compile_ = fuzzyrules.compile
    monkeypatch.setattr(fuzzyrules, "compile", lambda *a, **k: _Counting(compile_(*a, **k)))
    _Counting.calls = []
    order = [0, 1, 2, 0, 1, 2, 0]
    result = simulate([_scenario(files[k], t_max=1.0) for k in order], list(range(7)), Options(preset="paper"))
    ticks = len(result.t)
    signals = [n for what, n in _Counting.calls if what == "signals"]
    evaluations = sorted(n for what, n in _Counting.calls if what == "evaluate")
    assert signals == [7] * ticks  # one call over all seven robots, not one per attraction file
    assert evaluations == sorted([3, 2, 2] * ticks)  # each attraction file on its own robots
