"""`fuzzyrules.plot` figures (axes, titles, artists, data) and the `fuzzy plot` command."""

from __future__ import annotations

import struct

import numpy as np
import pytest
import typer
from matplotlib.collections import PolyCollection, QuadMesh
from matplotlib.figure import Figure
from typer.testing import CliRunner

import fuzzyrules
from fuzzyrules.model.footprint import consequent_interval, interval_pair
from fuzzyrules.errors import CompileError, EvaluationError
from fuzzyrules.plot import (
    PlotTarget, compute_surface, membership_figure, plot_targets, surface_figure, to_png,
)
from fuzzyrules_cli import plot

from ..conftest import CASES_DIR, RULES_DIR

ATTRACTION = RULES_DIR / "attraction.rules"
TIPPER = CASES_DIR / "tipper.rules"
HIERARCHY = CASES_DIR / "hierarchy.rules"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

# Every shape and FOU kind, a Mamdani output with a footprint, three inputs.
EXOTIC = """controller exotic {
    defuzzify centroid(resolution: 100)
    input x in [-2, 8] {
        lo = zshape(0, 2)
        mid = gaussian(3, 1) fou mean [2.5, 3.5]
        hi = sshape(4, 6) fou lower scale 0.8 lag 0.2
    }
    input y in [0, 10] mm {
        a = trapezoid(0, 0, 3, 6) fou lower trapezoid(0, 0, 2, 5, height: 0.8) upper trapezoid(0, 0, 4, 7)
        b = sigmoid(5, 2)
        c = bell(8, 1, 2)
        d = gaussian(1.5, 0.5) fou sigma [0.4, 0.6]
        g = gaussian2(1, 0.5, 2, 0.5)
        e = pishape(6, 7, 8, 9)
        f = rectangle(9, 10)
    }
    input z in [0, 1] { any = trapezoid(0, 0, 1, 1) }
    output out in [0, 100] % {
        small = triangle(0, 20, 50) fou width x[0.7, 1.3]
        big = triangle(50, 80, 100)
    }
    rules {
        if x is lo and y is a then out is small
        if x is mid and z is any then out is big
        if x is hi or y is b then out is big
        if y is c or y is d or y is e or y is f or y is g then out is small
    }
}
"""

# No rule fires for 4 <= x <= 6, and the file keeps the default `error` policy.
GAP = """controller gap {
    input x in [0, 10] { a = triangle(0, 0, 4)  b = triangle(6, 10, 10) }
    input y in [0, 10] { c = trapezoid(0, 0, 10, 10) }
    output o in [0, 1] { lo = 0  hi = 1 }
    rules {
        if x is a and y is c then o is lo
        if x is b and y is c then o is hi
    }
}
"""


@pytest.fixture(scope="module")
def attraction():
    return fuzzyrules.load(ATTRACTION)


def by_gid(ax, prefix: str) -> list:
    return [a for a in ax.get_children() if (a.get_gid() or "").startswith(prefix)]


def png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == PNG_MAGIC
    return struct.unpack(">II", data[16:24])


# ---------------------------------------------------------------- membership figures


def test_membership_figure_of_triangles_with_width_footprints(attraction):
    fig = membership_figure(attraction, "attraction", "d")
    assert isinstance(fig, Figure)
    assert tuple(fig.get_size_inches()) == (8.0, 4.5) and fig.dpi == 120
    (ax,) = fig.axes
    assert ax.get_xlabel() == "d [mm]" and ax.get_ylabel() == "membership"
    assert "attraction" in ax.get_title() and "input d" in ax.get_title() and "fou_scale = 1" in ax.get_title()
    assert ax.get_xlim() == (0.0, 700.0)
    fous = by_gid(ax, "fou:")
    assert len(fous) == 5 and all(isinstance(f, PolyCollection) for f in fous)
    assert len(by_gid(ax, "nominal:")) == 5
    assert sorted(t.get_text() for t in by_gid(ax, "label:")) == sorted(["VS", "S", "M", "L", "VL"])
    # the outlines are the lower / upper MFs of interval_pair
    term = attraction.controllers[0].variable("d").term("M")
    (lower,) = by_gid(ax, "lower:M")
    (upper,) = by_gid(ax, "upper:M")
    x = lower.get_xdata()
    pair = interval_pair(term, 1.0)
    np.testing.assert_allclose(lower.get_ydata(), pair.lower(x))
    np.testing.assert_allclose(upper.get_ydata(), pair.upper(x))
    assert {175.0, 350.0, 525.0} <= set(x)  # breakpoints are sampled exactly: sharp peaks
    # the legend sits outside the axes, right of them
    legend = ax.get_legend()
    assert [t.get_text() for t in legend.get_texts()] == ["nominal MF (T1)", "FOU (IT2)", "lower / upper MF"]


