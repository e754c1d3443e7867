"""The study on a real local Dask cluster of two worker processes: the same bytes as in this process, even
when a worker is killed in the middle; an unreachable scheduler is one line and exit 1.

One cluster for the module (starting one costs seconds), in one xdist group so that two never run at once.
"""

from __future__ import annotations

import logging
import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from fuzzyrules.study import engine
from fuzzyrules.study.execute import Dask, InProcess
from fuzzyrules.study.plan import make_plan
from fuzzyrules.study.spec import load_spec

from .helpers import SPEC, outputs, write_study

pytestmark = pytest.mark.xdist_group("dask")
distributed = pytest.importorskip("distributed")

# 32 runs in 16 chunks of 2: enough chunks that a worker dies with work in hand
KILL_SPEC = SPEC.replace("count = 2", "count = 4")


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  silence_logs=logging.CRITICAL) as local:
        yield local


def run(spec_path: Path, out: Path, executor, chunk_size: int, progress=None):
    spec, text = load_spec(spec_path)
    with executor:
        return engine.sweep(make_plan(spec, text, chunk_size), text, out, executor, progress=progress)


def test_two_workers_write_the_bytes_one_process_writes(cluster, tmp_path):
    spec = write_study(tmp_path)
    alone = run(spec, tmp_path / "alone", InProcess(), chunk_size=3)
    shared = run(spec, tmp_path / "dask", Dask(scheduler=cluster.scheduler_address), chunk_size=5)
    assert alone.ran == 8 and shared.ran == 4  # 4 (condition, variant) x 4 runs
    assert outputs(tmp_path / "dask") == outputs(tmp_path / "alone")


def test_a_worker_killed_in_the_middle_changes_nothing(cluster, tmp_path):
    spec = write_study(tmp_path, KILL_SPEC)
    executor = Dask(scheduler=cluster.scheduler_address)
    killed = []

    def kill_a_busy_worker(done: int, total: int) -> None:
        # the readiness signal: a chunk has come back (and been written), the others are out on the workers
        if done == 0 or killed or done == total:
            return
        busy = [w for w, keys in executor.client.processing().items() if keys]
        pids = executor.client.run(os.getpid, workers=busy[:1])
        (pid,) = pids.values()
        os.kill(pid, signal.SIGKILL)
        killed.append((pid, done, total))

    outcome = run(spec, tmp_path / "killed", executor, chunk_size=2, progress=kill_a_busy_worker)
    assert killed and killed[0][1] < killed[0][2]  # it died while there was work left
    with pytest.raises(ProcessLookupError):
        os.kill(killed[0][0], 0)  # and it is gone for good (the nanny started a new process)
    assert outcome.ran == 16 and not outcome.failures
    run(spec, tmp_path / "calm", InProcess(), chunk_size=2)
    assert outputs(tmp_path / "killed") == outputs(tmp_path / "calm")


def test_an_unreachable_scheduler_is_one_line_and_exit_1(tmp_path):
    with socket.socket() as s:  # a port nothing listens on: bound, then closed
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    spec = write_study(tmp_path)
    done = subprocess.run([sys.executable, "-m", "fuzzyrules", "sweep", str(spec), "--out", str(tmp_path / "out"),
                           "--scheduler", f"tcp://127.0.0.1:{port}", "--connect-timeout", "0.5"],
                          capture_output=True, text=True, env={**os.environ, "NO_COLOR": "1", "COLUMNS": "200"})
    assert done.returncode == 1, done.stderr
    lines = [line for line in done.stdout.splitlines() + done.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith(f"error: cannot reach the Dask scheduler at tcp://127.0.0.1:{port}")
    assert not (tmp_path / "out").exists()


def test_a_cluster_without_dashboard_leaves_port_8787_alone(recwarn):
    """Another cluster (or anything) may hold Dask's default port: ours then neither takes it nor warns."""
    with socket.socket() as held:
        try:
            held.bind(("127.0.0.1", 8787))
            held.listen()
        except OSError:
            pass  # already held by something else: the same situation
        with Dask(workers=1, dashboard=False) as executor:
            port = executor.cluster.scheduler.http_server.port
            assert executor.workers == 1
    assert port != 8787
    assert not [w for w in recwarn if "8787" in str(w.message)]
