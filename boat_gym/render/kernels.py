"""The renderer's Taichi kernel: one launch per batch of frames (one frame
per followed boat, each with its own camera; every pass is parallel over
frames x items), four passes in three loops (passes 1 and 2 are
independent and share one: each loop is one dispatch of the thread pool).

1. the foam window
   (:mod:`boat_gym.render.foam`): its texels hold foam / K, K the window's
   accumulated decay (so every texel decays over the frame's ``fdt`` with
   K alone); within the frame's growth rectangle (the visible boats' wake
   maps and prop-wash reach) foam grows where the wake is strong and in the
   prop wash of a boat whose throttle is on;
2. the water as a *projected grid* (Johanson 2004): a grid of screen-space
   rays (every ``gstep`` px, with a margin around the screen, three margins
   below it) meets the plane z = 0 at undisplaced points q; the surface
   (ambient + wake, Catmull-Rom) is sampled at q with no inversion needed,
   the displaced point ``(q + D(q), h(q))`` is projected back (the normals
   come from the grid neighbours' displaced points, in pass 3, so the normal
   filter follows the pixel footprint; the wake's relief exaggerated); the
   whitecap cover from the Jacobian of the ambient displacement (over one
   texel from the surface sample's own Catmull-Rom taps where the pixel
   footprint is within a texel, else differenced over the footprint),
   interpolated by the pixels with the foam window's strength at the
   displaced point (sampled in pass 3); a ray that ends ``far`` m out (the
   sky's rows, the horizon's ring) is not sampled;
3. one parallel loop over the grid's vertices (each one's normal from its
   neighbours' displaced points and its foam, then its cell rasterised), the hull
   triangles and the marker rows (independent work, one dispatch of the
   thread pool): the water grid and every visible boat's hull triangles are
   rasterised into two depth buffers (per-triangle bounding box over pixel
   centres, ``atomic_min`` on a 64-bit key = (f32 view depth bits << 32) |
   triangle id); each hull triangle gets its albedo (class and boat colour)
   and normal; every pixel of a waypoint marker's screen box casts its ray at the
   analytic buoy and pole and depth-tests the hit into the hulls' buffer
   (id after the triangles'), so the per-pixel pass reads one nearest
   object and tests no marker itself;
4. per pixel: compose water (Schlick
   Fresnel sky reflection, depth tint, Beckmann sun glitter, foam and
   whitecaps, path and station overlays; a submerged hull shows through
   tinted), hulls (lit per pixel, wet band and waterline against the water
   beside them), markers, sky and fog, tone-mapped into the uint8 image, and
   reset the depth buffers. Pixels the grid leaves uncovered below the
   horizon are shaded as the plane z = 0. The water's colour (reflection,
   tint, glitter, foam) of an odd pixel of a run whose left and right
   neighbours are also water in front of nothing is the mean of theirs (it
   varies over the grid's cells, several pixels wide); its overlays, fog and
   tone map are its own.

``fast`` (``RenderConfig.shading == "fast"``, the pixel-observation mode;
a compile-time switch): bilinear map samples, the water lit at the grid's
vertices (reflection, tint, glitter) and interpolated per pixel, the
whitecap cover from the grid's own Jacobian (displaced over undisplaced
cell area) and foam without its texture, sampled at the grid's vertices
and interpolated.

Everything a frame needs besides the maps travels in its row of the float
``scene`` array (frames x L; layout: :data:`~boat_gym.render.shading.SCENE` of
:mod:`boat_gym.render.shading`, then per visible boat 9 floats
``[px, py, pz, qw, qx, qy, qz, boat_index, throttle]``, then 8 per waypoint
``[x, y, z, status, i0, i1, j0, j1]`` with status 0 pending / 1 active /
2 reached and its screen bounding box in px, then 2 per path point).
Conventions of the maps: ``boat_gym/water/surface.py``."""

import taichi as ti

from boat_gym.render.shading import (  # noqa: F401 (Taichi reads these as globals)
    DECK_TINT,
    HEADER,
    INF,
    POSE_STRIDE,
    SCENE,
    TRI_BOTTOM,
    TRI_DECK,
    TRI_TOPSIDES,
    WASH_LENGTH,
    WASH_WIDTH,
    WP_STRIDE,
    ZCLEAR,
    _bary,
    _foam_sample,
    _hull_shade,
    _marker_hit,
    _noise,
    _raster,
    _seg_dist,
    _sky,
    _sun_specular,
    _surf,
    _surf_jac,
    _tonemap,
    _v3,
    _wake,
    _wake_strength,
    _water_colour,
    _whitecap,
    _whitecap_cover,
    vec3,
    vec4,
)
from boat_gym.water.surface import WAKE_META

__all__ = [
    "NO_CELL",
    "clear_foam_slot",
    "scale_foam_slot",
    "pixel_run",
    "render_kernel",
    "wake_foam_cells",
    "HEADER",
    "POSE_STRIDE",
    "WP_STRIDE",
    "ZCLEAR",
]

#: the longest run of pixels per iteration of the per-pixel pass (its frame
#: constants are read once per run, and a run's odd pixels can take their
#: neighbours' mean colour); see :func:`pixel_run`
PIXEL_RUN = 320
#: the fewest (frame, row, run) items :func:`pixel_run` leaves the pass
PIXEL_ITEMS = 960


