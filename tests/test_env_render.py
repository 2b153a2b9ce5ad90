"""Rendering through the envs: rgb_array frames, pixel observations, videos."""

import gymnasium as gym
import numpy as np
import pytest

import boat_gym  # noqa: F401
from boat_gym.render import Camera, project_points, video_frame_count, write_video
from boat_gym.render.camera import camera_frame

CALM = dict(sea_state=0)


def test_rgb_array_frames_and_fps():
    env = gym.make("boat_gym/Waypoint-v0", render_mode="rgb_array", wake=False, **CALM)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (480, 640, 3) and frame.dtype == np.uint8
    # render_fps matches the control step
    assert env.metadata["render_fps"] == round(1.0 / env.unwrapped.spec_cfg.physics.control_dt)
    small = gym.make(
        "boat_gym/Waypoint-v0",
        render_mode="rgb_array",
        render_width=160,
        render_height=120,
        wake=False,
        **CALM,
    )
    small.reset(seed=0)
    assert small.render().shape == (120, 160, 3)


def test_identical_seeded_scenes_give_identical_frames():
    """Same process, same seed, same actions: the same frame bit for bit; a
    scene of another seed (another heading and waypoints) another frame."""
    frames = []
    for seed in (4, 4, 5):
        env = gym.make(
            "boat_gym/Waypoint-v0",
            render_mode="rgb_array",
            render_width=128,
            render_height=96,
            **CALM,
        )
        env.reset(seed=seed)
        for _ in range(5):
            env.step(np.array([0.8, 0.2], np.float32))
        frames.append(env.render())
        env.close()
    np.testing.assert_array_equal(frames[0], frames[1])
    # a real scene (sky, sea, hull), not a blank frame that any two renders share
    assert frames[0].shape == (96, 128, 3) and frames[0].astype(float).std() > 10.0
    # the chase camera keeps the hull in place: the buoys of the other
    # waypoints tell the scenes apart (measured: 159 pixels)
    changed = np.abs(frames[0].astype(int) - frames[2].astype(int)).sum(axis=2) > 30
    assert changed.sum() > 50


def test_pixel_observations_come_from_the_renderer_at_their_size():
    env = gym.make("boat_gym/Waypoint-v0", obs_type="pixels", wake=False, **CALM)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (96, 96, 3) and obs.dtype == np.uint8
    assert env.observation_space.contains(obs)
    direct = env.unwrapped.render_frame(96, 96)
    np.testing.assert_array_equal(obs, direct)
    denv = gym.make("boat_gym/Waypoint-v0", obs_type="dict", wake=False, **CALM)
    dobs, _ = denv.reset(seed=0)
    assert set(dobs) == {"state", "pixels"} and dobs["state"].shape == (19,)
    assert denv.observation_space.contains(dobs)


def test_boat_pixels_differ_from_the_water():
    env = gym.make("boat_gym/Waypoint-v0", render_mode="rgb_array", wake=False, **CALM)
    env.reset(seed=0)
    u = env.unwrapped
    frame = env.render()
    cam = Camera(
        mode="chase",
        pitch=u.spec_cfg.options.camera_pitch,
        distance=u.spec_cfg.options.camera_distance,
    )
    state = u.world.state_np[0]
    R = u.world.rotation()[0]
    verts = u.world.hull.vertices @ R.T + state[:3]
    above = verts[verts[:, 2] > 0.05]
    uv, depth = project_points(camera_frame(cam, state), 640, 480, above)
    inside = np.floor(uv[depth > 0]).astype(int)
    ok = (inside[:, 0] >= 0) & (inside[:, 0] < 640) & (inside[:, 1] >= 0) & (inside[:, 1] < 480)
    cx, cy = np.median(inside[ok], axis=0).astype(int)
    water = frame[470, 320].astype(int)  # bottom centre: open water in front of the camera
    assert np.abs(frame[cy, cx].astype(int) - water).sum() > 40


