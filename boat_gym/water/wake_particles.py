"""Wave particles (spec 5.1-5.2, after Yuksel): storage, motion, subdivision.

Each wake world owns a fixed-capacity ring buffer of particles. A particle is
one row of ``P[w, s, :]`` (``NP`` floats):

    0, 1  O      origin, m: in the water's frame, the world (x, y) the
                 origin had at world time 0 (the wake drifts with its world's
                 surface current U: the origin is at O + U t at time t)
    2, 3  d      unit direction, world; the reference direction (1, 0) of an
                 isotropic (circular) particle
    4     l0     distance |B - O| of the birth point from the origin, m
                 (so B = O + l0 d)
    5     t_b    birth time, s (world time)
    6     a      amplitude at birth, m; 0 marks a free slot
    7     phi    dispersion angle, rad; 2 pi for a circular wave
    8     t_s    subdivision time, s (known at birth, spec 5.2)
    9     t_d    time its damped amplitude falls below the cull threshold, s

and ``tev[w, s] = min(t_s, t_d)`` (+inf for a free slot); after the ``cap``
slots, ``tev[w, cap + k]`` is a lower bound of the event times of the block of
slots ``k BLOCK .. (k + 1) BLOCK - 1``, so that finding the particles due this
step reads one float per block and one per slot only in the blocks with an
event due. Radius r and speed c are
the same for every particle of a :class:`~boat_gym.water.wake.Wake` (they are
config values, passed to the kernels as scalars).

Position (analytic): ``x(t) = O + U t + (l0 + c (t - t_b)) d``, with U the
world's uniform surface current (the particles move through the water as in
still water, and the water carries them: a Galilean change of frame, exact for
a uniform current); a circular particle (phi = 2 pi) stays at its origin: its ring is smaller than r / (4 pi) until its first
split, far inside the kernel radius r. Damped amplitude:
``a(t) = a exp(-(t - t_b) / tau)`` (tau = damping time; no damping: tau = inf).

Subdivision, all generations due in one step at once: every descendant of
generation k of a particle lies at the same distance ``l_k = 3^(k-1) r / (2 phi)``
from O and so splits at the same time ``tau_k = t_b + (l_k - l0) / c``. A
particle due at time t therefore becomes ``3^g`` particles (g = the number of
generations with tau_k <= t, at most ``MAX_GENERATIONS``) of amplitude
``a(tau_g) / 3^g`` and dispersion ``phi / 3^g``, born at tau_g on its circle at
angles ``theta + (j - (3^g - 1) / 2) phi / 3^g`` about its direction theta
(for g = 1: the parent's position rotated by -phi/3, 0, +phi/3 about O). A
child below the minimum amplitude is dropped (all children of one particle
have the same amplitude).

Ring buffer: new particles (this step's split children first, then each
boat's emission in boat order) are written at the world's next-free index
``head``, which wraps, so the oldest slots are overwritten first. All offsets
come from per-chunk counts and prefix sums, so the result does not depend on
thread scheduling: two runs with the same inputs give identical particles.

The kernels' pieces are ``ti.func``s whose loops run at the top level of the
calling kernel (so every loop is one parallel pass); the kernels themselves
live in :mod:`boat_gym.water.wake`.
"""

import math

import numpy as np
import taichi as ti

from boat_gym.layout import Layout
from boat_gym.spread import spread

__all__ = [
    "NP",
    "PROW",
    "VOLUME_FACTOR",
    "MAX_GENERATIONS",
    "CHUNK",
    "particle_displacement",
    "displacement_numpy",
]

#: one particle record ``P[w, s, :]`` (the module docstring)
PROW = Layout(
    "wave particle",
    (
        ("OX", 1, "origin x, world, m"),
        ("OY", 1, "origin y, world, m"),
        ("DX", 1, "unit direction x, world"),
        ("DY", 1, "unit direction y, world"),
        ("L0", 1, "distance of the birth point from the origin, m"),
        ("TB", 1, "birth time, s (world time)"),
        ("A", 1, "amplitude at birth, m (0: a free slot)"),
        ("PHI", 1, "dispersion angle, rad (2 pi: a circular wave)"),
        ("TS", 1, "subdivision time, s"),
        ("TD", 1, "time its damped amplitude falls below the cull threshold, s"),
    ),
)
#: floats per particle record
NP = PROW.size

