"""Wake displacement maps (spec 5.4, thesis 4.3.3): particles -> (B, M, M, 4).

Each boat's map is M x M texels of ``cell`` m, world-axis aligned, its origin
snapped to the cell grid around the boat (so a particle at rest lands on the
same texels while the boat moves: no sampling jitter), channels
``[dz, dx, dy, 0]`` (m) at the texel centres ``origin + (i + 0.5) cell``
(layout: ``boat_gym.water.surface``). Boat b's map holds every particle of
its wake world, its own wake and other boats'.

First, one pass per world evaluates each live particle's position and damped
amplitude once, keeping (for a world of one boat) only those that can reach
its map. Then one of two filters:

* ``"footprint"`` (default): each texel holds eqs. 3.5 / 3.6 of every
  particle within r of its centre, evaluated at the particle's exact position:
  the exact analytic sum (up to polynomials of degrees 5 and 7 in q = |p|^2 /
  r^2, within 1e-6 of the amplitude: :func:`radial_polynomials`; branch-free,
  so the gather's loop over a row's particles runs in SIMD lanes). Each boat sorts the
  particles that reach its map into texel-sized bins (half-texel bins when r
  spans under ``SPLIT_BELOW`` texels, as in a coarse ``Wake.view``; a stable
  counting sort), and each texel gathers the particles of the bins that can
  lie within r of it, one contiguous run of the sorted list per row of bins:
  the cost is ~ 1.2-1.6 x the (particle, texel) pairs within r, whatever the
  number of particles elsewhere in the world. One thread per texel, no atomics; a texel
  sums its particles in a fixed order (bin rows, bins, slot order), the same
  in every map of the grid (deterministic; windows equal the full map's
  texels bit for bit). When r spans many texels (``Wake``'s
  ``SCATTER_HALO``, e.g. the thesis's 0.2 m texels), texels hold few
  particles each and visiting the bin rows would cost more than the sum:
  then each particle is scattered to the texels within r of it instead, the
  map cut into bands of rows, one thread per (boat, band), each owning its
  texels and summing its particles in slot order.
* ``"exact"``: the thesis's filter. Particles are splatted as points, their
  amplitude shared bilinearly by the 4 nearest texels (this keeps their
  centroid, cutting the position error from O(cell) to O(cell^2)); every texel
  then sums the (2R + 1)^2 window (R = ceil(r / cell)) weighted by eqs. 3.5 /
  3.6. The convolution runs only on 8 x 8 tiles within R of a particle.
  Cost ~ active texels x (2R + 1)^2.

The exact filter's point splat accumulates in 64-bit fixed point (2^-32 m):
integer atomic adds are associative, so neither map depends on thread
scheduling.
"""

import math

import numpy as np
import taichi as ti

from boat_gym.spread import spread
from boat_gym.water import wake_generator as wg
from boat_gym.water import wake_particles as wp
from boat_gym.water.surface import WAKE_META

__all__ = [
    "TILE",
    "FIX",
    "SPLIT_BELOW",
    "bin_split",
    "bin_rows",
    "build_lut",
    "radial_polynomials",
    "RADIAL_DEG",
    "build_maps",
    "map_reach",
    "map_kernel",
    "step_map_kernel",
]

#: tile edge of the exact filter's activity mask, texels
TILE = 8
#: fixed-point scale of the accumulation buffer, 1 / m
FIX = float(2**32)
#: filter radius r / cell (texels) below which the gathered footprint filter
#: bins particles in half-texel bins: with r = 1.6 texels the bins within
#: r of a texel centre cover 21 texels^2 at whole texels, 13 at half texels
#: (the disc: 8); at r = 3.2 texels, 45 against 39 (the disc: 32)
SPLIT_BELOW = 2.5


def bin_split(rr: float) -> int:
    """Bins per texel side of the gathered footprint filter for a filter
    radius of ``rr`` texels: 2 below :data:`SPLIT_BELOW`, else 1."""
    return 2 if rr < SPLIT_BELOW else 1


