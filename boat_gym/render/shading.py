"""Taichi functions of the renderer (sampling, shading, markers, rasterising)
and the layout of its ``scene`` array; the kernel is in
:mod:`boat_gym.render.kernels`."""

import taichi as ti

from boat_gym.layout import Layout
from boat_gym.water.surface import WAKE_META

vec3 = ti.math.vec3
vec4 = ti.math.vec4

MAX_COLOURS = 8
#: the scene header ``scene[frame, :HEADER]``: the static part (camera,
#: sky, sea, markers, palette; :func:`boat_gym.render.config.static_header`),
#: then per-frame fields from ``WORLD`` on; boat poses follow from ``HEADER``
SCENE = Layout(
    "render scene header",
    (
        ("EYE", 3, "camera position, world, m"),
        ("FWD", 3, "camera forward axis"),
        ("RIGHT", 3, "camera right axis"),
        ("UP", 3, "camera up axis"),
        ("TANX", 1, "tan of the horizontal half field of view"),
        ("TANY", 1, "tan of the vertical half field of view"),
        ("NEAR", 1, "near plane, m"),
        ("FAR", 1, "RenderConfig.far"),
        ("SUN", 3, "RenderConfig.sun_direction"),
        ("PIXANG", 1, "rad per pixel (vertical)"),
        ("ZENITH", 3, "RenderConfig.sky_zenith"),
        ("HORIZON", 3, "RenderConfig.sky_horizon"),
        ("SUNCOL", 3, "RenderConfig.sun_color"),
        ("DEEP", 3, "RenderConfig.water_deep"),
        ("SCATTER", 3, "RenderConfig.water_scatter"),
        ("FOAMCOL", 3, "RenderConfig.foam_color"),
        ("F0", 1, "RenderConfig.fresnel_f0"),
        ("FOG", 1, "RenderConfig.fog_density"),
        ("WAKECREST", 1, "RenderConfig.wake_crest_gain"),
        ("SPEC", 1, "RenderConfig.spec_strength"),
        ("WAKEGAIN", 1, "RenderConfig.wake_relief"),
        ("ABSORB", 1, "RenderConfig.absorption"),
        ("AMBIENT", 1, "RenderConfig.ambient_light"),
        ("CREST", 1, "RenderConfig.crest_gain"),
        ("STATION", 3, "station x, y, radius, m"),
        ("LINEW", 1, "RenderConfig.line_width"),
        ("POLER", 1, "RenderConfig.pole_radius"),
        ("POLEH", 1, "RenderConfig.pole_height"),
        ("BUOYR", 1, "RenderConfig.buoy_radius"),
        ("PATHCOL", 3, "RenderConfig.path_color"),
        ("STATIONCOL", 3, "RenderConfig.station_color"),
        ("WPACTIVE", 3, "RenderConfig.waypoint_active"),
        ("WPPENDING", 3, "RenderConfig.waypoint_pending"),
        ("WPDONE", 3, "RenderConfig.waypoint_reached"),
        ("UWTINT", 3, "RenderConfig.underwater_tint"),
        ("FOAMFREQ", 1, "RenderConfig.foam_frequency"),
        ("ROUGH", 1, "RenderConfig.sun_roughness"),
        ("SPECMAX", 1, "RenderConfig.spec_max"),
        ("WCAP", 2, "Jacobians of no and of full whitecap (FoamStore.whitecap_ramps)"),
        ("HULLSPEC", 1, "RenderConfig.hull_specular"),
        ("HULLSHINE", 1, "RenderConfig.hull_shininess"),
        ("DECKCOL", 3, "RenderConfig.deck_color"),
        ("BOTTOMCOL", 3, "RenderConfig.bottom_color"),
        ("WETBAND", 1, "RenderConfig.wet_band"),
        ("WETDARK", 1, "RenderConfig.wet_darkening"),
        ("WLWIDTH", 1, "RenderConfig.waterline_width"),
        ("FOAMORIG", 2, "x, y of the foam window's texel (0, 0) corner, m"),
        ("FOAMCELL", 1, "RenderConfig.foam_map_cell"),
        ("STERNX", 1, "body x of the transom, m"),
        ("WASH", 1, "RenderConfig.prop_wash"),
        ("FOAMRATE", 1, "RenderConfig.foam_rate"),
        ("FOAMDECAY", 1, "RenderConfig.foam_decay"),
        ("FOAMSRC0", 1, "RenderConfig.foam_source_start"),
        ("FOAMSRC1", 1, "RenderConfig.foam_source_full"),
        ("SHOULDER", 1, "RenderConfig.tone_shoulder"),
        ("NCOL", 1, "hull colours in the palette"),
        ("PALETTE", 3 * MAX_COLOURS, "hull colours, up to MAX_COLOURS RGB triples"),
        ("WORLD", 1, "per frame: the ambient world"),
        ("FDT", 1, "the foam growth time, s"),
        ("NB", 1, "visible boats"),
        ("NWP", 1, "waypoints"),
        ("NPATH", 1, "path points"),
        ("HASSTATION", 1, "1 when a station is drawn"),
        ("FSLOT", 1, "the foam store's slot"),
        ("FOAMKEEP", 1, "the foam kept over the growth time, exp(-fdt / decay)"),
        ("FOAMSCALE", 1, "the window's accumulated decay K after this frame (foam = texel x K)"),
        ("FRECT", 4, "the rectangle of window texels where foam may grow (i0, j0, ni, nj)"),
        ("AMBTAU", 1, "the frame's time less its ambient maps' time, s (h drawn as h + tau dh/dt)"),
    ),
)
HEADER = SCENE.size
POSE_STRIDE = 10  # px, py, pz, qw, qx, qy, qz, boat index, throttle, colour rank
WP_STRIDE = 8
#: triangle classes of the hull soup (column 12 of the triangle array)
TRI_TOPSIDES, TRI_DECK, TRI_BOTTOM, TRI_FIXED = 0, 1, 2, 3

