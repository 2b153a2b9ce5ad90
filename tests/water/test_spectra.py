"""Sea spectra (boat_gym.water.spectra) against their analytic moments."""

import math

import numpy as np
import pytest

from boat_gym.water.spectra import PM_PEAK_COEFFICIENT, SeaSpectrum, Spreading
from boat_gym.water.spectrum import mirror

G = 9.81


def _m0_from_density(s: SeaSpectrum) -> float:
    k = np.linspace(1e-4, 4.0, 3000)
    th = np.linspace(-np.pi, np.pi, 361)
    K, TH = np.meshgrid(k, th, indexing="ij")
    return float(np.trapezoid(np.trapezoid(s.density(K, TH), th, axis=1), k))


def test_pierson_moskowitz_by_wind_speed():
    u = 10.0
    s = SeaSpectrum.pierson_moskowitz(wind_speed=u)
    u195 = 1.026 * u
    assert s.hs == pytest.approx(0.21 * u195**2 / G, rel=1e-12)
    assert s.tp == pytest.approx(2 * math.pi * u195 / (PM_PEAK_COEFFICIENT * G), rel=2e-3)
    assert 4 * math.sqrt(s.moment(0)) == pytest.approx(s.hs, rel=1e-9)
    # the analytic PM spectrum: S(w) = 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (wp/w)^4)
    wp = 2 * math.pi / s.params["tp"]
    w = np.array([0.7, 1.0, 1.5]) * wp
    exact = 5 / 16 * s.hs**2 * wp**4 * w**-5 * np.exp(-1.25 * (wp / w) ** 4)
    np.testing.assert_allclose(s.frequency_density(w), exact, rtol=2e-3)
    # the directional density integrates to m0 (wave number and direction)
    assert 4 * math.sqrt(_m0_from_density(s)) == pytest.approx(s.hs, rel=2e-3)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0])
def test_jonswap_hs_tp_and_peak_enhancement(gamma):
    s = SeaSpectrum.jonswap(hs=2.0, tp=7.5, gamma=gamma, direction=0.4)
    pm = SeaSpectrum.pierson_moskowitz(hs=2.0, tp=7.5)
    assert s.hs == 2.0 and 4 * math.sqrt(s.moment(0)) == pytest.approx(2.0, rel=1e-9)
    assert s.tp == pytest.approx(7.5, rel=2e-3)
    assert s.peak_wavelength == pytest.approx(G * 7.5**2 / (2 * math.pi), rel=4e-3)
    wp = 2 * math.pi / 7.5
    ratio = s.frequency_density(wp) / pm.frequency_density(wp)
    # S_J(wp) / S_PM(wp) = A gamma with DNV's normalisation A ~ 1 - 0.287 ln gamma
    assert ratio / gamma == pytest.approx(1 - 0.287 * math.log(gamma), rel=0.02)
    assert 4 * math.sqrt(_m0_from_density(s)) == pytest.approx(2.0, rel=2e-3)
    assert s.mean_direction == pytest.approx(0.4, abs=1e-9)


def test_phillips_is_scaled_to_the_pm_hs_of_its_wind():
    s = SeaSpectrum.phillips(9.0, direction=-0.7)
    assert s.hs == pytest.approx(0.21 * (1.026 * 9.0) ** 2 / G, rel=1e-12)
    assert 4 * math.sqrt(_m0_from_density(s)) == pytest.approx(s.hs, rel=3e-3)
    # the k-space peak of Tessendorf's P(k) lies at k = 1 / (l sqrt 2), l = U^2 / g
    k = np.linspace(0.01, 1.0, 20000)
    pk = s.density(k, -0.7) / k  # P(k) along the wind
    assert k[np.argmax(pk)] == pytest.approx(G / (9.0**2 * math.sqrt(2)), rel=1e-3)
    upwind = SeaSpectrum.phillips(9.0, direction=0.0, against_wind=0.5)
    assert upwind.density(0.1, math.pi) / upwind.density(0.1, 0.0) == pytest.approx(0.5)


