"""Ctrl-C in the middle of `fuzzy tune`: exit 130, the last generation's checkpoint whole, and the same
command then ends with the files of an uninterrupted run."""

from __future__ import annotations

import subprocess

from tests.cli.test_interrupt import COMMAND, ENV, files_in, interrupt
from tests.tune.test_command import OUTPUTS, checkpoint, tipper_spec  # noqa: F401 - the fixture

HANG = 600


def test_interrupted_tune_resumes_to_the_uninterrupted_result(tipper_spec, tmp_path):  # noqa: F811
    budget = ["--budget", "60"]  # 12 generations of 5
    cut = interrupt(["tune", str(tipper_spec), "--out", str(tmp_path / "cut"), *budget], "generation 3", tmp_path)
    assert cut.returncode == 130, cut.stderr
    assert cut.stderr == "fuzzy: interrupted\n"
    assert files_in(tmp_path / "cut") == ["checkpoint.pkl"]  # no temporary file, no half result
    rest = subprocess.run(COMMAND + ["tune", str(tipper_spec), "--out", str(tmp_path / "cut"), *budget],
                          env=ENV, capture_output=True, text=True, timeout=HANG)
    assert rest.returncode == 0, rest.stderr
    assert "resuming" in rest.stdout
    whole = subprocess.run(COMMAND + ["tune", str(tipper_spec), "--out", str(tmp_path / "whole"), *budget],
                           env=ENV, capture_output=True, text=True, timeout=HANG)
    assert whole.returncode == 0, whole.stderr
    for name in OUTPUTS:
        assert (tmp_path / "cut" / name).read_bytes() == (tmp_path / "whole" / name).read_bytes(), name
    assert checkpoint(tmp_path / "cut") == checkpoint(tmp_path / "whole")
