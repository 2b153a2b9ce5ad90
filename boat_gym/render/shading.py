"""Taichi functions of the renderer (sampling, shading, markers, rasterising)
and the layout of its ``scene`` array; the kernel is in
:mod:`boat_gym.render.kernels`."""

import taichi as ti

from boat_gym.water.surface import wake_sample

vec3 = ti.math.vec3
vec4 = ti.math.vec4

# scene header offsets (floats)
S_EYE, S_FWD, S_RIGHT, S_UP = 0, 3, 6, 9
S_TANX, S_TANY, S_NEAR, S_FAR = 12, 13, 14, 15
S_SUN = 16  # unit vector towards the sun (3)
S_PIXANG = 19  # rad per pixel (vertical)
S_ZENITH, S_HORIZON, S_SUNCOL = 20, 23, 26
S_DEEP, S_SCATTER, S_FOAMCOL = 29, 32, 35
S_F0, S_FOG, S_SPECPOW, S_SPEC = 38, 39, 40, 41
S_FOAM0, S_FOAM1, S_ABSORB, S_AMBIENT = 42, 43, 44, 45
S_CREST = 47
S_STATION = 48  # x, y, radius
S_LINEW, S_POLER, S_POLEH, S_BUOYR = 51, 52, 53, 54
S_PATHCOL, S_STATIONCOL = 55, 58
S_WPACTIVE, S_WPPENDING, S_WPDONE = 61, 64, 67
S_UWTINT, S_FOAMFREQ = 70, 73
HEADER = 80
POSE_STRIDE = 11  # position (3), quaternion (4), boat index, hull tint (3)
WP_STRIDE = 8

ZCLEAR = 0x7FFFFFFFFFFFFFFF
INF = 1e30


@ti.func
def _v3(s: ti.template(), o: ti.template()) -> vec3:
    return vec3(s[o], s[o + 1], s[o + 2])


@ti.func
def _amb(amb: ti.template(), w: ti.i32, n: ti.i32, u: float, v: float) -> vec4:
    """Bilinear, periodic sample of the ambient channels at grid coords (u, v)."""
    fu = ti.floor(u)
    fv = ti.floor(v)
    au = u - fu
    av = v - fv
    i0 = ti.raw_mod(ti.cast(fu, ti.i32), n)
    j0 = ti.raw_mod(ti.cast(fv, ti.i32), n)
    if i0 < 0:
        i0 += n
    if j0 < 0:
        j0 += n
    i1 = i0 + 1
    j1 = j0 + 1
    if i1 == n:
        i1 = 0
    if j1 == n:
        j1 = 0
    s00 = vec4(amb[w, i0, j0, 0], amb[w, i0, j0, 1], amb[w, i0, j0, 2], amb[w, i0, j0, 3])
    s10 = vec4(amb[w, i1, j0, 0], amb[w, i1, j0, 1], amb[w, i1, j0, 2], amb[w, i1, j0, 3])
    s01 = vec4(amb[w, i0, j1, 0], amb[w, i0, j1, 1], amb[w, i0, j1, 2], amb[w, i0, j1, 3])
    s11 = vec4(amb[w, i1, j1, 0], amb[w, i1, j1, 1], amb[w, i1, j1, 2], amb[w, i1, j1, 3])
    return (s00 * (1.0 - au) + s10 * au) * (1.0 - av) + (s01 * (1.0 - au) + s11 * au) * av


@ti.func
def _wake(
    wake: ti.template(), wmeta: ti.template(), scene: ti.template(), nb: ti.i32, x: float, y: float
) -> vec3:
    """(dz, dx, dy) of the first visible boat's wake map that covers (x, y)."""
    r = vec3(0.0)
    for k in range(nb):
        b = ti.cast(scene[HEADER + k * POSE_STRIDE + 7], ti.i32)
        s = wake_sample(wake, wmeta, b, x, y)
        if s[3] > 0.0:
            r = vec3(s[0], s[1], s[2])
            break
    return r