def test_membership_figure_labels_terms_at_their_peaks(attraction):
    fig = membership_figure(attraction, None, "phi")
    (ax,) = fig.axes
    assert len(by_gid(ax, "fou:")) == 7
    (z,) = by_gid(ax, "label:Z")
    assert z.xy[0] == pytest.approx(0.0, abs=1e-9) and z.xy[1] > 1.0
    (nl,) = by_gid(ax, "label:NL")
    assert nl.get_ha() == "left"  # the edge label stays inside the axes


def test_fou_scale_widens_and_zero_removes_the_footprints(attraction):
    wide = membership_figure(attraction, "attraction", "phi", fou_scale=2.0).axes[0]
    term = attraction.controllers[0].variable("phi").term("PS")
    (upper,) = by_gid(wide, "upper:PS")
    np.testing.assert_allclose(upper.get_ydata(), interval_pair(term, 2.0).upper(upper.get_xdata()))
    flat = membership_figure(attraction, "attraction", "phi", fou_scale=0.0).axes[0]
    assert by_gid(flat, "fou:") == [] and len(by_gid(flat, "nominal:")) == 7
    assert "IT2 = T1" in flat.get_title()


def test_crisp_output_terms_are_stems_with_interval_bands(attraction):
    (ax,) = membership_figure(attraction, "attraction", "VR").axes
    assert ax.get_xlabel() == "VR [mm/s]" and "output VR" in ax.get_title()
    stems = by_gid(ax, "stem:")
    assert len(stems) == 6
    term = attraction.controllers[0].variable("VR").term("NS")
    (stem,) = by_gid(ax, "stem:NS")
    assert list(stem.get_xdata()) == [-20.0, -20.0] and list(stem.get_ydata()) == [0.0, 1.0]
    bands = by_gid(ax, "fou:")
    assert len(bands) == 6
    (band,) = by_gid(ax, "fou:NS")
    xs = band.get_paths()[0].vertices[:, 0]
    assert (xs.min(), xs.max()) == pytest.approx(consequent_interval(term, 1.0))


def test_t1_only_variables_have_no_footprint():
    doc = fuzzyrules.load(TIPPER)
    (ax,) = membership_figure(doc, None, "service").axes
    assert by_gid(ax, "fou:") == [] and len(by_gid(ax, "nominal:")) == 3
    assert "T1 only" in ax.get_title() and ax.get_xlabel() == "service"
    (ax,) = membership_figure(doc, None, "tip").axes
    assert ax.get_xlabel() == "tip [%]" and len(by_gid(ax, "nominal:")) == 3


def test_every_shape_and_footprint_kind():
    doc = fuzzyrules.loads(EXOTIC)
    counts = {"x": 2, "y": 2, "z": 0, "out": 1}
    for name, fous in counts.items():
        (ax,) = membership_figure(doc, "exotic", name).axes
        assert len(by_gid(ax, "fou:")) == fous, name
        assert len(by_gid(ax, "label:")) == len(doc.controllers[0].variable(name).terms)
        for line in by_gid(ax, "nominal:") + by_gid(ax, "lower:") + by_gid(ax, "upper:"):
            assert np.isfinite(line.get_ydata()).all()
    (ax,) = membership_figure(doc, "exotic", "x").axes
    lo, hi = ax.get_xlim()
    assert np.isfinite([lo, hi]).all() and lo < 0 and hi > 6
    assert png_size(to_png(ax.figure)) == (960, 540)


# ---------------------------------------------------------------- surfaces


def _grid_eval(doc, name, output, res, kind, **fixed):
    ev = fuzzyrules.compile(doc, name, kind)
    c = doc.find(name)
    a, b = c.inputs[0], c.inputs[1]
    x, y = np.meshgrid(np.linspace(a.lo, a.hi, res), np.linspace(b.lo, b.hi, res))
    return ev.evaluate({a.name: x, b.name: y, **fixed})[output]


