"""Rendering and files of `fuzzy compare`: the paper's Table 1, or paired statistics over many seeds."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

from fuzzyrules_cli.files import write_files
from rich.console import Console
from rich.markup import escape
from rich.table import Column, Table

from fuzzyrules.study.compare import COMPARED, Report

LABELS = {"path_total": "total path [mm]", "path_reactive": "reactive path [mm]",
          "path_deliberative": "deliberative path [mm]", "time_to_capture": "capture time [s]",
          "min_clearance": "min clearance [mm]"}


def _f(v, digits: int = 1) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def _ci(pair, digits: int = 1) -> str:
    return "-" if pair is None else f"[{pair[0]:.{digits}f}, {pair[1]:.{digits}f}]"


def _name(width: int) -> Column:
    """The scenario column: whole names (the other columns wrap their headers instead)."""
    return Column("scenario", no_wrap=True, min_width=width)


def table1(report: Report) -> list[Table]:
    """One seed: the outcomes, distance T1, distance T2 and (T1 - T2) / T2 in %, as the paper's Table 1 (the
    distances only where both types succeeded: a run that collided or timed out has no comparable path);
    then the context. One pair of tables per condition, so that they fit 80 columns."""
    conditions = list(dict.fromkeys(g["condition"] for g in report.groups))
    tables = []
    for condition in conditions:
        at = f", {condition}" if len(conditions) > 1 else ""
        width = max((len(g["scenario"]) for g in report.groups), default=8)
        paper = Table(_name(width), "outcome T1 / T2", "T1 \\[mm]", "T2 \\[mm]", "(T1 - T2) / T2 \\[%]",
                      title=f"Table 1: distance covered, one seed{at} (compared where both succeed)",
                      title_justify="left")
        context = Table(_name(width), "reactive T1 / T2 \\[mm]", "capture T1 / T2 \\[s]",
                        "clearance T1 / T2 \\[mm]",
                        title="beside it: the reactive part, the capture time, the closest approach",
                        title_justify="left")
        for g in (g for g in report.groups if g["condition"] == condition):
            runs = [r for r in report.runs if r["group"] == g["scenario"] and r["condition"] == g["condition"]]
            a = next(r for r in runs if r["type"] == "t1")
            b = next(r for r in runs if r["type"] == "it2")
            both = a["success"] and b["success"]
            rel = (a["path_total"] - b["path_total"]) / b["path_total"] * 100 if both and b["path_total"] else None
            paper.add_row(g["scenario"], f"{a['outcome']} / {b['outcome']}", _f(a["path_total"] if both else None, 2),
                          _f(b["path_total"] if both else None, 2), _f(rel, 2))
            context.add_row(g["scenario"], f"{_f(a['path_reactive'])} / {_f(b['path_reactive'])}",
                            f"{_f(a['time_to_capture'], 2)} / {_f(b['time_to_capture'], 2)}",
                            f"{_f(a['min_clearance'])} / {_f(b['min_clearance'])}")
        tables += [paper, context]
    return tables


def statistics(report: Report) -> list[Table]:
    """Many seeds: per scenario and condition, the success rates and, over pairs where both succeeded, the
    paired differences T1 - IT2 (one small table each: 80 columns; the medians are in summary.csv)."""
    tables = []
    for g in report.groups:
        s1, s2 = g["success_t1"], g["success_it2"]
        title = (f"{g['scenario']}, {g['condition']}: T1 vs IT2 over {report.seeds} paired seeds\n"
                 f"success T1 {s1[0]}/{s1[1]} [{s1[2]:.2f}, {s1[3]:.2f}], IT2 {s2[0]}/{s2[1]} "
                 f"[{s2[2]:.2f}, {s2[3]:.2f}]; {g['pairs']} pairs both succeeded")
        table = Table("metric", "T1 - IT2 \\[95% CI]", "rel. %", "IT2 better", "p", title=escape(title),
                      title_justify="left")
        for metric in COMPARED:
            s = g[metric]
            cells = ["-"] * 4 if s is None else [
                f"{_f(s['mean'])} {_ci(s['mean_ci'])}", _f(s["relative_mean_percent"], 2),
                _f(None if s["win_rate_it2"] is None else 100 * s["win_rate_it2"], 0) + "%",
                "-" if s["p_value"] is None else f"{s['p_value']:.2g}"]
            table.add_row(escape(LABELS[metric]), *cells)
        tables.append(table)
    return tables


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
    """Paired differences T1 - IT2 of total and reactive path, per scenario and condition: box plots over the
    seeds, or with one seed the one difference of each (a box of one value says nothing)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 4.5), dpi=120)
    for k, metric in enumerate(("path_total", "path_reactive")):
        ax = fig.add_subplot(1, 2, k + 1)
        data = [[a - b for a, b in zip(*g[f"{metric}_values"])] for g in report.groups]
        labels = [f"{g['scenario']}\n{g['condition']}" for g in report.groups]
        if report.seeds == 1:
            for x, d in enumerate(data, start=1):
                if d:
                    ax.bar(x, d[0], width=0.5, color="tab:blue")
                    ax.annotate(f"{d[0]:+.1f}", (x, d[0]), ha="center", va="bottom" if d[0] >= 0 else "top", fontsize=8)
                else:
                    ax.text(x, 0, "not both\nsucceeded", ha="center", va="bottom", fontsize=7, color="grey")
            ax.set_xlim(0.4, len(data) + 0.6)
        else:
            ax.boxplot([d if d else [float("nan")] for d in data], showmeans=True)
        ax.set_xticks(range(1, len(labels) + 1), labels, fontsize=7, rotation=20)
        ax.axhline(0, color="grey", lw=0.8)
        ax.set_ylabel(f"T1 - IT2, {LABELS[metric]}")
        ax.set_title(f"{LABELS[metric]}: above 0, IT2 drove less", fontsize=10)
    if report.seeds == 1:
        fig.suptitle("one seed: the difference of each pair (more seeds: box plots of the paired differences)",
                     fontsize=9)
    fig.tight_layout()
    return fig


