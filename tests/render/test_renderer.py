"""Tests of the headless renderer (boat_gym.render).

Golden images: ``tests/render/golden/*_160x120.png`` (a chase view with
markers, and the reference scenes of ``boat_gym.render.synthetic``: calm,
rough, wake, top). Regenerate them (after an intended change of the look, and
look at them) with

    BOAT_GYM_REGEN_GOLDEN=1 python -m pytest tests/render -k golden

The comparison allows a mean absolute difference of ``GOLDEN_MAD`` (0-255
scale) so that small floating-point differences between archs pass.
"""

import math
import os
from pathlib import Path

import cv2
import numpy as np
import pytest

from boat_gym.render import (
    Camera,
    Renderer,
    camera_frame,
    default_boat_mesh,
    project_points,
    video_frame_count,
    write_video,
)
from boat_gym.render.renderer import MAX_IMAGE_SIDE
from boat_gym.render.synthetic import SinusoidSea, VWake, reference_scenes
from boat_gym.water.water import Water

GOLDEN_DIR = Path(__file__).parent / "golden"
GOLDEN_MAD = 3.0


def boat_state(num=1, x=0.0, y=0.0, z=0.1, yaw=0.0):
    s = np.zeros((num, 13))
    s[:, 0], s[:, 1], s[:, 2] = x, y, z
    s[:, 3], s[:, 6] = math.cos(yaw / 2), math.sin(yaw / 2)
    return s


@pytest.fixture(scope="module")
def sea():
    return SinusoidSea(n=64, patch_size=32.0)


@pytest.fixture(scope="module")
def small():
    return Renderer(160, 120)


def test_shape_and_dtype():
    for w, h in ((64, 48), (96, 96)):
        img = Renderer(w, h).render(Water(1), boat_state(), Camera())
        assert img.shape == (h, w, 3) and img.dtype == np.uint8
        assert img.flags.c_contiguous


def test_identical_scene_identical_frames(small, sea):
    water = Water(1, ambient=sea)
    a = small.render(water, boat_state(), Camera(yaw=0.4))
    b = small.render(water, boat_state(), Camera(yaw=0.4))
    c = Renderer(160, 120).render(water, boat_state(), Camera(yaw=0.4))
    assert np.array_equal(a, b) and np.array_equal(a, c)
    assert not np.array_equal(a, small.render(water, boat_state(), Camera(yaw=0.5)))


def test_sky_above_water_below(small):
    img = small.render(Water(1), boat_state(), Camera(pitch=0.1)).astype(float)
    top, bottom = img[:10].mean(axis=(0, 1)), img[-10:].mean(axis=(0, 1))
    assert top.mean() > bottom.mean() + 40  # bright sky, dark sea
    assert top[2] > top[0]  # blue sky


def _silhouette_mask(camera, state, w, h, erode=2):
    verts, _ = default_boat_mesh()
    frame = camera_frame(camera, state[0])
    uv, depth = project_points(frame, w, h, verts[verts[:, 2] > 0.05] + state[0, :3])
    assert np.all(depth > 0)
    mask = np.zeros((h, w), np.uint8)
    cv2.fillConvexPoly(mask, cv2.convexHull(np.round(uv).astype(np.int32)), 1)
    return cv2.erode(mask, np.ones((3, 3), np.uint8), iterations=erode).astype(bool)


def test_hull_silhouette_differs_from_water(small):
    cam = Camera(yaw=1.2, pitch=0.35, distance=8.0)
    state = boat_state(z=0.1)
    with_boat = small.render(Water(1), state, cam).astype(float)
    # the same view without the hull: a renderer whose mesh is one tiny
    # triangle deep under water
    hidden = Renderer(
        160, 120, np.array([[0, 0, -90.0], [0.01, 0, -90], [0, 0.01, -90]]), np.array([[0, 1, 2]])
    )
    without = hidden.render(Water(1), state, cam)
    mask = _silhouette_mask(cam, state, 160, 120)
    assert mask.sum() > 30
    diff = np.abs(with_boat - without.astype(float)).sum(axis=2)
    assert diff[mask].mean() > 60
    assert np.median(diff[~mask]) < 2  # water elsewhere unchanged