@pytest.mark.parametrize("s", [2.0, 10.0, 40.0])
def test_cos2s_spreading_mean_direction_and_width(s):
    sp = Spreading("cos2s", s, 1.2)
    th = np.linspace(-np.pi, np.pi, 200001) + 1.2
    assert np.trapezoid(sp.density(th), th) == pytest.approx(1.0, rel=1e-6)
    mean, width = sp.mean_direction_and_width()
    # |<e^{i theta}>| = s / (s + 1) for cos^2s(theta / 2)
    assert mean == pytest.approx(1.2, abs=1e-9)
    assert width == pytest.approx(math.sqrt(2 / (s + 1)), rel=1e-4)


def test_cos2_spreading():
    sp = Spreading("cos2", direction=-0.3)
    mean, width = sp.mean_direction_and_width()
    assert mean == pytest.approx(-0.3, abs=1e-9)
    assert width == pytest.approx(math.sqrt(2 * (1 - 8 / (3 * math.pi))), rel=1e-4)
    assert sp.density(-0.3 + 2.0) == 0.0  # nothing beyond 90 degrees


def test_sum_of_wind_sea_and_swell():
    sea = SeaSpectrum.jonswap(1.5, 6.0, direction=0.0)
    swell = SeaSpectrum.pierson_moskowitz(1.0, 13.0, direction=math.pi / 2, s=40.0)
    both = sea + swell
    assert both.kind == "sum" and len(both.parts) == 2
    assert both.hs == pytest.approx(math.hypot(1.5, 1.0), rel=1e-12)
    assert 4 * math.sqrt(both.moment(0)) == pytest.approx(both.hs, rel=1e-6)
    # the spectrum has two peaks; Tp is the higher one's
    w = np.linspace(0.2, 2.0, 4000)
    S = both.frequency_density(w)
    assert S[np.argmin(np.abs(w - 2 * math.pi / 13.0))] > 0.5 * both.frequency_density(
        2 * math.pi / 13.0
    )
    assert both.tp == pytest.approx(
        max((sea, swell), key=lambda p: p.frequency_density(2 * math.pi / p.tp)).tp, rel=3e-3
    )
    k = 0.25
    assert both.density(k, 0.3) == pytest.approx(sea.density(k, 0.3) + swell.density(k, 0.3))


def test_grid_variance_resolves_the_spectrum():
    s = SeaSpectrum.jonswap(2.0, 7.5, direction=0.9)
    p = s.grid_variance(256, 4 * s.peak_wavelength)
    assert p[0, 0] == 0.0 and np.all(p[128, :] == 0.0) and np.all(p[:, 128] == 0.0)
    assert 4 * math.sqrt(np.sum(p + mirror(p))) == pytest.approx(2.0, rel=0.01)


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: SeaSpectrum.jonswap(hs=-1.0, tp=7.0), "hs"),
        (lambda: SeaSpectrum.jonswap(hs=1.0, tp=float("nan")), "tp"),
        (lambda: SeaSpectrum.jonswap(hs=1.0, tp=7.0, gamma=9.0), "gamma"),
        (lambda: SeaSpectrum.pierson_moskowitz(hs=1.0), "tp"),
        (lambda: SeaSpectrum.pierson_moskowitz(wind_speed=5.0, hs=1.0), "wind_speed"),
        (lambda: Spreading("fan"), "spreading"),
        (lambda: Spreading("cos2s", s=0.0), "spreading exponent"),
        (lambda: SeaSpectrum.phillips(0.0), "wind_speed"),
    ],
)
def test_bad_spectrum_input_names_the_parameter(call, name):
    with pytest.raises(ValueError, match=name):
        call()


# ------------------------------------------------------------------ oceans of a spectrum
def _ocean(spectrum, worlds=8, n=64, **kw):
    from boat_gym.water.ocean import Ocean

    return Ocean(n, spectrum=spectrum, num_worlds=worlds, seed=list(range(worlds)), **kw)


def test_ocean_of_a_jonswap_sea_has_its_hs_where_hulls_sample():
    s = SeaSpectrum.jonswap(hs=2.0, tp=7.5, gamma=3.3, direction=0.5, s=10.0)
    sea = _ocean(s, worlds=16)
    assert sea.patch_size == pytest.approx(4 * s.peak_wavelength)
    np.testing.assert_allclose(sea.significant_wave_height, 2.0, rtol=1e-9)
    rng = np.random.default_rng(0)
    var = []
    for t in (0.0, 31.0, 77.0):
        sea.advance(t)
        var.append(np.var(sea.height(rng.uniform(0, sea.patch_size, (2048, 2))), axis=1))
    # 16 seas x 3 times: the mean of the variance scatters ~1.5 %; 5 % on Hs
    assert 4 * math.sqrt(np.mean(var)) == pytest.approx(2.0, rel=0.05)


