"""Envs on a sea spectrum: sea={...} keyword, reset option and randomisation ranges."""

import dataclasses
import math

import gymnasium as gym
import numpy as np
import pytest

import boat_gym  # noqa: F401

JONSWAP = {
    "spectrum": "jonswap",
    "hs": 2.0,
    "tp": 7.5,
    "gamma": 3.3,
    "direction": 0.5,
    "spreading": 10,
}


def _amb(env):
    u = env.unwrapped
    world = getattr(u, "world", None) or u.core.world
    return world.water.ambient


def test_env_on_a_jonswap_sea():
    env = gym.make("boat_gym/Waypoint-v0", sea=JONSWAP, wake=False)
    env.reset(seed=1)
    amb = _amb(env)
    assert amb.spectra[0].kind == "jonswap"
    assert amb.significant_wave_height[0] == pytest.approx(2.0, rel=1e-9)
    # the patch holds 4 peak wavelengths of the 7.5 s sea
    assert amb.patch_size >= 4 * 9.81 * 7.5**2 / (2 * math.pi) - 1e-6
    # the sea the boat feels: 4 std of the surface at random points within 10 % (one sea)
    pts = np.random.default_rng(0).uniform(0, amb.patch_size, (4096, 2))
    hs = 4 * float(np.std(amb.height(pts)))
    assert hs == pytest.approx(2.0, rel=0.15)
    for _ in range(20):
        obs, *_ = env.step(env.action_space.sample())
    assert np.all(np.isfinite(obs))
    env.close()


def test_sea_reset_option_and_randomisation_ranges():
    env = gym.make(
        "boat_gym/Waypoint-v0",
        sea=JONSWAP,
        wake=False,
        randomization={"sea_hs": (1.0, 3.0), "sea_tp": (6.0, 9.0)},
    )
    hs = set()
    for k in range(4):
        env.reset(seed=k)
        amb = _amb(env)
        hs.add(round(float(amb.significant_wave_height[0]), 6))
        assert 1.0 <= amb.significant_wave_height[0] <= 3.0
        assert 6.0 * 0.99 <= amb.spectra[0].tp <= 9.0 * 1.01
        assert amb.patch_size >= 4 * 9.81 * 9.0**2 / (2 * math.pi) - 1e-6
    assert len(hs) == 4
    env.reset(seed=9, options={"sea": {"spectrum": "pm", "hs": 0.8, "tp": 5.0}})
    assert _amb(env).spectra[0].kind == "pm"
    assert _amb(env).significant_wave_height[0] == pytest.approx(0.8)
    env.reset(seed=9, options={"sea_state": 3})  # back to the Phillips sea of a sea state
    assert _amb(env).spectra[0].kind == "phillips"
    assert _amb(env).spectra[0].hs == 0.875  # the middle of WMO 3's band, exactly
    assert _amb(env).significant_wave_height[0] == pytest.approx(0.875, rel=1e-12)
    with pytest.raises(ValueError, match="gama"):
        env.reset(options={"sea": {"spectrum": "jonswap", "hs": 1.0, "tp": 6.0, "gama": 2.0}})
    with pytest.raises(ValueError, match="not both"):
        env.reset(options={"sea": {"spectrum": "pm", "hs": 1.0, "tp": 6.0}, "sea_state": 2})
    env.close()


def test_same_seed_same_spectrum_sea():
    a = gym.make("boat_gym/Waypoint-v0", sea=JONSWAP, wake=False)
    b = gym.make("boat_gym/Waypoint-v0", sea=JONSWAP, wake=False)
    oa, _ = a.reset(seed=3)
    ob, _ = b.reset(seed=3)
    for _ in range(10):
        act = np.array([0.8, 0.3], np.float32)
        oa, *_ = a.step(act)
        ob, *_ = b.step(act)
    np.testing.assert_array_equal(oa, ob)
    a.close()
    b.close()


@pytest.mark.parametrize(
    "sea, name",
    [
        ({"spectrum": "jonswap", "hs": 2.0}, "tp"),
        ({"spectrum": "jonswap", "hs": 2.0, "tp": 7.0, "gamma": 12.0}, "gamma"),
        ({"spectrum": "wave"}, "spectrum"),
        ({"spectrum": "pm", "hs": 1.0, "tp": 6.0, "spreading": "fan"}, "spreading"),
        ({"spectrum": "pm", "hs": 1.0, "tp": 6.0, "height": 1.0}, "height"),
    ],
)
def test_bad_sea_keyword_names_the_key(sea, name):
    with pytest.raises(ValueError, match=name):
        gym.make("boat_gym/Waypoint-v0", sea=sea)


# ---------------------------------------------------------------- one configuration language
OLD_WAKE_KEYS = {  # the flat keys of earlier versions -> WakeConfig keys
    "wake_resolution": ("map_resolution", 32),
    "wake_size": ("map_size", 30.0),
    "wake_capacity": ("capacity", 4096),
    "wake_damping_time": ("damping_time", 5.0),
    "wake_silhouette": ("silhouette_resolution", 32),
    "wake_min_amplitude": ("min_amplitude", 1e-3),
}


