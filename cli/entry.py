"""The entry point of the `fuzzy` command: a Ctrl-C handler first, then the command (`fuzzyrules_cli.main`)."""

import gc
import os
import signal
import sys

GC_THRESHOLD = (100_000, 20, 20)
"""The cyclic collector's thresholds for a `fuzzy` process (Python's default: 700, 10, 10); see `main`."""


def main() -> None:
    """The console entry point: `fuzzyrules_cli.main.main`, behind a Ctrl-C handler set before any import.

    Importing the command's modules takes a moment; a Ctrl-C then (nothing is written yet) exits 130 with
    one line, never a traceback. `main.main` then sets the handler that the commands run under.
    """
    signal.signal(signal.SIGINT, _interrupted_while_starting)
    # numpy's OpenBLAS starts a thread per core when it is imported (about 50 ms of every command's start-up).
    # Nothing here multiplies large matrices: the engine runs its own threads (FUZZYRULES_THREADS), so BLAS
    # threads could only oversubscribe the cores. A value the user set is kept.
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    # Start-up allocates under 10^5 container objects that live as long as the process (modules, pydantic's
    # classes and validators, the parser's tables) and almost no garbage cycles. At Python's default
    # threshold the collector ran 122 times meanwhile (`fuzzy check`: about 100 ms, a fifth of it); with a
    # young generation of 100,000 objects it does not run at all. In a long run it still collects every
    # 100,000 allocations: the same work per object (each young object is walked once), cycles held a
    # little longer (mypy keeps 200,000).
    gc.set_threshold(*GC_THRESHOLD)
    # pydantic looks for plugins in every installed distribution's entry points when it builds its first
    # validator (some ms). Plugins observe an application's own models; the CLI's models are internal.
    # A value the user set is kept (an empty one re-enables them).
    os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    if os.environ.get("FUZZYRULES_TEST_READY"):  # see files.ready: tests interrupt start-up at this point
        sys.stderr.write("fuzzy: ready: starting\n")
        sys.stderr.flush()
    from fuzzyrules_cli.main import main as run

    try:
        run()
    finally:
        # At exit the interpreter's last collections walk every object still alive, nearly all of them the
        # start-up's (modules, classes, validators, tables), which are no garbage: 70 ms of `fuzzy check` at
        # Python's default threshold, 170 ms at ours (nothing was promoted). Frozen, they are left to the end
        # of the process. Nothing is lost: every output is written and closed before (atomic writes), and
        # atexit handlers (Dask's, logging's) still run.
        gc.freeze()


def _interrupted_while_starting(signum, frame) -> None:
    sys.stderr.write("fuzzy: interrupted\n")
    sys.stderr.flush()
    os._exit(130)  # nothing to clean up: no command has run