def _foam_pixels(wake: bool) -> int:
    """Pixels around the boat that the wake brightens: the same scene rendered
    with the env's wake maps and with no wake at all."""
    from boat_gym.water.water import NoWake

    env = gym.make("boat_gym/Waypoint-v0", render_mode="rgb_array", wake=wake, **CALM)
    env.reset(seed=1)
    for _ in range(60):
        env.step(np.array([1.0, 0.0], np.float32))
    u = env.unwrapped
    with_wake = u.render_frame(640, 480).astype(int)  # chase camera, behind the boat
    water = u.world.water
    saved, water.wake = water.wake, NoWake(1)
    without = u.render_frame(640, 480).astype(int)
    water.wake = saved
    brighter = (with_wake - without).sum(axis=2) > 60
    return int(brighter[200:330, 200:440].sum())


def test_foam_behind_a_moving_boat_only_with_the_wake():
    assert _foam_pixels(False) == 0
    assert _foam_pixels(True) > 200


def test_rollout_video_and_record_video_wrapper(tmp_path):
    env = gym.make(
        "boat_gym/Waypoint-v0",
        render_mode="rgb_array",
        render_width=160,
        render_height=120,
        wake=False,
        **CALM,
    )
    env.reset(seed=0)
    frames = []
    for _ in range(12):
        env.step(np.array([0.7, 0.0], np.float32))
        frames.append(env.render())
    path = write_video(frames, str(tmp_path / "roll.mp4"), fps=env.metadata["render_fps"])
    assert video_frame_count(path) == 12

    pytest.importorskip("moviepy")
    from gymnasium.wrappers import RecordVideo

    rec = RecordVideo(
        env, str(tmp_path / "rv"), episode_trigger=lambda e: True, disable_logger=True
    )
    rec.reset(seed=0)
    for _ in range(10):
        rec.step(np.array([0.5, 0.0], np.float32))
    rec.close()
    videos = list((tmp_path / "rv").glob("*.mp4"))
    assert videos and video_frame_count(str(videos[0])) >= 10


def test_vector_pixel_observations_match_frames_rendered_boat_by_boat():
    """The vector env renders all boats' pixel observations in one launch;
    a twin env (state observations) renders the same frames one boat at a
    time, step after step (foam histories advance alike)."""
    kw = dict(num_envs=3, vectorization_mode="vector_entry_point")
    pix = gym.make_vec("boat_gym/Waypoint-v0", obs_type="pixels", **kw)
    twin = gym.make_vec("boat_gym/Waypoint-v0", obs_type="state", **kw)
    obs, _ = pix.reset(seed=3)
    twin.reset(seed=3)
    acts = np.array([[0.9, 0.1], [0.5, -0.3], [0.0, 0.0]], np.float32)
    worst = 0.0, 0
    for step in range(4):
        if step:
            obs = pix.step(acts)[0]
            twin.step(acts)
        core = twin.unwrapped.core
        one = np.stack([core.render_frame(b, 96, 96) for b in range(3)])
        assert obs.shape == one.shape == (3, 96, 96, 3)
        d = np.abs(obs.astype(np.int16) - one.astype(np.int16))
        worst = max(worst[0], float(d.mean())), max(worst[1], int(d.max()))
    # the same kernel and arithmetic: only rounding may differ (0-255 scale)
    assert worst[0] <= 0.05 and worst[1] <= 8, worst
    assert np.abs(obs[0].astype(int) - obs[1].astype(int)).mean() > 2.0


def test_frames_draw_the_step_s_ambient_maps_at_the_frame_s_time(monkeypatch):
    """A frame after a step does not update the ocean again: the step's maps
    (held at its mid-step time, half a control step before the clock) are
    drawn at the clock with h + tau dh/dt, the surface the hull read at the
    step's end. Those frames are closer to frames of the ocean updated to the
    clock than the same maps drawn without the extrapolation; a gap larger
    than AMBIENT_EXTRAPOLATION draws the maps as they are."""
    from boat_gym.render import renderer as R

    offsets = R.Renderer._ambient_offsets
    env = gym.make_vec(
        "boat_gym/Waypoint-v1", num_envs=3, vectorization_mode="vector_entry_point",
        obs_type="pixels", sea_state=6,
    )  # fmt: skip
    env.reset(seed=3)
    for _ in range(5):
        env.step(np.tile([0.6, 0.2], (3, 1)).astype(np.float32))
    core = env.unwrapped.core
    w = core.world
    half = 0.5 * core.control_dt
    held = np.array(w.water.ambient.time, dtype=float)
    np.testing.assert_allclose(held, w.time[w.world_of_boat] - half, atol=1e-9)
    extrap = core.render_frames().astype(float)
    np.testing.assert_array_equal(w.water.ambient.time, held)  # no ocean update
    w.advance_ambient(0.0)  # the ocean at the clock
    true = core.render_frames().astype(float)
    w.advance_ambient(-half)  # the step's maps again, drawn without the extrapolation
    monkeypatch.setattr(
        R.Renderer, "_ambient_offsets", staticmethod(lambda t, c, w: np.zeros(len(t)))
    )
    lag = core.render_frames().astype(float)
    err_extrap, err_lag = np.abs(extrap - true).mean(), np.abs(lag - true).mean()
    assert err_lag > 0.2
    assert err_extrap < 0.6 * err_lag
    env.close()
    # the offsets: within the limit only, per frame, from each frame's world
    off = offsets([1.05, 3.0, None], np.array([1.0, 2.0]), [0, 1, 0])
    np.testing.assert_allclose(off, [0.05, 0.0, 0.0])
    assert R.AMBIENT_EXTRAPOLATION >= half