def test_peak_period_of_a_simulated_record():
    """Tp from the spectrum of a 20-minute record at a point (Welch's
    estimate, 0.005 Hz bins) within 5 % of the spectrum's Tp."""
    from scipy.signal import welch

    s = SeaSpectrum.jonswap(hs=1.5, tp=6.0, gamma=3.3, s=15.0)
    sea = _ocean(s, worlds=8, n=64, choppiness=0.0)
    dt, n = 0.5, 2400
    rec = np.empty((n, 8))
    for i in range(n):
        sea.advance(i * dt)
        rec[i] = sea.height([[13.0, 7.0]])[:, 0]
    f, pxx = welch(rec, fs=1 / dt, nperseg=400, axis=0)
    peak = f[np.argmax(pxx.mean(axis=1))]
    assert 1.0 / peak == pytest.approx(6.0, rel=0.05)
    # the record's variance is the spectrum's (m0 = Hs^2 / 16), within 10 %
    assert 4 * math.sqrt(rec.var()) == pytest.approx(1.5, rel=0.10)


@pytest.mark.parametrize("direction, s", [(0.5, 10.0), (-2.0, 40.0)])
def test_ocean_spreading_mean_direction_and_width(direction, s):
    """Energy-weighted circular mean and spread of the drawn amplitudes'
    directions against the spreading function's (expected over the draw)."""
    from boat_gym.water import spectrum as sp_mod

    spec = SeaSpectrum.pierson_moskowitz(hs=1.0, tp=7.0, direction=direction, s=s)
    sea = _ocean(spec, worlds=8, n=128, interpolation_gain=False)
    kx, ky = sp_mod.wave_vectors(128, sea.patch_size)
    e = np.abs(sea._h0_c) ** 2  # the wave along +k of each mode
    z = np.sum(e * np.exp(1j * np.arctan2(ky, kx))) / np.sum(e)
    mean, width = spec.spreading.mean_direction_and_width()
    assert np.angle(z) == pytest.approx(mean, abs=math.radians(3))
    assert math.sqrt(2 * (1 - abs(z))) == pytest.approx(width, rel=0.10)


def test_wind_sea_plus_swell_and_reset():
    swell = SeaSpectrum.pierson_moskowitz(hs=1.0, tp=12.0, direction=math.pi / 2, s=40.0)
    sea_only = SeaSpectrum.jonswap(1.5, 5.0)
    sea = _ocean(sea_only + swell, worlds=2)
    np.testing.assert_allclose(sea.significant_wave_height, math.hypot(1.5, 1.0), rtol=1e-9)
    sea.reset(worlds=[1], spectrum=sea_only, seed=4)
    assert sea.spectra[1] is sea_only and sea.spectra[0].kind == "sum"
    np.testing.assert_allclose(sea.significant_wave_height, [math.hypot(1.5, 1.0), 1.5], rtol=1e-9)
    sea.reset(worlds=[0], wind_speed=6.0, seed=4)  # back to the Phillips sea of a wind
    assert sea.spectra[0] is None
    with pytest.raises(ValueError, match="spectrum"):
        sea.reset(worlds=[0, 1], spectrum=[sea_only])


# ------------------------------------------------------------------ the sea-state table
def test_sea_state_table_gives_the_band_middle_hs_exactly():
    from boat_gym.water import spectra

    assert len(spectra.SEA_STATE_HS_BANDS) == len(spectra.SEA_STATE_NAMES) == 7
    for code, (lo, hi) in enumerate(spectra.SEA_STATE_HS_BANDS):
        sea = SeaSpectrum.from_sea_state(code, direction=0.3)
        if code == 0:
            assert sea is None  # calm water
            continue
        # the spectrum holds the table's Hs itself (no Hs -> wind -> Hs round trip) ...
        assert sea.kind == "phillips" and sea.hs == 0.5 * (lo + hi)
        assert sea.spreading.direction == 0.3
        # ... and its shape is the Phillips sea of the wind whose PM Hs that is
        u = sea.params["wind_speed"]
        assert 0.21 * (1.026 * u) ** 2 / G == pytest.approx(sea.hs, rel=1e-12)
        assert u == spectra.sea_state_wind_speed(code)
    for bad in (-1, 7, 2.5, "3", None, True):
        with pytest.raises(ValueError, match=r"sea_state must be an integer in \[0, 6\]"):
            SeaSpectrum.from_sea_state(bad)


