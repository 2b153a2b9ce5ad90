"""The task envs (Waypoint, PathFollow, StationKeeping, Seakeeping): API
checks, single vs vector env, autoreset, determinism, domain randomisation
and scripted controllers.

Most tests run on calm water without a wake (fast); ``test_default_sea``
runs each task on its default sea.
"""

import math

import gymnasium as gym
import numpy as np
import pytest

import boat_gym  # noqa: F401  (registers the ids)
from boat_gym.hull import forces as F
from boat_gym.registration import ENV_IDS

CALM = dict(sea_state=0, wake=False)

IDS = ENV_IDS
NEW_IDS = IDS[1:]


def test_every_id_is_registered_with_a_vector_entry_point():
    assert set(IDS) == {
        "boat_gym/Waypoint-v0",
        "boat_gym/Waypoint-v1",
        "boat_gym/PathFollow-v0",
        "boat_gym/PathFollow-v1",
        "boat_gym/StationKeeping-v0",
        "boat_gym/StationKeeping-v1",
        "boat_gym/StationKeeping-v2",
        "boat_gym/StationKeeping-v3",
        "boat_gym/Seakeeping-v0",
        "boat_gym/Seakeeping-v1",
    }
    for env_id in IDS:
        spec = gym.spec(env_id)
        assert spec.vector_entry_point is not None and spec.max_episode_steps == 600


def make(env_id, **kw):
    return gym.make(env_id, **{**CALM, **kw})


def make_vec(env_id, n, **kw):
    return gym.make_vec(
        env_id, num_envs=n, vectorization_mode="vector_entry_point", **{**CALM, **kw}
    )


# ---------------------------------------------------------------- API
@pytest.mark.parametrize("action_type", ["continuous", "discrete"])
@pytest.mark.parametrize("env_id", IDS)
def test_check_env(env_id, action_type):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    check_env(make(env_id, action_type=action_type).unwrapped, skip_render_check=True)
    sb3_check_env(make(env_id, action_type=action_type).unwrapped, warn=True)


@pytest.mark.parametrize("obs_type", ["pixels", "dict"])
@pytest.mark.parametrize("env_id", IDS)
def test_check_env_pixel_modes(env_id, obs_type):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    kw = dict(obs_type=obs_type, render_mode="rgb_array", render_width=64, render_height=48)
    check_env(make(env_id, **kw).unwrapped)
    sb3_check_env(make(env_id, **kw).unwrapped, warn=True)


@pytest.mark.parametrize("env_id", NEW_IDS)
def test_spaces_info_and_reward_terms(env_id):
    env = make(env_id)
    task = env.unwrapped.task
    obs, info = env.reset(seed=1)
    assert obs.shape == (task.obs_dim,) and obs.dtype == np.float32
    assert env.observation_space.shape == (len(task.obs_names),)
    assert env.spec.max_episode_steps == 600
    for _ in range(3):
        obs, reward, term, trunc, info2 = env.step(env.action_space.sample())
    assert set(info) == set(info2)
    terms = [k for k in info2 if k.startswith("reward_")]
    assert sorted(terms) == sorted(f"reward_{t}" for t in task.reward_terms)
    assert reward == pytest.approx(sum(info2[k] for k in terms))
    assert all(info[k] == 0.0 for k in terms)
    assert isinstance(info2["is_success"], bool)
    assert info2["termination_reason"] in (
        "",
        "success",
        "capsized",
        "out_of_area",
        "physics_error",
        "path_end",
    )
    # observations do not share memory between steps
    obs2, *_ = env.step(env.action_space.sample())
    assert not np.shares_memory(obs, obs2)
    env.close()
    env.close()


def _same_info(a, b, path=""):
    """Equal keys, types and values (arrays: dtype, shape and elements)."""
    assert set(a) == set(b), path
    for k in a:
        x, y = a[k], b[k]
        assert type(x) is type(y), f"{path}{k}: {type(x).__name__} != {type(y).__name__}"
        if isinstance(x, dict):
            _same_info(x, y, f"{path}{k}.")
        elif isinstance(x, np.ndarray):
            assert x.dtype == y.dtype and x.shape == y.shape, f"{path}{k}"
            np.testing.assert_array_equal(x, y, err_msg=f"{path}{k}")
        else:
            assert x == y, f"{path}{k}: {x!r} != {y!r}"