def bin_rows(m: int, halo: int, split: int) -> int:
    """Rows of the gathered footprint filter's bin table for M = m maps:
    the bins (``split`` per texel side over m + 2 (halo + 1) texels) + 1."""
    ng = split * (m + 2 * (halo + 1))
    return ng * ng + 1


@ti.pyfunc
def map_reach(m, cell, r):
    """Per axis, m: how far from a boat's position the particles that can add
    to its M = ``m`` map of ``cell`` m texels lie, with filter radius ``r`` m
    (the map's anchor lies within a cell of the position). Taichi and Python
    scope: ``build_maps`` compacts each world's particles within it, and
    ``Wake.view`` asks the step for a view's reach with it."""
    return (0.5 * m + 2.0) * cell + r


def build_lut(radius: float, cell: float, halo: int) -> np.ndarray:
    """The exact filter's window, ``((2 halo + 1)^2, 4)`` float64: row ``(di +
    halo) (2 halo + 1) + (dj + halo)`` holds eqs. 3.5 / 3.6 ``[D, Hx, Hy, 0]``
    per unit amplitude at the offset ``(di, dj) cell``."""
    k = np.arange(-halo, halo + 1)
    off = np.stack(np.meshgrid(k, k, indexing="ij"), axis=-1).reshape(-1, 2) * cell
    window = np.zeros((off.shape[0], 4))
    window[:, :3] = wp.particle_displacement(off, 1.0, radius)
    return window


#: the degrees of :func:`radial_polynomials` (D, G)
RADIAL_DEG = (5, 7)


def radial_polynomials(deg_d: int = RADIAL_DEG[0], deg_g: int = RADIAL_DEG[1]):
    """Power-series coefficients (lowest first) in t = 2 q - 1, q = |p|^2 / r^2,
    of eq. 3.5's D(q) = (cos(pi sqrt q) + 1) / 2 and of eq. 3.6's H / (a |p|)
    times r, G(q) = -sqrt(2)/2 sin(pi sqrt q) (cos(pi sqrt q) + 1) / sqrt q:
    both are entire functions of q (power series in q, not in |p|), so their
    Chebyshev interpolants on q in [0, 1] converge geometrically. Degrees 5 and
    7: D within 5e-7 and H within 7e-7 (per unit amplitude) evaluated in f32
    (``tests/water/test_wake.py``)."""
    from numpy.polynomial import chebyshev as C

    def d(q):
        return 0.5 * (np.cos(np.pi * np.sqrt(q)) + 1.0)

    def g(q):
        s = np.sqrt(q)
        sinc = np.where(s > 0.0, np.sin(np.pi * s) / np.where(s > 0.0, s, 1.0), np.pi)
        return -math.sqrt(2.0) / 2.0 * sinc * (np.cos(np.pi * s) + 1.0)

    out = []
    for f, deg in ((d, deg_d), (g, deg_g)):
        cheb = C.Chebyshev.interpolate(f, deg, domain=[0.0, 1.0])
        out.append(tuple(float(x) for x in C.cheb2poly(cheb.coef)))
    return tuple(out)


_POLY_D, _POLY_G = radial_polynomials()


@ti.func
def _horner(c: ti.template(), t):
    """sum_k c[k] t^k (``c`` a Python tuple: constants of the compiled code)."""
    n = ti.static(len(c))
    y = c[n - 1] + 0.0 * t
    for k in ti.static(range(n - 2, -1, -1)):
        y = y * t + c[k]
    return y


@ti.func
def _radial_d(t):
    """D(q) of eq. 3.5 per unit amplitude at t = 2 q - 1 (:func:`radial_polynomials`)."""
    return _horner(_POLY_D, t)


@ti.func
def _radial_g(t):
    """H / (a |p|) of eq. 3.6 times r at t = 2 q - 1 (:func:`radial_polynomials`)."""
    return _horner(_POLY_G, t)


@ti.func
def _fix(x: float) -> ti.i64:
    return ti.cast(ti.round(x * FIX), ti.i64)