def test_the_hud_heading_is_rounded_before_it_wraps():
    """A heading a hair below 360 deg is shown as 0.0, never as 360.0."""
    import math

    import gymnasium as gym

    from boat_gym.world import _quat_from_euler

    env = gym.make("boat_gym/Waypoint-v0", sea_state=0, wake=False)
    env.reset(seed=0)
    core = env.unwrapped.core
    for deg, shown in ((-0.03, "  0.0 deg"), (359.94, "359.9 deg"), (90.0, " 90.0 deg")):
        core.world.set_state([0], (0.0, 0.0, 0.0), _quat_from_euler(0.0, 0.0, math.radians(deg)))
        assert core.hud(0)["heading"] == shown, deg
    env.close()


def test_a_shifted_centre_of_mass_is_drawn_where_the_physics_has_the_hull():
    """The physics puts hull vertex v at R (v - com_shift) + p; the envs hand
    the renderer (which draws R v + p) the mesh origin's position instead of
    the centre of mass's, so every vertex is drawn where the physics has it,
    and the frame changes with the shift."""
    import gymnasium as gym

    from boat_gym.envs.geometry import mesh_states
    from boat_gym.world import _quat_from_euler, quat_to_matrix

    env = gym.make("boat_gym/Waypoint-v0", sea_state=0, wake=False)
    env.reset(seed=0)
    core = env.unwrapped.core
    w = core.world
    w.set_state([0], (1.0, 2.0, 0.3), _quat_from_euler(0.1, -0.05, 0.7))
    np.testing.assert_array_equal(mesh_states(w), w.state_np)  # no shift: the state
    before = core.render_frame(0, 64, 48)
    shift = np.array([0.2, -0.1, 0.05])
    w.set_boat_params(com_shift=shift)
    s = mesh_states(w)
    R = quat_to_matrix(w.state_np[0, 3:7])
    v = w.hull.vertices
    np.testing.assert_allclose(v @ R.T + s[0, :3], (v - shift) @ R.T + w.state_np[0, :3],
                               atol=1e-12)  # fmt: skip
    np.testing.assert_array_equal(s[0, 3:], w.state_np[0, 3:])
    assert not np.array_equal(core.render_frame(0, 64, 48), before)
    env.close()


def test_camera_distance_must_clear_a_bigger_hull():
    """camera_distance's 4 m minimum clears the default hull; a bigger hull's
    render refuses a distance that puts the eye inside its bounding sphere,
    naming camera_distance and the distance it needs."""
    import gymnasium as gym

    big = dict(hull="box", hull_params={"length": 12.0, "beam": 4.0, "depth": 2.0}, mass=20000.0)
    env = gym.make("boat_gym/Waypoint-v0", render_mode="rgb_array", sea_state=0, wake=False,
                   camera_distance=5.0, **big)  # fmt: skip
    env.reset(seed=0)
    reach = env.unwrapped.core.world.hull.reach
    assert reach > 5.0
    with pytest.raises(ValueError, match=rf"camera_distance must be at least {reach + 0.55:.2f} m"):
        env.render()
    env.close()
    env = gym.make("boat_gym/Waypoint-v0", render_mode="rgb_array", sea_state=0, wake=False,
                   camera_distance=4.0)  # fmt: skip
    env.reset(seed=0)
    assert env.render().shape == (480, 640, 3)  # the default hull at the minimum
    env.close()
