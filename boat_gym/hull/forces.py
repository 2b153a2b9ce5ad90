"""Hull-water forces (spec section 3) and the fused per-boat physics substep.

One call of :func:`boat_substep` advances one boat by one physics step:

1. read the water surface (ambient + wake) under every hull vertex from the
   boat's surface window, sampled once per control step by
   :func:`physics_step` (:mod:`boat_gym.hull.window`; with
   ``surface_window_cell = None`` every vertex is sampled directly through
   :func:`boat_gym.water.surface.surface_sample`);
2. clip every hull triangle against it (:mod:`boat_gym.hull.immersion`),
   storing the submerged triangles, each triangle's submerged area and
   centre velocity (double-buffered), and the slamming force;
3. buoyancy, viscous (ITTC-1957) and pressure drag on every submerged
   triangle, its crossflow drag when ``CFG.CROSS`` > 0 and the transom's form
   drag in sternway when ``CFG.TRANSOM`` > 0; engine thrust at the stern,
   gravity at the centre of mass;
4. semi-implicit Euler integration (:mod:`boat_gym.dynamics`) with a
   blow-up guard.

Array layouts (all float unless noted; B boats, V vertices, T triangles):

- ``state (B, 13)``: see :mod:`boat_gym.world`.
- ``bp (B, BP.size)``: per-boat parameters, the :class:`~boat_gym.layout.Layout` ``BP`` below.
- ``cfg (CFG.size,)``: physics constants, the layout ``CFG``.
- ``out (B, OUT.size)``: forces averaged over the control step (world (3,)
  vectors in N, torque in N m about the centre of mass) and diagnostics, the
  layout ``OUT``.
- ``sub (B, 2T, 12)``, ``scratch (B, V, 4)``.
- ``tribuf (B, 2, T, 4)``: per hull triangle, double-buffered (this step at
  ``[parity]``, the previous at ``[1 - parity]``): the smoothed swept-volume
  rate (m^3/s), the submerged area A_j (m^2), the speed of the triangle's
  centre through the water |v_j| (m/s) and the slamming rate Gamma_j (m/s^2).

Slamming (spec 3.4 with a physical time scale tau = ``CFG.SLAMT`` in place of
dt, see docs/physics.md): the swept-volume rate V_j = A_j |v_j| is smoothed
by a first-order filter of time constant tau (``CFG.SLAMA`` = 1 - exp(-dt/tau),
the filter's exact step), Gamma_j = (V_j - Vbar_j) / (S_j tau) is its rate of
change, F_stop = -m v_j (2 A_j / S_b) / tau. With ``CFG.SLAMT = dt`` and
``CFG.SLAMA = 1`` this is the thesis's one-step form.
"""

import numpy as np
import taichi as ti

from boat_gym.dynamics import integrate, is_finite_state, quat_to_mat
from boat_gym.hull.immersion import clip_triangle, triangle_h_moment
from boat_gym.hull.window import fill_window, window_sample
from boat_gym.layout import Layout
from boat_gym.spread import spread

#: the physics constants ``cfg (CFG.size,)``, packed by :func:`constants_row`
#: from a :class:`boat_gym.config.PhysicsConfig` (0/1 flags switch force terms)
CFG = Layout(
    "physics constants",
    (
        ("DT", 1, "physics step, s"),
        ("RHO", 1, "water density, kg/m^3"),
        ("G", 1, "gravity, m/s^2"),
        ("NU", 1, "kinematic viscosity, m^2/s"),
        ("CPD1", 1, "linear pressure-drag coefficient C_PD1, N s/m^3"),
        ("CPD2", 1, "quadratic pressure-drag coefficient C_PD2, N s^2/m^4"),
        ("FP", 1, "pressure-drag falloff exponent f_P"),
        ("CSD1", 1, "linear suction-drag coefficient C_SD1, N s/m^3"),
        ("CSD2", 1, "quadratic suction-drag coefficient C_SD2, N s^2/m^4"),
        ("FS", 1, "suction-drag falloff exponent f_S"),
        ("GMAX", 1, "slamming rate of full force Gamma_max, m/s^2"),
        ("PSLAM", 1, "slamming ramp exponent p"),
        ("RNMIN", 1, "Reynolds number floor of the ITTC-1957 line"),
        ("VMAX", 1, "blow-up guard: largest speed, m/s"),
        ("BUOY", 1, "buoyancy on (1) or off (0)"),
        ("FULL", 1, "full pressure-vector buoyancy (1) or vertical only (0)"),
        ("VISC", 1, "viscous drag on (1) or off (0)"),
        ("PRESS", 1, "pressure drag on (1) or off (0)"),
        ("SLAM", 1, "slamming on (1) or off (0)"),
        ("SB", 1, "hull surface area S_b, m^2"),
        ("SLAMT", 1, "slamming time scale tau, s"),
        ("SLAMA", 1, "slamming filter step 1 - exp(-dt / tau)"),
        ("REACH", 1, "the hull's largest distance from its centre of mass, m"),
        ("WCELL", 1, "surface-window cell, m (0: sample every vertex directly)"),
        ("CROSS", 1, "crossflow drag coefficient C_D (0: off)"),
        ("TRANSOM", 1, "transom form-drag coefficient C_T (0: off)"),
    ),
)