def test_wake_is_one_nested_config():
    from boat_gym.config import SeaConfig, WakeConfig
    from boat_gym.envs.base import resolve_config
    from boat_gym.envs.waypoint import WaypointConfig

    spec = resolve_config(WaypointConfig)
    assert spec.sea.wake == WakeConfig.rl()
    assert resolve_config(WaypointConfig, wake=False).sea.wake == WakeConfig.rl(active=False)
    spec = resolve_config(WaypointConfig, wake={"map_size": 30.0, "radius": 1.5})
    assert spec.sea.wake == WakeConfig.rl(map_size=30.0, radius=1.5)
    # SeaConfig has no copies of WakeConfig's fields
    assert not [f for f in dataclasses.fields(SeaConfig) if f.name.startswith("wake_")]
    with pytest.raises(ValueError, match=r"wake: map_size must be in \(0, 10000\] m"):
        resolve_config(WaypointConfig, wake={"map_size": -1.0})
    with pytest.raises(ValueError, match=r"unknown WakeConfig key.*'radiu'.*did you mean 'radius'"):
        resolve_config(WaypointConfig, wake={"radiu": 1.0})
    with pytest.raises(ValueError, match="wake must be a mapping of WakeConfig keys or true"):
        resolve_config(WaypointConfig, wake="on")


@pytest.mark.parametrize("old", sorted(OLD_WAKE_KEYS))
def test_old_wake_keywords_still_work_with_a_deprecation_warning(old):
    from boat_gym.envs.base import resolve_config
    from boat_gym.envs.waypoint import WaypointConfig

    key, value = OLD_WAKE_KEYS[old]
    with pytest.warns(DeprecationWarning, match=f"{old}.*wake=.*{key}"):
        spec = resolve_config(WaypointConfig, **{old: value})
    assert spec == resolve_config(WaypointConfig, wake={key: value})
    with pytest.warns(DeprecationWarning, match=old):
        off = resolve_config(WaypointConfig, wake=False, **{old: value})
    assert not off.sea.wake.active and getattr(off.sea.wake, key) == value


def test_a_config_file_of_the_old_flat_wake_keys_loads(tmp_path):
    """configs/env/*.yaml written before the nested wake config (wake: true,
    wake_size: ..., at the top level) still load, to the same spec."""
    import pathlib

    from boat_gym.envs.base import resolve_config
    from boat_gym.envs.waypoint import WaypointConfig

    old = "\n".join(
        ["sea_state: 4", "wake: true"]
        + [f"{k}: {v}" for k, (_, v) in sorted(OLD_WAKE_KEYS.items())]
    )
    path = pathlib.Path(tmp_path) / "old.yaml"
    path.write_text(old + "\n")
    with pytest.warns(DeprecationWarning):
        spec = resolve_config(WaypointConfig, str(path))
    assert spec == resolve_config(WaypointConfig, wake={k: v for k, v in OLD_WAKE_KEYS.values()})


def test_gravity_is_passed_down_from_the_physics_config():
    """physics.gravity reaches the ocean (dispersion, PM relation, patch), the
    sea-state spectrum and the wave-particle speed: one gravity constant."""
    g = 9.0
    env = gym.make("boat_gym/Waypoint-v0", physics={"gravity": g})
    env.reset(seed=0)
    world = env.unwrapped.world
    amb = world.water.ambient
    assert amb.gravity == g and amb.spectra[0].gravity == g
    assert amb.spectra[0].hs == 1.875  # WMO 4 under any gravity
    # the wind whose PM sea under this gravity has that Hs, and its patch (4 P(k) peaks)
    u = amb.wind_speed[0]
    assert 0.21 * (1.026 * u) ** 2 / g == pytest.approx(1.875, rel=1e-12)
    assert amb.patch_size >= 4 * 2 * math.pi * math.sqrt(2) * u * u / g * (1 - 1e-12)
    cfg = world.water.wake.config
    assert cfg.speed == pytest.approx(math.sqrt(g * cfg.radius / math.pi), rel=1e-15)
    env.close()
    std = gym.make("boat_gym/Waypoint-v0")
    std.reset(seed=0)
    w = std.unwrapped.world
    assert w.water.ambient.gravity == 9.81
    assert w.water.wake.config.speed == pytest.approx(math.sqrt(9.81 * 2.0 / math.pi), rel=1e-15)
    std.close()


def test_reset_options_are_validated_from_their_field_metadata():
    from boat_gym.config import describe
    from boat_gym.envs.randomize import RESET_OPTIONS, RESET_OPTIONS_DOC, ResetOptions

    env = gym.make("boat_gym/Waypoint-v0", wake=False)
    rows = {name: rng for name, _, _, rng, _ in describe(ResetOptions)}
    assert set(rows) == set(RESET_OPTIONS)
    bad = {
        "mass_scale": 5.5,
        "thrust_scale": -0.1,
        "sea_state": 7,
        "wind_speed": 41.0,
        "wind_direction": 8.0,
        "com_shift": (0.0, 0.0, 6.0),
        "current": (6.0, 0.0),
    }
    for key, value in bad.items():
        with pytest.raises(ValueError) as err:
            env.reset(seed=0, options={key: value})
        assert key in str(err.value) and rows[key] in str(err.value), str(err.value)
        assert f"| {key} |" in RESET_OPTIONS_DOC and rows[key] in RESET_OPTIONS_DOC
    with pytest.raises(
        ValueError, match="unknown reset option.*'sea_stat'.*did you mean 'sea_state'"
    ):
        env.reset(options={"sea_stat": 3})
    env.close()
