"""Text files that are not UTF-8: the first undecodable byte located by line and column, not byte offset."""

from __future__ import annotations

from pathlib import Path

from fuzzyrules.errors import Diagnostic, Span, error


def decode(data: bytes, path: str | Path) -> tuple[str | None, Diagnostic | None, str]:
    """(text, None, text) for UTF-8 `data`; else (None, a located error, the text with U+FFFD for the bad
    bytes: what a renderer shows as the offending line)."""
    try:
        text = data.decode("utf-8")
        return text, None, text
    except UnicodeDecodeError as e:
        return None, not_utf8(data, e, path), data.decode("utf-8", errors="replace")


def not_utf8(data: bytes, e: UnicodeDecodeError, path: str | Path) -> Diagnostic:
    """The error at line:col (columns count characters, as every diagnostic does) of the first bad byte."""
    before = data[:e.start].decode("utf-8")  # valid up to the first bad byte
    line = before.count("\n") + 1
    column = len(before) - (before.rfind("\n") + 1) + 1
    byte = data[e.start]
    guess = bytes([byte]).decode("latin-1")
    hint = "save the file as UTF-8"
    if byte >= 0xA0:  # a Latin-1 / Windows-1252 letter is the usual cause
        hint += f" (in Latin-1 this byte is {guess!r}: e.g. `iconv -f latin1 -t utf-8 {Path(path).name}`)"
    return error(f"file is not UTF-8 text: byte 0x{byte:02x} at line {line}, column {column} cannot be decoded "
                 f"({e.reason})", Span(str(path), line, column, line, column + 1), hint, code="io")
