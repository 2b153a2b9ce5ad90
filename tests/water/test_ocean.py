"""The FFT ocean against analytic values (each tolerance is stated where used).

Most tests run at N = 64 so that Taichi compiles few kernel instances; the Hs
calibration runs at the default resolution and patch.
"""

import math

import numpy as np
import pytest

from boat_gym.water import spectra as table
from boat_gym.water import spectrum as sp
from boat_gym.water.ocean import Ocean

G = sp.GRAVITY
N = 64


def _single_mode(nx, ny, amp, patch, choppiness=0.0, phase=0.0, **kw):
    h0 = np.zeros((N, N), complex)
    h0[nx % N, ny % N] = amp / 2 * np.exp(1j * phase)
    return Ocean.from_spectrum(h0, patch_size=patch, choppiness=choppiness, **kw)


def _grid(sea):
    g = sea.grid_points()
    return g[..., 0], g[..., 1]


# --------------------------------------------------------------------------- spectrum


def test_height_field_real_hermitian_and_parseval():
    sea = Ocean(N, patch_size=120.0, wind_speed=8.0, seed=11, against_wind=0.3)
    sea.advance(2.7)
    spec = sea.spectrum()
    # Hermitian to float64 rounding: h(-k) = conj h(k)
    np.testing.assert_allclose(sp.mirror(spec), np.conj(spec), rtol=0, atol=1e-12 * abs(spec).max())
    assert np.all(spec[N // 2, :] == 0) and np.all(spec[:, N // 2] == 0)  # Nyquist zeroed
    h = np.fft.ifft2(spec, norm="forward")
    assert np.max(np.abs(h.imag)) < 1e-6 * np.max(np.abs(h.real))
    hmap = sea.height_map(0)
    # the kernel pipeline reproduces the float64 field to f32 rounding (1e-5 of max)
    assert np.max(np.abs(hmap - h.real)) < 1e-5 * np.max(np.abs(h.real))
    # Parseval: mean h^2 = sum_k |h(k, t)|^2 (f32 sums: 1e-5 relative)
    assert np.mean(hmap.astype(np.float64) ** 2) == pytest.approx(np.sum(abs(spec) ** 2), rel=1e-5)


def test_periodic_over_patch():
    sea = Ocean(N, patch_size=100.0, wind_speed=7.0, seed=2)
    sea.advance(1.0)
    p = np.random.default_rng(0).uniform(-50, 150, (200, 2))
    a = sea.sample(p)
    b = sea.sample(p + np.array([100.0, -200.0]))
    # same cell weights up to the f32 rounding of x*N/L (|x| <= 250 m: 3e-5 cells)
    assert np.max(np.abs(a - b)) < 1e-4 * sea.significant_wave_height[0]


def test_calibration_is_analytic_sum():
    """E[mean h^2] = sum_k P(k) + P(-k) = (Hs_PM / 4)^2 by construction."""
    for u in (3.0, 10.0):
        p = sp.calibrated_spectrum(N, 4 * sp.peak_wavelength(u), u, 0.4)
        hs = sp.pm_significant_wave_height(u)
        assert np.sum(p + sp.mirror(p)) == pytest.approx((hs / 4) ** 2, rel=1e-12)
        assert np.all(p[N // 2, :] == 0) and p[0, 0] == 0
    # over 16 independent worlds: each world's variance has ~9 % scatter (N_eff ~ 130),
    # their mean ~2.2 %; 10 % is > 4 sigma
    sea = Ocean(N, wind_speed=6.0, num_worlds=16, seed=5, choppiness=0.0, interpolation_gain=False)
    var = sea.height_map().astype(np.float64).var(axis=(1, 2))
    assert var.mean() == pytest.approx((sp.pm_significant_wave_height(6.0) / 4) ** 2, rel=0.10)
    # with the interpolation gain the grid points hold sum_k G(k) (P(k) + P(-k))
    gained = Ocean(N, wind_speed=6.0, num_worlds=16, seed=5, choppiness=0.0)
    p = sp.calibrated_spectrum(N, gained.patch_size, 6.0, 0.0)
    g = sp.bilinear_gain(N)
    var_g = gained.height_map().astype(np.float64).var(axis=(1, 2))
    assert var_g.mean() == pytest.approx(np.sum(g * (p + sp.mirror(p))), rel=0.10)


def test_bilinear_gain_is_the_inverse_mean_transfer():
    """G(k) = T(k)^-beta, T = the mean of |(1 - u) + u e^{i k d}|^2 over u
    (per axis), computed here by quadrature; 1 at k = 0, capped near Nyquist."""
    n = 16
    u = (np.arange(4000) + 0.5) / 4000
    ang = 2 * np.pi * np.fft.fftfreq(n)
    t1 = np.array([np.mean(np.abs((1 - u) + u * np.exp(1j * a)) ** 2) for a in ang])
    expected = np.minimum(1 / np.outer(t1, t1), sp.MAX_BILINEAR_GAIN) ** sp.BILINEAR_GAIN_EXPONENT
    np.testing.assert_allclose(sp.bilinear_gain(n), expected, rtol=1e-6)
    assert sp.bilinear_gain(n)[0, 0] == 1.0


@pytest.mark.parametrize("u", [3.0, 5.0, 10.0, 15.0, 20.0])
def test_hs_matches_pierson_moskowitz(u):
    """4 std(h) at the default patch and resolution within 10 % of
    0.21 (1.026 U)^2 / g (a realisation scatters ~4 %, so 10 % is 2.3 sigma
    for an arbitrary seed; the expected value is exact)."""
    sea = Ocean(wind_speed=u, seed=int(u * 10))
    pm = 0.21 * (1.026 * u) ** 2 / 9.81
    assert sea.resolution == 256
    assert sea.patch_size == pytest.approx(max(4 * 2 * math.pi * math.sqrt(2) * u * u / G, 50.0))
    assert sea.significant_wave_height[0] == pytest.approx(pm, rel=1e-9)
    hs = 4.0 * sea.height_map(0).astype(np.float64).std()
    assert hs == pytest.approx(pm, rel=0.10)


# --------------------------------------------------------------------------- dynamics


def test_single_mode_phase_speed_direction_and_chop():
    """h = a cos(k.x - w t): the crest moves along +k at sqrt(g/k) (2 %); the
    displacement is -lambda a sin(k.x - w t) k_hat; dh/dt = a w sin(...)."""
    nx, ny, amp, patch, lam = 3, -2, 0.8, 100.0, 0.7
    sea = _single_mode(nx, ny, amp, patch, choppiness=lam)
    kv = 2 * np.pi * np.array([nx, ny]) / patch
    k = np.linalg.norm(kv)
    w = math.sqrt(G * k)
    x, y = _grid(sea)

    def phase(t):
        sea.advance(t)
        h = sea.height_map(0).astype(np.float64)
        return np.angle(np.sum(h * np.exp(-1j * (kv[0] * x + kv[1] * y))))

    dt = 1.0  # w dt = 1.2 rad < pi: unambiguous
    dphi = (phase(5.0 + dt) - phase(5.0) + np.pi) % (2 * np.pi) - np.pi
    # phase of a cos(k.x - w t) projected on exp(-i k.x) is -w t: crest moves by +w dt / k
    speed = -dphi / (k * dt)
    assert speed == pytest.approx(math.sqrt(G / k), rel=0.02)

    t = 3.3
    sea.advance(t)
    m = sea.map_array(0).astype(np.float64)
    arg = kv[0] * x + kv[1] * y - w * t
    scale = amp * max(1.0, lam, w)
    np.testing.assert_allclose(m[..., 0], amp * np.cos(arg), atol=1e-5 * scale)
    np.testing.assert_allclose(m[..., 1], amp * w * np.sin(arg), atol=1e-5 * scale)
    np.testing.assert_allclose(m[..., 2], -lam * amp * np.sin(arg) * kv[0] / k, atol=1e-5 * scale)
    np.testing.assert_allclose(m[..., 3], -lam * amp * np.sin(arg) * kv[1] / k, atol=1e-5 * scale)


@pytest.mark.parametrize("theta", [0.0, 0.8, 2.6, -1.9])
def test_waves_travel_with_the_wind(theta):
    """Energy flux direction sum over the map of -dh/dt grad h (each mode
    contributes |a|^2 w k / 2 along its direction of travel) within 5 degrees
    of the wind; no spectral energy against the wind (against_wind = 0)."""
    sea = Ocean(N, patch_size=150.0, wind_speed=8.0, wind_direction=theta, seed=3)
    sea.advance(4.0)
    m = sea.map_array(0).astype(np.float64)
    kx, ky = sp.wave_vectors(N, sea.patch_size)
    hk = np.fft.fft2(m[..., 0])
    gx = np.fft.ifft2(1j * kx * hk).real
    gy = np.fft.ifft2(1j * ky * hk).real
    flux = np.array([np.mean(-m[..., 1] * gx), np.mean(-m[..., 1] * gy)])
    err = (math.atan2(flux[1], flux[0]) - theta + math.pi) % (2 * math.pi) - math.pi
    assert abs(err) < math.radians(5.0)
    h0 = sea._h0_c[0]
    upwind = (kx * math.cos(theta) + ky * math.sin(theta)) < -1e-9
    assert np.all(h0[upwind] == 0)


def test_dhdt_is_the_time_derivative():
    sea = Ocean(N, patch_size=80.0, wind_speed=6.0, seed=4, choppiness=0.0)
    dt = 1e-2
    sea.advance(2.0 - dt / 2)
    h1 = sea.height_map(0).astype(np.float64)
    sea.advance(2.0 + dt / 2)
    h2 = sea.height_map(0).astype(np.float64)
    sea.advance(2.0)
    v = sea.vertical_velocity_map(0)
    # central difference: O((w dt)^2 / 24) ~ 1e-4 for the shortest waves, plus f32 rounding
    # of the difference (1e-7 * |h| / dt ~ 1e-5 of |v|)
    assert np.linalg.norm((h2 - h1) / dt - v) < 1e-3 * np.linalg.norm(v)


def test_choppiness_zero_gives_no_displacement():
    sea = Ocean(N, wind_speed=9.0, seed=1, choppiness=0.0)
    sea.advance(3.0)
    assert np.all(sea.displacement_map() == 0.0)
    assert np.any(sea.height_map() != 0.0)


def test_normals_of_a_single_mode():
    """Normals of h = a cos(k x) without chop: (-h_x, -h_y, 1) normalised; central
    differences shrink the slope by sin(k d)/(k d) (k d = 0.39 here: 2.6 %)."""
    amp, patch = 0.6, 64.0
    sea = _single_mode(4, 0, amp, patch, normals=True)
    sea.advance(0.0)
    n = sea.normal_map(0)
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0, atol=1e-5)
    x, _ = _grid(sea)
    k = 2 * np.pi * 4 / patch
    d = patch / N
    slope = -amp * k * np.sin(k * x) * np.sin(k * d) / (k * d)
    expect = np.stack([-slope, np.zeros_like(slope), np.ones_like(slope)], -1)
    expect /= np.linalg.norm(expect, axis=-1, keepdims=True)
    np.testing.assert_allclose(n, expect, atol=1e-5)
    # computed on request without normals=True, too
    other = _single_mode(4, 0, amp, patch)
    np.testing.assert_allclose(other.normal_map(0), n, atol=1e-6)


# --------------------------------------------------------------------------- seeds, worlds, backends


def test_seeds_and_batched_worlds():
    a = Ocean(N, wind_speed=7.0, seed=21)
    b = Ocean(N, wind_speed=7.0, seed=21)
    c = Ocean(N, wind_speed=7.0, seed=22)
    np.testing.assert_array_equal(a.map_array(), b.map_array())
    assert np.max(np.abs(a.height_map() - c.height_map())) > 0.1 * a.significant_wave_height[0]
    both = Ocean(N, wind_speed=7.0, seed=[21, 22], num_worlds=2, patch_size=a.patch_size)
    for t in (0.0, 3.5):
        for sea in (a, c, both):
            sea.advance(t)
        m = both.map_array()
        scale = np.abs(m).max()
        np.testing.assert_allclose(m[0], a.map_array(0), atol=1e-6 * scale)
        np.testing.assert_allclose(m[1], c.map_array(0), atol=1e-6 * scale)
    # per-world times and winds
    both.advance(np.array([0.0, 3.5]))
    c.advance(3.5)
    np.testing.assert_allclose(both.map_array(1), c.map_array(0), atol=1e-6 * scale)


def test_reset_redraws_only_the_given_worlds():
    sea = Ocean(N, wind_speed=6.0, seed=[1, 2, 3], num_worlds=3)
    before = sea.map_array()
    sea.reset(worlds=[1], seed=99, wind_speed=9.0, wind_direction=1.0)
    after = sea.map_array()
    np.testing.assert_array_equal(after[[0, 2]], before[[0, 2]])
    assert not np.allclose(after[1], before[1])
    assert sea.wind_speed.tolist() == [6.0, 9.0, 6.0]
    single = Ocean(N, patch_size=sea.patch_size, wind_speed=9.0, wind_direction=1.0, seed=99)
    np.testing.assert_allclose(after[1], single.map_array(0), atol=1e-6 * np.abs(after).max())
    # the caller's Generator: reproducible; sea_state instead of wind speed
    sea.reset(seed=np.random.default_rng(5), sea_state=[0, 3, 4])
    m1 = sea.map_array()
    sea.reset(seed=np.random.default_rng(5), sea_state=[0, 3, 4])
    np.testing.assert_array_equal(sea.map_array(), m1)
    assert np.all(m1[0] == 0.0)
    np.testing.assert_allclose(sea.significant_wave_height, [0.0, 0.875, 1.875], rtol=1e-9)


@pytest.mark.parametrize("other", ["numpy", "scipy"])
def test_fft_backends_agree(other):
    if other == "scipy":
        pytest.importorskip("scipy")
    ref = Ocean(N, wind_speed=8.0, seed=6, num_worlds=2, fft_backend="taichi")
    sea = Ocean(N, wind_speed=8.0, seed=6, num_worlds=2, fft_backend=other)
    for t in (0.0, 7.25):
        ref.advance(t)
        sea.advance(t)
        a, b = ref.map_array(), sea.map_array()
        assert np.linalg.norm(a - b) < 1e-5 * np.linalg.norm(b)


def test_scipy_backend_transforms_the_host_maps_in_place():
    """On the CPU the maps are a numpy array that the evolution kernel fills
    with the packed spectra and scipy's FFT transforms in place: the same
    buffer before and after, and the same sea as the Taichi FFT."""
    pytest.importorskip("scipy")
    from boat_gym.water import surface

    if not surface.host_arrays():
        pytest.skip("maps are device arrays on a GPU")
    sea = Ocean(32, wind_speed=8.0, seed=3, fft_backend="scipy")
    ref = Ocean(32, wind_speed=8.0, seed=3, fft_backend="taichi")
    assert isinstance(sea.maps, np.ndarray) and sea.maps.flags.c_contiguous
    buf = sea.maps
    before = sea.map_array()
    sea.advance(4.0)
    ref.advance(4.0)
    assert sea.maps is buf
    after = sea.map_array()
    assert not np.array_equal(before, after)
    assert np.linalg.norm(after - ref.map_array()) < 1e-5 * np.linalg.norm(after)
    after[...] = 0.0  # map_array is a copy: the sea is untouched
    assert np.any(sea.height_map(0) != 0.0)


# --------------------------------------------------------------------------- point queries


def test_point_queries():
    # the inversion on the grid's own field (the interpolation gain steepens the
    # short waves of this small patch beyond the bound's 3 % of Hs)
    sea = Ocean(
        N, patch_size=100.0, wind_speed=9.0, seed=8, choppiness=1.0, interpolation_gain=False
    )
    sea.advance(1.5)
    m = sea.map_array(0).reshape(-1, 4).astype(np.float64)
    q = sea.grid_points().reshape(-1, 2)
    idx = np.random.default_rng(1).choice(len(q), 1000, replace=False)
    hs = sea.significant_wave_height[0]
    # at a displaced grid point p = q + D(q) the inversion returns q's height. The
    # fixed-point map q <- p - D(q) contracts by rho = max ||grad D||, so after 4
    # iterations from q0 = p the position error is <= rho^4 |D(q)| and the height error
    # <= max|grad h| rho^4 max|D| (rho ~ 0.38 here: ~2 cm; x2 for bilinear vs spectral
    # gradients)
    kx, ky = sp.wave_vectors(N, sea.patch_size)
    grid = m.reshape(N, N, 4)

    def grad(c):
        f = np.fft.fft2(grid[..., c])
        return np.fft.ifft2(1j * kx * f).real, np.fft.ifft2(1j * ky * f).real

    jac = np.stack([np.stack(grad(2), -1), np.stack(grad(3), -1)], -2)
    rho = np.max(np.linalg.norm(jac, ord=2, axis=(-2, -1)))
    slope = np.max(np.hypot(*grad(0)))
    bound = 2.0 * slope * rho**4 * np.max(np.hypot(grid[..., 2], grid[..., 3]))
    assert rho < 0.5 and bound < 0.03 * hs
    p = q[idx] + m[idx, 2:4]
    s = sea.sample(p)[0]
    assert np.max(np.abs(s[:, 0] - m[idx, 0])) < bound
    assert np.median(np.abs(s[:, 0] - m[idx, 0])) < 1e-4 * hs
    # without chop, a grid point's height is the map value (bilinear weights 0/1)
    flat = Ocean(N, patch_size=100.0, wind_speed=9.0, seed=8, choppiness=0.0)
    flat.advance(1.5)
    mf = flat.map_array(0).reshape(-1, 4)
    np.testing.assert_allclose(flat.height(q[idx])[0], mf[idx, 0], atol=1e-6 * hs)
    np.testing.assert_allclose(flat.vertical_velocity(q[idx])[0], mf[idx, 1], atol=1e-5)
    # halfway between grid points along x: the mean of the two (bilinear)
    mid = q[idx] + np.array([0.5 * flat.grid_spacing, 0.0])
    i = idx // N
    j = idx % N
    nb = ((i + 1) % N) * N + j
    np.testing.assert_allclose(flat.height(mid)[0], 0.5 * (mf[idx, 0] + mf[nb, 0]), atol=1e-5 * hs)


def test_ambient_model_interface_with_water():
    from boat_gym.water.water import Water

    sea = Ocean(N, patch_size=90.0, wind_speed=7.0, seed=[1, 2], num_worlds=2)
    assert sea.maps.shape == (2, N, N, 4) and sea.patch_size > 0 and sea.num_worlds == 2
    sea.advance(np.array([1.0, 2.0]))
    np.testing.assert_array_equal(sea.time, [1.0, 2.0])
    water = Water(2, ambient=sea)
    pts = np.array([[3.0, 4.0], [40.0, -7.5]])
    np.testing.assert_allclose(water.height(pts), sea.height(pts), atol=1e-6)


# --------------------------------------------------------------------------- sea states, input


def test_sea_states():
    assert [table.sea_state_hs(c) for c in range(7)] == [0.0, 0.05, 0.3, 0.875, 1.875, 3.25, 5.0]
    for c in range(1, 7):
        u = table.sea_state_wind_speed(c)
        assert sp.pm_significant_wave_height(u) == pytest.approx(table.sea_state_hs(c), rel=1e-12)
        # the ocean holds the band's Hs itself, not the PM Hs of the wind it was turned into
        sea = Ocean.from_sea_state(c, resolution=N, seed=0)
        assert sea.spectra[0].kind == "phillips" and sea.spectra[0].hs == table.sea_state_hs(c)
        assert sea.wind_speed[0] == u
    calm = Ocean.from_sea_state(0, resolution=N)
    assert calm.patch_size > 0 and np.all(calm.map_array() == 0.0)
    assert np.all(calm.height([[1.0, 2.0]]) == 0.0)
    mixed = Ocean.from_sea_state([0, 4], resolution=N, seed=[1, 2])
    assert mixed.num_worlds == 2
    np.testing.assert_allclose(mixed.significant_wave_height, [0.0, 1.875], rtol=1e-9)
    assert np.all(mixed.height_map(0) == 0.0)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"resolution": 100}, "resolution"),
        ({"resolution": 8}, "resolution"),
        ({"resolution": 2048}, "resolution"),
        ({"resolution": 64.0}, "resolution"),
        ({"wind_speed": -1.0}, "wind_speed"),
        ({"wind_speed": float("nan")}, "wind_speed"),
        ({"wind_speed": [5.0, float("inf")], "num_worlds": 2}, "wind_speed"),
        ({"wind_speed": [5.0, 6.0, 7.0], "num_worlds": 2}, "wind_speed"),
        ({"wind_direction": float("inf")}, "wind_direction"),
        ({"patch_size": 0.0}, "patch_size"),
        ({"patch_size": float("nan")}, "patch_size"),
        ({"choppiness": -0.5}, "choppiness"),
        ({"choppiness": float("nan")}, "choppiness"),
        ({"against_wind": 1.5}, "against_wind"),
        ({"small_wave_length": -1.0}, "small_wave_length"),
        ({"gravity": 0.0}, "gravity"),
        ({"num_worlds": 0}, "num_worlds"),
        ({"fft_backend": "fftw"}, "fft_backend"),
        ({"seed": -3}, "seed"),
    ],
)
def test_bad_input_raises(kwargs, name):
    kw = {"resolution": N, **kwargs}
    with pytest.raises(ValueError, match=name):
        Ocean(**kw)


def test_bad_input_messages_name_the_range():
    with pytest.raises(ValueError, match=r"power of two from 16 to 1024"):
        Ocean(resolution=48)
    with pytest.raises(ValueError, match=r"wind_speed must be in \[0, 40\] m/s"):
        Ocean(N, wind_speed=-2.0)
    for code in (-1, 7, 2.5, "3", None):
        with pytest.raises(ValueError, match=r"sea_state must be an integer in \[0, 6\]"):
            Ocean.from_sea_state(code, resolution=N)
    sea = Ocean(N, wind_speed=5.0, seed=0)
    with pytest.raises(ValueError, match="t must be finite"):
        sea.advance(float("nan"))
    with pytest.raises(ValueError, match="worlds"):
        sea.reset(worlds=[3])
    with pytest.raises(ValueError, match="sea_state"):
        sea.reset(sea_state=9)
    with pytest.raises(ValueError, match="points"):
        sea.height([[0.0, float("nan")]])
