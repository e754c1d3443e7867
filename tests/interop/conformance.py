"""The conformance runner: third-party engines imported, evaluated on their reference rows, compared.

`../shared/conformance/README.md` describes the data and how each tool samples its defuzzifier; the
tolerances below are the ones it gives. The data is GPL / LGPL: it is read from `../shared` at test time
and nothing of it is copied here. Every run fills `REPORTS` (one `FileReport` per reference file), which
`tests/interop/conftest.py` prints as a table at the end of the test session; README's table is that
output.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import fuzzyrules
from fuzzyrules.shapes import KERNELS
from fuzzyrules.interop.convert import import_text
from fuzzyrules.model.controller import INTEGRAL_DEFUZZIFIERS, NoFireDefault, DefaultValue
from fuzzyrules.model.base import Ref
from fuzzyrules.model.document import Document


@dataclass
class FileReport:
    """One reference file compared: rows, values, worst error, and how many values missed."""

    source: str  # pyfuzzylite | fuzzylite-cpp | matlab-fis | matlab | jfuzzylogic
    name: str
    rows: int = 0
    values: int = 0
    failures: int = 0
    nan_mismatches: int = 0
    max_abs: float = 0.0
    max_rel: float = 0.0  # error / W (the output's range width, or max(1, |expected|))
    worst: str = ""
    status: str = "pass"  # pass | fail | known (a documented disagreement) | error (expected import error)
    note: str = ""
    problems: list[str] = field(default_factory=list)

    def row(self) -> list[str]:
        """The report as a table row."""
        err = f"{self.max_abs:.1e}" if self.values else "-"
        rel = f"{self.max_rel:.1e}" if self.values else "-"
        return [self.source, self.name, str(self.rows), str(self.values), err, rel, str(self.failures),
                str(self.nan_mismatches), self.status, self.note]


REPORTS: list[FileReport] = []
"""Every report of this test session, in the order the tests ran."""

HEADER = ["source", "file", "rows", "values", "max abs err", "max err / W", "misses", "nan misses", "status",
          "note"]


def read_fld(path: Path) -> tuple[list[str], np.ndarray]:
    """A FuzzyLite dataset: the header names and the rows (nan / inf parsed) as a float matrix."""
    lines = [line.split() for line in path.read_text().splitlines() if line.strip()]
    return lines[0], np.array([[float(v) for v in line] for line in lines[1:]], dtype=float)


def import_file(path: Path) -> tuple[Document | None, list[str]]:
    """A foreign engine imported through `fuzzy import`'s library path: the checked model, or the errors."""
    result = import_text(path.read_text(), str(path))
    errors = [f"{d.span or ''}: {d.message}" for d in result.diagnostics if d.severity == "error"]
    return (result.document if result.ok else None), errors


def with_semantics(document: Document, *, resolution: int | None = None, sampling: str | None = None,
                   default_nan: bool = False) -> Document:
    """The document with every sampled defuzzifier set to another tool's sampling, and optionally
    fuzzylite's `default: nan` for every output (to compare a MATLAB file with fuzzylite's output)."""
    controllers = []
    for c in document.controllers:
        settings = c.settings.model_copy(update={k: v for k, v in (("resolution", resolution),
                                                                      ("sampling", sampling)) if v})
        outputs = tuple(v.model_copy(update={k: val for k, val in (("resolution", resolution),
                                                                   ("sampling", sampling)) if val})
                        if v.resolution or v.sampling else v for v in c.outputs)
        no_fire = c.no_fire
        if default_nan:
            no_fire = NoFireDefault(values=tuple(DefaultValue(variable=Ref(name=v.name), value=math.nan)
                                                 for v in c.outputs))
        controllers.append(c.model_copy(update={"settings": settings, "outputs": outputs, "no_fire": no_fire}))
    return document.model_copy(update={"controllers": tuple(controllers)})


def rounded(document: Document, decimals: int = 3) -> Document:
    """The document with every number of its variables (universes, shape parameters, linear factors)
    rounded as fuzzylite prints them in an .fll (`%.3f`): to compare a MATLAB file with the .fld that
    fuzzylite computed from its own, rounded, translation."""
    def r(v):
        return float(f"{v:.{decimals}f}") if isinstance(v, float) and math.isfinite(v) else v

    def shape(sh):
        if sh.kind == "linear":
            return sh.model_copy(update={"constant": r(sh.constant), "coefficients": tuple(
                k.model_copy(update={"value": r(k.value)}) for k in sh.coefficients)})
        if sh.kind == "discrete":
            return sh.model_copy(update={"points": tuple((r(x), r(y)) for x, y in sh.points)})
        if sh.kind == "formula":
            return sh
        return sh.model_copy(update={k: r(v) for k, v in sh.params().items() if k != "height"})

    def variable(v):
        terms = tuple(t.model_copy(update={"shape": shape(t.shape)}) for t in v.terms)
        return v.model_copy(update={"lo": r(v.lo), "hi": r(v.hi), "terms": terms})

    controllers = tuple(c.model_copy(update={"inputs": tuple(map(variable, c.inputs)),
                                             "outputs": tuple(map(variable, c.outputs))})
                        for c in document.controllers)
    return document.model_copy(update={"controllers": controllers})


