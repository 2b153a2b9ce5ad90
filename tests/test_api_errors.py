"""Bad input to the public API gets a clear error naming the parameter (and
its allowed range); nothing is silently coerced. Valid input still works:
NumPy ints for counts and seeds, a reset_mask resets exactly its sub-envs."""

import gymnasium as gym
import numpy as np
import pytest

import boat_gym  # noqa: F401
from boat_gym.config import SeaConfig
from boat_gym.envs.waypoint import WaypointEnv, WaypointVectorEnv
from boat_gym.simulator import SimConfig
from boat_gym.world import World

CALM = {"sea_state": 0, "wake": False}
WAYPOINT = "boat_gym/Waypoint-v0"
BOX_ACTION = r"action must be numbers \[throttle, rudder\] in \[-1, 1\] \(action space Box"


def make_vec(num_envs=2, **kwargs):
    return gym.make_vec(
        WAYPOINT, num_envs=num_envs, vectorization_mode="vector_entry_point", **CALM, **kwargs
    )


# ---------------------------------------------------------------- World


@pytest.fixture(scope="module")
def world():
    return World.build(2, SimConfig(sea=SeaConfig(sea_state=0, wake=False)))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(mass_scale=np.nan), r"mass_scale must be finite and in \[0.2, 5\]"),
        (dict(mass_scale=1e-12), r"mass_scale must be in \[0.2, 5\], got 1e-12"),
        (dict(mass_scale=[1.0, 50.0]), r"mass_scale must be in \[0.2, 5\], got 50"),
        (dict(thrust_scale=np.nan), r"thrust_scale must be finite and in \[0, 5\]"),
        (dict(thrust_scale=-1.0), r"thrust_scale must be in \[0, 5\]"),
        (dict(com_shift=(np.nan, 0.0, 0.0)), r"com_shift must be finite and in \[-5, 5\] m"),
        (dict(current=(np.nan, 0.0)), r"current must be finite and in \[-5, 5\] m/s"),
        (dict(current=(1e6, 0.0)), r"current must be in \[-5, 5\] m/s, got 1000000.0"),
        (dict(current=(np.inf, 0.0)), r"current must be finite"),
        (dict(mass_scale="heavy"), r"mass_scale must be a number or an array of shape \(2,\)"),
        (dict(com_shift=(0.1, 0.2)), r"com_shift must be 3 numbers or an array of shape \(2, 3\)"),
    ],
)
def test_set_boat_params_rejects_non_finite_and_out_of_range(world, kwargs, match):
    before = world.boat_params()
    with pytest.raises(ValueError, match=match):
        world.set_boat_params(**kwargs)
    after = world.boat_params()
    for k, v in before.items():  # nothing was written
        np.testing.assert_array_equal(after[k], v)


def test_set_boat_params_accepts_the_declared_range(world):
    world.set_boat_params(
        [1], mass_scale=5.0, com_shift=(0.1, 0.0, 0.0), thrust_scale=0.0, current=(-5.0, 5.0)
    )
    p = world.boat_params([1])
    assert p["mass_scale"][0] == pytest.approx(5.0)
    # values read back (mass / hull mass) may be an ulp past the bound
    world.update_boat_params([1], current=(0.0, 0.0))
    world.set_boat_params(mass_scale=0.2)
    world.set_boat_params()


@pytest.mark.parametrize("bad", [0, -1, 2.5, 2.0, "2", True, None])
def test_world_num_boats_must_be_an_int_of_at_least_one(bad):
    with pytest.raises(ValueError, match=rf"num_boats must be an int >= 1, got {bad!r}"):
        World(bad)


def test_world_build_zero_boats_names_num_boats():
    with pytest.raises(ValueError, match=r"num_boats must be an int >= 1, got 0"):
        World.build(0)


def test_world_takes_numpy_ints():
    w = World(np.int64(2))
    assert w.num_boats == 2 and type(w.num_boats) is int


# ---------------------------------------------------------------- vector env constructor


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(num_envs=2.5), r"num_envs must be an int >= 1, got 2.5"),
        (dict(num_envs="3"), r"num_envs must be an int >= 1, got '3'"),
        (dict(num_envs=True), r"num_envs must be an int >= 1, got True"),
        (dict(num_envs=None), r"num_envs must be an int >= 1, got None"),
        (dict(num_envs=0), r"num_envs must be an int >= 1, got 0"),
        (dict(num_envs=2, max_episode_steps=2.5), r"max_episode_steps must be an int >= 1"),
        (dict(num_envs=2, max_episode_steps=0), r"max_episode_steps must be an int >= 1"),
        (dict(num_envs=2, shared_water="no"), r"shared_water must be a bool, got 'no'"),
        (dict(num_envs=2, shared_water=1), r"shared_water must be a bool"),
    ],
)
def test_vector_env_constructor_rejects_coercible_junk(kwargs, match):
    num_envs = kwargs.pop("num_envs")
    with pytest.raises(ValueError, match=match):
        make_vec(num_envs, **kwargs)


