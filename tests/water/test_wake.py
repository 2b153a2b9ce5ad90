"""Wave-particle wake (spec section 5) against analytic answers."""

import math

import numpy as np
import pytest
import taichi as ti

from boat_gym import backend
from boat_gym.water import wake_particles as wp
from boat_gym.water.synthetic import Source, boat_state, box_rows, empty_source
from boat_gym.water.wake import Wake, WakeConfig, particle_displacement
from boat_gym.water.water import NoWake, Water

VF = wp.VOLUME_FACTOR


def one_particle_wake(filt, pos, amp=0.3, cfg=None):
    cfg = cfg or WakeConfig(capacity=64, map_resolution=64, map_size=32.0, filter=filt)
    wk = Wake(1, config=cfg)
    # directed, dispersion 1e-3 (never splits in this test), at pos at t = 0
    wk.add_particles(0, [[pos[0] - 1.0, pos[1], 1.0, 0.0, 1.0, 0.0, amp, 1e-3]])
    src = empty_source()
    wk.rebuild_maps(src.state)
    return wk


def texel_centres(meta, m):
    i = np.arange(m) + 0.5
    x = meta[0] + i * meta[2]
    y = meta[1] + i * meta[2]
    return np.stack(np.meshgrid(x, y, indexing="ij"), axis=-1)


# --------------------------------------------------------------------------


def test_particle_kernel_is_eqs_3_5_3_6():
    r, a = 2.0, 0.7
    got = particle_displacement([[0.0, 0.0], [1.0, 0.0], [0.0, -1.0], [2.0, 0.0], [3, 3]], a, r)
    s2 = math.sqrt(2) / 2
    want = [[a, 0, 0], [a / 2, -a * s2, 0], [a / 2, 0, a * s2], [0, 0, 0], [0, 0, 0]]
    np.testing.assert_allclose(got, want, atol=1e-12)
    # the radial volume integral is pi (1/2 - 2/pi^2) a r^2 = 0.934 a r^2
    x = (np.arange(800) + 0.5) / 800 * 2 * r - r
    g = np.stack(np.meshgrid(x, x, indexing="ij"), -1)
    vol = particle_displacement(g, a, r)[..., 0].sum() * (2 * r / 800) ** 2
    assert vol == pytest.approx(VF * a * r * r, rel=1e-4)
    assert VF == pytest.approx(0.934, abs=5e-4)


def test_radial_polynomials_are_eqs_3_5_3_6():
    """The footprint filter's polynomials in t = 2 |p|^2 / r^2 - 1 (Horner in
    float32, as the map kernel evaluates them) give eqs. 3.5 / 3.6 per unit
    amplitude within 1e-6 (the interpolants alone within 1e-6 too), exactly
    zero weight at and beyond r being the kernel's select, not theirs."""
    from boat_gym.water import wake_map as wm

    r = 2.0
    rho = np.linspace(0.0, r, 40001)
    want = particle_displacement(np.stack([rho, np.zeros_like(rho)], -1), 1.0, r)
    pd, pg = wm.radial_polynomials()
    assert (len(pd) - 1, len(pg) - 1) == wm.RADIAL_DEG
    t32 = (rho.astype(np.float32) ** 2 * np.float32(2.0 / r**2) - np.float32(1.0)).astype(
        np.float32
    )

    def horner(c, t):
        y = np.full_like(t, np.float32(c[-1]))
        for a in c[-2::-1]:
            y = (y * t + np.float32(a)).astype(np.float32)
        return y

    assert np.abs(horner(pd, t32) - want[:, 0]).max() < 1e-6
    assert np.abs(horner(pg, t32) / r * rho - want[:, 1]).max() < 1e-6
    t = 2.0 * (rho / r) ** 2 - 1.0
    assert np.abs(np.polynomial.polynomial.polyval(t, pd) - want[:, 0]).max() < 1e-6
    assert np.abs(np.polynomial.polynomial.polyval(t, pg) / r * rho - want[:, 1]).max() < 1e-6
    # lower degrees do not reach it: the degrees are the smallest that do
    pd4, pg6 = wm.radial_polynomials(wm.RADIAL_DEG[0] - 1, wm.RADIAL_DEG[1] - 1)
    assert np.abs(np.polynomial.polynomial.polyval(t, pd4) - want[:, 0]).max() > 1e-6
    assert np.abs(np.polynomial.polynomial.polyval(t, pg6) / r * rho - want[:, 1]).max() > 1e-6


