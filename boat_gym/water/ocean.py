"""The ambient FFT ocean (Tessendorf 2001; spec section 1).

:class:`Ocean` is an *ambient model* (``docs/CONTRACTS.md``): after
``advance(t)`` its ``maps`` (``(W, N, N, 4)``, channels
``[h, dh/dt, Dx, Dy]``, layout of :mod:`boat_gym.water.surface`) hold W
independent periodic seas at the times t, which the hull reads through
``surface.surface_sample``. It is also usable on its own: height,
displacement and normal maps as numpy arrays, and point queries.

Quick start::

    from boat_gym.water.ocean import Ocean
    sea = Ocean(wind_speed=10.0, wind_direction=0.0, seed=1)   # 256^2, L = 362 m
    sea.advance(3.0)
    h = sea.height_map(0)                   # (N, N) m, h[i, j] at (i L/N, j L/N)
    z = sea.height([[0.0, 0.0], [5.0, 2.0]])  # (W, K) m at world (x, y)
    sea = Ocean.from_sea_state(4, num_worlds=8, seed=range(8))  # 8 seas, Hs 1.875 m

**Axes and signs.** World x east, y north, z up. ``wind_direction`` (rad) is
where the wind blows *towards*, counter-clockwise from +x towards +y; waves
travel with it (spectrum components against the wind keep the fraction
``against_wind`` of their energy, default 0). The h0(k) mode travels along
+k (time sign flipped from Tessendorf's paper; see
:func:`boat_gym.water.spectrum.height_spectrum`). The horizontal displacement
is ``D(k) = +i lambda (k / |k|) h(k, t)``, i.e. ``D = -lambda a sin(k.x - w t)
k_hat`` for the wave ``a cos(k.x - w t)``: surface points move towards the
crests (Gerstner-like), so ``choppiness`` lambda > 0 sharpens crests and
flattens troughs. (Tessendorf's ``-i`` with ``x + lambda D`` does the
opposite for lambda > 0.) ``dh/dt`` is spectral:
``d/dt h(k, t) = -i w (h0(k) e^{-i w t} - conj(h0(-k)) e^{i w t})``.

**Per update** (``advance``): the FFT backend (:mod:`boat_gym.water.ocean_fft`)
fills ``maps``; with ``normals=True`` one more kernel computes the normal map.

**Time precision.** Phases ``w t`` are formed in the simulator precision: in
f32 the phase error at t = 1 h is about 2e-3 rad for the shortest waves of a
0.5 m grid; keep t per episode (the envs do) for long runs.
"""

import numpy as np

from boat_gym import backend
from boat_gym.config import WIND_DIRECTION, WIND_SPEED
from boat_gym.configlang import check_flag
from boat_gym.water import fft as _fft
from boat_gym.water import ocean_kernels as K
from boat_gym.water import spectrum as _spec
from boat_gym.water import surface
from boat_gym.water.ocean_fft import FFT_BACKENDS, make_fft, resolve_backend
from boat_gym.water.per_world import own_stream, per_world, per_world_spectra, world_rngs
from boat_gym.water.spectrum import check_real

__all__ = ["Ocean", "FFT_BACKENDS", "DEFAULT_RESOLUTION", "check_indices"]

#: default grid size N
DEFAULT_RESOLUTION = 256
#: on the CPU, the per-update kernels of an ocean with at most this many grid
#: points in all (W N^2) run on one thread: waking the thread pool costs
#: ~0.1 ms, more than these loops take at that size
SERIAL_MAX_POINTS = 1 << 16