#: per-boat parameters ``bp (B, BP.size)``, body axes
BP = Layout(
    "per-boat parameters",
    (
        ("MASS", 1, "mass, kg"),
        ("I", 9, "inertia tensor about the centre of mass, row-major, kg m^2"),
        ("IINV", 9, "its inverse, 1/(kg m^2)"),
        ("TP", 3, "thrust point, body frame, m"),
        ("TMAX", 1, "full-ahead thrust, N"),
        ("REV", 1, "astern thrust as a fraction of TMAX"),
        ("RUD", 1, "largest rudder (thrust) angle, rad"),
        ("CUR", 2, "surface current (vx, vy), world frame, m/s"),
        ("DCOM", 3, "centre-of-mass shift from the mesh's nominal one, m"),
    ),
    size=32,
)

#: the force terms of ``out`` (world frame, N, averaged over the control
#: step), each with the name :meth:`boat_gym.world.World.forces` gives it
FORCE_FIELDS = {
    "BUOY": "buoyancy",
    "VISC": "viscous",
    "PRESS": "pressure",
    "SLAM": "slamming",
    "THRUST": "thrust",
    "GRAV": "gravity",
    "CROSS": "crossflow",
    "TRANSOM": "transom",
}
FORCE_NAMES = tuple(FORCE_FIELDS.values())
#: the vectors of ``out`` in order: the force terms, their sum and the torque
#: about the centre of mass (N m)
OUT_VECTORS = (*FORCE_FIELDS, "FORCE", "TORQUE")
NVEC = len(OUT_VECTORS)

#: per-boat outputs ``out (B, OUT.size)``: the force vectors, then diagnostics
OUT = Layout(
    "per-boat outputs",
    tuple((name, 3, f"{name.lower()} vector, world frame") for name in OUT_VECTORS)
    + (
        ("VOLUME", 1, "submerged volume, m^3"),
        ("WETTED", 1, "wetted area, m^2"),
        ("LWL", 1, "waterline length, m"),
        ("STATUS", 1, "0 ok, 1 blow-up (non-finite or too fast)"),
        (
            "HPOT",
            1,
            "integral of h over the submerged volume, m^4 (hydrostatic potential / (-rho g))",
        ),
        ("PROP", 1, "1 when the thrust point was under water"),
        ("CF", 1, "ITTC-1957 C_f used"),
        ("NSUB", 1, "number of submerged triangles (last substep)"),
    ),
)


#: the diagnostics of ``out`` zeroed (with the force vectors) when a boat
#: blows up; STATUS and NSUB (the wake reads it) stay
_ZEROED_AT_BLOW_UP = tuple(
    getattr(OUT, k) for k in ("VOLUME", "WETTED", "LWL", "HPOT", "PROP", "CF")
)