ZCLEAR = 0x7FFFFFFFFFFFFFFF
INF = 1e30
WASH_LENGTH, WASH_WIDTH = 4.0, 0.7  # m, the prop-wash stripe aft of the transom
DECK_TINT = 0.3  # share of the boat's own colour in its deck's albedo
TAPER = 4.0  # texels over which a wake map fades in from its border


@ti.func
def _v3(s: ti.template(), sb: ti.i32, o: ti.template()) -> vec3:
    return vec3(s[sb, o], s[sb, o + 1], s[sb, o + 2])


@ti.func
def _amb(amb: ti.template(), w: ti.i32, n: ti.i32, u: float, v: float) -> vec4:
    """Bilinear, periodic sample of the ambient channels at grid coords (u, v)
    (n a power of two: the wrap is a bit mask, ``docs/CONTRACTS.md``)."""
    fu = ti.floor(u)
    fv = ti.floor(v)
    au = u - fu
    av = v - fv
    m = n - 1
    i0 = ti.cast(fu, ti.i32) & m
    j0 = ti.cast(fv, ti.i32) & m
    i1 = (i0 + 1) & m
    j1 = (j0 + 1) & m
    s00 = vec4(amb[w, i0, j0, 0], amb[w, i0, j0, 1], amb[w, i0, j0, 2], amb[w, i0, j0, 3])
    s10 = vec4(amb[w, i1, j0, 0], amb[w, i1, j0, 1], amb[w, i1, j0, 2], amb[w, i1, j0, 3])
    s01 = vec4(amb[w, i0, j1, 0], amb[w, i0, j1, 1], amb[w, i0, j1, 2], amb[w, i0, j1, 3])
    s11 = vec4(amb[w, i1, j1, 0], amb[w, i1, j1, 1], amb[w, i1, j1, 2], amb[w, i1, j1, 3])
    return (s00 * (1.0 - au) + s10 * au) * (1.0 - av) + (s01 * (1.0 - au) + s11 * au) * av