def check_indices(name: str, value, n: int | None, mask: bool = False) -> np.ndarray:
    """``value`` as a 1-D int64 array of indices in ``[0, n - 1]`` (``n`` None:
    any index >= 0): an int or a sequence or array of ints (as
    :func:`boat_gym.configlang.is_int`: not a float, which would be
    truncated, nor a bool); with ``mask`` also a boolean mask of shape ``(n,)`` (its True entries). The one index check of
    the boats and worlds of :class:`Ocean`, :class:`~boat_gym.water.wake.Wake`
    and :class:`~boat_gym.world.World`.

    Raises:
        ValueError: ``"{name} must be ints in [0, n - 1], got ..."``.
    """
    where = "ints >= 0" if n is None else f"ints in [0, {n - 1}]"
    try:
        arr = value if isinstance(value, np.ndarray) else np.asarray(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be {where}, got {value!r}") from None
    if mask and arr.dtype == bool and arr.ndim == 1:
        if arr.shape != (n,):
            raise ValueError(f"a boolean {name} mask must have shape ({n},), got {arr.shape}")
        return np.flatnonzero(arr)
    idx = np.atleast_1d(arr)
    if idx.ndim == 1 and idx.size == 0:
        return np.zeros(0, dtype=np.int64)
    ok = idx.ndim == 1 and idx.dtype.kind in "iu"
    if ok and not isinstance(value, np.ndarray) and np.ndim(value) > 0:
        # a list of ints and bools reads as ints: refuse its bools too
        ok = not any(isinstance(v, (bool, np.bool_)) for v in value)
    if ok:
        ok = idx.min() >= 0 and (n is None or idx.max() < n)
    if not ok:
        raise ValueError(f"{name} must be {where}, got {value!r}")
    return idx.astype(np.int64, copy=False)


def _sea_state_seas(sea_state, wind_direction, num: int, against_wind: float, gravity: float):
    """Per-world (wind speeds, spectra) of WMO sea-state code(s) (scalar or
    one per world), by :meth:`SeaSpectrum.from_sea_state` (None: calm)."""
    from boat_gym.water.spectra import SeaSpectrum, sea_state_wind_speed

    codes = np.atleast_1d(np.asarray(sea_state, dtype=object)).reshape(-1)
    if codes.size == 1:
        codes = np.repeat(codes, num)
    if codes.size != num:
        raise ValueError(f"sea_state must be a scalar or have {num} entries (one per world)")
    dirs = per_world(WIND_DIRECTION, wind_direction, num)
    seas = [
        SeaSpectrum.from_sea_state(c, float(d), against_wind, gravity)
        for c, d in zip(codes, dirs, strict=True)
    ]
    winds = [sea_state_wind_speed(c, gravity) for c in codes]
    return winds, seas


# --------------------------------------------------------------------------- the ocean


class Ocean:
    """W independent periodic FFT seas (Phillips spectrum calibrated to the
    Pierson-Moskowitz Hs), advanced together in a fixed, small number of
    kernel launches.

    Args:
        resolution: N, grid points per side, a power of two from 16 to 1024
            (default 256; 128 or 64 are cheaper, see ``default_patch_size``).
        patch_size: L, side of the periodic square patch, m (> 0). Default:
            ``spectrum.default_patch_size(max wind speed)`` = max(4 peak
            wavelengths, 50 m) (362 m at U = 10 m/s). Shared by all worlds.
        wind_speed: U10, wind speed 10 m above the sea, m/s (>= 0; 0 = calm):
            a scalar or one per world (default 10).
        wind_direction: rad, where the wind blows towards, counter-clockwise
            from +x (east) towards +y (north): scalar or one per world
            (default 0).
        choppiness: lambda >= 0, horizontal displacement scale (0 = none,
            default 1).
        seed: None (fresh OS entropy), an int, a numpy Generator or
            SeedSequence, or a sequence of one per world. An int for several
            worlds is spawned into independent per-world streams; world w of
            ``seed=[s0, s1, ...]`` equals ``Ocean(seed=s_w)``.
        num_worlds: W >= 1, independent seas (one per boat or sub-env) in one
            batch; 1 = one shared sea.
        against_wind: fraction in [0, 1] of spectral energy kept by components
            travelling against the wind (default 0: every component has a
            downwind velocity component).
        small_wave_length: l_s >= 0, m: spectrum times ``exp(-k^2 l_s^2)``
            (default 0 = off).
        gravity: g > 0, m/s^2.
        fft_backend: ``"auto"`` (CPU: ``"scipy"`` if installed, else
            ``"numpy"``; GPU: ``"taichi"``), ``"taichi"`` (Stockham kernels),
            ``"numpy"`` or ``"scipy"`` (pocketfft on the host).
        normals: keep ``normal_maps`` (``(W, N, N, 3)``) up to date in every
            ``advance`` (one more launch); otherwise :meth:`normal_map`
            computes them on request.
        spectrum: a :class:`boat_gym.water.spectra.SeaSpectrum` (JONSWAP,
            Pierson-Moskowitz, Phillips, sums with swell), or one per world
            (``None`` entries: the Phillips spectrum of that world's wind).
            A world with a spectrum draws its amplitudes from
            ``spectrum.grid_variance`` scaled so that the grid holds the
            spectrum's Hs; ``wind_speed`` then does not shape its sea.
        interpolation_gain: scale each mode's variance by
            ``spectrum.bilinear_gain`` (default True), so that 4 std(h) of
            the bilinearly interpolated surface (what ``surface_sample``, the
            hull and height queries read) is the calibrated Hs; False:
            the grid points hold it (``significant_wave_height`` is the
            calibrated value either way).

    Attributes:
        maps: ``(W, N, N, 4)`` of ``[h, dh/dt, Dx, Dy]`` (m, m/s, m, m) at
            ``time`` (a numpy array on the CPU, a ``ti.ndarray`` on a GPU:
            ``surface.ambient_zeros``); grid point (i, j) is the undisplaced
            world point ``(i L/N, j L/N)``.
        patch_size: L, m (always > 0, also for calm worlds, whose maps are 0).
        num_worlds, resolution: W and N.
        time: ``(W,)`` float64, s: the time each world's maps show.
        wind_speed, wind_direction: ``(W,)`` float64, m/s and rad.
        choppiness, against_wind, small_wave_length, gravity: as given.
        fft_backend: the backend in use (``"auto"`` resolved).
        normal_maps: ``ti.ndarray (W, N, N, 3)`` or None.

    Raises:
        ValueError: any parameter out of range or not finite (the message
            names the parameter and the allowed range).
    """

    def __init__(
        self,
        resolution: int = DEFAULT_RESOLUTION,
        patch_size: float | None = None,
        wind_speed=10.0,
        wind_direction=0.0,
        choppiness: float = 1.0,
        seed=None,
        num_worlds: int = 1,
        *,
        against_wind: float = 0.0,
        small_wave_length: float = 0.0,
        gravity: float = _spec.GRAVITY,
        fft_backend: str = "auto",
        normals: bool = False,
        spectrum=None,
        interpolation_gain: bool = True,
    ) -> None:
        backend.init()
        if isinstance(num_worlds, bool) or not isinstance(num_worlds, (int, np.integer)):
            raise ValueError(f"num_worlds must be an integer >= 1, got {num_worlds!r}")
        if num_worlds < 1:
            raise ValueError(f"num_worlds must be an integer >= 1, got {num_worlds}")
        self.num_worlds = int(num_worlds)
        self.resolution = _fft.check_size(resolution, "resolution")
        self._lg = self.resolution.bit_length() - 1
        self.gravity = check_real("gravity", gravity, 0.0, None, lo_open=True)
        self.choppiness = check_real("choppiness", choppiness, 0.0)
        self.against_wind = check_real("against_wind", against_wind, 0.0, 1.0)
        self.small_wave_length = check_real("small_wave_length", small_wave_length, 0.0)
        self.interpolation_gain = check_flag("interpolation_gain", interpolation_gain)
        self._gain = _spec.bilinear_gain(self.resolution)
        self.wind_speed = per_world(WIND_SPEED, wind_speed, self.num_worlds)
        self.wind_direction = per_world(WIND_DIRECTION, wind_direction, self.num_worlds)
        self.spectra = per_world_spectra(spectrum, self.num_worlds)
        if patch_size is None:
            from boat_gym.water.spectra import patch_size_for

            winds = [u for u, sp in zip(self.wind_speed, self.spectra, strict=True) if sp is None]
            patch_size = patch_size_for(self.spectra, winds, gravity=self.gravity)
        self.patch_size = check_real("patch_size", patch_size, 0.0, None, lo_open=True)
        self.fft_backend = resolve_backend(fft_backend)
        self._real = backend.real_np()
        # small batches: one thread (waking the CPU thread pool costs more than the loop)
        self._serial = bool(
            backend.active().on_cpu and self.num_worlds * self.resolution**2 <= SERIAL_MAX_POINTS
        )
        self._rng = own_stream(seed)
        self._allocate(check_flag("normals", normals))
        self.time = np.zeros(self.num_worlds)
        self._h0_c = np.zeros((self.num_worlds, self.resolution, self.resolution), np.complex128)
        self._design_hs = np.zeros(self.num_worlds)
        #: (W,) how many times each world's sea has been drawn (a cache of a
        #: sea's statistics, e.g. the renderer's whitecap threshold, keys on it)
        self.draws = np.zeros(self.num_worlds, dtype=np.int64)
        self._draw(np.arange(self.num_worlds), seed)
        self.advance(0.0)

    # ------------------------------------------------------------------ builders

    @classmethod
    def from_sea_state(cls, sea_state, wind_direction=0.0, **kwargs) -> "Ocean":
        """An ocean whose worlds are the seas of WMO sea states.

        ``sea_state``: int 0-6, or one per world (then ``num_worlds`` defaults
        to their number). Each world's sea is
        :meth:`SeaSpectrum.from_sea_state <boat_gym.water.spectra.SeaSpectrum.from_sea_state>`
        (the Phillips sea holding the Hs at the middle of the code's band, of
        the wind whose fully developed PM sea has that Hs). Code 0 is exactly
        calm: all-zero maps (``patch_size`` stays > 0). Other kwargs as for
        :class:`Ocean`.
        """
        if np.ndim(sea_state) > 0:
            kwargs.setdefault("num_worlds", int(np.size(sea_state)))
        winds, seas = _sea_state_seas(
            sea_state,
            wind_direction,
            kwargs.get("num_worlds", 1),
            kwargs.get("against_wind", 0.0),
            kwargs.get("gravity", _spec.GRAVITY),
        )
        return cls(wind_speed=winds, wind_direction=wind_direction, spectrum=seas, **kwargs)

    @classmethod
    def from_spectrum(
        cls, amplitudes, patch_size: float, choppiness: float = 0.0, **kwargs
    ) -> "Ocean":
        """An ocean from explicit initial amplitudes h0(k) (for tests, swell).

        ``amplitudes``: complex ``(N, N)`` or ``(W, N, N)``, m, in natural FFT
        order (index (i, j) <-> ``k = 2 pi (fftfreq(N, 1/N)[i], ...[j]) / L``);
        the Nyquist row / column and k = 0 are ignored. Each h0(k) is the wave
        ``2 |h0(k)| cos(k . x - w t + arg h0(k))`` travelling along +k. A
        single mode of amplitude a (m) on wave numbers (n, m)::

            h0 = np.zeros((N, N), complex); h0[n % N, m % N] = a / 2
            sea = Ocean.from_spectrum(h0, patch_size=L)

        Other kwargs as for :class:`Ocean` (``wind_speed`` etc. then only
        matter for a later :meth:`reset`).
        """
        h0 = np.asarray(amplitudes, dtype=np.complex128)
        if h0.ndim == 2:
            h0 = h0[None]
        if h0.ndim != 3 or h0.shape[1] != h0.shape[2]:
            raise ValueError(f"amplitudes must have shape (N, N) or (W, N, N), got {h0.shape}")
        if not np.all(np.isfinite(h0)):
            raise ValueError("amplitudes must be finite")
        kwargs.setdefault("wind_speed", 0.0)
        sea = cls(
            resolution=h0.shape[-1],
            patch_size=patch_size,
            choppiness=choppiness,
            num_worlds=h0.shape[0],
            seed=0,
            **kwargs,
        )
        sea._set_amplitudes(np.arange(sea.num_worlds), h0)
        sea.advance(0.0)
        return sea

    # ------------------------------------------------------------------ state

    def _allocate(self, normals: bool) -> None:
        w, n = self.num_worlds, self.resolution
        real = backend.real()
        size = w * n * n * 4
        self.maps = surface.ambient_zeros((w, n, n, 4))
        # private buffers are flat: 1D indexing is ~3x cheaper than 4D in Taichi's CPU code
        self._h0 = backend.ndarray(real, (size,))
        self._h0_host = np.zeros((w, n, n, 4), self._real)
        self._times = np.zeros(w, self._real)
        self.normal_maps = surface.zeros((w, n, n, 3)) if normals else None
        self._transform = make_fft(
            self.fft_backend, self.maps, w, n, self.patch_size, self.gravity, self._serial
        )

    def _set_amplitudes(self, worlds: np.ndarray, h0: np.ndarray) -> None:
        """Store h0 of ``worlds`` (host copy + device upload); zero k = 0 and Nyquist."""
        h0 = np.array(h0, dtype=np.complex128)
        h0 *= _spec._resolved_mask(self.resolution)
        self._h0_c[worlds] = h0
        self.draws[np.unique(worlds)] += 1
        m = _spec.mirror(h0)
        packed = np.stack([h0.real, h0.imag, m.real, m.imag], axis=-1)
        self._h0_host[worlds] = packed.astype(self._real)
        per_world = self.resolution * self.resolution * 4
        for w in np.unique(worlds):
            K.copy_flat(self._h0_host[w].reshape(-1), self._h0, int(w) * per_world)
        var = np.sum(np.abs(h0) ** 2 + np.abs(m) ** 2, axis=(-2, -1))
        self._design_hs[worlds] = 4.0 * np.sqrt(var)

    def _draw(self, worlds: np.ndarray, seed) -> None:
        rngs = world_rngs(seed, len(worlds), self._rng)
        h0 = np.empty((len(worlds), self.resolution, self.resolution), np.complex128)
        hs = np.empty(len(worlds))
        for a, (w, rng) in enumerate(zip(worlds, rngs, strict=True)):
            sea = self.spectra[w]
            if sea is not None and sea.kind != "phillips":
                p = sea.grid_variance(self.resolution, self.patch_size)
                total = float(np.sum(p + _spec.mirror(p)))
                p = p * ((sea.hs / 4.0) ** 2 / total) if total > 0.0 else p
                hs[a] = 4.0 * np.sqrt(np.sum(p + _spec.mirror(p)))
                if self.interpolation_gain:
                    p = p * self._gain
                h0[a] = _spec.draw_amplitudes(p, rng)
                continue
            # the Phillips sea of the world's wind, or of a Phillips spectrum
            # (with its own Hs): Tessendorf's discretisation, calibrated to Hs
            if sea is None:
                wind, heading, against, target = (
                    float(self.wind_speed[w]), float(self.wind_direction[w]), self.against_wind, None
                )  # fmt: skip
            else:
                wind, heading = sea.params["wind_speed"], sea.spreading.direction
                against, target = sea.params["against_wind"], sea.hs
            p = _spec.calibrated_spectrum(
                self.resolution,
                self.patch_size,
                wind,
                heading,
                against,
                self.small_wave_length,
                self.gravity,
                hs=target,
            )
            hs[a] = 4.0 * np.sqrt(np.sum(p + _spec.mirror(p)))
            if self.interpolation_gain:
                p = p * self._gain
            h0[a] = _spec.draw_amplitudes(p, rng)
        self._set_amplitudes(worlds, h0)
        self._design_hs[worlds] = hs

    def _worlds(self, worlds) -> np.ndarray:
        if worlds is None:
            return np.arange(self.num_worlds)
        return check_indices("worlds", worlds, self.num_worlds, mask=True)

    def reset(
        self,
        worlds=None,
        seed=None,
        wind_speed=None,
        wind_direction=None,
        sea_state=None,
        spectrum=None,
    ) -> None:
        """Re-draw the spectra of some worlds (per-episode randomisation).

        Args:
            worlds: None (all), indices or a boolean mask of length W.
            seed: randomness for the new phases/amplitudes: None (the
                ocean's own stream), an int (one world: used as is; several:
                spawned), the caller's numpy Generator (worlds draw from it in
                order), or one per world. Never ``ti.random``.
            wind_speed: new U10 (m/s, >= 0) for these worlds: scalar or one
                per world; None keeps each world's.
            wind_direction: new direction (rad), scalar or one per world.
            sea_state: WMO code(s) 0-6 instead of ``wind_speed`` (sets it to
                the code's PM wind speed).
            spectrum: a :class:`~boat_gym.water.spectra.SeaSpectrum` (or one
                per world) for these worlds; a new ``wind_speed`` or
                ``sea_state`` returns them to the Phillips spectrum of their
                wind.

        The patch size and choppiness stay. The reset worlds' maps are
        recomputed at their current ``time``.
        """
        idx = self._worlds(worlds)
        if idx.size == 0:
            return
        if sea_state is not None:
            if wind_speed is not None or spectrum is not None:
                raise ValueError("give sea_state, or wind_speed / spectrum, not both")
            direction = self.wind_direction[idx] if wind_direction is None else wind_direction
            wind_speed, spectrum = _sea_state_seas(
                sea_state, direction, idx.size, self.against_wind, self.gravity
            )
        # validate everything before changing any state
        speed = None if wind_speed is None else per_world(WIND_SPEED, wind_speed, idx.size)
        direction = (
            None if wind_direction is None else per_world(WIND_DIRECTION, wind_direction, idx.size)
        )
        new_spectra = None if spectrum is None else per_world_spectra(spectrum, idx.size)
        world_rngs(seed, idx.size, self._rng)  # raises on a bad seed
        if speed is not None:
            self.wind_speed[idx] = speed
            for w in idx:
                self.spectra[w] = None
        if new_spectra is not None:
            for w, sp in zip(idx, new_spectra, strict=True):
                self.spectra[w] = sp
        if direction is not None:
            self.wind_direction[idx] = direction
        self._draw(idx, seed)
        self.advance(self.time)

    # ------------------------------------------------------------------ update

    def advance(self, t) -> None:
        """Fill ``maps`` with the seas at time ``t`` (s): a float for every
        world or a ``(W,)`` array (finite; not a bool)."""
        if isinstance(t, (bool, np.bool_)) or (
            isinstance(t, np.ndarray) and t.dtype.kind not in "iuf"
        ):
            raise ValueError(f"t must be a number or an array of numbers (s), got {t!r}")
        tt = np.array(t, dtype=np.float64)  # a copy: the ocean keeps it
        if tt.ndim == 0:
            tt = np.full(self.num_worlds, float(tt))
        if tt.shape != (self.num_worlds,):
            raise ValueError(
                f"t must be a float or have shape ({self.num_worlds},), got {tt.shape}"
            )
        if not np.isfinite(tt).all():
            raise ValueError("t must be finite (seconds)")
        self.time = tt
        self._times[:] = tt
        dk = 2.0 * np.pi / self.patch_size
        args = (dk, self.gravity, self.choppiness, self._lg)
        self._transform.advance(self._h0, self._times, self.maps, args)
        if self.normal_maps is not None:
            K.normals_kernel(self.maps, self.grid_spacing, self.normal_maps, self._lg)

    # ------------------------------------------------------------------ maps

    @property
    def grid_spacing(self) -> float:
        """L / N, m."""
        return self.patch_size / self.resolution

    @property
    def significant_wave_height(self) -> np.ndarray:
        """``(W,)`` expected Hs = 4 sqrt(E[h^2]) (m) of each world's spectrum:
        the PM value for Phillips worlds (``spectrum.pm_significant_wave_height``)."""
        return self._design_hs.copy()

    @property
    def peak_wavelength(self) -> np.ndarray:
        """``(W,)`` Phillips peak wavelength ``2 pi sqrt(2) U^2 / g``, m."""
        return np.array([_spec.peak_wavelength(u, self.gravity) for u in self.wind_speed])

    def _select(self, arr: np.ndarray, world):
        if world is None:
            return arr
        return arr[self._worlds(world)[0]] if np.ndim(world) == 0 else arr[self._worlds(world)]

    def map_array(self, world=None) -> np.ndarray:
        """``maps`` as numpy: ``(W, N, N, 4)``, or ``(N, N, 4)`` for one world."""
        return self._select(surface.to_numpy(self.maps), world)

    def height_map(self, world=None) -> np.ndarray:
        """h (m) on the grid: ``(W, N, N)`` or ``(N, N)``; [i, j] at (i L/N, j L/N)."""
        return self.map_array(world)[..., 0]

    def vertical_velocity_map(self, world=None) -> np.ndarray:
        """dh/dt (m/s) on the grid: ``(W, N, N)`` or ``(N, N)``."""
        return self.map_array(world)[..., 1]

    def displacement_map(self, world=None) -> np.ndarray:
        """(Dx, Dy) (m) on the grid: ``(W, N, N, 2)`` or ``(N, N, 2)``."""
        return self.map_array(world)[..., 2:4]

    def normal_map(self, world=None) -> np.ndarray:
        """Unit upward normals of the displaced surface (central differences
        of the displaced grid points): ``(W, N, N, 3)`` or ``(N, N, 3)``."""
        out = self.normal_maps
        if out is None:
            out = surface.zeros((self.num_worlds, self.resolution, self.resolution, 3))
            K.normals_kernel(self.maps, self.grid_spacing, out, self._lg)
        return self._select(out.to_numpy(), world)

    def grid_points(self) -> np.ndarray:
        """``(N, N, 2)`` undisplaced world (x, y) of the grid points, m."""
        x = np.arange(self.resolution) * self.grid_spacing
        return np.stack(np.meshgrid(x, x, indexing="ij"), axis=-1)

    def spectrum(self, t=None, world: int = 0) -> np.ndarray:
        """h(k, t) of one world, complex128 ``(N, N)`` in natural FFT order,
        computed on the host in float64 (``h = ifft2(., norm="forward")``)."""
        tt = self.time[self._worlds(world)[0]] if t is None else check_real("t", t)
        return _spec.height_spectrum(
            self._h0_c[self._worlds(world)[0]], self.patch_size, tt, self.gravity
        )

    # ------------------------------------------------------------------ queries

    def sample(self, points) -> np.ndarray:
        """``[h, dh/dt, Dx, Dy]`` of the surface point whose displaced
        position is world (x, y), via ``surface.ambient_sample`` (periodic,
        bilinear, fixed-point inversion of the displacement).

        Args:
            points: m, ``(K, 2)`` for every world or ``(W, K, 2)``.

        Returns:
            ``(W, K, 4)`` float64.
        """
        p = surface.as_points(points, self.num_worlds)
        pts = np.ascontiguousarray(p, dtype=self._real)
        out = np.zeros(pts.shape[:2] + (4,), self._real)
        K.sample_kernel(self.maps, float(self.patch_size), pts, out)
        return out.astype(np.float64)

    def height(self, points) -> np.ndarray:
        """Surface height z (m) at world (x, y) points: ``(W, K)``."""
        return self.sample(points)[..., 0]

    def vertical_velocity(self, points) -> np.ndarray:
        """Vertical surface velocity dh/dt (m/s) at world (x, y) points: ``(W, K)``."""
        return self.sample(points)[..., 1]

    def __repr__(self) -> str:
        return (
            f"Ocean(resolution={self.resolution}, patch_size={self.patch_size:.4g}, "
            f"num_worlds={self.num_worlds}, choppiness={self.choppiness:g}, "
            f"fft_backend={self.fft_backend!r})"
        )