@pytest.mark.parametrize("filt", ["footprint", "exact"])
def test_one_particle_map_matches_analytic(filt):
    """Map texels equal eqs. 3.5 / 3.6 within 1e-3 of the amplitude (the exact
    filter: a particle on a texel centre, where point splatting is exact)."""
    a = 0.3
    cell = 0.5
    pos = (0.25 + 3 * cell, 0.25 - 5 * cell) if filt == "exact" else (1.37, -2.11)
    wk = one_particle_wake(filt, pos, a)
    maps, meta = wk.map_numpy()
    assert meta[0, 3] == 1.0 and meta[0, 2] == pytest.approx(cell)
    xy = texel_centres(meta[0], 64)
    want = particle_displacement(xy - np.array(pos), a, 2.0)
    assert np.abs(maps[0, ..., :3] - want).max() < 1e-3 * a
    assert np.abs(want[..., 0]).max() > 0.9 * a  # the particle is on the map
    # the direct evaluation (numpy helper) agrees too
    np.testing.assert_allclose(
        wk.displacement(xy.reshape(-1, 2)), want.reshape(-1, 3), atol=1e-5 * a
    )


def test_subdivision_conserves_amplitude_volume_and_lies_on_the_circle():
    cfg = WakeConfig(capacity=256, map_resolution=16, map_size=16.0, min_amplitude=0.0)
    wk = Wake(1, config=cfg)
    r, c = cfg.radius, cfg.particle_speed
    a, phi, l0, theta = 0.2, 0.6, 1.0, 0.4
    d = np.array([math.cos(theta), math.sin(theta)])
    o = np.array([3.0, -2.0])
    wk.add_particles(0, [[*o, *d, l0, 0.0, a, phi]])
    t_split = (r / (2 * phi) - l0) / c
    assert wk.particles(0)["split_time"][0] == pytest.approx(t_split, rel=1e-5)
    src = empty_source()
    wk.step(t_split + 1e-3, t_split + 1e-3, src.state, src.sub, src.nsub)
    p = wk.particles(0)
    assert wk.num_particles[0] == 3 and len(p["slot"]) == 3
    assert p["amplitude"].sum() == pytest.approx(a, rel=1e-6)
    assert (p["amplitude"] * VF * r * r).sum() == pytest.approx(a * VF * r * r, rel=1e-6)
    np.testing.assert_allclose(p["dispersion"], phi / 3, rtol=1e-6)
    np.testing.assert_allclose(p["birth_time"], t_split, rtol=1e-5)
    rel = p["birth"] - o
    np.testing.assert_allclose(np.hypot(rel[:, 0], rel[:, 1]), r / (2 * phi), rtol=1e-5)
    ang = np.sort(np.arctan2(rel[:, 1], rel[:, 0]))
    np.testing.assert_allclose(ang, theta + np.array([-phi / 3, 0, phi / 3]), atol=1e-5)
    np.testing.assert_allclose(p["direction"], rel / np.hypot(rel[:, :1], rel[:, 1:]), atol=1e-5)
    # a circular particle (phi = 2 pi) splits into 3 at 120 degrees, then a
    # step over two more generations gives 27 evenly spaced ones
    wk.reset()
    wk.add_particles(0, [[*o, 1.0, 0.0, 0.0, 0.0, a, 2 * math.pi]])
    t1 = r / (4 * math.pi) / c
    wk.step(t1 + 1e-3, t1 + 1e-3, src.state, src.sub, src.nsub)
    p = wk.particles(0)
    ang = np.sort(np.mod(np.arctan2(*(p["birth"] - o).T[::-1]), 2 * math.pi))
    np.testing.assert_allclose(np.diff(ang), 2 * math.pi / 3, atol=1e-5)
    t3 = 9 * r / (4 * math.pi) / c
    wk.step(t3 + 1e-3, t3 - t1, src.state, src.sub, src.nsub)
    p = wk.particles(0)
    assert len(p["slot"]) == 27
    assert p["amplitude"].sum() == pytest.approx(a, rel=1e-5)
    rel = p["birth"] - o
    np.testing.assert_allclose(np.hypot(*rel.T), 9 * r / (4 * math.pi), rtol=1e-5)
    ang = np.sort(np.mod(np.arctan2(rel[:, 1], rel[:, 0]), 2 * math.pi))
    np.testing.assert_allclose(np.diff(ang), 2 * math.pi / 27, atol=1e-4)


