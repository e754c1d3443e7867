"""Where a study's chunks go: one Parquet file per finished chunk under DIR/chunks/, written atomically.

DIR/chunks/plan.json names the study (its digest) and the chunk size the chunk files were cut with; a
study resumed in DIR runs only the chunks without a file, and a different study is refused unless asked
to start over. `runs.parquet` is assembled by streaming the chunk files in key order into row groups of
`ROW_GROUP` rows, so its bytes do not depend on the chunk size and memory stays flat.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from fuzzyrules.errors import FuzzyRulesError, error
from fuzzyrules.study.runs import COLUMNS

ROW_GROUP = 65_536
_UMASK = os.umask(0o022)
os.umask(_UMASK)
SCHEMA = pa.schema([(name, pa.from_numpy_dtype(kind) if kind != "string" else pa.string())
                    for name, kind in COLUMNS.items()])
OUTPUTS = ("runs.parquet", "summary.csv", "manifest.json", "differences.png", "noise.png")


class StudyError(FuzzyRulesError):
    """The output folder cannot take this study (another study's, or not writable)."""


def write_atomic(path: Path, data: bytes) -> None:
    """Write to a temporary file beside `path`, flush it to disk, rename it over `path`."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600: give the file the mode open() would
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def table(rows: list[dict]) -> pa.Table:
    """Rows of `COLUMNS` as an Arrow table of `SCHEMA`."""
    return pa.Table.from_pylist(rows, schema=SCHEMA)


def _parquet(t: pa.Table) -> bytes:
    sink = pa.BufferOutputStream()
    pq.write_table(t, sink, row_group_size=ROW_GROUP)
    return sink.getvalue().to_pybytes()


def chunk_bytes(rows: list[dict]) -> bytes:
    """A chunk file's bytes: the same wherever they are made (a worker or the command)."""
    return _parquet(table(rows))


class MemoryStore:
    """Chunks held in memory (`fuzzy compare`: nothing on disk until its own files, all at once)."""

    def __init__(self) -> None:
        self.chunks: dict[str, pa.Table] = {}

    def prepare(self, digest: str, chunk_size: int, force: bool = False) -> None:
        self.chunks.clear()

    def done(self) -> set[str]:
        return set(self.chunks)

    def receive(self, chunk, rows: list[dict]) -> list[dict]:
        """Keep a finished chunk; returns its failed rows."""
        self.chunks[chunk.key] = table(rows)
        return [r for r in rows if r["error"] is not None]

    def runs(self, keys: list[str]) -> pa.Table:
        return pa.concat_tables([self.chunks[k] for k in keys]) if keys else table([])


class FolderStore:
    """DIR/chunks/KEY.parquet for each finished chunk; DIR/runs.parquet assembled from them."""

    def __init__(self, out: Path) -> None:
        self.out = Path(out)
        self.folder = self.out / "chunks"
        self.plan = self.folder / "plan.json"

    def prepare(self, digest: str, chunk_size: int, force: bool = False) -> None:
        """Claim DIR for the study `digest`, or refuse: another study's, or another chunk size's."""
        if self.out.exists() and not self.out.is_dir():
            raise StudyError([error(f"--out {self.out}: not a folder")])
        if force:
            shutil.rmtree(self.folder, ignore_errors=True)
            for name in OUTPUTS:
                (self.out / name).unlink(missing_ok=True)
        for stale in self.folder.glob(".*.tmp"):  # a worker killed while writing a chunk file
            stale.unlink(missing_ok=True)
        mine = {"digest": digest, "chunk_size": chunk_size}
        if self.plan.exists():
            try:
                found = json.loads(self.plan.read_text(encoding="utf-8"))
            except (OSError, ValueError) as e:
                raise StudyError([error(f"{self.plan}: unreadable ({e})", hint="--force starts over")]) from None
            if found.get("digest") != digest:
                raise StudyError([error(f"{self.out} holds another study (digest {str(found.get('digest'))[:12]}, "
                                        f"this one {digest[:12]})",
                                        hint="give another --out, or --force to delete its results and start over")])
            if found.get("chunk_size") != chunk_size:
                raise StudyError([error(f"{self.out} was started with --chunk-size {found.get('chunk_size')}, "
                                        f"not {chunk_size}", hint="resume with the same chunk size, or --force")])
            return
        if self.out.is_dir() and any(self.out.iterdir()):
            taken = sorted(p.name for p in self.out.iterdir())[:3]
            raise StudyError([error(f"{self.out} is not empty and holds no study ({', '.join(taken)} ...)",
                                    hint="give an empty or new folder, or --force to write into it anyway")])
        write_atomic(self.plan, (json.dumps(mine, indent=1) + "\n").encode())

    def chunk_size(self) -> int | None:
        """The chunk size the study in DIR was started with (None: no study there yet)."""
        try:
            size = json.loads(self.plan.read_text(encoding="utf-8")).get("chunk_size")
        except (OSError, ValueError, AttributeError):
            return None
        return size if isinstance(size, int) and not isinstance(size, bool) and size >= 1 else None

    def _path(self, key: str) -> Path:
        return self.folder / f"{key}.parquet"

    def done(self) -> set[str]:
        return {p.stem for p in self.folder.glob("*.parquet")}

    def receive(self, chunk, ack) -> list[dict]:
        """A chunk's acknowledgement: write its bytes if the worker could not; returns its failed rows."""
        if ack.data is not None:
            write_atomic(self._path(chunk.key), ack.data)
        return list(ack.failed)

    def assemble(self, keys: list[str]) -> Path:
        """runs.parquet from the chunk files in key order, in row groups of `ROW_GROUP` (atomic)."""
        target = self.out / "runs.parquet"
        fd, tmp = tempfile.mkstemp(dir=self.out, prefix=".runs.parquet.", suffix=".tmp")
        os.close(fd)
        os.chmod(tmp, 0o666 & ~_UMASK)
        try:
            with pq.ParquetWriter(tmp, SCHEMA) as writer:
                pending, count = [], 0
                for key in keys:
                    part = pq.read_table(self._path(key), schema=SCHEMA)
                    pending.append(part)
                    count += part.num_rows
                    while count >= ROW_GROUP:
                        whole = pa.concat_tables(pending)
                        writer.write_table(whole.slice(0, ROW_GROUP), row_group_size=ROW_GROUP)
                        pending, count = [whole.slice(ROW_GROUP)], count - ROW_GROUP
                if count or not keys:
                    writer.write_table(pa.concat_tables(pending) if pending else table([]),
                                       row_group_size=ROW_GROUP)
            os.replace(tmp, target)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return target

    def runs(self, keys: list[str]) -> pa.Table:
        """The assembled runs (after `assemble`)."""
        return pq.read_table(self.out / "runs.parquet")