def test_sea_state_of_another_gravity():
    sea = SeaSpectrum.from_sea_state(4, gravity=9.0)
    assert sea.gravity == 9.0 and sea.hs == 1.875
    assert 0.21 * (1.026 * sea.params["wind_speed"]) ** 2 / 9.0 == pytest.approx(1.875, rel=1e-12)


def test_phillips_spectrum_on_the_ocean_grid_is_the_calibrated_phillips_sea():
    """A world with a Phillips SeaSpectrum is drawn by the same discretisation
    (spectrum.calibrated_spectrum) as a world of that wind: the same sea for
    the same seed when the Hs is the wind's PM Hs, and the spectrum's own Hs
    otherwise."""
    from boat_gym.water.ocean import Ocean

    by_wind = Ocean(64, wind_speed=8.0, wind_direction=0.4, seed=3)
    sea = SeaSpectrum.phillips(8.0, direction=0.4)
    by_spectrum = Ocean(64, patch_size=by_wind.patch_size, spectrum=sea, wind_speed=8.0, seed=3)
    np.testing.assert_array_equal(by_spectrum.map_array(), by_wind.map_array())
    # the same (up to rounding) as the spectrum's own grid variance
    p = sea.grid_variance(64, by_wind.patch_size)
    from boat_gym.water.spectrum import calibrated_spectrum

    q = calibrated_spectrum(64, by_wind.patch_size, 8.0, 0.4)
    np.testing.assert_allclose(p * (np.sum(q + mirror(q)) / np.sum(p + mirror(p))), q, atol=1e-15)
    higher = Ocean(64, spectrum=SeaSpectrum.phillips(8.0, 0.4, hs=2.0), seed=3)
    assert higher.significant_wave_height[0] == pytest.approx(2.0, rel=1e-12)
    # the default patch of a Phillips spectrum is the wind's: 4 peak wavelengths of P(k)
    assert higher.patch_size == pytest.approx(by_wind.patch_size, rel=1e-15)
    assert sea.design_wavelength == pytest.approx(2 * math.pi * math.sqrt(2) * 64 / G)


def test_wind_speed_and_direction_have_one_range_everywhere():
    """wind_speed is declared once (boat_gym.config.WIND_SPEED): the sea
    config, the randomisation ranges, the reset options, the ocean and the
    spectra reject the same values with the same range."""
    from boat_gym.config import WIND_SPEED, SeaConfig, from_dict
    from boat_gym.envs.base import RandomizationConfig
    from boat_gym.envs.randomize import ResetOptions
    from boat_gym.water.ocean import Ocean

    assert (WIND_SPEED.lo, WIND_SPEED.hi) == (0.0, 40.0)
    checks = [
        lambda v: from_dict(SeaConfig, {"wind_speed": v}),
        lambda v: from_dict(RandomizationConfig, {"wind_speed": (0.0, v)}),
        lambda v: from_dict(ResetOptions, {"wind_speed": v}),
        lambda v: Ocean(16, wind_speed=v),
        lambda v: SeaSpectrum.phillips(v),
        lambda v: SeaSpectrum.pierson_moskowitz(wind_speed=v),
    ]
    for check in checks:
        check(39.5)  # in range everywhere
        for bad in (40.5, -1.0, float("nan")):
            with pytest.raises(ValueError, match=r"wind_speed(\[1\])? must be .*\[0, 40\] m/s"):
                check(bad)
    for check in (
        lambda v: from_dict(SeaConfig, {"wind_direction": v}),
        lambda v: Ocean(16, wind_direction=v),
        lambda v: SeaSpectrum.jonswap(1.0, 6.0, direction=v),
    ):
        with pytest.raises(ValueError, match=r"direction must be in \[-7, 7\] rad"):
            check(7.5)
