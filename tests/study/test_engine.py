"""The study engine in this process: chunking changes no bit, resuming runs only what is missing, another
study is refused, the pairing is exact, the summary's figures follow from runs.parquet, failures are rows."""

from __future__ import annotations

import csv
import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from fuzzyrules.study import engine, runs
from fuzzyrules.study.execute import InProcess
from fuzzyrules.study.plan import make_plan
from fuzzyrules.study.spec import load_spec
from fuzzyrules.study.store import StudyError

from .helpers import SPEC, outputs, write_study

# one worker runs the module: its module-scoped runs are made once, not once a worker
pytestmark = pytest.mark.xdist_group("study-engine")


def sweep(spec_path, out, chunk_size=3, **kw):
    spec, text = load_spec(spec_path)
    return engine.sweep(make_plan(spec, text, chunk_size), text, out, InProcess(), **kw)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The tiny study with chunks of 3 runs."""
    folder = tmp_path_factory.mktemp("study")
    spec = write_study(folder)
    outcome = sweep(spec, folder / "out", chunk_size=3)
    return spec, folder / "out", outcome


@pytest.mark.parametrize("chunk_size", [1, 7])
def test_the_files_do_not_depend_on_the_chunk_size(reference, tmp_path, chunk_size):
    spec, out, _ = reference
    other = sweep(spec, tmp_path / "out", chunk_size=chunk_size)
    assert len(other.plan.chunks) == {1: 16, 7: 4}[chunk_size]  # 4 (condition, variant), one batch group
    assert outputs(tmp_path / "out") == outputs(out)  # runs.parquet, summary.csv, figures, manifest: byte for byte


def test_runs_parquet_holds_one_row_per_run_in_order(reference):
    _, out, outcome = reference
    table = pq.read_table(out / "runs.parquet")
    assert table.schema.names == list(runs.COLUMNS)
    rows = table.to_pylist()
    assert len(rows) == 16
    keys = [(r["condition_index"], r["variant_index"], r["source_index"], r["seed"]) for r in rows]
    assert keys == sorted(keys) and len(set(keys)) == 16
    assert {(r["condition"], r["sensor_noise"]) for r in rows} == {("noise=0", 0.0), ("noise=40", 40.0)}
    assert all(r["error"] is None and r["outcome"] == "timeout" and r["steps"] == 200 for r in rows)  # 2 s of 10 ms
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["counts"]["runs"] == 16 and manifest["baseline"] == "t1"
    assert manifest["spec"]["text"] == SPEC and set(manifest["outputs_sha256"]) == {
        "runs.parquet", "summary.csv", "differences.png", "noise.png"}
    assert any(p.endswith("attraction.rules") for p in manifest["rules_files"])


def test_the_summary_follows_from_the_runs(reference):
    _, out, _ = reference
    rows = pq.read_table(out / "runs.parquet").to_pylist()
    summary = list(csv.DictReader((out / "summary.csv").open()))
    line = next(r for r in summary if r["condition"] == "noise=40" and r["group"] == "all" and r["variant"] == "it2"
                and r["metric"] == "path_total")
    assert line["success_rate"] == "0.0" and line["runs"] == "4"  # every run times out at 2 s: no pairs
    assert line["pairs"] == "0" and line["mean_diff"] == ""
    # the path of the runs, whether or not they succeed, is in runs.parquet: the paired design gives the
    # same scenario and seed to both variants; IT2's path differs from T1's (other controllers)
    noisy = [r for r in rows if r["condition_index"] == 1]
    t1 = {(r["source_index"], r["seed"]): r["path_total"] for r in noisy if r["variant"] == "t1"}
    it2 = {(r["source_index"], r["seed"]): r["path_total"] for r in noisy if r["variant"] == "it2"}
    assert t1.keys() == it2.keys() and t1 != it2


def test_identical_variants_pair_exactly(tmp_path):
    """Two variants that are the same controller see the same draws: every paired difference is 0."""
    text = SPEC.replace("[variants.it2]\ntype = \"it2\"", "[variants.same]").replace("t_max = 2.0", "t_max = 20.0")
    text = text.replace('shipped = ["fig14"]', "").replace("count = 2", "count = 3")
    outcome = sweep(write_study(tmp_path, text), tmp_path / "out", chunk_size=2)
    rows = outcome.runs.to_pylist()
    by = {}
    for r in rows:
        by.setdefault(r["variant"], []).append({k: v for k, v in r.items() if k not in ("variant", "variant_index")})
    assert by["t1"] == by["same"]
    assert any(r["success"] for r in rows)  # the 20 s runs catch the target: there are pairs to compare
    for line in outcome.summary:
        if line["variant"] == "same" and line.get("pairs"):
            assert line["mean_diff"] == 0.0 and line["ties"] == line["pairs"] and line["win_rate"] == 0.5
            assert line["p_value"] == 1.0
    # the success rate and the mean follow from the rows (an oracle of numpy, not of the summary code)
    for line in outcome.summary:
        mine = [r for r in rows if r["variant"] == line["variant"] and r["condition"] == line["condition"]]
        assert line["successes"] == sum(r["success"] for r in mine)
        values = [r[line["metric"]] for r in mine if r["success"] and r[line["metric"]] is not None]
        assert line["n"] == len(values)
        if values:
            assert line["mean"] == pytest.approx(float(np.mean(values)), rel=1e-12)


def test_resuming_runs_only_the_missing_chunks_and_ends_with_the_same_files(reference, tmp_path):
    spec, out, _ = reference
    first = sweep(spec, tmp_path / "out")
    chunks = sorted((tmp_path / "out" / "chunks").glob("*.parquet"))
    for lost in chunks[::3]:  # as if the process died before these chunks were written
        lost.unlink()
    (tmp_path / "out" / "runs.parquet").unlink()
    again = sweep(spec, tmp_path / "out")
    assert (again.ran, again.resumed) == (len(chunks[::3]), len(chunks) - len(chunks[::3]))
    assert outputs(tmp_path / "out") == outputs(out)
    assert first.ran == len(chunks)
    done = sweep(spec, tmp_path / "out")
    assert done.ran == 0 and outputs(tmp_path / "out") == outputs(out)


def test_another_study_into_a_used_folder_is_refused_unless_forced(reference, tmp_path):
    spec, out, _ = reference
    sweep(spec, tmp_path / "out")
    other = write_study(tmp_path / "other", SPEC.replace("count = 2", "count = 1"))
    with pytest.raises(StudyError, match="holds another study"):
        sweep(other, tmp_path / "out")
    with pytest.raises(StudyError, match="started with --chunk-size 3"):
        sweep(spec, tmp_path / "out", chunk_size=4)
    forced = sweep(other, tmp_path / "out", force=True)
    assert forced.plan.runs == 8 and pq.read_table(tmp_path / "out" / "runs.parquet").num_rows == 8
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "notes.txt").write_text("mine")
    with pytest.raises(StudyError, match="not empty"):
        sweep(spec, tmp_path / "full")


def test_a_run_that_raises_is_a_row_with_its_error_and_the_rest_go_on(reference, tmp_path, monkeypatch):
    spec, out, _ = reference
    real = runs._batch

    def flaky(scenarios, seeds, options):
        if 4 in list(seeds) and options.kind == "it2" and scenarios[0].name == "short":
            raise FloatingPointError("the pose became NaN")
        return real(scenarios, seeds, options)

    monkeypatch.setattr(runs, "_batch", flaky)
    outcome = sweep(spec, tmp_path / "out")
    failed = {(f.scenario, f.variant, f.seed, f.condition) for f in outcome.failures}
    assert failed == {("short", "it2", 4, "noise=0"), ("short", "it2", 4, "noise=40")}
    assert all(f.error == "FloatingPointError: the pose became NaN" for f in outcome.failures)
    good = [r for r in outcome.runs.to_pylist() if r["error"] is None]
    expected = [r for r in pq.read_table(out / "runs.parquet").to_pylist()
                if not (r["scenario"] == "short" and r["variant"] == "it2" and r["seed"] == 4)]
    assert good == expected  # the rest of each batch, retried run by run, is unchanged
    monkeypatch.setattr(runs, "_batch", flaky)
    with pytest.raises(engine.FailFast, match="scenario short, variant it2, seed 4"):
        sweep(spec, tmp_path / "fast", fail_fast=True)


def test_the_digest_and_the_manifest_do_not_depend_on_where_the_project_lies(tmp_path):
    """A study folder still resumes after the project is moved or cloned elsewhere: the files it reads are
    named relative to the spec (or as shipped files), so the digest of the same study is the same."""
    from fuzzyrules.study.manifest import digest, manifest

    plans = []
    for where in ("one", "two/deeper"):
        spec, text = load_spec(write_study(tmp_path / where))
        plans.append(make_plan(spec, text, 3))
    assert plans[0].files != plans[1].files  # the absolute paths differ ...
    assert digest(plans[0]) == digest(plans[1])  # ... the study does not
    written = manifest(plans[1], "", {}, 0)
    assert set(written["scenario_files"]) == {"short.toml", "shipped/scenarios/fig14_circle_obstacles.toml"}
    assert set(written["rules_files"]) == {"shipped/rules/attraction.rules",
                                         "shipped/rules/avoidance_robust.rules"}  # the robust default


def test_an_edited_file_is_another_study(tmp_path):
    from fuzzyrules.study.manifest import digest

    spec, text = load_spec(write_study(tmp_path))
    before = digest(make_plan(spec, text, 3))
    (tmp_path / "short.toml").write_text((tmp_path / "short.toml").read_text().replace("speed = 20", "speed = 21"))
    spec, text = load_spec(tmp_path / "study.toml")
    assert digest(make_plan(spec, text, 3)) != before
