"""The renderer's look: foam history, prop wash, hull colours, cameras, the V
of a wake seen from above, and artifact scans (blown-out blobs, seams)."""

import dataclasses
import math

import cv2
import numpy as np
import pytest

from boat_gym.render import Camera, RenderConfig, Renderer, camera_frame, project_points
from boat_gym.render.quality import saturated_blobs, seam_lines
from boat_gym.render.synthetic import VWake, reference_scenes
from boat_gym.water.water import Water

KELVIN = math.degrees(math.asin(1.0 / 3.0))  # 19.47 deg, VWake's half-angle


def boats(*xy_yaw, z=0.05):
    s = np.zeros((len(xy_yaw), 13))
    for b, (x, y, yaw) in enumerate(xy_yaw):
        s[b, :3] = x, y, z
        s[b, 3], s[b, 6] = math.cos(yaw / 2), math.sin(yaw / 2)
    return s


@pytest.fixture(scope="module")
def scenes():
    return reference_scenes()


def test_foam_grows_decays_and_stays_in_the_world():
    cfg = RenderConfig()
    r = Renderer(64, 48)
    state = boats((0.0, 0.0, 0.0))
    wake = VWake(1, m=64, size=40.0, amplitude=0.3)
    wake.stamp(state)
    water = Water(1, wake=wake)
    r.render(water, state, Camera(mode="top"), time=0.0)
    f0, o0 = r.foam.foam(0)
    # a first frame credits foam_warmup s of growth at most at the full source
    assert f0.max() == pytest.approx(1.0 - math.exp(-cfg.foam_rate * cfg.foam_warmup), abs=1e-4)
    assert (f0 > 0.05).sum() > 50
    wake.reset()  # the wake is gone: foam only decays
    r.render(water, state, Camera(mode="top"), time=cfg.foam_max_dt)
    f1, o1 = r.foam.foam(0)
    np.testing.assert_allclose(f1, f0 * math.exp(-cfg.foam_max_dt / cfg.foam_decay), atol=2e-6)
    # the boat moves 10 m: the window follows it, the foam stays where it formed
    moved = boats((10.0, 0.0, 0.0))
    r.render(water, moved, Camera(mode="top"), time=cfg.foam_max_dt + 1.0)
    f2, o2 = r.foam.foam(0)
    shift = np.rint((o2 - o1) / cfg.foam_map_cell).astype(int)
    assert shift[0] == round(10.0 / cfg.foam_map_cell) and shift[1] == 0
    old = f1[shift[0] :, :]
    np.testing.assert_allclose(
        f2[: old.shape[0], :], old * math.exp(-1.0 / cfg.foam_decay), atol=2e-6
    )
    # a longer gap credits foam_max_dt only; the clock going back starts anew
    r.render(water, moved, Camera(mode="top"), time=60.0)
    f3, _ = r.foam.foam(0)
    np.testing.assert_allclose(f3, f2 * math.exp(-cfg.foam_max_dt / cfg.foam_decay), atol=2e-6)
    r.render(water, moved, Camera(mode="top"), time=1.0)
    assert r.foam.foam(0)[0].max() == 0.0


def test_prop_wash_only_behind_the_transom_with_throttle():
    cfg = RenderConfig()
    r = Renderer(64, 48)
    state = boats((3.0, -2.0, 0.5))
    water = Water(1)
    r.render(water, state, Camera(mode="top"), throttle=[0.0], time=0.0)
    assert r.foam.foam(0)[0].max() == 0.0
    r.reset_foam()
    r.render(water, state, Camera(mode="top"), throttle=[1.0], time=0.0)
    f, origin = r.foam.foam(0)
    assert 0.9 < f.max() <= 1.0 - math.exp(-cfg.prop_wash * cfg.foam_warmup) + 1e-6
    i, j = np.nonzero(f > 0.01)
    x = origin[0] + (i + 0.5) * cfg.foam_map_cell - 3.0
    y = origin[1] + (j + 0.5) * cfg.foam_map_cell + 2.0
    c, s = math.cos(0.5), math.sin(0.5)
    along = x * c + y * s  # body x of each foam texel
    lateral = -x * s + y * c
    assert along.max() < r.stern_x + 0.3 + cfg.foam_map_cell
    assert along.min() > r.stern_x - 4.0 - cfg.foam_map_cell
    assert np.abs(lateral).max() < 2.0


def test_each_boat_its_own_hull_colour():
    state = boats((0.0, 0.0, 0.0), (-9.0, 0.0, 0.0))
    cam = Camera(mode="side", pitch=0.1, distance=12.0, frame_all=True)
    img = Renderer(320, 240).render(Water(2, ambient_index=[0, 0]), state, cam).astype(int)
    frame = camera_frame(cam, state[0], state)
    uv, _ = project_points(frame, 320, 240, [[0.0, 0.78, 0.3], [-9.0, 0.78, 0.3]])
    (i0, j0), (i1, j1) = np.floor(uv).astype(int)
    red, white = img[j0, i0], img[j1, i1]
    assert red[0] > red[1] + 60 and red[0] > red[2] + 60
    assert white.min() > 140 and white.max() - white.min() < 50