def test_surface_has_t1_it2_and_difference_panels(attraction):
    fig = surface_figure(attraction, "attraction", "VR", resolution=21)
    assert tuple(fig.get_size_inches()) == (15.0, 4.5)
    assert len(fig.axes) == 5  # three panels, two colorbars
    panels = fig.axes[:3]
    assert [ax.get_xlabel() for ax in panels] == ["d [mm]"] * 3
    assert [ax.get_ylabel() for ax in panels] == ["phi [rad]"] * 3
    assert panels[0].get_title() == "T1 VR" and panels[1].get_title().startswith("IT2 VR")
    assert "IT2 − T1" in panels[2].get_title()
    suptitle = fig.get_suptitle()
    assert "attraction" in suptitle and "VR" in suptitle and "fou_scale = 1" in suptitle
    meshes = [next(c for c in ax.collections if isinstance(c, QuadMesh)) for ax in panels]
    t1, it2, diff = (np.asarray(m.get_array()) for m in meshes)
    expected_t1 = _grid_eval(attraction, "attraction", "VR", 21, "t1")
    expected_it2 = _grid_eval(attraction, "attraction", "VR", 21, "it2")
    np.testing.assert_array_equal(t1, expected_t1)
    np.testing.assert_array_equal(it2, expected_it2)
    np.testing.assert_array_equal(diff, expected_it2 - expected_t1)
    assert np.abs(diff).max() > 0.1  # the footprints do change the surface
    # one colour scale for T1 and IT2, a diverging one centred at 0 for the difference
    assert meshes[0].norm is meshes[1].norm
    assert meshes[0].norm.vmin == pytest.approx(min(t1.min(), it2.min()))
    assert meshes[0].norm.vmax == pytest.approx(max(t1.max(), it2.max()))
    assert meshes[2].norm.vmin == -meshes[2].norm.vmax == pytest.approx(-np.abs(diff).max())
    assert meshes[2].cmap.name.startswith("RdBu")
    assert png_size(to_png(fig)) == (1800, 540)


def test_surface_over_named_inputs_with_fixed_values():
    doc = fuzzyrules.loads(EXOTIC)
    s = compute_surface(doc, "exotic", "out", inputs=("y", "z"), fix={"x": 1.0}, resolution=5)
    assert [v.name for v in s.axes] == ["y", "z"] and s.fixed == {"x": 1.0}
    ev = fuzzyrules.compile(doc, "exotic", "it2")
    y, z = np.meshgrid(np.linspace(0, 10, 5), np.linspace(0, 1, 5))
    np.testing.assert_array_equal(s.it2, ev.evaluate({"x": 1.0, "y": y, "z": z})["out"])
    # defaults: the first two inputs, the others at the middle of their universe
    s = compute_surface(doc, "exotic", "out", resolution=5)
    assert [v.name for v in s.axes] == ["x", "y"] and s.fixed == {"z": 0.5}
    assert np.isfinite(s.grid[0]).all()  # x's universe is unbounded: the terms' extent is drawn


def test_surface_of_one_input_is_line_plots_with_the_interval_band(attraction):
    fig = surface_figure(attraction, "attraction", "VR", inputs=["d"], fix={"phi": 0.3}, resolution=31)
    assert len(fig.axes) == 3
    t1_line = fig.axes[0].lines[0]
    x = t1_line.get_xdata()
    ev1, ev2 = fuzzyrules.compile(attraction, "attraction", "t1"), fuzzyrules.compile(attraction, "attraction", "it2")
    np.testing.assert_array_equal(t1_line.get_ydata(), ev1.evaluate({"d": x, "phi": 0.3})["VR"])
    bands = [c for c in fig.axes[1].collections if isinstance(c, PolyCollection)]
    assert len(bands) == 1
    lo, hi = ev2.evaluate_interval({"d": x, "phi": 0.3})["VR"]
    ys = bands[0].get_paths()[0].vertices[:, 1]
    assert ys.min() == pytest.approx(lo.min()) and ys.max() == pytest.approx(hi.max())
    diff = fig.axes[2].lines[-1].get_ydata()
    np.testing.assert_array_equal(diff, ev2.evaluate({"d": x, "phi": 0.3})["VR"] - t1_line.get_ydata())
    assert "phi = 0.3" in fig.get_suptitle()