@ti.func
def _cr_weights(t: float) -> vec4:
    """Catmull-Rom weights of the taps at -1, 0, 1, 2 for 0 <= t < 1."""
    t2 = t * t
    t3 = t2 * t
    return vec4(
        -0.5 * t3 + t2 - 0.5 * t,
        1.5 * t3 - 2.5 * t2 + 1.0,
        -1.5 * t3 + 2.0 * t2 + 0.5 * t,
        0.5 * t3 - 0.5 * t2,
    )


@ti.func
def _amb_cubic(amb: ti.template(), w: ti.i32, n: ti.i32, u: float, v: float) -> vec4:
    """Periodic Catmull-Rom sample of the ambient (h, Dx, Dy, dh/dt) at grid
    coords (u, v). It interpolates the texels like the bilinear sampler the
    physics uses, but its slope is continuous: no facets or seams along map
    cells larger than a pixel. n is a power of two."""
    r, _ = _amb_cubic_jac(amb, w, n, u, v, 0.0, False)
    return r


@ti.func
def _amb_cubic_jac(
    amb: ti.template(), w: ti.i32, n: ti.i32, u: float, v: float, inv: float, jac: ti.template()
):
    """:func:`_amb_cubic` at (u, v) and, with ``jac`` (static), from the same
    4 x 4 texels the Jacobian of :func:`_whitecap` differenced over one texel
    (its bilinear samples at u +- 1 and v +- 1 lie in that stencil); ``inv`` =
    0.5 / the texel size (1/m). Returns (sample, Jacobian; 1 without ``jac``)."""
    fu = ti.floor(u)
    fv = ti.floor(v)
    au = u - fu
    av = v - fv
    wu = _cr_weights(au)
    wv = _cr_weights(av)
    m = n - 1
    i0 = ti.cast(fu, ti.i32) - 1
    j0 = ti.cast(fv, ti.i32) - 1
    r = vec4(0.0)
    # the displacement's taps (Dx, Dy) of the stencil, for the differences
    tx = ti.Matrix.zero(float, 4, 4)
    ty = ti.Matrix.zero(float, 4, 4)
    for b in ti.static(range(4)):
        j = (j0 + b) & m
        row = vec4(0.0)
        for a in ti.static(range(4)):
            i = (i0 + a) & m
            t = vec4(amb[w, i, j, 0], amb[w, i, j, 2], amb[w, i, j, 3], amb[w, i, j, 1])
            if ti.static(jac):
                tx[a, b] = t[1]
                ty[a, b] = t[2]
            row += wu[a] * t
        r += wv[b] * row
    jv = 1.0
    if ti.static(jac):
        # bilinear at (u + du, v + dv): columns 1 + du, 2 + du, rows 1 + dv, 2 + dv
        xp = _bilerp4(tx, 2, 1, au, av) - _bilerp4(tx, 0, 1, au, av)
        yp = _bilerp4(ty, 2, 1, au, av) - _bilerp4(ty, 0, 1, au, av)
        xq = _bilerp4(tx, 1, 2, au, av) - _bilerp4(tx, 1, 0, au, av)
        yq = _bilerp4(ty, 1, 2, au, av) - _bilerp4(ty, 1, 0, au, av)
        jv = (1.0 + xp * inv) * (1.0 + yq * inv) - xq * inv * (yp * inv)
    return r, jv


@ti.func
def _bilerp4(t: ti.template(), a: ti.template(), b: ti.template(), au: float, av: float) -> float:
    """Bilinear sample of the 4 x 4 taps ``t`` between columns a, a + 1 and
    rows b, b + 1 (static) at fractions (au, av)."""
    return (t[a, b] * (1.0 - au) + t[a + 1, b] * au) * (1.0 - av) + (
        t[a, b + 1] * (1.0 - au) + t[a + 1, b + 1] * au
    ) * av


