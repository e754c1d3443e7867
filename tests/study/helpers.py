"""A tiny study for the tests: two scenarios cut to 2 s, two noise levels, two seeds, T1 and IT2 (16 runs)."""

from __future__ import annotations

from pathlib import Path

SHORT = """name = "short"
[target]
kind = "line"
start = [150, 150]
end = [350, 150]
speed = 20
[world]
circles = [[120, 60, 15]]
"""

SPEC = """name = "tiny"
[scenarios]
files = ["short.toml"]
shipped = ["fig14"]
[seeds]
count = 2
first = 3
[noise]
sensor = [0, 40]
[variants.t1]
control = { t_max = 2.0 }
[variants.it2]
type = "it2"
control = { t_max = 2.0 }
"""


def write_study(folder: Path, spec: str = SPEC) -> Path:
    """The spec and its scenario file in `folder`; returns the spec's path."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "short.toml").write_text(SHORT)
    path = folder / "study.toml"
    path.write_text(spec)
    return path


def outputs(out: Path) -> dict[str, bytes]:
    """The bytes of every result file in `out` (not the chunk files)."""
    return {p.name: p.read_bytes() for p in sorted(out.iterdir()) if p.is_file()}
