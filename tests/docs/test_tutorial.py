"""docs/tutorial.md, run as a reader would: its files written, its shell lines run in order in an empty
folder with this environment's `fuzzy` first on PATH, and the outputs it shows found in what they print.

Conventions of the page: a ```rules NAME``` block is written to NAME, a ```toml NAME append``` block is
appended to NAME; each line of a ```sh``` block is one command, which must exit 0 unless it ends with
`# exit N`; every line of a ```text``` block must be a line of the output of the shell block before it.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from ..conftest import ROOT

DOC = (ROOT / "docs" / "tutorial.md").read_text(encoding="utf-8")
BLOCKS = re.findall(r"^```(\w+)([^\n]*)\n(.*?)^```", DOC, re.S | re.M)


def _env() -> dict[str, str]:
    env = dict(os.environ, NO_COLOR="1", COLUMNS="120", TERM="dumb")
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    return env


def _run(line: str, folder: Path, env: dict) -> str:
    expected = re.search(r"#\s*exit (\d+)\s*$", line)
    done = subprocess.run(line, shell=True, cwd=folder, env=env, capture_output=True, text=True)
    assert done.returncode == (int(expected.group(1)) if expected else 0), (line, done.stdout, done.stderr)
    return done.stdout + done.stderr


@pytest.mark.xdist_group("tutorial")
def test_the_tutorial_runs_and_prints_what_it_shows(tmp_path):
    env = _env()
    printed: list[str] = []
    kinds = [kind for kind, _, _ in BLOCKS]
    assert {"rules", "sh", "text", "toml"} <= set(kinds) and kinds.count("sh") >= 8
    for kind, info, body in BLOCKS:
        words = info.split()
        if kind in ("rules", "toml"):
            path = tmp_path / words[0]
            text = (path.read_text() if "append" in words else "") + body
            path.write_text(text, encoding="utf-8")
        elif kind == "sh":
            printed = [line.strip() for command in body.strip().split("\n")
                       for line in _run(command, tmp_path, env).split("\n")]
        elif kind == "text":
            for line in body.strip().split("\n"):
                assert line.strip() in printed, f"{line.strip()!r} not printed; got {printed[:40]}"
    # what the reader ends with: a formatted, clean file, its figures, the two runs
    assert subprocess.run(["fuzzy", "fmt", "--check", "chase.rules"], cwd=tmp_path, env=env).returncode == 0
    for figure in ("figures/chase-chase-phi.png", "figures/chase-chase-VL-surface.png", "out/t1/trajectory.png",
                   "out/it2/trajectory.png"):
        assert (tmp_path / figure).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", figure
    import json

    for kind in ("t1", "it2"):
        metrics = json.loads((tmp_path / "out" / kind / "metrics.json").read_text())
        assert json.dumps(metrics).count('"success": true') >= 1, metrics