def test_vector_env_constructor_takes_numpy_ints_and_bools():
    venv = make_vec(np.int64(2), max_episode_steps=np.int32(7), shared_water=np.bool_(False))
    u = venv.unwrapped
    assert u.num_envs == 2 and type(u.num_envs) is int
    assert u.max_episode_steps == 7 and type(u.max_episode_steps) is int
    assert u.action_space.shape == (2, 2)
    venv.close()


# ---------------------------------------------------------------- vector env reset


@pytest.fixture(scope="module")
def venv3():
    venv = make_vec(3)
    yield venv
    venv.close()


@pytest.mark.parametrize(
    "mask",
    [
        True,
        np.bool_(True),
        [True],
        [True, False],
        [0, 2, 1],
        np.array([1, 0, 1]),
        "abc",
        [True, False, True, False],
        np.ones((3, 1), bool),
        [],
    ],
)
def test_reset_mask_must_be_n_bools(venv3, mask):
    with pytest.raises(ValueError, match=r"reset_mask must be a \(3,\) bool array"):
        venv3.reset(options={"reset_mask": mask})


def test_reset_mask_must_reset_a_sub_env(venv3):
    with pytest.raises(ValueError, match="reset_mask must have at least one True entry"):
        venv3.reset(options={"reset_mask": np.zeros(3, bool)})


@pytest.mark.parametrize("options", ["abc", [("reset_mask", [True] * 3)], 3])
def test_reset_options_must_be_a_mapping(venv3, options):
    with pytest.raises(ValueError, match="options must be a mapping"):
        venv3.reset(options=options)


def test_reset_mask_resets_exactly_the_masked_sub_envs(venv3):
    first, _ = venv3.reset(seed=10)
    obs = first
    for _ in range(5):
        obs, *_ = venv3.step(np.tile([1.0, 0.5], (3, 1)))
    assert not np.allclose(obs, first)
    for mask in (np.array([False, True, False]), [False, True, False]):
        after, _ = venv3.reset(seed=[None, 11, None], options={"reset_mask": mask})
        # sub-env 1 restarts as seeded (seed 10 + 1), the others go on untouched
        np.testing.assert_array_equal(after[1], first[1])
        np.testing.assert_array_equal(after[[0, 2]], obs[[0, 2]])
        assert venv3.unwrapped._elapsed.tolist() == [5, 0, 5]
    # the caller's options are not changed
    opts = {"reset_mask": np.array([True, True, True])}
    venv3.reset(seed=10, options=opts)
    assert "reset_mask" in opts


@pytest.mark.parametrize("seed", [np.int64(5), np.uint8(5), np.array(5)])
def test_vector_reset_takes_numpy_int_seeds(venv3, seed):
    ref, _ = venv3.reset(seed=5)
    obs, _ = venv3.reset(seed=seed)
    np.testing.assert_array_equal(obs, ref)


def test_vector_reset_takes_a_1d_int_array_of_seeds(venv3):
    ref, _ = venv3.reset(seed=[1, 2, 3])
    obs, _ = venv3.reset(seed=np.array([1, 2, 3]))
    np.testing.assert_array_equal(obs, ref)


@pytest.mark.parametrize(
    "seed",
    [
        np.array([[1, 2, 3]]),
        np.array([1, 2]),
        2.5,
        [1, 2],
        True,  # a bool is not a seed (it had seeded as 1)
        np.True_,
        [True, 1, 2],
        [1.5, 2, 3],
        ["1", 2, 3],
    ],
)
def test_vector_reset_bad_seed_names_seed(venv3, seed):
    with pytest.raises(ValueError, match=r"seed must be an int or a list of 3 ints"):
        venv3.reset(seed=seed)


# ---------------------------------------------------------------- single env


def test_unwrapped_single_env_step_before_reset_raises():
    env = WaypointEnv(**CALM)
    with pytest.raises(gym.error.ResetNeeded, match="before reset"):
        env.step(np.zeros(2, np.float32))
    env.reset(seed=0)
    env.step(np.zeros(2, np.float32))
    env.close()


