"""Counter-based random numbers: every draw is a pure function of (seed, stream, step, channel).

A simulation must be bit-identical for a seed, and a robot's noise must not depend on which other robots
share its batch or on how many channels are drawn. So there is no generator state: the draw for robot i is

    bits = h(h(h(h(h(seed_i) ^ stream) ^ step) ^ channel) ^ tag),

where ``h(z)`` is the splitmix64 finaliser of ``z + 0x9E3779B97F4A7C15`` (a bijection of uint64 with good
avalanche), and ``tag`` separates the uniform draws from the two uniforms behind each normal draw. Use a
different ``stream`` per noise source (IR, wheels, target measurement, ...) and the step counter as
``step``. Everything is uint64 arithmetic modulo 2**64 in numpy, batch-first, with no loop over robots.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["normal", "uniform"]

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_TAG_UNIFORM, _TAG_RADIUS, _TAG_ANGLE = 0, 1, 2


def _mix(z: np.ndarray) -> np.ndarray:
    """splitmix64: ``z += golden; z = (z ^ z>>30) M1; z = (z ^ z>>27) M2; z ^ z>>31`` (mod 2**64)."""
    with np.errstate(over="ignore"):
        z = z + _GOLDEN
        z = (z ^ (z >> np.uint64(30))) * _M1
        z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


def _counter(name: str, value: int) -> np.uint64:
    if not 0 <= int(value) < 2**64:
        raise ValueError(f"expected {name} in [0, 2**64), but got {value}")
    return np.uint64(int(value))


def _seeds(seed: ArrayLike) -> np.ndarray:
    s = np.asarray(seed)
    if s.dtype != np.uint64:
        if not np.issubdtype(s.dtype, np.integer) or np.any(s < 0):
            raise ValueError(f"expected non-negative integer seeds, but got {s.dtype} {s.ravel()[:4]}")
        s = s.astype(np.uint64)
    return s.reshape(-1)


_MASK, _GOLDEN_INT, _M1_INT, _M2_INT = 2**64 - 1, int(_GOLDEN), int(_M1), int(_M2)


def _mix_int(z: int) -> int:
    """`_mix` of one value in Python integers (the same bits: exact arithmetic, reduced mod 2**64)."""
    z = (z + _GOLDEN_INT) & _MASK
    z = ((z ^ (z >> 30)) * _M1_INT) & _MASK
    z = ((z ^ (z >> 27)) * _M2_INT) & _MASK
    return z ^ (z >> 31)


def _uniform_one(seed: int, stream: int, step: int, channels: int, tag: int) -> np.ndarray:
    """`_uniform` of one robot: a one-robot simulation draws every tick, and the dozens of numpy calls on
    1-element arrays cost more than these integer operations (then the same float64 operations)."""
    h = _mix_int(_mix_int(_mix_int(seed) ^ stream) ^ step)
    return np.array([[((_mix_int(_mix_int(h ^ c) ^ tag) >> 11) + 0.5) * 2.0**-53 for c in range(channels)]])


def _uniform(seed: ArrayLike, stream: int, step: int, channels: int, tag: int) -> np.ndarray:
    """(N, channels) floats ``(k + 1/2) 2**-53`` in (0, 1) from the top 53 bits of the hash."""
    if channels < 0:
        raise ValueError(f"expected channels >= 0, but got {channels}")
    seeds, stream, step = _seeds(seed), _counter("stream", stream), _counter("step", step)
    if seeds.shape == (1,):
        return _uniform_one(int(seeds[0]), int(stream), int(step), channels, tag)
    h = _mix(_mix(_mix(seeds) ^ stream) ^ step)
    ch = np.arange(channels, dtype=np.uint64)
    bits = _mix(_mix(h[:, None] ^ ch[None, :]) ^ np.uint64(tag))
    return ((bits >> np.uint64(11)).astype(np.float64) + 0.5) * 2.0**-53


def uniform(seed: ArrayLike, stream: int, step: int, channels: int) -> np.ndarray:
    """Uniform draws in the open interval (0, 1), one row per robot.

    Args:
        seed: (N,) uint64 (or non-negative ints), one seed per robot.
        stream: noise source id, >= 0.
        step: time-step counter, >= 0.
        channels: number of draws per robot.

    Returns:
        (N, channels) float64 in (0, 1); entry (i, c) depends only on (seed[i], stream, step, c).
    """
    return _uniform(seed, stream, step, channels, _TAG_UNIFORM)


def normal(seed: ArrayLike, stream: int, step: int, channels: int) -> np.ndarray:
    """Standard normal draws by Box-Muller: ``z = sqrt(-2 ln u1) cos(2 pi u2)``.

    ``u1``, ``u2`` are independent uniforms in (0, 1) (separate hash tags), so ``z`` is finite; only the
    cosine branch is used, so entry (i, c) does not depend on ``channels``.

    Args:
        seed: (N,) uint64 (or non-negative ints), one seed per robot.
        stream: noise source id, >= 0.
        step: time-step counter, >= 0.
        channels: number of draws per robot.

    Returns:
        (N, channels) float64, N(0, 1); entry (i, c) depends only on (seed[i], stream, step, c).
    """
    u1 = _uniform(seed, stream, step, channels, _TAG_RADIUS)
    u2 = _uniform(seed, stream, step, channels, _TAG_ANGLE)
    return np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * u2)
