"""A batch of frames in one launch (Renderer.render_batch) draws what the
one-frame path (Renderer.render) draws, boat by boat, foam history included;
the batched camera poses; the pixel-observation (fast) shading."""

import math

import numpy as np
import pytest

from boat_gym.render import Camera, RenderConfig, Renderer, camera_frame
from boat_gym.render.camera import camera_frames
from boat_gym.render.synthetic import SinusoidSea, VWake
from boat_gym.water.water import Water

#: the batch against one frame at a time, 0-255 scale (the same kernel and
#: arithmetic: any difference is a bug, these only absorb rounding)
BATCH_MAD = 0.05
BATCH_MAX = 8


def _scene(num=3):
    s = np.zeros((num, 13))
    s[:, 0] = np.arange(num) * 6.0
    s[:, 1] = np.arange(num) * 2.0
    yaw = 0.2 * np.arange(num)
    s[:, 3], s[:, 6] = np.cos(yaw / 2), np.sin(yaw / 2)
    wake = VWake(num, m=64, size=30.0, amplitude=0.3)
    wake.stamp(s)
    water = Water(num, ambient=SinusoidSea(n=64, patch_size=32.0), wake=wake)
    s[:, 2] = water.height(s[:, :2])[:, 0]
    markers = [
        {
            "waypoints": np.array([[12.0 + k, 6.0, 0.0], [25.0, -4.0 + k, 0.0]]),
            "active_waypoint": k % 2,
            "path": np.array([[0.0, 0.0], [12.0, 6.0]]),
            "station": (5.0 + k, -5.0, 3.0),
        }
        for k in range(num)
    ]
    return water, s, markers


def test_batch_matches_one_frame_at_a_time_over_frames():
    water, state, markers = _scene(3)
    batch, single = Renderer(96, 72), Renderer(96, 72)
    cam = Camera(pitch=0.35, distance=10.0)
    throttle = np.array([0.9, 0.0, 0.6])
    diffs = []
    for k, t in enumerate((0.0, 0.2, 0.4)):
        imgs = batch.render_batch(
            water,
            state,
            cam,
            boats=[0, 1, 2],
            markers=markers,
            throttle=throttle,
            times=[t] * 3,
        )
        assert imgs.shape == (3, 72, 96, 3) and imgs.dtype == np.uint8
        for b in range(3):
            one = single.render(
                water, state, cam, boat_index=b, markers=markers[b], throttle=throttle, time=t
            )
            d = np.abs(imgs[b].astype(np.int16) - one.astype(np.int16))
            diffs.append((d.mean(), d.max()))
        # the frames are of different boats: they must differ from each other
        assert np.abs(imgs[0].astype(int) - imgs[1].astype(int)).mean() > 5.0
        state[:, 0] += 0.5 * k
    mad = max(m for m, _ in diffs)
    mx = max(x for _, x in diffs)
    assert mad <= BATCH_MAD and mx <= BATCH_MAX, (mad, mx)
    # the foam histories advanced alike (boat 0 has its throttle on)
    fb, ob = batch.foam.foam(0)
    fs, os_ = single.foam.foam(0)
    assert fb.max() > 0.01
    np.testing.assert_allclose(fb, fs, atol=1e-5)
    np.testing.assert_array_equal(ob, os_)


def test_batch_of_a_subset_in_any_order():
    water, state, markers = _scene(3)
    r = Renderer(64, 48)
    full = r.render_batch(water, state, boats=[2, 0], markers=[markers[2], markers[0]])
    one = Renderer(64, 48).render(water, state, boat_index=0, markers=markers[0])
    d = np.abs(full[1].astype(np.int16) - one.astype(np.int16))
    assert d.mean() <= BATCH_MAD and d.max() <= BATCH_MAX


@pytest.mark.parametrize(
    "boats, err",
    [([0, 0], ValueError), ([3], ValueError), ([-1], ValueError), ([0.5], TypeError)],
)
def test_batch_rejects_bad_boats(boats, err):
    water, state, _ = _scene(3)
    with pytest.raises(err, match="boats"):
        Renderer(32, 24).render_batch(water, state, boats=boats)


def test_batch_needs_one_marker_entry_per_frame():
    water, state, markers = _scene(3)
    with pytest.raises(ValueError, match="one entry per frame"):
        Renderer(32, 24).render_batch(water, state, boats=[0, 1], markers=markers)
    assert Renderer(32, 24).render_batch(water, state, boats=[]).shape == (0, 24, 32, 3)


@pytest.mark.parametrize(
    "cam",
    [
        Camera(),
        Camera(mode="side", yaw=0.3, pitch=0.2),
        Camera(mode="top", yaw=0.4),
        Camera(mode="top", relative=False),
        Camera(mode="orbit", yaw=1.0, pitch=0.5, center=(3.0, 1.0, 0.0)),
        Camera(yaw=2.0, pitch=math.pi / 2, relative=False),
        Camera(frame_all=True),
    ],
)
def test_camera_frames_match_camera_frame(cam):
    _, state, _ = _scene(3)
    frames = camera_frames(cam, state, [state] * 3)
    for k in range(3):
        f = camera_frame(cam, state[k], state)
        for name in ("eye", "forward", "right", "up"):
            np.testing.assert_allclose(frames[name][k], getattr(f, name), atol=1e-12)


