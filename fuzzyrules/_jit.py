"""Optional numba JIT: `jit` compiles a kernel when numba is importable, else leaves it plain Python.

Every jitted kernel has a numpy twin doing the same IEEE operations in the same order, so results are
bit-identical with or without numba (tests check it). `FUZZYRULES_JIT=0` turns the JIT off.
"""

from __future__ import annotations

import os

try:
    if os.environ.get("FUZZYRULES_JIT", "1") == "0":
        raise ImportError("disabled by FUZZYRULES_JIT=0")
    import numba
except ImportError:  # numba missing or disabled: the numpy paths are used instead
    numba = None

ENABLED = numba is not None
"""True when kernels run compiled; callers pick their numpy twin otherwise."""


def jit(fn):
    """Compile `fn` in nopython mode with an on-disk cache.

    No fastmath (IEEE results, no FMA contraction); numpy's error model (x / 0 is inf, as in numpy, not
    an exception).
    """
    if numba is None:
        return fn
    return numba.njit(cache=True, nogil=True, error_model="numpy")(fn)
