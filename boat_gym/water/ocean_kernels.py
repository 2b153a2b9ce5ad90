"""The FFT ocean's kernels (:mod:`boat_gym.water.ocean` drives them).

The spectrum evolution (one thread per Hermitian pair of modes, writing the
packed spectra of ``h + i dh/dt`` and ``Dx + i Dy``), the hand-off of a host
FFT's output into the maps, the one-launch Taichi path (evolution and every
Stockham stage), the normal map, and point queries. Layouts: see
:mod:`boat_gym.water.surface` and :class:`boat_gym.water.ocean.Ocean`.
"""

import taichi as ti

from boat_gym.water import fft as _fft
from boat_gym.water import surface

__all__ = [
    "evolve",
    "unpack",
    "advance_taichi",
    "normals_kernel",
    "copy_flat",
    "sample_kernel",
]


@ti.func
def write4(spec: ti.template(), planar: ti.template(), lg: ti.template(), w, i, j, a, b, c, d):
    """Both packed spectra at (w, i, j) into a flat buffer: interleaved
    ``(W, N, N, 4)`` or, with ``planar``, ``(W, 2, N, N, 2)``."""
    if ti.static(planar):
        o = ((w << (2 * lg + 1)) + (i << lg) + j) * 2
        plane = ti.static(1 << (2 * lg + 1))
        spec[o] = a
        spec[o + 1] = b
        spec[o + plane] = c
        spec[o + plane + 1] = d
    else:
        o = ((w << (2 * lg)) + (i << lg) + j) * 4
        spec[o] = a
        spec[o + 1] = b
        spec[o + 2] = c
        spec[o + 3] = d