def test_children_below_min_amplitude_are_dropped_and_damping_culls():
    cfg = WakeConfig(
        capacity=64, map_resolution=16, map_size=16.0, min_amplitude=0.05, damping_time=1.0
    )
    wk = Wake(1, config=cfg)
    wk.add_particles(
        0,
        [
            [0, 0, 1, 0, 0, 0.0, 0.1, 2 * math.pi],  # children 0.1/3 < 0.05
            [0, 0, 1, 0, 1, 0.0, 0.2, 1e-3],
        ],
    )  # no split; dies at ln(4) s
    src = empty_source()
    wk.step(0.5, 0.5, src.state, src.sub, src.nsub)
    p = wk.particles(0)
    assert len(p["slot"]) == 1 and p["amplitude_now"][0] == pytest.approx(0.2 * math.exp(-0.5))
    assert p["death_time"][0] == pytest.approx(math.log(4.0), rel=1e-5)
    wk.step(1.5, 1.0, src.state, src.sub, src.nsub)
    assert wk.num_particles[0] == 0


def test_weak_splits_keep_splits_only_while_children_are_strong_enough():
    """weak_splits="keep": a circular particle of amplitude 0.5 due for three
    generations (children 0.5/27 < a_min = 0.05 <= 0.5/9) splits through two
    (9 children of 0.5/9); one due to split into children below a_min stops
    splitting and keeps its amplitude (the volume stays: sum a is conserved)."""
    r = 2.0
    cfg = WakeConfig(
        capacity=256, map_resolution=16, map_size=16.0, min_amplitude=0.05, weak_splits="keep"
    )
    c = cfg.particle_speed
    wk = Wake(1, config=cfg)
    wk.add_particles(
        0,
        [
            [0, 0, 1, 0, 0, 0.0, 0.5, 2 * math.pi],
            [5, 5, 1, 0, 1, 0.0, 0.1, 0.5],  # children 0.1/3 < 0.05: stays
        ],
    )
    # the circular one's generation-3 circle l_3 = 9 r / (4 pi)
    t = (9 * r / (4 * math.pi)) / c + 0.01
    src = empty_source()
    wk.step(t, t, src.state, src.sub, src.nsub)
    p = wk.particles(0)
    circ = np.hypot(*(p["origin"] - 0.0).T) < 1e-6
    assert circ.sum() == 9
    np.testing.assert_allclose(p["amplitude"][circ], 0.5 / 9, rtol=1e-5)
    # the weak one runs on unsplit, at its amplitude, and never splits again
    weak = ~circ
    assert weak.sum() == 1 and p["amplitude"][weak][0] == pytest.approx(0.1)
    assert p["split_time"][weak][0] > 1e29
    assert p["amplitude"].sum() == pytest.approx(0.6, rel=1e-5)
    # "drop" (the spec) loses both: 9 children of 0.5/9 is fine, 0.1/3 is dropped
    wk2 = Wake(1, config=cfg.replace(weak_splits="drop"))
    wk2.add_particles(0, [[5, 5, 1, 0, 1, 0.0, 0.1, 0.5]])
    wk2.step(t, t, src.state, src.sub, src.nsub)
    assert wk2.num_particles[0] == 0


def _random_hull(seed, deck=True):
    rng = np.random.default_rng(seed)
    rows = box_rows(
        0.3, -0.2, 5.0, 2.0, 0.6, (0, 0, 0), nx=10, ny=5, deck_depth=0.2 if deck else None
    )
    rows[:, 7:10] = rng.normal(size=(len(rows), 3))
    return rows


def test_emitted_volume_equals_wave_effects_and_pyramid_conserves_indirect():
    dt = 0.1
    cfg = WakeConfig(capacity=4096, map_resolution=32, map_size=32.0, min_amplitude=0.0)
    for seed, yaw in ((0, 0.0), (1, 0.7)):
        rows = _random_hull(seed)
        wk = Wake(1, config=cfg)
        src = Source([rows], boat_state((0.3, -0.2), yaw))
        wk.step(dt, dt, src.state, src.sub, src.nsub)
        p = wk.particles(0)
        e = rows[:, 6] * np.einsum("kc,kc->k", rows[:, 3:6], rows[:, 7:10]) * dt
        direct = (rows[:, 5] > 0) & (rows[:, 10] < 0.25)  # the deck
        vol = p["amplitude"] * VF * cfg.radius**2
        iso = p["dispersion"] >= wp.ISOTROPIC
        tol = 1e-4 * np.abs(e).sum()
        assert vol.sum() == pytest.approx(e.sum(), abs=tol)
        assert vol[iso].sum() == pytest.approx(e[direct].sum(), abs=tol)
        # indirect effects reach the silhouette boundary exactly
        assert vol[~iso].sum() == pytest.approx(e[~direct].sum(), abs=tol)
        assert (~iso).sum() >= 4 * 8  # one per boundary texel with volume
        # boundary particles point away from the hull, i.e. outwards
        out = p["birth"] - np.array([0.3, -0.2])
        assert np.all(np.einsum("kc,kc->k", out[~iso], p["direction"][~iso]) > 0)