@ti.func
def _wake(
    wake: ti.template(),
    wmeta: ti.template(),
    scene: ti.template(),
    sb: ti.i32,
    nb: ti.i32,
    x: float,
    y: float,
    fast: ti.template(),
) -> vec3:
    """(dz, dx, dy) of the visible boats' wake maps at (x, y), Catmull-Rom
    (continuous slopes: the wake's crests shade without facets), or bilinear
    with ``fast`` (the ``fast`` shading). Each map fades to zero over its
    outer ``TAPER`` texels (no seam where a map ends) and overlapping maps (of
    one wake world: the same waves) are averaged."""
    r = vec3(0.0)
    wsum = 0.0
    m = wake.shape[1]
    for k in range(nb):
        b = ti.cast(scene[sb, HEADER + k * POSE_STRIDE + 7], ti.i32)
        if wmeta[b, WAKE_META.ACTIVE] > 0.0:
            cell = wmeta[b, WAKE_META.CELL]
            u = (x - wmeta[b, WAKE_META.OX]) / cell - 0.5
            v = (y - wmeta[b, WAKE_META.OY]) / cell - 0.5
            edge = ti.min(ti.min(u, v), ti.min(m - 1.0 - u, m - 1.0 - v))
            if edge > 1.0:
                a = ti.min((edge - 1.0) / TAPER, 1.0)
                a = a * a * (3.0 - 2.0 * a)
                if ti.static(fast):
                    i0 = ti.cast(ti.floor(u), ti.i32)
                    j0 = ti.cast(ti.floor(v), ti.i32)
                    au = u - i0
                    av = v - j0
                    s00 = vec3(wake[b, i0, j0, 0], wake[b, i0, j0, 1], wake[b, i0, j0, 2])
                    s10 = vec3(
                        wake[b, i0 + 1, j0, 0], wake[b, i0 + 1, j0, 1], wake[b, i0 + 1, j0, 2]
                    )
                    s01 = vec3(
                        wake[b, i0, j0 + 1, 0], wake[b, i0, j0 + 1, 1], wake[b, i0, j0 + 1, 2]
                    )
                    s11 = vec3(
                        wake[b, i0 + 1, j0 + 1, 0],
                        wake[b, i0 + 1, j0 + 1, 1],
                        wake[b, i0 + 1, j0 + 1, 2],
                    )
                    r += a * (
                        (s00 * (1.0 - au) + s10 * au) * (1.0 - av)
                        + (s01 * (1.0 - au) + s11 * au) * av
                    )
                else:
                    fu = ti.floor(u)
                    fv = ti.floor(v)
                    wu = _cr_weights(u - fu)
                    wv = _cr_weights(v - fv)
                    i0 = ti.cast(fu, ti.i32) - 1
                    j0 = ti.cast(fv, ti.i32) - 1
                    s = vec3(0.0)
                    for jb in ti.static(range(4)):
                        row = vec3(0.0)
                        for ia in ti.static(range(4)):
                            i = i0 + ia
                            j = j0 + jb
                            row += wu[ia] * vec3(
                                wake[b, i, j, 0], wake[b, i, j, 1], wake[b, i, j, 2]
                            )
                        s += wv[jb] * row
                    r += a * s
                wsum += a
    return r / ti.max(wsum, 1.0)


