"""The FFT backends of :class:`boat_gym.water.ocean.Ocean`.

A backend turns the ocean's amplitudes ``h0`` (flat ``ti.ndarray``, packed
``[Re h0, Im h0, Re conj h0(-k), Im conj h0(-k)]`` per grid point) and the
per-world times into the ``(W, N, N, 4)`` maps ``[h, dh/dt, Dx, Dy]``, in
:meth:`advance`.

:class:`HostFFT` (``"scipy"``, the default on the CPU, and ``"numpy"``):
numpy's SIMD float32 trig computes the phasors ``e^{-i w t}`` (one per
Hermitian pair of modes), one evolution kernel writes the spectra of
``h + i dh/dt`` and ``Dx + i Dy`` (two real fields packed in each complex
transform) into ``maps`` itself (on the CPU the maps are a numpy array, a
zero-copy kernel argument, and their ``[h, dh/dt, Dx, Dy]`` layout is exactly
the two packed complex fields), and scipy's pocketfft transforms them in
place (two ``ifft2`` per world): no hand-off copy. numpy's pocketfft
(``"numpy"``, faster on planar fields and unable to transform in place) works
on a planar host array, and one kernel interleaves its result into ``maps``
(the hand-off). With the ocean's normal map that is 1-3 launches, whatever W.
Below the ocean's ``SERIAL_MAX_POINTS`` grid points these kernels run on one
thread (waking the thread pool costs more than the work).

:class:`TaichiFFT` (``"taichi"``, the default on a GPU: no device-host
copies): one launch, the evolution and every Stockham stage of
:mod:`boat_gym.water.fft`, the last stage writing ``maps``.
"""

from __future__ import annotations

import numpy as np

from boat_gym import backend
from boat_gym.hull.launch import Launcher
from boat_gym.water import fft as _fft
from boat_gym.water import ocean_kernels as K
from boat_gym.water import spectrum as _spec

__all__ = [
    "FFT_BACKENDS",
    "PARALLEL_FFT_POINTS",
    "HostFFT",
    "TaichiFFT",
    "make_fft",
    "resolve_backend",
]

#: accepted ``fft_backend`` values
FFT_BACKENDS = ("auto", "taichi", "numpy", "scipy")
#: from this many grid points in all (W N^2), scipy's FFT runs on every core
PARALLEL_FFT_POINTS = 1 << 16


def resolve_backend(choice: str) -> str:
    """The backend ``choice`` names (``"auto"``: scipy on the CPU if installed,
    else numpy; taichi on a GPU); ValueError for an unknown name or a missing scipy."""
    if choice not in FFT_BACKENDS:
        raise ValueError(f"fft_backend must be one of {FFT_BACKENDS}, got {choice!r}")
    if choice == "scipy":
        try:
            import scipy.fft  # noqa: F401
        except ImportError:
            raise ValueError("fft_backend='scipy' needs scipy, which is not installed") from None
    if choice != "auto":
        return choice
    if not backend.active().on_cpu:
        return "taichi"  # a GPU: the host FFT would add two device-host copies
    try:
        import scipy.fft  # noqa: F401

        return "scipy"
    except ImportError:
        return "numpy"


class TaichiFFT:
    """Evolution and inverse FFT in one Taichi launch (Stockham, :mod:`boat_gym.water.fft`)."""

    name = "taichi"

    def __init__(self, num_worlds: int, resolution: int) -> None:
        real = backend.real()
        n = resolution
        size = num_worlds * n * n * 4
        self._tw = backend.ndarray(real, (2 * n,))
        self._tw.from_numpy(_fft.twiddle_table(n, backend.real_np()).reshape(-1))
        self._buf_a = backend.ndarray(real, (size,))
        self._buf_b = backend.ndarray(real, (size,))

    def advance(self, h0, times: np.ndarray, maps, args: tuple) -> None:
        """``maps`` at ``times``; ``args`` = (dk, gravity, choppiness, log2 N)."""
        K.advance_taichi(h0, times, self._tw, self._buf_a, self._buf_b, maps, *args)


