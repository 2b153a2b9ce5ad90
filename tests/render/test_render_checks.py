"""Frames that depend only on the scene: a seed renders the same whitecaps
whatever ran before, a vector env's sub-env looks as the single env does;
bad render arguments are refused before any state changes."""

import gymnasium as gym
import numpy as np
import pytest

import boat_gym  # noqa: F401

PIX = dict(obs_type="pixels", pixel_width=64, pixel_height=48)
JONSWAP = {"spectrum": "jonswap", "hs": 1.0, "tp": 6.0}


def test_a_seed_renders_the_same_whitecaps_whatever_ran_before():
    """The whitecap threshold (the sea's Jacobian spread) is cached per draw
    of the sea: it had been cached per wind speed, so a randomised Hs kept
    the first episode's threshold (1,699 of 3,072 pixels differed)."""
    kw = dict(PIX, sea=JONSWAP, randomization={"sea_hs": (0.5, 4.0)})
    fresh, _ = gym.make("boat_gym/Waypoint-v0", **kw).reset(seed=0)
    env = gym.make("boat_gym/Waypoint-v0", **kw)
    other, _ = env.reset(seed=3)
    again, _ = env.reset(seed=0)
    assert (other != fresh).any(-1).sum() > 100  # another sea: other pixels
    np.testing.assert_array_equal(again, fresh)
    # a rough sea's whitecaps: the same after another seed's
    kw6 = dict(PIX, sea_state=6)
    fresh6, _ = gym.make("boat_gym/Waypoint-v0", **kw6).reset(seed=0)
    env6 = gym.make("boat_gym/Waypoint-v0", **kw6)
    env6.reset(seed=5)
    np.testing.assert_array_equal(env6.reset(seed=0)[0], fresh6)


def test_vector_sub_envs_look_as_single_envs():
    """Sub-env i of the native vector env, seeded s + i, gives the single
    env's frame of seed s + i (its hull had taken the colour of index i)."""
    venv = gym.make_vec(
        "boat_gym/Waypoint-v0", num_envs=3, vectorization_mode="vector_entry_point", **PIX
    )
    obs, _ = venv.reset(seed=0)
    for i in range(3):
        single, _ = gym.make("boat_gym/Waypoint-v0", **PIX).reset(seed=i)
        np.testing.assert_array_equal(obs[i], single)
    venv.close()


def test_a_multi_boat_world_still_colours_its_boats_apart():
    from boat_gym.render.config import RenderConfig

    colours = np.asarray(RenderConfig().hull_colors, dtype=float)
    assert len(colours) > 1 and not np.allclose(colours[0], colours[1])
    from boat_gym.render import Renderer

    env = gym.make("boat_gym/Waypoint-v0")
    env.reset(seed=0)
    ranks = Renderer(8, 8)._visible(env.unwrapped.core.world.water, 1)[1]
    assert ranks.tolist() == [0]
    env.close()


def _scene():
    from boat_gym.render import Renderer

    env = gym.make("boat_gym/Waypoint-v0", sea_state=3)
    env.reset(seed=0)
    w = env.unwrapped.core.world
    return env, w, Renderer(48, 32)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), "0", True])
def test_a_bad_frame_time_is_refused_before_the_foam_changes(bad):
    env, w, r = _scene()
    t = float(w.time[0])
    first = r.render(w.water, w.state_np, throttle=[1.0], time=t)
    store = [a.to_numpy() for a in r.foam.arrays()]
    windows = repr(r.foam._windows)  # each window's slot, clock, origin and decay
    with pytest.raises(ValueError, match="time must be a finite number of seconds or None"):
        r.render(w.water, w.state_np, time=bad)
    with pytest.raises(ValueError, match="time must be a finite number of seconds or None"):
        r.render_batch(w.water, w.state_np, times=[bad])
    for a, b in zip(store, r.foam.arrays(), strict=True):
        np.testing.assert_array_equal(a, b.to_numpy())
    assert repr(r.foam._windows) == windows
    assert np.isfinite(r.render(w.water, w.state_np, time=t + 0.1)).all()
    assert first.std() > 5.0
    env.close()


def test_a_camera_may_be_named():
    from boat_gym.render import Camera

    env, w, r = _scene()
    np.testing.assert_array_equal(
        r.render(w.water, w.state_np, camera="top", time=0.0),
        r.render(w.water, w.state_np, camera=Camera(mode="top"), time=0.0),
    )
    with pytest.raises(TypeError, match="camera must be a boat_gym.render.Camera or a mode name"):
        r.render(w.water, w.state_np, camera=3)
    env.close()


def test_render_before_reset_raises_reset_needed():
    venv = gym.make_vec(
        "boat_gym/Waypoint-v0", num_envs=2, vectorization_mode="vector_entry_point",
        render_mode="rgb_array", render_width=32, render_height=24,
    )  # fmt: skip
    with pytest.raises(gym.error.ResetNeeded, match=r"sub-env\(s\) \[0, 1\] were never reset"):
        venv.render()
    venv.reset(seed=0)
    assert len(venv.render()) == 2
    venv.close()
    env = gym.make(
        "boat_gym/Waypoint-v0", render_mode="rgb_array", render_width=32, render_height=24
    )
    with pytest.raises(gym.error.ResetNeeded, match="Cannot call render"):
        env.unwrapped.render()
    env.reset(seed=0)
    assert env.unwrapped.render().shape == (24, 32, 3)
    env.close()


def test_an_env_keeps_a_few_renderers_and_camera_values_are_checked():
    from boat_gym.envs.core import MAX_RENDERERS
    from boat_gym.render import Camera
    from boat_gym.render.camera import camera_frame

    env = gym.make("boat_gym/Waypoint-v0", sea_state=0, wake=False)
    env.reset(seed=0)
    u = env.unwrapped
    for k in range(MAX_RENDERERS + 3):
        u.render_frame(16 + k, 12)
    assert len(u.core._renderers) == MAX_RENDERERS
    assert (16 + MAX_RENDERERS + 2, 12) in u.core._renderers  # the latest kept
    env.close()
    state = np.zeros(13)
    state[3] = 1.0
    for kw, match in (
        (dict(pitch=3.0), r"Camera.pitch must be in \[-pi/2, pi/2\]"),
        (dict(frame_all="no"), "Camera.frame_all must be True or False"),
        (dict(relative="no"), "Camera.relative must be True or False"),
        (dict(fov="wide"), "Camera.fov must be a number"),
    ):
        with pytest.raises(ValueError, match=match):
            camera_frame(Camera(**kw), state)