def test_observation_sized_renderers_use_the_fast_shading():
    assert Renderer(96, 96).config.shading == "fast"
    assert Renderer(128, 128).config.grid_step == RenderConfig.observation().grid_step
    assert Renderer(160, 120).config == RenderConfig()
    assert Renderer(96, 96, config=RenderConfig()).config.shading == "full"
    with pytest.raises(ValueError, match="shading"):
        RenderConfig(shading="cheap")


def test_fast_shading_draws_the_same_scene():
    """The observation mode shows the same sea, wake, foam, hull and markers
    as the full shading, with less detail: close on average, and the hulls
    where the full shading draws them."""
    water, state, markers = _scene(3)
    cam = Camera(pitch=0.35, distance=10.0)
    fast = Renderer(96, 72, config=RenderConfig.observation())
    full = Renderer(96, 72, config=RenderConfig())
    args = dict(boats=[0, 1, 2], markers=markers, throttle=np.full(3, 0.8), times=[0.0] * 3)
    a = fast.render_batch(water, state, cam, **args).astype(float)
    b = full.render_batch(water, state, cam, **args).astype(float)
    # (the foam's texture and the finer waves are the difference: about 10 levels)
    assert np.abs(a - b).mean() < 14.0
    # the hulls: the pixels a hull-less mesh changes, alike in both shadings
    masks = []
    for cfg, img in ((RenderConfig.observation(), a), (RenderConfig(), b)):
        tiny = np.array([[0, 0, -90.0], [0.01, 0, -90], [0, 0.01, -90]])
        hidden = Renderer(96, 72, tiny, np.array([[0, 1, 2]]), config=cfg)
        c = hidden.render_batch(water, state, cam, **args).astype(float)
        masks.append(np.abs(img - c).sum(axis=3) > 60)
    assert masks[1].sum() > 100
    assert (masks[0] & masks[1]).sum() > 0.8 * (masks[0] | masks[1]).sum()


def _particle_wake_scene(num=2):
    """Boats on a sinusoid sea with a wave-particle wake (hull windows, as
    the envs have) after 40 steps of boxes at 5 m/s."""
    from boat_gym.water.synthetic import Source, box_rows
    from boat_gym.water.wake import Wake, WakeConfig

    wake = Wake(num, config=WakeConfig.rl(hull_window=9.0))
    box = box_rows(0.0, 0.0, 8.0, 3.0, 0.6, (5.0, 0.0, 0.0), nx=16, ny=6)
    src = Source([box] * num, np.tile(np.r_[0.0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0], (num, 1)))
    t = 0.0
    for _ in range(40):
        t += 0.1
        src.move((0.5, 0.0))
        wake.step(t, 0.1, src.state, src.sub, src.nsub)
    s = np.array(src.state.to_numpy(), dtype=np.float64)
    water = Water(num, ambient=SinusoidSea(n=64, patch_size=32.0), wake=wake)
    s[:, 2] = water.height(s[:, :2])[:, 0]
    return water, s


def test_observation_frames_sample_a_coarser_wake_map():
    """The observation config samples the wake at ``wake_view_resolution``
    (32) texels over the wake's map, not its 64: a quarter of the map's
    cost, and the frames stay within a few levels of those from the full
    map (2.4 levels in this scene, against 21 without the wake)."""
    water, state = _particle_wake_scene()
    cam = Camera(pitch=0.5, distance=14.0)
    obs = RenderConfig.observation()
    assert obs.wake_view_resolution == 32 and RenderConfig().wake_view_resolution is None
    coarse = Renderer(96, 96, config=obs)
    fine = Renderer(96, 96, config=RenderConfig.observation(wake_view_resolution=None))
    a = coarse.render_batch(water, state, cam, times=[4.0, 4.0]).astype(float)
    b = fine.render_batch(water, state, cam, times=[4.0, 4.0]).astype(float)
    maps, meta = coarse._view_maps
    assert maps.shape[1:3] == (32, 32) and np.allclose(meta.to_numpy()[:, 2], 40.0 / 32)
    assert fine._view_maps[0].shape[1:3] == (64, 64)
    assert np.abs(a - b).mean() < 3.0
    # the wake shows: a frame without it differs far more
    calm = Water(2, ambient=water.ambient)
    c = Renderer(96, 96, config=obs).render_batch(calm, state, cam, times=[4.0, 4.0]).astype(float)
    assert np.abs(c - b).mean() > 5.0 * np.abs(a - b).mean()
    # a value above the wake's own resolution is capped at it
    capped = Renderer(96, 96, config=RenderConfig.observation(wake_view_resolution=512))
    capped.render_batch(water, state, cam, times=[4.0, 4.0])
    assert capped._view_maps[0].shape[1:3] == (64, 64)
    with pytest.raises(ValueError, match="wake_view_resolution"):
        RenderConfig(wake_view_resolution=3)


