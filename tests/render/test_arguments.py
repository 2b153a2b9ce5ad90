"""Bad arguments to the renderer are refused by name, with the allowed range,
before anything is drawn (they had been accepted and drawn as garbage, or
failed with an error that named nothing)."""

import numpy as np
import pytest

from boat_gym.render import Renderer
from boat_gym.water.water import Water


def boat_states(num=1):
    s = np.zeros((num, 13))
    s[:, 0] = 4.0 * np.arange(num)
    s[:, 2] = 0.1
    s[:, 3] = 1.0
    return s


@pytest.fixture(scope="module")
def tiny():
    return Renderer(16, 12)


@pytest.mark.parametrize("bad", [0.7, 1.0, True, False, np.bool_(True), "0", 2, -1, None])
def test_boat_index_must_be_an_int_boat_index(tiny, bad):
    """boat_index=0.7 had been drawn as boat 0 (int() truncates it), and
    True as boat 1."""
    with pytest.raises(ValueError, match=r"boat_index must be an int in \[0, 2\)"):
        tiny.render(Water(2), boat_states(2), boat_index=bad)
    # numpy ints are ints
    assert tiny.render(Water(2), boat_states(2), boat_index=np.int64(1)).shape == (12, 16, 3)


@pytest.mark.parametrize("column, value", [(3, None), (0, np.nan), (2, np.inf), (5, -np.inf)])
def test_a_pose_with_no_orientation_or_not_finite_is_refused(tiny, column, value):
    """A zero quaternion had been drawn, with no error, as the unrotated
    hull (its normalised quaternion stays zero, and the rotation matrix of a
    zero quaternion is the identity)."""
    s = boat_states(2)
    if value is None:
        s[1, 3:7] = 0.0
        match = r"state_np quaternions \(columns 3:7.*must be nonzero.*boat\(s\) \[1\]"
    else:
        s[1, column] = value
        match = r"state_np positions and quaternions must be finite.*boat\(s\) \[1\]"
    with pytest.raises(ValueError, match=match):
        tiny.render(Water(2), s)
    with pytest.raises(ValueError, match=match):
        tiny.render_batch(Water(2), s)


@pytest.mark.parametrize("radius", [-3.0, -1e-9, np.nan])
def test_a_station_radius_must_be_a_number_at_least_zero(tiny, radius):
    """A negative radius had been accepted, by render and by render_batch's
    numpy parse alike (and drawn as nothing, or as a dot at the centre where
    it was within the ring's half width of 0)."""
    from boat_gym.render.renderer import _parse_marker_batch

    bad = {"station": (1.0, 2.0, radius)}
    match = r"markers\['station'\] (radius must be a finite number >= 0 m|must be finite)"
    with pytest.raises(ValueError, match=match):
        tiny.render(Water(1), boat_states(), markers=bad)
    with pytest.raises(ValueError, match=match):
        tiny.render_batch(Water(2), boat_states(2), markers=[bad, bad])
    with pytest.raises(ValueError, match=match):
        _parse_marker_batch([bad, {"station": (0.0, 0.0, 1.0)}])
    # 0 m is a radius (a dot of the ring's width)
    assert _parse_marker_batch([{"station": (1.0, 2.0, 0.0)}])[4].tolist() == [[1.0, 2.0, 0.0]]


@pytest.mark.parametrize("active", [0.5, 1.0, True, np.bool_(False), "1", -2, 3])
def test_active_waypoint_must_be_an_int_up_to_the_number_of_waypoints(tiny, active):
    """0.5 had been drawn as waypoint 0 active, -2 as -1, and 3 of 2 waypoints
    as 2 (every one reached)."""
    from boat_gym.render.renderer import _parse_marker_batch

    wps = np.zeros((2, 3))
    match = r"markers\['active_waypoint'\] must be None, -1 .* or an int in \[0, 2\]"
    with pytest.raises(ValueError, match=match):
        tiny.render(Water(1), boat_states(), markers={"waypoints": wps, "active_waypoint": active})
    with pytest.raises(ValueError, match=match):
        _parse_marker_batch([{"waypoints": wps, "active_waypoint": active}] * 2)


def test_active_waypoint_none_minus_one_and_the_count():
    """-1 and None draw every waypoint pending, as leaving the key out; K
    (the number of waypoints) draws every one reached; numpy ints are ints."""
    from boat_gym.render.renderer import _parse_markers

    wps = np.zeros((2, 3))

    def status(**mk):
        return _parse_markers({"waypoints": wps, **mk})[0][:, 3].tolist()

    assert status() == status(active_waypoint=None) == status(active_waypoint=-1) == [0, 0]
    assert status(active_waypoint=np.int64(1)) == [2, 1]
    assert status(active_waypoint=2) == [2, 2]


