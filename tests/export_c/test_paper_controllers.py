"""The paper's controllers through generated C: strict compilation and agreement with the engine on 1e5
points each (universe edges and breakpoints included), T1 and IT2 with every type reducer."""

from __future__ import annotations

import importlib
import math
import pkgutil

import numpy as np
import pytest

import fuzzyrules
from fuzzyrules import shapes
from fuzzyrules.export_c import generate
from fuzzyrules.export_c.native import compile_strict

from ..conftest import CASES_DIR, RULES_DIR
from .agreement import REL, agreement, c_evaluator, needs_cc, points

pytestmark = needs_cc
N = 100_000

ATTRACTION = fuzzyrules.load(RULES_DIR / "attraction.rules")
AVOIDANCE = fuzzyrules.load(RULES_DIR / "avoidance.rules")
AVOIDANCE_ROBUST = fuzzyrules.load(RULES_DIR / "avoidance_robust.rules")
CASES = [("t1", None)] + [("it2", r) for r in ("km", "ekm", "eiasc", "exhaustive")]


def _breakpoints(document, name):
    """Each input's shape parameters (triangle vertices, gaussian means): where kinks and ties are."""
    c = document.find(name)
    out = {}
    for v in c.inputs:
        out[v.name] = sorted({float(p) for t in v.terms for p in t.shape.params().values()
                              if isinstance(p, float) and v.lo <= p <= v.hi})
    return out


@pytest.mark.parametrize("kind, reducer", CASES)
def test_attraction_agrees_with_the_engine(kind, reducer, tmp_path):
    c, ev = c_evaluator(ATTRACTION, "attraction", kind, reducer, folder=tmp_path)
    pts = points(ev.universes, N, seed=1, extra=_breakpoints(ATTRACTION, "attraction"))
    out, rc = c.evaluate_raw(pts)
    assert not rc.any()
    # Relative to max(|y|, 1e-4 of the range, i.e. 0.02 mm/s): numpy's own exp (AVX512F where the CPU has it)
    # and libm's differ in the last bit on ~5 % of arguments, and at an output near 0 (VR = 5.7e-4 mm/s, a
    # weighted mean of terms up to 80 mm/s) one such bit is 6e-12 of the output, 3.5e-15 mm/s. Given the same
    # exp the two agree bit for bit (the next test).
    got = agreement(out, ev.evaluate(pts), ev.outputs, [200.0, 200.0], floor=1e-4)
    assert got.values == 2 * N
    assert got.max_rel <= REL, got
    assert got.equal > 0.9  # all but the exponentials' last bits (libm's exp, numpy's own)


class _LibmExp:
    """numpy with `exp` replaced by the C library's (math.exp) element by element: numpy's own float64 exp
    (its AVX512F kernel where the CPU has one) differs from libm's in the last bit on ~5% of arguments."""

    def __getattr__(self, name):
        return getattr(np, name)

    @staticmethod
    def exp(x, out=None):
        y = np.vectorize(math.exp, otypes=[float])(x)
        if out is None:
            return y
        out[...] = y
        return out


SHAPE_MODULES = [m.name for m in pkgutil.iter_modules(shapes.__path__)]  # the kernels' numpy


