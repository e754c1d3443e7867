"""docs/tutorial.ipynb run top to bottom in a real kernel (nbclient + ipykernel); its HTML outputs hold the
values worked out here by hand. `TIMEOUT` bounds each cell against a hang; it is not a speed budget."""

from __future__ import annotations

import math
import shutil
from html import unescape

import pytest

from ..conftest import ROOT

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOK = ROOT / "docs" / "tutorial.ipynb"
TIMEOUT = 600


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    """The executed notebook's outputs: per code cell, mime type -> data (unescaped HTML)."""
    folder = tmp_path_factory.mktemp("notebook")
    shutil.copy(NOTEBOOK, folder / NOTEBOOK.name)
    nb = nbformat.read(folder / NOTEBOOK.name, as_version=4)
    nbclient.NotebookClient(nb, timeout=TIMEOUT, kernel_name="python3",
                            resources={"metadata": {"path": str(folder)}}).execute()
    out = []
    for cell in nb.cells:
        if cell.cell_type == "code":
            data = {}
            for o in cell.outputs:
                assert o.output_type != "error", "\n".join(o.get("traceback", []))
                data.update(o.get("data", {}))
            out.append({k: unescape(v) if k == "text/html" else v for k, v in data.items()})
    return out


def _td(value: float) -> str:
    return f"<td>{value:.6g}</td>"


@pytest.mark.xdist_group("notebook")
def test_the_file_checks_clean_and_shows_as_a_document(outputs):
    assert outputs[0]["text/plain"] == "[]"
    assert "<b>fan.rules</b>: 1 controller(s), 0 system(s), 0 error(s)" in outputs[1]["text/html"]


@pytest.mark.xdist_group("notebook")
def test_the_controller_shows_its_terms_rules_and_figure(outputs):
    html = outputs[2]["text/html"]
    assert "hot = gaussian(30, 5) fou sigma [4, 6]" in html and "slow = [15, 25]" in html
    assert "<td>if temp is warm then speed is medium</td>" in html
    assert "<img alt='membership functions of fan' src='data:image/png;base64," in html


@pytest.mark.xdist_group("notebook")
def test_the_evaluation_and_its_explanation(outputs):
    # temp 25: warm = triangle(10, 20, 30)(25) = 0.5, cold 0; hot: gaussian at 1 sigma = exp(-1/2), its FOU
    # between sigma 4 and 6: exp(-25/32) and exp(-25/72).
    hot, hot_lo, hot_hi = math.exp(-0.5), math.exp(-25 / 32), math.exp(-25 / 72)
    explanation = outputs[5]["text/html"]
    for mu in (0.5, hot_lo, hot_hi):
        assert _td(mu) in explanation
    assert "<td>if temp is hot then speed is fast</td>" + _td(hot_lo) + _td(hot_hi) in explanation
    # The interval [y_l, y_r]: centre-of-sets of the intervals [45, 55] (firing 0.5) and [75, 85] (firing
    # in [hot_lo, hot_hi]), KM: y_l takes the upper firing for the left items, y_r for the right ones.
    y_l = (0.5 * 45 + hot_lo * 75) / (0.5 + hot_lo)
    y_r = (0.5 * 55 + hot_hi * 85) / (0.5 + hot_hi)
    assert "<td>speed</td>" + _td(y_l) + _td(y_r) in outputs[4]["text/html"]
    assert "<td>speed</td>" + _td((y_l + y_r) / 2) in outputs[3]["text/html"]


@pytest.mark.xdist_group("notebook")
def test_the_simulation_shows_its_metrics_and_paths(outputs):
    html = outputs[6]["text/html"]
    assert "<b>simulation</b> (T1): 1 robot(s)" in html
    assert "<td>fig13_safe_circle</td><td>0</td><td>done</td>" in html
    assert "<img alt='paths of the robots and targets'" in html