def test_draw_hud_draws_any_lines_and_refuses_what_is_not_a_mapping(tiny):
    """draw_hud({}) had failed with 'max() arg is an empty sequence'; a list
    of pairs with "'list' object has no attribute 'items'" (render's only
    after drawing the frame)."""
    from boat_gym.render import draw_hud

    img = np.full((48, 64, 3), 100, dtype=np.uint8)
    assert draw_hud(img, {}) is img and (img == 100).all()  # nothing to draw
    assert (draw_hud(img.copy(), {"any label": 1.5}) != 100).any()
    for bad in ([("speed", 1.0)], "speed", None):
        with pytest.raises(TypeError, match=r"hud must be a mapping of \{label: value\} lines"):
            draw_hud(img, bad)
    with pytest.raises(TypeError, match=r"hud must be a mapping"):
        tiny.render(Water(1), boat_states(), hud=[("speed", 1.0)])
    plain = tiny.render(Water(1), boat_states(), time=0.0)
    np.testing.assert_array_equal(tiny.render(Water(1), boat_states(), hud={}, time=0.0), plain)


def test_the_hud_heading_is_documented_as_it_is_shown():
    """The env's HUD heading is degrees(render.heading) mod 360:
    counter-clockwise from world +x (east), as draw_hud's docstring says."""
    import math

    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym.render import draw_hud, heading

    doc = " ".join(draw_hud.__doc__.split())
    assert "``heading`` (deg in [0, 360)" in doc
    assert "counter-clockwise from world +x (east)" in doc and "not a compass bearing" in doc
    assert "counter-clockwise from world x / east" in " ".join(heading.__doc__.split())
    env = gym.make("boat_gym/Waypoint-v1", sea_state=0, wake=False)
    env.reset(seed=1)
    core = env.unwrapped.core
    psi = heading(core.world.state_np[0])
    assert psi < 0.0  # shown wrapped into [0, 360)
    assert core.hud(0)["heading"] == f"{math.degrees(psi) % 360:5.1f} deg"
    env.close()


def test_the_camera_distance_minimum_keeps_the_eye_outside_the_default_hull():
    """camera_distance=1 (the old minimum) put the eye inside the 5 m hull;
    the minimum is now above the hull's bounding radius about its centre of
    mass (from its mesh) plus the look-at height and the near plane, so at
    the minimum the eye is outside that sphere at every pitch, yaw and mode."""
    import dataclasses

    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym.envs.spec import EnvOptions
    from boat_gym.render import Camera
    from boat_gym.render.camera import camera_frames

    env = gym.make("boat_gym/Waypoint-v1", sea_state=0, wake=False)
    verts = env.unwrapped.core.world.hull.vertices
    env.close()
    radius = float(np.linalg.norm(verts, axis=1).max())
    assert 2.5 < radius < 3.5 and np.ptp(verts[:, 0]) == pytest.approx(5.0, abs=0.1)
    meta = {f.name: f.metadata for f in dataclasses.fields(EnvOptions)}
    lo, hi = meta["camera_distance"]["lo"], meta["camera_distance"]["hi"]
    cam = Camera()
    assert lo >= radius + cam.target_height + cam.near
    state = np.zeros((1, 13))
    state[0, 3] = 1.0
    pitch, yaw = meta["camera_pitch"], meta["camera_yaw"]
    for mode in ("chase", "side", "top", "orbit"):
        for p in np.linspace(pitch["lo"], pitch["hi"], 5):
            for y in np.linspace(yaw["lo"], yaw["hi"], 9):
                eye = camera_frames(Camera(mode=mode, pitch=p, yaw=y, distance=lo), state)["eye"]
                assert np.linalg.norm(eye[0]) > radius + cam.near
    for bad in (1.0, 3.9):
        with pytest.raises(ValueError, match=r"camera_distance must be in \[4, 500\] m"):
            gym.make("boat_gym/Waypoint-v1", camera_distance=bad)
    assert EnvOptions(camera_distance=lo).camera_distance == 4.0 and hi == 500.0
    assert EnvOptions().camera_distance == 14.0


def test_the_camera_option_docs_name_every_mode_they_affect():
    """The camera options had been documented as the chase camera's only;
    distance, pitch and yaw also place the side, orbit (and, distance and
    yaw, the top) cameras."""
    import dataclasses

    from boat_gym.envs.spec import EnvOptions

    doc = {f.name: f.metadata["doc"] for f in dataclasses.fields(EnvOptions)}
    for name in ("camera_distance", "camera_pitch", "camera_yaw"):
        assert not doc[name].startswith("chase camera"), name
        for mode in ("chase", "side", "orbit", "top"):
            assert mode in doc[name], (name, mode)
