"""The chunk task: a worker writes its chunk file where it sees the study's folder, else sends the same
bytes back; a half-written file of a killed worker is cleared; each rules file is parsed once per process
while it is unchanged; a resumed study keeps the chunk size it began with."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from typer.testing import CliRunner

from fuzzyrules.study import runs, task
from fuzzyrules.study.plan import make_plan
from fuzzyrules.study.spec import load_spec
from fuzzyrules.study.store import FolderStore, chunk_bytes
from fuzzyrules_cli.main import app

from .helpers import SPEC, write_study

ONE = SPEC.replace("count = 2", "count = 1").replace("sensor = [0, 40]", "sensor = [0]")


def _first_chunk(folder: Path):
    spec, text = load_spec(write_study(folder, ONE))
    return make_plan(spec, text, 2).chunks[0]


def test_a_worker_that_sees_the_folder_writes_the_file_and_one_that_does_not_sends_the_same_bytes(tmp_path):
    chunk = _first_chunk(tmp_path)
    expected = chunk_bytes(runs.run_chunk(chunk))  # what the command would write itself
    seen = tmp_path / "seen"
    FolderStore(seen).prepare("d" * 64, 2)
    ack = task.run_into(chunk, str(seen / "chunks"), "d" * 64)
    assert ack.data is None and ack.runs == 2 and ack.failed == ()
    assert (seen / "chunks" / f"{chunk.key}.parquet").read_bytes() == expected
    assert not list((seen / "chunks").glob(".*.tmp"))

    for folder, digest in ((tmp_path / "elsewhere", "d" * 64),  # no plan.json: another machine's file system
                           (seen / "chunks", "e" * 64)):  # another study's folder: not this one's to write
        before = sorted(p.name for p in seen.rglob("*"))
        ack = task.run_into(chunk, str(folder), digest)
        assert ack.data == expected and ack.runs == 2
        assert sorted(p.name for p in seen.rglob("*")) == before and not (tmp_path / "elsewhere").exists()
    store = FolderStore(tmp_path / "command")
    store.prepare("e" * 64, 2)
    assert store.receive(chunk, ack) == []
    assert (tmp_path / "command" / "chunks" / f"{chunk.key}.parquet").read_bytes() == expected


def test_a_half_written_chunk_file_is_removed_when_the_study_resumes(tmp_path):
    store = FolderStore(tmp_path / "out")
    store.prepare("d" * 64, 2)
    stale = tmp_path / "out" / "chunks" / ".0000-000-000000.parquet.x1y2.tmp"
    stale.write_bytes(b"PAR1 half")
    assert store.done() == set()
    FolderStore(tmp_path / "out").prepare("d" * 64, 2)
    assert not stale.exists()


def test_a_rules_file_is_parsed_once_while_it_is_unchanged(tmp_path):
    from fuzzyrules import shipped

    rules = shipped.folder("rules") / "attraction.rules"
    copy = tmp_path / "attraction.rules"
    shutil.copy(rules, copy)
    first = runs._document(copy)
    assert first is not None and runs._document(copy) is first
    copy.write_text(copy.read_text() + "\n# an edit\n")
    again = runs._document(copy)
    assert again is not None and again is not first  # read again: its text changed
    copy.write_text("controller broken {")
    assert runs._document(copy) is None  # does not load: the simulator reports it for the run
    assert str(copy) not in runs._LOADED


def test_a_resumed_sweep_keeps_the_chunk_size_it_began_with(tmp_path):
    spec = write_study(tmp_path, ONE)
    runner = CliRunner()
    args = ["sweep", str(spec), "--out", str(tmp_path / "out"), "--in-process"]
    first = runner.invoke(app, [*args, "--chunk-size", "1"], env={"NO_COLOR": "1", "COLUMNS": "80"})
    assert first.exit_code == 0, first.output
    assert json.loads((tmp_path / "out" / "chunks" / "plan.json").read_text())["chunk_size"] == 1
    again = runner.invoke(app, args, env={"NO_COLOR": "1", "COLUMNS": "80"})  # no --chunk-size: the folder's
    assert again.exit_code == 0, again.output
    assert "(4 of 4 chunks were done before)" in again.output
    fresh = runner.invoke(app, ["sweep", str(spec), "--out", str(tmp_path / "fresh"), "--in-process"],
                          env={"NO_COLOR": "1", "COLUMNS": "80"})
    assert fresh.exit_code == 0, fresh.output
    assert json.loads((tmp_path / "fresh" / "chunks" / "plan.json").read_text())["chunk_size"] == 128


def test_what_a_chunk_carries_does_not_grow_with_the_study(tmp_path):
    import pickle

    def first_chunk(layouts: int):
        spec = tmp_path / f"random-{layouts}.toml"
        spec.write_text(f'name = "r"\n[[scenarios.random]]\ncount = {layouts}\n[seeds]\ncount = 1\n'
                        '[variants.t1]\ncontrol = { t_max = 2.0 }\n')
        loaded, text = load_spec(spec)
        return make_plan(loaded, text, 8).chunks[0]

    small, large = first_chunk(16), first_chunk(20_000)
    assert small.runs == large.runs  # the same first 8 runs
    assert len(pickle.dumps(large)) == len(pickle.dumps(small))  # not the 20k layout seeds with every chunk
