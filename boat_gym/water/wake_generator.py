"""Wave-particle generator from the submerged hull (spec 5.3, thesis 4.3.2).

Per boat, each control step, from the submerged-triangle buffer (see
``docs/CONTRACTS.md``), all in one kernel (the loops below are its passes):

1. **Silhouette** on an S x S grid (``pyr[b, 0, i, j, :]``), orthographic from
   above, centred on the boat's centre of mass and **aligned to its heading**
   (the body x axis projected on the horizontal plane): local u along the
   heading, v to port. The grid is sized each step to the submerged footprint
   (half extents ``hx``, ``hy`` in m, plus a 2-texel margin for the boundary),
   so its texels are ``cell_u = 2 hx / (S - 4)`` by ``cell_v = 2 hy / (S - 4)``
   m: the whole resolution goes to the hull whatever its size. The buffer
   carries triangle centres and areas, not vertices, so a triangle covers the
   texels whose centres lie in a square of its projected area
   ``1.5^2 area |n_z|`` around its centre (and always its centre's texel: a
   mesh's centres are ~ sqrt(2 area) apart), then one closing pass fills
   1-texel gaps between covered texels; each texel keeps the smallest depth
   over the triangles that cover it.
2. **Wave effects** ``E_i = S_i (v_i . n_i) dt`` (m^3, eq. 4.21). Direct when
   ``n_z > 0`` and the triangle's depth is within ``depth_tol`` of its texel's
   top; indirect otherwise. Summed per texel of the triangle's centre.
3. **Boundary**: texels outside the silhouette with an inside 8-neighbour;
   direction = normalised sum of the unit vectors (in metres) from the inside
   neighbours.
4. **Pyramid** (log2 S levels, ``pyr[b, 1]`` packs levels 1..L): down, each
   2 x 2 block sums the indirect effects E, the boundary texels NB, the
   directions, and counts its children that hold boundary (N). Up, a block
   with boundary keeps its own E and receives an equal share (1/N of its
   parent's) of the parent's volume that fell in children without boundary:
   ``U(p) = E(p) + (U(q) - sum_{c of q, NB > 0} E(c)) / N(q)``, so the total
   indirect volume reaches the boundary exactly, as locally as possible.
   Directions are smoothed: ``s(p) = (mean dir of p + s(q)) / 2``.
5. **Emission** (deterministic: serial per boat): a texel with a direct effect
   gives a circular particle (dispersion 2 pi) at its centre; a boundary
   texel with distributed volume U gives a particle in its smoothed
   direction with dispersion = the mean angle to its boundary neighbours'
   directions, birth point at the texel centre and origin ``l0 = w0 / phi``
   behind it (w0 = mean distance to those neighbours, the front width it
   stands for). Amplitude from volume, ``a = E / (VOLUME_FACTOR r^2)``;
   particles with ``|a| < a_min`` are not emitted.
"""

import math

import taichi as ti

from boat_gym.layout import Layout
from boat_gym.spread import spread
from boat_gym.water import wake_particles as wp

__all__ = ["NC", "generate", "step_passes", "step_kernel"]