@ti.func
def _footprint(px: float, py: float, t: float, a: float, inv_r: float):
    """Eqs. 3.5 / 3.6 ``(D, Hx, Hy)`` (m) of a particle of amplitude ``a`` at
    offset (px, py) m, t = 2 |p|^2 / r^2 - 1 (< 1: within r), inv_r = 1 / r."""
    gg = a * inv_r * _radial_g(t)
    return a * _radial_d(t), gg * px, gg * py


@ti.func
def _tap(
    maps: ti.template(),
    b: ti.i32,
    i: ti.i32,
    j: ti.i32,
    px: float,
    py: float,
    a: float,
    two_inv_r2: float,
    inv_r: float,
):
    """Add one particle's eqs. 3.5 / 3.6 at offset (px, py) m to texel (i, j)
    (plain read-modify-write: the caller owns the texel)."""
    t = (px * px + py * py) * two_inv_r2 - 1.0
    if t < 1.0:
        dd, hx, hy = _footprint(px, py, t, a, inv_r)
        maps[b, i, j, 0] = maps[b, i, j, 0] + dd
        maps[b, i, j, 1] = maps[b, i, j, 1] + hx
        maps[b, i, j, 2] = maps[b, i, j, 2] + hy


@ti.func
def _anchor(state: ti.template(), b: ti.i32, cell: float):
    """Boat b's anchor: the corner of the grid cell under its centre of mass,
    m; every map of boat b (whatever M) is centred on it."""
    return ti.floor(state[b, 0] / cell) * cell, ti.floor(state[b, 1] / cell) * cell


@ti.func
def _bin_grid(m: ti.i32, halo: ti.i32) -> ti.i32:
    """Bins per side of the footprint filter's particle grid for M = m maps."""
    return m + 2 * (halo + 1)


