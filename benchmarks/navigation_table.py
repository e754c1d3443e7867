"""README's navigation table from `benchmarks/navigation.py --json` files of one seed range (issue 14).

    python benchmarks/navigation_table.py paper.json robust.json > table.md

Per family, one row per preset (in the files' order): the feasible layouts, success over them for T1 and
IT2 with 95 % Wilson intervals, collisions and timeouts over all layouts; then the non-trap, trap and
infeasible pools.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from fuzzyrules.sim.families import FAMILIES, TRAPS
from fuzzyrules.sim.stats import wilson_interval


def _success(rows) -> str:
    feasible = [r for r in rows if r["feasible"]]
    if not feasible:
        return "-"
    k, n = sum(r["outcome"] == "done" for r in feasible), len(feasible)
    lo, hi = wilson_interval(k, n)
    return f"{k}/{n} ({100 * k / n:.0f} %, [{100 * lo:.0f}, {100 * hi:.0f}])"


def _count(rows, outcome) -> int:
    return sum(r["outcome"] == outcome for r in rows)


def rows_of(label: str, runs: dict[str, list], pick) -> list[str]:
    """Table rows of the runs that `pick` selects, one per preset."""
    out = []
    for i, (preset, rows) in enumerate(runs.items()):
        mine = [r for r in rows if pick(r)]
        t1, it2 = [r for r in mine if r["kind"] == "t1"], [r for r in mine if r["kind"] == "it2"]
        feasible = f"{sum(r['feasible'] for r in t1)}/{len(t1)}" if i == 0 else ""
        out.append(f"| {label if i == 0 else ''} | {feasible} | {preset} | {_success(t1)} | {_success(it2)} | "
                   f"{_count(t1, 'collided')} / {_count(it2, 'collided')} | "
                   f"{_count(t1, 'timeout')} / {_count(it2, 'timeout')} |")
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("files", nargs="+", type=Path, help="--json files, one per preset (named in the rows)")
    args = parser.parse_args(argv)
    runs = {}
    for path in args.files:
        rows = json.loads(path.read_text())
        runs[path.stem.split("-")[0]] = rows
    lines = ["| family | feasible | preset | success T1 | success IT2 | collisions T1 / IT2 | timeouts T1 / IT2 |",
             "|---|---|---|---|---|---|---|"]
    present = {r["family"] for rows in runs.values() for r in rows}
    for family in (f for f in FAMILIES if f in present):
        lines += rows_of(family, runs, lambda r, f=family: r["family"] == f)
    lines += rows_of("**all non-trap**", runs, lambda r: r["family"] not in TRAPS)
    lines += rows_of(f"**trap ({', '.join(TRAPS)})**", runs, lambda r: r["family"] in TRAPS)
    lines += rows_of("**infeasible**", runs, lambda r: not r["feasible"])
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