def test_closed_single_env_never_reset_says_closed():
    env = WaypointEnv(**CALM)
    env.close()
    with pytest.raises(RuntimeError, match="closed"):
        env.step(np.zeros(2, np.float32))


@pytest.mark.parametrize("seed", [True, False, np.True_])
def test_single_env_reset_refuses_a_bool_seed(seed):
    env = gym.make("boat_gym/Waypoint-v0")
    with pytest.raises(ValueError, match=r"seed must be an int or None"):
        env.reset(seed=seed)
    env.close()


def test_single_env_reset_takes_a_numpy_int_seed():
    env = WaypointEnv(**CALM)
    ref, _ = env.reset(seed=5)
    obs, _ = env.reset(seed=np.int64(5))
    np.testing.assert_array_equal(obs, ref)
    env.close()


@pytest.fixture(scope="module")
def env():
    e = WaypointEnv(**CALM)
    e.reset(seed=0)
    yield e
    e.close()


@pytest.mark.parametrize(
    "action",
    [
        ["1", "0"],
        np.array(["0.5", "0"]),
        [b"1", b"0"],
        np.array(["1", 0.0], dtype=object),
        np.array([None, 0.0], dtype=object),
        "go",
        None,
    ],
)
def test_non_numeric_actions_raise_naming_the_action_space(env, action):
    with pytest.raises(ValueError, match=BOX_ACTION):
        env.step(action)


@pytest.mark.parametrize(
    "action",
    [
        np.zeros(2, np.float32),
        [0.5, -0.5],
        (1, 0),
        np.array([1, 0]),
        np.array([0.2, 0.1], dtype=object),  # real numbers in an object array
    ],
)
def test_numeric_actions_still_step(env, action):
    obs, reward, *_ = env.step(action)
    assert np.isfinite(reward) and obs.shape == env.observation_space.shape


def test_discrete_string_action_raises_a_clear_value_error():
    env = WaypointEnv(action_type="discrete", **CALM)
    env.reset(seed=0)
    for bad in ("3", np.array("3"), ["3"]):
        with pytest.raises(
            ValueError, match=r"action must be an integer in \[0, 14\] \(action space Discrete"
        ):
            env.step(bad)
    env.step(np.int64(3))
    env.step(3)
    env.close()


def test_vector_env_non_numeric_actions_raise(venv3):
    venv3.reset(seed=0)
    with pytest.raises(ValueError, match=BOX_ACTION):
        venv3.step([["1", "0"]] * 3)
    with pytest.raises(ValueError, match=r"action must be numbers.*action space"):
        venv3.unwrapped.step_same_step(np.array([["1", "0"]] * 3))
    venv3.step(np.zeros((3, 2), np.float32))


def test_vector_env_class_checks_num_envs_directly():
    with pytest.raises(ValueError, match=r"num_envs must be an int >= 1, got 2.5"):
        WaypointVectorEnv(num_envs=2.5, **CALM)


# ---------------------------------------------------------------- multi-boat env

multi = pytest.importorskip("boat_gym.multi")


@pytest.fixture(scope="module")
def crossing():
    e = multi.parallel_env("crossing", num_boats=2, max_cycles=20, **CALM)
    yield e
    e.close()


def test_multi_env_closed_raises_like_the_single_env():
    e = multi.parallel_env("race", num_boats=1, max_cycles=5, **CALM)
    e.reset(seed=0)
    e.step({"boat_0": np.zeros(2, np.float32)})
    e.close()
    e.close()
    with pytest.raises(RuntimeError, match="closed"):
        e.step({})
    with pytest.raises(RuntimeError, match="closed"):
        e.reset(seed=0)


def test_multi_reset_option_typo_suggests_the_key(crossing):
    with pytest.raises(
        ValueError, match=r"unknown reset option\(s\) \['mas_scale'\]; did you mean 'mass_scale'"
    ):
        crossing.reset(seed=0, options={"mas_scale": 2})
    with pytest.raises(ValueError, match="did you mean 'starts'"):
        crossing.reset(seed=0, options={"start": np.zeros((2, 2))})
    with pytest.raises(ValueError, match="reset options must be a mapping"):
        crossing.reset(seed=0, options="abc")


def test_multi_reset_ignores_pettingzoos_api_probe_with_a_warning(crossing):
    with pytest.warns(UserWarning, match="'options'"):
        crossing.reset(seed=0, options={"options": 1})


