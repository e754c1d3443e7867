"""The package as a user gets it: the sdist builds a wheel that installs into a fresh venv and works there.

The sdist is built from the checkout, the wheel from the sdist (so nothing the wheel needs is missing from
the sdist), and the wheel is installed with its dependencies into a new venv outside the checkout, where the
checkout is not importable. There: `fuzzy --version`, `python -m fuzzyrules --help`, `fuzzy scenario
--list`, `fuzzy check` of a shipped controller by name, `fuzzy simulate` of a paper scenario by name (the
same trajectory, byte for byte, as the checkout's) and `fuzzy import` of a small `.fll`.

It needs a package registry (or pip's cache) for the build backend and the dependencies: where pip cannot
reach one the test is skipped with that reason, except in CI, where it must run.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import fuzzyrules
from fuzzyrules.interop.convert import import_text

from ..conftest import ROOT

pytestmark = pytest.mark.xdist_group("wheel")  # one worker builds and installs once for the whole module

UNREACHABLE = re.compile(r"No matching distribution|Could not find a version|NewConnectionError|"
                         r"Failed to establish a new connection|Temporary failure in name resolution|"
                         r"Network is unreachable", re.I)


def _run(args: list, cwd: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([str(a) for a in args], cwd=cwd, env=env, capture_output=True, text=True)


def _needs_registry(result: subprocess.CompletedProcess, what: str) -> None:
    """Fail on a failed step; skip (outside CI) when the failure is an unreachable registry."""
    if result.returncode == 0:
        return
    output = result.stdout + result.stderr
    if UNREACHABLE.search(output) and not os.environ.get("CI"):
        pytest.skip(f"{what}: pip cannot reach a package registry")
    pytest.fail(f"{what} failed (exit {result.returncode}):\n{output[-3000:]}")


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> dict:
    """A fresh venv (outside the checkout) with the wheel built from the sdist: its paths and environment."""
    top = tmp_path_factory.mktemp("wheel")
    dist, venv = top / "dist", top / "venv"
    # The build backend is the test environment's own setuptools (the test extra asks for the version
    # pyproject's build-system names): an isolated build would set up a build venv twice, a fifth of the
    # fixture's cost, to test pip rather than our package.
    built = _run([sys.executable, "-m", "build", "--sdist", "--no-isolation", "--outdir", dist, ROOT], cwd=top)
    _needs_registry(built, "building the sdist")
    [sdist] = dist.glob("fuzzyrules-*.tar.gz")
    wheel = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", dist, sdist],
                 cwd=top)
    _needs_registry(wheel, "building the wheel from the sdist")
    [whl] = dist.glob("fuzzyrules-*.whl")
    # no pip of its own: this environment's pip installs into it (`pip --python`), which saves seeding one
    _run([sys.executable, "-m", "venv", "--without-pip", venv], cwd=top).check_returncode()
    # a clean environment: no PYTHONPATH (the checkout must not be importable), a cache folder of its own
    # (the new install compiles its numba kernels and parser tables afresh), the user's pip settings and
    # pip's cache kept (the dependencies install from it when they can)
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "VIRTUAL_ENV", "NUMBA_", "XDG_CACHE"))}
    env.update(XDG_CACHE_HOME=str(top / "cache"), NO_COLOR="1", COLUMNS="150",
               PIP_CACHE_DIR=os.environ.get("PIP_CACHE_DIR", str(Path.home() / ".cache" / "pip")))
    # --no-compile: the dependencies' bytecode is written when a module is first imported, not all of it
    # up front (half of the install's time)
    install = _run([sys.executable, "-m", "pip", "--python", venv / "bin" / "python", "install", "-q", "--no-compile",
                    whl], cwd=top, env=env)
    _needs_registry(install, "installing the wheel")
    return {"top": top, "bin": venv / "bin", "env": env, "whl": whl, "sdist": sdist}


def test_the_wheel_holds_every_package_and_the_shipped_files_and_no_tests(installed):
    import zipfile

    names = zipfile.ZipFile(installed["whl"]).namelist()
    packages = {str(p.parent.relative_to(ROOT)) for p in (ROOT / "fuzzyrules").rglob("__init__.py")}
    assert {p for p in packages if f"{p}/__init__.py" not in names} == set()
    assert "fuzzyrules_cli/__init__.py" in names and "fuzzyrules/dsl/grammar.lark" in names
    shipped = {f"fuzzyrules/shipped/{p.parent.name}/{p.name}" for p in
               [*(ROOT / "rules").glob("*.rules"), *(ROOT / "scenarios").glob("*.toml")]}
    assert shipped <= set(names)
    assert not any(n.startswith(("tests/", "benchmarks/", "docs/")) for n in names)


def test_the_installed_package_is_the_wheel_not_the_checkout(installed):
    where = _run([installed["bin"] / "python", "-c", "import fuzzyrules, fuzzyrules_cli; "
                  "print(fuzzyrules.__file__); print(fuzzyrules_cli.__file__)"], installed["top"], installed["env"])
    assert where.returncode == 0, where.stderr
    for line in where.stdout.split():
        assert Path(line).is_relative_to(installed["top"] / "venv") and not Path(line).is_relative_to(ROOT)


def test_version_and_help_outside_the_checkout(installed):
    version = _run([installed["bin"] / "fuzzy", "--version"], installed["top"], installed["env"])
    assert (version.returncode, version.stdout) == (0, f"fuzzy (fuzzyrules) {fuzzyrules.__version__}\n")
    help_ = _run([installed["bin"] / "python", "-m", "fuzzyrules", "--help"], installed["top"], installed["env"])
    assert help_.returncode == 0 and "simulate" in help_.stdout and "Usage: " in help_.stdout, help_.stderr
    assert "Traceback" not in version.stderr + help_.stderr


def test_shipped_files_by_name_outside_the_checkout(installed):
    listing = _run([installed["bin"] / "fuzzy", "scenario", "--list"], installed["top"], installed["env"])
    assert listing.returncode == 0, listing.stderr
    for name in ("fig13_safe_circle", "fig14_circle_obstacles", "fig15_sine_obstacles", "attraction", "avoidance"):
        assert name in listing.stdout
    check = _run([installed["bin"] / "fuzzy", "check", "attraction", "avoidance"], installed["top"], installed["env"])
    assert check.returncode == 0, check.stdout + check.stderr
    assert "controller attraction" in check.stdout and "system avoidance" in check.stdout


def test_simulate_a_paper_scenario_by_name_gives_the_checkouts_trajectory(installed, tmp_path):
    here = _run([Path(sys.executable).with_name("fuzzy"), "simulate", ROOT / "scenarios" / "fig14_circle_obstacles.toml",
                 "--type", "it2", "--out", tmp_path / "checkout"], ROOT)
    assert here.returncode == 0, here.stderr
    # The installed package runs its numpy twins (FUZZYRULES_JIT=0), which give the compiled kernels' bits
    # (tests/compile), so this also checks them against the checkout's compiled run. Compiling every
    # kernel cold in the fresh venv took 80-90 s, a quarter of the suite's time on one worker.
    there = _run([installed["bin"] / "fuzzy", "simulate", "fig14", "--type", "it2", "--out", "run"],
                 installed["top"], {**installed["env"], "FUZZYRULES_JIT": "0"})
    assert there.returncode == 0, there.stdout + there.stderr
    ran = installed["top"] / "run"
    assert (ran / "metrics.json").read_text() == (tmp_path / "checkout" / "metrics.json").read_text()
    assert (ran / "trajectory.csv").read_bytes() == (tmp_path / "checkout" / "trajectory.csv").read_bytes()
    assert (ran / "trajectory.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_import_a_small_fll_outside_the_checkout(installed):
    shutil.copy(ROOT / "tests" / "interop" / "extra" / "hedges.fll", installed["top"] / "hedges.fll")
    imported = _run([installed["bin"] / "fuzzy", "import", "hedges.fll", "-o", "hedges.rules"], installed["top"],
                    installed["env"])
    assert imported.returncode == 0, imported.stderr
    check = _run([installed["bin"] / "fuzzy", "check", "hedges.rules"], installed["top"], installed["env"])
    assert check.returncode == 0, check.stdout + check.stderr
    assert (installed["top"] / "hedges.rules").read_text() == import_text(
        (ROOT / "tests" / "interop" / "extra" / "hedges.fll").read_text(), "hedges.fll", "hedges.rules").text