def test_ring_buffer_caps_and_overwrites_oldest_first():
    cfg = WakeConfig(capacity=64, map_resolution=16, map_size=16.0)
    wk = Wake(1, config=cfg)
    for batch in range(3):
        rows = [[0, 0, 1, 0, 1, 0.0, 1.0 + batch * 100 + k, 1e-3] for k in range(40)]
        wk.add_particles(0, rows)
        assert wk.num_particles[0] == min(64, 40 * (batch + 1))
    amps = np.sort(wk.particles(0)["amplitude"])
    np.testing.assert_allclose(
        amps, np.sort([1.0 + b * 100 + k for b in (1, 2) for k in range(40)])[-64:]
    )
    # through the generator: a heaving hull emits more than the capacity
    rows = box_rows(0, 0, 4.0, 2.0, 0.5, (0, 0, -1.0), deck_depth=0.1)
    wk = Wake(1, config=WakeConfig(capacity=300, map_resolution=16, map_size=16.0))
    src = Source([rows], boat_state())
    births = []
    for k in range(6):
        wk.step(0.1 * (k + 1), 0.1, src.state, src.sub, src.nsub)
        assert 0 < wk.num_particles[0] <= 300
        births.append(np.sort(wk.particles(0)["birth_time"]))
    assert births[-1].min() > 0.1 + 1e-6  # the first step's particles are gone


def test_wake_envelope_is_the_mach_cone():
    """Circular waves from a source at U > c: half-angle asin(c / U)."""
    cfg = WakeConfig(capacity=60_000, map_resolution=128, map_size=100.0, min_amplitude=1e-6)
    c = cfg.particle_speed
    u, dt, steps = 3.0 * c, 0.1, 60
    plate = box_rows(0, 0, 1.0, 1.0, 0.3, (u, 0, 0.5), nx=2, ny=2, deck_depth=0.1)
    plate = plate[(plate[:, 5] > 0)]  # only the deck: direct effects
    wk = Wake(1, config=cfg)
    src = Source([plate], boat_state())
    for k in range(steps):
        src.move((u * dt, 0.0))
        wk.step(dt * (k + 1), dt, src.state, src.sub, src.nsub)
    xs = src.state_np[0, 0]
    p = wk.particles(0)
    behind = xs - p["position"][:, 0]
    sel = (behind > 15.0) & (behind < u * dt * steps - 5.0)
    ang = np.arctan2(np.abs(p["position"][sel, 1]), behind[sel])
    want = math.asin(c / u)
    assert ang.max() == pytest.approx(want, rel=0.15)
    # the same cone in the map: the outer edge of the wake |dz| > 2% of its peak
    maps, meta = wk.map_numpy()
    xy = texel_centres(meta[0], 128)
    dz = np.abs(maps[0, ..., 0])
    edge = []
    for x in (xs - 25.0, xs - 40.0):
        i = int(round((x - meta[0, 0]) / meta[0, 2] - 0.5))
        hit = np.flatnonzero(dz[i] > 0.02 * dz.max())
        edge.append(np.abs(xy[i, hit, 1]).max())
    slope = (edge[1] - edge[0]) / 15.0
    assert math.atan(slope) == pytest.approx(want, rel=0.15)


