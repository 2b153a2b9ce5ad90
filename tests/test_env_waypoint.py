"""boat_gym/Waypoint-v0: API, determinism, robustness."""

import gc
import math

import gymnasium as gym
import numpy as np
import pytest

import boat_gym  # noqa: F401  (registers the ids)
from boat_gym.hull import forces as F

CALM = dict(sea_state=0, wake=False)


def make(**kw):
    return gym.make("boat_gym/Waypoint-v0", **{**CALM, **kw})


def test_spaces_and_info_keys():
    env = make()
    obs, info = env.reset(seed=1)
    assert env.action_space == gym.spaces.Box(-1, 1, (2,), np.float32)
    assert obs.shape == (19,) and obs.dtype == np.float32
    assert env.observation_space.contains(obs)
    for key, shape in [
        ("position", (3,)),
        ("velocity", (3,)),
        ("orientation", (4,)),
        ("angular_velocity", (3,)),
    ]:
        assert np.shape(info[key]) == shape
    assert info["submerged_volume"] > 0
    assert set(info["forces"]) == {
        "buoyancy",
        "viscous",
        "pressure",
        "crossflow",
        "transom",
        "slamming",
        "thrust",
    }
    for v in info["forces"].values():
        assert np.shape(v) == (3,)
    obs, reward, term, trunc, info2 = env.step(env.action_space.sample())
    # reset and step carry the same keys (the reward terms included)
    assert set(info) == set(info2)
    for k in (
        "reward_progress",
        "reward_arrival",
        "reward_action",
        "reward_time",
        "reward_failure",
    ):
        assert k in info2
    assert reward == pytest.approx(sum(info2[k] for k in info2 if k.startswith("reward_")))
    assert info2["is_success"] is False
    env.close()
    env.close()  # safe twice


def test_floats_at_rest_with_archimedes_volume():
    env = make()
    _, info = env.reset(seed=0)
    hull = env.unwrapped.world.hull
    assert info["submerged_volume"] == pytest.approx(hull.mass / 1000.0, rel=1e-3)
    np.testing.assert_allclose(info["forces"]["buoyancy"][2], hull.mass * 9.81, rtol=1e-3)


def test_observation_layout():
    env = make()
    obs, info = env.reset(seed=3)
    u = env.unwrapped
    target = u.task.waypoints[0, 0]
    yaw = math.atan2(obs[10], obs[11])
    d = target - info["position"][:2]
    # target in the body frame (x forward, y port)
    bx = math.cos(yaw) * d[0] + math.sin(yaw) * d[1]
    by = -math.sin(yaw) * d[0] + math.cos(yaw) * d[1]
    assert obs[12] == pytest.approx(bx, abs=1e-3)
    assert obs[13] == pytest.approx(by, abs=1e-3)
    assert obs[14] == pytest.approx(np.linalg.norm(d), rel=1e-5)


def test_scripted_policy_reaches_waypoints():
    env = make()
    obs, info = env.reset(seed=5)
    reached = 0
    for _ in range(600):
        bearing = math.atan2(obs[13], obs[12])  # port positive
        action = np.array([0.8, np.clip(2.0 * bearing, -1, 1)], np.float32)
        obs, r, term, trunc, info = env.step(action)
        reached = max(reached, info["waypoint_index"])
        if term or trunc:
            break
    assert info["is_success"] and info["termination_reason"] == "success"
    assert term and not trunc  # ended at the last waypoint, not at the time limit
    num = env.unwrapped.task.config.num_waypoints
    assert num >= 2 and reached == num - 1  # every waypoint in turn
    assert info["distance"] <= env.unwrapped.task.config.arrival_radius


@pytest.mark.parametrize("sea", [CALM, {}], ids=["calm", "default_sea"])
def test_random_actions_stay_finite(sea):
    env = gym.make("boat_gym/Waypoint-v0", num_waypoints=2, area_radius=60.0, **sea)
    obs, _ = env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(10_000):
        obs, r, term, trunc, info = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
        assert np.all(np.isfinite(obs)) and np.isfinite(r)
        if term or trunc:
            obs, _ = env.reset()


@pytest.mark.parametrize(
    "action",
    [[np.nan, 0.0], [0.0, np.inf], [1.0], [1.0, 0.0, 0.0], [[1.0, 0.0], [0.0, 0.0]], "fast"],
)
def test_bad_actions_raise(action):
    env = make()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.unwrapped.step(action)


def test_gymnasium_and_sb3_check_env():
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    check_env(make().unwrapped, skip_render_check=True)
    sb3_check_env(make().unwrapped, warn=True)
    check_env(make(action_type="discrete").unwrapped, skip_render_check=True)


