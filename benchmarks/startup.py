"""Start-up of the `fuzzy` command against yardsticks measured in the same run: ratios, not absolute times.

    .venv/bin/python benchmarks/startup.py [--rounds N] [--json FILE]

Each row runs a `fuzzy` command and its yardstick alternately, A B A B ..., `--rounds` times after one
warm-up each (caches filled: numba kernels, parser tables), and reports the medians of the wall times and
the median of the pairwise ratios A/B. The targets (issue 12): `fuzzy --help` and `--version` at most 1.5x
`python -c "import typer, rich"`; `fuzzy check rules/attraction.rules` at most 1.5x
`python -c "import numpy, lark, pydantic, typer"`. `fuzzy eval` and `fuzzy simulate` are shown against the
second yardstick and against `python -c pass`, for reference.

    .venv/bin/python benchmarks/startup.py --phases [--rounds N] [--preset paper]

times the phases of `fuzzy simulate` on the three paper scenarios, T1 and IT2 (issue 20's "at most 1.3x
its start-up"): start-up is the time from the process's creation to its first control tick (interpreter,
imports, the scenario parsed and checked, the controllers parsed, checked and compiled, the numba kernels
loaded from the cache); the run is the loop and the metrics; the outputs are trajectory.csv, metrics.json,
trajectory.png (matplotlib imported, drawn, saved) and the summary. Whole / start-up is the ratio.
`fuzzy simulate` draws the figure in a second process started with the command (cli/figure_worker.py), which
competes with the start-up for the CPU on a loaded machine: each round also runs the command with the figure
drawn in-process (FUZZYRULES_FIGURE_PROCESS=0, as before), alternately, and the last column is whole /
the start-up of those runs, so that a start-up slowed by the second process cannot flatter the ratio.
`--preset paper` passes the preset on; the load average is printed with every row.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run as a script from anywhere

from benchmarks.timing import machine_info

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable
FUZZY = str(Path(PY).with_name("fuzzy"))
TYPER = [PY, "-c", "import typer, rich"]
STACK = [PY, "-c", "import numpy, lark, pydantic, typer"]
BARE = [PY, "-c", "pass"]


def rows(out: str) -> list[tuple[str, list[str], list[str], float | None]]:
    """(label, command, yardstick, target ratio or None)."""
    return [
        ("fuzzy --help", [FUZZY, "--help"], TYPER, 1.5),
        ("fuzzy --version", [FUZZY, "--version"], TYPER, 1.5),
        ("fuzzy check rules/attraction.rules", [FUZZY, "check", "rules/attraction.rules"], STACK, 1.5),
        ("fuzzy eval (one IT2 point)", [FUZZY, "eval", "rules/attraction.rules", "-t", "it2", "-i", "d=100",
                                        "-i", "phi=0.1"], STACK, None),
        ("fuzzy eval (one IT2 point) / python -c pass", [FUZZY, "eval", "rules/attraction.rules", "-t", "it2",
                                                          "-i", "d=100", "-i", "phi=0.1"], BARE, None),
        ("fuzzy simulate fig14 (whole run)", [FUZZY, "simulate", "fig14", "--type", "it2", "--out", out], STACK, None),
    ]


def wall(command: list[str]) -> float:
    start = time.perf_counter()
    done = subprocess.run(command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed: {done.stderr.decode()[-500:]}")
    return elapsed


def measure(command: list[str], yardstick: list[str], rounds: int) -> dict:
    wall(command), wall(yardstick)  # warm-up: caches and the page cache
    a, b = [], []
    for _ in range(rounds):
        a.append(wall(command))
        b.append(wall(yardstick))
    return {"command_s": statistics.median(a), "yardstick_s": statistics.median(b),
            "ratio": statistics.median(x / y for x, y in zip(a, b)),
            "ratio_min": min(x / y for x, y in zip(a, b)), "ratio_max": max(x / y for x, y in zip(a, b))}


PAPER = ("fig13", "fig14", "fig15")


def _phases_of(command: list[str], env: dict) -> dict:
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, env=env)
    line = next((x for x in done.stderr.splitlines() if x.startswith("PHASES ")), None)
    if done.returncode != 0 or line is None:
        raise SystemExit(f"{' '.join(command)} failed: {done.stderr[-500:]}")
    return json.loads(line.removeprefix("PHASES "))


def phases(rounds: int, preset: str | None = None) -> None:
    """Medians over `rounds` runs of each paper scenario and type: start-up, run, outputs, whole / start-up;
    each round also runs the in-process figure (`inline`), alternately."""
    driver = [PY, str(ROOT / "benchmarks" / "simulate_phases.py")]
    ours = {**os.environ}
    inline = {**os.environ, "FUZZYRULES_FIGURE_PROCESS": "0"}
    print(f"{'fuzzy simulate':22} {'start-up s':>10} {'run s':>6} {'outputs s':>9} {'whole s':>7} "
          f"{'whole/start-up':>14} {'inline: start-up':>16} {'whole s':>7} {'whole/start-up':>14} "
          f"{'ours whole/inline start-up':>26}  load  (target <= 1.3)")
    with tempfile.TemporaryDirectory() as out:
        for name in PAPER:
            for kind in ("t1", "it2"):
                command = [*driver, name, "--type", kind, "--out", out, *(["--preset", preset] if preset else [])]
                _phases_of(command, ours), _phases_of(command, inline)  # warm-up: caches
                got, base = [], []
                for _ in range(rounds):
                    got.append(_phases_of(command, ours))
                    base.append(_phases_of(command, inline))
                med = statistics.median
                start = med(g["first tick"] for g in got)
                run = med(g["simulated"] - g["first tick"] for g in got)
                rest = med(g["exit"] - g["simulated"] for g in got)
                whole = med(g["exit"] for g in got)
                ratio = med(g["exit"] / g["first tick"] for g in got)
                b_start, b_whole = med(b["first tick"] for b in base), med(b["exit"] for b in base)
                b_ratio = med(b["exit"] / b["first tick"] for b in base)
                strict = med(g["exit"] / b["first tick"] for g, b in zip(got, base))
                load = " ".join(f"{x:.1f}" for x in os.getloadavg())
                print(f"{name + ' ' + kind:22} {start:10.2f} {run:6.2f} {rest:9.2f} {whole:7.2f} {ratio:14.2f} "
                      f"{b_start:16.2f} {b_whole:7.2f} {b_ratio:14.2f} {strict:26.2f}  {load}", flush=True)


def byte_compile() -> None:
    """Write the package's bytecode, as installing a wheel does: a checkout run under
    PYTHONDONTWRITEBYTECODE=1 (set on some machines) would otherwise compile ~60 modules at every start,
    while the yardsticks' installed packages have theirs."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    subprocess.run([PY, "-m", "compileall", "-q", str(ROOT / "fuzzyrules"), str(ROOT / "cli")], env=env,
                   stdout=subprocess.DEVNULL, check=True)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rounds", type=int, default=None, help="paired runs per row (default 15; --phases: 3)")
    p.add_argument("--json", type=Path, default=None, metavar="FILE", help="also write the figures here")
    p.add_argument("--phases", action="store_true", help="the phases of fuzzy simulate on the paper scenarios")
    p.add_argument("--preset", choices=("robust", "paper"), default=None, help="--phases: the navigation preset")
    args = p.parse_args(argv)
    print(machine_info())
    byte_compile()
    if args.phases:
        phases(args.rounds or 3, args.preset)
        return 0
    print(f"{'command':48} {'yardstick':36} {'A med s':>8} {'B med s':>8} {'A/B med':>8} {'[min, max]':>14} target")
    figures = []
    with tempfile.TemporaryDirectory() as out:
        for label, command, yardstick, target in rows(out):
            f = measure(command, yardstick, args.rounds or 15)
            figures.append({"row": label, "yardstick": " ".join(yardstick[1:]), "target": target, **f})
            verdict = "" if target is None else (f"<= {target}: " + ("met" if f["ratio"] <= target else "MISSED"))
            print(f"{label:48} {' '.join(yardstick[1:]):36} {f['command_s']:8.3f} {f['yardstick_s']:8.3f} "
                  f"{f['ratio']:8.2f} [{f['ratio_min']:5.2f}, {f['ratio_max']:5.2f}] {verdict}")
    if args.json:
        args.json.write_text(json.dumps({"machine": machine_info(), "rows": figures}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