def test_inactive_wake_and_nowake_give_exactly_zero():
    rows = box_rows(0, 0, 4.0, 2.0, 0.5, (3.0, 0, 0.2), deck_depth=0.1)
    pts = np.stack(np.meshgrid(np.linspace(-10, 10, 9), np.linspace(-10, 10, 9)), -1).reshape(-1, 2)
    wk = Wake(1, config=WakeConfig(capacity=2048, map_resolution=64, map_size=40.0))
    src = Source([rows], boat_state())
    wk.step(0.1, 0.1, src.state, src.sub, src.nsub)
    wk.step(0.2, 0.1, src.state, src.sub, src.nsub)
    assert np.abs(Water(1, wake=wk).height(pts)).max() > 1e-4  # on: a wake
    wk.set_active(False)
    wk.step(0.3, 0.1, src.state, src.sub, src.nsub)
    assert np.all(Water(1, wake=wk).height(pts) == 0.0)
    maps, meta = wk.map_numpy()
    assert np.all(maps == 0.0) and np.all(meta[:, 3] == 0.0)
    off = Wake(1, config=WakeConfig(capacity=64, map_resolution=16, map_size=16.0, active=False))
    off.step(0.1, 0.1, src.state, src.sub, src.nsub)
    assert off.num_particles[0] == 0 and np.all(Water(1, wake=off).height(pts) == 0.0)
    assert np.all(Water(1, wake=NoWake(1)).height(pts) == 0.0)


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"capacity": 0}, "capacity"),
        ({"capacity": 2.5}, "capacity"),
        ({"radius": -1.0}, "radius"),
        ({"speed": 0.0}, "speed"),
        ({"min_amplitude": 2.0}, "min_amplitude"),
        ({"weak_splits": "merge"}, "weak_splits"),
        ({"damping_time": 0.0}, "damping_time"),
        ({"silhouette_resolution": 24}, "silhouette_resolution"),
        ({"direct_depth_tolerance": -0.1}, "direct_depth_tolerance"),
        ({"map_resolution": 4}, "map_resolution"),
        ({"map_size": float("nan")}, "map_size"),
        ({"filter": "gauss"}, "filter"),
        ({"split_capacity": 0}, "split_capacity"),
        ({"active": 1}, "active"),
        ({"radius": 20.0, "map_size": 10.0}, "radius"),
        ({"hull_window": 0.0}, "hull_window"),
        ({"hull_window": 200.0}, "hull_window"),
    ],
)
def test_bad_config_raises(kw, field):
    with pytest.raises(ValueError, match=field):
        WakeConfig(**kw)


def test_worlds_share_within_and_not_across_deterministically():
    rows = box_rows(0, 0, 4.0, 2.0, 0.5, (4.0, 0, 0.3), deck_depth=0.1)
    far = box_rows(500, 0, 4.0, 2.0, 0.5, (0, 0, 0), deck_depth=0.1)  # at rest: no effects
    states = np.concatenate([boat_state((0, 0)), boat_state((6.0, 3.0)), boat_state((0, 0))])

    def run():
        cfg = WakeConfig(capacity=4096, map_resolution=64, map_size=40.0)
        wk = Wake(3, boat_world=[0, 0, 1], config=cfg)
        src = Source([rows, far, far], states)
        for k in range(5):
            wk.step(0.1 * (k + 1), 0.1, src.state, src.sub, src.nsub)
        return wk

    wk, wk2 = run(), run()
    n = wk.num_particles
    assert n[0] > 0 and n[1] == 0
    maps, meta = wk.map_numpy()
    assert np.abs(maps[1, ..., 0]).max() > 1e-4  # boat 1 sees boat 0's wake
    assert np.all(maps[2] == 0.0)  # boat 2 is in another world
    np.testing.assert_array_equal(maps, wk2.map_numpy()[0])
    np.testing.assert_array_equal(wk._P.to_numpy(), wk2._P.to_numpy())
    wk.reset(worlds=[0])
    assert wk.num_particles[0] == 0 and np.all(wk.map_numpy()[0][:2] == 0.0)


@pytest.mark.parametrize("filt", ["footprint", "exact"])
def test_hull_window_maps_are_the_full_maps_texels(filt):
    """Per-step hull windows hold exactly (bit for bit) the full map's texels
    on the same grid, and ``view`` rebuilds the full map itself."""

    nb = 3
    rng = np.random.default_rng(4)
    state = np.zeros((nb, 13), backend.real_np())
    state[:, 0:2] = rng.uniform(-6.0, 6.0, (nb, 2))
    state[:, 3] = 1.0
    st = ti.ndarray(backend.real(), (nb, 13))
    st.from_numpy(state)
    base = dict(capacity=4096, map_resolution=64, map_size=40.0, filter=filt, min_amplitude=1e-6)
    full = Wake(nb, config=WakeConfig(**base))
    win = Wake(nb, config=WakeConfig(hull_window=9.0, **base))
    assert win.config.step_resolution == 16 and win.maps.shape == (nb, 16, 16, 4)
    rows = np.zeros((600, 8))
    rows[:, 0:2] = rng.uniform(-20.0, 20.0, (600, 2))
    ang = rng.uniform(0, 2 * np.pi, 600)
    rows[:, 2], rows[:, 3] = np.cos(ang), np.sin(ang)
    rows[:, 6] = rng.uniform(0.01, 0.05, 600)
    rows[:, 7] = 0.4
    for w in range(nb):
        full.add_particles(w, rows)
        win.add_particles(w, rows)
    full.rebuild_maps(st)
    win.rebuild_maps(st)
    fm, fmeta = full.map_numpy()
    wm_, wmeta = win.map_numpy()
    cell = 40.0 / 64
    assert np.any(wm_[..., 0] != 0.0)
    for b in range(nb):
        off = np.round((wmeta[b, :2] - fmeta[b, :2]) / cell).astype(int)
        assert np.allclose(wmeta[b, :2], fmeta[b, :2] + off * cell)
        block = fm[b, off[0] : off[0] + 16, off[1] : off[1] + 16]
        np.testing.assert_array_equal(wm_[b], block)
    vmaps, vmeta = win.view(st)
    np.testing.assert_array_equal(vmaps.to_numpy(), full.maps.to_numpy())
    np.testing.assert_array_equal(vmeta.to_numpy(), full.meta.to_numpy())
    # and without a window, view is the per-step map itself
    assert full.view(st)[0] is full.maps