@ti.func
def _wake_strength(
    wake: ti.template(),
    wmeta: ti.template(),
    scene: ti.template(),
    sb: ti.i32,
    nb: ti.i32,
    x: float,
    y: float,
) -> float:
    """Foam source strength of the wake at (x, y), m: the largest over the
    visible boats' maps of ``|dz| + 0.5 m |grad dz|`` (bilinear texels and
    central differences; 0 outside every map)."""
    r = 0.0
    m = wake.shape[1]
    for k in range(nb):
        b = ti.cast(scene[sb, HEADER + k * POSE_STRIDE + 7], ti.i32)
        if wmeta[b, WAKE_META.ACTIVE] > 0.0:
            cell = wmeta[b, WAKE_META.CELL]
            u = (x - wmeta[b, WAKE_META.OX]) / cell - 0.5
            v = (y - wmeta[b, WAKE_META.OY]) / cell - 0.5
            if u >= 1.0 and v >= 1.0 and u < m - 2.0 and v < m - 2.0:
                i0 = ti.cast(ti.floor(u), ti.i32)
                j0 = ti.cast(ti.floor(v), ti.i32)
                au = u - i0
                av = v - j0
                z00 = wake[b, i0, j0, 0]
                z10 = wake[b, i0 + 1, j0, 0]
                z01 = wake[b, i0, j0 + 1, 0]
                z11 = wake[b, i0 + 1, j0 + 1, 0]
                dz = (z00 * (1.0 - au) + z10 * au) * (1.0 - av) + (z01 * (1.0 - au) + z11 * au) * av
                gx = ((z10 - z00) * (1.0 - av) + (z11 - z01) * av) / cell
                gy = ((z01 - z00) * (1.0 - au) + (z11 - z10) * au) / cell
                r = ti.max(r, ti.abs(dz) + 0.5 * ti.sqrt(gx * gx + gy * gy))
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
    sb: ti.i32,
    nb: ti.i32,
    x: float,
    y: float,
    fast: ti.template(),
) -> vec4:
    """Total surface at the *undisplaced* point (x, y): (h, Dx, Dy, wake dz)
    at the frame's time (the ambient h extrapolated from its maps' time by
    ``SCENE.AMBTAU`` dh/dt, as the hull reads it within a control step);
    ``fast``: bilinear samples of both maps (the ``fast`` shading), else the
    ambient map's cubic one."""
    r, _ = _surf_jac(amb, w, n, scale, calm, wake, wmeta, scene, sb, nb, x, y, fast, False)
    return r


@ti.func
def _surf_jac(
    amb: ti.template(),
    w: ti.i32,
    n: ti.i32,
    scale: float,
    calm: ti.i32,
    wake: ti.template(),
    wmeta: ti.template(),
    scene: ti.template(),
    sb: ti.i32,
    nb: ti.i32,
    x: float,
    y: float,
    fast: ti.template(),
    jac: ti.template(),
):
    """:func:`_surf` and, with ``jac`` (static; the full shading), the
    whitecap Jacobian over one texel at (x, y) from the cubic sample's own
    texels (see :func:`_amb_cubic_jac`). Returns (surface, Jacobian; 1
    without ``jac`` or an ambient sea)."""
    r = vec4(0.0)
    jv = 1.0
    if calm == 0:
        tau = scene[sb, SCENE.AMBTAU]
        if ti.static(fast):
            a = _amb(amb, w, n, x * scale, y * scale)
            r = vec4(a[0] + tau * a[1], a[2], a[3], 0.0)
        else:
            a, jv = _amb_cubic_jac(amb, w, n, x * scale, y * scale, 0.5 * scale, jac)
            r = vec4(a[0] + tau * a[3], a[1], a[2], 0.0)
    if nb > 0:
        wk = _wake(wake, wmeta, scene, sb, nb, x, y, fast)
        r += vec4(wk[0], wk[1], wk[2], wk[0])
    return r, jv


@ti.func
def _water_colour(
    scene: ti.template(),
    sb: ti.i32,
    d: vec3,
    nrm: vec3,
    ha: float,
    wz: float,
    under: vec3,
    a: float,
) -> vec4:
    """The water's colour (no foam, overlays or fog) seen along ``d`` where
    its normal is ``nrm``, ``ha`` m above the mean (ambient) with ``wz`` m of
    wake: Schlick Fresnel sky reflection, depth tint, Beckmann sun glitter;
    ``a`` > 0 blends ``under`` (a submerged hull or pole seen through the
    water) into the body colour with that weight. Returns (r, g, b, Fresnel
    term)."""
    sun = _v3(scene, sb, SCENE.SUN)
    cosv = ti.max(-d.dot(nrm), 0.0)
    f0s = scene[sb, SCENE.F0]
    c1 = 1.0 - cosv
    fres = f0s + (1.0 - f0s) * c1 * c1 * c1 * c1 * c1
    r = d - 2.0 * d.dot(nrm) * nrm
    r.z = ti.abs(r.z)
    refl = _sky(scene, sb, r, 0)
    crest = ti.min(
        ti.max(0.5 + ha * scene[sb, SCENE.CREST] + wz * scene[sb, SCENE.WAKECREST], 0.0), 1.0
    )
    diff = 0.5 + 0.5 * ti.max(nrm.dot(sun), 0.0)
    body = _v3(scene, sb, SCENE.DEEP) + _v3(scene, sb, SCENE.SCATTER) * (0.25 + 0.75 * crest) * diff
    if a > 0.0:
        body = body * (1.0 - a) + under * a
    col = body * (1.0 - fres) + refl * fres + _sun_specular(scene, sb, d, nrm, fres)
    return vec4(col[0], col[1], col[2], fres)


