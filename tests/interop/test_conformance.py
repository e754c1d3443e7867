"""Third-party engines imported with `fuzzy import` and evaluated against their tools' reference outputs.

One test per reference file (see `conformance.py` for the runner and `../shared/conformance/README.md` for
the data and the tolerances). At the end of the session the per-file table (rows, values compared, worst
error, misses) is printed; README's conformance table is that output. Known disagreements between the
tools are listed in `KNOWN` with their reason and are reported as `known`, not hidden: their test still
bounds how many values may miss.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules.shapes import KERNELS
from fuzzyrules.model.rules import RulesBlock

from ..conftest import CONFORMANCE, require_conformance
from .conformance import (
    REPORTS,
    FileReport,
    compare,
    import_file,
    membership,
    rounded,
    run_fld,
    with_semantics,
)

PYFUZZYLITE = CONFORMANCE / "pyfuzzylite"
FUZZYLITE_CPP = CONFORMANCE / "fuzzylite-cpp"
MATLAB_FIS = CONFORMANCE / "matlab-fis"
JFUZZYLOGIC = CONFORMANCE / "jfuzzylogic" / "tests"


# One xdist worker runs the whole module, so that its last test sees every report of the run.
pytestmark = pytest.mark.xdist_group("conformance")


def _files(folder: Path, pattern: str) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob(pattern)) if folder.is_dir() else []


EXPECTED_IMPORT_ERRORS = {
    "takagi_sugeno/matlab/juggler.fll": "all 9 output terms are named out1mf: a validating model rejects the "
                                        "duplicates (pyfuzzylite takes the last, fuzzylite C++ the first)",
}
"""Files whose import must fail, with the reason (README 'Known-bad cases')."""

KNOWN: dict[str, tuple[int, str]] = {}
"""file -> (how many values may miss, why): documented disagreements, reported as `known`."""

ATOL_W = {"terms/discrete.fll": 1e-4}
"""Per-file absolute tolerance factor of W (README: discrete terms 1e-4 W); the default is 1e-7 W."""


def _finish(report: FileReport, key: str) -> None:
    REPORTS.append(report)
    allowed, why = KNOWN.get(key, (0, ""))
    if report.failures and report.failures <= allowed:
        report.status, report.note = "known", why
    elif report.failures:
        report.status, report.note = "fail", ""
    detail = "\n".join(report.problems[:10])
    assert report.failures <= allowed, (f"{key}: {report.failures} of {report.values} values miss "
                                        f"(max abs err {report.max_abs:.3g} at {report.worst})\n{detail}")


def _expect_import_error(report: FileReport, key: str, errors: list[str]) -> None:
    report.status, report.note = "error", EXPECTED_IMPORT_ERRORS[key]
    REPORTS.append(report)
    assert errors, f"{key}: expected an import error ({EXPECTED_IMPORT_ERRORS[key]})"


# ---------------------------------------------------------------- fuzzylite (.fll + .fld)
@pytest.mark.parametrize("name", _files(PYFUZZYLITE, "*.fll") or ["<no data>"])
def test_pyfuzzylite_engine(name):
    require_conformance()
    fll = PYFUZZYLITE / name
    report = FileReport("pyfuzzylite", name.removesuffix(".fll"))
    document, errors = import_file(fll)
    if name in EXPECTED_IMPORT_ERRORS:
        return _expect_import_error(report, name, errors)
    assert document is not None, "\n".join(errors)
    # pyfuzzylite 8: midpoint rule at the default resolution 1000 (what the import states explicitly)
    run_fld(report, document, fll.with_suffix(".fld"), atol_w=ATOL_W.get(name, 1e-7))
    _finish(report, name)


@pytest.mark.parametrize("name", _files(FUZZYLITE_CPP, "*.fll") or ["<no data>"])
def test_fuzzylite_cpp_engine(name):
    # fuzzylite 6 (C++) wrote these with an explicit resolution (200) and ignored firings below its
    # machine epsilon 1e-6, which we do not: README's tolerance for that is 5e-5 W.
    require_conformance()
    fll = FUZZYLITE_CPP / name
    report = FileReport("fuzzylite-cpp", name.removesuffix(".fll"))
    document, errors = import_file(fll)
    assert document is not None, "\n".join(errors)
    run_fld(report, document, fll.with_suffix(".fld"), atol_w=5e-5)
    _finish(report, f"cpp/{name}")


EXTRA = Path(__file__).resolve().parent / "extra"


@pytest.mark.parametrize("name", _files(EXTRA, "*.fll"))
def test_features_no_reference_file_covers(name):
    # Our engines for the features no third-party .fld covers, with outputs computed by pyfuzzylite 8
    # (tests/interop/extra/make_references.py); committed, so this runs without ../shared.
    fll = EXTRA / name
    report = FileReport("pyfuzzylite (ours)", name.removesuffix(".fll"))
    document, errors = import_file(fll)
    assert document is not None, "\n".join(errors)
    run_fld(report, document, fll.with_suffix(".fld"), atol_w=1e-7)
    _finish(report, f"extra/{name}")


# ---------------------------------------------------------------- MATLAB (.fis)
def _fld_of(fis: str) -> Path:
    """The pyfuzzylite dataset of a MATLAB file (README: the .fld files are their reference outputs)."""
    return PYFUZZYLITE / fis.replace("takagi-sugeno", "takagi_sugeno").replace(".fis", ".fld")


def _carried_hedges(document):
    """fuzzylite's reading of consequent hedges: a conclusion's hedges also modify the later conclusions of
    its rule (pyfuzzylite's Consequent.modify reassigns the degree it passes on)."""
    def rule(r):
        out, before = [], ()
        for a in r.consequents:
            before = a.hedges + before
            out.append(a.model_copy(update={"hedges": before}))
        return r.model_copy(update={"consequents": tuple(out)})
    return _map_rules(document, rule)


def _last_duplicate(document):
    """fuzzylite's reading of juggler: the 9 terms share one name, and pyfuzzylite resolves it to the last."""
    def rule(r):
        out = []
        for a in r.consequents:
            last = document.controllers[0].variable(a.variable.name).terms[-1].name
            out.append(a.model_copy(update={"term": a.term.model_copy(update={"name": last})}))
        return r.model_copy(update={"consequents": tuple(out)})
    return _map_rules(document, rule)


def _sum_as_probor(document):
    """fuzzylite's reading of MATLAB's AggMethod 'sum' (a + b): AlgebraicSum (a + b - ab)."""
    c = document.controllers[0]
    outputs = tuple(v.model_copy(update={"aggregation": "probor"}) if v.aggregation == "sum" else v
                    for v in c.outputs)
    settings = c.settings.model_copy(update={"aggregation": "probor"}) if c.settings.aggregation == "sum" \
        else c.settings
    return document.model_copy(update={"controllers": (c.model_copy(update={"outputs": outputs,
                                                                              "settings": settings}),)})


def _map_rules(document, rule):
    c = document.controllers[0]
    rules = tuple(rule(r) for r in c.rules())
    block = RulesBlock(rules=rules)
    return document.model_copy(update={"controllers": (c.model_copy(update={"body": (block,)}),)})


FUZZYLITE_READING = {
    "takagi-sugeno/octave/sugeno_tip_calculator.fis": (
        _carried_hedges, "pyfuzzylite carries a conclusion's hedges into the later conclusions of the rule"),
    "takagi-sugeno/matlab/juggler.fis": (
        _last_duplicate, "the 9 output terms share a name: the .fis picks by index, pyfuzzylite the last"),
    "mamdani/octave/mamdani_tip_calculator.fis": (
        _sum_as_probor, "fuzzylite reads MATLAB's AggMethod 'sum' (a + b) as AlgebraicSum (a + b - ab)"),
}
"""Where fuzzylite read a MATLAB file differently from MATLAB: the import keeps MATLAB's meaning; the
comparison applies fuzzylite's reading (and then must match), and reports the file as a known difference."""


@pytest.mark.parametrize("name", _files(MATLAB_FIS, "*.fis") or ["<no data>"])
def test_matlab_engine_against_fuzzylite(name):
    # The .fis files' reference outputs are fuzzylite's: the runner switches the import's MATLAB semantics
    # (101 points, inclusive; mid-range default) to fuzzylite's (midpoint rule at 1000 points, default nan).
    require_conformance()
    report = FileReport("matlab-fis", name.removesuffix(".fis"))
    document, errors = import_file(MATLAB_FIS / name)
    if name in EXPECTED_IMPORT_ERRORS:
        return _expect_import_error(report, name, errors)
    assert document is not None, "\n".join(errors)
    if name in FUZZYLITE_READING:
        reading, why = FUZZYLITE_READING[name]
        document = reading(document)
        report.status, report.note = "known", f"{why}: compared under fuzzylite's reading"
    # fuzzylite's .fll translations print every number with 3 decimals, and its .fld was computed from
    # them: the MATLAB numbers are rounded the same way for the comparison.
    fuzzylite = with_semantics(rounded(document), resolution=1000, sampling="midpoint", default_nan=True)
    run_fld(report, fuzzylite, _fld_of(name), atol_w=1e-7)
    _finish(report, f"fis/{name}")


def test_matlab_tipper_evalfis():
    # MATLAB's own numbers: tipper.fis imported as it is (101 points, both ends included).
    require_conformance()
    document, errors = import_file(MATLAB_FIS / "mamdani" / "matlab" / "tipper.fis")
    assert document is not None, "\n".join(errors)
    with (MATLAB_FIS / "tipper_evalfis_reference.csv").open(newline="") as f:
        rows = list(csv.DictReader(f))
    report = FileReport("matlab", "tipper_evalfis_reference.csv", rows=len(rows))
    for row in rows:
        points = int(row["num_sample_points"])
        ev = fuzzyrules.compile(with_semantics(document, resolution=points, sampling="inclusive"), "tipper")
        got = ev.evaluate({"service": float(row["service"]), "food": float(row["food"])})["tip"]
        inputs = np.array([[float(row["service"]), float(row["food"])]])
        half_unit = 0.5 * 10.0 ** -int(row["decimals_published"])
        compare(report, np.atleast_1d(got), np.array([float(row["tip"])]), inputs, ["service", "food"],
                half_unit + 1e-12, 0.0, 30.0)
    _finish(report, "matlab/tipper")


# ---------------------------------------------------------------- jFuzzyLogic (.fcl + .txt)
def _java_round(v: np.ndarray) -> np.ndarray:
    """Java's Math.round: floor(v + 0.5)."""
    return np.floor(v + 0.5)


def _read_txt(path: Path) -> tuple[list[str], np.ndarray]:
    lines = [line.split("\t") for line in path.read_text().splitlines() if line.strip()]
    return [h.strip() for h in lines[0]], np.array([[float(v) for v in line] for line in lines[1:]])


@pytest.mark.parametrize("name", [n for n in _files(JFUZZYLOGIC, "*.fcl") if "tipper" not in n] or ["<no data>"])
def test_jfuzzylogic_memberships(name):
    # jFuzzyLogic's tests print 100 x each membership, rounded; we compare the same integers exactly.
    require_conformance()
    fcl = JFUZZYLOGIC / name
    report = FileReport("jfuzzylogic", name.removesuffix(".fcl"))
    document, errors = import_file(fcl)
    assert document is not None, "\n".join(errors)
    header, table = _read_txt(fcl.with_suffix(".txt"))
    x = table[:, 0] / 100.0
    report.rows = len(table)
    for j, column in enumerate(header[1:], start=1):
        controller = document.controllers[0]
        if controller.variable(column) is not None and controller.variable(column).role == "output":
            got = fuzzyrules.compile(document, controller.name).evaluate({header[0]: x})[column]
        else:
            got = membership(document, header[0], column, x)
        want = table[:, j]
        if name == "junit_dsigm.fcl":  # jFuzzyLogic's DSIGM is max(s1 - s2, 0); ours (MATLAB's dsigmf) |s1 - s2|
            shape = controller.variable(header[0]).term(column).shape
            s1 = KERNELS["sigmoid"](x, slope=shape.rising, inflection=shape.left)
            s2 = KERNELS["sigmoid"](x, slope=shape.falling, inflection=shape.right)
            clipped = s1 < s2
            report.note = f"jFuzzyLogic's DSIGM clips s1 - s2 at 0, we take |s1 - s2|: {int(clipped.sum())} values"
            report.status = "known" if clipped.any() else report.status
            want = np.where(clipped, _java_round(100.0 * np.abs(s1 - s2)), want)
        compare(report, _java_round(100.0 * np.asarray(got, dtype=float)), want, table[:, :1],
                [header[0]], 0.0, 0.0, 100.0)
    _finish(report, f"jfuzzylogic/{name}")


def test_jfuzzylogic_tipper_surface():
    # jFuzzyLogic's COG samples 1000 left points; imported with that sampling, round(100 y) matches exactly.
    require_conformance()
    fcl = JFUZZYLOGIC / "junit_tipper.fcl"
    document, errors = import_file(fcl)
    assert document is not None, "\n".join(errors)
    header, table = _read_txt(fcl.with_suffix(".txt"))
    report = FileReport("jfuzzylogic", "junit_tipper", rows=len(table))
    ev = fuzzyrules.compile(document, document.controllers[0].name)
    got = ev.evaluate({header[0]: table[:, 0] / 100.0, header[1]: table[:, 1] / 100.0})[header[2]]
    compare(report, _java_round(100.0 * np.asarray(got, dtype=float)), table[:, 2], table[:, :2] / 100.0,
            header[:2], 0.0, 0.0, 100.0)
    _finish(report, "jfuzzylogic/tipper")


def test_reports_cover_every_reference_file():
    # Guards the runner itself: every .fll / .fis / .fcl found was turned into a report above.
    require_conformance()
    expected = (len(_files(PYFUZZYLITE, "*.fll")) + len(_files(FUZZYLITE_CPP, "*.fll"))
                + len(_files(MATLAB_FIS, "*.fis")) + len(_files(JFUZZYLOGIC, "*.fcl")) + 1
                + len(_files(EXTRA, "*.fll")))
    if len(REPORTS) < expected:
        pytest.skip("run the whole module to check coverage of the reference files")
    assert len({(r.source, r.name) for r in REPORTS}) == expected
    assert not math.isnan(sum(r.max_abs for r in REPORTS))
