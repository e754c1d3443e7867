"""Benchmarks: the same controllers in fuzzyrules and in the installed peer libraries (`run.py`).

The peer builders translate a `fuzzyrules` model (a loaded `.rules` document) into each peer's own API, so
the agreement tests (`tests/test_benchmark_agreement.py`) and the benchmark build the very same systems.
"""
