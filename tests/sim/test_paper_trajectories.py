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
# sha256sum out/NAME-KIND/trajectory.csv after `fuzzy simulate NAME -t KIND -o out/NAME-KIND` at commit 18391ca;
# fig14 and fig15 re-recorded in issue 14's free-way round (the robust stack attracts beside an obstacle when
# the way toward the target is free: same outcomes and finish times; with robust.WAY = 0 the old digests,
# 968b8729 / e56b0064 (T1) and 79b3f521 / effc13fd (IT2), come back bit for bit)
DIGESTS = {
    "t1": ("259e6db3dd5582559cecd1cc41e3f949e557bb4863867d6fb0974af707bf0364",
           "1c3191885e722192f080831eac4f016a92d0fed334b4a2f24c83d3f4fb940c63",
           "49c750246139e1e55e6ec2d112920693bf156a29ab12737d2ec04e049f075589"),
    "it2": ("497be83c7a01668fa5ef7f0f09e6f1ae071f46f3b469ca55018f02a333addf9e",
            "96416f22210bf6048372a8e49e66ae1a05afab5105758f7062e71830cbd83e14",
            "f001e966a77c2725026f5e40a5216e1f6eeefe01ad60dcdd8e72cfcaeb167780"),
}


@pytest.mark.parametrize("kind", sorted(DIGESTS))
def test_paper_trajectories_are_byte_identical(kind):
    result = simulate([load(name) for name in SCENARIOS], [0] * len(SCENARIOS), Options(kind=kind))
    got = tuple(hashlib.sha256(trajectory_csv(result, i).encode()).hexdigest() for i in range(len(SCENARIOS)))
    assert dict(zip(SCENARIOS, got)) == dict(zip(SCENARIOS, DIGESTS[kind]))