def _hull_wake(boat_world, steps, **cfg):
    """Boxes at 5 m/s (one per boat) stepped through ``steps`` control steps;
    boat 1 of a shared world runs 6 m abeam of boat 0."""
    nb = len(boat_world)
    wk = Wake(nb, boat_world=boat_world, config=WakeConfig.rl(**cfg))
    states = boat_state(n=nb)
    states[:, 0] = 10.0 * np.arange(nb)
    states[1::2, 1] = 6.0
    rows = [box_rows(states[b, 0], states[b, 1], 8.0, 3.0, 0.6, (5.0, 0, 0)) for b in range(nb)]
    src = Source(rows, states)
    for k in range(steps):
        src.move((0.5, 0.0))
        wk.step(0.1 * (k + 1), 0.1, src.state, src.sub, src.nsub)
    return wk, src


@pytest.mark.parametrize(
    "cfg",
    [
        {"hull_window": 9.0},  # the envs' window: gathered from texel bins
        {},  # the full 64^2 map, gathered
        {"map_resolution": 128, "map_size": 20.0},  # r = 12.8 texels: scattered
    ],
)
def test_hull_wake_maps_are_the_analytic_sum_of_the_particles(cfg):
    """After 40 steps of hull emission and splitting (hundreds to thousands of particles,
    worlds of one and of two boats), every texel of every boat's map is eqs.
    3.5 / 3.6 summed over all its world's particles at the texel centre (the
    numpy reference ``Wake.displacement``), within the radial polynomials'
    error (1e-6 of each particle's amplitude, below the f32 sums')."""
    boat_world = [0, 0, 1]
    wk, src = _hull_wake(boat_world, 40, **cfg)
    maps, meta = wk.map_numpy()
    m = wk.config.step_resolution
    assert wk.num_particles.min() > 500
    for b, w in enumerate(boat_world):
        xy = texel_centres(meta[b], m).reshape(-1, 2)
        want = wk.displacement(xy, world=w).reshape(m, m, 3)
        scale = np.abs(want).max()
        assert scale > 1e-3  # the boat's window holds wake
        # the sum of |a| of the particles within r of a texel bounds the
        # polynomials' error; 2e-5 of the largest texel keeps a margin
        np.testing.assert_allclose(maps[b, ..., :3], want, rtol=0, atol=2e-5 * scale + 1e-7)
        assert np.all(maps[b, ..., 3] == 0.0)


