"""numpy's own float64 `exp` loop, callable from compiled code: the one-point path's exponentials.

The batch path exponentiates membership exponents with `np.exp`, whose SIMD loop (AVX-512 here) differs
from libm's `exp` (numba's `math.exp`) in the last bit of about 5 % of values. A one-point path that must give
the batch path's bits calls numpy's loop itself: its address is read from the ufunc's public C structure
(`PyUFuncObject.functions`, the table Cython's `numpy.ufunc` declaration exposes), bound to a symbol with
`llvmlite.binding.add_symbol`, and declared to numba as an external function, so compiled code calling it
stays cacheable (the address is resolved each time the code is loaded, not baked into it).

`available()` checks, once, that the structure reads as expected and that the loop gives `np.exp`'s bits
on a fixed vector of awkward values; when it does not, callers keep to the batch path.
"""

from __future__ import annotations

import ctypes
import functools

import numpy as np

from fuzzyrules import _jit
from fuzzyrules._jit import jit

SYMBOL = "fuzzyrules_numpy_exp_f64"
NPY_DOUBLE = 12  # numpy's type number of float64

# PyUFuncObject (numpy/ufuncobject.h): PyObject_HEAD; int nin, nout, nargs, identity;
# PyUFuncGenericFunction *functions; void *const *data; int ntypes, reserved1; const char *name, *types
_HEAD = 2 * ctypes.sizeof(ctypes.c_void_p)
_FUNCTIONS = _HEAD + 4 * ctypes.sizeof(ctypes.c_int)
_DATA = _FUNCTIONS + ctypes.sizeof(ctypes.c_void_p)
_NTYPES = _DATA + ctypes.sizeof(ctypes.c_void_p)
_NAME = _NTYPES + 2 * ctypes.sizeof(ctypes.c_int)
_TYPES = _NAME + ctypes.sizeof(ctypes.c_void_p)


def _loop_address() -> int | None:
    """The address of np.exp's first float64 -> float64 inner loop (the one numpy dispatches to), or None."""
    base = id(np.exp)
    read = lambda offset, kind: kind.from_address(base + offset).value  # noqa: E731
    ntypes = read(_NTYPES, ctypes.c_int)
    if ntypes != len(np.exp.types) or ctypes.string_at(read(_NAME, ctypes.c_void_p)) != b"exp":
        return None
    types = ctypes.string_at(read(_TYPES, ctypes.c_void_p), 2 * ntypes)
    first = next((i for i in range(ntypes) if types[2 * i] == types[2 * i + 1] == NPY_DOUBLE), None)
    if first is None or np.exp.types[first] != "d->d" or read(_DATA, ctypes.c_void_p) is None:
        return None
    data = ctypes.c_void_p.from_address(read(_DATA, ctypes.c_void_p) + first * ctypes.sizeof(ctypes.c_void_p))
    if data.value is not None:  # numpy's float64 exp loop takes no data: anything else is not that loop
        return None
    return ctypes.c_void_p.from_address(read(_FUNCTIONS, ctypes.c_void_p) + first * ctypes.sizeof(ctypes.c_void_p)).value


def _declare():
    """Bind the symbol and return numba's declaration of the loop ``void (char **args, npy_intp *dims,
    npy_intp *steps, void *data)`` (the pointers passed as integers), or None."""
    address = _loop_address()
    if address is None:
        return None
    import llvmlite.binding as llvm
    from numba import types

    llvm.add_symbol(SYMBOL, address)
    return types.ExternalFunction(SYMBOL, types.void(types.intp, types.intp, types.intp, types.intp))


LOOP = _declare() if _jit.ENABLED else None


if LOOP is not None:
    @jit
    def exp_inplace(x, start, stop, call):
        """x[start:stop, 0] = exp(x[start:stop, 0]) by numpy's loop; x is C-contiguous (rows, 1) float64.

        `call` is scratch (5,) int64: the loop's argument pointers, its length and its two strides.
        """
        exp_flat(x.ctypes.data, start, stop, call)

    @jit
    def exp_flat(data, start, stop, call):
        """The float64 values ``start:stop`` at address `data` (contiguous) = their exp, by numpy's loop."""
        n = stop - start
        if n <= 0:
            return
        address = data + 8 * start
        call[0] = address  # input
        call[1] = address  # output, in place (elementwise: numpy's own np.exp(a, out=a))
        call[2] = n
        call[3] = 8
        call[4] = 8
        base = call.ctypes.data
        LOOP(base, base + 16, base + 24, 0)


@functools.cache
def available() -> bool:
    """True when compiled code can call numpy's exp loop and it gives np.exp's bits (checked once)."""
    if LOOP is None:
        return False
    rng = np.random.default_rng(20)
    x = np.concatenate([[0.0, -0.0, 1e-300, -1e-17, 5e-324, -708.4, -745.1, -745.2, -1000.0, 709.7, 710.0,
                         np.inf, -np.inf], -rng.uniform(0, 60, 4000), rng.uniform(-800, 800, 4000)])
    with np.errstate(over="ignore"):
        want = np.exp(x)
    got = x.reshape(-1, 1).copy()
    exp_inplace(got, 0, x.size, np.empty(5, np.int64))
    single = x[7:8].reshape(1, 1).copy()  # one value alone: the loop's remainder handling
    exp_inplace(single, 0, 1, np.empty(5, np.int64))
    return bool(np.array_equal(got.ravel().view(np.int64), want.view(np.int64))
                and single[0, 0] == want[7])
