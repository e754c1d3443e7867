"""Driver of `benchmarks/startup.py --phases`: runs `fuzzy simulate ARGS...` in this process and prints, on
stderr, one line `PHASES {json}` with the times [s] since this process began (from /proc/self/stat) at
which the simulator was called, its first control tick began (the controllers compiled), it returned,
and the process ended. Not part of the package: the library never times or prints."""

from __future__ import annotations

import atexit
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def since_start() -> float:
    """Seconds since this process was created (clock ticks of 10 ms)."""
    ticks = int(Path("/proc/self/stat").read_text().rsplit(")", 1)[1].split()[19])
    return time.clock_gettime(time.CLOCK_BOOTTIME) - ticks / os.sysconf("SC_CLK_TCK")


def main() -> None:
    marks = {"interpreter": since_start()}
    import fuzzyrules.sim.loop as loop

    evaluators, simulate = loop._evaluators, loop.simulate

    def timed_evaluators(*args, **kwargs):  # the last step before the first tick
        out = evaluators(*args, **kwargs)
        marks["first tick"] = since_start()
        return out

    def timed_simulate(*args, **kwargs):
        marks["simulate called"] = since_start()
        out = simulate(*args, **kwargs)
        marks["simulated"] = since_start()
        return out

    loop._evaluators, loop.simulate = timed_evaluators, timed_simulate
    atexit.register(lambda: sys.stderr.write("PHASES " + json.dumps({**marks, "exit": since_start()}) + "\n"))
    from fuzzyrules_cli.main import main as fuzzy

    sys.argv = ["fuzzy", "simulate", *sys.argv[1:]]
    fuzzy()


if __name__ == "__main__":
    main()