def _per_frame(markers):
    from boat_gym.render.renderer import _parse_markers

    parsed = [_parse_markers(m) for m in markers]
    wps = np.concatenate([p[0] for p in parsed]) if parsed else np.zeros((0, 4))
    return (
        wps,
        [len(p[0]) for p in parsed],
        [p[1] for p in parsed],
        [p[2] for p in parsed],
    )


@pytest.mark.parametrize(
    "markers",
    [
        # uniform: the batch is parsed in numpy
        [
            {"waypoints": np.arange(9.0).reshape(3, 3) + k, "active_waypoint": k % 4}
            for k in range(5)
        ],
        [{"waypoints": np.arange(6.0).reshape(3, 2), "active_waypoint": -1} for _ in range(3)],
        [{"path": np.arange(8.0).reshape(4, 2) * k} for k in range(3)],
        [{"station": (k, 2.0 * k, 5.0)} for k in range(4)],
        [{"waypoints": np.zeros((2, 3))} for _ in range(2)],
        # not uniform: one frame at a time
        [{"waypoints": np.zeros((2, 3)), "active_waypoint": 1}, None, {"station": (1, 2, 3)}],
        [{"path": np.zeros((3, 2))}, {"path": np.ones((5, 2))}],
        [{"waypoints": np.ones((3, 3)), "active_waypoint": None}, {"waypoints": np.ones((3, 3))}],
        [{}, {}],
        [],
    ],
)
def test_marker_batch_parses_as_one_frame_at_a_time(markers):
    """The batch parse (numpy over frames with the same keys and shapes)
    gives every frame what ``_parse_markers`` gives it alone."""
    from boat_gym.render.renderer import _parse_marker_batch

    wps, nwp, paths, npath, stations, has = _parse_marker_batch(markers)
    ref_wps, ref_nwp, ref_paths, ref_st = _per_frame(markers)
    np.testing.assert_array_equal(wps, ref_wps)
    np.testing.assert_array_equal(nwp, ref_nwp)
    np.testing.assert_array_equal(npath, [len(p) for p in ref_paths])
    for p, q in zip(paths, ref_paths, strict=True):
        np.testing.assert_array_equal(np.asarray(p).reshape(-1, 2), q.reshape(-1, 2))
    np.testing.assert_array_equal(has, [s is not None for s in ref_st])
    for k, s in enumerate(ref_st):
        if s is not None:
            np.testing.assert_array_equal(stations[k], s)


@pytest.mark.parametrize(
    "bad, match",
    [
        ({"waypoints": np.full((2, 3), np.nan)}, "finite"),
        ({"waypoints": np.zeros((2, 4))}, "shape"),
        ({"station": (1.0, 2.0)}, "station"),
        ({"path": np.zeros((3, 1))}, "shape"),
        ({"buoys": np.zeros((2, 3))}, "unknown marker keys"),
    ],
)
def test_marker_batch_raises_what_one_frame_raises(bad, match):
    from boat_gym.render.renderer import _parse_marker_batch

    with pytest.raises(ValueError, match=match):
        _parse_marker_batch([bad, bad])


@pytest.mark.parametrize("wind, coverage", [(12.0, 1.0), (12.0, 1e-6), (0.0, 1.0)])
def test_whitecap_ramps_are_the_ramp_of_each_world(wind, coverage):
    """The batched ramps (numpy over the frames' worlds) are each world's
    ``whitecap_ramp``, worlds repeated or not, whitecaps on or off, and the
    Monahan quantile of each world's Jacobian."""
    from scipy.special import ndtri

    from boat_gym.render.foam import FoamStore, monahan_whitecap_fraction
    from boat_gym.water.ocean import Ocean

    sea = Ocean(32, patch_size=60.0, wind_speed=wind, num_worlds=3, seed=4)
    worlds = [2, 0, 2, 1, 0]
    store = FoamStore()
    ramps = store.whitecap_ramps(sea, worlds, coverage)
    ref = np.array([FoamStore().whitecap_ramp(sea, w, coverage) for w in worlds])
    np.testing.assert_array_equal(ramps, ref)
    if wind > 0.0 and coverage == 1.0:
        assert np.all(ramps[:, 0] > ramps[:, 1]) and np.all(ramps > -10.0)
        # the ramp's start: the Monahan fraction's quantile of a normal fit
        # (mean 1) of the map's Jacobian, from the map's differences here
        m = sea.maps.to_numpy() if hasattr(sea.maps, "to_numpy") else np.asarray(sea.maps)
        cell = 60.0 / m.shape[1]
        for k, w in enumerate(worlds):
            mw = m[w]

            def d(c, axis, mw=mw):
                return (np.roll(mw[..., c], -1, axis) - np.roll(mw[..., c], 1, axis)) / (2 * cell)

            sd = np.std((1 + d(2, 0)) * (1 + d(3, 1)) - d(2, 1) * d(3, 0))
            frac = min(monahan_whitecap_fraction(wind), 0.5)
            np.testing.assert_allclose(
                ramps[k], [1 + sd * ndtri(frac), 1 + sd * ndtri(frac) - 0.5 * sd], rtol=1e-12
            )
    else:
        np.testing.assert_array_equal(ramps, np.tile([-1e6, -2e6], (5, 1)))