def test_same_seed_same_rollout():
    def rollout(seed):
        env = make()
        obs, _ = env.reset(seed=seed)
        env.action_space.seed(seed)
        out = [obs]
        for _ in range(50):
            obs, *_ = env.step(env.action_space.sample())
            out.append(obs)
        return np.array(out)

    a, b, c = rollout(7), rollout(7), rollout(8)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


def test_pinned_seeded_reset():
    env = make()
    obs, info = env.reset(seed=42)
    task = env.unwrapped.task
    c = task.config
    # heading and waypoints are drawn from the seeded generator, in this
    # order: the heading, the first leg's turn, then each leg's length and
    # the next turn
    rng = np.random.default_rng(42)
    yaw = rng.uniform(-np.pi, np.pi)
    assert math.atan2(obs[10], obs[11]) == pytest.approx(yaw, abs=1e-5)
    bearing = yaw + rng.uniform(-c.max_turn, c.max_turn)
    pos, expected = np.zeros(2), []
    for _ in range(c.num_waypoints):
        pos = pos + rng.uniform(c.leg_min, c.leg_max) * np.array([np.cos(bearing), np.sin(bearing)])
        expected.append(pos)
        bearing += rng.uniform(-c.max_turn, c.max_turn)
    np.testing.assert_allclose(task.waypoints[0], expected, rtol=0, atol=1e-9)
    # the observation's targets are these waypoints (the boat starts at the origin)
    np.testing.assert_allclose(info["position"][:2], 0.0, atol=1e-9)
    rot = np.array([[math.cos(yaw), math.sin(yaw)], [-math.sin(yaw), math.cos(yaw)]])
    np.testing.assert_allclose(obs[12:14], rot @ expected[0], atol=1e-3)
    assert obs[14] == pytest.approx(np.linalg.norm(expected[0]), rel=1e-5)
    np.testing.assert_allclose(obs[15:17], rot @ expected[1], atol=1e-3)


def test_terminates_when_capsized():
    env = make()
    env.reset(seed=0)
    w = env.unwrapped.world
    q = np.array([math.cos(math.pi / 4), math.sin(math.pi / 4), 0, 0])  # 90 deg of heel
    w.set_state([0], w.position().copy(), q)
    _, r, term, _, info = env.step(np.zeros(2, np.float32))
    assert term and info["termination_reason"] == "capsized"
    assert info["reward_failure"] < 0


def test_physics_blow_up_terminates_with_reason():
    env = make(physics=dict(max_speed=1.0))
    env.reset(seed=0)
    w = env.unwrapped.world
    w.set_state([0], w.position() + np.array([0, 0, 8.0]))  # falls faster than 1 m/s
    for _ in range(20):
        obs, r, term, trunc, info = env.step(np.zeros(2, np.float32))
        assert np.all(np.isfinite(obs))
        if term:
            break
    assert term and info["termination_reason"] == "physics_error"


def test_constructor_keywords():
    env = make(hull="box", hull_params=dict(length=3.0, beam=1.5, depth=0.8), mass=700.0)
    _, info = env.reset(seed=0)
    hull = env.unwrapped.world.hull
    assert hull.name == "box" and hull.mass == 700.0
    assert hull.length == pytest.approx(3.0)
    assert info["submerged_volume"] == pytest.approx(0.7, rel=1e-3)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(mass=-5.0), "mass must be"),
        (dict(sea_state=7), "sea_state must be"),
        (dict(num_waypoints=0), "num_waypoints must be"),
        (dict(no_such_key=1), "unknown env key"),
        (dict(physics=dict(dt=1.0)), "dt must be"),
    ],
)
def test_bad_constructor_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        make(**kwargs)


def test_unsupported_render_mode_raises():
    from boat_gym.envs.waypoint import WaypointEnv

    with pytest.raises(ValueError, match="render_mode"):
        WaypointEnv(render_mode="human", **CALM)


def _rss_mb() -> float:
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * 4096 / 2**20


def test_many_envs_neither_leak_nor_recompile():
    kernel = F.physics_step._primal
    make().reset(seed=0)
    compiled = len(kernel.compiled_kernels)
    for _ in range(5):  # warm up allocator pools
        e = make()
        e.reset(seed=0)
        e.step(np.zeros(2, np.float32))
        e.close()
    gc.collect()
    rss0 = _rss_mb()
    for i in range(50):
        e = make()
        e.reset(seed=i)
        e.step(np.zeros(2, np.float32))
        e.close()
        del e
    gc.collect()
    assert len(kernel.compiled_kernels) == compiled
    assert _rss_mb() - rss0 < 50.0  # MB
