"""Counter-based noise: determinism, batch independence, distinct counters, and distribution checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzyrules.sim.noise import normal, uniform

SEEDS = np.array([0, 1, 2, 12345, 2**63, 2**64 - 1], dtype=np.uint64)


@pytest.mark.parametrize("draw", [uniform, normal])
def test_deterministic(draw):
    a, b = draw(SEEDS, 3, 17, 5), draw(SEEDS.copy(), 3, 17, 5)
    assert a.shape == (6, 5) and a.dtype == np.float64
    assert a.tobytes() == b.tobytes()


@pytest.mark.parametrize("draw", [uniform, normal])
def test_independent_of_batch_composition_and_channel_count(draw):
    batch = draw(SEEDS, 2, 99, 8)
    for i, s in enumerate(SEEDS):
        assert draw(np.array([s]), 2, 99, 8).tobytes() == batch[i : i + 1].tobytes()
    shuffled = draw(SEEDS[::-1], 2, 99, 8)
    assert shuffled[::-1].tobytes() == batch.tobytes()
    assert draw(SEEDS, 2, 99, 3).tobytes() == np.ascontiguousarray(batch[:, :3]).tobytes()


@pytest.mark.parametrize("draw", [uniform, normal])
def test_every_counter_changes_the_draws(draw):
    base = draw(SEEDS, 1, 10, 4)
    for other in (draw(SEEDS + np.uint64(1), 1, 10, 4), draw(SEEDS, 2, 10, 4), draw(SEEDS, 1, 11, 4)):
        assert np.all(other != base)
    assert len(np.unique(base)) == base.size  # channels and seeds differ too


def test_uniform_and_normal_streams_are_separate():
    u = uniform(SEEDS, 0, 0, 4)
    z = normal(SEEDS, 0, 0, 4)
    assert np.all((u > 0) & (u < 1))
    assert not np.any(np.isclose(u, z))


def test_uniform_open_interval_and_flat():
    u = uniform(np.arange(1000, dtype=np.uint64), 5, 3, 100).ravel()
    assert np.all((u > 0.0) & (u < 1.0))
    counts = np.histogram(u, bins=10, range=(0.0, 1.0))[0]
    assert np.all(np.abs(counts - 1e4) < 500)  # ~5 sigma of a binomial(1e5, 0.1)


def test_normal_moments_and_ks():
    z = normal(np.arange(1000, dtype=np.uint64), 7, 42, 100).ravel()  # 1e5 draws
    assert np.all(np.isfinite(z))
    assert abs(z.mean()) < 0.02
    assert abs(z.var() - 1.0) < 0.02
    x = np.sort(z)
    cdf = 0.5 * (1.0 + np.array([math.erf(v / math.sqrt(2.0)) for v in x]))
    n = len(x)
    gap = max(np.max(np.arange(1, n + 1) / n - cdf), np.max(cdf - np.arange(n) / n))
    assert gap < 0.01


def test_normal_across_steps_is_uncorrelated():
    seeds = np.arange(20000, dtype=np.uint64)
    a, b = normal(seeds, 0, 0, 1)[:, 0], normal(seeds, 0, 1, 1)[:, 0]
    assert abs(np.corrcoef(a, b)[0, 1]) < 0.03


def test_bad_counters_raise():
    with pytest.raises(ValueError, match="step"):
        uniform(SEEDS, 0, -1, 2)
    with pytest.raises(ValueError, match="seeds"):
        uniform(np.array([-1]), 0, 0, 2)
    assert uniform(3, 0, 0, 2).shape == (1, 2)  # a scalar seed is a batch of one


def test_one_robot_path_gives_the_batch_paths_bits():
    # a one-robot batch draws through Python integers (noise._uniform_one), a larger one through numpy
    from fuzzyrules.sim import noise

    rng = np.random.default_rng(7)
    seeds = np.concatenate([SEEDS, rng.integers(0, 2**63, 200, dtype=np.uint64) * np.uint64(2) + np.uint64(1)])
    for stream, step in [(0, 0), (1, 17), (4, 2**40), (2**64 - 1, 2**64 - 1), (3, int(rng.integers(2**62)))]:
        for draw in (uniform, normal):
            batch = draw(seeds, stream, step, 8)
            for i in range(0, len(seeds), 7):
                assert draw(seeds[i:i + 1], stream, step, 8).tobytes() == batch[i:i + 1].tobytes()
    # splitmix64's published first output for state 0
    assert noise._mix_int(0) == int(noise._mix(np.array([0], dtype=np.uint64))[0]) == 0xE220A8397B1DCDAF
    assert uniform(np.array([5]), 1, 2, 0).shape == (1, 0)
