"""Shared fixtures: text goldens with --update-goldens, the third-party reference folder."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

# CI runs the property tests on a fixed set of examples (the same every run, so a pass is reproducible and
# the run time bounded); locally hypothesis keeps exploring new examples.
settings.register_profile("ci", derandomize=True, database=None, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

ROOT = Path(__file__).resolve().parents[1]
GOLDEN_DIR = ROOT / "tests" / "golden"
RULES_DIR = ROOT / "rules"
CASES_DIR = ROOT / "tests" / "cases"
SHARED = ROOT.parent / "shared"
CONFORMANCE = SHARED / "conformance"
NO_SHARED = "../shared/conformance not found: third-party reference data sits only beside the CI checkout"


def pytest_addoption(parser):
    parser.addoption("--update-goldens", action="store_true", help="rewrite tests/golden/* from actual output")


def pytest_sessionfinish(session):
    """In an xdist worker: hand the conformance reports (tests/interop/conformance.py) to the main process."""
    if hasattr(session.config, "workerinput"):
        from tests.interop.conformance import REPORTS

        session.config.workeroutput["conformance_reports"] = [_plain(vars(r)) for r in REPORTS]


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node, error):
    """In the main process of an xdist run: collect a finished worker's conformance reports."""
    from tests.interop.conformance import REPORTS, FileReport

    REPORTS.extend(FileReport(**r) for r in getattr(node, "workeroutput", {}).get("conformance_reports", []))


def _plain(fields: dict) -> dict:
    """Report fields as the builtin types that pass between processes (numpy scalars are not)."""
    import numpy as np

    def plain(v):
        if isinstance(v, np.integer):
            return int(v)
        if isinstance(v, (np.floating, float)):
            return float(v)
        return [plain(x) for x in v] if isinstance(v, list) else v

    return {k: plain(v) for k, v in fields.items()}


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    """The conformance table: one row per third-party reference file compared in this run."""
    from tests.interop.conformance import HEADER, REPORTS

    if not REPORTS:
        return
    rows = [HEADER] + [r.row() for r in REPORTS]
    widths = [max(len(r[j]) for r in rows) for j in range(len(HEADER))]
    terminalreporter.write_sep("-", "conformance: third-party reference files")
    for r in rows:
        terminalreporter.write_line("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip())
    known = sum(r.status == "known" for r in REPORTS)
    failed = sum(r.status == "fail" for r in REPORTS)
    total = sum(r.values for r in REPORTS)
    terminalreporter.write_line(f"{len(REPORTS)} files, {total} values compared, {failed} failing, "
                                f"{known} known disagreements")
    table = os.environ.get("CONFORMANCE_TABLE")
    if table:  # the markdown table for README
        lines = ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
        lines += ["| " + " | ".join(c.replace("|", "/") for c in r.row()) + " |" for r in REPORTS]
        Path(table).write_text("\n".join(lines) + "\n")


def pytest_configure(config):
    """Compile the numba kernels once, in two processes, before pytest-xdist starts its workers: they then
    load them from the on-disk cache instead of each compiling the same kernels at the same time
    (tests/warm.py). Without workers the tests compile what they use as they go."""
    if hasattr(config, "workerinput") or config.option.collectonly:
        return  # an xdist worker (the main process warmed the cache), or nothing runs
    if getattr(config.option, "numprocesses", None) in (None, 0):
        return
    from tests.warm import warm_in_parallel

    warm_in_parallel()


@pytest.fixture
def golden(request):
    """`golden(relpath, text)`: compare with tests/golden/relpath (a missing golden is written and fails)."""
    update = request.config.getoption("--update-goldens")

    def check(relpath: str, actual: str) -> None:
        path = GOLDEN_DIR / relpath
        if update:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(actual)
        elif not path.exists():
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(actual)
            pytest.fail(f"golden created, review and commit: {path}")
        else:
            assert actual == path.read_text(), f"{path} differs; re-run with --update-goldens and review the diff"

    return check


def require_conformance() -> Path:
    """The third-party reference folder: skipped in a user's clone without ../shared, a failure in CI."""
    if not CONFORMANCE.is_dir():
        if os.environ.get("CI"):
            pytest.fail(f"CI must run the conformance tests, but {CONFORMANCE} is missing")
        pytest.skip(NO_SHARED)
    return CONFORMANCE


@pytest.fixture
def conformance() -> Path:
    """The third-party reference folder (see `require_conformance`)."""
    return require_conformance()
