"""Batched 2D complex FFT in Taichi kernels (Stockham autosort, radix 4 and 2).

This is the portable FFT of :class:`boat_gym.water.ocean.Ocean` and the one a
GPU uses. Every butterfly stage is one parallel top-level loop over
``ti.ndarray`` buffers (ping-pong between two of them, so no bit reversal is
needed); the twiddle factors come from a precomputed table; one kernel runs
all stages, so a 2D transform of any batch costs one kernel launch.

**Layout.** A buffer is a *flat* (1D) float ndarray holding the C-order array
``(B, N, N, 2 F)``: a batch of B grids, each with F complex fields stored
interleaved as ``[re_0, im_0, re_1, im_1, ...]`` in the last axis (flat
indexing is about 3x cheaper than 4D indexing in Taichi's CPU code). The
transform runs over the two grid axes, i.e. ``numpy.fft`` with
``axes=(1, 2)`` on the complex array ``(B, N, N, F)``. The last stage may
write a 4D ``(B, N, N, 2 F)`` ndarray instead (an ocean's ``maps``). N is a power of two, 16 to 1024 (``2 ** LOG2_MIN`` to
``2 ** LOG2_MAX``).

**Convention.** ``sign=+1`` is the inverse transform without scaling,
``out[x] = sum_k in[k] exp(+2 pi i k x / N)`` per axis (numpy's ``ifft2`` with
``norm="forward"``); ``sign=-1`` is the forward transform
``sum_x in[x] exp(-2 pi i k x / N)``.

**Stages.** With ``log2 N`` odd one radix-2 stage comes first; the others are
radix 4, so a 2D transform of N = 256 takes 8 stages and N = 512 takes 10.

The numpy-level helpers :func:`ifft2` and :func:`fft2` (mirroring
``numpy.fft``) allocate buffers on every call: they are for tests and
off-line use. Kernels that want the transform inside a fused launch call the
``ti.func`` :func:`ifft2_stages` (see ``Ocean``).

On the CPU (x64, 2 cores) numpy's pocketfft is several times faster than this
code (see ``benchmarks/bench_ocean.py``); the ocean's ``fft_backend="auto"``
therefore picks numpy there.
"""

import numpy as np
import taichi as ti

__all__ = [
    "LOG2_MIN",
    "LOG2_MAX",
    "check_size",
    "log2_size",
    "radices",
    "twiddle_table",
    "ifft2_stages",
    "fft2_kernel",
    "ifft2",
    "fft2",
]

#: smallest and largest supported transform size, as powers of two (16 and 1024)
LOG2_MIN = 4
LOG2_MAX = 10


def check_size(n, name: str = "resolution") -> int:
    """Validate a transform size: an int power of two from 16 to 1024.

    Raises:
        ValueError: naming ``name`` and the allowed values.
    """
    allowed = f"a power of two from {2**LOG2_MIN} to {2**LOG2_MAX}"
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise ValueError(f"{name} must be {allowed}, got {n!r}")
    n = int(n)
    if n < 2**LOG2_MIN or n > 2**LOG2_MAX or n & (n - 1):
        raise ValueError(f"{name} must be {allowed}, got {n}")
    return n


def log2_size(n: int) -> int:
    """log2 of a checked transform size."""
    return check_size(n).bit_length() - 1