UNITS = {"path_total": "mm", "path_reactive": "mm", "path_deliberative": "mm", "time_to_capture": "s",
         "min_clearance": "mm"}


def _interval(pair) -> dict | None:
    return None if pair is None else {"lo": pair[0], "hi": pair[1]}


def summary_json(report: Report) -> list[dict]:
    """summary.json: every figure named, with its unit; differences are T1 - IT2 over the pairs where both
    succeeded, intervals 95 % (Wilson for success rates, percentile bootstrap for the differences)."""
    out = []
    for g in report.groups:
        success = {kind: {"successes": g[f"success_{kind}"][0], "runs": g[f"success_{kind}"][1],
                          "rate": g[f"success_{kind}"][0] / g[f"success_{kind}"][1],
                          "wilson_95": _interval(g[f"success_{kind}"][2:])} for kind in ("t1", "it2")}
        metrics = {}
        for metric in COMPARED:
            s = g[metric]
            a, b = g[f"{metric}_values"]
            named = None if s is None else {
                "pairs": s["n"], "pairs_dropped": s["dropped"], "mean_t1": s["mean_t1"], "mean_it2": s["mean_it2"],
                "mean_difference": s["mean"], "mean_difference_95": _interval(s["mean_ci"]),
                "median_difference": s["median"], "median_difference_95": _interval(s["median_ci"]),
                "relative_mean_difference_percent": s["relative_mean_percent"], "it2_better": s["wins_it2"],
                "it2_worse": s["losses_it2"], "ties": s["ties"], "it2_win_rate": s["win_rate_it2"],
                "wilcoxon_statistic": s["wilcoxon_statistic"], "wilcoxon_p_value": s["p_value"]}
            metrics[metric] = {"unit": UNITS[metric], "lower_is_better": metric != "min_clearance",
                               "difference": "t1 - it2", "summary": named, "values": {"t1": a, "it2": b}}
        out.append({"scenario": g["scenario"], "condition": g["condition"], "seeds": g["seeds"],
                    "pairs_both_succeeded": g["pairs"], "success": success,
                    "collisions": {"t1": g["collisions_t1"], "it2": g["collisions_it2"]}, "metrics": metrics})
    return out


def render_report(console: Console, report: Report, out: Path) -> None:
    """Print Table 1 (one seed) or the statistics (many seeds); write runs.csv, summary.csv, compare.png."""
    for table in table1(report) if report.seeds == 1 else statistics(report):
        console.print(table)
    buffer = io.BytesIO()
    _figure(report).savefig(buffer, format="png")
    # all four are rendered first, then renamed into place together with Ctrl-C held: all of them or none
    write_files({out / "runs.csv": _runs_csv(report), out / "summary.csv": _summary_csv(report),
                 out / "summary.json": json.dumps(summary_json(report), indent=1) + "\n",
                 out / "compare.png": buffer.getvalue()})
    console.print(f"wrote {out}/runs.csv, summary.csv, summary.json, compare.png")
