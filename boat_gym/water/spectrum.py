"""Wave spectra of the FFT ocean: the Pierson-Moskowitz relations, the
calibration of the Phillips spectrum on the grid, random initial amplitudes.
(The WMO sea-state table and the sea spectra as value objects are in
:mod:`boat_gym.water.spectra`.)

Pure numpy (float64), run on the host when an ocean is built or reset; the
per-step work lives in :mod:`boat_gym.water.ocean`'s kernels.

**Wave vectors** are in numpy's FFT ("natural") order: grid index ``(i, j)``
stands for ``k = (2 pi n_i / L, 2 pi n_j / L)`` with ``n = i`` for
``i < N/2`` and ``n = i - N`` otherwise (``numpy.fft.fftfreq(N, 1 / N)``);
index i runs along world x (east), j along world y (north). The Nyquist row
and column (``n = -N/2``) are always zero, so every field is exactly real.

**Wind direction** ``theta`` (rad) is the direction the wind blows *towards*,
counter-clockwise from +x (east) towards +y (north): ``theta = 0`` is a wind
towards the east (a westerly, in meteorological words), ``pi/2`` towards the
north. Waves travel with the wind.

**Phillips spectrum** (spec section 1; Tessendorf 2001, eq. 40)::

    P(k) = A exp(-1 / (k l)^2) / k^4 * (k_hat . w_hat)^2 * exp(-k^2 l_s^2),  l = U^2 / g

U = wind speed at 10 m (m/s), l_s = small-wave cut-off length (m, 0 = off).
Components travelling against the wind (``k_hat . w_hat < 0``) keep the
fraction ``against_wind`` of their energy (default 0: a pure wind sea, whose
cos^2 spreading spans +-90 degrees about the wind; 1 gives Tessendorf's
symmetric spectrum, in which as much energy runs upwind as downwind).

**Calibration.** With ``h0(k) = (xi_r + i xi_i) / sqrt(2) sqrt(P(k))`` and
``h(k, t) = h0(k) e^{-i w t} + conj(h0(-k)) e^{i w t}``, the mean square of the
height field is ``E[mean h^2] = sum_k (P(k) + P(-k))`` (the cross term has zero
mean; for ``against_wind = 0`` it vanishes, and the field's variance is then
constant in time). A is set per world so that this sum equals ``(Hs / 4)^2``
with the Pierson-Moskowitz significant wave height
``Hs = 0.21 U19.5^2 / g``, ``U19.5 = 1.026 U``: ``4 std(h)`` then equals the
PM value in expectation for every seed, patch and resolution. Energy of waves
the grid cannot hold (longer than L or shorter than 2 L/N) is thereby moved
into the resolved ones, so choose L and N that bracket the peak wavelength
(:func:`peak_wavelength`); :func:`default_patch_size` does. A single
realisation scatters about the target by about ``0.5 / sqrt(N_eff)``
(``N_eff = (sum P)^2 / sum P^2``, ~130 at the default patch of 4 peak
wavelengths: a 4 % standard deviation).
"""

import math

import numpy as np

from boat_gym.config import GRAVITY, WAVE_HEIGHT, WIND_SPEED, check_number

__all__ = [
    "GRAVITY",
    "PM_COEFFICIENT",
    "U195_PER_U10",
    "PATCH_WAVELENGTHS",
    "MIN_PATCH_SIZE",
    "pm_significant_wave_height",
    "wind_speed_for_hs",
    "peak_wavelength",
    "default_patch_size",
    "wave_vectors",
    "mirror",
    "calibrated_spectrum",
    "bilinear_gain",
    "draw_amplitudes",
    "height_spectrum",
    "check_real",
]

#: Pierson-Moskowitz: Hs = PM_COEFFICIENT * U19.5^2 / g
PM_COEFFICIENT = 0.21
#: wind speed at 19.5 m over wind speed at 10 m
U195_PER_U10 = 1.026

#: default patch = this many peak wavelengths
PATCH_WAVELENGTHS = 4.0
#: smallest default patch, m
MIN_PATCH_SIZE = 50.0