#: channels of the silhouette pyramid ``pyr[b, level, i, j, :]``
CH = Layout(
    "silhouette pyramid channels",
    (
        ("E", 1, "indirect wave effect summed over the texel, m^3"),
        ("N", 1, "children holding boundary"),
        ("NB", 1, "boundary texels"),
        ("DX", 1, "summed boundary direction x"),
        ("DY", 1, "summed boundary direction y"),
        ("U", 1, "distributed volume, m^3 (level 0 first: inside flag)"),
        ("SX", 1, "smoothed direction x"),
        ("SY", 1, "smoothed direction y"),
        ("DEPTH", 1, "smallest depth over the covering triangles, m"),
        ("DIRECT", 1, "direct wave effect, m^3"),
        ("COV", 1, "1 when a triangle covers the texel"),
    ),
)
NC = CH.size
#: frame of each boat's silhouette ``bfl[b, :]``
FRAME = Layout(
    "silhouette frame",
    (
        ("CX", 1, "centre x, world, m"),
        ("CY", 1, "centre y, world, m"),
        ("COS", 1, "cosine of the heading"),
        ("SIN", 1, "sine of the heading"),
        ("HX", 1, "half extent along the heading, m"),
        ("HY", 1, "half extent to port, m"),
        ("CELLU", 1, "texel along the heading, m"),
        ("CELLV", 1, "texel to port, m"),
    ),
)
NF = FRAME.size
#: the wake's float parameters ``par[:]`` (filled once by the Wake)
PAR = Layout(
    "wake parameters",
    (
        ("R", 1, "particle radius r, m"),
        ("C", 1, "particle speed c, m/s"),
        ("AMIN", 1, "smallest amplitude emitted or kept, m"),
        ("INVTAU", 1, "1 / damping time, 1/s (0: no damping)"),
        ("DEPTHTOL", 1, "depth tolerance of a direct effect, m"),
        ("SPLITCAP", 1, "split children kept per step"),
        ("EMIT0", 1, "emission slots per boat and step"),
        ("EMAX", 1, "largest emission per boat and step"),
        ("CELL", 1, "wake map texel, m"),
        ("ACTIVE", 1, "1 when the wake is on"),
        ("KEEPWEAK", 1, "1: keep split children below the minimum amplitude"),
        ("THREADS", 1, "threads of the scattered footprint filter"),
        ("BINSPLIT", 1, "footprint filter's particle bins per texel side (1 or 2)"),
        ("REACH", 1, "least reach (per axis) of a one-boat world's compacted particles, m"),
    ),
    size=16,
)
NPAR = PAR.size

#: half side of a triangle's silhouette footprint per sqrt(projected area):
#: 0.75 (a square 1.5 x the side of its projected area) closes the gaps
#: between the centres of a triangle mesh (spaced ~ sqrt(2 area))
FOOTPRINT = 0.75


@ti.func
def _level_index(k: ti.i32, i: ti.i32, s: ti.i32) -> ti.math.ivec2:
    """(plane, row) of row i of pyramid level k (grid size s at level 0)."""
    plane = 0
    row = i
    if k > 0:
        plane = 1
        row = s - 2 * (s >> k) + i
    return ti.math.ivec2(plane, row)


@ti.func
def _to_world(bfl: ti.template(), b: ti.i32, i: ti.i32, j: ti.i32, s: ti.i32) -> ti.math.vec2:
    """World (x, y) of the centre of silhouette texel (i, j) of boat b."""
    lu = (i + 0.5 - 0.5 * s) * bfl[b, FRAME.CELLU]
    lv = (j + 0.5 - 0.5 * s) * bfl[b, FRAME.CELLV]
    cs = bfl[b, FRAME.COS]
    sn = bfl[b, FRAME.SIN]
    return ti.math.vec2(bfl[b, FRAME.CX] + cs * lu - sn * lv, bfl[b, FRAME.CY] + sn * lu + cs * lv)


@ti.func
def _local(bfl: ti.template(), b: ti.i32, x: float, y: float) -> ti.math.vec2:
    dx = x - bfl[b, FRAME.CX]
    dy = y - bfl[b, FRAME.CY]
    cs = bfl[b, FRAME.COS]
    sn = bfl[b, FRAME.SIN]
    return ti.math.vec2(cs * dx + sn * dy, -sn * dx + cs * dy)


