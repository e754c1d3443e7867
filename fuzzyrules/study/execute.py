"""Executors: where the chunks run. The same task either way (the engine's: `fuzzyrules.study.task.run_into`
for a study folder, `runs.run_chunk` for one held in memory).

* `InProcess`: one after the other in this process (`fuzzy compare`: no cluster to start, nothing to wait for).
* `Dask`: a `dask.distributed` cluster, a local one of worker processes (one per core by default) or a
  running one at a scheduler address. Dask re-runs the tasks of a worker that dies (the nanny restarts it).
  Workers write their chunk files themselves where they see the output folder, else send the bytes back
  (`fuzzyrules.study.task`); they need the scenario and .rules files at the same paths (a shared file system).

The local cluster runs with Dask's housekeeping slowed down (`QUIET`): this process hosts the scheduler and
the nannies, and on a 2-core machine their default polling (event-loop ticks every 20 ms, memory checks
every 100 ms, system monitors every 500 ms, the workers' profiler every 10 ms) took about a tenth of a core
from the two workers.
"""

from __future__ import annotations

import importlib.util
import logging
import os
from collections.abc import Callable, Iterable, Iterator

from fuzzyrules.errors import error
from fuzzyrules.study.store import StudyError


QUIET = {
    "distributed.worker.profile.enabled": False,  # a stack sample every 10 ms in each worker
    "distributed.worker.memory.monitor-interval": "1s",  # the nannies' memory checks of their workers
    "distributed.admin.tick.interval": "500ms",  # each server's event-loop health check
    "distributed.admin.tick.cycle": "5s",
    "distributed.admin.system-monitor.interval": "5s",  # psutil samples of every server (dashboard plots)
    "distributed.admin.system-monitor.disk": False,
}
"""Dask settings of the local cluster: the same scheduling and fault tolerance, less polling."""


class InProcess:
    """Run each task here, in order."""

    dashboard: str | None = None
    note: str | None = None
    workers = 1

    def __enter__(self) -> InProcess:
        return self

    def __exit__(self, *exc) -> None:
        return None

    def map(self, fn: Callable, tasks: Iterable, keys: Iterable[str]) -> Iterator[tuple[object, object]]:
        """(task, fn(task)) for every task, as each finishes."""
        for task in tasks:
            yield task, fn(task)

    def cancel(self) -> None:
        return None


class Dask:
    """A Dask client: of a new local cluster (`workers` processes, one thread each) or of `scheduler`."""

    def __init__(self, workers: int | None = None, scheduler: str | None = None, connect_timeout: float = 10.0,
                 dashboard: bool = True) -> None:
        self.wanted = workers or os.cpu_count() or 1
        self.scheduler = scheduler
        self.connect_timeout = connect_timeout
        self.want_dashboard = dashboard
        self.client = self.cluster = None
        self._quiet = None
        self.dashboard: str | None = None
        self.note: str | None = None
        self._futures: list = []

    @property
    def workers(self) -> int:
        return len(self.client.scheduler_info(n_workers=-1)["workers"]) if self.client is not None else 0

    def __enter__(self) -> Dask:
        from distributed import Client, LocalCluster

        if self.scheduler is not None:
            try:
                self.client = Client(self.scheduler, timeout=f"{self.connect_timeout}s")
            except (OSError, TimeoutError, ValueError) as e:
                raise StudyError([error(f"cannot reach the Dask scheduler at {self.scheduler}: "
                                        f"{str(e).splitlines()[0] if str(e) else type(e).__name__}")]) from None
            self.dashboard = self.client.dashboard_link
            return self
        bokeh = importlib.util.find_spec("bokeh") is not None
        if self.want_dashboard and not bokeh:
            self.note = "no dashboard: it needs bokeh (pip install 'bokeh>=3.1')"
        address = ":0" if self.want_dashboard and bokeh else None
        import dask

        self._quiet = dask.config.set(QUIET)  # read by the scheduler, the nannies and the workers they start
        try:  # one single-threaded process per core: the simulator is numpy-bound, holding the GIL in between
            # Without a dashboard the scheduler still serves HTTP (health, metrics) on 8787 by default, and
            # warns when another cluster holds that port: a free local port instead.
            self.cluster = LocalCluster(n_workers=self.wanted, threads_per_worker=1, processes=True,
                                        dashboard_address=address, silence_logs=logging.CRITICAL,
                                        scheduler_kwargs=None if address else {"dashboard_address": "127.0.0.1:0"})
            self.client = Client(self.cluster)
        except BaseException:
            self.__exit__()
            raise
        self.dashboard = self.client.dashboard_link if address else None
        return self

    def __exit__(self, *exc) -> None:
        self.cancel()
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        if self._quiet is not None:
            self._quiet.__exit__(None, None, None)
        self.client = self.cluster = self._quiet = None

    def map(self, fn: Callable, tasks: Iterable, keys: Iterable[str]) -> Iterator[tuple[object, object]]:
        """(task, fn(task)) as the workers finish them; a task of a lost worker is run again elsewhere."""
        from distributed import as_completed

        tasks = list(tasks)
        by_key = {}
        self._futures = []
        for task, key in zip(tasks, keys):
            future = self.client.submit(fn, task, key=key, pure=False)
            by_key[future.key] = task
            self._futures.append(future)
        for future in as_completed(self._futures):
            try:
                result = future.result()
            except Exception as e:  # a task that failed for good (e.g. it killed every worker it ran on)
                raise StudyError([error(f"chunk {future.key} failed on the cluster: {type(e).__name__}: {e}")]) from e
            yield by_key[future.key], result
            future.release()

    def cancel(self) -> None:
        if self._futures and self.client is not None:
            self.client.cancel(self._futures)
        self._futures = []
