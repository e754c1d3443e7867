"""Behaviour the paper's controllers must have by design (PAPER-NOTES 2.2-2.3), for T1 and IT2."""

from __future__ import annotations

import numpy as np
import pytest

import fuzzyrules

from .conftest import RULES_DIR

KINDS = ("t1", "it2")
FAR = 60.0  # the largest distance estimate the simulator produces


@pytest.fixture(scope="module")
def attraction():
    return fuzzyrules.load(RULES_DIR / "attraction.rules")


@pytest.fixture(scope="module")
def avoidance():
    return fuzzyrules.load(RULES_DIR / "avoidance.rules")


def grid():
    d, phi = np.meshgrid(np.linspace(0, 700, 57), np.linspace(-np.pi / 2, np.pi / 2, 61), indexing="ij")
    return d, phi


@pytest.mark.parametrize("kind", KINDS)
def test_attraction_is_mirror_symmetric(attraction, kind):
    ev = fuzzyrules.compile(attraction, "attraction", kind)
    d, phi = grid()
    out, mirrored = ev.evaluate({"d": d, "phi": phi}), ev.evaluate({"d": d, "phi": -phi})
    np.testing.assert_allclose(out["VR"], mirrored["VL"], rtol=0, atol=1e-12)


@pytest.mark.parametrize("kind", KINDS)
def test_attraction_turns_toward_the_target(attraction, kind):
    """phi > 0 (target on the left) gives VR > VL, phi < 0 the reverse, phi = 0 goes straight."""
    ev = fuzzyrules.compile(attraction, "attraction", kind)
    d, phi = grid()
    out = ev.evaluate({"d": d, "phi": phi})
    turn = out["VR"] - out["VL"]
    assert np.all(turn[phi > 1e-9] > 0)
    assert np.all(turn[phi < -1e-9] < 0)
    np.testing.assert_allclose(turn[np.abs(phi) < 1e-12], 0, atol=1e-12)


def test_attraction_t1_slows_down_near_the_target(attraction):
    """T1: the forward speed (VR + VL) / 2 never grows as d shrinks, at every bearing."""
    ev = fuzzyrules.compile(attraction, "attraction", "t1")
    d, phi = grid()
    out = ev.evaluate({"d": d, "phi": phi})
    speed = (out["VR"] + out["VL"]) / 2
    assert np.all(np.diff(speed, axis=0) >= -1e-9)
    assert speed[0, 30] < speed[-1, 30]  # at phi = 0: slower at d = 0 than at d = 700


def test_attraction_it2_slows_down_from_row_to_row(attraction):
    """IT2: the speed grows from each row's term centre to the next, VS -> S -> M -> L.

    Rows L and VL conclude the same terms, so from 525 to 700 mm the speed is flat in T1. IT2 is not
    exactly flat there: the lower/upper firings of the two rows still move with d and the type
    reduction follows them (measured: up to 0.48 mm/s backwards near d = 675, phi = -1.47).
    """
    ev = fuzzyrules.compile(attraction, "attraction", "it2")
    d, phi = np.meshgrid([0.0, 175.0, 350.0, 525.0, 700.0], np.linspace(-np.pi / 2, np.pi / 2, 61), indexing="ij")
    out = ev.evaluate({"d": d, "phi": phi})
    speed = (out["VR"] + out["VL"]) / 2
    assert np.all(np.diff(speed[:4], axis=0) > 0)
    assert np.all(speed[4] - speed[3] > -0.5)


def avoid(ev, distances: dict[int, float], tie: float = 1.0):
    inputs = {f"d{i}": distances.get(i, FAR) for i in range(8)}
    inputs["tie"] = tie
    return {k: float(v) for k, v in ev.evaluate(inputs).items()}


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize(
    "seen,                        expected_turn",
    [
        ({0: 10, 1: 12},          "right"),   # obstacle on the left side
        ({2: 10},                 "right"),   # front-left sensor only
        ({1: 20, 2: 15},          "right"),
        ({4: 12, 5: 10},          "left"),    # obstacle on the right side
        ({3: 10},                 "left"),
        ({3: 15, 4: 20},          "left"),
    ],
)
def test_avoidance_turns_away_from_the_obstacle(avoidance, kind, seen, expected_turn):
    out = avoid(fuzzyrules.compile(avoidance, "avoidance", kind), seen)
    assert (out["VR"] < out["VL"]) if expected_turn == "right" else (out["VR"] > out["VL"]), out