@pytest.mark.parametrize("kind, reducer", CASES)
def test_attraction_is_the_engine_bit_for_bit_with_the_same_exp(kind, reducer, tmp_path, monkeypatch):
    # the C performs the engine's operations: given the same exp (libm's), every value is the same double,
    # so the only difference left by the test above is numpy's exp against libm's
    c, ev = c_evaluator(ATTRACTION, "attraction", kind, reducer, folder=tmp_path)
    pts = points(ev.universes, N // 4, seed=1, extra=_breakpoints(ATTRACTION, "attraction"))
    out, rc = c.evaluate_raw(pts)
    for module in ("fuzzyrules.compile.bank", *(f"fuzzyrules.shapes.{m}" for m in SHAPE_MODULES)):
        monkeypatch.setattr(importlib.import_module(module), "np", _LibmExp())
    # the bank's own pass, whose np.exp the patch reaches: the fused chunks call numpy's exp loop from compiled
    # code (the same bits as this path with numpy's exp: tests/compile/test_point_and_threads.py)
    ev._packed = None
    got = agreement(out, ev.evaluate(pts), ev.outputs, [200.0, 200.0])
    assert got.max_abs == 0.0 and got.equal == 1.0, got


@pytest.mark.parametrize("kind, reducer", CASES)
@pytest.mark.parametrize("document", [AVOIDANCE, AVOIDANCE_ROBUST], ids=["paper", "robust"])
def test_avoidance_system_agrees_with_the_engine(document, kind, reducer, tmp_path):
    # the paper's system and the robust preset's (the simulator's default since issue 14)
    c, ev = c_evaluator(document, "avoidance", kind, reducer, folder=tmp_path)
    sensors = {f"d{j}": [5.0, 15.0, 35.0, 55.0, 60.0] for j in range(8)}
    pts = points(ev.universes, N, seed=2, extra=sensors)
    out, rc = c.evaluate_raw(pts)
    assert not rc.any()
    py = ev.evaluate(pts)
    widths = [1.0] * len(ev.outputs)  # only the relative figure's floor; the assertion is bit for bit
    got = agreement(out, py, ev.outputs, widths)
    # no exponentials in this system: the same operations give the same bits
    assert got.max_abs == 0.0, got
    signals = c.evaluate_signals(pts)
    expected = ev.evaluate_signals(pts)
    assert set(signals) == set(expected)
    for name in expected:
        np.testing.assert_array_equal(signals[name], expected[name], err_msg=name)


@pytest.mark.parametrize("name, kind", [("attraction", "t1"), ("attraction", "it2"), ("avoidance", "t1"),
                                        ("avoidance", "it2")])
@pytest.mark.parametrize("single", [False, True])
def test_generated_code_compiles_cleanly(name, kind, single, tmp_path):
    document = ATTRACTION if name == "attraction" else AVOIDANCE
    files = generate(document, name, kind=kind, single=single)
    for file, text in files.items():
        (tmp_path / file).write_text(text)
    # float code must not compute in double anywhere: -Wdouble-promotion turns any promotion into an error
    extra = ("-Wshadow", "-Wdouble-promotion") if single else ("-Wshadow",)
    result = compile_strict(tmp_path / f"{name}.c", tmp_path / f"{name}.o", extra)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    code = files[f"{name}.c"]
    includes = {line for line in code.splitlines() if line.startswith("#include")}
    assert includes == {"#include <math.h>", f'#include "{name}.h"'}
    for line in code.splitlines():  # no mutable state: file-scope statics are functions or const tables
        if line.startswith(("static double", "static float", "static int")):
            assert "(" in line, line
        assert not line.startswith("    static "), line
    assert "malloc" not in code


def test_header_names_source_digest_command_and_order():
    files = generate(ATTRACTION, "attraction", kind="it2", command="fuzzy export --to c x.rules --out o")
    header = files["attraction.h"]
    import hashlib

    assert hashlib.sha256(ATTRACTION.source.encode()).hexdigest() in header
    assert "Command: fuzzy export --to c x.rules --out o" in header
    assert "in[0]  d in [0, 700] mm" in header and "in[1]  phi in" in header
    assert "out[0] VR (mm/s)" in header and "out[1] VL (mm/s)" in header
    assert "int attraction_eval(const double in[ATTRACTION_N_INPUTS], double out[ATTRACTION_N_OUTPUTS]);" in header
    assert files["attraction.c"].startswith(header.split("#ifndef")[0])


def test_float_is_close_to_double(tmp_path):
    single, _ = c_evaluator(ATTRACTION, "attraction", "it2", folder=tmp_path / "f", single=True)
    double, _ = c_evaluator(ATTRACTION, "attraction", "it2", folder=tmp_path / "d")
    pts = points({"d": (0.0, 700.0), "phi": (-np.pi / 2, np.pi / 2)}, 20_000, seed=3)
    a, _ = single.evaluate_raw(pts)
    b, _ = double.evaluate_raw(pts)
    err = np.abs(a.astype(float) - b).max() / 200.0
    assert 0 < err < 1e-5  # float32 rounding (eps 6e-8) through a few dozen operations


@pytest.mark.parametrize("name, kind", [("attraction", "t1"), ("attraction", "it2"), ("avoidance", "it2")])
def test_fixed_stack_and_no_recursion(name, kind, tmp_path):
    # GCC's call graph of the generated code: every frame static (no VLA, no alloca), no cycle; the worst
    # chain is bounded (here by a few KB: the arrays the header states, plus the callee-saved registers)
    from fuzzyrules.export_c.native import stack_bound

    document = ATTRACTION if name == "attraction" else AVOIDANCE
    files = generate(document, name, kind=kind)
    for file, text in files.items():
        (tmp_path / file).write_text(text)
    size, chain = stack_bound(tmp_path / f"{name}.c")
    assert chain[0] == f"{name}_eval"
    stated = int(files[f"{name}.h"].split("Stack: fixed, about ")[1].split()[0])
    assert 0 < size <= 2 * stated + 512, (size, stated, chain)


def test_a_system_mixing_both_paths_and_a_used_file(tmp_path):
    # tests/cases/hierarchy.rules used from another file, its combiner defuzzified by the general path
    (tmp_path / "hierarchy.rules").write_text((CASES_DIR / "hierarchy.rules").read_text().replace(
        "controller combine {\n    and min", "controller combine {\n    and min\n    activation highest(rules: 2)"))
    (tmp_path / "main.rules").write_text('use "hierarchy.rules"\n')
    document = fuzzyrules.load(tmp_path / "main.rules")
    files = generate(document, "pair")
    assert f"Uses {tmp_path / 'hierarchy.rules'} (sha256 " in files["pair.h"]
    c, ev = c_evaluator(document, "pair", folder=tmp_path / "c")
    pts = points(ev.universes, 20_000, seed=9, extra={"ir0": [20.0, 50.0], "ir1": [20.0, 50.0]})
    out, rc = c.evaluate_raw(pts)
    assert not rc.any()
    got = agreement(out, ev.evaluate(pts), ev.outputs, [2.0])
    assert got.max_abs == 0.0, got


def test_a_nan_input_of_the_system_is_a_return_code(tmp_path):
    c, ev = c_evaluator(AVOIDANCE, "avoidance", "it2", folder=tmp_path)
    inputs = {k: np.array([30.0, np.nan]) for k in ev.inputs}
    inputs["d3"] = np.array([30.0, 40.0])
    inputs["tie"] = np.array([1.0, 1.0])
    out, rc = c.evaluate_raw(inputs)
    assert rc.tolist() == [0, 2] and np.isnan(out[1]).all() and not np.isnan(out[0]).any()
    with pytest.raises(fuzzyrules.EvaluationError, match="an input is NaN"):
        c.evaluate(inputs)
