"""COLREGs encounters on straight kinematic tracks (no physics): the
classification of rules 13-15 and the scoring of rules 14, 16 and 17, and a
head-on encounter through the env."""

import math

import numpy as np
import pytest

from boat_gym.multi.colregs import (
    GIVE_WAY,
    HEAD_ON,
    OVERTAKEN,
    OVERTAKING,
    STAND_ON,
    ColregsConfig,
    EncounterTracker,
    cpa,
    relative_bearing,
)

DT = 0.1


def _run(p0, v0, steps=400, turn=None):
    """Two vessels on straight tracks (``turn``: optional (vessel, step, new
    velocity)); returns the onset roles and the per-vessel verdicts."""
    t = EncounterTracker(1, 2, ColregsConfig())
    p, v = np.array(p0, float), np.array(v0, float)
    roles, verdict = None, None
    for k in range(steps):
        if turn is not None and k == turn[1]:
            v[turn[0]] = turn[2]
        p = p + v * DT
        psi = np.arctan2(v[:, 1], v[:, 0])
        out = t.update(p[None], v[None], psi[None], np.ones((1, 2), bool))
        if out["started"].any() and roles is None:
            roles = (int(out["role"][0, 0, 1]), int(out["role"][0, 1, 0]))
        if out["resolved"].any():
            verdict = (bool(out["violated"][0, 0, 1]), bool(out["violated"][0, 1, 0]))
            break
    return roles, verdict


def test_cpa_and_bearing():
    t, d = cpa(np.array([60.0, 3.0]), np.array([-6.0, 0.0]))
    assert t == pytest.approx(10.0) and d == pytest.approx(3.0)
    t, d = cpa(np.array([10.0, 0.0]), np.array([1.0, 0.0]))  # opening: the CPA is now
    assert t < 0 and d == pytest.approx(10.0)
    # heading north, a target due east is 90 deg to starboard (negative)
    assert relative_bearing(np.array([5.0, 0.0]), math.pi / 2) == pytest.approx(-math.pi / 2)


@pytest.mark.parametrize("offset, compliant", [(3.0, True), (-3.0, False)])
def test_head_on_port_to_port_is_compliant_starboard_to_starboard_is_not(offset, compliant):
    # A eastbound from the origin, B westbound 60 m ahead, `offset` m north of
    # A's track: north of A is A's port side, and A (south of B) is on B's
    # port side too when offset > 0
    roles, verdict = _run([[0.0, 0.0], [60.0, offset]], [[3.0, 0.0], [-3.0, 0.0]])
    assert roles == (HEAD_ON, HEAD_ON)
    assert verdict == ((not compliant), (not compliant))


def test_crossing_roles_follow_the_starboard_side():
    # A eastbound; B northbound coming from A's starboard side (south-east)
    roles, _ = _run([[0.0, 0.0], [40.0, -40.0]], [[3.0, 0.0], [0.0, 3.0]])
    assert roles == (GIVE_WAY, STAND_ON)


def test_give_way_passing_astern_is_compliant_crossing_ahead_is_not():
    # B (stand-on, heading north) crosses A's track; A gives way. If A slows
    # hard early it passes astern of B; at full speed it crosses ahead.
    base = ([[0.0, 0.0], [30.0, -30.0]], [[3.0, 0.0], [0.0, 2.9]])
    _, ahead = _run(*base, turn=(0, 10, [4.5, 0.0]))  # A speeds up: crosses ahead of B
    _, astern = _run(*base, turn=(0, 10, [1.0, -0.6]))  # A slows and bears away: astern
    assert ahead[0] is True
    assert astern[0] is False
    assert ahead[1] is False and astern[1] is False  # B kept course and speed


def test_stand_on_that_turns_away_early_violates():
    base = ([[0.0, 0.0], [40.0, -40.0]], [[3.0, 0.0], [0.0, 3.0]])
    _, verdict = _run(*base, turn=(1, 20, [-2.0, 2.0]))  # B turns 45 deg to port far out
    assert verdict[1] is True


def test_overtaking_roles_and_passing_distance():
    # A astern of B on the same course, twice as fast, 1 m (close) or 14 m off
    close, v_close = _run([[0.0, 0.0], [30.0, 1.0]], [[4.0, 0.0], [2.0, 0.0]])
    assert close == (OVERTAKING, OVERTAKEN)
    assert v_close == (True, False)  # 1 m is not keeping out of the way
    # wide: the predicted CPA exceeds the safe distance: no encounter at all
    wide, _ = _run([[0.0, 0.0], [30.0, 14.0]], [[4.0, 0.0], [2.0, 0.0]])
    assert wide is None


def test_env_classifies_a_head_on_encounter():
    pytest.importorskip("pettingzoo")  # the `multi` extra
    from boat_gym import multi

    env = multi.parallel_env("crossing", num_boats=2, sea_state=0, wake=False)
    starts = np.array([[0.0, 0.0], [70.0, 3.0]])
    goals = np.array([[80.0, 0.0], [-10.0, 3.0]])
    env.reset(seed=0, options={"starts": starts, "goals": goals, "speeds": [3.0, 3.0]})
    onset = None
    for _ in range(150):
        _, _, term, trunc, info = env.step(
            {a: np.array([0.6, 0.0], np.float32) for a in env.agents}
        )
        enc = env.task.last_encounters
        if onset is None and enc["started"].any():
            onset = enc["role"][0].copy()
        if info["boat_0"]["encounters_resolved"] or not env.agents:
            break
    assert onset[0, 1] == HEAD_ON and onset[1, 0] == HEAD_ON
    # B passed 3 m north of A: port to port, no violation; the bonus is paid
    assert info["boat_0"]["encounters_resolved"] == 1
    assert info["boat_0"]["colregs_violations"] == 0
    assert info["boat_0"]["reward_colregs"] == pytest.approx(env.task.config.colregs_bonus)