def check_real(name: str, value, lo=None, hi=None, lo_open: bool = False) -> float:
    """A finite real scalar in ``[lo, hi]`` (``(lo, hi]`` with ``lo_open``):
    :func:`boat_gym.config.check_number`, the package's one number check.

    Raises:
        ValueError: naming ``name`` and the allowed range.
    """
    return check_number(name, value, lo, hi, lo_open=lo_open)


def pm_significant_wave_height(wind_speed, gravity: float = GRAVITY) -> float:
    """Pierson-Moskowitz Hs (m) of a fully developed sea: ``0.21 (1.026 U)^2 / g``.

    ``wind_speed``: U10, m/s (>= 0).
    """
    u = WIND_SPEED.check(wind_speed)
    return PM_COEFFICIENT * (U195_PER_U10 * u) ** 2 / gravity


def wind_speed_for_hs(hs, gravity: float = GRAVITY) -> float:
    """U10 (m/s) whose fully developed PM sea has significant wave height ``hs`` (m)."""
    hs = WAVE_HEIGHT.check(hs)
    return math.sqrt(hs * gravity / PM_COEFFICIENT) / U195_PER_U10


def peak_wavelength(wind_speed, gravity: float = GRAVITY) -> float:
    """Wavelength (m) at the Phillips spectrum's peak, ``2 pi sqrt(2) U^2 / g``
    (90.6 m at U = 10 m/s)."""
    u = WIND_SPEED.check(wind_speed)
    return 2.0 * math.pi * math.sqrt(2.0) * u * u / gravity


def default_patch_size(wind_speed, gravity: float = GRAVITY) -> float:
    """Default patch L (m): ``max(4 peak wavelengths, 50 m)``.

    Four peak wavelengths hold > 99 % of the continuous spectrum's energy
    (the longest wave is 4 peak wavelengths; energy below it is
    ``exp(-32)``) and give a realisation's Hs a 4 % scatter; at N = 256 the
    grid spacing is 0.2 m (U <= 3.5 m/s), 0.35 m (5), 1.4 m (10), 3.2 m (15).
    """
    return max(PATCH_WAVELENGTHS * peak_wavelength(wind_speed, gravity), MIN_PATCH_SIZE)


def wave_vectors(n: int, patch_size: float):
    """``(kx, ky)``, each ``(N, N)`` float64 (rad/m), in natural FFT order."""
    m = np.fft.fftfreq(n, 1.0 / n) * (2.0 * np.pi / patch_size)
    return np.meshgrid(m, m, indexing="ij")


def mirror(a: np.ndarray) -> np.ndarray:
    """``a(-k)`` for arrays over the last two axes in natural FFT order."""
    return np.roll(np.flip(a, axis=(-2, -1)), 1, axis=(-2, -1))


