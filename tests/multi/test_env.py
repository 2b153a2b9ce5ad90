"""The PettingZoo env: API and seeding, observation layout, equality with
single-agent envs for boats far apart, and one boat feeling another's wake."""

import math

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("pettingzoo")  # the `multi` extra
from pettingzoo.test import parallel_api_test, parallel_seed_test

import boat_gym  # noqa: F401
from boat_gym import multi


@pytest.mark.parametrize("task, k", [("crossing", 2), ("crossing", 5), ("race", 3)])
def test_pettingzoo_parallel_api_and_seed(task, k):
    parallel_api_test(multi.parallel_env(task, num_boats=k, max_cycles=40), num_cycles=60)
    parallel_seed_test(lambda: multi.parallel_env(task, num_boats=k, max_cycles=40))


def test_aec_wrapper_steps_every_agent_in_turn():
    from pettingzoo.test import api_test

    env = multi.env("race", num_boats=2, max_cycles=20)
    api_test(env, num_cycles=30)


def test_bad_arguments_raise():
    with pytest.raises(ValueError, match="num_boats"):
        multi.parallel_env("crossing", num_boats=7)
    with pytest.raises(ValueError, match="task"):
        multi.parallel_env("regatta", num_boats=2)
    with pytest.raises(ValueError, match="safe_distance"):
        multi.parallel_env("crossing", num_boats=2, safe_distance=-1.0)
    env = multi.parallel_env("crossing", num_boats=2, sea_state=0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="not in the episode"):
        env.step({"boat_9": np.zeros(2, np.float32)})
    with pytest.raises(ValueError, match="starts"):
        env.reset(seed=0, options={"starts": np.zeros((3, 2)), "goals": np.zeros((2, 2))})


def test_neighbour_observation_is_the_relative_state_in_the_heading_frame():
    env = multi.parallel_env("crossing", num_boats=3, sea_state=0, wake=False, num_neighbors=3)
    starts = np.array([[0.0, 0.0], [20.0, 0.0], [0.0, -50.0]])
    goals = np.array([[0.0, 100.0], [120.0, 0.0], [0.0, -150.0]])  # boat 0 heads north
    obs, _ = env.reset(
        seed=0, options={"starts": starts, "goals": goals, "speeds": [0.0, 2.0, 0.0]}
    )
    o = obs["boat_0"]
    n0 = 12 + 3 + 2
    assert o.shape == (n0 + 3 * 7,)
    # goal 100 m dead ahead
    np.testing.assert_allclose(o[12:15], [100.0, 0.0, 100.0], atol=1e-3)
    # nearest: boat 1, 20 m east = 20 m to starboard (body y < 0) of a
    # north-heading boat; it moves east at 2 m/s: vx_body 0, vy_body -2;
    # its heading is 90 deg to starboard of boat 0's
    nb = o[n0 : n0 + 7]
    np.testing.assert_allclose(nb, [0.0, -20.0, 0.0, -2.0, -1.0, 0.0, 1.0], atol=1e-4)
    # then boat 2, 50 m astern, heading south (relative heading pi)
    nb = o[n0 + 7 : n0 + 14]
    np.testing.assert_allclose(nb, [-50.0, 0.0, 0.0, 0.0, 0.0, -1.0, 1.0], atol=1e-4)
    # the third slot is padding
    assert np.all(o[n0 + 14 :] == 0.0)


def test_neighbour_cpa_entries_are_the_closest_approach_of_the_observed_motion():
    """``neighbor_cpa``: each neighbour's 7 entries as without it, then the
    time to the closest point of approach (clipped to [0, cpa_horizon]) and
    the distance at it, of the relative position and velocity it observes."""
    starts = np.array([[0.0, 0.0], [20.0, 30.0], [0.0, -50.0]])
    goals = np.array([[0.0, 100.0], [-80.0, 30.0], [0.0, -150.0]])  # 0 north, 1 west, 2 south
    opts = {"starts": starts, "goals": goals, "speeds": [3.0, 4.0, 2.0]}
    kw = dict(num_boats=3, sea_state=0, wake=False, num_neighbors=3, cpa_horizon=20.0)
    env = multi.parallel_env("crossing", neighbor_cpa=True, **kw)
    plain = multi.parallel_env("crossing", **kw)
    obs, _ = env.reset(seed=0, options=opts)
    ref, _ = plain.reset(seed=0, options=opts)
    n0 = 12 + 3 + 2
    assert obs["boat_0"].shape == (n0 + 3 * 9,)
    assert "neighbour 0 time to cpa (s)" in env.core.task.obs_names
    for a in env.agents:
        nb = obs[a][n0:].reshape(3, 9)
        np.testing.assert_array_equal(nb[:, :7], ref[a][n0:].reshape(3, 7))
        live = nb[:, 6] == 1.0
        assert live.sum() == 2 and np.all(nb[~live] == 0.0)
        d, dv = nb[live, 0:2].astype(float), nb[live, 2:4].astype(float)
        t = np.clip(-np.sum(d * dv, axis=1) / np.sum(dv * dv, axis=1), 0.0, 20.0)
        np.testing.assert_allclose(nb[live, 7], t, rtol=1e-4, atol=1e-4)
        np.testing.assert_allclose(
            nb[live, 8], np.linalg.norm(d + dv * t[:, None], axis=1), rtol=1e-4, atol=1e-3
        )
    # boat 1 (20 m east, 30 m north, heading west at 4 m/s) crosses boat 0's
    # track (north at 3 m/s): relative velocity (-4, -3) m/s, tcpa 170 / 25 = 6.8 s,
    # then 12 m apart ((20, 30) + 6.8 (-4, -3) = (-7.2, 9.6))
    nb = obs["boat_0"][n0:].reshape(3, 9)
    first = int(np.argmin(np.where(nb[:, 6] == 1.0, np.hypot(nb[:, 0], nb[:, 1]), np.inf)))
    np.testing.assert_allclose(nb[first, 7:9], [6.8, 12.0], rtol=2e-3)


