"""Loading files: `use` across files, cycles, unreadable files, the error classes raised."""

from __future__ import annotations

import pytest

import fuzzyrules
from fuzzyrules import DslSyntaxError, ModelError

SENSOR = """controller sensor {
    input d in [0, 100] mm { near = trapezoid(0, 0, 20, 50)  far = trapezoid(20, 50, 100, 100) }
    output danger in [0, 1] { low = 0.1  high = 0.9 }
    rules { if d is near then danger is high
            if d is far then danger is low }
}
"""

SYSTEM = """use "lib/sensor.rules"
system one {
    input ir in [0, 100] mm
    layer only { s = sensor(d <- ir) }
    output danger <- s.danger
}
"""


def test_use_makes_another_files_controllers_visible(tmp_path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "sensor.rules").write_text(SENSOR)
    (tmp_path / "main.rules").write_text(SYSTEM)
    doc = fuzzyrules.load(tmp_path / "main.rules")
    ev = fuzzyrules.compile(doc)
    # d = 35: near = (50 - 35) / 30 = 0.5, far = (35 - 20) / 30 = 0.5 -> (0.5 * 0.9 + 0.5 * 0.1) / 1 = 0.5
    assert float(ev.evaluate({"ir": 35.0})["danger"]) == pytest.approx(0.5, abs=1e-15)


def test_diagnostics_of_a_used_file_name_that_file(tmp_path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "sensor.rules").write_text(SENSOR.replace("then danger is low", "then danger is lw"))
    (tmp_path / "main.rules").write_text(SYSTEM)
    loaded = fuzzyrules.read(tmp_path / "main.rules")
    errors = [d for d in loaded.diagnostics if d.severity == "error"]
    assert errors and errors[0].span.path.endswith("sensor.rules") and "'lw'" in errors[0].message
    assert str(tmp_path / "lib" / "sensor.rules") in loaded.sources


def test_missing_used_file_is_located_at_the_use(tmp_path):
    (tmp_path / "main.rules").write_text(SYSTEM)
    loaded = fuzzyrules.read(tmp_path / "main.rules")
    first = loaded.diagnostics[0]
    assert "no such file" in first.message and (first.span.line, first.span.column) == (1, 1)


def test_use_cycle_is_an_error(tmp_path):
    (tmp_path / "a.rules").write_text('use "b.rules"\n')
    (tmp_path / "b.rules").write_text('use "a.rules"\n')
    loaded = fuzzyrules.read(tmp_path / "a.rules")
    assert any("'use' cycle" in d.message for d in loaded.diagnostics)


def test_load_raises_the_right_error_class(tmp_path):
    bad_syntax = tmp_path / "s.rules"
    bad_syntax.write_text("controller c {")
    with pytest.raises(DslSyntaxError) as syntax:
        fuzzyrules.load(bad_syntax)
    assert syntax.value.diagnostics[0].span.path == str(bad_syntax)
    bad_model = tmp_path / "m.rules"
    bad_model.write_text("controller c { and prod }")
    with pytest.raises(ModelError) as model:
        fuzzyrules.load(bad_model)
    assert "unknown t-norm 'prod'" in str(model.value)


def test_unreadable_files_are_diagnostics(tmp_path):
    binary = tmp_path / "b.rules"
    binary.write_bytes(b"\xff\xfe\x00controller")
    assert "not UTF-8" in fuzzyrules.read(binary).diagnostics[0].message
    assert "no such file" in fuzzyrules.read(tmp_path / "none.rules").diagnostics[0].message
    assert "cannot read" in fuzzyrules.read(tmp_path).diagnostics[0].message