def test_side_orbit_and_frame_all_cameras():
    s = boats((2.0, 1.0, 0.6))[0]
    left = np.array([-math.sin(0.6), math.cos(0.6), 0.0])
    f = camera_frame(Camera(mode="side", pitch=0.2, distance=10.0), s)
    assert np.dot(f.eye - s[:3], left) == pytest.approx(10.0 * math.cos(0.2), abs=1e-9)
    orbit = Camera(mode="orbit", yaw=0.3, pitch=0.4, distance=25.0, center=(5.0, 5.0, 0.0))
    f1 = camera_frame(orbit, s)
    f2 = camera_frame(orbit, boats((-7.0, 3.0, 2.0))[0])  # another boat, another heading
    assert np.allclose(f1.eye, f2.eye) and np.linalg.norm(f1.eye - [5, 5, 0]) == pytest.approx(25)
    group = boats((0.0, 0.0, 0.0), (60.0, 30.0, 1.0), (-20.0, 45.0, 2.0))
    for mode in ("chase", "top"):
        f = camera_frame(Camera(mode=mode, frame_all=True, fov=50.0), group[0], group)
        uv, depth = project_points(f, 640, 480, group[:, :3])
        assert np.all(depth > 0)
        assert np.all((uv > 0) & (uv < [640, 480]))
    with pytest.raises(ValueError, match="center"):
        camera_frame(Camera(mode="orbit", center=(0.0, 1.0)), s)


def _v_arm_offsets(img, plain, cam, state, w, h, backs):
    """Lateral offset (m) of the wake's left and right arm at each distance
    behind the boat: the largest change the wake makes along that line."""
    diff = np.abs(img.astype(float) - plain.astype(float)).sum(axis=2)
    frame = camera_frame(cam, state[0])
    eta = np.linspace(-12.0, 12.0, 481)
    out = []
    for b in backs:
        uv, _ = project_points(frame, w, h, np.stack([-b + 0 * eta, eta, 0 * eta], axis=1))
        ij = np.floor(uv).astype(int)
        ok = (ij[:, 0] >= 0) & (ij[:, 0] < w) & (ij[:, 1] >= 0) & (ij[:, 1] < h)
        d = np.where(ok, diff[np.clip(ij[:, 1], 0, h - 1), np.clip(ij[:, 0], 0, w - 1)], 0)
        port, stbd = eta > 1.2, eta < -1.2
        out.append((eta[port][np.argmax(d[port])], -eta[stbd][np.argmax(d[stbd])]))
    return np.array(out)


def test_v_opening_angle_in_a_top_view_matches_the_wake():
    w, h = 320, 320
    state = boats((0.0, 0.0, 0.0))
    cam = Camera(mode="top", distance=32.0)
    wake = VWake(1, m=128, size=40.0, amplitude=0.1)
    wake.stamp(state)
    img = Renderer(w, h).render(Water(1, wake=wake), state, cam)
    plain = Renderer(w, h).render(Water(1), state, cam)
    backs = np.linspace(5.0, 15.0, 11)
    arms = _v_arm_offsets(img, plain, cam, state, w, h, backs)
    for side in (0, 1):
        slope = np.polyfit(backs, arms[:, side], 1)[0]
        angle = math.degrees(math.atan(slope))
        assert abs(angle - KELVIN) < 0.2 * KELVIN, (side, angle)


def test_reference_frames_have_no_blown_out_blobs_or_seams(scenes):
    r = Renderer(640, 480)
    for name, (water, state, cam) in scenes.items():
        img = r.render(water, state, cam)
        assert saturated_blobs(img) == [], name
        assert seam_lines(img) == [], name


def test_the_scans_find_what_they_look_for():
    y, x = np.mgrid[0:240, 0:320].astype(float)
    # a crease: brightness slope changes along a diagonal line
    d = (x - 0.8 * y - 60.0) / math.hypot(1.0, 0.8)
    grey = 90 + 0.25 * d + 0.35 * np.maximum(d, 0.0)
    img = np.repeat(grey[:, :, None], 3, axis=2).clip(0, 255).astype(np.uint8)
    lines = seam_lines(img)
    assert lines and all(abs(a - math.degrees(math.atan2(1, 0.8))) < 4 for *_, a in lines)
    smooth = np.repeat((90 + 0.25 * d)[:, :, None], 3, axis=2).clip(0, 255).astype(np.uint8)
    assert seam_lines(smooth) == []
    cv2.circle(img, (200, 150), 12, (255, 255, 255), -1)
    blobs = saturated_blobs(img)
    assert len(blobs) == 1 and abs(blobs[0] - math.pi * 12**2) < 60