def test_two_boats_far_apart_move_as_two_single_agent_envs():
    """Boats 850 m apart on one calm sea with wakes: the same physics as two
    single-boat envs placed alike and given the same actions. The two boats'
    wave particles share one ring (sized per boat), so float sums may come in
    another order once the rings' slot orders part: equal to 1e-4 m and m/s
    over the first 60 steps (measured: bitwise up to step 68), and to 1e-2
    over 90. Once two sums differ by a rounding, a particle born, split or
    culled at a threshold in one env and not in the other makes the maps
    differ by millimetres: measured, at step 69 the two worlds hold 1,339 and
    1,341 particles within 8.5 m of boat 1 and its maps differ by 5.8e-3 m,
    then its buoyancy by 25 N and its velocity by 2.5e-3 m/s at step 70, at
    most 3.3e-3 by step 90."""
    starts = np.array([[0.0, 0.0], [800.0, 300.0]])
    yaw = np.array([0.3, 2.0])
    speed = np.array([2.0, 1.0])
    goals = starts + 500 * np.stack([np.cos(yaw), np.sin(yaw)], 1)
    me = multi.parallel_env("crossing", num_boats=2, sea_state=0, area_radius=5000.0)
    obs, _ = me.reset(
        seed=0, options={"starts": starts, "headings": yaw, "goals": goals, "speeds": speed}
    )
    singles = []
    for k in range(2):
        e = gym.make("boat_gym/Waypoint-v0", sea_state=0, area_radius=5000.0)
        u = e.unwrapped
        u.world.serial_physics = False  # the multi-boat env's parallel physics loop
        e.reset(seed=k)
        u.task.place_level(
            u.world, np.array([0]), starts[k : k + 1], yaw[k : k + 1], speed[k : k + 1]
        )
        singles.append(e)
    for t in range(90):
        acts = np.array([[1.0, 0.6 * math.sin(0.1 * t + k)] for k in range(2)], np.float32)
        obs, _, _, _, info = me.step({f"boat_{k}": acts[k] for k in range(2)})
        for k in range(2):
            so, _, _, _, si = singles[k].step(acts[k])
            mi = info[f"boat_{k}"]
            tol = 1e-4 if t < 60 else 1e-2
            np.testing.assert_allclose(mi["position"], si["position"], rtol=0, atol=tol)
            np.testing.assert_allclose(mi["velocity"], si["velocity"], rtol=0, atol=tol)
            # the own-state part of the observation is the single env's
            np.testing.assert_allclose(obs[f"boat_{k}"][:12], so[:12], rtol=0, atol=tol)
    assert np.linalg.norm(info["boat_0"]["position"][:2]) > 20.0  # they did move
    assert si["num_wave_particles"] > 100  # with wakes


def _cross_wake(wake: bool):
    """Boat 0 runs east along y = 0; boat 1 comes north across its track."""
    env = multi.parallel_env("crossing", num_boats=2, sea_state=0, wake=wake, area_radius=1000.0)
    starts = np.array([[0.0, 0.0], [40.0, -30.0]])
    goals = np.array([[400.0, 0.0], [40.0, 300.0]])
    env.reset(seed=0, options={"starts": starts, "goals": goals})
    heave, roll = [], []
    for k in range(140):
        a = {
            "boat_0": np.array([1.0, 0.0], np.float32),
            "boat_1": np.array([0.0 if k < 40 else 0.8, 0.0], np.float32),
        }
        env.step(a)
        y1 = env.world.position()[1, 1]
        if -8.0 < y1 < 8.0:
            heave.append(env.world.velocity()[1, 2])
            roll.append(env.world.angular_velocity()[1, 1])  # heading north: roll is about world y
    assert env.agents == ["boat_0", "boat_1"]
    return np.std(heave), np.std(roll), len(heave)


