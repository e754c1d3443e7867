"""Golden error cases: each `tests/cases/errors/*.rules` states its expected diagnostics inline, mypy style.

An expectation is a comment line `# E: LINE:COL message-substring` (`# W:` for a warning), optionally
followed by `| hint-substring`. Reading the file must give exactly the expected errors and warnings (notes are
ignored): each expectation matches a diagnostic of that severity at that position whose message contains the
substring, and every error or warning matches an expectation.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from pathlib import Path

import pytest

from fuzzyrules.dsl.syntax_examples import SYNTAX_EXAMPLES
from fuzzyrules.errors import Diagnostic
from fuzzyrules.loader import read

CASES_DIR = Path(__file__).resolve().parents[1] / "cases" / "errors"
CASES = sorted(CASES_DIR.glob("*.rules"))
EXPECTATION = re.compile(r"^\s*#\s*([EW]):\s*(\d+):(\d+)\s+(.+?)\s*$")
SEVERITY = {"E": "error", "W": "warning"}


@dataclass(frozen=True)
class Expected:
    severity: str
    line: int
    column: int
    message: str
    hint: str | None

    def matches(self, d: Diagnostic) -> bool:
        return (d.severity, d.span.line if d.span else 0, d.span.column if d.span else 0) == (
            self.severity,
            self.line,
            self.column,
        ) and self.message in d.message


def expectations(path: Path) -> list[Expected]:
    out = []
    for line in path.read_text(encoding="utf-8").splitlines():
        m = EXPECTATION.match(line)
        if m:
            message, _, hint = m[4].partition(" | ")
            out.append(Expected(SEVERITY[m[1]], int(m[2]), int(m[3]), message, hint or None))
    return out


def shown(diagnostics: list[Diagnostic]) -> str:
    return "\n".join(
        f"  {d.severity} {d.span.line}:{d.span.column} {d.message} | {d.hint}"
        if d.span
        else f"  {d.severity} {d.message}"
        for d in diagnostics
    )


def test_the_folder_has_enough_cases():
    assert len(CASES) >= 30


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_error_case(path: Path):
    expected = expectations(path)
    assert expected, f"{path.name} states no expectation"
    actual = [d for d in read(path).diagnostics if d.severity in ("error", "warning")]
    built = set(read(path, check=False).diagnostics)  # syntax and single-node problems, from the transformer
    for exp in expected:
        found = [d for d in actual if exp.matches(d)]
        assert found, f"{path.name}: expected {exp}, got:\n{shown(actual)}"
        d = found[0]
        assert d.message.strip() and d.span.path == str(path)
        if d not in built:  # every cross-node check quotes the entity it is about
            assert "'" in d.message, f"message names no entity: {d.message}"
        if exp.hint is not None:
            assert exp.hint in (d.hint or ""), f"{path.name}: hint {d.hint!r} lacks {exp.hint!r}"
    unexpected = [d for d in actual if not any(exp.matches(d) for exp in expected)]
    assert not unexpected, f"{path.name}: unexpected diagnostics:\n{shown(unexpected)}"


def _close_name_exists(message: str) -> bool:
    """From `unknown X 'name' ... (known: a, b)`: is some known name close to `name` (case-insensitively)?"""
    name = re.search(r"'([^']*)'", message)[1]
    known = re.search(r"\(known[^:]*: ([^)]*)\)", message)
    pool = [k.strip() for k in known[1].split(",")] if known else []
    lowered = [k.lower() for k in pool]
    return name.lower() in lowered or bool(difflib.get_close_matches(name, pool, n=1, cutoff=0.6))


def test_unknown_names_suggest_a_close_name_when_there_is_one():
    checked = 0
    for path in CASES:
        for d in read(path).diagnostics:
            if (
                d.message.startswith("unknown ")
                and d.code.startswith("unknown")
                and _close_name_exists(d.message)
            ):
                assert "did you mean" in (d.hint or ""), f"{path.name}: {d.message} | {d.hint}"
                checked += 1
    assert checked >= 10


def test_every_syntax_example_label_has_a_case():
    messages = {d.message for path in CASES for d in read(path).diagnostics if d.code == "syntax"}
    missing = [label for label in SYNTAX_EXAMPLES if f"syntax error: {label}" not in messages]
    assert not missing, missing