def test_foam_behind_moving_boat(small, sea):
    state = boat_state(z=0.1)
    cam = Camera(mode="top", distance=25.0)
    wake = VWake(1, m=64, size=40.0, amplitude=0.3)
    wake.stamp(state)
    flat = VWake(1, m=64, size=40.0, amplitude=0.0)
    flat.stamp(state)
    foamy = small.render(Water(1, ambient=sea, wake=wake), state, cam).astype(float)
    plain = small.render(Water(1, ambient=sea, wake=flat), state, cam).astype(float)
    nowake = small.render(Water(1, ambient=sea), state, cam).astype(float)
    assert np.array_equal(plain, nowake)  # an all-zero wake map changes nothing
    # region behind the boat (heading up in the image -> lower half, away from the hull)
    behind = (slice(80, 120), slice(40, 120))
    brighter = foamy[behind].mean(axis=2) - plain[behind].mean(axis=2) > 30
    assert brighter.sum() > 60  # foam pixels
    assert (foamy[behind] - plain[behind]).min() > -5  # foam only brightens
    ahead = (slice(0, 40), slice(40, 120))
    assert np.abs(foamy[ahead] - plain[ahead]).mean() < 1.0


def test_top_camera_heading_up(small):
    for yaw in (0.0, 1.0):
        state = boat_state(yaw=yaw)
        frame = camera_frame(Camera(mode="top", distance=20.0), state[0])
        c, s = math.cos(yaw), math.sin(yaw)
        uv, _ = project_points(frame, 160, 120, [[2 * c, 2 * s, 0], [-2 * c, -2 * s, 0]])
        assert uv[0, 1] < uv[1, 1] - 5 and abs(uv[0, 0] - uv[1, 0]) < 1e-6


def test_camera_frames_orthonormal():
    state = boat_state(x=3.0, y=-2.0, yaw=0.7)
    for cam in (Camera(), Camera(yaw=2.0, relative=False), Camera(mode="top", yaw=0.3)):
        f = camera_frame(cam, state[0])
        m = np.stack([f.forward, f.right, f.up])
        assert np.allclose(m @ m.T, np.eye(3), atol=1e-12)
        if cam.mode == "chase":
            target = state[0, :3] + [0, 0, cam.target_height]
            assert np.isclose(np.linalg.norm(f.eye - target), cam.distance)
    # relative chase at yaw 0: the eye is behind the boat
    f = camera_frame(Camera(), state[0])
    assert np.dot(f.eye[:2] - state[0, :2], [math.cos(0.7), math.sin(0.7)]) < 0
    with pytest.raises(ValueError, match=r"Camera.mode must be one of .*got 'sideways'"):
        camera_frame(Camera(mode="sideways"), state[0])


def test_markers_drawn(small):
    cam = Camera(mode="top", distance=30.0)
    state = boat_state()
    wps = np.array([[6.0, 6.0, 0.0], [-6.0, 6.0, 0.0]])
    markers = {"waypoints": wps, "active_waypoint": 1, "path": wps[:, :2], "station": (0, -8, 3)}
    img = small.render(Water(1), state, cam, markers=markers).astype(int)
    base = small.render(Water(1), state, cam).astype(int)
    uv, _ = project_points(camera_frame(cam, state[0]), 160, 120, wps)
    i, j = np.round(uv[1] - 0.5).astype(int)
    assert img[j, i, 1] > img[j, i, 0] + 60  # the active buoy is green
    i, j = np.round(uv[0] - 0.5).astype(int)
    px = img[j, i]
    assert abs(px[0] - px[2]) < 20 and px[0] > base[j, i, 0] + 20  # the reached one is grey
    changed = (np.abs(img - base).sum(axis=2) > 30).mean()
    assert 0.005 < changed < 0.3


