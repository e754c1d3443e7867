"""Coverage-guided fuzzing of the parser, checks, compiler and scenario loader with atheris (libFuzzer).

Not part of pytest: run it by hand (README, "Robustness"), e.g. five minutes on `.rules` text:

    .venv/bin/pip install atheris
    .venv/bin/python tests/robustness/atheris_fuzz.py rules -max_total_time=300
    .venv/bin/python tests/robustness/atheris_fuzz.py scenario -max_total_time=300

The first argument picks the target (`rules` or `scenario`); the rest go to libFuzzer (`-runs=N`,
`-max_len=N`, `-jobs=N`, a corpus folder, ...). Without a corpus folder it uses
`out/fuzz-corpus/<target>/`, seeded with the shipped files on first use. Every input goes through the
same property as the pytest harness (`harness.check_rules_text` / `check_scenario_text`): a crash is an
exception other than our located errors, an input slower than FUZZ_BUDGET seconds (default 2, twice in
a row), or a check that crashed into an "internal error" note; libFuzzer then writes the input to
`out/fuzz-crashes/crash-<hash>`. Replay one with `atheris_fuzz.py rules out/fuzz-crashes/crash-<hash>`.
"""

from __future__ import annotations

import shutil
import sys
import warnings
from pathlib import Path

import atheris

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

# The compiler and the type reducers are left uninstrumented: their numba kernels cannot compile the
# coverage callbacks atheris inserts (they still run on every input, only without coverage guidance).
UNINSTRUMENTED = [f"fuzzyrules.{package}" + ("" if p.stem == "__init__" else f".{p.stem}")
                  for package in ("compile", "typereduce") for p in (ROOT / "fuzzyrules" / package).glob("*.py")]
with atheris.instrument_imports(include=["fuzzyrules"], exclude=UNINSTRUMENTED):  # exclude takes exact names
    from tests.robustness import harness

SEEDS = {"rules": [*sorted((ROOT / "rules").glob("*.rules")), *sorted((ROOT / "tests" / "cases").glob("*.rules"))],
         "scenario": sorted((ROOT / "scenarios").glob("*.toml"))}


def _target(name: str):
    check = harness.check_rules_text if name == "rules" else harness.check_scenario_text

    def one_input(data: bytes) -> None:
        text = atheris.FuzzedDataProvider(data).ConsumeUnicodeNoSurrogates(len(data))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # numpy overflow warnings on extreme numbers are not findings
            check(text)

    return one_input


def main() -> None:
    if len(sys.argv) < 2 or sys.argv[1] not in SEEDS:
        sys.exit(f"usage: {sys.argv[0]} rules|scenario [libFuzzer options] [corpus folder]")
    name, rest = sys.argv[1], sys.argv[2:]
    if not any(not a.startswith("-") for a in rest):  # no corpus folder or input file given
        corpus = ROOT / "out" / "fuzz-corpus" / name
        if not corpus.is_dir():
            corpus.mkdir(parents=True)
            for seed in SEEDS[name]:
                shutil.copy(seed, corpus / seed.name)
        rest.append(str(corpus))
    if not any(a.startswith("-artifact_prefix=") for a in rest):  # crash files go to out/, not the checkout
        crashes = ROOT / "out" / "fuzz-crashes"
        crashes.mkdir(parents=True, exist_ok=True)
        rest.insert(0, f"-artifact_prefix={crashes}/")
    atheris.Setup([sys.argv[0], *rest], _target(name))
    atheris.Fuzz()


if __name__ == "__main__":
    main()