def test_views_reuse_the_steps_particle_list_and_see_every_change():
    """Once a view exists, every step compacts the particles within its reach
    too, and the view at that time reuses the step's list instead of scanning
    the ring again (its compaction pass is skipped: ``xinfo``): the same map,
    bit for bit, as a view that compacts for itself. Adding particles,
    setting the time, reset and set_active make the list stale: the view
    after them holds the change. The step's own maps stay the same."""

    def view(wk, st, fresh=False):
        if fresh:
            wk._xinfo.fill(np.nan)
        return wk.view(st, resolution=32)[0].to_numpy().copy()

    wk, src = _hull_wake([0, 0, 1], 20, hull_window=9.0)
    plain, _ = _hull_wake([0, 0, 1], 20, hull_window=9.0)
    view(wk, src.state)  # creates the view: the steps widen their lists from now on
    for k in range(20, 24):
        src.move((0.5, 0.0))
        for w in (wk, plain):
            w.step(0.1 * (k + 1), 0.1, src.state, src.sub, src.nsub)
        # the one-boat world's list now reaches the view's texels: reused
        assert wk._xinfo.to_numpy()[1, 3] >= (16 + 2) * 40.0 / 32 + 2.0
        np.testing.assert_array_equal(wk.map_numpy()[0], plain.map_numpy()[0])
        reused = view(wk, src.state)
        np.testing.assert_array_equal(reused, view(wk, src.state, fresh=True))
        np.testing.assert_array_equal(reused, view(plain, src.state))
    # a boat moved by more than the reach allows: its world compacts again
    moved = src.state.to_numpy()
    moved[2, 0] += 3.0
    far = view(wk, moved)
    np.testing.assert_array_equal(far, view(wk, moved, fresh=True))
    # a particle added at the current time shows in the next view
    before = view(wk, src.state)
    t = float(wk.time()[1])
    x, y = src.state.to_numpy()[2, :2]
    wk.add_particles(1, [[x + 4.0, y, 1.0, 0.0, 0.0, t, 0.05, 2 * np.pi]])
    after = view(wk, src.state)
    assert np.abs(after[2] - before[2]).max() > 1e-3
    np.testing.assert_array_equal(after, view(wk, src.state, fresh=True))
    # set_time and set_active are seen as well
    wk.set_time(wk.time() + 0.5)
    later = view(wk, src.state)
    assert np.abs(later - after).max() > 1e-4
    np.testing.assert_array_equal(later, view(wk, src.state, fresh=True))
    wk.set_active(False)
    assert np.all(view(wk, src.state) == 0.0)


def test_a_one_off_view_leaves_the_steps_lists_at_the_hull_window():
    """``view(..., keep=False)`` (``World.surface_height``, which every reset
    calls) builds the view without widening the steps' compacted lists: the
    one-boat world keeps only the particles its hull window needs (fewer
    than a kept view makes it hold), the view is the same map as a kept
    view's, and the step's maps are the same bit for bit either way."""
    from boat_gym.water import wake_generator as wg
    from boat_gym.water import wake_particles as wpp

    def kept(wk):
        w = wk._wint
        return int(np.asarray(w if isinstance(w, np.ndarray) else w.to_numpy())[1, wpp.WINT.XN])

    once, src = _hull_wake([0, 0, 1], 20, hull_window=9.0)
    wide, _ = _hull_wake([0, 0, 1], 20, hull_window=9.0)
    a = once.view(src.state, keep=False)[0].to_numpy().copy()
    b = wide.view(src.state)[0].to_numpy().copy()
    np.testing.assert_array_equal(a, b)
    assert once._par_np[wg.PAR.REACH] == 0.0
    assert wide._par_np[wg.PAR.REACH] > 20.0
    for k in range(20, 23):
        src.move((0.5, 0.0))
        for w in (once, wide):
            w.step(0.1 * (k + 1), 0.1, src.state, src.sub, src.nsub)
        np.testing.assert_array_equal(once.map_numpy()[0], wide.map_numpy()[0])
        assert 0 < kept(once) < kept(wide)
    # a later kept view widens them from then on
    once.view(src.state)
    src.move((0.5, 0.0))
    for w in (once, wide):
        w.step(2.4, 0.1, src.state, src.sub, src.nsub)
    assert kept(once) == kept(wide)


def test_an_env_reset_does_not_widen_the_steps_lists():
    """An env's reset samples the surface under the boat (``World.surface_height``):
    the wake's steps still compact only what the hull window needs, until a
    frame is rendered."""
    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym.water import wake_generator as wg

    env = gym.make(
        "boat_gym/Waypoint-v1", render_mode="rgb_array", render_width=64, render_height=48
    )
    try:
        env.reset(seed=0)
        wk = env.unwrapped.world.water.wake
        assert wk.config.hull_window is not None
        assert wk._par_np[wg.PAR.REACH] == 0.0
        env.step(np.array([1.0, 0.0], np.float32))
        env.render()
        assert wk._par_np[wg.PAR.REACH] > wk.config.hull_window
    finally:
        env.close()


