"""manifest.json and the study's digest: what produced the results, enough to check or redo them.

The digest is SHA-256 over the validated spec and the bytes of every scenario and .rules file it reads:
the same spec with an edited .rules file is another study. Nothing of the execution (workers, chunk
size, scheduler, time) is in the manifest, so an interrupted and resumed study writes the same file.
"""

from __future__ import annotations

import hashlib
import json
import platform
from pathlib import Path

from fuzzyrules.study.plan import Plan


def file_digest(path: str | Path) -> str:
    """SHA-256 of a file's bytes, hex."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _spec_json(plan: Plan) -> str:
    return json.dumps(plan.spec.model_dump(mode="json"), sort_keys=True)


def shown(plan: Plan, path: str) -> str:
    """`path` relative to the spec's folder when it lies under it, `shipped/KIND/NAME` for a file that ships
    with fuzzyrules, else as it is: so that neither the manifest nor the digest changes when the project's
    folder moves or is cloned elsewhere (a study's folder then still resumes)."""
    from fuzzyrules import shipped

    resolved = Path(path).resolve()
    places = [(Path(plan.spec.source).resolve().parent, "")]
    places += [(shipped.folder(kind).resolve(), f"shipped/{kind}/") for kind in ("rules", "scenarios")]
    for folder, prefix in places:
        if resolved.is_relative_to(folder):
            return prefix + resolved.relative_to(folder).as_posix()
    return path


def digest(plan: Plan) -> str:
    """SHA-256 over the validated spec and, for every file it reads, its place (`shown`) and bytes."""
    h = hashlib.sha256(_spec_json(plan).encode())
    for path in sorted(plan.files, key=lambda p: shown(plan, p)):
        h.update(f"\n{shown(plan, path)}\n{file_digest(path)}".encode())
    return h.hexdigest()


def manifest(plan: Plan, text: str, outputs: dict[str, str], failed: int) -> dict:
    """The manifest: the spec (text, validated, digest), the versions, every file read, the outputs' digests."""
    import numpy

    import fuzzyrules

    rules = [p for p in plan.files if p.endswith(".rules")]
    return {
        "study": plan.spec.name,
        "digest": digest(plan),
        "spec": {"path": plan.spec.source, "sha256": hashlib.sha256(text.encode()).hexdigest(), "text": text,
                 "validated": json.loads(_spec_json(plan))},
        "versions": {"fuzzyrules": fuzzyrules.__version__, "numpy": numpy.__version__,
                     "python": platform.python_version()},
        "rules_files": {shown(plan, p): file_digest(p) for p in rules},
        "scenario_files": {shown(plan, p): file_digest(p) for p in plan.files if p not in rules},
        "counts": {"runs": plan.runs, "failed_runs": failed, "conditions": len(plan.conditions),
                   "variants": len(plan.variants), "scenario_sources": len(plan.sources), "seeds": len(plan.seeds)},
        "conditions": [{"index": k, "label": c.label(), "sensor_noise_raw_counts": c.sensor_noise,
                        "target_noise_mm": c.target_noise, "wheel_slip_fraction": c.wheel_slip}
                       for k, c in enumerate(plan.conditions)],
        "baseline": plan.spec.baseline_name,
        "outputs_sha256": dict(sorted(outputs.items())),
        "note": "null noise: each scenario's own value (runs.parquet holds the value used); runs.parquet units: "
                "noise in raw IR counts, target noise and distances in mm, times in s, slip a fraction",
    }
