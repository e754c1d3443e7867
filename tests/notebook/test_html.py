"""The notebook views: the values they are given show in their tables, text is escaped, figures embed."""

from __future__ import annotations

import base64
import io
import re
from html import unescape

import numpy as np

import fuzzyrules
import fuzzyrules.notebook
from fuzzyrules.compile.controller import Explanation, OutputTrace
from fuzzyrules.notebook import figures
from fuzzyrules.compile.outputs import Outputs
from fuzzyrules.notebook import view
from fuzzyrules.sim.result import DONE, SimResult
from tests.editor.test_service import TEXT


def cells(html: str) -> list[str]:
    """The text of every table cell, unescaped."""
    return [unescape(c) for c in re.findall(r"<td>(.*?)</td>", html)]


def png_size(html: str) -> tuple[int, int]:
    """The (width, height) of the first embedded PNG, read from its header."""
    data = base64.b64decode(re.search(r"base64,([^']+)'", html).group(1))
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_outputs_stay_a_dict_and_show_values_batches_and_intervals():
    one = Outputs({"speed": np.array(42.5)})
    assert one == {"speed": 42.5} and isinstance(one, dict)
    assert cells(view(one)) == ["speed", "42.5"]
    batch = Outputs({"y": np.arange(12.0).reshape(3, 4)})
    assert cells(view(batch))[1] == "shape (3, 4): 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, ..."
    interval = Outputs({"y": (np.array(1.0), np.array(2.0))})
    assert cells(view(interval)) == ["y", "1", "2"]


def test_evaluate_returns_outputs():
    ev = fuzzyrules.compile(fuzzyrules.loads(TEXT), None, "t1")
    out = ev.evaluate({"temp": 10.0})  # cold fires 1, hot exp(-20^2 / (2 * 5^2)): centre of sets of 20 and 80
    w = np.exp(-8.0)
    assert isinstance(out, Outputs) and cells(view(out)) == ["speed", f"{(20 + 80 * w) / (1 + w):.6g}"]


def test_a_document_lists_its_entities_and_its_errors_escaped():
    doc = fuzzyrules.read_text(TEXT.replace("temp is cold", "temp is cld"), "<b>fan</b>.rules").document
    html = view(doc)
    assert "&lt;b&gt;fan&lt;/b&gt;.rules" in html and "<b>fan</b>" not in html
    assert "1 error(s)" in html and "did you mean &#x27;cold&#x27;?" in html
    assert ["controller", "fan", "temp", "speed", "2"] == cells(html)[-5:]


def test_a_controller_shows_terms_rules_and_its_membership_functions():
    c = fuzzyrules.loads(TEXT).controllers[0]
    html = view(c)
    assert "cold = triangle(0, 10, 20); hot = gaussian(30, 5)" in cells(html)
    assert "if temp is hot then speed is fast" in cells(html) and "[0, 40] degC" in cells(html)
    width, height = png_size(html)
    assert width > 300 and height > 300  # two panels of 2.2 in at 80 dpi, stacked


def test_a_figure_that_fails_is_a_stated_line_not_an_error(monkeypatch):
    def boom(controller):
        raise RuntimeError("cannot draw this\nsecond line")

    monkeypatch.setattr(figures, "memberships", boom)
    html = view(fuzzyrules.loads(TEXT).controllers[0])
    assert "<i>no figure: RuntimeError: cannot draw this</i>" in html and "<td>fan</td>" not in html
    assert "if temp is cold then speed is slow" in cells(html)


def test_a_system_shows_its_wiring(tmp_path):
    from tests.editor.test_service import PAIR, SENSOR

    (tmp_path / "sensor.rules").write_text(SENSOR)
    doc = fuzzyrules.read_text(PAIR, str(tmp_path / "pair.rules")).document
    html = view(doc.systems[0])
    assert ["decision", "c", "both", "a <- s.danger, b <- ir"] == cells(html)[6:10]
    assert cells(html)[-2:] == ["turn", "c.turn"]


def test_an_explanation_shows_memberships_firings_and_outputs():
    e = Explanation("fan", "it2", {"temp": 12.0}, {"temp": {"cold": (0.7, 0.8), "hot": (0.0, 0.1)}},
                    ((0, "if temp is cold then speed is slow", 0.7, 0.8),),
                    {"speed": OutputTrace(20.0, 30.0, 25.0, (), 1, 1, True)})
    got = cells(view(e))
    assert got[:2] == ["temp", "12"]
    assert got[2:10] == ["temp", "cold", "0.7", "0.8", "temp", "hot", "0", "0.1"]
    assert got[10:14] == ["1", "if temp is cold then speed is slow", "0.7", "0.8"]
    assert got[14:] == ["speed", "25", "20", "30", "yes"]


def test_a_simulation_shows_metrics_per_robot_and_the_paths():
    t = np.array([0.0, 0.1, 0.2])
    pose = np.zeros((3, 1, 3))
    pose[:, 0, 0] = [0.0, 10.0, 20.0]
    result = SimResult(t=t, pose=pose, wheels=np.zeros((3, 1, 2)), mode=np.zeros((3, 1), int),
                       target=np.zeros((3, 1, 3)), sensors=np.zeros((3, 1, 8)), active=np.ones((3, 1), bool),
                       outcome=np.array([DONE]), metrics=[{"outcome": "done", "path_total": 20.0, "min_clearance": 65.0}],
                       names=("line",), seeds=np.array([7]), kind="t1")
    html = view(result)
    assert "1 robot(s), 3 tick(s)" in html
    assert cells(html) == ["line", "7", "done", "20", "65"]
    assert min(png_size(html)) > 200


def test_importing_the_views_does_not_import_matplotlib():
    import subprocess
    import sys

    code = "import sys, fuzzyrules.notebook, fuzzyrules.notebook.html; print('matplotlib' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True, text=True).stdout.strip() == "False"


class _Formatter:
    """IPython's HTML formatter as far as `register` uses it: deferred types by (module, name)."""

    def __init__(self):
        self.deferred = {}

    def for_type_by_name(self, module, name, function):
        self.deferred[(module, name)] = function


def test_register_gives_ipython_a_view_of_every_type_by_name():
    class Shell:
        class display_formatter:  # noqa: N801 (IPython's attribute names)
            formatters = {"text/html": _Formatter()}

    fuzzyrules.notebook.register(Shell)
    deferred = Shell.display_formatter.formatters["text/html"].deferred
    assert set(deferred) == {("fuzzyrules.model.document", "Document"), ("fuzzyrules.model.controller", "Controller"),
                             ("fuzzyrules.model.system", "System"), ("fuzzyrules.compile.outputs", "Outputs"),
                             ("fuzzyrules.compile.controller", "Explanation"), ("fuzzyrules.sim.result", "SimResult")}
    # each name is where the class really lives, so IPython finds it once the class is imported
    import importlib

    for module, name in deferred:
        assert importlib.import_module(module).__dict__[name].__qualname__ == name
    assert cells(deferred[("fuzzyrules.compile.outputs", "Outputs")](Outputs({"y": np.array(2.0)}))) == ["y", "2"]


def test_a_type_without_a_view_is_refused():
    import pytest

    with pytest.raises(TypeError, match="no notebook view of dict"):
        view({"y": 1.0})
