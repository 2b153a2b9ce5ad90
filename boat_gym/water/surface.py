"""The water interface: what the hull (and the renderer) know of the sea.

Every water model hands the simulator the same two kinds of map, and the hull
reads the surface only through :func:`surface_sample` (a ``ti.func``). The
ocean and the wake fill the maps; hull code never changes when they do.

**Ambient maps** (one per *ambient world*, periodic over the patch): an
array of shape ``(Wa, N, N, 4)``, float, channels

    0: h      surface height z at the grid point, m
    1: dh/dt  vertical surface velocity, m/s
    2: Dx     horizontal (choppy) displacement along world x, m
    3: Dy     horizontal (choppy) displacement along world y, m

On the CPU the array is a C-contiguous numpy array (kernels read it in
place, and the host FFT writes into it without a copy); on a GPU a
``ti.ndarray`` (:func:`ambient_zeros` makes the right one). N is a power of two. Grid point ``(i, j)`` is the *undisplaced* point ``x = i L / N``,
``y = j L / N`` (L = patch size, m); the surface point it stands for is
``(x + Dx, y + Dy, h)``. A height query at world ``p`` inverts the
displacement with fixed-point iterations ``q <- p - D(q)`` and samples ``h(q)``
bilinearly with periodic wrap. Maps hold the sea at a reference time ``t0``;
within a control step the hull extrapolates linearly,
``h(t0 + tau) = h + tau dh/dt`` (tau in s).

**Wake maps** (one per boat, centred near the boat, not periodic):
``ti.ndarray`` of shape ``(B, M, M, 4)``, float, channels
``[dz, dx, dy, 0]`` in m, with ``meta`` of shape ``(B, 4)``
(:data:`WAKE_META`: ``[origin_x, origin_y, cell, active]``); texel ``(i, j)`` has its centre at
``(origin_x + (i + 0.5) cell, origin_y + (j + 0.5) cell)``; outside the map
the wake is zero; ``active <= 0`` switches the map off. The hull uses ``dz``;
the renderer uses all three.

Boats map to ambient worlds through ``ambient_index`` (``(B,)`` int32): one
ambient world per boat (independent seas), or all boats on world 0 (a shared
sea).

Axes: world x east, y north, z up (ROS REP-103). SI units throughout.
"""

import numpy as np
import taichi as ti

from boat_gym.layout import Layout

__all__ = [
    "surface_sample",
    "ambient_sample",
    "wake_height",
    "wake_sample",
    "sample_surface_kernel",
    "NUM_INVERSION_ITERS",
    "WAKE_META",
]

#: a boat's wake-map layout row ``meta (B, WAKE_META.size)``
WAKE_META = Layout(
    "wake map layout",
    (
        ("OX", 1, "world x of texel (0, 0)'s corner, m"),
        ("OY", 1, "world y of texel (0, 0)'s corner, m"),
        ("CELL", 1, "texel size, m"),
        ("ACTIVE", 1, "> 0 when the map is on"),
    ),
)

#: fixed-point iterations of the choppy-displacement inversion
NUM_INVERSION_ITERS = 4


@ti.func
def _corners(n: ti.i32, u: float, v: float):
    """Periodic bilinear stencil at grid coords (u, v): indices and weights.
    n is a power of two, so the wrap is a bit mask (also for negative u, v)."""
    fu = ti.floor(u)
    fv = ti.floor(v)
    au = u - fu
    av = v - fv
    m = n - 1
    i0 = ti.cast(fu, ti.i32) & m
    j0 = ti.cast(fv, ti.i32) & m
    return i0, j0, (i0 + 1) & m, (j0 + 1) & m, au, av


@ti.func
def _bilerp2(amb: ti.template(), w: ti.i32, u: float, v: float, c0: ti.template()) -> ti.math.vec2:
    """Bilinear, periodic sample of channels c0, c0 + 1 at grid coords (u, v)."""
    i0, j0, i1, j1, au, av = _corners(amb.shape[1], u, v)
    r = ti.math.vec2(0.0)
    for k in ti.static(range(2)):
        c = c0 + k
        r[k] = (amb[w, i0, j0, c] * (1.0 - au) + amb[w, i1, j0, c] * au) * (1.0 - av) + (
            amb[w, i0, j1, c] * (1.0 - au) + amb[w, i1, j1, c] * au
        ) * av
    return r


@ti.func
def ambient_sample(amb: ti.template(), patch: float, w: ti.i32, x: float, y: float) -> ti.math.vec4:
    """Ambient channels [h, dh/dt, Dx, Dy] at the world point whose *displaced*
    position is (x, y). ``patch`` <= 0 means calm water (all zero). The
    inversion iterations read only the displacement channels."""
    r = ti.math.vec4(0.0)
    if patch > 0.0:
        n = amb.shape[1]
        scale = n / patch
        qx = x
        qy = y
        d = ti.math.vec2(0.0)
        for _ in ti.static(range(NUM_INVERSION_ITERS)):
            d = _bilerp2(amb, w, qx * scale, qy * scale, 2)
            qx = x - d[0]
            qy = y - d[1]
        hv = _bilerp2(amb, w, qx * scale, qy * scale, 0)
        r = ti.math.vec4(hv[0], hv[1], d[0], d[1])
    return r


