"""Executors: where the chunks run. The same task (`fuzzyrules.study.runs.run_chunk`) either way.

* `InProcess`: one after the other in this process (`fuzzy compare`: no cluster to start, nothing to wait for).
* `Dask`: a `dask.distributed` cluster, a local one of worker processes (one per core by default) or a
  running one at a scheduler address. Dask re-runs the tasks of a worker that dies (the nanny restarts it);
  results come back to this process, which writes them, so workers need not see the output folder (they
  do need the scenario and .rules files, at the same paths: a shared file system).
"""

from __future__ import annotations

import importlib.util
import logging
import os
from collections.abc import Callable, Iterable, Iterator

from fuzzyrules.errors import error
from fuzzyrules.study.store import StudyError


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
        # one single-threaded process per core: the simulator is numpy-bound and holds the GIL in between
        self.cluster = LocalCluster(n_workers=self.wanted, threads_per_worker=1, processes=True,
                                    dashboard_address=address, silence_logs=logging.CRITICAL)
        self.client = Client(self.cluster)
        self.dashboard = self.client.dashboard_link if address else None
        return self

    def __exit__(self, *exc) -> None:
        self.cancel()
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()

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
