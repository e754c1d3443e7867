"""The task a worker runs for `fuzzy sweep`: one chunk simulated and written to its file by the worker itself.

The command's own process then only hears a small acknowledgement (the chunk's key, its run count and its
failed rows), instead of receiving every row, building the table and writing Parquet while the workers
want both cores. The worker writes the file only where it sees the study's folder: `chunks/plan.json`
naming the study's digest (a remote worker without the shared file system does not), else it sends the
file's bytes back and the command writes them. Either way the bytes are the same, and the write is atomic
(temporary file, fsync, rename), so a chunk that Dask runs again after a lost worker just rewrites them.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from fuzzyrules.study.runs import run_chunk
from fuzzyrules.study.store import chunk_bytes, write_atomic


@dataclass(frozen=True)
class Ack:
    """What a chunk's task returns: the file's bytes only when the worker could not write them itself."""

    key: str
    runs: int
    failed: tuple[dict, ...]  # the rows of the runs that failed (for --fail-fast and the report)
    data: bytes | None = None


def _sees(folder: Path, digest: str) -> bool:
    try:
        return json.loads((folder / "plan.json").read_text(encoding="utf-8")).get("digest") == digest
    except (OSError, ValueError, AttributeError):  # unreadable, not JSON, not an object: not this study's
        return False


def run_into(chunk, folder: str, digest: str) -> Ack:
    """Simulate `chunk` and write `folder/KEY.parquet` (or return its bytes, see the module's docstring)."""
    rows = run_chunk(chunk)
    data = chunk_bytes(rows)
    failed = tuple(r for r in rows if r["error"] is not None)
    target = Path(folder)
    if _sees(target, digest):
        write_atomic(target / f"{chunk.key}.parquet", data)
        return Ack(chunk.key, len(rows), failed)
    return Ack(chunk.key, len(rows), failed, data)