@ti.func
def generate(
    state: ti.template(),
    sub: ti.template(),
    nsub: ti.template(),
    pyr: ti.template(),
    bfl: ti.template(),
    stage: ti.template(),
    bint: ti.template(),
    wtime: ti.template(),
    par: ti.template(),
    dt: float,
    levels: ti.template(),
    serial: ti.template(),
):
    """All generator passes (silhouette .. emission) for every boat
    (``serial``: every pass on the calling thread)."""
    nb = pyr.shape[0]
    s = pyr.shape[2]
    r = par[PAR.R]
    c = par[PAR.C]
    a_min = par[PAR.AMIN]
    inv_tau = par[PAR.INVTAU]
    vol = wp.VOLUME_FACTOR * r * r
    emit0 = ti.cast(par[PAR.EMIT0], ti.i32)
    emax = ti.cast(par[PAR.EMAX], ti.i32)
    # --- clear level 0
    ti.loop_config(serialize=serial)
    for b, i, j in ti.ndrange(nb, s, s):
        for ch in ti.static(range(NC)):
            pyr[b, 0, i, j, ch] = 0.0
        pyr[b, 0, i, j, CH.DEPTH] = wp.T_INF
    # --- frame, silhouette and wave effects (serial per boat: deterministic sums)
    ti.loop_config(serialize=serial)
    for b, rep in ti.ndrange(nb, spread(nb, serial)):
        if rep != 0:
            continue  # the padding (boat_gym.spread)
        qw = state[b, 3]
        qx = state[b, 4]
        qy = state[b, 5]
        qz = state[b, 6]
        ex = ti.math.vec2(1.0 - 2.0 * (qy * qy + qz * qz), 2.0 * (qx * qy + qw * qz))
        nrm = ex.norm()
        cs = 1.0
        sn = 0.0
        if nrm > 1e-6:
            cs = ex[0] / nrm
            sn = ex[1] / nrm
        bfl[b, FRAME.CX] = state[b, 0]
        bfl[b, FRAME.CY] = state[b, 1]
        bfl[b, FRAME.COS] = cs
        bfl[b, FRAME.SIN] = sn
        n = nsub[b]
        hx = 0.0
        hy = 0.0
        for k in range(n):
            loc = _local(bfl, b, sub[b, k, 0], sub[b, k, 1])
            hf = FOOTPRINT * ti.sqrt(sub[b, k, 6] * ti.abs(sub[b, k, 5]))
            hx = ti.max(hx, ti.abs(loc[0]) + hf)
            hy = ti.max(hy, ti.abs(loc[1]) + hf)
        cu = ti.max(2.0 * hx / (s - 4), 1e-3)
        cv = ti.max(2.0 * hy / (s - 4), 1e-3)
        bfl[b, FRAME.HX] = hx
        bfl[b, FRAME.HY] = hy
        bfl[b, FRAME.CELLU] = cu
        bfl[b, FRAME.CELLV] = cv
        for k in range(n):
            loc = _local(bfl, b, sub[b, k, 0], sub[b, k, 1])
            hf = FOOTPRINT * ti.sqrt(sub[b, k, 6] * ti.abs(sub[b, k, 5]))
            fu = loc[0] / cu + 0.5 * s
            fv = loc[1] / cv + 0.5 * s
            ic = ti.min(ti.max(ti.cast(ti.floor(fu), ti.i32), 0), s - 1)
            jc = ti.min(ti.max(ti.cast(ti.floor(fv), ti.i32), 0), s - 1)
            i0 = ti.max(ti.min(ti.cast(ti.ceil(fu - hf / cu - 0.5), ti.i32), ic), 0)
            i1 = ti.min(ti.max(ti.cast(ti.floor(fu + hf / cu - 0.5), ti.i32), ic), s - 1)
            j0 = ti.max(ti.min(ti.cast(ti.ceil(fv - hf / cv - 0.5), ti.i32), jc), 0)
            j1 = ti.min(ti.max(ti.cast(ti.floor(fv + hf / cv - 0.5), ti.i32), jc), s - 1)
            dep = sub[b, k, 10]
            for i in range(i0, i1 + 1):
                for j in range(j0, j1 + 1):
                    pyr[b, 0, i, j, CH.DEPTH] = ti.min(pyr[b, 0, i, j, CH.DEPTH], dep)
                    pyr[b, 0, i, j, CH.COV] = 1.0
        # the volume the hull sweeps through the water: the triangles'
        # velocities less the world's surface current (U, 0)
        wb = bint[b, wp.BINT.WORLD]
        ux = ti.cast(wtime[wb, 1], ti.f32)
        uy = ti.cast(wtime[wb, 2], ti.f32)
        for k in range(n):
            loc = _local(bfl, b, sub[b, k, 0], sub[b, k, 1])
            ic = ti.min(ti.max(ti.cast(ti.floor(loc[0] / cu + 0.5 * s), ti.i32), 0), s - 1)
            jc = ti.min(ti.max(ti.cast(ti.floor(loc[1] / cv + 0.5 * s), ti.i32), 0), s - 1)
            vn = sub[b, k, 3] * (sub[b, k, 7] - ux) + sub[b, k, 4] * (sub[b, k, 8] - uy)
            vn += sub[b, k, 5] * sub[b, k, 9]
            e = sub[b, k, 6] * vn * dt
            top = pyr[b, 0, ic, jc, CH.DEPTH]
            if sub[b, k, 5] > 0.0 and sub[b, k, 10] <= top + par[PAR.DEPTHTOL]:
                pyr[b, 0, ic, jc, CH.DIRECT] += e
            else:
                pyr[b, 0, ic, jc, CH.E] += e
    # --- closing: a gap texel between two covered opposite neighbours is inside
    ti.loop_config(serialize=serial)
    for b, i, j in ti.ndrange(nb, s, s):
        inside = pyr[b, 0, i, j, CH.COV]
        if inside == 0.0 and 0 < i < s - 1 and 0 < j < s - 1:
            for di, dj in ti.static(((1, 0), (0, 1), (1, 1), (1, -1))):
                if (
                    pyr[b, 0, i + di, j + dj, CH.COV] > 0.0
                    and pyr[b, 0, i - di, j - dj, CH.COV] > 0.0
                ):
                    inside = 1.0
        pyr[b, 0, i, j, CH.U] = inside
    # --- boundary and its directions
    ti.loop_config(serialize=serial)
    for b, i, j in ti.ndrange(nb, s, s):
        if pyr[b, 0, i, j, CH.U] == 0.0:
            d = ti.math.vec2(0.0)
            inside = 0
            for di, dj in ti.static(ti.ndrange((-1, 2), (-1, 2))):
                if ti.static(di != 0 or dj != 0):
                    ii = i + di
                    jj = j + dj
                    if 0 <= ii < s and 0 <= jj < s:
                        if pyr[b, 0, ii, jj, CH.U] > 0.0:
                            inside += 1
                            v = ti.math.vec2(-di * bfl[b, FRAME.CELLU], -dj * bfl[b, FRAME.CELLV])
                            d += v.normalized()
            if inside > 0:
                if d.norm() > 1e-9:
                    d = d.normalized()
                pyr[b, 0, i, j, CH.N] = 1.0
                pyr[b, 0, i, j, CH.NB] = 1.0
                pyr[b, 0, i, j, CH.DX] = d[0]
                pyr[b, 0, i, j, CH.DY] = d[1]
    # --- pyramid down: level k from level k - 1
    for k in ti.static(range(1, levels + 1)):
        ti.loop_config(serialize=serial)
        for b, i, j in ti.ndrange(nb, s >> k, s >> k):
            e = 0.0
            nbd = 0.0
            cnt = 0.0
            dsum = ti.math.vec2(0.0)
            for a, bb in ti.static(ti.ndrange(2, 2)):
                src = _level_index(k - 1, 2 * i + a, s)
                cj = 2 * j + bb
                e += pyr[b, src[0], src[1], cj, CH.E]
                nbc = pyr[b, src[0], src[1], cj, CH.NB]
                nbd += nbc
                if nbc > 0.0:
                    cnt += 1.0
                dsum += ti.math.vec2(
                    pyr[b, src[0], src[1], cj, CH.DX], pyr[b, src[0], src[1], cj, CH.DY]
                )
            dst = _level_index(k, i, s)
            pyr[b, dst[0], dst[1], j, CH.E] = e
            pyr[b, dst[0], dst[1], j, CH.N] = cnt
            pyr[b, dst[0], dst[1], j, CH.NB] = nbd
            pyr[b, dst[0], dst[1], j, CH.DX] = dsum[0]
            pyr[b, dst[0], dst[1], j, CH.DY] = dsum[1]
    # --- pyramid up: the top keeps its total, then level k from level k + 1
    ti.loop_config(serialize=serial)
    for b in range(nb):
        top = _level_index(levels, 0, s)
        nbt = pyr[b, top[0], top[1], 0, CH.NB]
        pyr[b, top[0], top[1], 0, CH.U] = pyr[b, top[0], top[1], 0, CH.E]
        sx = 0.0
        sy = 0.0
        if nbt > 0.0:
            sx = pyr[b, top[0], top[1], 0, CH.DX] / nbt
            sy = pyr[b, top[0], top[1], 0, CH.DY] / nbt
        pyr[b, top[0], top[1], 0, CH.SX] = sx
        pyr[b, top[0], top[1], 0, CH.SY] = sy
    for kk in ti.static(range(levels)):
        k = levels - 1 - kk
        ti.loop_config(serialize=serial)
        for b, i, j in ti.ndrange(nb, s >> k, s >> k):
            me = _level_index(k, i, s)
            nbp = pyr[b, me[0], me[1], j, CH.NB]
            u = 0.0
            sx = 0.0
            sy = 0.0
            if nbp > 0.0:
                par_i = i // 2
                par_j = j // 2
                q = _level_index(k + 1, par_i, s)
                kept = 0.0
                for a, bb in ti.static(ti.ndrange(2, 2)):
                    sib = _level_index(k, 2 * par_i + a, s)
                    if pyr[b, sib[0], sib[1], 2 * par_j + bb, CH.NB] > 0.0:
                        kept += pyr[b, sib[0], sib[1], 2 * par_j + bb, CH.E]
                orphan = pyr[b, q[0], q[1], par_j, CH.U] - kept
                u = pyr[b, me[0], me[1], j, CH.E] + orphan / pyr[b, q[0], q[1], par_j, CH.N]
                sx = 0.5 * (pyr[b, me[0], me[1], j, CH.DX] / nbp + pyr[b, q[0], q[1], par_j, CH.SX])
                sy = 0.5 * (pyr[b, me[0], me[1], j, CH.DY] / nbp + pyr[b, q[0], q[1], par_j, CH.SY])
            pyr[b, me[0], me[1], j, CH.U] = u
            pyr[b, me[0], me[1], j, CH.SX] = sx
            pyr[b, me[0], me[1], j, CH.SY] = sy
    # --- final (smoothed, unit) boundary directions, local frame
    ti.loop_config(serialize=serial)
    for b, i, j in ti.ndrange(nb, s, s):
        if pyr[b, 0, i, j, CH.NB] > 0.0:
            sm = ti.math.vec2(pyr[b, 0, i, j, CH.SX], pyr[b, 0, i, j, CH.SY])
            if sm.norm() > 1e-6:
                sm = sm.normalized()
                pyr[b, 0, i, j, CH.DX] = sm[0]
                pyr[b, 0, i, j, CH.DY] = sm[1]
    # --- emission (serial per boat: deterministic order and count)
    ti.loop_config(serialize=serial)
    for b, rep in ti.ndrange(nb, spread(nb, serial)):
        if rep != 0:
            continue  # the padding (boat_gym.spread)
        w = bint[b, wp.BINT.WORLD]
        t = ti.cast(wtime[w, 0], ti.f32)
        # origins are stored in the water's frame (wave_particles): less U t
        drift = ti.math.vec2(ti.cast(wtime[w, 1], ti.f32), ti.cast(wtime[w, 2], ti.f32)) * t
        base = emit0 + bint[b, wp.BINT.RANK] * emax
        cnt = 0
        cs = bfl[b, FRAME.COS]
        sn = bfl[b, FRAME.SIN]
        for i, j in ti.ndrange(s, s):
            ed = pyr[b, 0, i, j, CH.DIRECT]
            if ed != 0.0:
                a = ed / vol
                if ti.abs(a) >= a_min:
                    x = _to_world(bfl, b, i, j, s)
                    wp.write_particle(
                        stage,
                        w,
                        base + cnt,
                        x - drift,
                        ti.math.vec2(1.0, 0.0),
                        0.0,
                        t,
                        a,
                        2.0 * math.pi,
                        r,
                        c,
                        a_min,
                        inv_tau,
                    )
                    cnt += 1
            eu = pyr[b, 0, i, j, CH.U]
            if pyr[b, 0, i, j, CH.NB] > 0.0 and eu != 0.0:
                a = eu / vol
                if ti.abs(a) >= a_min:
                    dl = ti.math.vec2(pyr[b, 0, i, j, CH.DX], pyr[b, 0, i, j, CH.DY])
                    ang = 0.0
                    dist = 0.0
                    nn = 0
                    for di, dj in ti.static(ti.ndrange((-1, 2), (-1, 2))):
                        if ti.static(di != 0 or dj != 0):
                            ii = i + di
                            jj = j + dj
                            if 0 <= ii < s and 0 <= jj < s:
                                if pyr[b, 0, ii, jj, CH.NB] > 0.0:
                                    dn = ti.math.vec2(
                                        pyr[b, 0, ii, jj, CH.DX], pyr[b, 0, ii, jj, CH.DY]
                                    )
                                    ang += ti.acos(ti.min(ti.max(dl.dot(dn), -1.0), 1.0))
                                    dist += ti.math.vec2(
                                        di * bfl[b, FRAME.CELLU], dj * bfl[b, FRAME.CELLV]
                                    ).norm()
                                    nn += 1
                    phi = 0.5 * math.pi
                    w0 = 0.5 * (bfl[b, FRAME.CELLU] + bfl[b, FRAME.CELLV])
                    if nn > 0:
                        phi = ang / nn
                        w0 = dist / nn
                    phi = ti.min(ti.max(phi, wp.MIN_DISPERSION), math.pi)
                    l0 = w0 / phi
                    dw = ti.math.vec2(cs * dl[0] - sn * dl[1], sn * dl[0] + cs * dl[1])
                    x = _to_world(bfl, b, i, j, s)
                    xo = x - l0 * dw - drift
                    wp.write_particle(
                        stage, w, base + cnt, xo, dw, l0, t, a, phi, r, c, a_min, inv_tau
                    )
                    cnt += 1
        bint[b, wp.BINT.NEMIT] = cnt