def constants_row(p, hull_area: float, reach: float) -> np.ndarray:
    """The ``cfg`` row (:data:`CFG`) of a :class:`boat_gym.config.PhysicsConfig`
    ``p`` for a hull of surface area ``hull_area`` (m^2) and ``reach`` (m)."""
    if p.slam_time is None:  # the thesis's one-step form: tau = dt, no smoothing
        slam_t, slam_a = p.dt, 1.0
    else:
        slam_t, slam_a = p.slam_time, -np.expm1(-p.dt / p.slam_time)
    return CFG.pack(
        {
            "DT": p.dt,
            "RHO": p.rho,
            "G": p.gravity,
            "NU": p.nu,
            "CPD1": p.c_pd1,
            "CPD2": p.c_pd2,
            "FP": p.f_p,
            "CSD1": p.c_sd1,
            "CSD2": p.c_sd2,
            "FS": p.f_s,
            "GMAX": p.slam_gamma_max,
            "PSLAM": p.slam_power,
            "RNMIN": p.reynolds_min,
            "VMAX": p.max_speed,
            "BUOY": float(p.buoyancy),
            "FULL": float(p.buoyancy_full_vector),
            "VISC": float(p.viscous),
            "PRESS": float(p.pressure_drag),
            "SLAM": float(p.slamming),
            "SB": hull_area,
            "SLAMT": slam_t,
            "SLAMA": slam_a,
            "REACH": reach,
            "WCELL": 0.0 if p.surface_window_cell is None else p.surface_window_cell,
            "CROSS": p.crossflow_drag,
            "TRANSOM": p.transom_drag,
        }
    )


#: a triangle belongs to the transom when its outward normal is within
#: arccos(0.9) = 26 degrees of the hull's aft axis (n . x_b <= -0.9)
TRANSOM_COS = 0.9

SUB_W = 12  # floats per submerged-triangle row


@ti.func
def _vec3(a: ti.template(), b: ti.i32, i: ti.i32) -> ti.math.vec3:
    return ti.math.vec3(a[b, i], a[b, i + 1], a[b, i + 2])


@ti.func
def _mat3(a: ti.template(), b: ti.i32, i: ti.i32) -> ti.math.mat3:
    m = ti.math.mat3(0.0)
    for r, c in ti.static(ti.ndrange(3, 3)):
        m[r, c] = a[b, i + 3 * r + c]
    return m


@ti.func
def ittc1957(rn: float, rn_min: float) -> float:
    """ITTC-1957 friction line C_f = 0.075 / (log10 Rn - 2)^2, at max(Rn, rn_min)."""
    r = ti.max(rn, rn_min)
    d = ti.log(r) / ti.log(10.0) - 2.0
    return 0.075 / (d * d)


@ti.func
def fast_pow(x: float, e: float) -> float:
    """x^e for x >= 0, with the common exponents 0.5, 1 and 2 done without exp/log."""
    r = 0.0
    if e == 0.5:
        r = ti.sqrt(x)
    elif e == 1.0:
        r = x
    elif e == 2.0:
        r = x * x
    elif x > 0.0:
        r = ti.pow(x, e)
    return r


@ti.func
def viscous_force(
    n: ti.math.vec3, vr: ti.math.vec3, area: float, cf: float, rho: float
) -> ti.math.vec3:
    """Skin friction on one submerged triangle (spec 3.2): 1/2 rho C_f S |v|^2
    along minus the tangential flow direction; zero when the flow is normal
    to the triangle or the triangle is at rest relative to the water."""
    f = ti.math.vec3(0.0)
    vmag = vr.norm()
    vt = vr - n * n.dot(vr)
    vtn = vt.norm()
    if vmag > 1e-9 and vtn > 1e-9 * vmag:
        f = 0.5 * rho * cf * area * vmag * vmag * (-vt / vtn)
    return f


@ti.func
def pressure_drag(
    n: ti.math.vec3, vr: ti.math.vec3, area: float, cfg: ti.template()
) -> ti.math.vec3:
    """Kerner's pressure (facing the flow) and suction (facing away) drag
    (spec 3.3), with the coefficients C_PD1, C_PD2, f_P, C_SD1, C_SD2, f_S of ``cfg``."""
    f = ti.math.vec3(0.0)
    vmag = vr.norm()
    if vmag > 1e-9:
        cos_t = vr.dot(n) / vmag
        if cos_t >= 0.0:
            f = (
                -(cfg[CFG.CPD1] * vmag + cfg[CFG.CPD2] * vmag * vmag)
                * area
                * fast_pow(cos_t, cfg[CFG.FP])
                * n
            )
        else:
            f = (
                (cfg[CFG.CSD1] * vmag + cfg[CFG.CSD2] * vmag * vmag)
                * area
                * fast_pow(-cos_t, cfg[CFG.FS])
                * n
            )
    return f


