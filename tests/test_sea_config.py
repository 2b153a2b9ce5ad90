"""Envs on a sea spectrum: sea={...} keyword, reset option and randomisation ranges."""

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
