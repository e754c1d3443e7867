"""Every table the CLI prints is readable at 80 columns: wrapped or transposed, never cut to `…`."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from fuzzyrules_cli.main import app

from ..conftest import CASES_DIR, RULES_DIR

runner = CliRunner()


def run(*args):
    result = runner.invoke(app, list(map(str, args)), env={"NO_COLOR": "1", "COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    return result.stdout


TABLE_CHARS = set("┃│┏┗┡└")


@pytest.mark.parametrize("args", [
    ["check", RULES_DIR / "avoidance_robust.rules"], ["check", RULES_DIR / "avoidance.rules"],
    ["check", RULES_DIR / "attraction.rules"], ["scenario", "--list"],
    ["eval", RULES_DIR / "attraction.rules", "-t", "it2", "-i", "d=300", "-i", "phi=0.2", "--explain"],
    ["eval", CASES_DIR / "hierarchy.rules", "-i", "ir0=3", "-i", "ir1=50", "--explain"],
])
def test_tables_fit_80_columns_and_cut_nothing(args):
    out = run(*args)
    rows = [line for line in out.splitlines() if line[:1] in TABLE_CHARS]
    assert rows, out
    assert all(len(line) <= 80 for line in rows), max(rows, key=len)
    assert "…" not in out


def test_a_wide_rule_table_is_transposed():
    # sensor's table is d (4 terms) x angle (7 terms, long names): as written it needs 95 columns
    out = run("check", RULES_DIR / "avoidance_robust.rules")
    assert "angle \\ d" in out and "diag_right" in out and "front_right" in out
