"""Synthetic hull input for wake tests and benchmarks: the submerged-triangle
rows of a box and the ndarrays a :class:`boat_gym.world.World` hands
``Wake.step`` (boat states, the triangle buffer, its row counts). Not
physics: a stand-in for the hull so the wake can be driven on its own.
Row layout: :mod:`boat_gym.hull.forces` (``[c, n, area, v, depth, tri]``)."""

import math

import numpy as np
import taichi as ti

from boat_gym import backend

__all__ = ["nd", "boat_state", "box_rows", "Source", "empty_source"]


def nd(a, dtype=None):
    """A ti.ndarray copy of ``a`` (simulator float, or int32 for ``dtype=ti.i32``)."""
    a = np.asarray(a)
    arr = backend.ndarray(dtype or backend.real(), a.shape)
    arr.from_numpy(a.astype(np.int32 if dtype == ti.i32 else backend.real_np()))
    return arr


def boat_state(xy=(0.0, 0.0), yaw=0.0, n=1):
    """``(n, 13)`` states at rest at world ``xy`` (m), heading ``yaw`` (rad)."""
    s = np.zeros((n, 13))
    s[:, 0:2] = xy
    s[:, 3] = math.cos(yaw / 2)
    s[:, 6] = math.sin(yaw / 2)
    return s


def box_rows(cx, cy, length, beam, draft, vel, nx=8, ny=4, deck_depth=None):
    """Submerged triangles of a box (bottom, 4 sides; optional submerged deck),
    one row per small patch: [c, n, area, v, depth, tri]."""
    rows = []
    dx, dy = length / nx, beam / ny
    for i in range(nx):
        for j in range(ny):
            x = cx - length / 2 + (i + 0.5) * dx
            y = cy - beam / 2 + (j + 0.5) * dy
            rows.append([x, y, -draft, 0, 0, -1, dx * dy, *vel, draft, 0])
            if deck_depth is not None:
                rows.append([x, y, -deck_depth, 0, 0, 1, dx * dy, *vel, deck_depth, 0])
    top = 0.0 if deck_depth is None else deck_depth
    zc, h = -(draft + top) / 2, draft - top
    for j in range(ny):
        y = cy - beam / 2 + (j + 0.5) * dy
        for sgn in (1, -1):
            rows.append([cx + sgn * length / 2, y, zc, sgn, 0, 0, dy * h, *vel, -zc, 0])
    for i in range(nx):
        x = cx - length / 2 + (i + 0.5) * dx
        for sgn in (1, -1):
            rows.append([x, cy + sgn * beam / 2, zc, 0, sgn, 0, dx * h, *vel, -zc, 0])
    return np.array(rows)


class Source:
    """Synthetic hull input: the ndarrays a World would hand the wake."""

    def __init__(self, rows_per_boat, states):
        self.nb = len(rows_per_boat)
        t2 = max(8, max(len(r) for r in rows_per_boat))
        sub = np.zeros((self.nb, t2, 12))
        for b, r in enumerate(rows_per_boat):
            sub[b, : len(r)] = r
        self.sub_np = sub
        self.n = np.array([len(r) for r in rows_per_boat], dtype=np.int32)
        self.state_np = np.asarray(states, dtype=np.float64).reshape(self.nb, 13)
        self.state = nd(self.state_np)
        self.sub = nd(sub)
        self.nsub = nd(self.n, ti.i32)

    def move(self, dxy):
        """Translate every boat and its triangles by dxy (m)."""
        self.state_np[:, 0:2] += dxy
        self.sub_np[:, :, 0:2] += dxy
        self.state.from_numpy(self.state_np.astype(backend.real_np()))
        self.sub.from_numpy(self.sub_np.astype(backend.real_np()))


def empty_source(nb=1, states=None):
    """Boats with no submerged triangles (the wake emits nothing)."""
    return Source([np.zeros((0, 12))] * nb, boat_state(n=nb) if states is None else states)