@ti.func
def _whitecap(
    amb: ti.template(), w: ti.i32, n: ti.i32, scale: float, x: float, y: float, step: float
) -> float:
    """Jacobian ``J = (1 + dDx/dx)(1 + dDy/dy) - dDx/dy dDy/dx`` of the choppy
    displacement at the undisplaced point (x, y), differenced over ``step`` m
    (at least a map cell: the pixel footprint filters distant crests); J < 1
    where the surface is compressed, J <= 0 where it folds (a breaking crest)."""
    e = step * scale
    u = x * scale
    v = y * scale
    ax = _amb(amb, w, n, u + e, v) - _amb(amb, w, n, u - e, v)
    ay = _amb(amb, w, n, u, v + e) - _amb(amb, w, n, u, v - e)
    inv = 0.5 / step
    jxx = ax[2] * inv
    jyx = ax[3] * inv
    jxy = ay[2] * inv
    jyy = ay[3] * inv
    return (1.0 + jxx) * (1.0 + jyy) - jxy * jyx


@ti.func
def _whitecap_cover(scene: ti.template(), sb: ti.i32, jac: float) -> float:
    """Whitecap cover in [0, 1] of a Jacobian ``jac`` (:func:`_whitecap`):
    frame ``sb``'s ramp from ``SCENE.WCAP`` (J at no cover) to ``SCENE.WCAP
    + 1`` (J at full cover)."""
    return ti.min(
        ti.max(
            (scene[sb, SCENE.WCAP] - jac) / (scene[sb, SCENE.WCAP] - scene[sb, SCENE.WCAP + 1]),
            0.0,
        ),
        1.0,
    )


@ti.func
def _tonemap(scene: ti.template(), sb: ti.i32, c: vec3) -> vec3:
    """Linear below the shoulder, then an exponential roll-off that never
    reaches 1 (no clipped, blown-out highlights)."""
    s0 = scene[sb, SCENE.SHOULDER]
    r = vec3(0.0)
    for k in ti.static(range(3)):
        x = ti.max(c[k], 0.0)
        if x > s0:
            x = s0 + (0.97 - s0) * (1.0 - ti.exp(-(x - s0) / (0.97 - s0)))
        r[k] = x
    return r


@ti.func
def _sun_specular(scene: ti.template(), sb: ti.i32, d: vec3, nrm: vec3, fres: float) -> vec3:
    """Sun glitter: a Beckmann lobe of slope variance ``SCENE.ROUGH`` (the
    sub-pixel roughness no map resolves) around the half vector, weighted by
    the Fresnel term and capped at ``SCENE.SPECMAX``."""
    sun = _v3(scene, sb, SCENE.SUN)
    spec = 0.0
    if nrm.dot(sun) > 0.0:
        h = sun - d
        c = ti.max(nrm.dot(h) * ti.rsqrt(h.dot(h)), 1e-3)
        c2 = c * c
        s2 = scene[sb, SCENE.ROUGH]
        ic2 = 1.0 / c2
        tan2 = (1.0 - c2) * ic2
        # beyond tan2 = 40 s2 the lobe is below exp(-40) (under 1e-6 of white
        # for any roughness and gain): not worth its exp
        if tan2 < 40.0 * s2:
            dist = ti.exp(-tan2 / s2) * (ic2 * ic2) / (3.14159265 * s2)
            cosv = ti.max(-d.dot(nrm), 0.05)
            spec = ti.min(
                scene[sb, SCENE.SPEC] * fres * dist / (4.0 * cosv), scene[sb, SCENE.SPECMAX]
            )
    return _v3(scene, sb, SCENE.SUNCOL) * spec


