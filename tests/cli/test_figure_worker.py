"""trajectory.png drawn by `fuzzy simulate`'s second process (cli/figure_worker.py): the same bytes as drawn
in-process, a clean failure when the child fails, and no child left behind by Ctrl-C."""

from __future__ import annotations

import uuid
from pathlib import Path

import pytest

from fuzzyrules.sim.loop import Options, simulate
from fuzzyrules_cli import figure_worker, main
from fuzzyrules_cli.simulate import load

from ..conftest import ROOT
from .test_interrupt import ENV, files_in, interrupt, run_main  # noqa: F401  run_main is a fixture

HANG = 600  # seconds: a guard against a child that never ends, not a time budget


@pytest.fixture(scope="module")
def fig13():
    s = load("fig13")
    return s, simulate([s], [0], Options(kind="t1"))


def test_the_child_draws_the_same_png_bytes_as_the_command_in_process(fig13):
    s, result = fig13
    worker = figure_worker.Worker()
    worker.start()
    assert worker.process is not None
    try:
        worker.send(result, s, 0)
        drawn = worker.png()
    finally:
        worker.close()
    assert drawn == figure_worker.png_bytes(result, s, 0)
    assert drawn.startswith(b"\x89PNG\r\n\x1a\n") and drawn.endswith(b"IEND\xaeB`\x82")  # whole file


def test_a_failing_child_is_a_figure_failure_naming_its_error(fig13):
    s, result = fig13
    worker = figure_worker.Worker()
    worker.start()
    try:
        worker.send(result, s, 5)  # no robot 5: the child raises IndexError
        with pytest.raises(figure_worker.FigureFailed, match=r"exit 1\): IndexError: robot index 5 out of range"):
            worker.png()
    finally:
        worker.close()


def test_a_child_that_gets_nothing_ends_by_itself():
    worker = figure_worker.Worker()
    worker.start()
    worker.process.stdin.close()  # the command ended before the run (an error in the scenario, say)
    assert worker.process.wait(timeout=HANG) == 0
    worker.close()


def test_without_a_child_the_figure_is_drawn_in_process(monkeypatch, fig13):
    s, result = fig13
    monkeypatch.setenv(figure_worker.VARIABLE, "0")
    worker = figure_worker.Worker()
    worker.start()
    assert worker.process is None
    worker.send(result, s, 0)
    assert worker.png() == figure_worker.png_bytes(result, s, 0)
    worker.close()


def test_simulate_fails_cleanly_when_the_figure_process_fails(run_main, monkeypatch, tmp_path):  # noqa: F811
    def failed(self):
        raise figure_worker.FigureFailed("the process drawing trajectory.png failed (exit 1): MemoryError")

    monkeypatch.setattr(figure_worker.Worker, "png", failed)
    code, out, err = run_main("simulate", "fig13", "--out", str(tmp_path / "run"))
    assert code == main.EXIT_INTERNAL
    assert err.startswith("fuzzy: internal error: FigureFailed: the process drawing trajectory.png failed (exit 1): "
                          "MemoryError")
    assert files_in(tmp_path / "run") == []


def _processes_marked(mark: str) -> list[int]:
    """Live processes whose environment holds `mark` (the children of one test's command)."""
    found = []
    for proc in Path("/proc").iterdir():
        try:
            if proc.name.isdigit() and mark.encode() in (proc / "environ").read_bytes():
                found.append(int(proc.name))
        except OSError:  # ended meanwhile, or not ours to read
            pass
    return found


def test_ctrl_c_during_the_run_exits_130_writes_nothing_and_leaves_no_figure_process(tmp_path):
    mark = f"fuzzy-figure-test-{uuid.uuid4()}"
    out = tmp_path / "run"
    result = interrupt(["simulate", str(ROOT / "scenarios" / "fig14_circle_obstacles.toml"), "--out", str(out)],
                       "figure process", cwd=tmp_path, env={**ENV, "FIGURE_TEST_MARK": mark})
    assert result.returncode == 130, result.stderr
    assert result.stderr == "fuzzy: interrupted\n"
    assert files_in(out) == []
    assert _processes_marked(mark) == []  # the command killed and reaped its child before it exited


def test_the_child_imports_the_figure_code_without_numba_or_the_scenario_model():
    import json
    import subprocess
    import sys

    code = ("import json, sys, pickle, fuzzyrules.plot.trajectory, fuzzyrules_cli.figure_worker\n"
            "import fuzzyrules.sim.result\n"
            "print(json.dumps(sorted(sys.modules)))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=HANG)
    modules = set(json.loads(done.stdout))
    assert not {"numba", "fuzzyrules.sim.scenario", "fuzzyrules.robot.world", "fuzzyrules.sim.loop"} & modules
