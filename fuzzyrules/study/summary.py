"""summary.csv: per condition, scenario group and variant, the outcomes and the paired differences against
the baseline variant, with seeded (so reproducible) percentile bootstrap intervals and win rates.

Pairs are the runs of the variant and of the baseline with the same condition, scenario layout and seed
(the same noise draws). A metric is compared over the pairs where both succeeded (a run that collided
or timed out has no comparable path), as `paired_summary(variant, baseline)`: d = variant - baseline.
With more than one group, a pooled group `all` is added.
"""

from __future__ import annotations

import csv
import io
import math

import numpy as np

from fuzzyrules.sim.stats import bootstrap_ci, paired_summary, wilson_interval
from fuzzyrules.study.runs import UNITS

COMPARED = {"path_total": True, "path_reactive": True, "path_deliberative": True, "time_to_capture": True,
            "min_clearance": False}
"""Metrics summarised -> whether lower is better."""

FIELDS = ["condition", "sensor_noise", "target_noise", "wheel_slip", "group", "variant", "baseline", "runs", "failed",
          "successes", "success_rate", "success_rate_lo", "success_rate_hi", "collisions", "timeouts",
          "success_rate_minus_baseline", "success_only_variant", "success_only_baseline", "metric", "unit",
          "lower_is_better", "n", "mean", "mean_lo", "mean_hi", "pairs", "mean_baseline_paired",
          "mean_variant_paired", "mean_diff", "mean_diff_lo", "mean_diff_hi", "median_diff", "median_diff_lo",
          "median_diff_hi", "relative_mean_diff_percent", "wins", "losses", "ties", "win_rate", "p_value"]
"""The columns of summary.csv: diffs are variant - baseline; `*_lo`, `*_hi` the interval at the spec's level;
`win_rate` = (pairs where the variant is better + ties / 2) / pairs; `p_value` Wilcoxon's, two-sided."""

_NEEDED = ("condition_index", "condition", "sensor_noise", "target_noise", "wheel_slip", "variant", "group",
           "source_index", "layout_seed", "seed", "success", "collision", "timeout", "error", *COMPARED)


def _columns(runs) -> dict[str, np.ndarray]:
    out = {}
    for name in _NEEDED:
        column = runs.column(name)
        if name in COMPARED or name in ("sensor_noise", "target_noise", "wheel_slip"):
            out[name] = column.to_numpy(zero_copy_only=False).astype(float)  # null -> nan
        elif name in ("success", "collision", "timeout"):
            out[name] = column.fill_null(False).to_numpy(zero_copy_only=False).astype(bool)
        elif name == "layout_seed":
            out[name] = column.fill_null(-1).to_numpy(zero_copy_only=False)
        elif name == "error":
            out[name] = column.is_valid().to_numpy(zero_copy_only=False)
        else:
            out[name] = column.to_numpy(zero_copy_only=False)
    return out


def _order(c: dict, rows: np.ndarray) -> np.ndarray:
    """Rows sorted by their pairing key (source, layout, seed)."""
    return rows[np.lexsort((c["seed"][rows], c["layout_seed"][rows], c["source_index"][rows]))]


def _num(x) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def _block(c, rows, base_rows, variant, baseline, settings) -> list[dict]:
    ok, base_ok = c["success"][rows], c["success"][base_rows]
    n, wins = len(rows), int(ok.sum())
    lo, hi = wilson_interval(wins, n, settings["level"]) if n else (math.nan, math.nan)
    first = rows[0]
    head = {"condition": c["condition"][first], "sensor_noise": c["sensor_noise"][first],
            "target_noise": c["target_noise"][first], "wheel_slip": c["wheel_slip"][first], "variant": variant,
            "baseline": baseline, "runs": n, "failed": int(c["error"][rows].sum()), "successes": wins,
            "success_rate": wins / n if n else None, "success_rate_lo": _num(lo), "success_rate_hi": _num(hi),
            "collisions": int(c["collision"][rows].sum()), "timeouts": int(c["timeout"][rows].sum())}
    paired = variant != baseline
    if paired:
        head.update(success_rate_minus_baseline=(wins - int(base_ok.sum())) / n,
                    success_only_variant=int((ok & ~base_ok).sum()), success_only_baseline=int((~ok & base_ok).sum()))
    out = []
    boot = dict(level=settings["level"], resamples=settings["resamples"], seed=settings["seed"])
    for metric, lower in COMPARED.items():
        values = c[metric][rows][ok & ~np.isnan(c[metric][rows])]
        row = {**head, "metric": metric, "unit": UNITS[metric], "lower_is_better": lower, "n": len(values),
               "mean": _num(values.mean()) if len(values) else None}
        if len(values) > 1:
            row["mean_lo"], row["mean_hi"] = map(_num, bootstrap_ci(values, **boot))
        if paired:
            both = ok & base_ok
            s = paired_summary(c[metric][rows][both], c[metric][base_rows][both], lower_is_better=lower, **boot)
            row.update(pairs=s["n"], mean_baseline_paired=s["mean_it2"], mean_variant_paired=s["mean_t1"],
                       mean_diff=s["mean"], median_diff=s["median"],
                       relative_mean_diff_percent=s["relative_mean_percent"],
                       wins=s["losses_it2"], losses=s["wins_it2"], ties=s["ties"], p_value=s["p_value"],
                       win_rate=None if not s["n"] else (s["losses_it2"] + 0.5 * s["ties"]) / s["n"])
            for name in ("mean", "median"):
                if s[f"{name}_ci"] is not None:
                    row[f"{name}_diff_lo"], row[f"{name}_diff_hi"] = s[f"{name}_ci"]
        out.append(row)
    return out


def summarise(runs, variants: list[str], baseline: str, *, level: float = 0.95, resamples: int = 2000,
              seed: int = 0) -> list[dict]:
    """The rows of summary.csv (dicts keyed by `FIELDS`), in condition, group, variant, metric order."""
    c = _columns(runs)
    if len(c["seed"]) == 0:
        return []
    settings = {"level": level, "resamples": resamples, "seed": seed}
    groups = list(dict.fromkeys(c["group"]))
    out = []
    for condition in sorted(set(c["condition_index"].tolist())):
        here = c["condition_index"] == condition
        for group in groups + (["all"] if len(groups) > 1 else []):
            chosen = here if group == "all" else here & (c["group"] == group)
            base_rows = _order(c, np.flatnonzero(chosen & (c["variant"] == baseline)))
            for variant in variants:
                rows = _order(c, np.flatnonzero(chosen & (c["variant"] == variant)))
                if not len(rows):
                    continue
                out += [{**r, "group": group} for r in _block(c, rows, base_rows, variant, baseline, settings)]
    return out


def to_csv(rows: list[dict]) -> str:
    """summary.csv: `FIELDS`, empty where a figure is undefined, floats with repr's round-trip digits."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, FIELDS, lineterminator="\n", restval="")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: "" if v is None or (isinstance(v, float) and math.isnan(v)) else v
                         for k, v in row.items()})
    return buffer.getvalue()