def test_t1_only_and_system_surfaces_still_draw_the_it2_panel():
    doc = fuzzyrules.load(HIERARCHY)
    fig = surface_figure(doc, "pair", "turn", resolution=11)
    assert len(fig.axes) == 5 and "system pair" in fig.get_suptitle() and "IT2 = T1" in fig.get_suptitle()
    t1, it2, diff = (np.asarray(next(c for c in ax.collections if isinstance(c, QuadMesh)).get_array())
                     for ax in fig.axes[:3])
    np.testing.assert_array_equal(t1, it2)
    assert not diff.any()
    assert [ax.get_xlabel() for ax in fig.axes[:3]] == ["ir0 [mm]"] * 3
    one = surface_figure(doc, "sensor", "danger", resolution=11)  # one input: line plots
    assert len(one.axes) == 3


def test_points_where_no_rule_fires_are_blank_not_an_error():
    doc = fuzzyrules.loads(GAP)
    s = compute_surface(doc, "gap", "o", resolution=11)
    x = s.grid[0]
    gap = (x >= 4) & (x <= 6)
    assert np.isnan(s.t1[:, gap]).all() and np.isfinite(s.t1[:, ~gap]).all()
    assert "no rule fires" in " ".join(s.notes)
    with pytest.raises(EvaluationError, match="no rule of controller 'gap' fires"):
        compute_surface(doc, "gap", "o", inputs=["y"], fix={"x": 5.0}, resolution=5)


# ---------------------------------------------------------------- names and options


@pytest.mark.parametrize("call, needle", [
    (lambda d: membership_figure(d, "atraction", "d"), "did you mean 'attraction'"),
    (lambda d: membership_figure(d, "attraction", "ph"), "did you mean 'phi'"),
    (lambda d: surface_figure(d, "attraction", "VLL"), "did you mean 'VL'"),
    (lambda d: surface_figure(d, None, "VR", inputs=["d", "ph"]), "did you mean 'phi'"),
    (lambda d: surface_figure(d, None, "VR", inputs=["d"], fix={"phii": 0}), "did you mean 'phi'"),
])
def test_unknown_names_suggest_the_closest(attraction, call, needle):
    with pytest.raises(CompileError) as info:
        call(attraction)
    assert needle in info.value.diagnostics[0].hint


@pytest.mark.parametrize("kwargs, needle", [
    ({"fix": {"phi": 3.0}, "inputs": ["d"]}, "outside its universe"),
    ({"fix": {"d": 3.0}}, "plotted along an axis"),
    ({"inputs": ["d", "d"]}, "must differ"),
    ({"resolution": 1}, "resolution"),
    ({"fou_scale": 7.0}, "breaks the footprint"),
])
def test_bad_surface_options(attraction, kwargs, needle):
    with pytest.raises(CompileError, match=needle):
        surface_figure(attraction, "attraction", "VR", **kwargs)


def test_a_system_has_no_membership_functions_and_defaults_resolve():
    doc = fuzzyrules.load(HIERARCHY)
    with pytest.raises(CompileError, match="'pair' is a system") as info:
        membership_figure(doc, "pair", "d")
    assert "sensor, combine" in info.value.diagnostics[0].hint
    assert membership_figure(doc, None, "d").axes[0].get_title().startswith("sensor:")  # the one defining d
    with pytest.raises(CompileError, match="several"):
        membership_figure(doc, None, "nowhere")
    targets = plot_targets(doc)
    assert PlotTarget("surface", "pair", "turn") in targets and PlotTarget("variable", "combine", "b") in targets
    assert PlotTarget("variable", "sensor", "d").filename("hierarchy") == "hierarchy-sensor-d.png"
    assert PlotTarget("surface", "pair", "turn").filename("h") == "h-pair-turn-surface.png"


# ---------------------------------------------------------------- the command


def make_app() -> typer.Typer:
    app = typer.Typer()

    @app.callback()
    def main() -> None:
        """Test app."""

    plot.register(app)
    return app


runner = CliRunner()
APP = make_app()


def run(*args):
    result = runner.invoke(APP, ["plot", *map(str, args)], env={"NO_COLOR": "1", "COLUMNS": "200"})
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result


def test_cli_variable_png(tmp_path):
    result = run(ATTRACTION, "--variable", "d", "--variable", "phi", "--out", tmp_path)
    assert result.exit_code == 0, result.output
    for name in ("d", "phi"):
        path = tmp_path / f"attraction-attraction-{name}.png"
        assert f"wrote {path}" in result.output
        assert png_size(path.read_bytes()) == (960, 540)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary file left behind