@pytest.mark.parametrize("env_id", IDS)
def test_single_env_info_is_the_unbatched_info(env_id):
    # the single env builds its info directly (BoatCore.info_of); it must be
    # what unbatching the vector env's batched info gives, key for key
    from boat_gym.envs.core import unbatch

    for env, boats in ((make(env_id), [0]), (make_vec(env_id, 3), [0, 2])):
        env.reset(seed=5)
        core = env.unwrapped.core
        rng = np.random.default_rng(1)
        for step in range(4):
            a = rng.uniform(-1, 1, (core.num_boats, 2))
            _, terms, success, _, reason = core.step(a)
            if step == 3:  # a success and a termination reason that is not ""
                success, reason = success.copy(), reason.copy()
                success[-1], reason[-1] = True, 1
            for b in boats:
                own = core.info_of(terms, success, reason, b)
                _same_info(own, unbatch(core.infos(terms, success, reason), b))
                assert not np.shares_memory(own["position"], core.world.state_np)
        env.close()


@pytest.mark.parametrize("env_id", NEW_IDS)
def test_markers_are_renderable(env_id):
    from boat_gym.render.renderer import _parse_markers

    env = make(env_id)
    env.reset(seed=0)
    markers = env.unwrapped.task.markers(0)
    assert markers
    _parse_markers(markers)  # raises on a malformed marker
    if "path" in markers:
        assert np.shape(markers["path"])[1] == 2 and len(markers["path"]) >= 2


# ---------------------------------------------------------------- vector env
@pytest.mark.parametrize("env_id", IDS)
def test_vector_env_equals_single_envs(env_id):
    """The vector env's boats are single envs stepped together: the same
    resets, observations, rewards and terminations. The single envs here run
    the vector env's parallel physics loop (``serial_physics`` off; see
    test_serial_physics_is_the_same_physics for the single env's own)."""
    seed, n, steps = 11, 4, 50
    venv = make_vec(env_id, n)
    obs_v, _ = venv.reset(seed=seed)
    singles = [make(env_id) for _ in range(n)]
    for e in singles:
        assert e.unwrapped.world.serial_physics  # the single env's default
        e.unwrapped.world.serial_physics = False  # before its reset's evaluation
    obs_s = np.stack([e.reset(seed=seed + i)[0] for i, e in enumerate(singles)])
    np.testing.assert_allclose(obs_v, obs_s, rtol=1e-5, atol=1e-5)
    rng = np.random.default_rng(0)
    for _ in range(steps):
        a = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
        obs_v, r_v, term_v, trunc_v, _ = venv.step(a)
        out = [e.step(a[i]) for i, e in enumerate(singles)]
        np.testing.assert_allclose(obs_v, np.stack([o[0] for o in out]), rtol=1e-4, atol=1e-4)
        np.testing.assert_allclose(r_v, [o[1] for o in out], rtol=1e-4, atol=1e-4)
        assert list(term_v) == [o[2] for o in out]
        assert not np.any(term_v), "the comparison needs episodes longer than 50 steps"
    venv.close()


def test_shared_water_shares_the_ocean_never_a_wake_or_a_clock():
    """``shared_water=True``: one ocean under every sub-env, but each sub-env
    its own wake world and clock. Both boats start at the same place; what
    sub-env 0 does (full astern and hard over, or full ahead and straight,
    then a reset of it alone) leaves sub-env 1's episode exactly as it was."""
    runs = []
    for a0 in ([-1.0, -1.0], [1.0, 0.0]):
        venv = gym.make_vec(
            "boat_gym/Waypoint-v0",
            num_envs=2,
            vectorization_mode="vector_entry_point",
            shared_water=True,
        )
        w = venv.unwrapped.world
        assert w.water.ambient.num_worlds == 1 and w.water.wake.num_worlds == 2
        np.testing.assert_array_equal(w.water.ambient_index_np, [0, 0])
        venv.reset(seed=[3, 3])
        obs1 = []
        for k in range(60):
            obs, *_ = venv.step(np.array([a0, [0.6, 0.3]], np.float32))
            obs1.append(obs[1])
            if k == 30:
                venv.reset(seed=[9, None], options={"reset_mask": np.array([True, False])})
                assert w.time[1] == pytest.approx(31 * w.physics.control_dt)
        runs.append(np.array(obs1))
        assert np.all(w.water.wake.num_particles > 0)  # both boats make a wake
        venv.close()
    np.testing.assert_allclose(runs[0], runs[1], rtol=0, atol=1e-6)


def test_shared_water_refuses_a_sea_drawn_per_sub_env():
    with pytest.raises(ValueError, match="randomization sea_state re-draws"):
        gym.make_vec(
            "boat_gym/Waypoint-v0",
            num_envs=2,
            vectorization_mode="vector_entry_point",
            shared_water=True,
            randomization={"sea_state": (2, 4)},
        )
    venv = make_vec("boat_gym/Waypoint-v0", 2, shared_water=True)
    with pytest.raises(ValueError, match="reset option 'wind_speed' re-draws"):
        venv.reset(seed=0, options={"wind_speed": 5.0})
    venv.close()


