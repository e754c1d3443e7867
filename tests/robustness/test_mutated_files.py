"""Mutated `.rules` files and scenarios never escape as a Python exception: only located diagnostics.

A short run here; the property is the standard of the whole tool (bad input -> diagnostics, never a
traceback). Mutations: deleted, duplicated and swapped tokens, inserted characters, truncation.
"""

from __future__ import annotations

import contextlib
import os
import re
import signal

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fuzzyrules
from fuzzyrules.errors import FuzzyRulesError
from fuzzyrules.sim.scenario import loads_scenario

from ..conftest import CASES_DIR, ROOT, RULES_DIR

SOURCES = [p.read_text() for p in (*sorted(RULES_DIR.glob("*.rules")), CASES_DIR / "tipper.rules",
                                   CASES_DIR / "hierarchy.rules")]
SCENARIOS = [p.read_text() for p in sorted((ROOT / "scenarios").glob("*.toml"))]
TOKEN = re.compile(r"\s+|[A-Za-z_]\w*|\d+\.?\d*|.", re.S)
NOISE = st.sampled_from(["{", "}", "(", ")", "[", "]", ",", "/", "-", "+-", "..", "<-", "is", "then", "and",
                         "not", "x", "=", "1e308", "nan", "inf", "-0", "é", "\u202e", "\x00", "#", "\n", "0.5"])


@st.composite
def mutated(draw, sources):
    text = draw(st.sampled_from(sources))
    tokens = TOKEN.findall(text)
    for _ in range(draw(st.integers(1, 6))):
        i = draw(st.integers(0, len(tokens) - 1))
        action = draw(st.sampled_from(["delete", "duplicate", "swap", "insert", "truncate"]))
        if action == "delete":
            tokens.pop(i)
        elif action == "duplicate":
            tokens.insert(i, tokens[i])
        elif action == "swap" and i + 1 < len(tokens):
            tokens[i], tokens[i + 1] = tokens[i + 1], tokens[i]
        elif action == "insert":
            tokens.insert(i, draw(NOISE))
        elif action == "truncate":
            tokens = tokens[: max(1, i)]
        if not tokens:
            tokens = [" "]
    return "".join(tokens)


# Derandomized: the suite runs the same inputs every time (a long random run: FUZZ_EXAMPLES=5000 FUZZ_RANDOM=1).
@contextlib.contextmanager
def bounded(seconds: int = 20):
    """Fail an input that takes longer than `seconds` (a hang is a bug too)."""

    def expire(*_):
        raise TimeoutError(f"input took more than {seconds} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


FAST = settings(max_examples=int(os.environ.get("FUZZ_EXAMPLES", "150")), deadline=None,
                derandomize=not os.environ.get("FUZZ_RANDOM"), suppress_health_check=[HealthCheck.too_slow])


@FAST
@given(mutated(SOURCES))
def test_mutated_rules_files_give_diagnostics_not_exceptions(text):
    with bounded():
        check_rules_text(text)


def check_rules_text(text: str) -> None:
    loaded = fuzzyrules.read_text(text, "mutated.rules")
    for d in loaded.diagnostics:
        assert d.message and d.severity in ("error", "warning", "note")
        if d.severity == "error" and d.code != "internal":
            assert d.span is not None and d.span.path == "mutated.rules", d
    if not loaded.ok:
        return
    for entity in loaded.document.entities:
        for kind in ("t1", "it2"):
            try:
                ev = fuzzyrules.compile(loaded.document, entity.name, kind)
                inputs = {name: np.linspace(lo, hi, 7) for name, (lo, hi) in ev.universes.items()}
                ev.evaluate(inputs)
            except FuzzyRulesError as e:
                assert e.diagnostics and e.diagnostics[0].message


@FAST
@given(mutated(SCENARIOS))
def test_mutated_scenarios_give_diagnostics_not_exceptions(text):
    with bounded():
        try:
            loads_scenario(text, str(ROOT / "scenarios" / "mutated.toml"))
        except FuzzyRulesError as e:
            assert e.diagnostics and all(d.message for d in e.diagnostics)