@ti.func
def crossflow_drag(
    n: ti.math.vec3, vr: ti.math.vec3, area: float, side: ti.math.vec3, cd: float, rho: float
) -> ti.math.vec3:
    """Crossflow drag on one submerged triangle (docs/physics.md, Forces):
    the sectional drag of the hull in sway, -1/2 rho C_D (A |n . y|) v_y |v_y| y,
    with y the body's starboard-to-port axis ``side``, v_y = v_r . y the
    lateral flow and A |n . y| the triangle's area projected on the hull's
    centre plane. Only triangles facing the lateral flow (n . y and v_y of one
    sign) carry it, so the sum over a hull is C_D times its lateral projected
    area, once, and a boat running straight ahead feels none."""
    f = ti.math.vec3(0.0)
    vy = vr.dot(side)
    ny = n.dot(side)
    if ny * vy > 0.0:
        f = -0.5 * rho * cd * area * ti.abs(ny) * vy * ti.abs(vy) * side
    return f


@ti.func
def transom_drag(
    n: ti.math.vec3, vr: ti.math.vec3, area: float, fwd: ti.math.vec3, ct: float, rho: float
) -> ti.math.vec3:
    """Form drag of the transom in sternway on one submerged triangle
    (docs/physics.md, Forces): the stagnation pressure 1/2 rho C_T (v_r . n)^2
    on the flat stern when it advances into the water, F = -1/2 rho C_T A
    (v_r . n)^2 n. Only triangles whose outward normal points aft
    (n . x_b <= -TRANSOM_COS, ``fwd`` = x_b) and that meet the flow
    (v_r . n > 0) carry it, so a boat making headway feels none and a flat
    transom of submerged area A_T backing at u feels 1/2 rho C_T A_T u^2."""
    f = ti.math.vec3(0.0)
    vn = vr.dot(n)
    if n.dot(fwd) <= -TRANSOM_COS and vn > 0.0:
        f = -0.5 * rho * ct * area * vn * vn * n
    return f


@ti.func
def hydrostatic_load(
    ra: ti.math.vec3,
    rb: ti.math.vec3,
    rc: ti.math.vec3,
    ha: float,
    hb: float,
    hc: float,
    area: float,
    n: ti.math.vec3,
    cfg: ti.template(),
):
    """Hydrostatic force and its exact moment on one submerged (sub-)triangle
    (spec 3.1). ``ra, rb, rc`` are the vertices relative to the moment's
    reference point, ``ha, hb, hc`` their heights above the surface. The
    pressure rho g max(-h, 0) is linear over the triangle, so

        F = -n A (p_a + p_b + p_c) / 3,
        M = -(integral of p r dA) x n,
        integral of p r dA = A / 12 [(p_a + p_b + p_c)(r_a + r_b + r_c) + sum p_i r_i].

    With ``buoyancy_full_vector`` off only the vertical part of the pressure
    load is kept, for the force and the moment alike (n -> (0, 0, n_z))."""
    rg = cfg[CFG.RHO] * cfg[CFG.G]
    pa = rg * ti.max(-ha, 0.0)
    pb = rg * ti.max(-hb, 0.0)
    pc = rg * ti.max(-hc, 0.0)
    ps = pa + pb + pc
    ipr = area / 12.0 * (ps * (ra + rb + rc) + pa * ra + pb * rb + pc * rc)
    nv = n
    if cfg[CFG.FULL] <= 0.0:
        nv = ti.math.vec3(0.0, 0.0, n[2])
    return -area * ps / 3.0 * nv, -ipr.cross(nv)


