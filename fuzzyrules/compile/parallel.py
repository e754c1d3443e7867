"""Batches on every core: a batch's chunks run on a pool of threads, the GIL released in the compiled loops.

A centre-of-sets batch is cut into fixed chunks (`controller.COS_CHUNK` points); each chunk runs in one
`nogil` compiled call (`fused.cos_chunk`: memberships, numpy's exp loop, firing, reduction; without a packed
program, the bank's pass, numpy's exp and `kernel.cos_from_literals`), independent of the others, writing its
own slice of the outputs. Every point is computed by the same operations whatever chunk it falls in, so the
results are the same bits with 1, 2 or 16 threads.

The thread count: `FUZZYRULES_THREADS` (default: the cores this process may use), or `set_threads(n)`.
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

_lock = threading.Lock()
_pool: ThreadPoolExecutor | None = None
_pool_size = 0
_threads: int | None = None


def cores() -> int:
    """The cores this process may run on."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def threads() -> int:
    """The thread count batches use: `set_threads`'s, else `FUZZYRULES_THREADS`, else `cores()`."""
    if _threads is not None:
        return _threads
    value = os.environ.get("FUZZYRULES_THREADS", "").strip()
    if value:
        try:
            n = int(value)
        except ValueError:
            raise ValueError(f"FUZZYRULES_THREADS must be a whole number >= 1, got {value!r}") from None
        if n < 1:
            raise ValueError(f"FUZZYRULES_THREADS must be a whole number >= 1, got {value!r}")
        return n
    return cores()


def set_threads(n: int | None) -> None:
    """Use `n` threads for batches from now on (None: back to `FUZZYRULES_THREADS` / the cores)."""
    global _threads
    if n is not None and (isinstance(n, bool) or not isinstance(n, int) or n < 1):
        raise ValueError(f"the thread count must be a whole number >= 1, got {n!r}")
    _threads = n


def _executor(size: int) -> ThreadPoolExecutor:
    global _pool, _pool_size
    with _lock:
        if _pool is None or _pool_size != size:
            if _pool is not None:
                _pool.shutdown(wait=False)
            _pool, _pool_size = ThreadPoolExecutor(size, thread_name_prefix="fuzzyrules"), size
        return _pool


def run_chunks(n: int, chunk: int, work: Callable[[slice], None], count: int | None = None) -> None:
    """Call `work(slice)` on each chunk ``[s, s + chunk)`` of ``range(n)``, on `count` (default `threads()`)
    threads, the caller's among them: each takes the next chunk not yet taken, so a thread that waits for a
    core leaves its share to the others (never slower than the caller alone but for the hand-offs). One
    thread runs them in order. Exceptions are raised in the caller, the first chunk's first."""
    parts = [slice(s, min(s + chunk, n)) for s in range(0, n, chunk)]
    count = threads() if count is None else count
    if count <= 1 or len(parts) <= 1:
        for part in parts:
            work(part)
        return
    taken = iter(range(len(parts)))
    lock = threading.Lock()
    errors: dict[int, BaseException] = {}

    def drain() -> None:
        while True:
            with lock:
                i = next(taken, None)
            if i is None:
                return
            try:
                work(parts[i])
            except BaseException as e:  # noqa: BLE001  (raised in the caller below)
                errors[i] = e

    pool = _executor(count - 1)
    helpers = [pool.submit(drain) for _ in range(min(count, len(parts)) - 1)]
    drain()
    for future in helpers:
        future.result()
    if errors:
        raise errors[min(errors)]


def run_shared(work: Callable[[], None], count: int, finished: Callable[[], bool]) -> None:
    """Call `work()` on `count` threads at once, the caller's among them: work that shares itself out
    (`fused.cos_shared`), until `finished()`. The caller does not wait for a helper that has not started
    by then (on a busy machine it may wait for a core for milliseconds; started late, it finds nothing
    left to do), so a batch is never much slower than the caller alone. Exceptions are raised in the caller."""
    if count <= 1:
        work()
        return
    helpers = [_executor(count - 1).submit(work) for _ in range(count - 1)]
    work()
    while not finished():  # a helper is finishing its last chunk
        for future in helpers:
            if future.done() and future.exception() is not None:
                raise future.exception()
        time.sleep(20e-6)
