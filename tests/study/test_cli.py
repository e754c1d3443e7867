"""`fuzzy sweep` through typer's runner, in process (`--in-process`: the cluster tests are in test_dask.py)."""

from __future__ import annotations

from typer.testing import CliRunner

from fuzzyrules_cli.main import app

from .helpers import SPEC, write_study

runner = CliRunner()


def run(*args):
    return runner.invoke(app, list(args), env={"NO_COLOR": "1", "COLUMNS": "80"})


def test_sweep_writes_its_files_and_a_table_at_80_columns(tmp_path):
    spec = write_study(tmp_path, SPEC.replace("count = 2", "count = 1"))
    result = run("sweep", str(spec), "--out", str(tmp_path / "out"), "--in-process", "--chunk-size", "2")
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "chunks", "differences.png", "manifest.json", "noise.png", "runs.parquet", "summary.csv"]
    assert "8 runs; wrote" in result.output and "path - t1 [mm]" in result.output
    assert max(map(len, result.output.splitlines())) <= 80
    again = run("sweep", str(spec), "--out", str(tmp_path / "out"), "--in-process", "--chunk-size", "2")
    assert again.exit_code == 0 and "(4 of 4 chunks were done before)" in again.output
    other = write_study(tmp_path / "b", SPEC)
    refused = run("sweep", str(other), "--out", str(tmp_path / "out"), "--in-process", "--chunk-size", "2")
    assert refused.exit_code == 1 and "holds another study" in refused.output and "--force" in refused.output


def test_a_bad_spec_is_located_and_exits_1(tmp_path):
    spec = write_study(tmp_path, SPEC.replace('type = "it2"', 'type = "it3"'))
    result = run("sweep", str(spec), "--out", str(tmp_path / "out"), "--in-process")
    assert result.exit_code == 1
    assert f"{spec}:13:1: error: variants.it2.type: Input should be 't1' or 'it2'" in result.output
    assert not (tmp_path / "out").exists()


def test_interrupted_sweep_resumes_to_the_files_of_an_undisturbed_run(tmp_path):
    from tests.cli.test_interrupt import interrupt

    from .helpers import outputs

    spec = write_study(tmp_path, SPEC.replace("count = 2", "count = 1"))
    args = ["sweep", str(spec), "--in-process", "--chunk-size", "1"]
    # Ctrl-C once the third chunk's file is written (the command says 'runs 3' after storing it)
    stopped = interrupt([*args, "--out", str(tmp_path / "out")], "runs 3", cwd=tmp_path)
    assert stopped.returncode == 130, stopped.stderr
    kept = sorted(p.name for p in (tmp_path / "out" / "chunks").glob("*.parquet"))
    assert 3 <= len(kept) < 8 and not (tmp_path / "out" / "runs.parquet").exists()
    assert not [p for p in (tmp_path / "out").rglob("*.tmp")]  # no half-written chunk
    resumed = run(*args, "--out", str(tmp_path / "out"))
    assert resumed.exit_code == 0 and f"({len(kept)} of 8 chunks were done before)" in resumed.output
    calm = run(*args, "--out", str(tmp_path / "calm"))
    assert calm.exit_code == 0
    assert outputs(tmp_path / "out") == outputs(tmp_path / "calm")