@ti.func
def _wake_stencil(wmeta: ti.template(), b: ti.i32, m: ti.i32, x: float, y: float):
    """Bilinear stencil of boat b's wake map at world (x, y): (inside, i0, j0, au, av)."""
    inside = 0
    i0 = 0
    j0 = 0
    au = 0.0
    av = 0.0
    if wmeta[b, WAKE_META.ACTIVE] > 0.0:
        cell = wmeta[b, WAKE_META.CELL]
        u = (x - wmeta[b, WAKE_META.OX]) / cell - 0.5
        v = (y - wmeta[b, WAKE_META.OY]) / cell - 0.5
        if u >= 0.0 and v >= 0.0 and u < m - 1 and v < m - 1:
            inside = 1
            i0 = ti.cast(ti.floor(u), ti.i32)
            j0 = ti.cast(ti.floor(v), ti.i32)
            au = u - i0
            av = v - j0
    return inside, i0, j0, au, av


@ti.func
def _wake_channel(wake: ti.template(), b, i0, j0, au, av, c: ti.template()) -> float:
    return (wake[b, i0, j0, c] * (1.0 - au) + wake[b, i0 + 1, j0, c] * au) * (1.0 - av) + (
        wake[b, i0, j0 + 1, c] * (1.0 - au) + wake[b, i0 + 1, j0 + 1, c] * au
    ) * av


@ti.func
def wake_height(wake: ti.template(), wmeta: ti.template(), b: ti.i32, x: float, y: float) -> float:
    """Vertical wake displacement dz (m) of boat b's wake map at world (x, y)."""
    inside, i0, j0, au, av = _wake_stencil(wmeta, b, wake.shape[1], x, y)
    dz = 0.0
    if inside != 0:
        dz = _wake_channel(wake, b, i0, j0, au, av, 0)
    return dz


@ti.func
def wake_sample(
    wake: ti.template(), wmeta: ti.template(), b: ti.i32, x: float, y: float
) -> ti.math.vec4:
    """(dz, dx, dy, inside) of boat b's wake map at world (x, y), m; ``inside``
    is 1 where the active map covers the point (else everything is 0)."""
    inside, i0, j0, au, av = _wake_stencil(wmeta, b, wake.shape[1], x, y)
    r = ti.math.vec4(0.0)
    if inside != 0:
        for c in ti.static(range(3)):
            r[c] = _wake_channel(wake, b, i0, j0, au, av, c)
        r[3] = 1.0
    return r


@ti.func
def surface_sample(
    amb: ti.template(),
    patch: float,
    w: ti.i32,
    wake: ti.template(),
    wmeta: ti.template(),
    b: ti.i32,
    x: float,
    y: float,
    tau: float,
) -> ti.math.vec2:
    """Total surface (ambient + wake) seen by boat b at world (x, y), tau s
    after the maps' reference time: returns (height z in m, vertical velocity
    in m/s). The wake contributes height only."""
    s = ambient_sample(amb, patch, w, x, y)
    h = s[0] + tau * s[1] + wake_height(wake, wmeta, b, x, y)
    return ti.math.vec2(h, s[1])


@ti.kernel
def sample_surface_kernel(
    amb: ti.types.ndarray(ndim=4),
    patch: float,
    amb_index: ti.types.ndarray(ndim=1),
    wake: ti.types.ndarray(ndim=4),
    wmeta: ti.types.ndarray(ndim=2),
    points: ti.types.ndarray(ndim=3),
    tau: float,
    out: ti.types.ndarray(ndim=3),
):
    """out[b, k] = (height, dh/dt) at points[b, k] = (x, y) for every boat b."""
    for b, k in ti.ndrange(points.shape[0], points.shape[1]):
        r = surface_sample(
            amb, patch, amb_index[b], wake, wmeta, b, points[b, k, 0], points[b, k, 1], tau
        )
        out[b, k, 0] = r[0]
        out[b, k, 1] = r[1]


def zeros(shape, dtype=None):
    """A zero-filled float ndarray of the simulator precision."""
    from boat_gym import backend

    arr = backend.ndarray(dtype or backend.real(), shape)
    arr.fill(0)
    return arr


def host_arrays() -> bool:
    """Whether ambient maps are host numpy arrays (the CPU archs): kernels read
    and write a C-contiguous numpy array in place, so the host FFT can fill
    the maps without a copy. On a GPU they are ``ti.ndarray`` on the device."""
    from boat_gym import backend

    return backend.active().on_cpu


def ambient_zeros(shape, dtype=None):
    """Zero-filled ambient maps of the simulator precision: a numpy array on
    the CPU (see :func:`host_arrays`), else a ``ti.ndarray``."""
    from boat_gym import backend

    if host_arrays():
        return np.zeros(shape, backend.real_np() if dtype is None else dtype)
    return zeros(shape, dtype)


def to_numpy(arr) -> np.ndarray:
    """A numpy copy of a map, whether a numpy array or a ``ti.ndarray``."""
    return arr.copy() if isinstance(arr, np.ndarray) else arr.to_numpy()


def write(arr, values) -> None:
    """Overwrite a float map (numpy array or ``ti.ndarray``) with ``values`` of its shape."""
    from boat_gym import backend

    if isinstance(arr, np.ndarray):
        arr[...] = values
    else:
        arr.from_numpy(np.ascontiguousarray(values, dtype=backend.real_np()))


def as_points(points, num_boats: int) -> np.ndarray:
    """Validate world (x, y) query points: (K, 2) for every boat or (B, K, 2)."""
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 2 and p.shape[1] == 2:
        p = np.broadcast_to(p, (num_boats,) + p.shape)
    if p.ndim != 3 or p.shape[0] != num_boats or p.shape[2] != 2:
        raise ValueError(
            f"points must have shape (K, 2) or ({num_boats}, K, 2) world (x, y) in m, "
            f"got {np.shape(points)}"
        )
    if not np.all(np.isfinite(p)):
        raise ValueError("points must be finite")
    return p
