"""Golden tests of every shipped `.rules` file: the rendered tables and wiring, and output surfaces.

Regenerate with `pytest --update-goldens` and review the diff like code.
"""

from __future__ import annotations

import io
import itertools

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules.model.render import render_document

from .conftest import GOLDEN_DIR, RULES_DIR

RULE_FILES = sorted(RULES_DIR.glob("*.rules"))
GRID = 9  # points per input axis


@pytest.mark.parametrize("path", RULE_FILES, ids=lambda p: p.stem)
def test_rule_tables(path, golden):
    golden(f"rule_tables/{path.stem}.txt", render_document(fuzzyrules.load(path)))


def _grid(evaluator) -> dict[str, np.ndarray]:
    """A full grid over the universes, or a fixed pseudo-random sample when there are more than two inputs."""
    names, bounds = evaluator.inputs, [evaluator.universes[n] for n in evaluator.inputs]
    if len(names) <= 2:
        axes = [np.linspace(lo, hi, GRID) for lo, hi in bounds]
        points = np.array(list(itertools.product(*axes))).reshape(-1, len(names))
    else:
        rng = np.random.default_rng(20181218)
        points = np.column_stack([rng.uniform(lo, hi, 64) for lo, hi in bounds])
    return {n: points[:, j] for j, n in enumerate(names)}


def _surface_cases():
    for path in RULE_FILES:
        document = fuzzyrules.load(path)
        for entity in document.entities:
            for kind in ("t1", "it2"):
                yield pytest.param(path, entity.name, kind, id=f"{path.stem}-{entity.name}-{kind}")


@pytest.mark.parametrize("path, name, kind", list(_surface_cases()))
def test_surfaces(path, name, kind, request):
    evaluator = fuzzyrules.compile(fuzzyrules.load(path), name, kind)
    inputs = _grid(evaluator)
    outputs = evaluator.evaluate(inputs)
    header = [*inputs, *outputs]
    table = np.column_stack([*inputs.values(), *outputs.values()])
    golden_path = GOLDEN_DIR / "surfaces" / f"{path.stem}-{name}-{kind}.tsv"
    if request.config.getoption("--update-goldens") or not golden_path.exists():
        buffer = io.StringIO()
        np.savetxt(buffer, table, fmt="%.17g", delimiter="\t", header="\t".join(header), comments="")
        golden_path.parent.mkdir(parents=True, exist_ok=True)
        created = not golden_path.exists()
        golden_path.write_text(buffer.getvalue())
        if created and not request.config.getoption("--update-goldens"):
            pytest.fail(f"golden created, review and commit: {golden_path}")
        return
    expected_header = golden_path.read_text().split("\n", 1)[0].split("\t")
    assert expected_header == header
    expected = np.loadtxt(golden_path, delimiter="\t", skiprows=1, ndmin=2)
    np.testing.assert_allclose(table, expected, rtol=1e-9, atol=1e-12)