def test_crossing_another_boats_wake_gives_more_heave_and_roll_than_calm_water():
    h_calm, r_calm, n_calm = _cross_wake(False)
    h_wake, r_wake, n_wake = _cross_wake(True)
    assert n_calm > 5 and n_wake > 5
    assert h_wake > 1.5 * h_calm
    assert r_wake > 1.5 * r_calm


def test_reaching_the_goal_ends_the_agent_with_success_and_parks_its_boat():
    env = multi.parallel_env("crossing", num_boats=2, sea_state=0, wake=False)
    starts = np.array([[0.0, 0.0], [0.0, 40.0]])
    goals = np.array([[12.0, 0.0], [200.0, 40.0]])
    env.reset(seed=0, options={"starts": starts, "goals": goals, "speeds": [3.0, 0.0]})
    for _ in range(100):
        _, rew, term, _, info = env.step({a: np.array([0.5, 0.0], np.float32) for a in env.agents})
        if term.get("boat_0"):
            break
    assert term["boat_0"] and not term["boat_1"]
    assert info["boat_0"]["is_success"] and info["boat_0"]["termination_reason"] == "success"
    assert info["boat_0"]["reward_arrival"] == env.task.config.arrival_bonus
    assert env.agents == ["boat_1"]
    # parked far away, so boat 1 no longer sees it
    assert np.linalg.norm(env.world.position()[0, :2]) > 1000.0
    obs, _, _, _, _ = env.step({"boat_1": np.zeros(2, np.float32)})
    assert np.all(obs["boat_1"][17:] == 0.0)


def test_render_draws_every_boat_in_its_colour():
    env = multi.parallel_env(
        "race",
        num_boats=3,
        sea_state=0,
        render_mode="rgb_array",
        render_width=160,
        render_height=120,
    )
    env.reset(seed=0)
    for _ in range(5):
        env.step({a: np.array([1.0, 0.0], np.float32) for a in env.agents})
    img = env.render().astype(np.int64)
    assert img.shape == (120, 160, 3)
    # boat 0's hull is red and boat 2's yellow (RenderConfig.hull_colors by boat index)
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    red = (r > 60) & (r > 1.8 * g) & (r > 1.8 * b)
    yellow = (r > 60) & (g > 0.6 * r) & (r > 1.8 * b) & (g > 1.5 * b)
    assert red.sum() > 3 and yellow.sum() > 3


def test_race_rounds_the_buoys_in_order_and_pays_the_rank():
    from boat_gym.multi.evaluate import scripted_policy

    env = multi.parallel_env(
        "race", num_boats=2, sea_state=0, wake=False, num_buoys=2, start_spacing=12.0
    )
    buoys = np.array([[40.0, 0.0], [40.0, 40.0], [0.0, 0.0]])  # the last is the finish
    obs, _ = env.reset(seed=0, options={"buoys": buoys})
    # boat 1 idles for 3 s: boat 0 wins
    seen, finish = [], {}
    for t in range(700):
        ag = list(env.agents)
        act = scripted_policy(np.stack([obs[a] for a in ag])).astype(np.float32)
        acts = dict(zip(ag, act, strict=True))
        if t < 30 and "boat_1" in acts:
            acts["boat_1"] = np.zeros(2, np.float32)
        obs, rew, term, _, info = env.step(acts)
        if "boat_0" in info:
            seen.append(info["boat_0"]["buoy_index"])
        for a in term:
            if term[a]:
                finish[a] = (
                    info[a]["rank"],
                    info[a]["reward_finish"],
                    info[a]["termination_reason"],
                )
        if not env.agents:
            break
    assert np.all(np.diff(seen) >= 0) and sorted(set(seen)) == [0, 1, 2]
    c = env.task.config
    assert finish["boat_0"] == (1, c.finish_bonus + c.rank_bonus, "success")
    assert finish["boat_1"] == (2, c.finish_bonus, "success")


def test_discrete_actions_are_the_single_agent_discrete_space():
    env = multi.parallel_env(
        "crossing", num_boats=2, sea_state=0, action_type="discrete", max_cycles=5
    )
    assert env.action_space("boat_0") == gym.spaces.Discrete(15)
    env.reset(seed=0)
    # index 3 * 4 + 1: full ahead, rudder 0
    env.step({"boat_0": 13, "boat_1": 13})
    np.testing.assert_allclose(env.world.controls_applied()[:, 1], 0.0)
    assert np.all(env.world.controls_applied()[:, 0] > 0.1)
    with pytest.raises(ValueError, match="integer"):
        env.step({"boat_0": 15, "boat_1": 0})
