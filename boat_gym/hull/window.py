"""The surface window: the water under each hull, sampled once per control step.

Sampling the total surface (ambient maps with their choppy-displacement
inversion, plus the wake map; :func:`boat_gym.water.surface.surface_sample`)
at every hull vertex at every substep costs far more than the clipping it
feeds. Instead, once per control step :func:`fill_window` evaluates the
surface on a small square grid under each boat, world-axis aligned, large
enough to hold every point of the hull (the hull's reach from the centre of
mass) wherever the boat can get to within the step, and the substeps read
it with one bilinear interpolation per vertex (:func:`window_sample`).

Each node holds the surface height at the step's reference time ``tau_ref``
and its time derivative, so a substep ``tau`` s after the maps' reference
time reads ``h + (tau - tau_ref) dh/dt``: the same linear-in-time model the
per-vertex path uses (the ambient maps are linear in time within a step, the
wake map is constant), so the window changes only the spatial interpolation.

Window cell: at most ``surface_window_cell`` (PhysicsConfig, m) and at most
half the ambient grid spacing; with an active wake map it is the wake's
texel size divided by a whole number, on the wake's texel centres, so that
the wake part (bilinear in its texels) is reproduced exactly. A point
outside the window (a boat faster than its bound) is sampled directly.

``winmeta (B, WINMETA.size)`` per boat: origin x, y (m, node (0, 0)), cell (m),
nodes per side, mode (``MODE_DIRECT`` sample every point directly,
``MODE_CALM`` flat calm water z = 0, ``MODE_WINDOW``), reference time (s).
``win (B, G, G, 2)``: per node (height z in m, dh/dt in m/s).
"""

import taichi as ti

from boat_gym.layout import Layout
from boat_gym.water.surface import WAKE_META, _wake_channel, ambient_sample, surface_sample

#: a boat's window layout row ``winmeta (B, WINMETA.size)``; the first four
#: fields are :func:`window_layout`'s vec4, in its order
WINMETA = Layout(
    "surface window layout",
    (
        ("OX", 1, "world x of node (0, 0), m"),
        ("OY", 1, "world y of node (0, 0), m"),
        ("CELL", 1, "node spacing, m"),
        ("N", 1, "nodes per side"),
        ("MODE", 1, "MODE_DIRECT, MODE_CALM or MODE_WINDOW"),
        ("TAU", 1, "reference time of the samples, s"),
    ),
    size=8,
)
MODE_DIRECT, MODE_CALM, MODE_WINDOW = 0, 1, 2

#: window nodes per side (the largest window; a boat needs about
#: 2 (reach + speed x control step / 2) / cell + 3)
WINDOW_NODES = 32


@ti.func
def window_layout(
    b: ti.i32,
    state: ti.template(),
    wmeta: ti.template(),
    patch: float,
    amb_n: ti.i32,
    reach: float,
    cell_max: float,
    horizon: float,
    g: ti.i32,
) -> ti.math.vec4:
    """(origin x, origin y, cell, nodes per side) of boat b's window for a
    control step of ``horizon`` s; ``reach`` (m) bounds the horizontal
    distance of any hull point from the centre of mass."""
    px = state[b, 0]
    py = state[b, 1]
    vx = state[b, 7]
    vy = state[b, 8]
    wn = ti.math.vec3(state[b, 10], state[b, 11], state[b, 12]).norm()
    cell = cell_max
    if patch > 0.0:
        cell = ti.min(cell, 0.5 * patch / amb_n)
    wake_on = wmeta[b, WAKE_META.ACTIVE] > 0.0
    if wake_on:
        wc = wmeta[b, WAKE_META.CELL]
        k = ti.max(ti.ceil(wc / cell - 1e-4), 1.0)
        cell = wc / k
    # centre on the mid-step position; half-width: reach, half the distance
    # run in the step, the swing of the hull's points through the rotation, a cell
    cx = px + 0.5 * horizon * vx
    cy = py + 0.5 * horizon * vy
    speed = ti.sqrt(vx * vx + vy * vy)
    half = reach + 0.5 * horizon * speed + horizon * wn * reach + 0.05 + cell
    n = ti.min(ti.cast(ti.ceil(2.0 * half / cell), ti.i32) + 1, g)
    ox = cx - 0.5 * (n - 1) * cell
    oy = cy - 0.5 * (n - 1) * cell
    if wake_on:
        # snap node (0, 0) onto a wake texel centre
        ax = wmeta[b, WAKE_META.OX] + 0.5 * wmeta[b, WAKE_META.CELL]
        ay = wmeta[b, WAKE_META.OY] + 0.5 * wmeta[b, WAKE_META.CELL]
        ox = ax + ti.floor((ox - ax) / cell) * cell
        oy = ay + ti.floor((oy - ay) / cell) * cell
    return ti.math.vec4(ox, oy, cell, ti.cast(n, float))