#: volume of one particle of unit amplitude and unit radius: pi (1/2 - 2/pi^2)
VOLUME_FACTOR = math.pi * (0.5 - 2.0 / math.pi**2)

#: most generations one particle is split through in one step (3^4 = 81 children)
MAX_GENERATIONS = 4

#: ring slots per chunk of the deterministic split scan
CHUNK = 2048
#: ring slots per block of the split scan's event-time bound (divides CHUNK)
BLOCK = 64

#: smallest dispersion angle of a directed particle, rad (a straight front)
MIN_DISPERSION = 1e-3

#: a dispersion at least this large marks a circular particle
ISOTROPIC = 2.0 * math.pi - 1e-3

#: stands for +inf in f32 kernels (times, s)
T_INF = 1e30

#: per-world integers ``wint[w, :]``, then its per-chunk columns from ``W_CHUNK0``
WINT = Layout(
    "per-world wake counters",
    (
        ("HEAD", 1, "ring head (next free slot)"),
        ("LIVE", 1, "live particles"),
        ("NSPLIT", 1, "split children this step"),
        ("NEW", 1, "new particles this step"),
        ("XN", 1, "particles kept for the map"),
        ("BOAT", 1, "the boat of a one-boat world (-1: several boats; set once)"),
    ),
)
#: first column of wint's per-chunk children counts (then nch due counts, then
#: the split scan's due list: (slot, children count) pairs, CHUNK per chunk)
W_CHUNK0 = WINT.used
#: per-boat integers ``bint[b, :]``
BINT = Layout(
    "per-boat wake integers",
    (
        ("WORLD", 1, "the boat's wake world"),
        ("RANK", 1, "its rank among the boats of that world"),
        ("NEMIT", 1, "particles it emitted this step"),
        ("OFFSET", 1, "first ring slot of its emission this step"),
    ),
)


# ---------------------------------------------------------------------------
# analytic kernel of one particle (eqs. 3.5, 3.6), numpy, for tests and tools