@pytest.mark.parametrize(
    "thrust, match",
    [
        ([-1.0, 1.0], r"reset option thrust\[0\] must be in \[0, 5\], got -1"),
        ([1.0, 1e9], r"reset option thrust\[1\] must be in \[0, 5\], got 1000000000.0"),
        ([np.nan, 1.0], r"reset option thrust must be finite numbers of shape \(2,\)"),
        (["a", "b"], r"reset option thrust must be finite numbers of shape \(2,\)"),
    ],
)
def test_crossing_thrust_option_names_thrust(crossing, thrust, match):
    starts = np.array([[0.0, 0.0], [0.0, 30.0]])
    goals = starts + [60.0, 0.0]
    with pytest.raises(ValueError, match=match):
        crossing.reset(seed=0, options={"starts": starts, "goals": goals, "thrust": thrust})


def test_crossing_thrust_option_times_thrust_scale_stays_in_range(crossing):
    starts = np.array([[0.0, 0.0], [0.0, 30.0]])
    goals = starts + [60.0, 0.0]
    opts = {"starts": starts, "goals": goals}
    with pytest.raises(ValueError, match=r"reset option thrust times the randomised thrust_scale"):
        crossing.reset(seed=0, options={**opts, "thrust_scale": 4.0, "thrust": [2.0, 1.0]})
    crossing.reset(seed=0, options={**opts, "thrust_scale": 2.0, "thrust": [0.5, 2.0]})
    np.testing.assert_allclose(crossing.world.boat_params()["thrust_scale"], [1.0, 4.0])


@pytest.mark.parametrize("bad", [2.5, 0, "10", True])
def test_multi_max_cycles_must_be_an_int(bad):
    with pytest.raises(ValueError, match=rf"max_cycles must be an int >= 1, got {bad!r}"):
        multi.parallel_env("race", num_boats=1, max_cycles=bad, **CALM)
    from boat_gym.multi.vector import MultiBoatVectorEnv

    with pytest.raises(ValueError, match=r"max_cycles must be an int >= 1"):
        MultiBoatVectorEnv("race", num_worlds=1, num_boats=1, max_cycles=bad, **CALM)


def test_multi_vector_num_worlds_must_be_an_int():
    from boat_gym.multi.vector import MultiBoatVectorEnv

    with pytest.raises(ValueError, match=r"num_worlds must be an int >= 1, got 1.5"):
        MultiBoatVectorEnv("race", num_worlds=1.5, num_boats=1, **CALM)


def test_multi_max_cycles_takes_numpy_ints():
    e = multi.parallel_env("race", num_boats=1, max_cycles=np.int64(3), **CALM)
    assert e.max_cycles == 3 and type(e.max_cycles) is int
    e.close()


def test_multi_env_non_numeric_action_raises(crossing):
    crossing.reset(seed=0)
    with pytest.raises(ValueError, match=BOX_ACTION):
        crossing.step({"boat_0": ["1", "0"]})


# ------------------------------------------------------ a boat too heavy to float
def test_a_boat_heavier_than_its_full_displacement_is_refused_at_make_and_reset():
    """A boat heavier than rho x its physics mesh's volume sinks without end
    (the model has no reserve buoyancy above the mesh): refused by name at
    make (its mass, its randomised mass_scale range) and at reset (a
    mass_scale option); the lightest boat that sinks is the limit."""
    import gymnasium as gym

    env = gym.make("boat_gym/Waypoint-v0", hull="box", sea_state=0, wake=False)
    hull = env.unwrapped.core._hull
    limit = 1000.0 * hull.physics_volume  # kg, at the default rho
    assert limit == pytest.approx(8000.0, rel=1e-9)  # the 4 x 2 x 1 m box
    with pytest.raises(ValueError, match="mass: a boat of 20000 kg sinks.*largest mass is 8000 kg"):
        gym.make("boat_gym/Waypoint-v0", mass=2e4, hull="box")
    with pytest.raises(ValueError, match="randomization mass_scale: .* x mass_scale 2.5 .* sinks"):
        gym.make("boat_gym/Waypoint-v0", hull="box", randomization={"mass_scale": (0.5, 2.5)})
    env.reset(seed=0, options={"mass_scale": 1.9})  # 7600 kg floats
    with pytest.raises(ValueError, match="mass_scale: .* x mass_scale 2.1 = 8400 kg sinks"):
        env.reset(seed=0, options={"mass_scale": 2.1})
    env.close()
