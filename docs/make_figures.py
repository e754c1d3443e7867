"""Regenerate the figures and tables shown in README (run from the repository root).

    .venv/bin/python docs/make_figures.py [--seeds 100]

Writes docs/figures/*.png and prints the README tables (markdown) to stdout.
"""

from __future__ import annotations

import argparse
import io
import sys
import time
from pathlib import Path

import fuzzyrules
from fuzzyrules.plot import membership_figure, surface_figure
from fuzzyrules.plot.trajectory import comparison_figure
from fuzzyrules.study.compare import COMPARED, compare, conditions
from fuzzyrules.sim.loop import Options, simulate
from fuzzyrules.sim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "figures"
PAPER = ("fig13_safe_circle", "fig14_circle_obstacles", "fig15_sine_obstacles")


def save(figure, name: str) -> None:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=100)
    (OUT / name).write_bytes(buffer.getvalue())


def controller_figures() -> None:
    attraction = fuzzyrules.load(ROOT / "rules" / "attraction.rules")
    avoidance = fuzzyrules.load(ROOT / "rules" / "avoidance.rules")
    save(membership_figure(attraction, "attraction", "d"), "attraction-d.png")
    save(membership_figure(attraction, "attraction", "phi"), "attraction-phi.png")
    save(surface_figure(attraction, "attraction", "VR"), "attraction-VR-surface.png")
    save(membership_figure(avoidance, "sensor", "d"), "avoidance-sensor-d.png")


def paper_runs() -> None:
    scenarios = [load_scenario(ROOT / "scenarios" / f"{n}.toml") for n in PAPER]
    runs = {kind: simulate(scenarios, [0] * 3, Options(kind=kind, preset="paper")) for kind in ("t1", "it2")}
    print("| scenario | outcome T1 / T2 | distance T1 [mm] | distance T2 [mm] | (T1 - T2) / T2 | reactive T1 / T2 [mm] "
          "| sliding mode from T1 / T2 [s] | captured (10 mm for 1 s) T1 / T2 [s] "
          "| min clearance T1 / T2 [mm] | tracking error 5 s after capture, T1 / T2 [mm] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for i, s in enumerate(scenarios):
        a, b = runs["t1"].metrics[i], runs["it2"].metrics[i]
        rel = (a["path_total"] - b["path_total"]) / b["path_total"] * 100
        print(f"| {s.name} | {a['outcome']} / {b['outcome']} | {a['path_total']:.2f} | {b['path_total']:.2f} | {rel:+.2f} % "
              f"| {a['path_reactive']:.1f} / {b['path_reactive']:.1f} "
              f"| {a['time_to_track']:.2f} / {b['time_to_track']:.2f} | {a['time_to_capture']:.2f} / {b['time_to_capture']:.2f} | "
              f"{a['min_clearance']:.1f} / {b['min_clearance']:.1f} | {a['tracking_error_after_settle']:.2f} / "
              f"{b['tracking_error_after_settle']:.2f} |")
        save(comparison_figure([runs["t1"], runs["it2"]], s, ["T1-FLS", "IT2-FLS"], indices=[i, i], snapshots=3),
             f"{s.name}.png")


def many_seeds(seeds: int) -> None:
    scenarios = [load_scenario(ROOT / "scenarios" / f"{n}.toml") for n in PAPER] + ["random"]
    start = time.perf_counter()
    report = compare(scenarios, list(range(seeds)), conditions(noise=[10, 40]))
    print(f"\n{seeds} seeds, {len(report.runs)} runs in {time.perf_counter() - start:.0f} s\n", file=sys.stderr)
    print("| scenario | IR noise | success T1 / IT2 | metric | mean T1 - IT2 [95 % CI] | IT2 better | p |")
    print("|---|---|---|---|---|---|---|")
    for g in report.groups:
        for metric in COMPARED:
            s = g[metric]
            if s is None:
                continue
            ci = s["mean_ci"] or (float("nan"), float("nan"))
            print(f"| {g['scenario']} | {g['condition'].split()[0]} | {g['success_t1'][0]}/{g['seeds']} / "
                  f"{g['success_it2'][0]}/{g['seeds']} | {metric} | {s['mean']:+.2f} [{ci[0]:+.2f}, {ci[1]:+.2f}] | "
                  f"{100 * s['win_rate_it2']:.0f} % | {s['p_value']:.2g} |")


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, default=100)
    args = parser.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    controller_figures()
    paper_runs()
    many_seeds(args.seeds)