@ti.func
def boat_substep(
    b: ti.i32,
    state: ti.template(),
    bp: ti.template(),
    controls: ti.template(),
    cfg: ti.template(),
    verts: ti.template(),
    faces: ti.template(),
    amb: ti.template(),
    patch: float,
    amb_index: ti.template(),
    wake: ti.template(),
    wmeta: ti.template(),
    win: ti.template(),
    winmeta: ti.template(),
    scratch: ti.template(),
    tribuf: ti.template(),
    sub: ti.template(),
    out: ti.template(),
    parity: ti.i32,
    tau: float,
    weight: float,
    integrate_on: ti.i32,
    write_sub: ti.i32,
):
    dt = cfg[CFG.DT]
    rho = cfg[CFG.RHO]
    g = cfg[CFG.G]
    mass = bp[b, BP.MASS]
    p = _vec3(state, b, 0)
    q = ti.math.vec4(state[b, 3], state[b, 4], state[b, 5], state[b, 6])
    v = _vec3(state, b, 7)
    w = _vec3(state, b, 10)
    R = quat_to_mat(q)
    fwd = ti.math.vec3(R[0, 0], R[1, 0], R[2, 0])
    side = ti.math.vec3(R[0, 1], R[1, 1], R[2, 1])
    dcom = _vec3(bp, b, BP.DCOM)
    cur = ti.math.vec3(bp[b, BP.CUR], bp[b, BP.CUR + 1], 0.0)
    wi = amb_index[b]

    # 1. vertex heights above the surface
    for i in range(verts.shape[0]):
        vb = ti.math.vec3(verts[i, 0], verts[i, 1], verts[i, 2]) - dcom
        pw = R @ vb + p
        s = window_sample(b, win, winmeta, amb, patch, wi, wake, wmeta, pw[0], pw[1], tau)
        scratch[b, i, 0] = pw[0]
        scratch[b, i, 1] = pw[1]
        scratch[b, i, 2] = pw[2]
        scratch[b, i, 3] = pw[2] - s[0]

    # 2. clipping, per-triangle buffers, slamming
    f_slam = ti.math.vec3(0.0)
    t_slam = ti.math.vec3(0.0)
    f_b = ti.math.vec3(0.0)
    f_p = ti.math.vec3(0.0)
    f_c = ti.math.vec3(0.0)
    f_tr = ti.math.vec3(0.0)
    f_vu = ti.math.vec3(0.0)  # skin friction / C_f
    t_vu = ti.math.vec3(0.0)
    torque = ti.math.vec3(0.0)
    lmin = 1e30
    lmax = -1e30
    volume = 0.0
    wetted = 0.0
    hpot = 0.0
    ns = 0
    for j in range(faces.shape[0]):
        i0 = faces[j, 0]
        i1 = faces[j, 1]
        i2 = faces[j, 2]
        h0 = scratch[b, i0, 3]
        h1 = scratch[b, i1, 3]
        h2 = scratch[b, i2, 3]
        if h0 > 0.0 and h1 > 0.0 and h2 > 0.0:
            # dry triangle: nothing submerged; the smoothed swept-volume rate decays
            vbar = 0.0
            if integrate_on != 0:
                vbar = (1.0 - cfg[CFG.SLAMA]) * tribuf[b, 1 - parity, j, 0]
            tribuf[b, parity, j, 0] = vbar
            tribuf[b, parity, j, 1] = 0.0
            tribuf[b, parity, j, 2] = 0.0
            tribuf[b, parity, j, 3] = 0.0
            continue
        p0 = ti.math.vec3(scratch[b, i0, 0], scratch[b, i0, 1], scratch[b, i0, 2])
        p1 = ti.math.vec3(scratch[b, i1, 0], scratch[b, i1, 1], scratch[b, i1, 2])
        p2 = ti.math.vec3(scratch[b, i2, 0], scratch[b, i2, 1], scratch[b, i2, 2])
        cr = (p1 - p0).cross(p2 - p0)
        s_full = 0.5 * cr.norm()
        n = cr / ti.max(cr.norm(), 1e-20)
        m = clip_triangle(p0, p1, p2, h0, h1, h2)
        cnt = ti.cast(m[6, 0], ti.i32)
        a_sub = 0.0
        for k in range(cnt):
            a = ti.math.vec3(m[3 * k, 0], m[3 * k, 1], m[3 * k, 2])
            bb = ti.math.vec3(m[3 * k + 1, 0], m[3 * k + 1, 1], m[3 * k + 1, 2])
            c3 = ti.math.vec3(m[3 * k + 2, 0], m[3 * k + 2, 1], m[3 * k + 2, 2])
            ha = m[3 * k, 3]
            hb = m[3 * k + 1, 3]
            hc = m[3 * k + 2, 3]
            area = 0.5 * (bb - a).cross(c3 - a).norm()
            if area > 0.0:
                c = (a + bb + c3) / 3.0
                depth = ti.max(-(ha + hb + hc) / 3.0, 0.0)
                vel = v + w.cross(c - p)
                if write_sub != 0:
                    row = ti.Vector(
                        [
                            c[0],
                            c[1],
                            c[2],
                            n[0],
                            n[1],
                            n[2],
                            area,
                            vel[0],
                            vel[1],
                            vel[2],
                            depth,
                            ti.cast(j, float),
                        ]
                    )
                    for e in ti.static(range(SUB_W)):
                        sub[b, ns, e] = row[e]
                ns += 1
                # pressure forces on this submerged triangle; skin friction is
                # summed without C_f (it needs the waterline length, known only
                # after the loop) and scaled once below: the result is the same
                vr = vel - cur
                if cfg[CFG.BUOY] > 0.0:
                    fb, tb = hydrostatic_load(a - p, bb - p, c3 - p, ha, hb, hc, area, n, cfg)
                    f_b += fb
                    torque += tb
                if cfg[CFG.PRESS] > 0.0:
                    fp = pressure_drag(n, vr, area, cfg)
                    f_p += fp
                    # drag loads are not linear over the triangle: centroid rule
                    torque += (c - p).cross(fp)
                if cfg[CFG.CROSS] > 0.0:
                    fc = crossflow_drag(n, vr, area, side, cfg[CFG.CROSS], rho)
                    f_c += fc
                    torque += (c - p).cross(fc)
                if cfg[CFG.TRANSOM] > 0.0:
                    ftr = transom_drag(n, vr, area, fwd, cfg[CFG.TRANSOM], rho)
                    f_tr += ftr
                    torque += (c - p).cross(ftr)
                if cfg[CFG.VISC] > 0.0:
                    fv = viscous_force(n, vr, area, 1.0, rho)
                    f_vu += fv
                    t_vu += (c - p).cross(fv)
                a_sub += area
                wetted += area
                volume += depth * area * (-n[2])
                hpot += n[2] * 0.5 * area * triangle_h_moment(ha, hb, hc)
                for e in ti.static(range(3)):
                    x_along = (
                        ti.math.vec3(m[3 * k + e, 0], m[3 * k + e, 1], m[3 * k + e, 2]) - p
                    ).dot(fwd)
                    lmin = ti.min(lmin, x_along)
                    lmax = ti.max(lmax, x_along)
        # slamming from the swept-volume rate V_j = A_j |v_j| of the whole hull
        # triangle and its smoothed history (double buffer: [1 - parity] holds
        # the previous step's); an evaluation without integration sets the
        # history to the current state
        cj = (p0 + p1 + p2) / 3.0
        vj = v + w.cross(cj - p) - cur
        speed_j = vj.norm()
        vol_rate = a_sub * speed_j
        vbar_prev = tribuf[b, 1 - parity, j, 0]
        gamma = 0.0
        if s_full > 0.0:
            gamma = (vol_rate - vbar_prev) / (s_full * cfg[CFG.SLAMT])
        vbar = vol_rate
        if integrate_on != 0:
            vbar = vbar_prev + cfg[CFG.SLAMA] * (vol_rate - vbar_prev)
        tribuf[b, parity, j, 0] = vbar
        tribuf[b, parity, j, 1] = a_sub
        tribuf[b, parity, j, 2] = speed_j
        tribuf[b, parity, j, 3] = gamma
        if cfg[CFG.SLAM] > 0.0 and integrate_on != 0 and a_sub > 0.0 and speed_j > 1e-6:
            cos_t = vj.dot(n) / speed_j
            if cos_t >= 0.0:
                f_stop = -mass * vj * (2.0 * a_sub / cfg[CFG.SB]) / cfg[CFG.SLAMT]
                ratio = ti.min(ti.max(gamma / cfg[CFG.GMAX], 0.0), 1.0)
                fs = fast_pow(ratio, cfg[CFG.PSLAM]) * cos_t * f_stop
                f_slam += fs
                t_slam += (cj - p).cross(fs)
    # guard: the slamming impulse of one step never more than stops the boat
    v_rel = v - cur
    imp = f_slam.norm() * dt
    cap = mass * v_rel.norm()
    if imp > cap:
        sc = cap / imp
        f_slam *= sc
        t_slam *= sc

    # 3. skin friction with the ITTC-1957 C_f of this step's waterline length
    l_wl = ti.max(lmax - lmin, 0.0)
    speed = v_rel.norm()
    cf = ittc1957(speed * l_wl / cfg[CFG.NU], cfg[CFG.RNMIN])
    f_v = cf * f_vu
    torque += t_slam + cf * t_vu

    # engine thrust at the stern, only while the thrust point is under water
    tp = R @ (_vec3(bp, b, BP.TP) - dcom) + p
    s_tp = window_sample(b, win, winmeta, amb, patch, wi, wake, wmeta, tp[0], tp[1], tau)
    f_t = ti.math.vec3(0.0)
    prop = 0.0
    if tp[2] <= s_tp[0]:
        prop = 1.0
        thr = controls[b, 0]
        mag = thr * bp[b, BP.TMAX]
        if thr < 0.0:
            mag *= bp[b, BP.REV]
        delta = controls[b, 1] * bp[b, BP.RUD]
        # positive rudder pushes the stern to starboard: the bow turns to port (+yaw)
        f_t = R @ ti.math.vec3(ti.cos(delta), -ti.sin(delta), 0.0) * mag
        torque += (tp - p).cross(f_t)
    f_g = ti.math.vec3(0.0, 0.0, -mass * g)
    f_tot = f_b + f_v + f_p + f_slam + f_t + f_g
    if cfg[CFG.CROSS] > 0.0:
        f_tot += f_c
    if cfg[CFG.TRANSOM] > 0.0:
        f_tot += f_tr

    # 4. integrate
    if integrate_on != 0:
        inertia = _mat3(bp, b, BP.I)
        inertia_inv = _mat3(bp, b, BP.IINV)
        pn, qn, vn, wn = integrate(p, q, v, w, f_tot, torque, mass, inertia, inertia_inv, dt)
        if is_finite_state(pn, qn, vn, wn, cfg[CFG.VMAX]):
            for e in ti.static(range(3)):
                state[b, e] = pn[e]
                state[b, 7 + e] = vn[e]
                state[b, 10 + e] = wn[e]
            for e in ti.static(range(4)):
                state[b, 3 + e] = qn[e]
        else:
            out[b, OUT.STATUS] = 1.0

    vecs = ti.Matrix.rows([f_b, f_v, f_p, f_slam, f_t, f_g, f_c, f_tr, f_tot, torque])
    for r, e in ti.static(ti.ndrange(NVEC, 3)):
        out[b, 3 * r + e] += weight * vecs[r, e]
    out[b, OUT.VOLUME] = volume
    out[b, OUT.WETTED] = wetted
    out[b, OUT.LWL] = l_wl
    out[b, OUT.HPOT] = hpot
    out[b, OUT.PROP] = prop
    out[b, OUT.CF] = cf
    out[b, OUT.NSUB] = ti.cast(ns, float)