@pytest.mark.parametrize("kind", KINDS)
def test_avoidance_front_obstacle_spins_toward_the_latched_side(avoidance, kind):
    ev = fuzzyrules.compile(avoidance, "avoidance", kind)
    left, right = avoid(ev, {2: 10, 3: 10}, tie=1.0), avoid(ev, {2: 10, 3: 10}, tie=-1.0)
    assert left["VR"] > 0 > left["VL"]  # target on the left: spin left
    assert right["VL"] > 0 > right["VR"]
    assert left["VR"] == pytest.approx(right["VL"], abs=1e-12)  # mirror images


@pytest.mark.parametrize("kind", KINDS)
def test_avoidance_free_space_drives_straight_ahead(avoidance, kind):
    out = avoid(fuzzyrules.compile(avoidance, "avoidance", kind), {})
    assert out["VR"] == pytest.approx(out["VL"], abs=1e-12) and out["VR"] > 40


def test_avoidance_t1_reaches_the_designed_levels(avoidance):
    """T1 at full memberships gives the table values exactly: VR = -20 + 80 I_tL, VL = -20 + 80 I_tR."""
    ev = fuzzyrules.compile(avoidance, "avoidance", "t1")
    free, blocked_left = avoid(ev, {}), avoid(ev, {0: 10, 1: 10})
    assert (free["I_left"], free["I_tL"], free["VR"]) == pytest.approx((0.1, 0.9, 52.0), abs=1e-12)
    # two left sensors High: the left group is H; the left side is not free (I_tL = L), the right is
    assert (blocked_left["I_left"], blocked_left["I_tL"], blocked_left["I_tR"]) == pytest.approx((0.9, 0.1, 0.9))
    assert (blocked_left["VR"], blocked_left["VL"]) == pytest.approx((-12.0, 52.0), abs=1e-12)
    # front and back blocked on both sides: stop (S = 0.25 -> both wheels 0)
    trapped = avoid(ev, {0: 10, 2: 10, 3: 10, 5: 10, 6: 10, 7: 10})
    assert (trapped["VR"], trapped["VL"]) == pytest.approx((0.0, 0.0), abs=1e-12)


def test_editing_one_table_cell_changes_exactly_its_outputs(tmp_path):
    """Cell (d is M, phi is Z): VR F -> M. VL must not move anywhere; VR only where that rule fires."""
    text = (RULES_DIR / "attraction.rules").read_text()
    row = "        M     NS/M    S/F     M/F     F/F     F/M     F/S     M/NS"
    assert row in text
    edited = tmp_path / "attraction.rules"
    edited.write_text(text.replace(row, row.replace("F/F ", "M/F ")))
    for kind in KINDS:
        before = fuzzyrules.compile(fuzzyrules.load(RULES_DIR / "attraction.rules"), "attraction", kind)
        after = fuzzyrules.compile(fuzzyrules.load(edited), "attraction", kind)
        d, phi = grid()
        a, b = before.evaluate({"d": d, "phi": phi}), after.evaluate({"d": d, "phi": phi})
        assert np.array_equal(a["VL"], b["VL"])
        # M's support (IT2: its upper MF, 1.2 x wider) is where the edited rule can fire
        half = 175 * (1.2 if kind == "it2" else 1.0)
        fires = np.abs(d - 350) < half
        # where the edited rule does not fire VR is unchanged: bit for bit in T1; in IT2 to rounding, as a
        # zero joins another consequent's (pairwise) sum
        np.testing.assert_allclose(a["VR"][~fires], b["VR"][~fires], rtol=0, atol=1e-12)
        if kind == "t1":
            assert np.array_equal(a["VR"][~fires], b["VR"][~fires])
        assert np.all(b["VR"][fires] < a["VR"][fires])  # F (60) became M (40): VR can only drop
