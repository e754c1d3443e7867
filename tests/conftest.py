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