@ti.kernel
def physics_step(
    state: ti.types.ndarray(ndim=2),
    bp: ti.types.ndarray(ndim=2),
    controls: ti.types.ndarray(ndim=2),
    cfg: ti.types.ndarray(ndim=1),
    verts: ti.types.ndarray(ndim=2),
    faces: ti.types.ndarray(ndim=2),
    amb: ti.types.ndarray(ndim=4),
    patch: float,
    amb_index: ti.types.ndarray(ndim=1),
    wake: ti.types.ndarray(ndim=4),
    wmeta: ti.types.ndarray(ndim=2),
    win: ti.types.ndarray(ndim=4),
    winmeta: ti.types.ndarray(ndim=2),
    scratch: ti.types.ndarray(ndim=3),
    tribuf: ti.types.ndarray(ndim=4),
    sub: ti.types.ndarray(ndim=3),
    out: ti.types.ndarray(ndim=2),
    nsub: ti.types.ndarray(ndim=1),
    host: ti.types.ndarray(ndim=2),
    mask: ti.types.ndarray(ndim=1),
    substeps: ti.i32,
    parity0: ti.i32,
    tau0: float,
    integrate_on: ti.i32,
    serial: ti.template(),
):
    """Advance every boat by ``substeps`` physics steps (one control step).

    Boats run in parallel; each boat's substeps run in order inside one
    thread, so one launch does the whole control step. A boat whose status
    is non-zero (blown up) is left untouched until it is reset, and so is a
    boat whose ``mask`` entry is 0; the step in which a boat blows up sets
    its status and zeroes its force vectors and diagnostics
    (``_ZEROED_AT_BLOW_UP``), so that they never read NaN. ``controls``
    and ``host`` may be numpy arrays: ``host (B, 13 + OUT.size)`` receives the
    state and the output rows (the one host copy per step).

    The surface under each boat is sampled first, once for the whole step,
    into its window (:mod:`boat_gym.hull.window`); the substeps read it.
    One parallel loop over the boats: a second one (over the window nodes)
    would cost a thread-pool dispatch more than its work at small B; the
    loop is padded (:mod:`boat_gym.spread`) so that the boats share the CPU
    threads.
    ``serial`` (compile-time) runs it on the calling thread instead: for a
    single boat, waking the CPU thread pool costs more than it can share."""
    horizon = substeps * cfg[CFG.DT]
    ti.loop_config(serialize=serial)
    for b, rep in ti.ndrange(state.shape[0], spread(state.shape[0], serial)):
        if rep != 0:
            continue  # the padding (boat_gym.spread)
        if mask[b] != 0 and out[b, OUT.STATUS] == 0.0:
            # the hull's reach from the (possibly shifted) centre of mass
            reach = cfg[CFG.REACH] + _vec3(bp, b, BP.DCOM).norm()
            fill_window(
                b, state, amb, patch, amb_index, wake, wmeta, win, winmeta,
                reach, cfg[CFG.WCELL], horizon, tau0,
            )  # fmt: skip
            for e in range(3 * NVEC):
                out[b, e] = 0.0
            weight = 1.0 / substeps
            for s in range(substeps):
                if out[b, OUT.STATUS] == 0.0:
                    boat_substep(
                        b,
                        state,
                        bp,
                        controls,
                        cfg,
                        verts,
                        faces,
                        amb,
                        patch,
                        amb_index,
                        wake,
                        wmeta,
                        win,
                        winmeta,
                        scratch,
                        tribuf,
                        sub,
                        out,
                        (parity0 + s) % 2,
                        tau0 + s * cfg[CFG.DT],
                        weight,
                        integrate_on,
                        ti.cast(s == substeps - 1, ti.i32),
                    )
            if out[b, OUT.STATUS] != 0.0:
                # blown up in this step: its forces (maybe non-finite, summed
                # before the guard tripped) and diagnostics read zero until
                # the boat is reset; the submerged-triangle count stays
                for e in range(3 * NVEC):
                    out[b, e] = 0.0
                for e in ti.static(_ZEROED_AT_BLOW_UP):
                    out[b, e] = 0.0
        nsub[b] = ti.cast(out[b, OUT.NSUB], ti.i32)
        for e in range(13):
            host[b, e] = state[b, e]
        for e in range(OUT.size):
            host[b, 13 + e] = out[b, e]