@pytest.mark.parametrize("filt", ["footprint", "exact"])
def test_coarse_view_is_the_analytic_sum_at_its_texel_centres(filt):
    """``view(state, resolution=m)`` (the pixel observations' coarser wake
    map) holds, at each of its m^2 texel centres over the same ``map_size``,
    eqs. 3.5 / 3.6 summed over the world's particles: with the footprint
    filter the same exact sum as the full map, at 2x and 4x its cell; the
    exact filter's point splat carries its O(cell^2) error (3 % RMS at the
    0.625 m cell, 9 % at 2x). It does not touch the per-step maps, and it
    reads zero while the wake is switched off."""
    boat_world = [0, 0, 1]
    wk, src = _hull_wake(boat_world, 30, hull_window=9.0, filter=filt)
    step_maps = wk.map_numpy()[0].copy()
    full = wk.view(src.state)[0].to_numpy().astype(np.float64)
    scale = np.abs(full[..., 0]).max()
    assert scale > 1e-3
    rel = {}
    for m in (64, 32, 16) if filt == "footprint" else (64, 32):
        maps, meta = (a.to_numpy().astype(np.float64) for a in wk.view(src.state, resolution=m))
        assert maps.shape == (3, m, m, 4)
        for b, w in enumerate(boat_world):
            assert meta[b, 2] == pytest.approx(40.0 / m)
            assert meta[b, 3] == 1.0
            xy = texel_centres(meta[b], m).reshape(-1, 2)
            want = wk.displacement(xy, world=w).reshape(m, m, 3)
            if filt == "footprint":
                np.testing.assert_allclose(maps[b, ..., :3], want, rtol=0, atol=2e-5 * scale + 1e-7)
            else:
                err = np.sqrt(((maps[b, ..., 0] - want[..., 0]) ** 2).mean())
                rel[m, b] = err / np.sqrt((want[..., 0] ** 2).mean())
    for b in range(3) if filt == "exact" else ():
        assert rel[64, b] < 0.05 and rel[32, b] < 0.15
        assert rel[32, b] < 4.5 * rel[64, b]  # O(cell^2)
    np.testing.assert_array_equal(wk.map_numpy()[0], step_maps)
    # only the exact filter reads a window table; the footprint filter's
    # coarse views hold a one-row placeholder
    rows = {v["buf"]["lut"].shape[0] for v in wk._views.values() if v["buf"]["cell"] is not None}
    assert rows and (rows == {1}) == (filt == "footprint")
    # the coarse view is rebuilt at the current time, and follows set_active
    wk.set_active(False)
    maps, meta = wk.view(src.state, resolution=16)
    assert np.all(meta.to_numpy()[:, 3] == 0.0) and np.all(maps.to_numpy() == 0.0)


def test_view_resolution_is_checked():
    wk = Wake(1, config=WakeConfig.rl(hull_window=9.0))
    src = empty_source()
    for bad in (3, 65, 0):
        with pytest.raises(ValueError, match=r"resolution must be in \[4, 64\]"):
            wk.view(src.state, resolution=bad)
    for bad in (16.0, True, "16"):
        with pytest.raises(TypeError, match="resolution must be an int"):
            wk.view(src.state, resolution=bad)
    # the config's own resolution is the full view
    assert wk.view(src.state, resolution=64)[0].shape == (1, 64, 64, 4)


def test_split_scan_finds_every_due_particle_whatever_its_block():
    """Particles whose split times are shuffled over the ring's blocks each
    split into 3 exactly in the step that passes their split time (none is
    skipped by the per-block event-time bound), and the blocks' bounds follow
    the children written into the ring."""
    rng = np.random.default_rng(7)
    n = 600
    r = 2.0
    phi = 0.4
    c = WakeConfig(radius=r).particle_speed
    ts = 0.05 + 0.1 * rng.permutation(np.arange(n) % 10)  # mid-step split times, s
    rows = np.zeros((n, 8))
    ang = rng.uniform(0, 2 * np.pi, n)
    rows[:, 0:2] = rng.uniform(-100, 100, (n, 2))
    rows[:, 2], rows[:, 3] = np.cos(ang), np.sin(ang)
    rows[:, 4] = r / (2 * phi) - c * ts  # l0 so that t_s = ts (t_b = 0)
    rows[:, 6] = 0.05
    rows[:, 7] = phi
    wk = Wake(1, config=WakeConfig(capacity=4096, map_resolution=8, map_size=8.0, radius=r))
    wk.add_particles(0, rows)
    src = empty_source()
    assert wk.num_particles[0] == n
    for k in range(1, 11):
        wk.step(0.1 * k, 0.1, src.state, src.sub, src.nsub)
        # each split parent gives 3 children (the next generation is 2 s away)
        assert wk.num_particles[0] == n + 2 * int(np.sum(ts <= 0.1 * k)), k
    p = wk.particles()
    assert np.allclose(p["dispersion"], phi / 3)