def compare(report: FileReport, got: np.ndarray, expected: np.ndarray, inputs: np.ndarray, names: list[str],
            atol: float, rtol: float, width: float) -> None:
    """Add one output column to the report: `|got - exp| <= atol + rtol |exp|`, nan only matches nan and
    an inf only the same inf. `width` W scales the relative error (W = 0: max(1, |exp|) per value)."""
    report.values += expected.size
    exp_nan, got_nan = np.isnan(expected), np.isnan(got)
    nan_miss = exp_nan != got_nan
    inf = np.isinf(expected) | np.isinf(got)
    inf_miss = inf & ~nan_miss & (got != expected)
    both = ~exp_nan & ~got_nan & ~inf
    with np.errstate(invalid="ignore"):  # inf - inf where both are the same inf: masked out by `both`
        err = np.where(both, np.abs(got - expected), 0.0)
    miss = both & (err > atol + rtol * np.abs(expected))
    report.nan_mismatches += int(nan_miss.sum())
    report.failures += int(nan_miss.sum() + inf_miss.sum() + miss.sum())
    scale = np.where(width > 0, width, np.maximum(1.0, np.abs(expected)))
    rel = np.where(both, err / scale, 0.0)
    if both.any() and float(err.max()) >= report.max_abs:
        i = int(np.argmax(err))
        report.max_abs = float(err[i])
        report.worst = ", ".join(f"{n}={v:.9g}" for n, v in zip(names, inputs[i]))
    report.max_rel = max(report.max_rel, float(rel.max()) if rel.size else 0.0)
    for i in np.flatnonzero(nan_miss | inf_miss | miss)[:3]:
        report.problems.append(f"row {i + 2}: " + ", ".join(f"{n}={v:.9g}" for n, v in zip(names, inputs[i]))
                               + f": got {got[i]!r}, expected {expected[i]!r}")


def run_fld(report: FileReport, document: Document, fld: Path, *, atol_w: float, atol_abs: float = 1e-9,
            rtol: float = 1e-7) -> FileReport:
    """Evaluate the rows of `fld` in file order, in one batch on one evaluator (lock previous carries from
    row to row), and compare every output column with `atol = atol_w * W + atol_abs`, `rtol`."""
    controller = document.controllers[0]
    names, table = read_fld(fld)
    n_in = len(controller.inputs)
    inputs = table[:, :n_in]
    evaluator = fuzzyrules.compile(document, controller.name)
    ins = [variable_named(controller, name) for name in names[:n_in]]
    missing = [name for name, v in zip(names[:n_in], ins) if v is None]
    assert not missing, f"inputs {missing} of {fld.name} are not in the imported engine"
    got = evaluator.evaluate({v.name: inputs[:, j] for j, v in enumerate(ins)})
    report.rows = len(table)
    for j, name in enumerate(names[n_in:], start=n_in):
        var = variable_named(controller, name)
        if var is None:
            report.problems.append(f"output '{name}' of {fld.name} is not in the imported engine")
            report.failures += len(table)
            continue
        width = var.hi - var.lo
        compare(report, np.asarray(got[var.name], dtype=float), table[:, j], inputs, names[:n_in],
                atol_w * width + atol_abs, rtol, width)
    return report


def _key(name: str) -> str:
    return re.sub(r"[^0-9A-Za-z]", "", name)


def variable_named(controller, name: str):
    """The variable a dataset column names: the same name, or the name the importer gave it (importers
    make names identifiers: `Risk-Tolerance` -> `Risk_Tolerance`, a reserved `input` -> `input_`), while the
    tools' datasets use their own spelling (fuzzylite drops the '-': `RiskTolerance`)."""
    exact = controller.variable(name)
    if exact is not None:
        return exact
    same = [v for v in (*controller.inputs, *controller.outputs) if _key(v.name) == _key(name)]
    return same[0] if len(same) == 1 else None


def membership(document: Document, variable: str, term: str, x: np.ndarray) -> np.ndarray:
    """A term's T1 membership at x, from the imported model."""
    t = document.controllers[0].variable(variable).term(term)
    return KERNELS[t.shape.kind](x, **t.shape.params())


def sampled(document: Document) -> bool:
    """True when some output uses a sampled (integral) defuzzifier."""
    c = document.controllers[0]
    return any(c.settings.for_output(v).defuzzifier in INTEGRAL_DEFUZZIFIERS for v in c.outputs)
