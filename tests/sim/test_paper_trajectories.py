"""The three paper scenarios' `trajectory.csv`, byte for byte: the sha256 recorded from the code before issue 15.

A restructuring must not move a single digit of `fuzzy simulate fig13|fig14|fig15 -t t1|it2` (seed 0, robust
preset). The three scenarios run as one lockstep batch, which gives the same bytes as three separate runs
(seeds are per robot); the CSV text is the one the CLI writes.
"""

from __future__ import annotations

import hashlib

import pytest

from fuzzyrules.sim.loop import Options, simulate
from fuzzyrules_cli.simulate import load, trajectory_csv

SCENARIOS = ("fig13_safe_circle", "fig14_circle_obstacles", "fig15_sine_obstacles")
# sha256sum out/NAME-KIND/trajectory.csv after `fuzzy simulate NAME -t KIND -o out/NAME-KIND` at commit 18391ca
DIGESTS = {
    "t1": ("259e6db3dd5582559cecd1cc41e3f949e557bb4863867d6fb0974af707bf0364",
           "968b8729d4d3471ff8597bd97bcf3afdc45d1086fd654616b5a725fcb40b240d",
           "e56b0064656c7d112d12d8313ad2dbf35eabcf8c7a9598d31508203ad5c94f61"),
    "it2": ("497be83c7a01668fa5ef7f0f09e6f1ae071f46f3b469ca55018f02a333addf9e",
            "79b3f5219655018d6ae0454ff5e77616455cab3e530ce747182ba6cd45490c34",
            "effc13fdc20ba2b4b0caa91b103764e55fcce66544848a66a99d3dfc90a599f0"),
}


@pytest.mark.parametrize("kind", sorted(DIGESTS))
def test_paper_trajectories_are_byte_identical(kind):
    result = simulate([load(name) for name in SCENARIOS], [0] * len(SCENARIOS), Options(kind=kind))
    got = tuple(hashlib.sha256(trajectory_csv(result, i).encode()).hexdigest() for i in range(len(SCENARIOS)))
    assert dict(zip(SCENARIOS, got)) == dict(zip(SCENARIOS, DIGESTS[kind]))
