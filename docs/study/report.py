"""The README study's table and figure from the held-out sweep (docs/study/heldout/runs.parquet).

    python docs/study/report.py [docs/study/heldout]   # writes docs/study/results.md and docs/study/t1_vs_it2.png

Pairs are runs of two variants with the same condition, scenario layout and seed (the same noise draws).
Per IR noise level and scenario group (and all pooled): success rates, and T1 - IT2 in time to capture
over the pairs where both captured the target (positive: IT2 faster), with 95 % percentile bootstrap
intervals (seeded), IT2's win rate and Wilcoxon's p; for the tuned pair and for the common start.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from fuzzyrules.sim.stats import paired_summary, wilson_interval

HERE = Path(__file__).resolve().parent
PAIRS = {"tuned": ("t1_tuned", "it2_tuned"), "start": ("t1_start", "it2_start")}


def _load(folder: Path) -> dict[str, np.ndarray]:
    import pyarrow.parquet as pq

    table = pq.read_table(folder / "runs.parquet")
    c = {name: table.column(name).to_numpy(zero_copy_only=False) for name in
         ("sensor_noise", "group", "variant", "source_index", "seed", "success", "collision")}
    c["layout_seed"] = table.column("layout_seed").fill_null(-1).to_numpy(zero_copy_only=False)
    c["time_to_capture"] = table.column("time_to_capture").to_numpy(zero_copy_only=False).astype(float)
    return c


def _rows(c, mask) -> np.ndarray:
    rows = np.flatnonzero(mask)
    return rows[np.lexsort((c["seed"][rows], c["layout_seed"][rows], c["source_index"][rows]))]


def results(c) -> list[dict]:
    out = []
    groups = list(dict.fromkeys(c["group"])) + ["all"]
    for noise in sorted(set(c["sensor_noise"].tolist())):
        for group in groups:
            here = (c["sensor_noise"] == noise) & ((c["group"] == group) if group != "all" else True)
            row = {"noise": noise, "group": group}
            for pair, (t1, it2) in PAIRS.items():
                a, b = _rows(c, here & (c["variant"] == t1)), _rows(c, here & (c["variant"] == it2))
                assert len(a) == len(b) and (c["seed"][a] == c["seed"][b]).all()
                both = c["success"][a] & c["success"][b]
                s = paired_summary(c["time_to_capture"][a][both], c["time_to_capture"][b][both], seed=0)
                row[pair] = {"runs": len(a), "success": [float(c["success"][r].mean()) for r in (a, b)],
                             "success_ci": [wilson_interval(int(c["success"][r].sum()), len(r)) for r in (a, b)],
                             "collisions": [int(c["collision"][r].sum()) for r in (a, b)], "pairs": s["n"],
                             "t1": s["mean_t1"], "it2": s["mean_it2"], "diff": s["mean"], "ci": s["mean_ci"],
                             "win_rate": s["win_rate_it2"], "p": s["p_value"]}
            out.append(row)
    return out


def table(rows: list[dict]) -> str:
    lines = ["| IR noise | scenarios | pair | runs | success T1 / IT2 | collisions T1 / IT2 | both captured | "
             "time to capture T1 / IT2 [s] | T1 - IT2 [s] (95 % CI) | IT2 wins | Wilcoxon p |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        for pair in PAIRS:
            p = r[pair]
            ci = f"[{p['ci'][0]:+.2f}, {p['ci'][1]:+.2f}]" if p["ci"] else "n/a"
            lines.append(f"| {r['noise']:g} | {r['group']} | {pair} | {p['runs']} | {p['success'][0]:.1%} / "
                         f"{p['success'][1]:.1%} | {p['collisions'][0]} / {p['collisions'][1]} | {p['pairs']} | "
                         f"{p['t1']:.2f} / {p['it2']:.2f} | {p['diff']:+.2f} {ci} | {p['win_rate']:.0%} | "
                         f"{p['p']:.2g} |")
    return "\n".join(lines) + "\n"


def figure(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    noises = sorted({r["noise"] for r in rows})
    fig, axes = plt.subplots(1, len(noises), figsize=(11, 4.2), sharey=True, constrained_layout=True)
    for ax, noise in zip(np.atleast_1d(axes), noises):
        here = [r for r in rows if r["noise"] == noise]
        ys = np.arange(len(here))[::-1]
        for k, (pair, colour) in enumerate((("tuned", "tab:blue"), ("start", "tab:gray"))):
            d = np.array([r[pair]["diff"] for r in here])
            lo = np.array([r[pair]["ci"][0] for r in here])
            hi = np.array([r[pair]["ci"][1] for r in here])
            y = ys + (0.15 if k == 0 else -0.15)
            ax.errorbar(d, y, xerr=[d - lo, hi - d], fmt="o", color=colour, capsize=3,
                        label=f"{pair}: T1 - IT2" if pair == "start" else "tuned (equal budgets): T1 - IT2")
        ax.axvline(0, color="black", lw=0.8)
        ax.set_yticks(ys, [r["group"] for r in here])
        ax.set_xlabel("time to capture, T1 - IT2 [s] (> 0: IT2 faster)")
        ax.set_title(f"IR noise sigma {noise:g} raw counts")
        ax.grid(axis="x", alpha=0.4)
    np.atleast_1d(axes)[0].legend(loc="lower left", fontsize=8)
    n = rows[0]["tuned"]["runs"]
    fig.suptitle(f"Held-out paired runs ({n} per group and noise level, preset paper): mean paired difference "
                 "with 95 % bootstrap CI")
    fig.savefig(path, dpi=110, metadata={"Software": None})


def main() -> None:
    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "heldout"
    rows = results(_load(folder))
    (HERE / "results.md").write_text(table(rows))
    figure(rows, HERE / "t1_vs_it2.png")
    print(table(rows))


if __name__ == "__main__":
    main()