def particle_displacement(p, amplitude: float, radius: float) -> np.ndarray:
    """Displacement of one particle of amplitude ``a`` (m) and radius ``r`` (m).

    Args:
        p: ``(..., 2)`` offsets x - x_i(t) from the particle's position, m.

    Returns:
        ``(..., 3)`` ``[dz, dx, dy]`` in m: eq. 3.5
        ``D = a/2 (cos(pi |p| / r) + 1)`` and eq. 3.6
        ``H = -a sqrt(2)/2 sin(pi |p| / r) (cos(pi |p| / r) + 1) p / |p|``,
        zero for ``|p| >= r``.
    """
    p = np.asarray(p, dtype=np.float64)
    rho = np.hypot(p[..., 0], p[..., 1])
    inside = rho < radius
    s = np.pi * np.minimum(rho, radius) / radius
    cp1 = np.cos(s) + 1.0
    dz = np.where(inside, 0.5 * amplitude * cp1, 0.0)
    h = np.where(inside, -amplitude * math.sqrt(2.0) / 2.0 * np.sin(s) * cp1, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        ux = np.where(rho > 0.0, p[..., 0] / rho, 0.0)
        uy = np.where(rho > 0.0, p[..., 1] / rho, 0.0)
    return np.stack([dz, h * ux, h * uy], axis=-1)


def displacement_numpy(points, positions, amplitudes, radius: float) -> np.ndarray:
    """Summed displacement ``(K, 3)`` ``[dz, dx, dy]`` (m) of particles at
    ``positions`` ``(N, 2)`` with ``amplitudes`` ``(N,)`` at world ``points``
    ``(K, 2)``; a reference for the map (loops over particles in blocks)."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    pos = np.asarray(positions, dtype=np.float64).reshape(-1, 2)
    amp = np.asarray(amplitudes, dtype=np.float64).reshape(-1)
    out = np.zeros((pts.shape[0], 3))
    for k in range(0, pos.shape[0], 256):
        off = pts[:, None, :] - pos[None, k : k + 256, :]
        unit = particle_displacement(off, 1.0, radius)
        out += np.einsum("kn,knc->kc", np.broadcast_to(amp[k : k + 256], off.shape[:2]), unit)
    return out


# ---------------------------------------------------------------------------
# ti.funcs shared by the kernels


@ti.func
def position(
    P: ti.template(), w: ti.i32, s: ti.i32, t: float, c: float, u: ti.math.vec2
) -> ti.math.vec2:
    """World (x, y) of particle (w, s) at time t (s); c: speed, m/s; u: the
    world's surface current, m/s."""
    o = ti.math.vec2(P[w, s, PROW.OX], P[w, s, PROW.OY]) + u * t
    d = ti.math.vec2(P[w, s, PROW.DX], P[w, s, PROW.DY])
    x = o
    if P[w, s, PROW.PHI] < ISOTROPIC:
        x = o + (P[w, s, PROW.L0] + c * (t - P[w, s, PROW.TB])) * d
    return x


@ti.func
def amplitude(P: ti.template(), w: ti.i32, s: ti.i32, t: float, inv_tau: float) -> float:
    """Damped amplitude (m) of particle (w, s) at time t (s)."""
    return P[w, s, PROW.A] * ti.exp(-(t - P[w, s, PROW.TB]) * inv_tau)


@ti.func
def death_time(a: float, tb: float, a_min: float, inv_tau: float) -> float:
    """Time (s) at which |a| exp(-(t - tb) inv_tau) falls below a_min."""
    td = T_INF
    if inv_tau > 0.0 and a_min > 0.0:
        td = tb + ti.log(ti.abs(a) / a_min) / inv_tau
    return td


@ti.func
def split_time(phi: float, l0: float, tb: float, r: float, c: float) -> float:
    """Time (s) at which the arc phi * l reaches r / 2 (eq. of spec 5.2)."""
    ts = T_INF
    if phi >= MIN_DISPERSION * 1.5:
        ts = tb + (r / (2.0 * phi) - l0) / c
    return ts


@ti.func
def write_particle(
    S: ti.template(),
    w: ti.i32,
    k: ti.i32,
    o: ti.math.vec2,
    d: ti.math.vec2,
    l0: float,
    tb: float,
    a: float,
    phi: float,
    r: float,
    c: float,
    a_min: float,
    inv_tau: float,
):
    """Fill record S[w, k] with a new particle (its event times included)."""
    S[w, k, PROW.OX] = o[0]
    S[w, k, PROW.OY] = o[1]
    S[w, k, PROW.DX] = d[0]
    S[w, k, PROW.DY] = d[1]
    S[w, k, PROW.L0] = l0
    S[w, k, PROW.TB] = tb
    S[w, k, PROW.A] = a
    S[w, k, PROW.PHI] = phi
    S[w, k, PROW.TS] = split_time(phi, l0, tb, r, c)
    S[w, k, PROW.TD] = death_time(a, tb, a_min, inv_tau)


@ti.func
def generations(P: ti.template(), w: ti.i32, s: ti.i32, t: float, r: float, c: float) -> ti.i32:
    """Generations g >= 1 that particle (w, s), due by time t, splits through."""
    phi = P[w, s, PROW.PHI]
    l0 = P[w, s, PROW.L0]
    tb = P[w, s, PROW.TB]
    g = 1
    lk = r / (2.0 * phi)
    for _ in range(MAX_GENERATIONS - 1):
        lk *= 3.0
        if tb + (lk - l0) / c <= t:
            g += 1
    return g


@ti.func
def children_count(
    P: ti.template(),
    w: ti.i32,
    s: ti.i32,
    t: float,
    r: float,
    c: float,
    a_min: float,
    inv_tau: float,
    keep: ti.i32,
) -> ti.i32:
    """Particles that replace particle (w, s) if it is due at t: 3^g children
    (g generations), 0 if it dies, -1 if it stays as it is and splits no more.

    A child below ``a_min`` is dropped when ``keep`` is 0 (spec 5.2). When
    ``keep`` is 1, the particle splits through only the generations whose
    children stay at or above ``a_min``, and one that cannot split once stops
    splitting (-1): its volume stays in the wake as fewer, stronger particles."""
    n = 0
    if P[w, s, PROW.TS] <= t and P[w, s, PROW.TS] < P[w, s, PROW.TD]:
        g = generations(P, w, s, t, r, c)
        n = 1
        for _ in range(g):
            n *= 3
        ac = _child_amplitude(P, w, s, n, r, c, inv_tau)
        if keep != 0:
            for _ in range(MAX_GENERATIONS):
                if n > 1 and ti.abs(ac) < a_min:
                    n = n // 3
                    if n > 1:
                        ac = _child_amplitude(P, w, s, n, r, c, inv_tau)
            if n == 1:
                n = -1
        if n > 0 and (ti.abs(ac) < a_min or ac == 0.0):
            n = 0
        if P[w, s, PROW.A] == 0.0:
            n = 0
    return n


@ti.func
def _child_amplitude(
    P: ti.template(), w: ti.i32, s: ti.i32, n: ti.i32, r: float, c: float, inv_tau: float
) -> float:
    """Amplitude (m) of each of the n = 3^g children of particle (w, s)."""
    tg = ti.max(
        P[w, s, PROW.TB] + (r / (2.0 * P[w, s, PROW.PHI]) * n / 3.0 - P[w, s, PROW.L0]) / c,
        P[w, s, PROW.TB],
    )
    return P[w, s, PROW.A] * ti.exp(-(tg - P[w, s, PROW.TB]) * inv_tau) / n


@ti.func
def write_children(
    P: ti.template(),
    S: ti.template(),
    w: ti.i32,
    s: ti.i32,
    k0: ti.i32,
    n: ti.i32,
    r: float,
    c: float,
    a_min: float,
    inv_tau: float,
):
    """Write the n = 3^g children of particle (w, s) to S[w, k0 : k0 + n]."""
    phi = P[w, s, PROW.PHI]
    l0 = P[w, s, PROW.L0]
    tb = P[w, s, PROW.TB]
    lg = r / (2.0 * phi) * n / 3.0
    tg = ti.max(tb + (lg - l0) / c, tb)
    lc = ti.max(lg, l0)
    ac = P[w, s, PROW.A] * ti.exp(-(tg - tb) * inv_tau) / n
    phic = phi / n
    theta = ti.atan2(P[w, s, PROW.DY], P[w, s, PROW.DX])
    o = ti.math.vec2(P[w, s, PROW.OX], P[w, s, PROW.OY])
    for j in range(n):
        th = theta + (j - 0.5 * (n - 1)) * phic
        d = ti.math.vec2(ti.cos(th), ti.sin(th))
        write_particle(S, w, k0 + j, o, d, lc, tg, ac, phic, r, c, a_min, inv_tau)


@ti.func
def kill(P: ti.template(), tev: ti.template(), w: ti.i32, s: ti.i32):
    P[w, s, PROW.A] = 0.0
    tev[w, s] = T_INF


# ---------------------------------------------------------------------------
# the split / cull passes and the commit into the ring (top-level loops)


@ti.func
def split_passes(
    P: ti.template(),
    tev: ti.template(),
    S: ti.template(),
    wint: ti.template(),
    wtime: ti.template(),
    split_cap: ti.i32,
    r: float,
    c: float,
    a_min: float,
    inv_tau: float,
    keep: ti.i32,
    serial: ti.template(),
):
    """Find the particles due at each world's time, write their children to the
    split region S[w, 0 : nsplit] and free their slots (3 passes).

    Pass 1 reads only the blocks of ``BLOCK`` slots whose lower bound on the
    event time (``tev[w, cap + block]``) is due, and lists each chunk's due
    slots and their children counts in ``wint``; pass 3 visits only those."""
    nw = P.shape[0]
    cap = P.shape[1]
    nch = (cap + CHUNK - 1) // CHUNK
    due0 = W_CHUNK0 + 2 * nch
    # pass 1: children per chunk (serial inside a chunk: deterministic order)
    ti.loop_config(serialize=serial)
    for w, ch, rep in ti.ndrange(nw, nch, spread(nw * nch, serial)):
        if rep != 0:
            continue  # the padding (boat_gym.spread)
        t = ti.cast(wtime[w, 0], ti.f32)
        cnt = 0
        due = 0
        nblk = (cap + BLOCK - 1) // BLOCK
        for blk in range(ch * (CHUNK // BLOCK), ti.min(nblk, (ch + 1) * (CHUNK // BLOCK))):
            if tev[w, cap + blk] <= t:
                # the block's next event time: its slots not due now (a due one
                # that stays lowers it again in pass 3)
                nxt = T_INF
                for s in range(blk * BLOCK, ti.min(cap, (blk + 1) * BLOCK)):
                    te = tev[w, s]
                    if te <= t:
                        n = children_count(P, w, s, t, r, c, a_min, inv_tau, keep)
                        wint[w, due0 + 2 * (ch * CHUNK + due)] = s
                        wint[w, due0 + 2 * (ch * CHUNK + due) + 1] = n
                        cnt += ti.max(n, 0)
                        due += 1
                    else:
                        nxt = ti.min(nxt, te)
                tev[w, cap + blk] = nxt
        wint[w, W_CHUNK0 + ch] = cnt
        wint[w, W_CHUNK0 + nch + ch] = due
    # pass 2: exclusive prefix sums over the chunks of each world
    ti.loop_config(serialize=serial)
    for w in range(nw):
        acc = 0
        for ch in range(nch):
            n = wint[w, W_CHUNK0 + ch]
            wint[w, W_CHUNK0 + ch] = acc
            acc += n
        wint[w, WINT.NSPLIT] = 0
    # pass 3: write children (a parent whose children do not fit waits)
    ti.loop_config(serialize=serial)
    for w, ch, rep in ti.ndrange(nw, nch, spread(nw * nch, serial)):
        if rep != 0:
            continue  # the padding (boat_gym.spread)
        k = wint[w, W_CHUNK0 + ch]
        for j in range(wint[w, W_CHUNK0 + nch + ch]):
            s = wint[w, due0 + 2 * (ch * CHUNK + j)]
            n = wint[w, due0 + 2 * (ch * CHUNK + j) + 1]
            if n < 0:
                # too weak to split: it stays, and splits no more
                P[w, s, PROW.TS] = T_INF
                tev[w, s] = P[w, s, PROW.TD]
                _lower_block(tev, w, s, cap)
            elif k + n <= split_cap:
                if n > 0:
                    write_children(P, S, w, s, k, n, r, c, a_min, inv_tau)
                    ti.atomic_max(wint[w, WINT.NSPLIT], k + n)
                kill(P, tev, w, s)
                ti.atomic_sub(wint[w, WINT.LIVE], 1)
            else:
                _lower_block(tev, w, s, cap)  # waits: due again next step
            k += ti.max(n, 0)


@ti.func
def _lower_block(tev: ti.template(), w: ti.i32, s: ti.i32, cap: ti.i32):
    """Keep slot s's event time within its block's lower bound."""
    ti.atomic_min(tev[w, cap + s // BLOCK], tev[w, s])


@ti.func
def store(
    P: ti.template(),
    tev: ti.template(),
    S: ti.template(),
    wint: ti.template(),
    w: ti.i32,
    src: ti.i32,
    idx: ti.i32,
):
    """Write staged particle S[w, src], the idx-th new one of this step, to the ring."""
    cap = P.shape[1]
    if idx >= wint[w, WINT.NEW] - cap:
        slot = (wint[w, WINT.HEAD] + idx) % cap
        if P[w, slot, PROW.A] != 0.0:
            ti.atomic_sub(wint[w, WINT.LIVE], 1)
        for q in ti.static(range(NP)):
            P[w, slot, q] = S[w, src, q]
        tev[w, slot] = ti.min(S[w, src, PROW.TS], S[w, src, PROW.TD])
        _lower_block(tev, w, slot, cap)
        ti.atomic_add(wint[w, WINT.LIVE], 1)


@ti.func
def commit(
    P: ti.template(),
    tev: ti.template(),
    S: ti.template(),
    wint: ti.template(),
    bint: ti.template(),
    emit0: ti.i32,
    emax: ti.i32,
    serial: ti.template(),
):
    """Copy this step's new particles from the staging buffer S into the rings.

    S[w, 0 : nsplit] holds split children; boat b's emission is
    S[w, emit0 + rank_b * emax : ... + nemit_b]. They are written in that
    order at the world's head; if more than the capacity arrive in one step,
    only the last ``capacity`` are kept."""
    nw = P.shape[0]
    cap = P.shape[1]
    nb = bint.shape[0]
    # offsets of each boat's emission within its world's batch (boat order)
    ti.loop_config(serialize=serial)
    for w in range(nw):
        acc = wint[w, WINT.NSPLIT]
        for b in range(nb):
            if bint[b, BINT.WORLD] == w:
                bint[b, BINT.OFFSET] = acc
                acc += bint[b, BINT.NEMIT]
        wint[w, WINT.NEW] = acc
    ti.loop_config(serialize=serial)
    for w, k in ti.ndrange(nw, emit0):
        if k < wint[w, WINT.NSPLIT]:
            store(P, tev, S, wint, w, k, k)
    ti.loop_config(serialize=serial)
    for b, j in ti.ndrange(nb, emax):
        if j < bint[b, BINT.NEMIT]:
            w = bint[b, BINT.WORLD]
            store(
                P, tev, S, wint, w, emit0 + bint[b, BINT.RANK] * emax + j, bint[b, BINT.OFFSET] + j
            )
    ti.loop_config(serialize=serial)
    for w in range(nw):
        wint[w, WINT.HEAD] = (wint[w, WINT.HEAD] + wint[w, WINT.NEW]) % cap


@ti.kernel
def reset_kernel(
    P: ti.types.ndarray(ndim=3),
    tev: ti.types.ndarray(ndim=2),
    wint: ti.types.ndarray(ndim=2),
    wtime: ti.types.ndarray(ndim=2),
    mask: ti.types.ndarray(ndim=1),
    bint: ti.types.ndarray(ndim=2),
    maps: ti.types.ndarray(ndim=4),
    meta: ti.types.ndarray(ndim=2),
):
    """Free every slot of the worlds w with mask[w] != 0; their time restarts
    at 0, the maps of their boats read zero and the maps' layout rows
    (``meta``) are cleared as in a new wake, so that a reset world's first
    step sees the same inputs as a new world's (the hull's surface window
    aligns its cells to the wake map's texels while ``meta[b, 3] > 0``)."""
    for w, s in ti.ndrange(P.shape[0], tev.shape[1]):
        if mask[w] != 0:
            if s < P.shape[1]:
                P[w, s, PROW.A] = 0.0
            tev[w, s] = T_INF
    for w in range(P.shape[0]):
        if mask[w] != 0:
            wint[w, WINT.HEAD] = 0
            wint[w, WINT.LIVE] = 0
            wtime[w, 0] = 0.0
    for b, i, j, c in ti.ndrange(maps.shape[0], maps.shape[1], maps.shape[2], maps.shape[3]):
        if mask[bint[b, BINT.WORLD]] != 0:
            maps[b, i, j, c] = 0.0
    for b, e in ti.ndrange(meta.shape[0], meta.shape[1]):
        if mask[bint[b, BINT.WORLD]] != 0:
            meta[b, e] = 0.0


@ti.kernel
def load_kernel(
    P: ti.types.ndarray(ndim=3),
    tev: ti.types.ndarray(ndim=2),
    wint: ti.types.ndarray(ndim=2),
    src: ti.types.ndarray(ndim=2),
    w: ti.i32,
    r: float,
    c: float,
    a_min: float,
    inv_tau: float,
):
    """Append particles given as rows [Ox, Oy, dx, dy, l0, tb, a, phi] to world w
    (for tests and tools; the event times are computed here)."""
    cap = P.shape[1]
    n = src.shape[0]
    ti.loop_config(serialize=True)
    for k in range(n):
        slot = (wint[w, WINT.HEAD] + k) % cap
        if P[w, slot, PROW.A] != 0.0:
            wint[w, WINT.LIVE] -= 1
        o = ti.math.vec2(src[k, 0], src[k, 1])
        d = ti.math.vec2(src[k, 2], src[k, 3])
        write_particle(
            P, w, slot, o, d, src[k, 4], src[k, 5], src[k, 6], src[k, 7], r, c, a_min, inv_tau
        )
        tev[w, slot] = ti.min(P[w, slot, PROW.TS], P[w, slot, PROW.TD])
        _lower_block(tev, w, slot, cap)
        wint[w, WINT.LIVE] += 1
    wint[w, WINT.HEAD] = (wint[w, WINT.HEAD] + n) % cap


@ti.kernel
def current_kernel(
    P: ti.types.ndarray(ndim=3), wtime: ti.types.ndarray(ndim=2), new: ti.types.ndarray(ndim=2)
):
    """Give the worlds ``new[k, 0]`` (an int as a float) the surface currents
    ``new[k, 1:3]`` (m/s) without moving their particles: their water-frame
    origins shift by (U_old - U_new) t, so that O + U t is unchanged at the
    world's time t; ``wtime[w, 1:3]`` then holds the new current."""
    for k, s in ti.ndrange(new.shape[0], P.shape[1]):
        w = ti.cast(new[k, 0], ti.i32)
        if P[w, s, PROW.A] != 0.0:
            t = wtime[w, 0]
            P[w, s, PROW.OX] += ti.cast((wtime[w, 1] - new[k, 1]) * t, float)
            P[w, s, PROW.OY] += ti.cast((wtime[w, 2] - new[k, 2]) * t, float)
    for k in range(new.shape[0]):
        w = ti.cast(new[k, 0], ti.i32)
        wtime[w, 1] = new[k, 1]
        wtime[w, 2] = new[k, 2]