def _resolved_mask(n: int) -> np.ndarray:
    """True except at k = 0 and on the Nyquist row and column."""
    mask = np.ones((n, n), dtype=bool)
    mask[0, 0] = False
    mask[n // 2, :] = False
    mask[:, n // 2] = False
    return mask


def calibrated_spectrum(
    n: int,
    patch_size: float,
    wind_speed: float,
    wind_direction: float,
    against_wind: float = 0.0,
    small_wave_length: float = 0.0,
    gravity: float = GRAVITY,
    hs: float | None = None,
) -> np.ndarray:
    """Phillips spectrum P(k), ``(N, N)`` float64 in natural order (m^2),
    scaled so that ``sum_k P(k) + P(-k) = (Hs / 4)^2``.

    ``hs`` defaults to :func:`pm_significant_wave_height` of ``wind_speed``.
    Zero wind (or ``hs = 0``) gives an all-zero spectrum. The sum is formed
    in log space, so a peak far outside the grid still calibrates (see the
    module docstring about moved energy).
    """
    if hs is None:
        hs = pm_significant_wave_height(wind_speed, gravity)
    p = np.zeros((n, n))
    if wind_speed <= 0.0 or hs <= 0.0:
        return p
    kx, ky = wave_vectors(n, patch_size)
    mask = _resolved_mask(n)
    k = np.hypot(kx, ky)
    kk = k[mask]
    cos = (kx[mask] * math.cos(wind_direction) + ky[mask] * math.sin(wind_direction)) / kk
    ell = wind_speed * wind_speed / gravity
    with np.errstate(divide="ignore"):
        logp = -1.0 / (kk * ell) ** 2 - 4.0 * np.log(kk) + 2.0 * np.log(np.abs(cos))
        logp -= (kk * small_wave_length) ** 2
        if against_wind < 1.0:
            logp = np.where(cos < 0.0, logp + np.log(against_wind), logp)
    top = np.max(logp)
    if not np.isfinite(top):
        return p
    p[mask] = np.exp(logp - top)
    total = np.sum(p + mirror(p))
    p *= (hs / 4.0) ** 2 / total
    return p


#: most variance gain :func:`bilinear_gain` gives one mode
MAX_BILINEAR_GAIN = 4.0
#: exponent of :func:`bilinear_gain`: 1 would make the interpolated field's
#: variance exact and the grid points' about 10 % (Hs 5 %) high at N = 64;
#: 0.8 splits the difference (with choppiness 1 at the envs' N = 64: Hs at
#: random points 0.966, at grid points 1.027 of the calibrated value)
BILINEAR_GAIN_EXPONENT = 0.8


def bilinear_gain(n: int) -> np.ndarray:
    """Variance gain ``G(k) = T(k)^-beta``, ``(N, N)`` in natural order, that
    pre-compensates the smoothing of periodic bilinear interpolation
    (beta = :data:`BILINEAR_GAIN_EXPONENT`).

    A mode ``exp(i k . x)`` read bilinearly at a uniformly random point of a
    grid of spacing ``d`` keeps, on average, the fraction
    ``T(k) = (2 + cos(kx d)) / 3 * (2 + cos(ky d)) / 3`` of its variance (1 at
    the grid points; 1/3 per axis at the Nyquist frequency): the mean over
    ``u`` in [0, 1] of ``|(1 - u) + u exp(i k d)|^2``. Scaling ``P(k)`` by
    ``1 / T`` would make the expected variance of the interpolated field,
    which the hull and ``water_height`` read, the calibrated
    ``(Hs / 4)^2``, but the grid points (which the renderer draws) would then
    hold ``sum P / T``; ``beta < 1`` shares the error between the two. The
    gain is capped at :data:`MAX_BILINEAR_GAIN` near Nyquist. It depends only
    on ``k d`` (2 pi n / N per axis), not on the patch size.
    """
    ang = 2.0 * np.pi * np.fft.fftfreq(n)
    t = (2.0 + np.cos(ang)) / 3.0
    return np.minimum(1.0 / np.outer(t, t), MAX_BILINEAR_GAIN) ** BILINEAR_GAIN_EXPONENT


def draw_amplitudes(p: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Initial amplitudes ``h0(k) = (xi_r + i xi_i) / sqrt(2) sqrt(P(k))``.

    ``xi`` are two ``(N, N)`` standard-normal arrays drawn from ``rng`` (always
    the same draw for a given rng state, whatever the wind), so a seed fixes
    the sea's phases for every wind speed and direction.
    """
    n = p.shape[-1]
    xi = rng.standard_normal((2, n, n))
    return (xi[0] + 1j * xi[1]) * np.sqrt(p / 2.0)


def height_spectrum(h0: np.ndarray, patch_size: float, t: float, gravity: float = GRAVITY):
    """``h(k, t) = h0(k) e^{-i w t} + conj(h0(-k)) e^{i w t}``, ``w = sqrt(g k)``
    (float64, natural order); ``h(x) = sum_k h(k, t) e^{i k . x}``.

    The h0(k) term is the wave ``2 |h0| cos(k . x - w t + arg h0)``: it travels
    along +k_hat (Tessendorf writes ``e^{+i w t}``, whose h0(k) term travels
    along -k_hat; the sign of t is flipped here so that the spectrum's
    downwind half travels downwind).
    """
    n = h0.shape[-1]
    kx, ky = wave_vectors(n, patch_size)
    w = np.sqrt(gravity * np.hypot(kx, ky))
    e = np.exp(-1j * w * t)
    return h0 * e + np.conj(mirror(h0)) * np.conj(e)
