"""Hull contact: the separating-axis test of oriented boxes against
analytic gaps, and the env terminating both boats of a contact."""

import math

import numpy as np
import pytest

from boat_gym.multi.collision import HullBox, boxes_overlap, collisions


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


H = np.array([2.0, 0.5, 0.3])  # half extents of a 4 x 1 x 0.6 m box


def _overlap(c2, r2, r1=np.eye(3)):
    return bool(boxes_overlap(np.zeros((1, 3)), r1[None], H, np.asarray(c2)[None], r2[None], H)[0])


@pytest.mark.parametrize("gap, hit", [(-1e-3, True), (0.0, True), (1e-3, False), (0.5, False)])
def test_side_by_side_boxes_touch_at_zero_gap(gap, hit):
    # parallel, beam to beam: contact when the centres are 2 * 0.5 m apart
    assert _overlap([0.0, 1.0 + gap, 0.0], np.eye(3)) is hit
    # bow to stern: 2 * 2 m
    assert _overlap([4.0 + gap, 0.0, 0.0], np.eye(3)) is hit


@pytest.mark.parametrize("gap, hit", [(-1e-3, True), (1e-3, False)])
def test_crossed_boxes(gap, hit):
    # the second box turned 90 deg, its bow pointing at the first's side:
    # contact at centre distance 0.5 (half beam) + 2 (half length)
    assert _overlap([0.0, 2.5 + gap, 0.0], _rz(math.pi / 2)) is hit


@pytest.mark.parametrize("gap, hit", [(-1e-3, True), (1e-3, False)])
def test_corner_on_face(gap, hit):
    # a box turned 45 deg, its corner (-2, 0.5) (body) pointing along -x at
    # the middle of the first box's bow face (x = 2): the corner lies
    # (2 + 0.5) / sqrt(2) behind and (2 - 0.5) / sqrt(2) to the right of its centre
    a = math.pi / 4
    reach = 2.0 * math.cos(a) + 0.5 * math.sin(a)
    side = 2.0 * math.sin(a) - 0.5 * math.cos(a)
    assert _overlap([2.0 + reach + gap, side, 0.0], _rz(a)) is hit


def _quat_matrix(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def test_separating_axes_agree_with_a_linear_programme():
    """For random poses the box test equals exact polytope intersection: is
    there a point with |R_k^T (x - c_k)| <= h_k for both boxes (an LP)?"""
    from scipy.optimize import linprog

    rng = np.random.default_rng(1)
    n, agree = 150, 0
    c2 = rng.uniform(-3.0, 3.0, (n, 3)) * [1.0, 0.6, 0.3]
    r2 = np.stack([_quat_matrix(rng.normal(size=4)) for _ in range(n)])
    sat = boxes_overlap(np.zeros((n, 3)), np.broadcast_to(np.eye(3), (n, 3, 3)), H, c2, r2, H)
    for k in range(n):
        a = np.concatenate([np.eye(3), -np.eye(3), r2[k].T, -r2[k].T])
        b = np.concatenate([H, H, H + r2[k].T @ c2[k], H - r2[k].T @ c2[k]])
        # maximise the slack s: A x + s <= b; the boxes overlap iff s >= 0
        res = linprog(
            [0, 0, 0, -1], A_ub=np.column_stack([a, np.ones(12)]), b_ub=b,
            bounds=[(None, None)] * 3 + [(None, 10.0)],
        )  # fmt: skip
        slack = -res.fun
        if abs(slack) < 1e-6:
            continue  # touching within round-off: either answer is right
        assert bool(sat[k]) == (slack > 0), (k, slack)
        agree += 1
    assert agree > 0.9 * n
    assert 0.2 * n < sat.sum() < 0.8 * n  # both outcomes are exercised


def test_hull_box_and_contact_matrix():
    verts = np.array([[x, y, z] for x in (-2.0, 2.5) for y in (-0.5, 0.5) for z in (-0.3, 0.4)])
    box = HullBox(verts)
    np.testing.assert_allclose(box.center, [0.25, 0.0, 0.05])
    np.testing.assert_allclose(box.half, [2.25, 0.5, 0.35])
    pos = np.zeros((1, 3, 3))
    pos[0, 1] = [0.0, 0.999, 0.0]  # touches boat 0 beam to beam
    pos[0, 2] = [0.0, -1.2, 0.0]  # 0.2 m clear of boat 0
    rot = np.broadcast_to(np.eye(3), (1, 3, 3, 3))
    c = collisions(box, pos, rot, np.ones((1, 3), bool))
    assert c[0, 0, 1] and c[0, 1, 0]
    assert not c[0, 0, 2] and not c[0, 1, 2]
    # a boat that is out takes no part
    c = collisions(box, pos, rot, np.array([[True, False, True]]))
    assert not c.any()
    with pytest.raises(ValueError, match="margin"):
        HullBox(verts, margin=-1.0)


def test_env_terminates_both_boats_of_a_contact():
    pytest.importorskip("pettingzoo")  # the `multi` extra
    from boat_gym import multi

    # starts 5 cm clear of a contact: closer than the default min_separation
    env = multi.parallel_env("crossing", num_boats=3, sea_state=0, wake=False, min_separation=0.0)
    beam = 2 * env.task.box.half[1]
    starts = np.array([[0.0, 0.0], [0.0, beam + 0.05], [0.0, 30.0]])
    goals = starts + [100.0, 0.0]
    env.reset(seed=0, options={"starts": starts, "goals": goals})
    a = {ag: np.array([0.0, 0.0], np.float32) for ag in env.agents}
    _, _, term, _, info = env.step(a)
    assert not any(term.values())  # 5 cm apart: no contact
    # boat 1 steers into boat 0 (rudder to starboard)
    for _ in range(60):
        act = {ag: np.array([0.0, 0.0], np.float32) for ag in env.agents}
        if "boat_1" in act:
            act["boat_1"] = np.array([0.6, -1.0], np.float32)
        _, rew, term, _, info = env.step(act)
        if term.get("boat_1"):
            break
    assert term["boat_0"] and term["boat_1"] and not term["boat_2"]
    for ag in ("boat_0", "boat_1"):
        assert info[ag]["termination_reason"] == "collision"
        assert info[ag]["reward_collision"] == -env.task.config.collision_penalty
    assert env.agents == ["boat_2"]