def test_marker_boxes_hold_every_marker_pixel(monkeypatch):
    """The marker pass casts rays only inside each marker's screen box: with
    the boxes as computed (the part of the marker in front of the near
    plane, projected; empty behind the eye) every frame is the frame drawn
    with whole-screen boxes, for markers in front, behind, beside and
    across the camera's plane, and a box behind the eye is empty."""
    r = Renderer(96, 72)
    state = boat_state(yaw=0.3)
    wps = np.array([[8.0, 1.0, 0.0], [-6.0, 0.5, 0.0], [0.5, 3.0, 0.0], [1.5, -0.4, 0.0]])
    markers = {"waypoints": wps, "active_waypoint": 1}
    cams = [
        Camera(),  # chase: some markers ahead, one behind
        Camera(mode="top", distance=20.0),
        Camera(mode="side", distance=6.0),
        # eyes inside a marker's box, beside its pole: the box crosses the
        # near plane (its corners in front alone would miss part of the pole)
        Camera(mode="orbit", center=(1.5, -0.4, 1.0), distance=0.2, yaw=0.0, pitch=0.6),
        Camera(mode="orbit", center=(1.5, -0.4, 0.3), distance=0.5, yaw=2.0, pitch=-0.6),
        Camera(mode="orbit", center=(0.5, 3.0, 0.5), distance=1.5, yaw=-2.0, pitch=0.1),
    ]
    water = Water(1)
    computed = [r.render(water, state, c, markers=markers) for c in cams]
    boxes_of = Renderer._marker_boxes
    seen = {}

    def whole_screen(self, frames, fidx, w):
        out = boxes_of(self, frames, fidx, w)
        seen.setdefault("empty", 0)
        seen["empty"] += int(np.sum(out[:, 4] > out[:, 5]))
        out[:, 4:] = [-1e9, 1e9, -1e9, 1e9]
        return out

    monkeypatch.setattr(Renderer, "_marker_boxes", whole_screen)
    for c, img in zip(cams, computed, strict=True):
        ref = r.render(water, state, c, markers=markers)
        assert np.array_equal(img, ref), c
    assert seen["empty"] >= 1  # the chase camera has a marker behind it
    # the boxes of a marker ahead are finite, of one behind the eye empty
    frames = {
        "eye": np.array([[0.0, 0.0, 2.0]] * 2),
        "forward": np.array([[1.0, 0.0, 0.0]] * 2),
        "right": np.array([[0.0, -1.0, 0.0]] * 2),
        "up": np.array([[0.0, 0.0, 1.0]] * 2),
    }
    r._fov, r._near = 60.0, 0.05
    b = boxes_of(r, frames, np.array([0, 1]), np.array([[10.0, 0, 0, 0], [-10.0, 0, 0, 0]]))
    assert 0 < b[0, 4] < b[0, 5] < 96 and 0 < b[0, 6] < b[0, 7] < 72
    assert b[1, 4] > b[1, 5] and b[1, 6] > b[1, 7]


def test_several_boats_drawn(small):
    cam = Camera(mode="top", distance=30.0)
    one = boat_state(2, z=0.1)
    one[1, 0] = 500.0  # far away
    two = one.copy()
    two[1, :2] = [6.0, 0.0]
    water = Water(2, ambient_index=[0, 0])
    a = small.render(water, one, cam).astype(int)
    b = small.render(water, two, cam).astype(int)
    uv, _ = project_points(camera_frame(cam, two[0]), 160, 120, [[6.0, 0.0, 0.3]])
    i, j = np.round(uv[0] - 0.5).astype(int)
    assert np.abs(a[j, i] - b[j, i]).sum() > 60
    # a boat on another ambient world is not drawn
    flat2 = SinusoidSea(n=8, waves=(), num_worlds=2)
    c = small.render(Water(2, ambient=flat2, ambient_index=[0, 1]), two, cam)
    assert np.array_equal(c, small.render(Water(2, ambient=flat2, ambient_index=[0, 1]), one, cam))
    assert np.abs(c.astype(int) - a).max() <= 1  # a flat patch looks like calm water


def test_hud_and_errors(small):
    img = small.render(Water(1), boat_state(), Camera(), hud={"speed": 3.14159, "mode": "x"})
    plain = small.render(Water(1), boat_state(), Camera())
    assert not np.array_equal(img[:40, :80], plain[:40, :80])
    with pytest.raises(ValueError, match=r"state_np must have shape \(B, 13\), got \(1, 12\)"):
        small.render(Water(1), np.zeros((1, 12)), Camera())
    with pytest.raises(ValueError, match=r"boat_index must be an int in \[0, 1\) .*got 1"):
        small.render(Water(1), boat_state(), Camera(), boat_index=1)
    with pytest.raises(ValueError, match=r"unknown marker keys \['buoys'\]"):
        small.render(Water(1), boat_state(), Camera(), markers={"buoys": []})