@ti.func
def evolve_all(
    h0: ti.template(),
    times: ti.template(),
    cs: ti.template(),
    spec: ti.template(),
    dk,
    g,
    lam,
    lg: ti.template(),
    planar: ti.template(),
    host_trig: ti.template(),
    serial: ti.template(),
):
    """Top-level loop writing the spectra of ``h + i dh/dt`` and ``Dx + i Dy``.

    h0 (flat ``(W, N, N, 4)``): ``[Re, Im] h0(k), [Re, Im] h0(-k)``. Each
    thread handles a Hermitian pair (k, -k), which shares w(k) and the
    phasor: threads run over rows i < N/2; row 0 pairs j with N - j; row N/2
    (Nyquist) is written as zero. ``spec``: flat, see :func:`write4`.
    With ``host_trig`` the phasors come from ``cs`` (flat: ``(2, W, N^2/2)``
    cos, sin of w(k) t per pair, computed by numpy's SIMD trig, ~10x faster
    than scalar ``ti.cos`` / ``ti.sin`` on the CPU; then the per-pair table
    w(k), kx / |k|, ky / |k|, each ``(N^2/2,)``); else from ``times``.
    """
    n = ti.static(1 << lg)
    half = ti.static(n // 2)
    ti.loop_config(serialize=serial)
    for idx in range(h0.shape[0] >> 3):
        w = idx >> (2 * lg - 1)
        i = (idx >> lg) & (half - 1)
        j = idx & (n - 1)
        if i == 0:
            write4(spec, planar, lg, w, half, j, 0.0, 0.0, 0.0, 0.0)
        if i > 0 or j <= half:
            mi = (n - i) & (n - 1)
            mj = (n - j) & (n - 1)
            s = 0.0
            c = 0.0
            omega = 0.0
            ux = 0.0
            uy = 0.0
            if ti.static(host_trig):
                # cs: cos, sin (W pairs each), then w(k), kx / |k|, ky / |k| of each pair
                pairs = ti.static(1 << (2 * lg - 1))
                q = idx & (pairs - 1)
                nw = cs.shape[0] - 3 * pairs
                c = cs[idx]
                s = cs[(nw >> 1) + idx]
                omega = cs[nw + q]
                ux = lam * cs[nw + pairs + q]
                uy = lam * cs[nw + 2 * pairs + q]
            else:
                kx = dk * i
                ky = dk * ti.select(j < half, j, j - n)
                k = ti.sqrt(kx * kx + ky * ky)
                omega = ti.sqrt(g * k)
                s = ti.sin(omega * times[w])
                c = ti.cos(omega * times[w])
                inv_k = 0.0
                if k > 0.0:
                    inv_k = lam / k
                ux = kx * inv_k
                uy = ky * inv_k
            o = ((w << (2 * lg)) + (i << lg) + j) * 4
            ar = h0[o]
            ai = h0[o + 1]
            mr = h0[o + 2]
            m_i = h0[o + 3]
            # A = h0(k) e^{-i w t}, B = conj(h0(-k)) e^{+i w t}, H = A + B
            a_r = ar * c + ai * s
            a_i = ai * c - ar * s
            b_r = mr * c + m_i * s
            b_i = mr * s - m_i * c
            hr = a_r + b_r
            hi = a_i + b_i
            # dh/dt = -i w (A - B): h + i dh/dt -> H + w (A - B); at -k its conjugate pair
            dr = omega * (a_r - b_r)
            di = omega * (a_i - b_i)
            # Dx + i Dy = i lam H (k / |k|); at -k: H -> conj H, k -> -k
            write4(
                spec, planar, lg, w, i, j, hr + dr, hi + di, -hr * uy - hi * ux, hr * ux - hi * uy
            )
            write4(
                spec, planar, lg, w, mi, mj, hr - dr, di - hi, hr * uy - hi * ux, -hr * ux - hi * uy
            )


@ti.kernel
def evolve(
    h0: ti.types.ndarray(ndim=1),
    phase: ti.types.ndarray(ndim=1),
    spec: ti.types.ndarray(ndim=1),
    dk: float,
    g: float,
    lam: float,
    lg: ti.template(),
    planar: ti.template(),
    host_trig: ti.template(),
    serial: ti.template(),
):
    """The packed spectra into the flat host array ``spec`` (planar for
    numpy.fft). ``phase``: with ``host_trig`` the phasors and per-pair table
    computed on the host (``cs`` of :func:`evolve_all`), else the per-world
    times for in-kernel trig (f64 runs)."""
    evolve_all(h0, phase, phase, spec, dk, g, lam, lg, planar, host_trig, serial)


@ti.kernel
def unpack(
    res: ti.types.ndarray(ndim=1),
    maps: ti.types.ndarray(ndim=4),
    lg: ti.template(),
    planar: ti.template(),
    serial: ti.template(),
):
    """The host -> maps hand-off: maps[w, i, j] = the two complex fields of the
    flat FFT output ``res`` (interleaved ``(W, N, N, 4)`` or planar
    ``(W, 2, N, N, 2)``)."""
    n = ti.static(1 << lg)
    ti.loop_config(serialize=serial)
    for idx in range(maps.shape[0] << (2 * lg)):
        w = idx >> (2 * lg)
        i = (idx >> lg) & (n - 1)
        j = idx & (n - 1)
        if ti.static(planar):
            o = ((w << (2 * lg + 1)) + (i << lg) + j) * 2
            plane = ti.static(1 << (2 * lg + 1))
            maps[w, i, j, 0] = res[o]
            maps[w, i, j, 1] = res[o + 1]
            maps[w, i, j, 2] = res[o + plane]
            maps[w, i, j, 3] = res[o + plane + 1]
        else:
            for c in ti.static(range(4)):
                maps[w, i, j, c] = res[idx * 4 + c]


@ti.kernel
def advance_taichi(
    h0: ti.types.ndarray(ndim=1),
    times: ti.types.ndarray(ndim=1),
    tw: ti.types.ndarray(ndim=1),
    buf_a: ti.types.ndarray(ndim=1),
    buf_b: ti.types.ndarray(ndim=1),
    maps: ti.types.ndarray(ndim=4),
    dk: float,
    g: float,
    lam: float,
    lg: ti.template(),
):
    """Evolution and the whole inverse FFT in one launch; the last stage writes maps."""
    evolve_all(h0, times, times, buf_a, dk, g, lam, lg, False, False, False)
    _fft.ifft2_stages(buf_a, buf_b, maps, True, tw, lg, 2, 1)


@ti.kernel
def normals_kernel(
    maps: ti.types.ndarray(ndim=4), spacing: float, out: ti.types.ndarray(ndim=4), lg: ti.template()
):
    """Unit normals of the displaced surface (central differences, periodic)."""
    n = ti.static(1 << lg)
    for idx in range(maps.shape[0] << (2 * lg)):
        w = idx >> (2 * lg)
        i = (idx >> lg) & (n - 1)
        j = idx & (n - 1)
        ip = (i + 1) & (n - 1)
        im = (i - 1) & (n - 1)
        jp = (j + 1) & (n - 1)
        jm = (j - 1) & (n - 1)
        tan_i = ti.math.vec3(
            2.0 * spacing + maps[w, ip, j, 2] - maps[w, im, j, 2],
            maps[w, ip, j, 3] - maps[w, im, j, 3],
            maps[w, ip, j, 0] - maps[w, im, j, 0],
        )
        tan_j = ti.math.vec3(
            maps[w, i, jp, 2] - maps[w, i, jm, 2],
            2.0 * spacing + maps[w, i, jp, 3] - maps[w, i, jm, 3],
            maps[w, i, jp, 0] - maps[w, i, jm, 0],
        )
        nrm = ti.math.normalize(ti.math.cross(tan_i, tan_j))
        for c in ti.static(range(3)):
            out[w, i, j, c] = nrm[c]


@ti.kernel
def copy_flat(src: ti.types.ndarray(ndim=1), dst: ti.types.ndarray(ndim=1), offset: ti.i32):
    """dst[offset + i] = src[i] (host -> device upload of some worlds' h0;
    ~50x faster than ``from_numpy`` of the whole array on the CPU)."""
    for i in range(src.shape[0]):
        dst[offset + i] = src[i]


@ti.kernel
def sample_kernel(
    maps: ti.types.ndarray(ndim=4),
    patch: float,
    points: ti.types.ndarray(ndim=3),
    out: ti.types.ndarray(ndim=3),
):
    """out[w, k] = surface.ambient_sample at world point points[w, k] of world w."""
    for w, k in ti.ndrange(points.shape[0], points.shape[1]):
        r = surface.ambient_sample(maps, patch, w, points[w, k, 0], points[w, k, 1])
        for c in ti.static(range(4)):
            out[w, k, c] = r[c]
