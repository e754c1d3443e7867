"""The study's figures, from the summary rows: paired differences against the baseline, and the metrics
against the noise levels, each with its interval. One seed has no interval: the points stand alone, and
the figure says so.
"""

from __future__ import annotations

import io

from fuzzyrules.study.summary import COMPARED

LABELS = {"path_total": "total path [mm]", "path_reactive": "reactive path [mm]",
          "path_deliberative": "deliberative path [mm]", "time_to_capture": "capture time [s]",
          "min_clearance": "min clearance [mm]", "success_rate": "success rate"}
SHOWN = ("path_total", "path_reactive", "time_to_capture", "min_clearance")
_NOISE = {"sensor_noise": "IR noise sigma [raw counts]", "target_noise": "target noise sigma [mm]",
          "wheel_slip": "wheel slip sigma"}


def _pooled(rows: list[dict]) -> list[dict]:
    """The rows of one group: `all` when there are several, else the only one."""
    groups = list(dict.fromkeys(r["group"] for r in rows))
    return [r for r in rows if r["group"] == ("all" if "all" in groups else groups[0])]


def _axis(rows: list[dict]) -> tuple[str | None, list[str]]:
    """The one noise axis that varies (numeric x), else None (the conditions as categories), and the labels."""
    conditions = list(dict.fromkeys(r["condition"] for r in rows))
    varying = [k for k in _NOISE if len({r[k] for r in rows}) > 1]
    return (varying[0] if len(varying) == 1 else None), conditions


def _x(rows, axis, conditions, r) -> float:
    return r[axis] if axis else conditions.index(r["condition"])


def _offset(rows, axis, j: int, count: int) -> float:
    """Variants side by side, so that their intervals do not hide each other."""
    span = (max(r[axis] for r in rows) - min(r[axis] for r in rows)) if axis else 1.0
    return (j - (count - 1) / 2) * 0.012 * (span or 1.0) * (1 if axis else 6)


def _errorbar(ax, xs, ys, lo, hi, label, offset):
    xs = [x + offset for x in xs]
    has = [a is not None and b is not None for a, b in zip(lo, hi)]
    err = [[y - a if h else 0 for y, a, h in zip(ys, lo, has)], [b - y if h else 0 for y, b, h in zip(ys, hi, has)]]
    ax.errorbar(xs, ys, yerr=err, fmt="o-" if len(xs) > 1 else "o", capsize=3, label=label)


def _frame(ax, axis, conditions, title, ylabel):
    ax.set_title(title, fontsize=9)
    ax.set_ylabel(ylabel, fontsize=8)
    if axis:
        ax.set_xlabel(_NOISE[axis], fontsize=8)
    else:
        ax.set_xticks(range(len(conditions)), conditions, fontsize=7, rotation=15)
        ax.set_xlim(-0.5, len(conditions) - 0.5)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3)


def _note(fig, rows) -> None:
    if max((r["n"] for r in rows), default=0) <= 1:
        fig.text(0.5, 0.005, "one run per point: no interval (more seeds give bootstrap intervals)",
                 ha="center", fontsize=8, color="grey")


def _png(fig) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, metadata={"Software": None})
    return buffer.getvalue()


def differences(rows: list[dict], baseline: str, level: float) -> bytes:
    """Per metric, the mean paired difference variant - baseline with its bootstrap interval, by condition."""
    from matplotlib.figure import Figure

    rows = _pooled(rows)
    axis, conditions = _axis(rows)
    variants = [v for v in dict.fromkeys(r["variant"] for r in rows) if v != baseline]
    fig = Figure(figsize=(10, 6.5))
    for k, metric in enumerate(SHOWN):
        ax = fig.add_subplot(2, 2, k + 1)
        ax.axhline(0, color="grey", lw=0.8)
        for j, v in enumerate(variants):
            mine = [r for r in rows if r["variant"] == v and r["metric"] == metric and r.get("mean_diff") is not None]
            offset = _offset(rows, axis, j, len(variants))
            _errorbar(ax, [_x(rows, axis, conditions, r) for r in mine], [r["mean_diff"] for r in mine],
                      [r.get("mean_diff_lo") for r in mine], [r.get("mean_diff_hi") for r in mine], v, offset)
        better = "below" if COMPARED[metric] else "above"
        _frame(ax, axis, conditions, f"{LABELS[metric]}: {better} 0, the variant is better",
               f"variant - {baseline}, mean of pairs")
        if variants:
            ax.legend(fontsize=7)
    if not variants:
        fig.text(0.5, 0.5, "one variant only: nothing to pair", ha="center")
    fig.suptitle(f"paired differences against {baseline} ({level:.0%} bootstrap intervals; "
                 "pairs where both succeeded)", fontsize=10)
    _note(fig, rows)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    return _png(fig)


def against_noise(rows: list[dict], level: float) -> bytes:
    """Success rate (Wilson interval) and the metrics' means (bootstrap interval) of every variant by condition."""
    from matplotlib.figure import Figure

    rows = _pooled(rows)
    axis, conditions = _axis(rows)
    variants = list(dict.fromkeys(r["variant"] for r in rows))
    fig = Figure(figsize=(12, 6.5))
    for k, metric in enumerate(("success_rate", *SHOWN, "path_deliberative")):
        ax = fig.add_subplot(2, 3, k + 1)
        for j, v in enumerate(variants):
            offset = _offset(rows, axis, j, len(variants))
            if metric == "success_rate":
                mine = [r for r in rows if r["variant"] == v and r["metric"] == "path_total"]
                ys, lo, hi = ([r[f"success_rate{s}"] for r in mine] for s in ("", "_lo", "_hi"))
            else:
                mine = [r for r in rows if r["variant"] == v and r["metric"] == metric and r["mean"] is not None]
                ys, lo, hi = ([r.get(f"mean{s}") for r in mine] for s in ("", "_lo", "_hi"))
            _errorbar(ax, [_x(rows, axis, conditions, r) for r in mine], ys, lo, hi, v, offset)
        _frame(ax, axis, conditions, LABELS[metric] + ("" if metric == "success_rate" else ", mean of successes"),
               LABELS[metric])
        ax.legend(fontsize=7)
    fig.suptitle(f"metrics by condition ({level:.0%} intervals: Wilson for rates, bootstrap for means)", fontsize=10)
    _note(fig, rows)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    return _png(fig)
