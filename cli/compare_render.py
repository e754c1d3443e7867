"""Rendering and files of `fuzzy compare`: the paper's Table 1, or paired statistics over many seeds."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

from fuzzyrules_cli.files import write_files
from rich.console import Console
from rich.table import Table

from fuzzyrules.study.compare import COMPARED, Report

LABELS = {"path_total": "total path [mm]", "path_reactive": "reactive path [mm]",
          "path_deliberative": "deliberative path [mm]", "time_to_capture": "capture time [s]",
          "min_clearance": "min clearance [mm]"}


def _f(v, digits: int = 1) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def _ci(pair, digits: int = 1) -> str:
    return "-" if pair is None else f"[{pair[0]:.{digits}f}, {pair[1]:.{digits}f}]"


def table1(report: Report) -> list[Table]:
    """One seed: the outcomes, distance T1, distance T2 and (T1 - T2) / T2 in %, as the paper's Table 1 (the
    distances only where both types succeeded: a run that collided or timed out has no comparable path);
    then the context."""
    several = len({g["condition"] for g in report.groups}) > 1
    head = ["scenario"] + (["condition"] if several else [])
    paper = Table(*head, "outcome T1 / T2", "distance T1 [mm]", "distance T2 [mm]", "(T1 - T2) / T2 [%]",
                  title="Table 1: distance covered, one seed (compared only where both succeed)",
                  title_justify="left")
    context = Table(*head, "reactive T1 / T2 [mm]", "capture T1 / T2 [s]", "clearance T1 / T2 [mm]",
                    title="beside it: the reactive part, the capture time, the closest approach", title_justify="left")
    for g in report.groups:
        runs = [r for r in report.runs if r["group"] == g["scenario"] and r["condition"] == g["condition"]]
        a = next(r for r in runs if r["type"] == "t1")
        b = next(r for r in runs if r["type"] == "it2")
        both = a["success"] and b["success"]
        rel = (a["path_total"] - b["path_total"]) / b["path_total"] * 100 if both and b["path_total"] else None
        key = [g["scenario"]] + ([g["condition"]] if several else [])
        paper.add_row(*key, f"{a['outcome']} / {b['outcome']}", _f(a["path_total"] if both else None, 2),
                      _f(b["path_total"] if both else None, 2), _f(rel, 2))
        context.add_row(*key, f"{_f(a['path_reactive'])} / {_f(b['path_reactive'])}",
                        f"{_f(a['time_to_capture'], 2)} / {_f(b['time_to_capture'], 2)}",
                        f"{_f(a['min_clearance'])} / {_f(b['min_clearance'])}")
    return [paper, context]


def statistics(report: Report) -> Table:
    """Many seeds: success rates and, over pairs where both succeeded, the paired differences T1 - IT2."""
    table = Table("scenario", "condition", "success T1", "success IT2", "pairs", "metric", "mean T1 - IT2 [95% CI]",
                  "median [95% CI]", "rel. %", "IT2 better", "p (Wilcoxon)",
                  title=f"T1 vs IT2 over {report.seeds} paired seeds", title_justify="left")
    for g in report.groups:
        s1, s2 = g["success_t1"], g["success_it2"]
        head = [g["scenario"], g["condition"], f"{s1[0]}/{s1[1]} [{s1[2]:.2f}, {s1[3]:.2f}]",
                f"{s2[0]}/{s2[1]} [{s2[2]:.2f}, {s2[3]:.2f}]", str(g["pairs"])]
        for k, metric in enumerate(COMPARED):
            s = g[metric]
            cells = ["-"] * 5 if s is None else [
                f"{_f(s['mean'])} {_ci(s['mean_ci'])}", f"{_f(s['median'])} {_ci(s['median_ci'])}",
                _f(s["relative_mean_percent"], 2), _f(None if s["win_rate_it2"] is None else 100 * s["win_rate_it2"], 0) + "%",
                "-" if s["p_value"] is None else f"{s['p_value']:.3g}"]
            table.add_row(*(head if k == 0 else [""] * 5), LABELS[metric], *cells)
    return table


def _runs_csv(report: Report) -> str:
    keys = list(report.runs[0]) if report.runs else []
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, keys, lineterminator="\n")
    writer.writeheader()
    writer.writerows(report.runs)
    return buffer.getvalue()


def _summary_csv(report: Report) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["scenario", "condition", "seeds", "pairs", "success_t1", "success_it2", "metric", "n",
                     "mean_t1", "mean_it2", "mean_diff", "mean_ci_lo", "mean_ci_hi", "median_diff", "median_ci_lo",
                     "median_ci_hi", "relative_mean_percent", "win_rate_it2", "p_value"])
    for g in report.groups:
        for metric in COMPARED:
            s = g[metric] or {}
            ci, mci = s.get("mean_ci") or (None, None), s.get("median_ci") or (None, None)
            writer.writerow([g["scenario"], g["condition"], g["seeds"], g["pairs"], g["success_t1"][0],
                             g["success_it2"][0], metric, s.get("n"), s.get("mean_t1"), s.get("mean_it2"),
                             s.get("mean"), *ci, s.get("median"), *mci, s.get("relative_mean_percent"),
                             s.get("win_rate_it2"), s.get("p_value")])
    return buffer.getvalue()


def _figure(report: Report):
    """Paired differences T1 - IT2 of total and reactive path, per scenario and condition."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 4.5), dpi=120)
    for k, metric in enumerate(("path_total", "path_reactive")):
        ax = fig.add_subplot(1, 2, k + 1)
        data = [[a - b for a, b in zip(*g[f"{metric}_values"])] for g in report.groups]
        labels = [f"{g['scenario']}\n{g['condition']}" for g in report.groups]
        ax.boxplot([d if d else [float("nan")] for d in data], showmeans=True)
        ax.set_xticks(range(1, len(labels) + 1), labels, fontsize=7, rotation=20)
        ax.axhline(0, color="grey", lw=0.8)
        ax.set_ylabel(f"T1 - IT2, {LABELS[metric]}")
        ax.set_title(f"{LABELS[metric]}: above 0, IT2 drove less")
    fig.tight_layout()
    return fig


def render_report(console: Console, report: Report, out: Path) -> None:
    """Print Table 1 (one seed) or the statistics (many seeds); write runs.csv, summary.csv, compare.png."""
    for table in table1(report) if report.seeds == 1 else [statistics(report)]:
        console.print(table)
    buffer = io.BytesIO()
    _figure(report).savefig(buffer, format="png")
    # all four are rendered first, then renamed into place together with Ctrl-C held: all of them or none
    write_files({out / "runs.csv": _runs_csv(report), out / "summary.csv": _summary_csv(report),
                 out / "summary.json": json.dumps(report.groups, indent=1, default=str) + "\n",
                 out / "compare.png": buffer.getvalue()})
    console.print(f"wrote {out}/runs.csv, summary.csv, summary.json, compare.png")