def test_serial_physics_is_the_same_physics():
    """The single env steps its one boat's physics on the calling thread, the
    vector env in parallel: the same physics, compiled as two loops, so the
    runs agree to float rounding grown over closed-loop steps (measured up to
    8e-5 in an observation over 50 random-action steps), and each setting is
    bitwise reproducible."""
    env_id = "boat_gym/Waypoint-v1"
    envs = [make(env_id) for _ in range(3)]
    assert not make_vec(env_id, 1).unwrapped.world.serial_physics
    envs[2].unwrapped.world.serial_physics = False
    with pytest.raises(ValueError, match="serial_physics must be a bool, got 1"):
        envs[2].unwrapped.world.serial_physics = 1
    for e in envs:
        e.reset(seed=5)
    rng = np.random.default_rng(1)
    worst = 0.0
    for _ in range(50):
        a = rng.uniform(-1, 1, 2).astype(np.float32)
        o0, o1, o2 = (e.step(a)[0] for e in envs)
        np.testing.assert_array_equal(o0, o1)  # serial again: bit for bit
        np.testing.assert_allclose(o0, o2, rtol=1e-3, atol=1e-3)
        worst = max(worst, float(np.abs(o0 - o2).max()))
    assert worst < 1e-3


@pytest.mark.parametrize("env_id", IDS)
def test_sub_env_autoreset(env_id):
    seed, n = 3, 3
    venv, ref = make_vec(env_id, n), make_vec(env_id, n)
    venv.reset(seed=seed)
    ref.reset(seed=seed)
    zero = np.zeros((n, 2), np.float32)
    for _ in range(3):
        venv.step(zero)
        ref.step(zero)
    # capsize sub-env 0 only; the reference re-places its boat 0 where it is
    # (World.set_state evaluates only the boats it places)
    w, wr = venv.unwrapped.world, ref.unwrapped.world
    q = np.array([math.cos(math.pi / 4), math.sin(math.pi / 4), 0, 0])
    w.set_state([0], w.position()[:1].copy(), q[None])
    s0 = wr.state_np[:1].copy()
    wr.set_state([0], s0[:, 0:3], s0[:, 3:7], s0[:, 7:10], s0[:, 10:13])
    obs, rew, term, trunc, info = venv.step(zero)
    obs_r, rew_r, *_ = ref.step(zero)
    assert term[0] and not term[1:].any() and not trunc.any()
    assert info["termination_reason"][0] == "capsized"
    np.testing.assert_array_equal(obs[1:], obs_r[1:])
    # next step: sub-env 0 restarts (its reset observation, reward 0, not terminated)
    obs, rew, term, trunc, info = venv.step(zero)
    obs_r, rew_r, *_ = ref.step(zero)
    single = make(env_id)
    single.reset(seed=seed)
    first, _ = single.reset()  # the second episode of sub-env 0's generator
    np.testing.assert_allclose(obs[0], first, rtol=1e-5, atol=1e-5)
    assert rew[0] == 0.0 and not term[0] and not trunc[0]
    assert all(info[f"reward_{t}"][0] == 0.0 for t in venv.unwrapped.task.reward_terms)
    # the others continue exactly as if nothing happened to sub-env 0 (a
    # reset places and evaluates only its own boat)
    np.testing.assert_array_equal(obs[1:], obs_r[1:])
    np.testing.assert_array_equal(rew[1:], rew_r[1:])
    venv.close()
    ref.close()


@pytest.mark.parametrize("env_id", NEW_IDS)
def test_vector_truncation_then_reset(env_id):
    venv = make_vec(env_id, 2, max_episode_steps=5)
    obs0, _ = venv.reset(seed=0)
    zero = np.zeros((2, 2), np.float32)
    for _ in range(5):
        obs, rew, term, trunc, _ = venv.step(zero)
    assert trunc.all() and not term.any()
    obs, rew, term, trunc, _ = venv.step(zero)
    assert not trunc.any() and np.all(rew == 0.0)
    single = make(env_id)
    single.reset(seed=1)
    np.testing.assert_allclose(obs[1], single.reset()[0], rtol=1e-5, atol=1e-5)


# ---------------------------------------------------------------- determinism
@pytest.mark.parametrize("env_id", NEW_IDS)
def test_seeded_determinism(env_id):
    def rollout(seed):
        env = make(env_id)
        obs, _ = env.reset(seed=seed)
        env.action_space.seed(seed)
        out = [obs]
        for _ in range(30):
            obs, r, *_ = env.step(env.action_space.sample())
            out.append(np.append(obs, r))
        return np.concatenate([o.ravel() for o in out])

    a, b, c = rollout(5), rollout(5), rollout(6)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


