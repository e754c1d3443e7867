"""Every term kind the engine evaluates is drawn as what it is; surfaces of T1-only controllers; `plot --all`
over used files, with failures reported and the other figures still written; every shipped and test
`.rules` file through `plot --all`."""

from __future__ import annotations

import math

import numpy as np
import pytest
from typer.testing import CliRunner

import fuzzyrules
from fuzzyrules.errors import CompileError
from fuzzyrules.plot import compute_surface, membership_figure, plot_targets, surface_figure
from fuzzyrules_cli.main import app

from ..conftest import CASES_DIR, RULES_DIR

SUGENO = CASES_DIR / "sugeno.rules"
ATTRACTION = RULES_DIR / "attraction.rules"
runner = CliRunner()


def run(*args):
    result = runner.invoke(app, ["plot", *map(str, args)], env={"NO_COLOR": "1", "COLUMNS": "200"})
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    return result


@pytest.fixture(scope="module")
def sugeno():
    return fuzzyrules.load(SUGENO)


def line(ax, gid):
    (found,) = [a for a in ax.get_lines() if a.get_gid() == gid]
    return found


def value_at(artist, x: float) -> float:
    xs, ys = artist.get_data()
    return float(np.interp(x, xs, ys))


def test_discrete_and_formula_input_terms_are_curves(sugeno):
    ax = membership_figure(sugeno, "sugeno", "service").axes[0]
    poor = line(ax, "nominal:poor")  # discrete (0, 1), (2, 1), (5, 0)
    assert value_at(poor, 1.0) == pytest.approx(1.0) and value_at(poor, 3.5) == pytest.approx(0.5)
    assert value_at(poor, 7.0) == pytest.approx(0.0)
    good = line(ax, "nominal:good")  # exp(-((x - 5)^2) / 4)
    assert value_at(good, 5.0) == pytest.approx(1.0)
    assert value_at(good, 7.0) == pytest.approx(math.exp(-1.0), abs=1e-4)


def test_linear_and_formula_consequents_are_a_table_and_constants_stems(sugeno):
    fig = membership_figure(sugeno, "sugeno", "tip")
    curves, table_ax = fig.axes
    assert [a.get_gid() for a in curves.get_lines() if a.get_gid()] == ["stem:cheap", "nominal:cheap"]
    (table,) = [a for a in table_ax.get_children() if a.get_gid() == "expressions"]
    cells = {(r, c): cell.get_text().get_text() for (r, c), cell in table.get_celld().items()}
    assert [cells[(1, c)] for c in range(3)] == ["average", "linear", "tip = 5 + service + 0.5 food"]
    assert [cells[(2, c)] for c in range(3)] == ["generous", "formula", "tip = 15 + service + food / 2"]


def test_formula_and_discrete_output_terms_under_the_centroid_are_curves(sugeno):
    ax = membership_figure(sugeno, "mamdani", "valve").axes[0]
    assert value_at(line(ax, "nominal:open"), 30.0) == pytest.approx(0.3)  # x / 100
    assert value_at(line(ax, "nominal:shut"), 35.0) == pytest.approx(0.5)  # (20, 1) to (50, 0)


def test_a_t1_only_controller_gets_a_t1_surface(sugeno):
    s = compute_surface(sugeno, "sugeno", "tip", resolution=3)
    assert s.kinds == ("t1",) and s.it2 is None and s.diff is None
    # at service = food = 0: poor = rancid = 1 (cheap = 5), good = exp(-25/4) (average = 5 + 0 + 0),
    # the rest 0; highest(rules: 2) keeps those two: (1 * 5 + g * 5) / (1 + g) = 5
    assert s.t1[0, 0] == pytest.approx(5.0, abs=1e-12)
    fig = surface_figure(sugeno, "sugeno", "tip", resolution=3)
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    assert titles == ["T1 tip"] and "IT2 does not apply" in fig.get_suptitle()
    with pytest.raises(CompileError, match="interval type-2"):
        compute_surface(sugeno, "sugeno", "tip", resolution=3, kinds=("it2",))


@pytest.mark.parametrize("kinds, titles", [
    (("t1",), ["T1 VR"]), (("it2",), ["IT2 VR (fou_scale = 1)"]), (None, ["T1 VR", "IT2 VR (fou_scale = 1)",
                                                                             "IT2 − T1 (VR)"])])
def test_surface_kinds(kinds, titles):
    doc = fuzzyrules.load(ATTRACTION)
    fig = surface_figure(doc, "attraction", "VR", resolution=3, kinds=kinds)
    assert [ax.get_title() for ax in fig.axes if ax.get_title()] == titles
    one = surface_figure(doc, "attraction", "VR", resolution=3, kinds=kinds, inputs=["d"])
    assert [ax.get_title() for ax in one.axes] == titles