@ti.func
def build_maps(
    state: ti.template(),
    P: ti.template(),
    X: ti.template(),
    wint: ti.template(),
    wtime: ti.template(),
    bint: ti.template(),
    acc: ti.template(),
    tiles: ti.template(),
    bins: ti.template(),
    sorted_: ti.template(),
    lut: ti.template(),
    maps: ti.template(),
    meta: ti.template(),
    par: ti.template(),
    xinfo: ti.template(),
    exact: ti.template(),
    scatter: ti.template(),
    serial: ti.template(),
    force: ti.template(),
):
    """Rebuild every boat's map at its world's time (``serial``: every pass on
    the calling thread, for small batches). ``xinfo`` (W, 4) float64 ``[t, cx,
    cy, reach]``: when, around which anchor and within which reach (m, per
    axis; +inf: every live particle) each world's compacted list ``X`` was
    made; a world whose list is of its current time and covers this map's
    reach keeps it (not with ``force``, which the step passes: its particles
    have changed)."""
    nb = maps.shape[0]
    m = maps.shape[1]
    cell = par[wg.PAR.CELL]
    r = par[wg.PAR.R]
    c = par[wg.PAR.C]
    inv_tau = par[wg.PAR.INVTAU]
    active = par[wg.PAR.ACTIVE]
    rr = r / cell
    two_inv_r2 = 2.0 / (r * r)
    inv_r = 1.0 / r
    cap = P.shape[1]
    # texel i's centre is the anchor + (i - cen) cell
    mh = m // 2
    cen = 0.5 * m - 0.5
    ti.loop_config(serialize=serial)
    for b in range(nb):
        meta[b, WAKE_META.OX] = (ti.floor(state[b, 0] / cell) - 0.5 * m) * cell
        meta[b, WAKE_META.OY] = (ti.floor(state[b, 1] / cell) - 0.5 * m) * cell
        meta[b, WAKE_META.CELL] = cell
        meta[b, WAKE_META.ACTIVE] = active
    # the live particles of each world, compacted in slot order (so the filters
    # scan only those): positions and damped amplitudes at the world's time. A
    # world of one boat keeps only the particles that can reach its map: within
    # ``need`` per axis of the boat's position (its anchor lies within a cell
    # of it), and at least ``PAR.REACH`` (the reach of the renderer's views,
    # which then reuse the list the step made; the others add nothing to any
    # of its texels)
    need = map_reach(m, cell, r)
    reach = ti.max(need, par[wg.PAR.REACH]) + 2e-3
    ti.loop_config(serialize=serial)
    for w, rep in ti.ndrange(P.shape[0], spread(P.shape[0], serial)):
        if rep != 0:
            continue  # the padding (boat_gym.spread)
        wb = wint[w, wp.WINT.BOAT]
        cx = 0.0
        cy = 0.0
        if wb >= 0:
            cx = state[wb, 0]
            cy = state[wb, 1]
        keep = False
        if ti.static(not force):
            # the list holds every particle within ``need`` of this position
            # (1 mm of margin for the float32 positions)
            if xinfo[w, 0] == wtime[w, 0]:
                keep = wb < 0 or (
                    ti.abs(ti.cast(cx, ti.f64) - xinfo[w, 1]) + need + 1e-3 <= xinfo[w, 3]
                    and ti.abs(ti.cast(cy, ti.f64) - xinfo[w, 2]) + need + 1e-3 <= xinfo[w, 3]
                )
        if not keep:
            nlive = 0
            if active > 0.0:
                t = ti.cast(wtime[w, 0], ti.f32)
                u = ti.math.vec2(ti.cast(wtime[w, 1], ti.f32), ti.cast(wtime[w, 2], ti.f32))
                for s in range(cap):
                    if P[w, s, wp.PROW.A] != 0.0:
                        x = wp.position(P, w, s, t, c, u)
                        if wb < 0 or (ti.abs(x[0] - cx) <= reach and ti.abs(x[1] - cy) <= reach):
                            X[w, 0, nlive] = x[0]
                            X[w, 1, nlive] = x[1]
                            X[w, 2, nlive] = wp.amplitude(P, w, s, t, inv_tau)
                            nlive += 1
            wint[w, wp.WINT.XN] = nlive
            xinfo[w, 0] = wtime[w, 0]
            xinfo[w, 1] = cx
            xinfo[w, 2] = cy
            xinfo[w, 3] = ti.cast(reach, ti.f64)
            if wb < 0:
                xinfo[w, 3] = 1e300
    if ti.static(not exact and not scatter):
        # footprint filter, gathered: each boat sorts the particles that reach
        # its map into a grid of bins (``BINSPLIT`` = s per texel side; bin
        # (bi, bj) holds the particles in the 1 / s texel square (bi / s - g,
        # bj / s - g) to (+ 1 / s) of the texel grid shifted by half a texel,
        # so texel i's square is bins s (i + g) to s (i + g) + s - 1, g = halo
        # + 1; counting sort, stable: slot order within a bin), then every
        # texel sums the particles of the bins that can lie within r of its
        # centre, row of bins by row of bins (each row's bins are contiguous
        # in the sorted list). Every texel sums its particles in the same
        # order in every map of this grid (window or full map), and each
        # (particle, texel) term is the scatter form's: px = (i - cen) cell - rx.
        halo = ti.cast(ti.ceil(rr - 1e-6), ti.i32)
        g = halo + 1
        sp = ti.cast(par[wg.PAR.BINSPLIT], ti.i32)
        fs = ti.cast(sp, float)
        ng = sp * _bin_grid(m, halo)
        nbins = ng * ng
        # bin row s i + du holds particles at least dist(du) = max(du / s -
        # 1/2, 1/2 - (du + 1) / s, 0) texels from texel row i's centre:
        # rows du in [s - 1 - dmax, dmax] hold all those within r
        dmax = ti.cast(ti.floor(fs * (rr + 0.5) + 1e-3), ti.i32)
        dmin = sp - 1 - dmax
        ti.loop_config(serialize=serial)
        for b, rep in ti.ndrange(nb, spread(nb, serial)):
            if rep != 0:
                continue  # the padding (boat_gym.spread)
            w = bint[b, wp.BINT.WORLD]
            ax, ay = _anchor(state, b, cell)
            for k in range(nbins + 1):
                bins[b, k, 0] = 0
            n = wint[w, wp.WINT.XN]
            # pass 1: bin of each particle (-1: reaches no texel), counts
            for s in range(n):
                bu = ti.cast(ti.floor(((X[w, 0, s] - ax) / cell + cen + 0.5) * fs), ti.i32) + sp * g
                bv = ti.cast(ti.floor(((X[w, 1, s] - ay) / cell + cen + 0.5) * fs), ti.i32) + sp * g
                k = -1
                if 0 <= bu < ng and 0 <= bv < ng and X[w, 2, s] != 0.0:
                    k = bu * ng + bv
                    bins[b, k + 1, 0] += 1
                bins[b, s, 1] = k
            # pass 2: bin starts (bins[b, k, 0] = first entry of bin k; column
            # 2 the scatter's cursor, from the same start)
            for k in range(nbins):
                start = bins[b, k, 0]
                bins[b, k, 2] = start
                bins[b, k + 1, 0] += start
            # pass 3: scatter (rx, ry, a) in slot order
            for s in range(n):
                k = bins[b, s, 1]
                if k >= 0:
                    d = bins[b, k, 2]
                    bins[b, k, 2] = d + 1
                    sorted_[b, 0, d] = X[w, 0, s] - ax
                    sorted_[b, 1, d] = X[w, 1, s] - ay
                    sorted_[b, 2, d] = X[w, 2, s]
            # the bins of row du that can hold particles within r of the
            # texel's centre: s j + [s - 1 - hi, hi] (symmetric about it)
            for du in range(dmin, dmax + 1):
                dist = ti.max(ti.max(du / fs - 0.5, 0.5 - (du + 1) / fs), 0.0)
                q = ti.sqrt(ti.max(rr * rr - dist * dist, 0.0))
                bins[b, du - dmin, 2] = ti.cast(ti.floor(fs * (q + 0.5) + 1e-3), ti.i32)
        ti.loop_config(serialize=serial)
        for b, i, j in ti.ndrange(nb, m, m):
            dz = 0.0
            dx = 0.0
            dy = 0.0
            xi = (i - cen) * cell
            yj = (j - cen) * cell
            for du in range(dmin, dmax + 1):
                hi = bins[b, du - dmin, 2]
                row = (sp * (i + g) + du) * ng
                c0 = sp * (j + g)
                k0 = bins[b, row + ti.max(c0 + sp - 1 - hi, 0), 0]
                k1 = bins[b, row + ti.min(c0 + hi, ng - 1) + 1, 0]
                for k in range(k0, k1):
                    px = xi - sorted_[b, 0, k]
                    py = yj - sorted_[b, 1, k]
                    # branch-free (the loop vectorises): beyond r the
                    # particle's weight is exactly 0
                    t = ti.min((px * px + py * py) * two_inv_r2 - 1.0, 1.0)
                    a = ti.select(t < 1.0, sorted_[b, 2, k], 0.0)
                    dd, hx, hy = _footprint(px, py, t, a, inv_r)
                    dz += dd
                    dx += hx
                    dy += hy
            maps[b, i, j, 0] = dz
            maps[b, i, j, 1] = dx
            maps[b, i, j, 2] = dy
            maps[b, i, j, 3] = 0.0
    elif ti.static(not exact):
        # footprint filter, scattered (few particles per texel: r spans many
        # texels): each (boat, band of rows) is one thread that owns its
        # texels: no atomics, and every texel sums its particles in slot order
        ti.loop_config(serialize=serial)
        for b, i, j in ti.ndrange(nb, m, m):
            for ch in ti.static(range(4)):
                maps[b, i, j, ch] = 0.0
        nband = ti.max(1, ti.min(m // 8, (ti.cast(par[wg.PAR.THREADS], ti.i32) + nb - 1) // nb))
        bh = (m + nband - 1) // nband
        ti.loop_config(serialize=serial)
        for b, band, rep in ti.ndrange(nb, nband, spread(nb * nband, serial)):
            if rep != 0:
                continue  # the padding (boat_gym.spread)
            w = bint[b, wp.BINT.WORLD]
            r0 = band * bh
            r1 = ti.min(r0 + bh, m) - 1
            ax, ay = _anchor(state, b, cell)
            for s in range(wint[w, wp.WINT.XN]):
                a = X[w, 2, s]
                if a != 0.0:
                    # offsets from the boat's anchor texel, the same in every
                    # map of this grid (the hull windows' texels equal the full
                    # map's bit for bit); the texel set is decided by q < 1
                    # alone, the index ranges only bound it (one texel wider)
                    rx = X[w, 0, s] - ax
                    ry = X[w, 1, s] - ay
                    u = rx / cell + cen
                    v = ry / cell + cen
                    if u + rr >= r0 and u - rr <= r1 and v + rr >= 0.0 and v - rr <= m - 1:
                        i0 = ti.max(ti.cast(ti.ceil(u - rr), ti.i32) - 1, r0)
                        i1 = ti.min(ti.cast(ti.floor(u + rr), ti.i32) + 1, r1)
                        for i in range(i0, i1 + 1):
                            px = (i - cen) * cell - rx
                            du = px / cell
                            half = ti.sqrt(ti.max(rr * rr - du * du, 0.0))
                            j0 = ti.max(ti.cast(ti.ceil(v - half), ti.i32) - 1, 0)
                            j1 = ti.min(ti.cast(ti.floor(v + half), ti.i32) + 1, m - 1)
                            for j in range(j0, j1 + 1):
                                _tap(maps, b, i, j, px, (j - cen) * cell - ry, a, two_inv_r2, inv_r)
    else:
        for b, i, j in ti.ndrange(nb, m, m):
            for ch in ti.static(range(4)):
                maps[b, i, j, ch] = 0.0
        halo = (acc.shape[1] - m) // 2
        mt = tiles.shape[1]
        for b, i, j in ti.ndrange(nb, acc.shape[1], acc.shape[2]):
            acc[b, i, j, 0] = 0
        for b, i, j in ti.ndrange(nb, mt, mt):
            tiles[b, i, j] = 0
        for b, s in ti.ndrange(nb, cap):
            w = bint[b, wp.BINT.WORLD]
            a = 0.0
            if s < wint[w, wp.WINT.XN]:
                a = X[w, 2, s]
            if a != 0.0:
                ax, ay = _anchor(state, b, cell)
                # split into the whole texels and the fraction from the anchor,
                # so the fraction is the same in every map of this grid
                bu = (X[w, 0, s] - ax) / cell + (cen - mh)
                bv = (X[w, 1, s] - ay) / cell + (cen - mh)
                fbu = ti.floor(bu)
                fbv = ti.floor(bv)
                u = bu + mh
                v = bv + mh
                if u > -rr - 1.0 and v > -rr - 1.0 and u < m + rr and v < m + rr:
                    i0 = ti.cast(fbu, ti.i32) + mh
                    j0 = ti.cast(fbv, ti.i32) + mh
                    fu = bu - fbu
                    fv = bv - fbv
                    for di, dj in ti.static(ti.ndrange(2, 2)):
                        ii = i0 + di + halo
                        jj = j0 + dj + halo
                        if 0 <= ii < acc.shape[1] and 0 <= jj < acc.shape[2]:
                            wu = fu if ti.static(di == 1) else 1.0 - fu
                            wv = fv if ti.static(dj == 1) else 1.0 - fv
                            ti.atomic_add(acc[b, ii, jj, 0], _fix(a * wu * wv))
                    ti0 = ti.max(i0 - halo, 0) // TILE
                    ti1 = ti.min(i0 + 1 + halo, m - 1) // TILE
                    tj0 = ti.max(j0 - halo, 0) // TILE
                    tj1 = ti.min(j0 + 1 + halo, m - 1) // TILE
                    for ta in range(ti0, ti1 + 1):
                        for tb in range(tj0, tj1 + 1):
                            tiles[b, ta, tb] = 1
        for b, i, j in ti.ndrange(nb, m, m):
            if tiles[b, i // TILE, j // TILE] != 0:
                dz = 0.0
                dx = 0.0
                dy = 0.0
                n = 2 * halo + 1
                for di in range(-halo, halo + 1):
                    for dj in range(-halo, halo + 1):
                        av = acc[b, i + halo - di, j + halo - dj, 0]
                        if av != 0:
                            a = ti.cast(av, ti.f32) * (1.0 / FIX)
                            row = (di + halo) * n + (dj + halo)
                            dz += a * lut[row, 0]
                            dx += a * lut[row, 1]
                            dy += a * lut[row, 2]
                maps[b, i, j, 0] = dz
                maps[b, i, j, 1] = dx
                maps[b, i, j, 2] = dy


@ti.kernel
def map_kernel(
    state: ti.types.ndarray(ndim=2),
    P: ti.types.ndarray(ndim=3),
    X: ti.types.ndarray(ndim=3),
    wint: ti.types.ndarray(dtype=ti.i32, ndim=2),
    wtime: ti.types.ndarray(ndim=2),
    bint: ti.types.ndarray(ndim=2),
    acc: ti.types.ndarray(dtype=ti.i64, ndim=4),
    tiles: ti.types.ndarray(dtype=ti.i32, ndim=3),
    bins: ti.types.ndarray(dtype=ti.i32, ndim=3),
    sorted_: ti.types.ndarray(ndim=3),
    lut: ti.types.ndarray(ndim=2),
    maps: ti.types.ndarray(ndim=4),
    meta: ti.types.ndarray(ndim=2),
    par: ti.types.ndarray(ndim=1),
    xinfo: ti.types.ndarray(dtype=ti.f64, ndim=2),
    exact: ti.template(),
    scatter: ti.template(),
    serial: ti.template(),
):
    """Rebuild every boat's map (``exact``: the windowed-convolution filter;
    ``serial``: on the calling thread), reusing a world's compacted
    particles where they are of its time and reach (``build_maps``)."""
    build_maps(
        state,
        P,
        X,
        wint,
        wtime,
        bint,
        acc,
        tiles,
        bins,
        sorted_,
        lut,
        maps,
        meta,
        par,
        xinfo,
        exact,
        scatter,
        serial,
        False,
    )


@ti.kernel
def step_map_kernel(
    state: ti.types.ndarray(ndim=2),
    sub: ti.types.ndarray(ndim=3),
    nsub: ti.types.ndarray(ndim=1),
    P: ti.types.ndarray(ndim=3),
    tev: ti.types.ndarray(ndim=2),
    stage: ti.types.ndarray(ndim=3),
    pyr: ti.types.ndarray(ndim=5),
    bfl: ti.types.ndarray(ndim=2),
    bint: ti.types.ndarray(ndim=2),
    wint: ti.types.ndarray(dtype=ti.i32, ndim=2),
    wtime: ti.types.ndarray(ndim=2),
    par: ti.types.ndarray(ndim=1),
    X: ti.types.ndarray(ndim=3),
    acc: ti.types.ndarray(dtype=ti.i64, ndim=4),
    tiles: ti.types.ndarray(dtype=ti.i32, ndim=3),
    bins: ti.types.ndarray(dtype=ti.i32, ndim=3),
    sorted_: ti.types.ndarray(ndim=3),
    lut: ti.types.ndarray(ndim=2),
    maps: ti.types.ndarray(ndim=4),
    meta: ti.types.ndarray(ndim=2),
    xinfo: ti.types.ndarray(dtype=ti.f64, ndim=2),
    dt: ti.f64,
    advance: ti.i32,
    levels: ti.template(),
    exact: ti.template(),
    scatter: ti.template(),
    serial_step: ti.template(),
    serial_map: ti.template(),
):
    """A whole wake step in one launch: :func:`wake_generator.step_passes`
    (particles), then :func:`build_maps` (maps)."""
    wg.step_passes(
        state,
        sub,
        nsub,
        P,
        tev,
        stage,
        pyr,
        bfl,
        bint,
        wint,
        wtime,
        par,
        dt,
        advance,
        levels,
        serial_step,
    )
    build_maps(
        state,
        P,
        X,
        wint,
        wtime,
        bint,
        acc,
        tiles,
        bins,
        sorted_,
        lut,
        maps,
        meta,
        par,
        xinfo,
        exact,
        scatter,
        serial_map,
        True,
    )
