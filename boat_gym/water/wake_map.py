"""Wake displacement maps (spec 5.4, thesis 4.3.3): particles -> (B, M, M, 4).

Each boat's map is M x M texels of ``cell`` m, world-axis aligned, its origin
snapped to the cell grid around the boat (so a particle at rest lands on the
same texels while the boat moves: no sampling jitter), channels
``[dz, dx, dy, 0]`` (m) at the texel centres ``origin + (i + 0.5) cell``
(layout: ``boat_gym.water.surface``). Boat b's map holds every particle of
its wake world, its own wake and other boats'.

Two filters, both in one kernel:

* ``"footprint"`` (default): every particle adds eqs. 3.5 / 3.6 evaluated at
  its exact position to the texels within r of it, so each texel holds the
  exact analytic sum at its centre (up to a 1025-entry radial table in
  q = |p|^2 / r^2 with linear interpolation, relative error < 1e-5).
  Cost ~ particles in the map x pi (r / cell)^2. The map is cut into bands
  of rows, one thread per (boat, band), each owning its texels: no atomics,
  and each texel sums its particles in slot order (deterministic).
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

from boat_gym.water import wake_generator as wg
from boat_gym.water import wake_particles as wp

__all__ = ["NQ", "TILE", "FIX", "build_lut", "build_maps", "map_kernel"]

#: radial table entries (q = |p|^2 / r^2 in [0, 1])
NQ = 1024
#: tile edge of the exact filter's activity mask, texels
TILE = 8
#: fixed-point scale of the accumulation buffer, 1 / m
FIX = float(2**32)


def build_lut(radius: float, cell: float, halo: int) -> np.ndarray:
    """Tables for the map kernel, ``(NQ + 1 + (2 halo + 1)^2, 3)`` float64.

    Rows ``0..NQ``: ``[D, G, 0]`` per unit amplitude at q = k / NQ, with
    D = (cos(pi sqrt q) + 1) / 2 and G = h / |p| (so H = G p, in 1/m).
    Rows ``NQ + 1 + (di + halo) (2 halo + 1) + (dj + halo)``: eqs. 3.5 / 3.6
    ``[D, Hx, Hy]`` per unit amplitude at the offset ``(di, dj) cell``.
    """
    q = np.arange(NQ + 1) / NQ
    sq = np.sqrt(q)
    d = 0.5 * (np.cos(np.pi * sq) + 1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        g = np.where(
            sq > 0,
            -math.sqrt(2.0) / 2.0 * np.sin(np.pi * sq) * (np.cos(np.pi * sq) + 1.0) / (radius * sq),
            -math.sqrt(2.0) * np.pi / radius,
        )
    radial = np.stack([d, g, np.zeros_like(d)], axis=1)
    k = np.arange(-halo, halo + 1)
    off = np.stack(np.meshgrid(k, k, indexing="ij"), axis=-1).reshape(-1, 2) * cell
    window = wp.particle_displacement(off, 1.0, radius)
    return np.concatenate([radial, window], axis=0)


@ti.func
def _fix(x: float) -> ti.i64:
    return ti.cast(ti.round(x * FIX), ti.i64)


@ti.func
def _tap(
    maps: ti.template(),
    lut: ti.template(),
    b: ti.i32,
    i: ti.i32,
    j: ti.i32,
    px: float,
    py: float,
    a: float,
    inv_r2: float,
):
    """Add one particle's eqs. 3.5 / 3.6 at offset (px, py) m to texel (i, j)
    (plain read-modify-write: the caller owns the texel)."""
    q = (px * px + py * py) * inv_r2
    if q < 1.0:
        f = q * NQ
        k = ti.cast(f, ti.i32)
        fr = f - k
        dd = lut[k, 0] + fr * (lut[k + 1, 0] - lut[k, 0])
        gg = a * (lut[k, 1] + fr * (lut[k + 1, 1] - lut[k, 1]))
        maps[b, i, j, 0] = maps[b, i, j, 0] + a * dd
        maps[b, i, j, 1] = maps[b, i, j, 1] + gg * px
        maps[b, i, j, 2] = maps[b, i, j, 2] + gg * py


@ti.func
def _anchor(state: ti.template(), b: ti.i32, cell: float):
    """Boat b's anchor: the corner of the grid cell under its centre of mass,
    m; every map of boat b (whatever M) is centred on it."""
    return ti.floor(state[b, 0] / cell) * cell, ti.floor(state[b, 1] / cell) * cell


@ti.func
def build_maps(
    state: ti.template(),
    P: ti.template(),
    X: ti.template(),
    xn: ti.template(),
    wboat: ti.template(),
    wtime: ti.template(),
    bint: ti.template(),
    acc: ti.template(),
    tiles: ti.template(),
    lut: ti.template(),
    maps: ti.template(),
    meta: ti.template(),
    par: ti.template(),
    exact: ti.template(),
):
    """Rebuild every boat's map at its world's time."""
    nb = maps.shape[0]
    m = maps.shape[1]
    cell = par[wg.PAR_CELL]
    r = par[wg.PAR_R]
    c = par[wg.PAR_C]
    inv_tau = par[wg.PAR_INVTAU]
    active = par[wg.PAR_ACTIVE]
    nband = ti.cast(par[wg.PAR_BANDS], ti.i32)
    rr = r / cell
    inv_r2 = 1.0 / (r * r)
    cap = P.shape[1]
    # texel i's centre is the anchor + (i - cen) cell
    mh = m // 2
    cen = 0.5 * m - 0.5
    for b in range(nb):
        meta[b, 0] = (ti.floor(state[b, 0] / cell) - 0.5 * m) * cell
        meta[b, 1] = (ti.floor(state[b, 1] / cell) - 0.5 * m) * cell
        meta[b, 2] = cell
        meta[b, 3] = active
    # the live particles of each world, compacted in slot order (so the filters
    # scan only those): positions and damped amplitudes at the world's time. A
    # world of one boat keeps only the particles that reach its map (the
    # others add nothing to any of its texels)
    reach = (0.5 * m + 1.0) * cell + r
    for w in range(P.shape[0]):
        nlive = 0
        if active > 0.0:
            t = ti.cast(wtime[w], ti.f32)
            wb = wboat[w]
            cx = 0.0
            cy = 0.0
            if wb >= 0:
                cx, cy = _anchor(state, wb, cell)
            for s in range(cap):
                if P[w, s, wp.P_A] != 0.0:
                    x = wp.position(P, w, s, t, c)
                    if wb < 0 or (ti.abs(x[0] - cx) <= reach and ti.abs(x[1] - cy) <= reach):
                        X[w, nlive, 0] = x[0]
                        X[w, nlive, 1] = x[1]
                        X[w, nlive, 2] = wp.amplitude(P, w, s, t, inv_tau)
                        nlive += 1
        xn[w] = nlive
    for b, i, j in ti.ndrange(nb, m, m):
        for ch in ti.static(range(4)):
            maps[b, i, j, ch] = 0.0
    if ti.static(not exact):
        # each (boat, band of rows) is one thread that owns its texels: no
        # atomics, and every texel sums its particles in slot order
        bh = (m + nband - 1) // nband
        ti.loop_config(block_dim=1)
        for b, band in ti.ndrange(nb, nband):
            w = bint[b, wp.B_WORLD]
            r0 = band * bh
            r1 = ti.min(r0 + bh, m) - 1
            ax, ay = _anchor(state, b, cell)
            for s in range(xn[w]):
                a = X[w, s, 2]
                if a != 0.0:
                    # offsets from the boat's anchor texel, the same in every
                    # map of this grid (the hull windows' texels equal the full
                    # map's bit for bit); the texel set is decided by q < 1
                    # alone, the index ranges only bound it (one texel wider)
                    rx = X[w, s, 0] - ax
                    ry = X[w, s, 1] - ay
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
                                _tap(maps, lut, b, i, j, px, (j - cen) * cell - ry, a, inv_r2)
    else:
        halo = (acc.shape[1] - m) // 2
        mt = tiles.shape[1]
        for b, i, j in ti.ndrange(nb, acc.shape[1], acc.shape[2]):
            acc[b, i, j, 0] = 0
        for b, i, j in ti.ndrange(nb, mt, mt):
            tiles[b, i, j] = 0
        for b, s in ti.ndrange(nb, cap):
            w = bint[b, wp.B_WORLD]
            a = 0.0
            if s < xn[w]:
                a = X[w, s, 2]
            if a != 0.0:
                ax, ay = _anchor(state, b, cell)
                # split into the whole texels and the fraction from the anchor,
                # so the fraction is the same in every map of this grid
                bu = (X[w, s, 0] - ax) / cell + (cen - mh)
                bv = (X[w, s, 1] - ay) / cell + (cen - mh)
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
                            row = NQ + 1 + (di + halo) * n + (dj + halo)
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
    xn: ti.types.ndarray(dtype=ti.i32, ndim=1),
    wboat: ti.types.ndarray(dtype=ti.i32, ndim=1),
    wtime: ti.types.ndarray(ndim=1),
    bint: ti.types.ndarray(ndim=2),
    acc: ti.types.ndarray(dtype=ti.i64, ndim=4),
    tiles: ti.types.ndarray(dtype=ti.i32, ndim=3),
    lut: ti.types.ndarray(ndim=2),
    maps: ti.types.ndarray(ndim=4),
    meta: ti.types.ndarray(ndim=2),
    par: ti.types.ndarray(ndim=1),
    exact: ti.template(),
):
    """Rebuild every boat's map (``exact``: the windowed-convolution filter)."""
    build_maps(state, P, X, xn, wboat, wtime, bint, acc, tiles, lut, maps, meta, par, exact)