def test_cli_type_option(tmp_path):
    result = run(ATTRACTION, "--surface", "VR", "--type", "t1", "--resolution", "3", "--out", tmp_path / "a.png")
    assert result.exit_code == 0, result.output
    result = run(SUGENO, "-c", "sugeno", "--surface", "tip", "--type", "it2", "--resolution", "3", "--out",
                 tmp_path / "b.png")
    assert result.exit_code == 1 and "interval type-2 evaluation does not support" in result.output
    assert not (tmp_path / "b.png").exists()


def test_all_covers_used_files(tmp_path):
    (tmp_path / "hierarchy.rules").write_text((CASES_DIR / "hierarchy.rules").read_text())
    (tmp_path / "main.rules").write_text('use "hierarchy.rules"\n' + """controller own {
        input x in [0, 1] { lo = triangle(0, 0, 1)  hi = triangle(0, 1, 1) }
        output y in [0, 1] { a = 0  b = 1 }
        rules { if x is lo then y is a
                if x is hi then y is b }
    }
    """)
    doc = fuzzyrules.load(tmp_path / "main.rules")
    assert [(t.entity, t.name) for t in plot_targets(doc) if t.kind == "surface"] == [
        ("own", "y"), ("sensor", "danger"), ("combine", "turn"), ("pair", "turn")]
    result = run(tmp_path / "main.rules", "--all", "--resolution", "3", "--out", tmp_path / "out")
    assert result.exit_code == 0, result.output
    assert "main-pair-turn-surface.png" in {p.name for p in (tmp_path / "out").iterdir()}


def test_all_reports_a_failing_figure_and_writes_the_others(tmp_path):
    # fou_scale 7 breaks the footprints of d and phi (and so both surfaces); the crisp outputs still draw
    result = run(ATTRACTION, "--all", "--fou-scale", "7", "--resolution", "3", "--out", tmp_path)
    assert result.exit_code == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["attraction-attraction-VL.png",
                                                            "attraction-attraction-VR.png"]
    assert "breaks the footprint of term 'VS' of 'd'" in result.output
    assert "4 of 6 figure(s) failed" in result.output


GOOD_FILES = sorted([*RULES_DIR.glob("*.rules"), *CASES_DIR.glob("*.rules")])
ERROR_FILES = sorted((CASES_DIR / "errors").glob("*.rules"))


@pytest.mark.parametrize("path", GOOD_FILES, ids=lambda p: p.name)
def test_every_shipped_and_test_file_plots(path, tmp_path):
    result = run(path, "--all", "--resolution", "3", "--out", tmp_path)
    assert result.exit_code == 0, result.output
    doc = fuzzyrules.load(path)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(t.filename(path.stem) for t in plot_targets(doc))


def test_every_error_case_fails_cleanly(tmp_path):
    for path in ERROR_FILES:
        loaded = fuzzyrules.read(path)
        if loaded.ok:
            continue
        result = run(path, "--all", "--resolution", "3", "--out", tmp_path)
        assert result.exit_code == 1 and "error:" in result.output, (path, result.output)
        assert "internal error" not in result.output and "Traceback" not in result.output, path


@pytest.mark.parametrize("path", [p for p in ERROR_FILES if fuzzyrules.read(p).ok], ids=lambda p: p.name)
def test_every_warning_case_draws_or_reports(path):
    # the figures are built, not rasterised (the CLI path is tested on the files above): cheap on 2 cores
    from fuzzyrules.plot import render

    doc = fuzzyrules.load(path)
    for target in plot_targets(doc):
        try:
            render(doc, target, resolution=3)
        except fuzzyrules.FuzzyRulesError as e:  # a located diagnostic, e.g. no rule fires on the grid
            assert e.diagnostics


# Conformance engines with the term kinds of other tools (imported as `fuzzy import` does): the figures of
# discrete, function, linear and constant terms, and of Tsukamoto and hybrid engines. The whole conformance
# folder (82 engines) plots too, but takes minutes on 2 cores: these cover its term kinds.
IMPORTED = ["terms/discrete.fll", "terms/function.fll", "terms/linear.fll", "tsukamoto/tsukamoto.fll",
            "hybrid/tipper.fll"]


@pytest.mark.parametrize("name", IMPORTED)
def test_imported_engines_plot(name, tmp_path):
    from fuzzyrules.interop.convert import import_text

    from ..conftest import require_conformance

    source = require_conformance() / "pyfuzzylite" / name
    imported = import_text(source.read_text(), str(source))
    assert imported.document is not None, imported.diagnostics
    rules = tmp_path / f"{source.stem}.rules"
    rules.write_text(imported.text)
    result = run(rules, "--all", "--resolution", "3", "--out", tmp_path / "out")
    assert result.exit_code == 0, result.output
    assert len(list((tmp_path / "out").iterdir())) == len(plot_targets(fuzzyrules.load(rules)))