def pixel_run(width: int, rows: int) -> int:
    """Pixels per iteration of the per-pixel pass for frames ``width`` px
    wide and ``rows`` rows in all (frames x height): the longest run (at most
    ``PIXEL_RUN``, even, at least 16) that leaves the pass ``PIXEL_ITEMS``
    items. Measured on a 2-core x64 CPU (the frame, fastest tenth of 60):
    640 x 480 with runs of 16 / 64 / 96 / 320 / 640 px 12.0 / 11.2 / 10.8 /
    10.2 / 16.5 ms (480 items of whole rows: slow); 320 x 240 with 16 / 64 /
    96 / 160 / 320 px 3.6 / 3.2 / 3.1 / 4.4 / 4.2 ms (480 and 240 items)."""
    per_row = max(1, -(-PIXEL_ITEMS // max(int(rows), 1)))
    run = -(-int(width) // per_row)
    run += run & 1
    return int(min(PIXEL_RUN, max(16, run)))


#: texels per iteration of the foam pass (its frame constants are read once per run)
FOAM_RUN = 16
#: the header's copy is unrolled in blocks of this many entries (Taichi warns
#: of a longer static loop)
HEADER_COPY = 32
#: the tag of a foam texel that holds no foam cell yet
NO_CELL = -(2**31)


@ti.func
def _frame(scene: ti.template(), sb: ti.i32):
    """Frame ``sb``'s scene row: (world, boats, eye, forward, right, up,
    tan half-angles x / y, near, far, pixel angle, sun direction)."""
    return (
        ti.cast(scene[sb, SCENE.WORLD], ti.i32),
        ti.cast(scene[sb, SCENE.NB], ti.i32),
        _v3(scene, sb, SCENE.EYE),
        _v3(scene, sb, SCENE.FWD),
        _v3(scene, sb, SCENE.RIGHT),
        _v3(scene, sb, SCENE.UP),
        scene[sb, SCENE.TANX],
        scene[sb, SCENE.TANY],
        scene[sb, SCENE.NEAR],
        scene[sb, SCENE.FAR],
        scene[sb, SCENE.PIXANG],
        _v3(scene, sb, SCENE.SUN),
    )


@ti.func
def _ray(fwd, right, up, tanx, tany, px, py, ww, hh):
    """The unit view ray through screen point (px, py), px from the top left."""
    sx = (px / ww * 2.0 - 1.0) * tanx
    sy = (1.0 - py / hh * 2.0) * tany
    v = fwd + sx * right + sy * up
    return v * ti.rsqrt(v.dot(v))


@ti.func
def _grid_point(eye, d, far):
    """(x, y, t) of the undisplaced point of the grid ray ``d`` from ``eye``:
    where it meets z = 0, at most ``far`` m along it (a ray that misses the
    plane ends on the ring ``far`` m away)."""
    ez = ti.max(eye.z, 1e-3)
    t = far
    if d.z < -1e-9:
        t = ti.min(-ez / d.z, far)
    hx = ti.sqrt(d.x * d.x + d.y * d.y) + 1e-12
    qx = eye.x + d.x * t
    qy = eye.y + d.y * t
    if t >= far:
        qx = eye.x + d.x / hx * far
        qy = eye.y + d.y / hx * far
    return vec3(qx, qy, t)


@ti.kernel
def clear_foam_slot(foam: ti.types.ndarray(ndim=3), tags: ti.types.ndarray(ndim=4), slot: ti.i32):
    """Empty foam window ``slot`` of a foam store (no foam, no cells)."""
    for a, b in ti.ndrange(foam.shape[1], foam.shape[2]):
        foam[slot, a, b] = 0.0
        tags[slot, a, b, 0] = NO_CELL
        tags[slot, a, b, 1] = NO_CELL


@ti.kernel
def scale_foam_slot(foam: ti.types.ndarray(ndim=3), slot: ti.i32, k: float):
    """Multiply every texel of foam window ``slot`` by ``k`` (folds a
    window's accumulated decay back into its texels)."""
    for a, b in ti.ndrange(foam.shape[1], foam.shape[2]):
        foam[slot, a, b] *= k


@ti.kernel
def wake_foam_cells(
    wake: ti.types.ndarray(ndim=4),
    wmeta: ti.types.ndarray(ndim=2),
    src0: float,
    out: ti.types.ndarray(ndim=2),
):
    """``out`` (B, 4) int32 ``[i0, i1, j0, j1]``: for each boat's wake map
    (B, M, M, 4), the cells (i, j) (texels i..i + 1, j..j + 1, of those
    ``_wake_strength`` reads: 1 <= i, j <= M - 3) where the foam source
    strength can exceed ``src0`` m (i0 > i1: none, or the map inactive).
    Within a cell the bilinear |dz| is at most its corners' largest and each
    gradient component at most its two edges' largest difference / cell, so
    no foam grows from this map outside these cells."""
    m = wake.shape[1]
    for b in range(wake.shape[0]):
        i0 = m
        i1 = -1
        j0 = m
        j1 = -1
        if wmeta[b, WAKE_META.ACTIVE] > 0.0:
            inv = 0.5 / wmeta[b, WAKE_META.CELL]
            for i, j in ti.ndrange((1, m - 2), (1, m - 2)):
                z00 = wake[b, i, j, 0]
                z10 = wake[b, i + 1, j, 0]
                z01 = wake[b, i, j + 1, 0]
                z11 = wake[b, i + 1, j + 1, 0]
                zmax = ti.max(ti.max(ti.abs(z00), ti.abs(z10)), ti.max(ti.abs(z01), ti.abs(z11)))
                gu = ti.max(ti.abs(z10 - z00), ti.abs(z11 - z01))
                gv = ti.max(ti.abs(z01 - z00), ti.abs(z11 - z10))
                # a hair of margin: the shading's float rounding
                if (zmax + inv * ti.sqrt(gu * gu + gv * gv)) * (1.0 + 1e-4) + 1e-7 > src0:
                    i0 = ti.min(i0, i)
                    i1 = ti.max(i1, i)
                    j0 = ti.min(j0, j)
                    j1 = ti.max(j1, j)
        out[b, 0] = i0
        out[b, 1] = i1
        out[b, 2] = j0
        out[b, 3] = j1


@ti.func
def _overlays(
    hdr: ti.template(),
    scene: ti.template(),
    sb: ti.i32,
    col: vec3,
    hx: float,
    hy: float,
    foot: float,
    has_station: ti.i32,
    npath: ti.i32,
    path0: ti.i32,
) -> vec3:
    """The task's overlays on the water at world (hx, hy), ``foot`` m a pixel
    there: the station's ring and the path's segments, drawn at least a pixel
    wide."""
    hw = ti.max(hdr[0, SCENE.LINEW], foot)
    if has_station == 1:
        dc = ti.sqrt((hx - hdr[0, SCENE.STATION]) ** 2 + (hy - hdr[0, SCENE.STATION + 1]) ** 2)
        if ti.abs(dc - hdr[0, SCENE.STATION + 2]) < hw:
            col = col * 0.3 + _v3(hdr, 0, SCENE.STATIONCOL) * 0.7
    for s in range(npath - 1):
        ax = scene[sb, path0 + 2 * s]
        ay = scene[sb, path0 + 2 * s + 1]
        bx = scene[sb, path0 + 2 * s + 2]
        by = scene[sb, path0 + 2 * s + 3]
        if (
            hx > ti.min(ax, bx) - hw
            and hx < ti.max(ax, bx) + hw
            and hy > ti.min(ay, by) - hw
            and hy < ti.max(ay, by) + hw
        ):
            if _seg_dist(hx, hy, ax, ay, bx, by) < hw:
                col = col * 0.3 + _v3(hdr, 0, SCENE.PATHCOL) * 0.7
                break
    return col


@ti.func
def _compose(
    img: ti.template(),
    hdr: ti.template(),
    sb: ti.i32,
    j: ti.i32,
    i: ti.i32,
    col: vec3,
    t_fog: float,
):
    """Pixel (i, j) of frame ``sb``: ``col`` fogged over ``t_fog`` m (0: none),
    tone-mapped, stored as uint8."""
    if t_fog > 0.0:
        fog = 1.0 - ti.exp(-hdr[0, SCENE.FOG] * t_fog)
        col = col * (1.0 - fog) + _v3(hdr, 0, SCENE.HORIZON) * fog
    col = _tonemap(hdr, 0, col)
    for c in ti.static(range(3)):
        img[sb, j, i, c] = ti.cast(ti.min(ti.max(col[c], 0.0), 1.0) * 255.0 + 0.5, ti.u8)


@ti.kernel
def render_kernel(
    amb: ti.types.ndarray(ndim=4),
    wake: ti.types.ndarray(ndim=4),
    wmeta: ti.types.ndarray(ndim=2),
    scene: ti.types.ndarray(ndim=2),
    tris: ti.types.ndarray(ndim=2),
    zbuf: ti.types.ndarray(ndim=4),
    vbuf: ti.types.ndarray(ndim=4),
    scratch: ti.types.ndarray(ndim=2),
    img: ti.types.ndarray(ndim=4),
    foam: ti.types.ndarray(ndim=3),
    ftag: ti.types.ndarray(ndim=4),
    patch: float,
    nbmax: ti.i32,
    ntri: ti.i32,
    gstep: float,
    margin: float,
    frect_i: ti.i32,
    frect_j: ti.i32,
    mk_n: ti.i32,
    mk_i: ti.i32,
    mk_j: ti.i32,
    prun: ti.i32,
    fast: ti.template(),
):
    """Render a batch of frames into ``img`` (N, H, W, 3) uint8, frame ``sb``
    as described by row ``sb`` of ``scene`` (N, L) (its camera, ambient
    world, foam slot and growth time, visible boats, markers), every pass
    parallel over frames x grid points / triangles / pixels.

    ``zbuf`` (>= N, 2, H, W) int64 must hold ``ZCLEAR`` on entry (the pixel
    pass leaves it so); ``vbuf`` (>= N, GH, GW, 14) is the projected water
    grid, vertex (gj, gi) at pixel ``(gi * gstep - margin, gj * gstep -
    margin)``; ``scratch`` (>= N, 8 + 6 nbmax ntri) the hull triangles'
    albedo and normal; ``foam`` (S, F, F) and ``ftag`` (S, F, F, 2) int32
    are the foam windows' toroidal stores (one slot per followed boat; no
    two frames of a batch share one; texels hold foam / ``SCENE.FOAMSCALE``)
    and the world cell each texel holds; a frame's growth time ``SCENE.FDT`` s
    (0: the foam is only read) and its growth rectangle ``SCENE.FRECT`` (at most
    ``frect_i`` x ``frect_j`` texels). ``mk_n``: the most waypoint markers
    of a frame; ``mk_i`` x ``mk_j``: the largest screen box of a marker, px
    (clipped to the screen). ``prun``: pixels per iteration of the per-pixel
    pass (:func:`pixel_run`; even). ``fast``: the cheaper shading.
    """
    nbat = img.shape[0]
    hh = img.shape[1]
    ww = img.shape[2]
    gh = vbuf.shape[1]
    gw = vbuf.shape[2]
    n = amb.shape[1]
    calm = 1
    scale = 0.0
    if patch > 0.0:
        calm = 0
        scale = n / patch

    # ---- pass 1: the foam window (toroidal store of texels f / K; a texel
    # that newly enters the window starts clean): within the frame's growth
    # rectangle, grow where the wake is strong and behind a boat whose
    # throttle is on (the decay of every texel is the frame's K)
    nf = foam.shape[1]
    ng = gh * gw
    nfr = (frect_j + FOAM_RUN - 1) // FOAM_RUN
    nfoam = frect_i * nfr
    # passes 1 and 2 are independent (the grid's vertices read the foam in
    # pass 3): one loop over the frames' foam runs and grid vertices
    for sb, e in ti.ndrange(nbat, nfoam + ng):
        if e < nfoam:
            a = e // nfr
            bq0 = e - a * nfr
            # a run of FOAM_RUN texels of one row: the frame's constants once
            fdt = scene[sb, SCENE.FDT]
            ri = ti.cast(scene[sb, SCENE.FRECT + 2], ti.i32)
            rj = ti.cast(scene[sb, SCENE.FRECT + 3], ti.i32)
            if fdt <= 0.0 or a >= ri:
                continue
            nb = ti.cast(scene[sb, SCENE.NB], ti.i32)
            fs = ti.cast(scene[sb, SCENE.FSLOT], ti.i32)
            fcell = scene[sb, SCENE.FOAMCELL]
            ci = ti.cast(ti.floor(scene[sb, SCENE.FOAMORIG] / fcell + 0.5), ti.i32) + a
            cj0 = ti.cast(ti.floor(scene[sb, SCENE.FOAMORIG + 1] / fcell + 0.5), ti.i32)
            ci += ti.cast(scene[sb, SCENE.FRECT], ti.i32)
            cj0 += ti.cast(scene[sb, SCENE.FRECT + 1], ti.i32)
            x = (ci + 0.5) * fcell
            src0 = scene[sb, SCENE.FOAMSRC0]
            src1 = scene[sb, SCENE.FOAMSRC1]
            sternx = scene[sb, SCENE.STERNX]
            reach = ti.abs(sternx) + WASH_LENGTH + 1.0
            kscale = scene[sb, SCENE.FOAMSCALE]
            rate = scene[sb, SCENE.FOAMRATE] * fdt
            washk = scene[sb, SCENE.WASH] * fdt
            sa = ti.raw_mod(ci, nf)
            if sa < 0:
                sa += nf
            # the store's column of texel bq: (cj0 + bq) mod nf, with 0 <= bq < nf
            sq0 = ti.raw_mod(cj0, nf)
            if sq0 < 0:
                sq0 += nf
            for br in range(FOAM_RUN):
                bq = bq0 * FOAM_RUN + br
                if bq >= rj:
                    break
                cj = cj0 + bq
                y = (cj + 0.5) * fcell
                src = 0.0
                if nb > 0:
                    strength = _wake_strength(wake, wmeta, scene, sb, nb, x, y)
                    src = ti.min(ti.max((strength - src0) / (src1 - src0), 0.0), 1.0)
                wash = 0.0
                for k in range(nb):
                    o = HEADER + k * POSE_STRIDE
                    thr = scene[sb, o + 8]
                    if (
                        thr > 0.02
                        and (x - scene[sb, o]) ** 2 + (y - scene[sb, o + 1]) ** 2 < reach * reach
                    ):
                        qw = scene[sb, o + 3]
                        qx = scene[sb, o + 4]
                        qy = scene[sb, o + 5]
                        qz = scene[sb, o + 6]
                        hx = 1.0 - 2.0 * (qy * qy + qz * qz)
                        hy = 2.0 * (qx * qy + qw * qz)
                        hn = ti.sqrt(hx * hx + hy * hy) + 1e-9
                        hx /= hn
                        hy /= hn
                        # the wash: a stripe from the transom WASH_LENGTH m aft
                        rx = x - (scene[sb, o] + sternx * hx)
                        ry = y - (scene[sb, o + 1] + sternx * hy)
                        aft = -(rx * hx + ry * hy)
                        lat = rx * hy - ry * hx
                        if aft > -0.3 and aft < WASH_LENGTH:
                            wash += (
                                thr
                                * (1.0 - ti.max(aft, 0.0) / WASH_LENGTH)
                                * ti.exp(-lat * lat / (WASH_WIDTH * WASH_WIDTH))
                            )
                # elsewhere the texel only decays, with K (or reads 0: not yet in the window)
                if src > 0.0 or wash > 0.0:
                    sq = sq0 + bq
                    if sq >= nf:
                        sq -= nf
                    f = 0.0
                    if ftag[fs, sa, sq, 0] != ci or ftag[fs, sa, sq, 1] != cj:
                        ftag[fs, sa, sq, 0] = ci
                        ftag[fs, sa, sq, 1] = cj
                    else:
                        f = foam[fs, sa, sq] * kscale
                    f += (1.0 - f) * (1.0 - ti.exp(-rate * src - washk * wash))
                    foam[fs, sa, sq] = ti.min(ti.max(f, 0.0), 1.0) / kscale
        else:
            # ---- pass 2: projected water grid (rays through grid points hit z = 0,
            # the surface is sampled there and the displaced point is projected back)
            gj = (e - nfoam) // gw
            gi = e - nfoam - gj * gw
            w, nb, eye, fwd, right, up, tanx, tany, near, far, pixang, sun = _frame(scene, sb)
            d = _ray(fwd, right, up, tanx, tany, gi * gstep - margin, gj * gstep - margin, ww, hh)
            q = _grid_point(eye, d, far)
            qx = q[0]
            qy = q[1]
            t = q[2]
            # a ray that ends at ``far`` (the sky's rows, the far ring at the
            # horizon) is not sampled: its point's waves would move it by a small
            # fraction of a pixel there
            srf = vec4(0.0)
            # the whitecaps' Jacobian, differenced over the pixel footprint but at
            # least a texel (1: none)
            jac = 1.0
            fstep = t * pixang * gstep
            if t < far:
                if ti.static(not fast):
                    if calm == 0 and fstep * scale <= 1.0:
                        # a footprint within a texel: the Jacobian over one texel
                        # from the surface sample's own texels
                        srf, jac = _surf_jac(
                            amb, w, n, scale, calm, wake, wmeta, scene, sb, nb, qx, qy, fast, True
                        )
                    else:
                        srf = _surf(
                            amb, w, n, scale, calm, wake, wmeta, scene, sb, nb, qx, qy, fast
                        )
                        if calm == 0:
                            jac = _whitecap(amb, w, n, scale, qx, qy, ti.max(patch / n, fstep))
                else:
                    srf = _surf(amb, w, n, scale, calm, wake, wmeta, scene, sb, nb, qx, qy, fast)
            if ti.static(fast):
                vbuf[sb, gj, gi, 12] = srf[1]
                vbuf[sb, gj, gi, 13] = srf[2]
            pw = vec3(qx + srf[1], qy + srf[2], srf[0])
            rel = pw - eye
            zc = rel.dot(fwd)
            vbuf[sb, gj, gi, 2] = zc
            if zc > near:
                vbuf[sb, gj, gi, 0] = (rel.dot(right) / zc / tanx + 1.0) * 0.5 * ww
                vbuf[sb, gj, gi, 1] = (1.0 - rel.dot(up) / zc / tany) * 0.5 * hh
            vbuf[sb, gj, gi, 6] = srf[3]
            vbuf[sb, gj, gi, 7] = srf[0] - srf[3]
            cap = 0.0
            if ti.static(not fast):
                # -1: no foam sample at this vertex in pass 3 (its ray ends at far)
                cap = -1.0
                if t < far:
                    cap = 0.0
                    if calm == 0:
                        cap = _whitecap_cover(scene, sb, jac)
            vbuf[sb, gj, gi, 11] = cap
            for c in ti.static(range(3)):
                vbuf[sb, gj, gi, 8 + c] = pw[c]
            # the normals see the wake's relief ``SCENE.WAKEGAIN`` times steeper (its
            # centimetre crests would not show in the sky's reflection otherwise)
            vbuf[sb, gj, gi, 10] = pw.z + (scene[sb, SCENE.WAKEGAIN] - 1.0) * srf[3]

    # ---- pass 3: one loop over the frames' grid vertices, hull triangles and
    # marker rows (independent work, one launch of the thread pool):
    nh = nbmax * ntri
    for sb, e in ti.ndrange(nbat, ng + nh + mk_n * mk_j):
        if e < ng:
            # a grid vertex: its normal from its neighbours' displaced
            # positions (the grid spacing is the pixel footprint, so this also
            # filters distant waves), then the grid cell below-right of it
            # rasterised
            gj = e // gw
            gi = e - gj * gw
            w, nb, eye, fwd, right, up, tanx, tany, near, far, pixang, sun = _frame(scene, sb)
            il = ti.max(gi - 1, 0)
            ir = ti.min(gi + 1, gw - 1)
            jd = ti.max(gj - 1, 0)
            ju = ti.min(gj + 1, gh - 1)
            du = vec3(
                vbuf[sb, gj, ir, 8] - vbuf[sb, gj, il, 8],
                vbuf[sb, gj, ir, 9] - vbuf[sb, gj, il, 9],
                vbuf[sb, gj, ir, 10] - vbuf[sb, gj, il, 10],
            )
            dv = vec3(
                vbuf[sb, ju, gi, 8] - vbuf[sb, jd, gi, 8],
                vbuf[sb, ju, gi, 9] - vbuf[sb, jd, gi, 9],
                vbuf[sb, ju, gi, 10] - vbuf[sb, jd, gi, 10],
            )
            nrm = du.cross(dv)
            ln = nrm.norm()
            if ln > 1e-12 and calm + nb > 0:
                nrm /= ln
                if nrm.z < 0.0:
                    nrm = -nrm
            else:
                nrm = vec3(0.0, 0.0, 1.0)
            if calm == 1 and nb == 0:
                nrm = vec3(0.0, 0.0, 1.0)
            if ti.static(fast):
                # the water lit here (Gouraud: the pixels interpolate it), the
                # foam's light, and the whitecap cover from the grid's own
                # Jacobian of the choppy displacement (displaced over undisplaced
                # cell area: the grid spacing filters it like the pixel footprint)
                wz = vbuf[sb, gj, gi, 6]
                ha = vbuf[sb, gj, gi, 7]
                pv = vec3(
                    vbuf[sb, gj, gi, 8],
                    vbuf[sb, gj, gi, 9],
                    vbuf[sb, gj, gi, 10] - (scene[sb, SCENE.WAKEGAIN] - 1.0) * wz,
                )
                dv_eye = (pv - eye).normalized()
                c = _water_colour(scene, sb, dv_eye, nrm, ha, wz, vec3(0.0), 0.0)
                vbuf[sb, gj, gi, 3] = c[0]
                vbuf[sb, gj, gi, 4] = c[1]
                vbuf[sb, gj, gi, 5] = c[2]
                vbuf[sb, gj, gi, 7] = 0.6 + 0.4 * ti.max(nrm.dot(sun), 0.0)
                cap = 0.0
                if calm == 0:
                    qux = du.x - (vbuf[sb, gj, ir, 12] - vbuf[sb, gj, il, 12])
                    quy = du.y - (vbuf[sb, gj, ir, 13] - vbuf[sb, gj, il, 13])
                    qvx = dv.x - (vbuf[sb, ju, gi, 12] - vbuf[sb, jd, gi, 12])
                    qvy = dv.y - (vbuf[sb, ju, gi, 13] - vbuf[sb, jd, gi, 13])
                    a0 = qux * qvy - quy * qvx
                    if ti.abs(a0) > 1e-12:
                        jac = (du.x * dv.y - du.y * dv.x) / a0
                        cap = _whitecap_cover(scene, sb, jac)
                # the foam too: the pixels interpolate its strength (cover and
                # light stay per pixel)
                vbuf[sb, gj, gi, 11] = ti.max(_foam_sample(foam, ftag, scene, sb, pv.x, pv.y), cap)
            else:
                vbuf[sb, gj, gi, 3] = nrm.x
                vbuf[sb, gj, gi, 4] = nrm.y
                vbuf[sb, gj, gi, 5] = nrm.z
                # the foam's strength at the displaced point (pass 1 grew it),
                # with the whitecaps' from pass 2, interpolated by the pixels
                # (its texture and cover stay per pixel): the grid spacing is
                # a few pixels, finer than the foam's texels wherever the
                # wake's foam is seen
                cap = vbuf[sb, gj, gi, 11]
                if cap >= 0.0:
                    cap = ti.max(
                        _foam_sample(
                            foam, ftag, scene, sb, vbuf[sb, gj, gi, 8], vbuf[sb, gj, gi, 9]
                        ),
                        cap,
                    )
                vbuf[sb, gj, gi, 11] = ti.max(cap, 0.0)
            if gj < gh - 1 and gi < gw - 1:
                z00 = vbuf[sb, gj, gi, 2]
                z10 = vbuf[sb, gj, gi + 1, 2]
                z01 = vbuf[sb, gj + 1, gi, 2]
                z11 = vbuf[sb, gj + 1, gi + 1, 2]
                x00 = vbuf[sb, gj, gi, 0]
                y00 = vbuf[sb, gj, gi, 1]
                x10 = vbuf[sb, gj, gi + 1, 0]
                y10 = vbuf[sb, gj, gi + 1, 1]
                x01 = vbuf[sb, gj + 1, gi, 0]
                y01 = vbuf[sb, gj + 1, gi, 1]
                x11 = vbuf[sb, gj + 1, gi + 1, 0]
                y11 = vbuf[sb, gj + 1, gi + 1, 1]
                cell = ((gj << 15) | gi) << 1
                if z00 > near and z10 > near and z11 > near:
                    _raster(zbuf, sb, 1, ww, hh, x00, y00, z00, x10, y10, z10, x11, y11, z11, cell)
                if z00 > near and z11 > near and z01 > near:
                    _raster(
                        zbuf, sb, 1, ww, hh, x00, y00, z00, x11, y11, z11, x01, y01, z01, cell + 1
                    )
        elif e < ng + nh:
            # a hull triangle: its albedo and normal, rasterised
            k = (e - ng) // ntri
            t = e - ng - k * ntri
            w, nb, eye, fwd, right, up, tanx, tany, near, far, pixang, sun = _frame(scene, sb)
            if k >= nb:
                continue
            o = HEADER + k * POSE_STRIDE
            pos = vec3(scene[sb, o], scene[sb, o + 1], scene[sb, o + 2])
            qw = scene[sb, o + 3]
            qx = scene[sb, o + 4]
            qy = scene[sb, o + 5]
            qz = scene[sb, o + 6]
            rot = ti.Matrix(
                [
                    [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
                    [2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx)],
                    [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)],
                ]
            )
            pw0 = rot @ vec3(tris[t, 0], tris[t, 1], tris[t, 2]) + pos
            pw1 = rot @ vec3(tris[t, 3], tris[t, 4], tris[t, 5]) + pos
            pw2 = rot @ vec3(tris[t, 6], tris[t, 7], tris[t, 8]) + pos
            nrm = (pw1 - pw0).cross(pw2 - pw0).normalized()
            if nrm.dot(eye - pw0) < 0.0:
                nrm = -nrm
            cls = ti.cast(tris[t, 12], ti.i32)
            alb = vec3(tris[t, 9], tris[t, 10], tris[t, 11])
            rank = ti.cast(scene[sb, o + 9], ti.i32)  # the boat's rank in its world
            own = _v3(
                scene,
                sb,
                SCENE.PALETTE + 3 * ti.raw_mod(rank, ti.cast(scene[sb, SCENE.NCOL], ti.i32)),
            )
            if cls == TRI_TOPSIDES:
                alb = own
            elif cls == TRI_DECK:
                # the deck: lighter, a hint of the boat's colour (tells boats apart from above)
                alb = _v3(scene, sb, SCENE.DECKCOL) * (1.0 - DECK_TINT) + own * DECK_TINT
            elif cls == TRI_BOTTOM:
                alb = _v3(scene, sb, SCENE.BOTTOMCOL)
            tid = k * ntri + t
            for c in ti.static(range(3)):
                scratch[sb, 8 + 6 * tid + c] = alb[c]
                scratch[sb, 11 + 6 * tid + c] = nrm[c]
            r0 = pw0 - eye
            r1 = pw1 - eye
            r2 = pw2 - eye
            z0 = r0.dot(fwd)
            z1 = r1.dot(fwd)
            z2 = r2.dot(fwd)
            if z0 > near and z1 > near and z2 > near:
                _raster(
                    zbuf,
                    sb,
                    0,
                    ww,
                    hh,
                    (r0.dot(right) / z0 / tanx + 1.0) * 0.5 * ww,
                    (1.0 - r0.dot(up) / z0 / tany) * 0.5 * hh,
                    z0,
                    (r1.dot(right) / z1 / tanx + 1.0) * 0.5 * ww,
                    (1.0 - r1.dot(up) / z1 / tany) * 0.5 * hh,
                    z1,
                    (r2.dot(right) / z2 / tanx + 1.0) * 0.5 * ww,
                    (1.0 - r2.dot(up) / z2 / tany) * 0.5 * hh,
                    z2,
                    tid,
                )
        else:
            # the waypoint markers: every pixel of a marker's screen box casts its
            # ray at it and depth-tests the hit into the object layer (id ntri nbmax
            # + k: after every hull triangle, so a hull wins a tie). One thread per
            # (frame, marker, row of the largest box), walking its own box's row:
            # the batch's boxes differ by orders of magnitude in size (a marker near
            # one camera, far from the others)
            k = (e - ng - nh) // mk_j
            bj = e - ng - nh - k * mk_j
            nwp = ti.cast(scene[sb, SCENE.NWP], ti.i32)
            if k >= nwp:
                continue
            nb = ti.cast(scene[sb, SCENE.NB], ti.i32)
            o = HEADER + nb * POSE_STRIDE + WP_STRIDE * k
            j = ti.cast(ti.max(ti.floor(scene[sb, o + 6]), 0.0), ti.i32) + bj
            py = j + 0.5
            if j >= hh or py < scene[sb, o + 6] or py > scene[sb, o + 7]:
                continue
            w, nb_, eye, fwd, right, up, tanx, tany, near, far, pixang, sun = _frame(scene, sb)
            i0 = ti.cast(ti.max(ti.floor(scene[sb, o + 4]), 0.0), ti.i32)
            for bi in range(mk_i):
                i = i0 + bi
                px = i + 0.5
                if i >= ww or px > scene[sb, o + 5]:
                    break
                if px < scene[sb, o + 4]:
                    continue
                d = _ray(fwd, right, up, tanx, tany, px, py, ww, hh)
                t = _marker_hit(scene, sb, o, eye, d, pixang)[0]
                zc = t * d.dot(fwd)
                if t < INF and zc > near:  # clipped at the near plane, as the hulls are
                    bits = ti.bit_cast(ti.cast(zc, ti.f32), ti.i32)
                    key = (ti.cast(bits, ti.i64) << 32) | ti.cast(nbmax * ntri + k, ti.i64)
                    ti.atomic_min(zbuf[sb, 0, j, i], key)

    # ---- pass 4: per pixel shading and composition (resets the depth buffers)
    for sb, j, iq in ti.ndrange(nbat, hh, (ww + prun - 1) // prun):
        w, nb, eye, fwd, right, up, tanx, tany, near, far, pixang, sun = _frame(scene, sb)
        nwp = ti.cast(scene[sb, SCENE.NWP], ti.i32)
        npath = ti.cast(scene[sb, SCENE.NPATH], ti.i32)
        has_station = ti.cast(scene[sb, SCENE.HASSTATION], ti.i32)
        wp0 = HEADER + nb * POSE_STRIDE
        path0 = wp0 + WP_STRIDE * nwp
        # the frame's header row in a local matrix (index 0 for the frame): the
        # shading reads its constants from registers, not the scene array
        hdr = ti.Matrix.zero(float, 1, HEADER)
        for k0 in ti.static(range(0, HEADER, HEADER_COPY)):
            for k in ti.static(range(k0, min(k0 + HEADER_COPY, HEADER))):
                hdr[0, k] = scene[sb, k]
        # full shading: a plain water pixel (water in front of nothing) of odd
        # index between two plain water pixels takes the mean of their water
        # colours (see the deferral below); ``pend`` marks the pixel waiting
        # for its right neighbour, at distance ``pend_tw`` along ``pend_d``
        prev_plain = 0
        pcol = vec3(0.0)
        pend = 0
        pend_tw = 0.0
        pend_d = vec3(0.0)
        for ir in range(prun):
            i = iq * prun + ir
            if i >= ww:
                break
            px = i + 0.5
            py = j + 0.5
            d = _ray(fwd, right, up, tanx, tany, px, py, ww, hh)
            cosf = d.dot(fwd)
            # nearest opaque object: hull or marker
            t_obj = INF
            obj = vec3(0.0)
            key = zbuf[sb, 0, j, i]
            zbuf[sb, 0, j, i] = ti.i64(ZCLEAR)
            if key != ti.i64(ZCLEAR):
                tid = ti.cast(key & ti.i64(0xFFFFFFFF), ti.i32)
                if tid >= nbmax * ntri:  # a marker (the marker pass): its hit again, shaded
                    mk = _marker_hit(
                        scene, sb, wp0 + WP_STRIDE * (tid - nbmax * ntri), eye, d, pixang
                    )
                    t_obj = mk[0]
                    obj = vec3(mk[1], mk[2], mk[3])
                else:
                    t_obj = ti.bit_cast(ti.cast(key >> 32, ti.i32), ti.f32) / cosf
                    alb = vec3(
                        scratch[sb, 8 + 6 * tid],
                        scratch[sb, 9 + 6 * tid],
                        scratch[sb, 10 + 6 * tid],
                    )
                    hn = vec3(
                        scratch[sb, 11 + 6 * tid],
                        scratch[sb, 12 + 6 * tid],
                        scratch[sb, 13 + 6 * tid],
                    )
                    ph = eye + t_obj * d
                    zs = _surf(
                        amb, w, n, scale, calm, wake, wmeta, scene, sb, nb, ph.x, ph.y, fast
                    )[0]
                    obj = _hull_shade(hdr, 0, alb, hn, ph, d, zs, 1.0)
            # water: the nearest grid triangle, else the plane z = 0
            t_w = INF
            nrm = vec3(0.0, 0.0, 1.0)
            wz = 0.0
            ha = 0.0
            cap = 0.0
            key = zbuf[sb, 1, j, i]
            zbuf[sb, 1, j, i] = ti.i64(ZCLEAR)
            plain = 0
            if key != ti.i64(ZCLEAR) and t_obj >= INF:
                plain = 1
            if ti.static(not fast):
                # the deferral: the water's colour (sky reflection, Fresnel,
                # glitter, foam) varies over the grid's cells, several pixels
                # wide, so an odd pixel between two plain water pixels takes
                # their mean (halves the colour work where the water fills the
                # screen); its overlays, fog and tone map stay its own. The
                # right neighbour's depth keys are read ahead (it is plain: it
                # is shaded next, in this run, and resolves this pixel)
                if (
                    plain == 1
                    and prev_plain == 1
                    and (ir & 1) == 1
                    and ir + 1 < prun
                    and i + 1 < ww
                ):
                    if zbuf[sb, 0, j, i + 1] == ti.i64(ZCLEAR) and zbuf[sb, 1, j, i + 1] != ti.i64(
                        ZCLEAR
                    ):
                        pend = 1
                        pend_tw = ti.bit_cast(ti.cast(key >> 32, ti.i32), ti.f32) / cosf
                        pend_d = d
                        continue
            if key != ti.i64(ZCLEAR):
                tid = ti.cast(key & ti.i64(0xFFFFFFFF), ti.i32)
                t_w = ti.bit_cast(ti.cast(key >> 32, ti.i32), ti.f32) / cosf
                gi = (tid >> 1) & 0x7FFF
                gj = tid >> 16
                ja = gj
                ia = gi + 1
                jb = gj + 1
                ib = gi + 1
                if tid & 1 == 1:
                    ja = gj + 1
                    ia = gi + 1
                    jb = gj + 1
                    ib = gi
                bc = _bary(
                    px,
                    py,
                    vbuf[sb, gj, gi, 0],
                    vbuf[sb, gj, gi, 1],
                    vbuf[sb, ja, ia, 0],
                    vbuf[sb, ja, ia, 1],
                    vbuf[sb, jb, ib, 0],
                    vbuf[sb, jb, ib, 1],
                )
                # perspective-correct weights b_k / z_k, normalised: with one
                # division, as b_k z_l z_m / sum
                z0 = vbuf[sb, gj, gi, 2]
                z1 = vbuf[sb, ja, ia, 2]
                z2 = vbuf[sb, jb, ib, 2]
                bc = vec3(bc[0] * (z1 * z2), bc[1] * (z0 * z2), bc[2] * (z0 * z1))
                bc *= 1.0 / bc.sum()
                v = vec4(0.0)
                for c in ti.static(range(4)):
                    v[c] = (
                        bc[0] * vbuf[sb, gj, gi, 3 + c]
                        + bc[1] * vbuf[sb, ja, ia, 3 + c]
                        + bc[2] * vbuf[sb, jb, ib, 3 + c]
                    )
                nrm = vec3(v[0], v[1], v[2])
                if ti.static(not fast):
                    nrm = nrm * ti.rsqrt(nrm.dot(nrm))
                wz = v[3]
                ha = (
                    bc[0] * vbuf[sb, gj, gi, 7]
                    + bc[1] * vbuf[sb, ja, ia, 7]
                    + bc[2] * vbuf[sb, jb, ib, 7]
                )
                cap = (
                    bc[0] * vbuf[sb, gj, gi, 11]
                    + bc[1] * vbuf[sb, ja, ia, 11]
                    + bc[2] * vbuf[sb, jb, ib, 11]
                )
            elif d.z < -1e-9 and eye.z > 0.0:
                t_w = -eye.z / d.z
                if t_w > far:
                    t_w = INF
                if ti.static(fast):
                    c = _water_colour(hdr, 0, d, nrm, 0.0, 0.0, vec3(0.0), 0.0)
                    nrm = vec3(c[0], c[1], c[2])
                    ha = 0.6 + 0.4 * ti.max(sun.z, 0.0)
            col = vec3(0.0)
            t_fog = t_obj
            if t_w < t_obj:
                t_fog = t_w
                if ti.static(fast):
                    # the vertices' colour (nrm holds it), the foam light in ha
                    col = nrm
                    if t_obj < INF:
                        a = ti.exp(-hdr[0, SCENE.ABSORB] * (t_obj - t_w))
                        col = col * (1.0 - a) + obj * _v3(hdr, 0, SCENE.UWTINT) * a
                else:
                    a = 0.0
                    if t_obj < INF:
                        # a submerged hull / pole seen through the water
                        a = ti.exp(-hdr[0, SCENE.ABSORB] * (t_obj - t_w))
                    c = _water_colour(hdr, 0, d, nrm, ha, wz, obj * _v3(hdr, 0, SCENE.UWTINT), a)
                    col = vec3(c[0], c[1], c[2])
                hx = eye.x + t_w * d.x
                hy = eye.y + t_w * d.y
                # foam: the accumulated wake / prop-wash foam and the whitecaps
                # (the strength of both at the grid's vertices, interpolated)
                fh = cap
                if fh > 0.0:
                    if ti.static(fast):
                        # no texture: the cover of the texture's mean
                        cover = ti.min(ti.max(ti.min(fh, 1.0) * 1.6 - 0.45, 0.0), 1.0)
                        col = col * (1.0 - cover) + _v3(hdr, 0, SCENE.FOAMCOL) * ha * cover
                    else:
                        ff = hdr[0, SCENE.FOAMFREQ]
                        tex = 0.65 * _noise(hx * ff, hy * ff) + 0.35 * _noise(
                            hx * ff * 3.1, hy * ff * 3.1
                        )
                        cover = ti.min(ti.max(ti.min(fh, 1.0) * 1.6 - (1.0 - tex) * 0.9, 0.0), 1.0)
                        # foam is lit by the sky as well as the sun
                        lam = 0.6 + 0.4 * ti.max(nrm.dot(sun), 0.0)
                        col = col * (1.0 - cover) + _v3(hdr, 0, SCENE.FOAMCOL) * lam * cover
                if ti.static(not fast):
                    if pend == 1:
                        # the deferred pixel on the left: its water colour the
                        # mean of its neighbours', then its own overlays and fog
                        pc = _overlays(
                            hdr,
                            scene,
                            sb,
                            (pcol + col) * 0.5,
                            eye.x + pend_tw * pend_d.x,
                            eye.y + pend_tw * pend_d.y,
                            pend_tw * pixang,
                            has_station,
                            npath,
                            path0,
                        )
                        _compose(img, hdr, sb, j, i - 1, pc, pend_tw)
                        pend = 0
                    pcol = col
                col = _overlays(
                    hdr, scene, sb, col, hx, hy, t_w * pixang, has_station, npath, path0
                )
            elif t_obj < INF:
                col = obj
            elif d.z < 0.0:
                col = _v3(hdr, 0, SCENE.HORIZON)
                t_fog = 0.0
            else:
                col = _sky(hdr, 0, d, 1)
                t_fog = 0.0
            prev_plain = plain
            _compose(img, hdr, sb, j, i, col, t_fog)