@ti.func
def _surf(
    amb: ti.template(),
    w: ti.i32,
    n: ti.i32,
    scale: float,
    calm: ti.i32,
    wake: ti.template(),
    wmeta: ti.template(),
    scene: ti.template(),
    nb: ti.i32,
    x: float,
    y: float,
) -> vec4:
    """Total surface at the *undisplaced* point (x, y): (h, Dx, Dy, wake dz)."""
    r = vec4(0.0)
    if calm == 0:
        a = _amb(amb, w, n, x * scale, y * scale)
        r = vec4(a[0], a[2], a[3], 0.0)
    if nb > 0:
        wk = _wake(wake, wmeta, scene, nb, x, y)
        r += vec4(wk[0], wk[1], wk[2], wk[0])
    return r


@ti.func
def _hash(ix: ti.i32, iy: ti.i32) -> float:
    h = ti.cast(ix, ti.u32) * ti.u32(73856093) ^ ti.cast(iy, ti.u32) * ti.u32(19349663)
    h ^= h >> 13
    h *= ti.u32(0x5BD1E995)
    h ^= h >> 15
    return ti.cast(h & ti.u32(0xFFFF), ti.f32) / 65535.0


@ti.func
def _noise(x: float, y: float) -> float:
    """Value noise in [0, 1] with unit lattice spacing."""
    fx = ti.floor(x)
    fy = ti.floor(y)
    ix = ti.cast(fx, ti.i32)
    iy = ti.cast(fy, ti.i32)
    ax = x - fx
    ay = y - fy
    ax = ax * ax * (3.0 - 2.0 * ax)
    ay = ay * ay * (3.0 - 2.0 * ay)
    a = _hash(ix, iy) * (1.0 - ax) + _hash(ix + 1, iy) * ax
    b = _hash(ix, iy + 1) * (1.0 - ax) + _hash(ix + 1, iy + 1) * ax
    return a * (1.0 - ay) + b * ay


@ti.func
def _sky(scene: ti.template(), d: vec3) -> vec3:
    z = ti.max(d.z, 0.0)
    g = 1.0 - (1.0 - z) ** 3
    c = _v3(scene, S_HORIZON) * (1.0 - g) + _v3(scene, S_ZENITH) * g
    cs = ti.max(d.dot(_v3(scene, S_SUN)), 0.0)
    c2 = cs * cs
    c4 = c2 * c2
    glow = c4 * c4 * 0.12
    if cs > 0.985:
        glow += ti.exp(900.0 * (cs - 1.0)) * 3.0
    return c + _v3(scene, S_SUNCOL) * glow


