"""`fuzzy fmt`: print, --write (atomic), --check (the CI check of shipped files), diagnostics, exit codes."""

from __future__ import annotations

from typer.testing import CliRunner

from fuzzyrules.dsl.format import format_text
from fuzzyrules_cli.main import app

from ..conftest import RULES_DIR

runner = CliRunner()
SHIPPED = [str(p) for p in sorted(RULES_DIR.glob("*.rules"))]
MESSY = ("controller c{input x in[0,1]{A=triangle(0,0,1)}  # x\noutput y in [0,1] {B=1}\n"
         "rules{if x is A then y is B}}\n")
BAD = "controller c {\n  rules { if a is b c is d }\n}\n"


def run(*args):
    return runner.invoke(app, list(args), env={"NO_COLOR": "1", "COLUMNS": "120"})


def test_shipped_files_are_formatted():
    """The CI check: every shipped .rules file is in the canonical layout."""
    result = run("fmt", "--check", *SHIPPED)
    assert result.exit_code == 0, result.output
    assert result.stdout == ""


def test_one_file_is_printed_and_left_alone(tmp_path):
    path = tmp_path / "c.rules"
    path.write_text(MESSY)
    result = run("fmt", str(path))
    assert result.exit_code == 0, result.output
    assert result.stdout == format_text(MESSY)
    assert "        A = triangle(0, 0, 1)\n    }  # x\n" in result.stdout
    assert path.read_text() == MESSY


def test_check_lists_unformatted_files_and_writes_nothing(tmp_path):
    messy, tidy = tmp_path / "messy.rules", tmp_path / "tidy.rules"
    messy.write_text(MESSY)
    tidy.write_text(format_text(MESSY))
    result = run("fmt", "--check", str(messy), str(tidy))
    assert result.exit_code == 1, result.output
    assert result.stdout.splitlines() == [str(messy)]
    assert messy.read_text() == MESSY


def test_write_rewrites_changed_files_in_place(tmp_path):
    messy, tidy = tmp_path / "messy.rules", tmp_path / "tidy.rules"
    messy.write_text(MESSY)
    tidy.write_text(format_text(MESSY))
    result = run("fmt", "--write", str(messy), str(tidy))
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines() == [f"reformatted {messy}"]
    assert messy.read_text() == format_text(MESSY)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["messy.rules", "tidy.rules"]  # no temporary left
    assert run("fmt", "--check", str(messy), str(tidy)).exit_code == 0


def test_a_syntax_error_gives_located_diagnostics_and_exit_1(tmp_path):
    bad, good = tmp_path / "bad.rules", tmp_path / "good.rules"
    bad.write_text(BAD)
    good.write_text(MESSY)
    result = run("fmt", "-w", str(bad), str(good))
    assert result.exit_code == 1, result.output
    assert f"{bad}:2:21: error: syntax error: a rule needs 'then'" in result.stderr
    assert "Traceback" not in result.output
    assert bad.read_text() == BAD
    assert good.read_text() == format_text(MESSY)  # the other files are still formatted


def test_a_missing_file_is_a_diagnostic(tmp_path):
    result = run("fmt", "--check", str(tmp_path / "none.rules"))
    assert result.exit_code == 1
    assert "no such file" in result.stderr


def test_usage_errors_exit_2(tmp_path):
    path = tmp_path / "c.rules"
    path.write_text(MESSY)
    assert run("fmt", str(path), str(path)).exit_code == 2  # several files: --write or --check
    assert run("fmt", "--write", "--check", str(path)).exit_code == 2
    assert path.read_text() == MESSY