@ti.func
def step_passes(
    state: ti.template(),
    sub: ti.template(),
    nsub: ti.template(),
    P: ti.template(),
    tev: ti.template(),
    stage: ti.template(),
    pyr: ti.template(),
    bfl: ti.template(),
    bint: ti.template(),
    wint: ti.template(),
    wtime: ti.template(),
    par: ti.template(),
    dt: ti.f64,
    advance: ti.i32,
    levels: ti.template(),
    serial: ti.template(),
):
    """One wake step for every world and boat: advance the world times (when
    ``advance``), split / cull, generate, commit (levels = log2 S; ``serial``:
    every pass on the calling thread, for small batches on the CPU)."""
    ti.loop_config(serialize=serial)
    for w in range(wtime.shape[0]):
        if advance != 0:
            wtime[w, 0] += dt
    wp.split_passes(
        P,
        tev,
        stage,
        wint,
        wtime,
        ti.cast(par[PAR.SPLITCAP], ti.i32),
        par[PAR.R],
        par[PAR.C],
        par[PAR.AMIN],
        par[PAR.INVTAU],
        ti.cast(par[PAR.KEEPWEAK], ti.i32),
        serial,
    )
    generate(
        state, sub, nsub, pyr, bfl, stage, bint, wtime, par, ti.cast(dt, ti.f32), levels, serial
    )
    wp.commit(
        P,
        tev,
        stage,
        wint,
        bint,
        ti.cast(par[PAR.EMIT0], ti.i32),
        ti.cast(par[PAR.EMAX], ti.i32),
        serial,
    )


@ti.kernel
def step_kernel(
    state: ti.types.ndarray(ndim=2),
    sub: ti.types.ndarray(ndim=3),
    nsub: ti.types.ndarray(ndim=1),
    P: ti.types.ndarray(ndim=3),
    tev: ti.types.ndarray(ndim=2),
    stage: ti.types.ndarray(ndim=3),
    pyr: ti.types.ndarray(ndim=5),
    bfl: ti.types.ndarray(ndim=2),
    bint: ti.types.ndarray(ndim=2),
    wint: ti.types.ndarray(ndim=2),
    wtime: ti.types.ndarray(ndim=2),
    par: ti.types.ndarray(ndim=1),
    dt: ti.f64,
    advance: ti.i32,
    levels: ti.template(),
    serial: ti.template(),
):
    """:func:`step_passes` alone (the particles, no maps)."""
    step_passes(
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
        serial,
    )