def test_cli_surface_to_a_png_path(tmp_path):
    out = tmp_path / "sub" / "vr.png"
    result = run(ATTRACTION, "--surface", "VR", "--resolution", "11", "--fou-scale", "0.5", "--out", out)
    assert result.exit_code == 0, result.output
    assert png_size(out.read_bytes()) == (1800, 540)
    result = run(TIPPER, "--surface", "tip", "--inputs", "food", "--fix", "service=2", "--resolution", "11",
                 "--out", tmp_path / "tip.png")
    assert result.exit_code == 0, result.output
    assert png_size((tmp_path / "tip.png").read_bytes()) == (1800, 540)


def test_cli_all(tmp_path):
    result = run(HIERARCHY, "--all", "--resolution", "5", "--out", tmp_path)
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([
        "hierarchy-sensor-d.png", "hierarchy-sensor-danger.png", "hierarchy-sensor-danger-surface.png",
        "hierarchy-combine-a.png", "hierarchy-combine-b.png", "hierarchy-combine-turn.png",
        "hierarchy-combine-turn-surface.png", "hierarchy-pair-turn-surface.png"])
    assert all((tmp_path / p).read_bytes()[:8] == PNG_MAGIC for p in tmp_path.iterdir())


def test_cli_default_out_is_the_current_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = run(ATTRACTION, "--variable", "VL")
    assert result.exit_code == 0, result.output
    assert (tmp_path / "attraction-attraction-VL.png").read_bytes()[:8] == PNG_MAGIC


@pytest.mark.parametrize("args, code, needle", [
    (["--variable", "dd"], 1, "did you mean 'd'?"),
    (["--controller", "atraction", "--variable", "d"], 1, "did you mean 'attraction'?"),
    (["--surface", "VLL"], 1, "did you mean 'VL'?"),
    (["--surface", "VR", "--inputs", "d,ph"], 1, "did you mean 'phi'?"),
    (["--surface", "VR", "--fou-scale", "7"], 1, "breaks the footprint"),
    (["--surface", "VR", "--fix", "phi"], 2, "expected NAME=NUMBER"),
    (["--surface", "VR", "--fix", "phi=abc"], 2, "expected NAME=NUMBER"),
    (["--surface", "VR", "--inputs", "d,phi,x"], 2, "one or two input names"),
    (["--variable", "d", "--surface", "VR"], 2, "exactly one of"),
    ([], 2, "exactly one of"),
    (["--variable", "d", "--fix", "phi=0"], 2, "--surface only"),
    (["--variable", "d", "--variable", "phi", "--out", "one.png"], 2, "give a folder"),
    (["--surface", "VR", "--resolution", "1"], 2, "resolution"),
    (["--surface", "VR", "--fou-scale", "-1"], 2, "fou-scale"),
])
def test_cli_errors(tmp_path, args, code, needle):
    result = run(ATTRACTION, *args) if "one.png" not in args else run(
        ATTRACTION, *[str(tmp_path / a) if a == "one.png" else a for a in args])
    assert result.exit_code == code, result.output
    assert needle in result.output
    assert "Traceback" not in result.output
    assert list(tmp_path.iterdir()) == []


def test_cli_missing_file_and_unwritable_output(tmp_path):
    result = run(tmp_path / "nope.rules", "--all")
    assert result.exit_code == 1 and "no such file" in result.output
    blocker = tmp_path / "file"
    blocker.write_text("")
    result = run(ATTRACTION, "--variable", "d", "--out", blocker / "x")
    assert result.exit_code == 1 and "cannot write" in result.output


def test_the_library_never_touches_pyplot_or_selects_a_backend():
    import subprocess
    import sys

    code = ("import sys, fuzzyrules, fuzzyrules.plot as p; d = fuzzyrules.load(sys.argv[1]); "
            "p.to_png(p.membership_figure(d, None, 'd')); p.to_png(p.surface_figure(d, None, 'VR', resolution=5)); "
            "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'")
    done = subprocess.run([sys.executable, "-c", code, str(ATTRACTION)], capture_output=True, text=True, timeout=600)  # a hang guard
    assert done.returncode == 0, done.stderr
    assert done.stdout == ""  # never prints