@pytest.mark.parametrize(
    "width, height, name",
    [(100_000, 10, "width"), (20.5, 20, "width"), (64, 0, "height"), (64, True, "height"),
     (64, "64", "height"), (MAX_IMAGE_SIDE + 1, 64, "width")],
)  # fmt: skip
def test_image_size_is_checked_before_any_buffer_is_sized(width, height, name):
    """An image side out of [1, MAX_IMAGE_SIDE] or not an int is refused by
    name (a 100000 x 10 frame once overflowed the grid's 32-bit indices)."""
    with pytest.raises(ValueError, match=f"{name} must be an int in \\[1, {MAX_IMAGE_SIDE}\\] px"):
        Renderer(width, height)


def test_a_batch_too_large_for_one_launch_is_refused():
    r = Renderer(16, 16)
    r._grid = (2**13, 2**13)  # as a 16 x 16 grid this large would be (no real allocation)
    with pytest.raises(ValueError, match="a batch of 4 frames of 16 x 16 px is too large"):
        r._buffers(4, 8)


def golden_scene():
    sea = SinusoidSea(n=64, patch_size=32.0)
    state = boat_state(z=0.0, yaw=0.3)
    state[0, 2] = Water(1, ambient=sea).height([[0.0, 0.0]])[0, 0]
    wake = VWake(1, m=64, size=32.0, amplitude=0.3)
    wake.stamp(state)
    markers = {
        "waypoints": np.array([[12.0, 8.0, 0.0], [20.0, -4.0, 0.0]]),
        "active_waypoint": 0,
        "path": np.array([[0.0, 0.0], [12.0, 8.0], [20.0, -4.0]]),
        "station": (6.0, -6.0, 3.0),
    }
    return Water(1, ambient=sea, wake=wake), state, Camera(yaw=0.5, pitch=0.3), markers


def test_overlays_are_drawn_on_every_pixel_of_the_line():
    """The full shading takes an odd water pixel's colour from its two
    neighbours; the path and station overlays are still each pixel's own: the
    pixels they change form runs with no one-pixel holes."""
    water, state, _, markers = golden_scene()
    lines = {"path": markers["path"], "station": markers["station"]}
    r = Renderer(320, 240)
    cam = Camera(mode="top")
    with_lines = r.render(water, state, cam, markers=lines).astype(int)
    without = r.render(water, state, cam).astype(int)
    changed = np.abs(with_lines - without).max(axis=-1) > 20
    assert changed.sum() > 1000
    holes = changed[:, :-2] & ~changed[:, 1:-1] & changed[:, 2:]
    assert holes.sum() == 0
    # odd and even columns alike
    odd, even = changed[:, 1::2].sum(), changed[:, 0::2].sum()
    assert 0.9 < odd / even < 1.1


def _golden_frame(name):
    if name == "chase":
        water, state, cam, markers = golden_scene()
    else:
        water, state, cam = reference_scenes()[name]
        markers = None
    return Renderer(160, 120).render(water, state, cam, markers=markers)


@pytest.mark.parametrize("name", ["chase", "calm", "rough", "wake", "top"])
def test_golden_image(name):
    img = _golden_frame(name)
    path = GOLDEN_DIR / f"{name}_160x120.png"
    if os.environ.get("BOAT_GYM_REGEN_GOLDEN"):
        GOLDEN_DIR.mkdir(exist_ok=True)
        cv2.imwrite(str(path), img[:, :, ::-1])
    assert path.exists(), "golden image missing: see this module's docstring"
    ref = cv2.imread(str(path))[:, :, ::-1]
    mad = np.abs(img.astype(float) - ref.astype(float)).mean()
    assert mad < GOLDEN_MAD, f"{name}: mean abs difference {mad:.2f} >= {GOLDEN_MAD}"


def test_video_writer(tmp_path, small):
    frames = [small.render(Water(1), boat_state(yaw=0.1 * k), Camera()) for k in range(12)]
    path = write_video(iter(frames), tmp_path / "clip.mp4", fps=10)
    assert Path(path).exists() and video_frame_count(path) == 12
    with pytest.raises(ValueError, match="no frames to write"):
        write_video([], tmp_path / "empty.mp4")
