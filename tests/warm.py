"""Compile the numba kernels the suite uses into the on-disk cache before pytest-xdist starts its workers.

Cold (a fresh clone), the kernels take about 1.8 minutes of compiling. Left to the tests, each worker
compiles the same kernels at the same time, once each; here they are compiled once, in two processes at
once (about 70 s on two cores): the fused batch kernel (one compile that cannot be split) and what shares
its parts in one, the other kernels (the one-point path for 1-3 inputs, the three-call batch in chunks,
a centroid) in the other. The workers then load them from the cache.

`python -m tests.warm PART` runs one part (the conftest starts both).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile

from tests.conftest import CASES_DIR, ROOT, RULES_DIR

# One point needs a compiled entry per number of inputs (and outputs): 1, 2 and 3 inputs are what the
# suite uses besides the paper's controllers.
SMALL = """
controller one {
    input x in [0, 1] { lo = triangle(0, 0, 1)  fou width x[0.9, 1.1]   hi = triangle(0, 1, 1) }
    output y in [0, 1] { a = 0 +- 0.1  b = 1 }
    rules { if x is lo then y is a
            if x is hi then y is b }
}
controller three {
    input a, b, c in [0, 1] { lo = triangle(0, 0, 1)  fou width x[0.9, 1.1]   hi = triangle(0, 1, 1) }
    output y, z in [0, 1] { n = 0 +- 0.1  p = 1 }
    rules { if a is lo and b is lo then y is n, z is p
            if a is hi and c is hi then y is p, z is n }
}
"""


def batch() -> None:
    """The fused batch kernel, which holds every reducer, and what shares its parts: a batch of each
    reducer, on threads, `explain`, the three-call batch, the avoidance system and a short closed loop of
    each type (the robot's kernels)."""
    import numpy as np

    import fuzzyrules
    from fuzzyrules.compile.controller import COS_CHUNK
    from fuzzyrules.sim.loop import Options, simulate
    from fuzzyrules.sim.scenario import load_scenario

    attraction = fuzzyrules.load(RULES_DIR / "attraction.rules")
    points = {"d": np.linspace(0.0, 700.0, 16), "phi": np.linspace(-1.5, 1.5, 16)}
    for kind, reducer in (("t1", None), ("it2", "km"), ("it2", "ekm"), ("it2", "eiasc"), ("it2", "exhaustive")):
        fuzzyrules.compile(attraction, "attraction", kind, reducer=reducer).evaluate(points)
    avoidance = fuzzyrules.load(RULES_DIR / "avoidance.rules")
    scenario = load_scenario(ROOT / "scenarios" / "fig13_safe_circle.toml")
    short = scenario.model_copy(update={"control": scenario.control.model_copy(update={"t_max": 1.0})})
    for kind in ("t1", "it2"):
        ev = fuzzyrules.compile(attraction, "attraction", kind)
        ev.explain({"d": 100.0, "phi": 0.1})
        three_call = fuzzyrules.compile(attraction, "attraction", kind)
        three_call._packed = None  # no packed program: the bank's pass, numpy's exp, cos_from_literals
        three_call.evaluate({"d": np.array([100.0, 200.0]), "phi": np.array([0.1, -0.2])})
        ev.threads = 2  # chunks shared out among threads
        ev.evaluate({"d": np.linspace(0.0, 700.0, 2 * COS_CHUNK + 1), "phi": np.zeros(2 * COS_CHUNK + 1)})
        system = fuzzyrules.compile(avoidance, "avoidance", kind)
        system.evaluate({**{f"d{k}": np.linspace(0.0, 100.0, 4) for k in range(8)}, "tie": np.ones(4)})
        simulate([short], [0], Options(kind=kind))


def rest() -> None:
    """The kernels apart from the fused batch: one point (1-3 inputs), the three-call batch in chunks, a
    centroid."""
    import numpy as np

    import fuzzyrules
    from fuzzyrules.compile.controller import COS_CHUNK

    attraction = fuzzyrules.load(RULES_DIR / "attraction.rules")
    small = fuzzyrules.loads(SMALL)
    for kind in ("t1", "it2"):
        fuzzyrules.compile(attraction, "attraction", kind).point(100.0, 0.1)
        fuzzyrules.compile(small, "one", kind).point(0.3)
        fuzzyrules.compile(small, "three", kind).point(0.3, 0.4, 0.5)
    # the three-call batch of more points than a chunk: the chunks write into views of the whole batch's
    # arrays, other argument types (non-contiguous) than the other part's small batches
    n = 2 * COS_CHUNK + 1
    for kind in ("t1", "it2"):
        three_call = fuzzyrules.compile(attraction, "attraction", kind)
        three_call._packed = None
        three_call.evaluate({"d": np.linspace(0.0, 700.0, n), "phi": np.zeros(n)})
    tipper = fuzzyrules.load(CASES_DIR / "tipper.rules")
    fuzzyrules.compile(tipper, "tipper", "t1").evaluate({"service": np.array([3.0]), "food": np.array([8.0])})


PARTS = {"batch": batch, "rest": rest}


def warm_in_parallel() -> None:
    """Both parts at once, in two processes; a part that fails stops the run with its error."""
    from fuzzyrules._jit import ENABLED

    if not ENABLED:
        return
    logs = {name: tempfile.TemporaryFile("w+") for name in PARTS}
    procs = {name: subprocess.Popen([sys.executable, "-m", "tests.warm", name], cwd=ROOT, stderr=logs[name],
                                    text=True) for name in PARTS}
    try:
        failed = [name for name, p in procs.items() if p.wait() != 0]
    finally:  # interrupted: no compiler left running
        for p in procs.values():
            p.kill()
    if failed:
        for name in failed:
            logs[name].seek(0)
        raise RuntimeError("warming the numba cache failed:\n" + "\n".join(f"[{name}] {logs[name].read()[-3000:]}"
                                                                           for name in failed))

if __name__ == "__main__":
    PARTS[sys.argv[1]]()