class HostFFT:
    """Evolution kernel plus pocketfft on the host (``"scipy"`` or ``"numpy"``).

    Attributes (read by ``benchmarks/bench_ocean.py``):
        planar: numpy's planar layout (True) or the interleaved maps layout.
        in_place: scipy transforms the maps themselves (no hand-off kernel).
        serial: the kernels run on one thread (small batches).
        res_c: the planar result array (the hand-off kernel's input).
    """

    def __init__(
        self,
        name: str,
        maps,
        num_worlds: int,
        resolution: int,
        patch_size: float,
        gravity: float,
        serial: bool,
    ) -> None:
        self.name = name
        w, n = num_worlds, resolution
        self._real = backend.real_np()
        self._cplx = np.complex64 if self._real == np.float32 else np.complex128
        self.serial = serial
        self._evolve = Launcher(K.evolve)  # the same arrays every step
        # numpy >= 2 can write the FFT into a preallocated array
        self._np_out = {}
        # numpy.fft is faster on planar fields, scipy.fft on the interleaved maps layout
        self.planar = name == "numpy"
        shape = (w, 2, n, n) if self.planar else (w, n, n, 2)
        # scipy on host maps: the spectra are written into maps and transformed
        # in place (the maps layout is the two packed complex fields), no hand-off
        self.in_place = not self.planar and isinstance(maps, np.ndarray)
        if self.in_place:
            self._spec_c = maps.view(self._cplx)
        else:
            self._spec_c = np.zeros(shape, self._cplx)
        self._spec_f = self._spec_c.view(self._real).reshape(-1)
        self.res_c = np.zeros(shape, self._cplx)
        if self.planar and int(np.__version__.split(".")[0]) >= 2:
            self._np_out = {"out": self.res_c}
        if name == "scipy":
            import scipy.fft

            self._scipy_fft = scipy.fft
            # threads pay from ~2^16 grid points in all (e.g. 256^2, or 16 x 64^2)
            self._fft_workers = backend.cpu_threads() if w * n * n >= PARALLEL_FFT_POINTS else 1
        # phasors by numpy's SIMD float32 trig (its float64 trig is scalar: f64
        # runs keep the in-kernel trig); w(k) of each Hermitian pair, kernel order
        self._host_trig = self._real == np.float32
        if self._host_trig:
            kx, ky = _spec.wave_vectors(n, patch_size)
            k = np.hypot(kx, ky)[: n // 2].reshape(-1)
            pairs = k.size
            self._omega_pairs = np.sqrt(gravity * k).astype(self._real)
            self._phase = np.zeros((w, pairs), self._real)
            inv_k = np.divide(1.0, k, out=np.zeros_like(k), where=k > 0.0)
            self._cs_flat = np.zeros(2 * w * pairs + 3 * pairs, self._real)
            self._cs = self._cs_flat[: 2 * w * pairs].reshape(2, w, pairs)
            self._cs_flat[2 * w * pairs :] = np.concatenate(
                [
                    self._omega_pairs,
                    kx[: n // 2].reshape(-1) * inv_k,
                    ky[: n // 2].reshape(-1) * inv_k,
                ]
            )

    def evolve(self, h0, times: np.ndarray, args: tuple) -> None:
        """The packed spectra at ``times`` into the transform's input."""
        if self._host_trig:
            np.multiply(times[:, None], self._omega_pairs[None, :], out=self._phase)
            np.cos(self._phase, out=self._cs[0])
            np.sin(self._phase, out=self._cs[1])
        if self._host_trig:
            self._evolve(h0, self._cs_flat, self._spec_f, *args, self.planar, True, self.serial)
        else:  # a new times array every call: the ordinary launch
            K.evolve(h0, times, self._spec_f, *args, self.planar, False, self.serial)

    def advance(self, h0, times: np.ndarray, maps, args: tuple) -> None:
        """``maps`` at ``times``; ``args`` = (dk, gravity, choppiness, log2 N)."""
        self.evolve(h0, times, args)
        if self.planar:
            res = np.fft.ifft2(self._spec_c, norm="forward", **self._np_out)
            if res.dtype != self._cplx:  # numpy < 2 computes in complex128
                res = res.astype(self._cplx)
        else:
            # in place (no new array, so no page faults for large batches)
            res = self._scipy_fft.ifft2(
                self._spec_c,
                axes=(1, 2),
                norm="forward",
                overwrite_x=True,
                workers=self._fft_workers,
            )
            if self.in_place:
                if res is not self._spec_c and not np.shares_memory(res, maps):
                    self._spec_c[...] = res  # a scipy that did not transform in place
                res = None
        if res is not None:
            K.unpack(res.view(self._real).reshape(-1), maps, args[3], self.planar, self.serial)


def make_fft(
    name: str,
    maps,
    num_worlds: int,
    resolution: int,
    patch_size: float,
    gravity: float,
    serial: bool,
):
    """The backend ``name`` (resolved, not ``"auto"``) for an ocean's maps."""
    if name == "taichi":
        return TaichiFFT(num_worlds, resolution)
    return HostFFT(name, maps, num_worlds, resolution, patch_size, gravity, serial)