@ti.kernel
def reset_rows(
    mask: ti.types.ndarray(ndim=1),
    new_state: ti.types.ndarray(ndim=2),
    state: ti.types.ndarray(ndim=2),
    tribuf: ti.types.ndarray(ndim=4),
    out: ti.types.ndarray(ndim=2),
):
    for b in range(state.shape[0]):
        if mask[b] != 0:
            for e in range(state.shape[1]):
                state[b, e] = new_state[b, e]
            for e in range(out.shape[1]):
                out[b, e] = 0.0
            for k, j, e in ti.ndrange(2, tribuf.shape[2], 4):
                tribuf[b, k, j, e] = 0.0


@ti.kernel
def friction_coefficient_kernel(
    rn: ti.types.ndarray(ndim=1), rn_min: float, out: ti.types.ndarray(ndim=1)
):
    for i in range(rn.shape[0]):
        out[i] = ittc1957(rn[i], rn_min)


@ti.kernel
def triangle_forces_kernel(
    sub: ti.types.ndarray(ndim=3),
    nsub: ti.types.ndarray(ndim=1),
    state: ti.types.ndarray(ndim=2),
    bp: ti.types.ndarray(ndim=2),
    cfg: ti.types.ndarray(ndim=1),
    cf: ti.types.ndarray(ndim=1),
    out: ti.types.ndarray(ndim=3),
):
    """Per-submerged-triangle viscous (out[b, k, 0:3]) and pressure-drag
    (out[b, k, 3:6]) forces from the stored submerged triangles, with the
    same functions the physics step uses (for inspection and tests)."""
    for b, k in ti.ndrange(sub.shape[0], sub.shape[1]):
        if k < nsub[b]:
            n = ti.math.vec3(sub[b, k, 3], sub[b, k, 4], sub[b, k, 5])
            cur = ti.math.vec3(bp[b, BP.CUR], bp[b, BP.CUR + 1], 0.0)
            vr = ti.math.vec3(sub[b, k, 7], sub[b, k, 8], sub[b, k, 9]) - cur
            fv = viscous_force(n, vr, sub[b, k, 6], cf[b], cfg[CFG.RHO])
            fp = pressure_drag(n, vr, sub[b, k, 6], cfg)
            for e in ti.static(range(3)):
                out[b, k, e] = fv[e]
                out[b, k, 3 + e] = fp[e]