@ti.func
def _seg_dist(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    ux = bx - ax
    uy = by - ay
    ll = ux * ux + uy * uy
    s = 0.0
    if ll > 0.0:
        s = ti.min(ti.max(((px - ax) * ux + (py - ay) * uy) / ll, 0.0), 1.0)
    dx = px - ax - s * ux
    dy = py - ay - s * uy
    return ti.sqrt(dx * dx + dy * dy)


@ti.func
def _markers(
    scene: ti.template(),
    wp0: ti.i32,
    nwp: ti.i32,
    e: vec3,
    d: vec3,
    pixang: float,
    px: float,
    py: float,
) -> vec4:
    """Nearest waypoint buoy / pole hit along the ray: (t, r, g, b) (t = INF: none)."""
    best = vec4(INF, 0.0, 0.0, 0.0)
    sun = _v3(scene, S_SUN)
    amb_l = scene[S_AMBIENT]
    for k in range(nwp):
        o = wp0 + WP_STRIDE * k
        if px < scene[o + 4] or px > scene[o + 5] or py < scene[o + 6] or py > scene[o + 7]:
            continue
        c = vec3(scene[o], scene[o + 1], scene[o + 2])
        st = ti.cast(scene[o + 3], ti.i32)
        dist = (c - e).norm()
        grow = dist * pixang * 0.8  # keep markers at least ~1.5 px wide
        rb = ti.max(scene[S_BUOYR], grow)
        rp = ti.max(scene[S_POLER], grow)
        top = c.z + scene[S_POLEH]
        alb = _v3(scene, S_WPPENDING)
        if st == 1:
            alb = _v3(scene, S_WPACTIVE)
        elif st == 2:
            alb = _v3(scene, S_WPDONE)
        t_hit = INF
        nrm = vec3(0.0, 0.0, 1.0)
        # buoy: a sphere at the waypoint
        oc = e - c
        b = oc.dot(d)
        cc = oc.dot(oc) - rb * rb
        disc = b * b - cc
        if disc > 0.0:
            t = -b - ti.sqrt(disc)
            if t > 0.0:
                t_hit = t
                nrm = (e + t * d - c) / rb
        # pole: a vertical cylinder from the buoy to c.z + pole height, with a cap
        a2 = d.x * d.x + d.y * d.y
        if a2 > 1e-12:
            bq = oc.x * d.x + oc.y * d.y
            cq = oc.x * oc.x + oc.y * oc.y - rp * rp
            dq = bq * bq - a2 * cq
            if dq > 0.0:
                t = (-bq - ti.sqrt(dq)) / a2
                z = e.z + t * d.z
                if t > 0.0 and t < t_hit and z > c.z and z < top:
                    t_hit = t
                    nrm = vec3(oc.x + t * d.x, oc.y + t * d.y, 0.0) / rp
        if ti.abs(d.z) > 1e-9:
            t = (top - e.z) / d.z
            if t > 0.0 and t < t_hit:
                hx = e.x + t * d.x - c.x
                hy = e.y + t * d.y - c.y
                if hx * hx + hy * hy < rp * rp:
                    t_hit = t
                    nrm = vec3(0.0, 0.0, 1.0)
        if t_hit < best[0]:
            lam = amb_l + (1.0 - amb_l) * ti.max(nrm.dot(sun), 0.0)
            best = vec4(t_hit, alb[0] * lam, alb[1] * lam, alb[2] * lam)
    return best


@ti.func
def _raster(
    zbuf: ti.template(),
    layer: ti.i32,
    ww: ti.i32,
    hh: ti.i32,
    x0: float,
    y0: float,
    z0: float,
    x1: float,
    y1: float,
    z1: float,
    x2: float,
    y2: float,
    z2: float,
    tid: ti.i32,
):
    """Depth-test one screen-space triangle into ``zbuf[layer]`` (pixel centres,
    perspective-correct depth, 64-bit key = depth bits << 32 | tid)."""
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    if ti.abs(area) > 1e-12:
        ia = 1.0 / area
        i_lo = ti.max(ti.cast(ti.ceil(ti.min(x0, x1, x2) - 0.5), ti.i32), 0)
        i_hi = ti.min(ti.cast(ti.floor(ti.max(x0, x1, x2) - 0.5), ti.i32), ww - 1)
        j_lo = ti.max(ti.cast(ti.ceil(ti.min(y0, y1, y2) - 0.5), ti.i32), 0)
        j_hi = ti.min(ti.cast(ti.floor(ti.max(y0, y1, y2) - 0.5), ti.i32), hh - 1)
        for j in range(j_lo, j_hi + 1):
            py = j + 0.5
            for i in range(i_lo, i_hi + 1):
                px = i + 0.5
                b0 = ((x1 - px) * (y2 - py) - (x2 - px) * (y1 - py)) * ia
                b1 = ((x2 - px) * (y0 - py) - (x0 - px) * (y2 - py)) * ia
                b2 = 1.0 - b0 - b1
                if b0 >= 0.0 and b1 >= 0.0 and b2 >= 0.0:
                    zc = 1.0 / (b0 / z0 + b1 / z1 + b2 / z2)
                    bits = ti.bit_cast(ti.cast(zc, ti.f32), ti.i32)
                    key = (ti.cast(bits, ti.i64) << 32) | ti.cast(tid, ti.i64)
                    ti.atomic_min(zbuf[layer, j, i], key)


@ti.func
def _bary(
    px: float, py: float, x0: float, y0: float, x1: float, y1: float, x2: float, y2: float
) -> vec3:
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    r = vec3(1.0 / 3.0)
    if ti.abs(area) > 1e-12:
        ia = 1.0 / area
        b0 = ((x1 - px) * (y2 - py) - (x2 - px) * (y1 - py)) * ia
        b1 = ((x2 - px) * (y0 - py) - (x0 - px) * (y2 - py)) * ia
        r = vec3(b0, b1, 1.0 - b0 - b1)
    return r