@ti.func
def _hull_shade(
    scene: ti.template(), sb: ti.i32, alb: vec3, nrm: vec3, p: vec3, d: vec3, zs: float, wet: float
) -> vec3:
    """A hull point ``p`` with albedo ``alb`` and normal ``nrm`` (facing the
    eye along ``d``), the water surface at ``zs`` (m) beside it: Lambert +
    ambient + a Blinn-Phong sun highlight; wet (darker, glossier) below
    ``zs + SCENE.WETBAND`` scaled by ``wet``, a light line where it meets the water."""
    sun = _v3(scene, sb, SCENE.SUN)
    amb_l = scene[sb, SCENE.AMBIENT]
    dz = p.z - zs
    band = scene[sb, SCENE.WETBAND]
    wetness = 0.0
    if dz < 0.0:
        wetness = 1.0
    elif dz < band:
        wetness = (1.0 - dz / band) * wet
    a = alb * (1.0 - (1.0 - scene[sb, SCENE.WETDARK]) * wetness)
    lam = amb_l + (1.0 - amb_l) * ti.max(nrm.dot(sun), 0.0)
    h = (sun - d).normalized()
    shine = scene[sb, SCENE.HULLSHINE] * (1.0 + 3.0 * wetness)
    spec = scene[sb, SCENE.HULLSPEC] * (1.0 + wetness) * ti.pow(ti.max(nrm.dot(h), 0.0), shine)
    c = a * lam + _v3(scene, sb, SCENE.SUNCOL) * spec
    if ti.abs(dz) < scene[sb, SCENE.WLWIDTH]:
        c = c * 0.35 + _v3(scene, sb, SCENE.FOAMCOL) * 0.65 * lam
    return c


@ti.func
def _foam_sample(
    foam: ti.template(), ftag: ti.template(), scene: ti.template(), sb: ti.i32, x: float, y: float
) -> float:
    """Bilinear sample of the foam window at world (x, y) (0 outside it)."""
    f = foam.shape[1]
    fs = ti.cast(scene[sb, SCENE.FSLOT], ti.i32)
    cell = scene[sb, SCENE.FOAMCELL]
    u = (x - scene[sb, SCENE.FOAMORIG]) / cell - 0.5
    v = (y - scene[sb, SCENE.FOAMORIG + 1]) / cell - 0.5
    r = 0.0
    if u >= 0.0 and v >= 0.0 and u < f - 1.0 and v < f - 1.0:
        i0 = ti.cast(ti.floor(u), ti.i32)
        j0 = ti.cast(ti.floor(v), ti.i32)
        au = u - i0
        av = v - j0
        # texel (i, j) of the window is world cell o + (i, j), stored at
        # (o + (i, j)) mod f in the toroidal store; a texel whose tag is
        # another cell has not been written since it entered the window: 0
        # (o mod f depends on the frame only; 0 <= i0 <= f - 2, so one
        # subtraction wraps o mod f + i0: no integer division per pixel)
        oi = ti.cast(ti.floor(scene[sb, SCENE.FOAMORIG] / cell + 0.5), ti.i32)
        oj = ti.cast(ti.floor(scene[sb, SCENE.FOAMORIG + 1] / cell + 0.5), ti.i32)
        ci = oi + i0
        cj = oj + j0
        a0 = ti.raw_mod(oi, f)
        b0 = ti.raw_mod(oj, f)
        if a0 < 0:
            a0 += f
        if b0 < 0:
            b0 += f
        a0 += i0
        b0 += j0
        if a0 >= f:
            a0 -= f
        if b0 >= f:
            b0 -= f
        a1 = a0 + 1
        b1 = b0 + 1
        if a1 == f:
            a1 = 0
        if b1 == f:
            b1 = 0
        g00 = _foam_texel(foam, ftag, fs, a0, b0, ci, cj)
        g10 = _foam_texel(foam, ftag, fs, a1, b0, ci + 1, cj)
        g01 = _foam_texel(foam, ftag, fs, a0, b1, ci, cj + 1)
        g11 = _foam_texel(foam, ftag, fs, a1, b1, ci + 1, cj + 1)
        r = ((g00 * (1.0 - au) + g10 * au) * (1.0 - av) + (g01 * (1.0 - au) + g11 * au) * av) * (
            scene[sb, SCENE.FOAMSCALE]
        )
    return ti.min(r, 1.0)