@pytest.mark.parametrize("env_id", ["boat_gym/Waypoint-v0", "boat_gym/Seakeeping-v1"])
def test_reset_after_an_episode_is_a_fresh_env(env_id):
    """An env reset with seed s after an episode of another seed replays the
    episode a new env gives for s: nothing of the last episode (its wake,
    the wake map's layout, the slamming filter) reaches the next. Before
    the wake's map layout was cleared at reset, the first step's surface
    window differed and the two episodes parted by 8e-3 in the first step."""

    def rollout(env, seed, steps=40):
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for k in range(steps):
            obs, r, *_ = env.step(np.array([0.8, 0.4 * math.sin(0.1 * k)], np.float32))
            out.append(np.append(obs, r))
        return np.concatenate([o.ravel() for o in out])

    fresh = rollout(gym.make(env_id), 7)  # the default sea and wake
    used = gym.make(env_id)
    rollout(used, 3, steps=80)
    np.testing.assert_allclose(rollout(used, 7), fresh, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("env_id", NEW_IDS)
def test_random_initial_states(env_id):
    env = make(env_id)
    obs = np.stack([env.reset(seed=s)[0] for s in range(4)])
    assert np.ptp(obs, axis=0).max() > 1e-3


# ---------------------------------------------------------------- randomisation
@pytest.mark.parametrize("env_id", IDS)
def test_reset_options_set_boat_parameters(env_id):
    env = make(env_id)
    w = env.unwrapped.world
    opts = dict(mass_scale=1.2, com_shift=(0.1, -0.05, 0.02), thrust_scale=0.8, current=(0.3, -0.1))
    env.reset(seed=0, options=opts)
    bp = w.bp_np[0]
    assert bp[F.BP.MASS] == pytest.approx(1.2 * w.hull.mass)
    np.testing.assert_allclose(bp[F.BP.slice("DCOM")], opts["com_shift"])
    assert bp[F.BP.TMAX] == pytest.approx(0.8 * w.boat.thrust_max)
    np.testing.assert_allclose(bp[F.BP.slice("CUR")], opts["current"])
    env.reset(seed=0)
    assert env.unwrapped.world.bp_np[0, F.BP.MASS] == pytest.approx(w.hull.mass)
    with pytest.raises(ValueError, match="mass_scale"):
        env.reset(options=dict(mass_scale=10.0))


@pytest.mark.parametrize("env_id", NEW_IDS)
def test_randomization_config_ranges(env_id):
    rand = dict(
        mass_scale=[0.8, 1.2],
        thrust_scale=[0.5, 0.7],
        com_shift_x=[-0.1, 0.1],
        current_speed=[0.1, 0.2],
    )
    env = make(env_id, randomization=rand)
    w = env.unwrapped.world
    masses, thrusts, shifts, currents = [], [], [], []
    for s in range(5):
        env.reset(seed=s)
        bp = w.bp_np[0]
        masses.append(bp[F.BP.MASS] / w.hull.mass)
        thrusts.append(bp[F.BP.TMAX] / w.boat.thrust_max)
        shifts.append(bp[F.BP.DCOM])
        currents.append(np.linalg.norm(bp[F.BP.slice("CUR")]))
    assert all(0.8 <= m <= 1.2 for m in masses) and np.ptp(masses) > 0.01
    assert all(0.5 <= t <= 0.7 for t in thrusts) and np.ptp(thrusts) > 0.01
    assert all(-0.1 <= x <= 0.1 for x in shifts) and np.ptp(shifts) > 0.01
    # the randomised current wins over StationKeeping's own
    np.testing.assert_array_less(np.array(currents) - 1e-9, 0.2)
    assert min(currents) >= 0.1 - 1e-9


def test_station_keeping_draws_its_current_and_faces_upstream():
    env = make("boat_gym/StationKeeping-v0")
    w = env.unwrapped.world
    speeds = []
    for s in range(4):
        _, info = env.reset(seed=s)
        cur = w.bp_np[0, F.BP.slice("CUR")]
        speeds.append(np.linalg.norm(cur))
        upstream = math.atan2(-cur[1], -cur[0])
        off = (info["target_heading"] - upstream + math.pi) % (2 * math.pi) - math.pi
        assert abs(off) <= 0.2 + 1e-9
    assert all(0.2 <= v <= 0.6 for v in speeds)
    # the task's current keeps the other randomised parameters
    env.reset(seed=0, options=dict(mass_scale=1.3))
    assert w.bp_np[0, F.BP.MASS] == pytest.approx(1.3 * w.hull.mass)
    assert np.linalg.norm(w.bp_np[0, F.BP.slice("CUR")]) >= 0.2
    env = make("boat_gym/StationKeeping-v0", current_speed=(0.0, 0.0))
    env.reset(seed=0)
    assert not np.any(env.unwrapped.world.bp_np[0, F.BP.slice("CUR")])


# ---------------------------------------------------------------- task logic
def test_path_follow_observation_geometry():
    env = make("boat_gym/PathFollow-v0")
    obs, info = env.reset(seed=2)
    task = env.unwrapped.task
    assert obs[12] == pytest.approx(info["cross_track_error"], abs=1e-5)
    assert abs(obs[12]) <= 2.0 + 1e-6  # initial_offset
    assert abs(obs[13]) <= 0.3 + 1e-5  # initial_heading_error
    assert obs[20] == pytest.approx(150.0, abs=1e-3)
    # path: starts at the origin, 150 m long, curvature within max_curvature
    pts = task.points[0]
    seg = np.diff(pts, axis=0)
    assert np.allclose(pts[0], 0.0)
    assert np.linalg.norm(seg, axis=1).sum() == pytest.approx(150.0, rel=1e-6)
    assert np.abs(np.diff(task.tangent[0])).max() <= 0.03 * task.ds + 1e-9
    # look-ahead point 1 (5 m ahead) in the body frame
    yaw = math.atan2(obs[10], obs[11])
    p = task._point_at(np.array([[task.s[0] + 5.0]]))[0, 0] - info["position"][:2]
    assert obs[14] == pytest.approx(math.cos(yaw) * p[0] + math.sin(yaw) * p[1], abs=1e-3)
    assert obs[15] == pytest.approx(-math.sin(yaw) * p[0] + math.cos(yaw) * p[1], abs=1e-3)


def test_path_follow_ends_off_path_and_at_the_end():
    env = make("boat_gym/PathFollow-v0")
    env.reset(seed=0)
    w, task = env.unwrapped.world, env.unwrapped.task
    # far to the side of the path: out of area
    n = np.array([-math.sin(task.tangent[0, 0]), math.cos(task.tangent[0, 0])])
    p = w.position()[0].copy()
    p[:2] = 25.0 * n
    w.set_state([0], p, w.orientation()[:1].copy())
    *_, term, trunc, info = env.step(np.zeros(2, np.float32))
    assert term and info["termination_reason"] == "out_of_area" and info["reward_failure"] < 0
    # near the end, on the path: success (the mean error so far is small)
    env.reset(seed=0)
    task.s[0] = 147.0
    p = w.position()[0].copy()
    p[:2] = task.points[0, -2]
    w.set_state([0], p, w.orientation()[:1].copy())
    task.xte_sum[0], task.steps[0] = 0.0, 10
    *_, term, trunc, info = env.step(np.zeros(2, np.float32))
    assert term and info["is_success"] and info["termination_reason"] == "success"
    assert info["reward_completion"] > 0 and info["path_completed"]
    # at the end with a large mean error: terminated, not a success
    env.reset(seed=0)
    task.s[0] = 147.0
    w.set_state([0], p, w.orientation()[:1].copy())
    task.xte_sum[0], task.steps[0] = 100.0, 10
    *_, term, trunc, info = env.step(np.zeros(2, np.float32))
    assert term and not info["is_success"] and info["termination_reason"] == "path_end"


def test_station_keeping_success_needs_hold_time():
    env = make("boat_gym/StationKeeping-v0", hold_time=1.0, initial_distance=(0.0, 0.0),
               initial_heading_error=0.0, current_speed=(0.0, 0.0))  # fmt: skip
    env.reset(seed=0)
    successes = []
    for _ in range(12):
        *_, term, trunc, info = env.step(np.zeros(2, np.float32))
        successes.append(info["is_success"])
    assert successes[:9] == [False] * 9 and successes[9:] == [True] * 3
    assert info["hold_time"] == pytest.approx(1.2)


def test_seakeeping_course_relative_to_the_waves():
    from boat_gym.envs.base import resolve_config
    from boat_gym.envs.seakeeping import DEFAULT_SEA_STATE, SeakeepingConfig

    env = make("boat_gym/Seakeeping-v0", sea_angles=(135.0,))
    for s in range(4):
        obs, info = env.reset(seed=s)
        # calm water: the waves' direction is +x, head seas = -x
        assert abs(info["sea_angle"]) == pytest.approx(math.radians(135.0))
        course = math.pi + info["sea_angle"]
        assert math.cos(info["commanded_course"] - course) == pytest.approx(1.0)
        assert 3.0 <= info["commanded_speed"] <= 6.0
        assert obs[14] == pytest.approx(info["commanded_speed"], rel=1e-6)
        assert abs(obs[13]) < 0.05  # starts at the commanded speed
    assert resolve_config(SeakeepingConfig).sea.sea_state == DEFAULT_SEA_STATE
    assert resolve_config(SeakeepingConfig, sea_state=0).sea.sea_state == 0
    assert resolve_config(SeakeepingConfig, {"sea_state": 2}).sea.sea_state == 2


def test_seakeeping_v1_speed_error_cost():
    """-v1's speed term is the kernel minus 0.25 |e_v|: a boat stopped far
    short of the command is pulled toward it (the kernel alone is flat).
    Its course term is the kernel minus 0.5 |e_c|."""
    kw = dict(sea_state=0, wake=False, speed=(5.0, 5.0), initial_heading_error=0.0)
    out = {}
    costs = (("boat_gym/Seakeeping-v0", 0.0, 0.0), ("boat_gym/Seakeeping-v1", 0.25, 0.5))
    for env_id, cost, ccost in costs:
        env = make(env_id, **kw)
        assert env.unwrapped.spec_cfg.task.speed_error_cost == cost
        env.reset(seed=0)
        for _ in range(80):  # throttle off: the boat slows from 5 m/s
            *_, info = env.step(np.array([-0.3, 0.0], np.float32))
        e = info["speed_error"]
        assert 1.5 < e < 5.0
        assert info["reward_speed"] == pytest.approx(math.exp(-(e**2)) - cost * abs(e), abs=1e-6)
        ec = info["course_error"]
        assert env.unwrapped.spec_cfg.task.course_error_cost == ccost
        assert info["reward_course"] == pytest.approx(
            math.exp(-((ec / 0.3) ** 2)) - ccost * abs(ec), abs=1e-6
        )
        out[env_id] = info["reward_speed"]
    assert out["boat_gym/Seakeeping-v1"] < out["boat_gym/Seakeeping-v0"] - 0.3
    with pytest.raises(ValueError, match="speed_error_cost"):
        make("boat_gym/Seakeeping-v1", speed_error_cost=-1.0)
    with pytest.raises(ValueError, match="course_error_cost"):
        make("boat_gym/Seakeeping-v1", course_error_cost=101.0)


def test_station_keeping_shaping_terms():
    """The optional costs and bonuses of StationKeeping: each term against its
    formula, the bonuses only while inside both tolerances (the hold bonus
    growing with the unbroken hold up to hold_time, then capped), zero by
    default."""
    kw = dict(sea_state=0, wake=False, initial_distance=(2.0, 2.0), initial_heading_error=0.0)
    shaped = dict(distance_cost=0.1, heading_error_cost=0.5, inside_bonus=0.7, hold_bonus=2.0)
    for env_kw, (dc, hc, ib, hb) in (
        (kw, (0.0, 0.0, 0.0, 0.0)),
        ({**kw, **shaped}, (0.1, 0.5, 0.7, 2.0)),
        ({**kw, **shaped, "hold_time": 0.5}, (0.1, 0.5, 0.7, 2.0)),
    ):
        env = make("boat_gym/StationKeeping-v1", **env_kw)
        env.reset(seed=1)
        hold_time = env_kw.get("hold_time", 20.0)
        held = 0.0  # s inside without a break, this step included
        seen_inside = seen_outside = seen_full = False
        for _ in range(100):  # full ahead from near the station: inside at first, then out
            *_, info = env.step(np.array([1.0, 0.0], np.float32))
            d, e = info["distance"], info["heading_error"]
            assert info["reward_position"] == pytest.approx(
                math.exp(-((d / 4.0) ** 2)) - dc * d, abs=1e-6
            )
            assert info["reward_heading"] == pytest.approx(
                0.5 * math.exp(-((e / 0.4) ** 2)) - hc * abs(e), abs=1e-6
            )
            inside = d <= 3.0 and abs(e) <= 0.35
            held = held + 0.1 if inside else 0.0
            share = min(held / hold_time, 1.0)
            assert info["reward_inside"] == pytest.approx(
                ib + hb * share if inside else 0.0, abs=1e-9
            )
            seen_inside |= inside
            seen_outside |= not inside
            seen_full |= share == 1.0
        assert seen_inside and seen_outside
        assert seen_full == (hold_time < 20.0)  # the hold's share reaches 1, capped
    with pytest.raises(ValueError, match="inside_bonus"):
        make("boat_gym/StationKeeping-v1", inside_bonus=-1.0)
    with pytest.raises(ValueError, match="hold_bonus"):
        make("boat_gym/StationKeeping-v1", hold_bonus=101.0)
    with pytest.raises(ValueError, match="distance_cost"):
        make("boat_gym/StationKeeping-v1", distance_cost=101.0)


def test_station_keeping_v2_scores_the_position_alone():
    """StationKeeping-v2: -v1 with the heading free. A boat held at the station
    broadside to the target heading (1.5 rad off) is inside, its hold grows
    to success after hold_time; the heading earns nothing; the reward is the
    id's shaping (kernel width 3 m, distance cost 0.05, bonuses 0.5 and 1)."""
    from boat_gym.registration import MARINE_PHYSICS

    kw = dict(sea_state=0, wake=False, initial_distance=(0.5, 0.5), current_speed=(0.0, 0.0))
    env = make("boat_gym/StationKeeping-v2", **kw)
    assert env.unwrapped.spec_cfg.physics.crossflow_drag == MARINE_PHYSICS["crossflow_drag"]
    env.reset(seed=3)
    task = env.unwrapped.task
    task.target_heading[:] += 1.5  # the boat now lies 1.5 rad off the advised heading
    successes = []
    for k in range(250):
        *_, info = env.step(np.array([0.0, 0.0], np.float32))
        d, e = info["distance"], info["heading_error"]
        assert abs(abs(e) - 1.5) < 0.2 and d < 1.0
        assert info["reward_heading"] == 0.0
        assert info["reward_position"] == pytest.approx(
            math.exp(-((d / 3.0) ** 2)) - 0.05 * d, abs=1e-6
        )
        share = min(0.1 * (k + 1) / 20.0, 1.0)
        assert info["reward_inside"] == pytest.approx(0.5 + 1.0 * share, abs=1e-6)
        successes.append(bool(info["is_success"]))
    assert not any(successes[:195]) and all(successes[201:])
    # -v1 on the same start: outside the heading tolerance, never a success
    env1 = make("boat_gym/StationKeeping-v1", **kw)
    env1.reset(seed=3)
    env1.unwrapped.task.target_heading[:] += 1.5
    for _ in range(250):
        *_, info = env1.step(np.array([0.0, 0.0], np.float32))
        assert not info["is_success"] and info["reward_inside"] == 0.0


def test_station_keeping_v3_is_v2_on_a_slight_sea():
    """StationKeeping-v3: -v2's task, reward and observation on a WMO 3 sea
    (Hs 0.875 m) instead of WMO 4 (1.875 m): the surface heights under the
    boat's start, over a 40 m square, have about 0.875 / 1.875 of -v2's
    spread (4 sigma ~ Hs, one sea realisation each, so loosely)."""
    env2, env3 = gym.make("boat_gym/StationKeeping-v2"), gym.make("boat_gym/StationKeeping-v3")
    assert env3.unwrapped.spec_cfg.sea.sea_state == 3
    assert env2.unwrapped.spec_cfg.sea.sea_state == 4
    assert env3.unwrapped.task.config == env2.unwrapped.task.config
    assert env3.observation_space == env2.observation_space
    g = np.linspace(-20.0, 20.0, 41)
    pts = np.stack(np.meshgrid(g, g), axis=-1).reshape(1, -1, 2)
    hs = {}
    for name, env in (("v2", env2), ("v3", env3)):
        sig = []
        for seed in range(4):
            env.reset(seed=seed)
            sig.append(np.std(env.unwrapped.world.water.height(pts)))
        hs[name] = 4.0 * float(np.mean(sig))
    assert 0.6 * 0.875 < hs["v3"] < 1.4 * 0.875, hs
    assert 0.6 * 1.875 < hs["v2"] < 1.4 * 1.875, hs
    assert 0.3 < hs["v3"] / hs["v2"] < 0.65, hs


# ---------------------------------------------------------------- scripted controllers
def _run(env, ctrl, seed, steps=600):
    obs, info = env.reset(seed=seed)
    total, hist = 0.0, []
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(ctrl(obs))
        total += r
        hist.append(info)
        if term or trunc:
            break
    return total, hist


def test_path_follow_pure_pursuit_controller():
    env = make("boat_gym/PathFollow-v0")

    def pursuit(o):  # steer at the look-ahead point 15 m ahead
        return np.array(
            [0.5, np.clip(2.0 * math.atan2(o[17], o[16]) - 1.0 * o[5], -1, 1)], np.float32
        )

    ret, hist = _run(env, pursuit, seed=2)
    ret0, hist0 = _run(env, lambda o: np.zeros(2, np.float32), seed=2)
    assert hist[-1]["is_success"] and hist[-1]["termination_reason"] == "success"
    assert hist[-1]["mean_cross_track_error"] < 2.0
    assert ret > ret0 + 100.0


def test_station_keeping_p_controller_beats_zero_action():
    env = make("boat_gym/StationKeeping-v0")

    def p_control(o):
        x, y, _, sh, ch = o[12:17]
        he = math.atan2(sh, ch) + np.clip(0.05 * y, -0.3, 0.3)
        thr = np.clip(0.05 * x - 0.1 * o[0] + 0.1 * min(abs(he), 1.0), -0.3, 0.4)
        return np.array([thr, np.clip(6.0 * he - 2.0 * o[5], -1, 1)], np.float32)

    ret, hist = _run(env, p_control, seed=2, steps=400)
    ret0, hist0 = _run(env, lambda o: np.zeros(2, np.float32), seed=2, steps=400)
    d = np.mean([h["distance"] for h in hist])
    d0 = np.mean([h["distance"] for h in hist0])
    assert d < 0.5 * d0 and hist[-1]["distance"] < 3.0
    assert hist[-1]["is_success"] and ret > ret0


def test_seakeeping_p_controller_holds_course_and_speed():
    env = make("boat_gym/Seakeeping-v0")

    def p_control(o):
        thr = np.interp(o[14], [0, 2.9, 5.7, 7.6], [0, 0.1, 0.3, 0.5]) + 0.2 * o[13]
        return np.array([np.clip(thr, -1, 1), np.clip(2.0 * o[12] - 0.5 * o[5], -1, 1)], np.float32)

    ret, hist = _run(env, p_control, seed=0, steps=350)
    ret0, hist0 = _run(env, lambda o: np.zeros(2, np.float32), seed=0, steps=350)
    last, last0 = hist[-1], hist0[-1]
    assert last["mean_course_error"] < 0.05 and last["mean_speed_error"] < 1.0
    assert last["mean_speed_error"] < 0.5 * last0["mean_speed_error"]
    assert last["is_success"] and not last0["is_success"] and ret > ret0


# ---------------------------------------------------------------- default sea
@pytest.mark.parametrize("env_id", IDS)
def test_default_sea(env_id):
    env = gym.make(env_id)
    spec = env.unwrapped.spec_cfg
    assert spec.sea.wake.active
    rough = ("boat_gym/Seakeeping-v0", "boat_gym/Seakeeping-v1", "boat_gym/Waypoint-v1")
    slight = ("boat_gym/StationKeeping-v3",)
    assert spec.sea.sea_state == (5 if env_id in rough else 3 if env_id in slight else 4)
    obs, info = env.reset(seed=0)
    z0 = info["position"][2]
    zs, slam = [], []
    for _ in range(40):
        obs, r, term, trunc, info = env.step(np.array([0.4, 0.0], np.float32))
        assert np.all(np.isfinite(obs)) and np.isfinite(r)
        zs.append(info["position"][2])
        slam.append(np.linalg.norm(info["forces"]["slamming"]))
        if term:
            break
    assert not term, info["termination_reason"]
    assert np.ptp(zs) > 0.01 or abs(zs[-1] - z0) > 0.01  # the waves move the boat
    assert info["num_wave_particles"] > 0  # the wake is on
    assert np.count_nonzero(slam) > 0  # a default sea slams the hull under way
    w = env.unwrapped.world
    mg = w.boat_mass()[0] * w.physics.gravity
    # Waypoint and Seakeeping report the episode's mean |F_slam| / (m g)
    reports_slamming = env_id.startswith(("boat_gym/Waypoint", "boat_gym/Seakeeping"))
    assert ("mean_slamming" in info) == reports_slamming
    if reports_slamming:
        assert info["mean_slamming"] == pytest.approx(np.mean(slam) / mg, rel=1e-6)
    if env_id.startswith("boat_gym/Seakeeping"):  # observed: entry 18 is this step's
        assert obs[18] == pytest.approx(slam[-1] / mg, rel=1e-5, abs=1e-7)
    env.close()
    # vector env = single envs on the default sea too (one sea per sub-env)
    venv = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point")
    obs_v, _ = venv.reset(seed=5)
    singles = [gym.make(env_id) for _ in range(2)]
    for e in singles:  # the vector env's parallel loop (test_serial_physics_is_the_same_physics)
        e.unwrapped.world.serial_physics = False
    obs_s = np.stack([e.reset(seed=5 + i)[0] for i, e in enumerate(singles)])
    a = np.tile(np.array([0.5, 0.1], np.float32), (2, 1))
    for _ in range(10):
        np.testing.assert_allclose(obs_v, obs_s, rtol=1e-4, atol=1e-4)
        obs_v, *_ = venv.step(a)
        obs_s = np.stack([e.step(a[i])[0] for i, e in enumerate(singles)])
    venv.close()
