"""The entry point of the `fuzzy` command: a Ctrl-C handler first, then the command (`fuzzyrules_cli.main`)."""

import os
import signal
import sys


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
    if os.environ.get("FUZZYRULES_TEST_READY"):  # see files.ready: tests interrupt start-up at this point
        sys.stderr.write("fuzzy: ready: starting\n")
        sys.stderr.flush()
    from fuzzyrules_cli.main import main as run

    run()


def _interrupted_while_starting(signum, frame) -> None:
    sys.stderr.write("fuzzy: interrupted\n")
    sys.stderr.flush()
    os._exit(130)  # nothing to clean up: no command has run