@ti.func
def _foam_texel(
    foam: ti.template(), ftag: ti.template(), fs: ti.i32, a: ti.i32, b: ti.i32, ci, cj
) -> float:
    """Stored texel (a, b) of foam slot ``fs`` if it holds world cell (ci, cj), else 0."""
    g = 0.0
    if ftag[fs, a, b, 0] == ci and ftag[fs, a, b, 1] == cj:
        g = foam[fs, a, b]
    return g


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
def _sky(scene: ti.template(), sb: ti.i32, d: vec3, disc: ti.template()) -> vec3:
    """Sky colour along d; ``disc`` 1: with the sun's disc, 0: without (the
    water reflects the sun through :func:`_sun_specular` instead)."""
    z = ti.max(d.z, 0.0)
    g = 1.0 - (1.0 - z) ** 3
    c = _v3(scene, sb, SCENE.HORIZON) * (1.0 - g) + _v3(scene, sb, SCENE.ZENITH) * g
    cs = ti.max(d.dot(_v3(scene, sb, SCENE.SUN)), 0.0)
    c2 = cs * cs
    c4 = c2 * c2
    glow = c4 * c4 * 0.12
    if ti.static(disc == 1):
        if cs > 0.985:
            glow += ti.exp(900.0 * (cs - 1.0)) * 3.0
    return c + _v3(scene, sb, SCENE.SUNCOL) * glow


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
def _marker_hit(
    scene: ti.template(), sb: ti.i32, o: ti.i32, e: vec3, d: vec3, pixang: float
) -> vec4:
    """The waypoint buoy / pole of the scene row's marker at offset ``o``
    (``WP_STRIDE`` floats) hit along the ray from ``e`` along ``d``: (t, r,
    g, b) (t = INF: missed). The caller checks the marker's screen box."""
    best = vec4(INF, 0.0, 0.0, 0.0)
    sun = _v3(scene, sb, SCENE.SUN)
    amb_l = scene[sb, SCENE.AMBIENT]
    c = vec3(scene[sb, o], scene[sb, o + 1], scene[sb, o + 2])
    st = ti.cast(scene[sb, o + 3], ti.i32)
    dist = (c - e).norm()
    grow = dist * pixang * 0.8  # keep markers at least ~1.5 px wide
    rb = ti.max(scene[sb, SCENE.BUOYR], grow)
    rp = ti.max(scene[sb, SCENE.POLER], grow)
    top = c.z + scene[sb, SCENE.POLEH]
    alb = _v3(scene, sb, SCENE.WPPENDING)
    if st == 1:
        alb = _v3(scene, sb, SCENE.WPACTIVE)
    elif st == 2:
        alb = _v3(scene, sb, SCENE.WPDONE)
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
    if t_hit < INF:
        lam = amb_l + (1.0 - amb_l) * ti.max(nrm.dot(sun), 0.0)
        best = vec4(t_hit, alb[0] * lam, alb[1] * lam, alb[2] * lam)
    return best


@ti.func
def _raster(
    zbuf: ti.template(),
    sb: ti.i32,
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
    perspective-correct depth, 64-bit key; ``sb``: the frame of the batch = depth bits << 32 | tid)."""
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    if ti.abs(area) > 1e-12:
        ia = 1.0 / area
        iz0 = 1.0 / z0
        iz1 = 1.0 / z1
        iz2 = 1.0 / z2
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
                    zc = 1.0 / (b0 * iz0 + b1 * iz1 + b2 * iz2)
                    bits = ti.bit_cast(ti.cast(zc, ti.f32), ti.i32)
                    key = (ti.cast(bits, ti.i64) << 32) | ti.cast(tid, ti.i64)
                    ti.atomic_min(zbuf[sb, layer, j, i], key)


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