def test_foam_decay_survives_folding_the_window_decay_back():
    """Foam decays exactly as exp(-t / foam_decay) over many frames, also
    after the window's accumulated decay K is folded back into its texels."""

    cfg = RenderConfig(foam_decay=1.0, foam_max_dt=2.0)
    r = Renderer(64, 48, config=cfg)
    state = boats((0.0, 0.0, 0.0))
    wake = VWake(1, m=64, size=40.0, amplitude=0.3)
    wake.stamp(state)
    water = Water(1, wake=wake)
    r.render(water, state, Camera(mode="top"), time=0.0)
    f0, _ = r.foam.foam(0)
    wake.reset()
    folded = False
    for k in range(1, 7):
        r.render(water, state, Camera(mode="top"), time=1.0 * k)
        folded |= r.foam._windows[0][4] > math.exp(-1.0 * k) * 1.5
        f, _ = r.foam.foam(0)
        np.testing.assert_allclose(f, f0 * math.exp(-1.0 * k), atol=1e-6, rtol=1e-4)
    assert folded  # the first frame credits foam_warmup = 2 s: K < 1e-3 by frame 5


def test_foam_grows_only_where_the_wake_is_strong_enough_and_nowhere_else(monkeypatch):
    """The foam pass visits only the wake-map cells whose strength can exceed
    ``foam_source_start`` (``Renderer._wake_foam_boxes``): the foam it grows
    is the foam the whole map grows, texel for texel, for particle wakes
    in turns and on straight runs, with and without the prop wash."""
    from boat_gym.render import renderer as R

    from .test_batch import _particle_wake_scene

    water, state = _particle_wake_scene(3)
    state[1, 3], state[1, 6] = math.cos(0.6), math.sin(0.6)
    state[2, :2] += (25.0, -10.0)  # outside the others' maps
    whole = R.Renderer._wake_foam_boxes

    def full(meta, wake_meta, wake_maps, m, src0):
        out = whole(meta, wake_meta, wake_maps, m, src0)
        on = meta[:, 3] > 0.0
        out[on, 0] = meta[on, :2] + 1.5 * meta[on, 2:3]
        out[on, 1] = meta[on, :2] + (m - 1.5) * meta[on, 2:3]
        return out

    maps, wmeta = water.wake.view(state)
    meta = wmeta.to_numpy().astype(float)
    boxes = whole(meta, wmeta, maps, 64, RenderConfig().foam_source_start)
    # boats 0 and 1 sit in their wakes (strong cells, behind them: less than
    # the map), boat 2 has moved out of every wake (no cell)
    assert np.all(boxes[:2, 0] < boxes[:2, 1]) and np.all(boxes[2, 0] > boxes[2, 1])
    assert np.all(
        np.prod(boxes[:2, 1] - boxes[:2, 0], axis=1) < 0.8 * (40.0 - 3.0 * meta[:2, 2]) ** 2
    )
    for throttle in (0.0, 0.8):
        got = []
        for grow in (whole, full):
            monkeypatch.setattr(R.Renderer, "_wake_foam_boxes", staticmethod(grow))
            r = Renderer(48, 36)
            for t in (4.0, 4.5):
                r.render_batch(
                    water, state, Camera(mode="top"), throttle=np.full(3, throttle), times=[t] * 3
                )
            got.append(np.stack([r.foam.foam(b)[0] for b in range(3)]))
        assert got[0][:2].max() > 0.1
        np.testing.assert_array_equal(got[0], got[1])


def _frame_changes(r, water, state, cam, move):
    """Mean absolute grey change between consecutive frames while ``move(k)``
    gives the (state, camera) of frame k."""
    prev, out = None, []
    for k in range(12):
        s, c = move(k)
        img = r.render(water, s, c, time=0.0).astype(float).mean(axis=2)
        if prev is not None:
            out.append(np.abs(img - prev).mean())
        prev = img
    return np.array(out)


@pytest.mark.parametrize("name", ["rough", "wake", "top"])
def test_the_projected_grid_does_not_pop_as_the_camera_moves(scenes, name):
    """A camera gliding over a frozen sea changes the picture smoothly: every
    step of a steady glide changes it by about as much as the others (no
    frame where the grid snaps), and half the step changes it half as much
    (the change goes to zero with the motion: no snapping floor)."""
    water, state, cam = scenes[name]
    r = Renderer(320, 240)

    def glide(step):
        def move(k):
            s = state.copy()
            s[:, 0] += step * k
            s[:, 1] += 0.5 * step * k
            return s, cam

        return move

    def turn(step):
        def move(k):
            return state, dataclasses.replace(cam, yaw=cam.yaw + step * k)

        return move

    for motion, step in ((glide, 0.02), (turn, math.radians(0.2))):
        full = _frame_changes(r, water, state, cam, motion(step))
        half = _frame_changes(r, water, state, cam, motion(0.5 * step))
        assert np.median(full) > 0, (name, motion.__name__)
        assert full.max() < 1.5 * np.median(full), (name, motion.__name__, full)
        assert half.max() < 1.5 * np.median(half), (name, motion.__name__, half)
        ratio = np.median(full) / np.median(half)
        assert 1.6 < ratio < 2.4, (name, motion.__name__, ratio)