@ti.func
def _node_wake(wake: ti.template(), wmeta: ti.template(), b: ti.i32, x: float, y: float) -> float:
    """Boat b's wake height dz (m) at a window node: the wake map's bilinear
    interpolation on its closed texel-centre square (the last row and column
    included, where :func:`boat_gym.water.surface.wake_height` already reads
    zero), so the window's interpolation reproduces the wake wherever the
    direct sample reads the map."""
    dz = 0.0
    if wmeta[b, WAKE_META.ACTIVE] > 0.0:
        m = wake.shape[1]
        cell = wmeta[b, WAKE_META.CELL]
        u = (x - wmeta[b, WAKE_META.OX]) / cell - 0.5
        v = (y - wmeta[b, WAKE_META.OY]) / cell - 0.5
        eps = 1e-3
        if u >= -eps and v >= -eps and u <= m - 1 + eps and v <= m - 1 + eps:
            i0 = ti.min(ti.max(ti.cast(ti.floor(u), ti.i32), 0), m - 2)
            j0 = ti.min(ti.max(ti.cast(ti.floor(v), ti.i32), 0), m - 2)
            au = ti.min(ti.max(u - i0, 0.0), 1.0)
            av = ti.min(ti.max(v - j0, 0.0), 1.0)
            dz = _wake_channel(wake, b, i0, j0, au, av, 0)
    return dz


@ti.func
def fill_window(
    b: ti.i32,
    state: ti.template(),
    amb: ti.template(),
    patch: float,
    amb_index: ti.template(),
    wake: ti.template(),
    wmeta: ti.template(),
    win: ti.template(),
    winmeta: ti.template(),
    reach: float,
    cell_max: float,
    horizon: float,
    tau_ref: float,
):
    """Boat b's window: its layout row and every node it uses.
    ``cell_max <= 0`` switches the window off (every point sampled directly)."""
    g = win.shape[1]
    mode = MODE_DIRECT
    lay = ti.math.vec4(0.0)
    if cell_max > 0.0:
        if patch <= 0.0 and wmeta[b, WAKE_META.ACTIVE] <= 0.0:
            mode = MODE_CALM
        else:
            mode = MODE_WINDOW
            lay = window_layout(b, state, wmeta, patch, amb.shape[1], reach, cell_max, horizon, g)
    for e in ti.static(range(4)):
        winmeta[b, e] = lay[e]
    winmeta[b, WINMETA.MODE] = ti.cast(mode, float)
    winmeta[b, WINMETA.TAU] = tau_ref
    if mode == MODE_WINDOW:
        n = ti.cast(lay[3], ti.i32)
        w = amb_index[b]
        for i in range(n):
            x = lay[0] + i * lay[2]
            for j in range(n):
                y = lay[1] + j * lay[2]
                s = ambient_sample(amb, patch, w, x, y)
                win[b, i, j, 0] = s[0] + tau_ref * s[1] + _node_wake(wake, wmeta, b, x, y)
                win[b, i, j, 1] = s[1]


@ti.func
def window_sample(
    b: ti.i32,
    win: ti.template(),
    winmeta: ti.template(),
    amb: ti.template(),
    patch: float,
    w: ti.i32,
    wake: ti.template(),
    wmeta: ti.template(),
    x: float,
    y: float,
    tau: float,
) -> ti.math.vec2:
    """Surface (height z in m, dh/dt in m/s) seen by boat b at world (x, y),
    tau s after the maps' reference time: from the window where it covers
    (x, y), else sampled directly (:func:`surface_sample`)."""
    r = ti.math.vec2(0.0)
    mode = ti.cast(winmeta[b, WINMETA.MODE], ti.i32)
    direct = mode == MODE_DIRECT
    if mode == MODE_WINDOW:
        cell = winmeta[b, WINMETA.CELL]
        top = winmeta[b, WINMETA.N] - 1.0
        u = (x - winmeta[b, WINMETA.OX]) / cell
        v = (y - winmeta[b, WINMETA.OY]) / cell
        if u >= 0.0 and v >= 0.0 and u < top and v < top:
            i0 = ti.cast(ti.floor(u), ti.i32)
            j0 = ti.cast(ti.floor(v), ti.i32)
            au = u - i0
            av = v - j0
            for c in ti.static(range(2)):
                r[c] = (win[b, i0, j0, c] * (1.0 - au) + win[b, i0 + 1, j0, c] * au) * (
                    1.0 - av
                ) + (win[b, i0, j0 + 1, c] * (1.0 - au) + win[b, i0 + 1, j0 + 1, c] * au) * av
            r[0] += (tau - winmeta[b, WINMETA.TAU]) * r[1]
        else:
            direct = True
    if direct:
        r = surface_sample(amb, patch, w, wake, wmeta, b, x, y, tau)
    return r
