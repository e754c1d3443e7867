"""Optional numba JIT: `jit` compiles a kernel when numba is importable, else leaves it plain Python.

Every jitted kernel has a numpy twin doing the same IEEE operations in the same order, so results are
bit-identical with or without numba (tests check it). `FUZZYRULES_JIT=0` turns the JIT off.

The compiled code is cached on disk under a directory named by a digest of every jitted module's source
(`CACHE_DIR`). numba's own cache checks only the source file of each cached function, so a kernel whose
callee in another module changed would load stale machine code calling the callee with its old argument
layout (a crash); keyed by all the sources, any change compiles everything afresh.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from fuzzyrules._cache import cache_base

try:
    if os.environ.get("FUZZYRULES_JIT", "1") == "0":
        raise ImportError("disabled by FUZZYRULES_JIT=0")
    import numba
except ImportError:  # numba missing or disabled: the numpy paths are used instead
    numba = None

ENABLED = numba is not None
"""True when kernels run compiled; callers pick their numpy twin otherwise."""

_PACKAGE = Path(__file__).resolve().parent
JITTED_MODULES = ("compile/bank.py", "compile/kernel.py", "typereduce/block.py", "robot/kernels.py",
                  "compile/numpy_exp.py", "compile/scalar.py", "compile/fused.py")
"""The modules with jitted functions (relative to the package), whose sources key the cache."""


def _cache_dir() -> str:
    """`$NUMBA_CACHE_DIR` (else the user's cache folder) / fuzzyrules-<digest of the jitted sources>."""
    digest = hashlib.sha256()
    for name in JITTED_MODULES:
        digest.update(name.encode() + b"\0" + (_PACKAGE / name).read_bytes())
    base = os.environ.get("NUMBA_CACHE_DIR") or cache_base()
    return os.path.join(base, f"numba-{digest.hexdigest()[:16]}")


CACHE_DIR = _cache_dir() if ENABLED else None


def jit(fn, nogil: bool = True):
    """Compile `fn` in nopython mode with an on-disk cache in `CACHE_DIR`, releasing the GIL (`nogil`).

    No fastmath (IEEE results, no FMA contraction); numpy's error model (x / 0 is inf, as in numpy, not
    an exception).
    """
    if numba is None:
        return fn
    # numba picks a function's cache folder when it is decorated: point it at ours for our kernels only
    previous = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = CACHE_DIR
    try:
        return numba.njit(cache=True, nogil=nogil, error_model="numpy")(fn)
    finally:
        numba.config.CACHE_DIR = previous