def radices(lg: int) -> tuple[int, ...]:
    """Radices of the stages along one axis for N = 2 ** lg (a 2 first if lg is odd)."""
    return (2,) * (lg % 2) + (4,) * (lg // 2)


def twiddle_table(n: int, dtype=np.float64) -> np.ndarray:
    """``(N, 2)`` table of ``(cos, sin)(2 pi m / N)``, m = 0..N-1 (computed in f64)."""
    m = np.arange(n, dtype=np.float64) * (2.0 * np.pi / n)
    return np.stack([np.cos(m), np.sin(m)], axis=1).astype(dtype)


@ti.func
def _cmul(ar, ai, br, bi):
    return ar * br - ai * bi, ar * bi + ai * br


@ti.func
def _offset(lg: ti.template(), nf: ti.template(), bb, i, j):
    """Flat offset of element (bb, i, j, 0) in a ``(B, N, N, 2 nf)`` buffer."""
    return ((bb << (2 * lg)) + (i << lg) + j) * (2 * nf)


@ti.func
def _load(
    src: ti.template(), lg: ti.template(), nf: ti.template(), axis: ti.template(), bb, line, pos, f
):
    """Complex field f at position ``pos`` along ``axis`` of grid line ``line``."""
    o = 0
    if ti.static(axis == 2):
        o = _offset(lg, nf, bb, line, pos)
    else:
        o = _offset(lg, nf, bb, pos, line)
    return src[o + 2 * f], src[o + 2 * f + 1]


@ti.func
def _store(
    dst: ti.template(),
    grid: ti.template(),
    lg: ti.template(),
    nf: ti.template(),
    axis: ti.template(),
    bb,
    line,
    pos,
    f,
    vr,
    vi,
):
    """Write a complex value; ``grid``: dst is a 4D ``(B, N, N, 2 nf)`` ndarray
    (for instance an ocean's ``maps``) instead of a flat buffer."""
    i = line
    j = pos
    if ti.static(axis == 1):
        i = pos
        j = line
    if ti.static(grid):
        dst[bb, i, j, 2 * f] = vr
        dst[bb, i, j, 2 * f + 1] = vi
    else:
        o = _offset(lg, nf, bb, i, j)
        dst[o + 2 * f] = vr
        dst[o + 2 * f + 1] = vi


@ti.func
def _stage(
    src: ti.template(),
    dst: ti.template(),
    grid: ti.template(),
    tw: ti.template(),
    lg: ti.template(),
    axis: ti.template(),
    radix: ti.template(),
    ns: ti.template(),
    nf: ti.template(),
    sign: ti.template(),
):
    """One Stockham stage of radix ``radix`` along grid axis ``axis`` (1 or 2).

    ``ns`` is the size of the sub-transforms already done (product of the
    earlier radices). Thread ``jj`` in ``[0, N / radix)`` reads the elements
    ``jj + r N / radix``, multiplies element r by ``w^(r k)`` with
    ``k = jj mod ns``, ``w = exp(sign 2 pi i / (radix ns))``, does a
    radix-point DFT and writes position ``(jj - k) radix + k + r ns``.
    Threads of consecutive grid lines are adjacent in memory for axis 1.
    """
    n = ti.static(1 << lg)
    q = ti.static(n // radix)
    lq = ti.static(lg - (1 if radix == 2 else 2))
    tw_step = ti.static(n // (radix * ns))
    for idx in range(src.shape[0] // (2 * nf * radix)):
        bb = idx >> (lg + lq)
        line = 0
        jj = 0
        if ti.static(axis == 2):
            line = (idx >> lq) & (n - 1)
            jj = idx & (q - 1)
        else:
            jj = (idx >> lg) & (q - 1)
            line = idx & (n - 1)
        k = jj & (ns - 1)
        out0 = (jj - k) * radix + k
        # twiddles w^(r k), r = 1..radix-1; tw holds (cos, sin)(2 pi m / N) flat
        m1 = k * tw_step
        c1 = tw[2 * m1]
        s1 = sign * tw[2 * m1 + 1]
        c2 = 1.0
        s2 = 0.0
        c3 = 1.0
        s3 = 0.0
        if ti.static(radix == 4):
            c2 = tw[4 * m1]
            s2 = sign * tw[4 * m1 + 1]
            c3 = tw[6 * m1]
            s3 = sign * tw[6 * m1 + 1]
        for f in ti.static(range(nf)):
            if ti.static(radix == 2):
                ar, ai = _load(src, lg, nf, axis, bb, line, jj, f)
                br, bi = _load(src, lg, nf, axis, bb, line, jj + q, f)
                br, bi = _cmul(br, bi, c1, s1)
                _store(dst, grid, lg, nf, axis, bb, line, out0, f, ar + br, ai + bi)
                _store(dst, grid, lg, nf, axis, bb, line, out0 + ns, f, ar - br, ai - bi)
            else:
                v0r, v0i = _load(src, lg, nf, axis, bb, line, jj, f)
                v1r, v1i = _load(src, lg, nf, axis, bb, line, jj + q, f)
                v2r, v2i = _load(src, lg, nf, axis, bb, line, jj + 2 * q, f)
                v3r, v3i = _load(src, lg, nf, axis, bb, line, jj + 3 * q, f)
                v1r, v1i = _cmul(v1r, v1i, c1, s1)
                v2r, v2i = _cmul(v2r, v2i, c2, s2)
                v3r, v3i = _cmul(v3r, v3i, c3, s3)
                # 4-point DFT with w4 = sign * i
                t0r = v0r + v2r
                t0i = v0i + v2i
                t1r = v0r - v2r
                t1i = v0i - v2i
                t2r = v1r + v3r
                t2i = v1i + v3i
                t3r = -sign * (v1i - v3i)
                t3i = sign * (v1r - v3r)
                _store(dst, grid, lg, nf, axis, bb, line, out0, f, t0r + t2r, t0i + t2i)
                _store(dst, grid, lg, nf, axis, bb, line, out0 + ns, f, t1r + t3r, t1i + t3i)
                _store(dst, grid, lg, nf, axis, bb, line, out0 + 2 * ns, f, t0r - t2r, t0i - t2i)
                _store(dst, grid, lg, nf, axis, bb, line, out0 + 3 * ns, f, t1r - t3r, t1i - t3i)


@ti.func
def _stage_pp(
    s: ti.template(),
    last: ti.template(),
    a: ti.template(),
    b: ti.template(),
    out: ti.template(),
    out_grid: ti.template(),
    tw: ti.template(),
    lg: ti.template(),
    axis: ti.template(),
    radix: ti.template(),
    ns: ti.template(),
    nf: ti.template(),
    sign: ti.template(),
):
    """Stage number ``s`` of the ping-pong: even stages read ``a``, odd read
    ``b``; each writes the other buffer, the ``last`` one writes ``out``."""
    if ti.static(s % 2 == 0):
        if ti.static(last):
            _stage(a, out, out_grid, tw, lg, axis, radix, ns, nf, sign)
        else:
            _stage(a, b, False, tw, lg, axis, radix, ns, nf, sign)
    else:
        if ti.static(last):
            _stage(b, out, out_grid, tw, lg, axis, radix, ns, nf, sign)
        else:
            _stage(b, a, False, tw, lg, axis, radix, ns, nf, sign)


@ti.func
def ifft2_stages(
    a: ti.template(),
    b: ti.template(),
    out: ti.template(),
    out_grid: ti.template(),
    tw: ti.template(),
    lg: ti.template(),
    nf: ti.template(),
    sign: ti.template(),
):
    """All stages of a batched 2D FFT over the grid axes, as top-level loops.

    Call at the top level of a kernel. ``a`` (flat, the ``(B, N, N, 2 nf)``
    layout) holds the input and is overwritten, ``b`` is flat scratch of the
    same size; the result goes to ``out``: flat (may be ``a``), or with
    ``out_grid`` a 4D ndarray ``(B, N, N, 2 nf)``. ``tw``: the flattened
    :func:`twiddle_table` of N; ``lg`` = log2 N, ``nf`` = complex fields per
    grid point, ``sign`` = +1 (inverse, unscaled) or -1 (forward).
    """
    rad = ti.static(radices(lg))
    nstage = ti.static(2 * len(rad))
    for s in ti.static(range(nstage)):
        axis = ti.static(2 if s < len(rad) else 1)
        r = ti.static(s % len(rad))
        ns = ti.static(int(np.prod(rad[:r], dtype=np.int64)))
        _stage_pp(s, s == nstage - 1, a, b, out, out_grid, tw, lg, axis, rad[r], ns, nf, sign)


@ti.kernel
def fft2_kernel(
    a: ti.types.ndarray(ndim=1),
    b: ti.types.ndarray(ndim=1),
    tw: ti.types.ndarray(ndim=1),
    lg: ti.template(),
    nf: ti.template(),
    sign: ti.template(),
):
    """In-place batched 2D FFT of the flat buffer ``a`` (``(B, N, N, 2 nf)``
    flattened), ``b`` scratch of the same size, ``tw`` the flat twiddles."""
    ifft2_stages(a, b, a, False, tw, lg, nf, sign)


def _run(x, sign: int, norm: str) -> np.ndarray:
    from boat_gym import backend

    backend.init()
    if norm not in ("backward", "forward", "ortho"):
        raise ValueError(f"norm must be 'backward', 'forward' or 'ortho', got {norm!r}")
    x = np.asarray(x)
    if x.ndim < 2 or x.shape[-1] != x.shape[-2]:
        raise ValueError(f"x must have shape (..., N, N), got {x.shape}")
    n = check_size(x.shape[-1], "N (the last two axes of x)")
    lg = n.bit_length() - 1
    real = backend.real_np()
    cplx = np.complex64 if real == np.float32 else np.complex128
    batch = x.shape[:-2]
    xb = np.array(x.reshape((-1, n, n)), dtype=cplx, order="C", copy=True)
    a = xb.view(real).reshape(-1)
    b = np.empty_like(a)
    fft2_kernel(a, b, twiddle_table(n, real).reshape(-1), lg, 1, sign)
    out = a.view(cplx).reshape(batch + (n, n))
    inverse = sign > 0
    if norm == "ortho":
        out = out / np.asarray(n, real)
    elif (norm == "backward") == inverse:
        out = out / np.asarray(n * n, real)
    return out


def ifft2(x, norm: str = "backward") -> np.ndarray:
    """Inverse 2D FFT over the last two axes with the Taichi kernel.

    Same result and scaling as ``numpy.fft.ifft2(x, norm=norm)`` (to the
    simulator precision): ``x`` is complex ``(..., N, N)``, N a power of two
    from 16 to 1024.
    """
    return _run(x, +1, norm)


def fft2(x, norm: str = "backward") -> np.ndarray:
    """Forward 2D FFT over the last two axes, like ``numpy.fft.fft2``."""
    return _run(x, -1, norm)
