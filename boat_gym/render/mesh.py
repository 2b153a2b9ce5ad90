"""Meshes for the renderer: a default motorboat-like hull (used when no mesh is
given) and the triangle soup (vertices + a colour per face) the raster kernel
reads."""

from __future__ import annotations

import numpy as np

__all__ = ["default_boat_mesh", "triangle_soup"]


def default_boat_mesh(
    length: float = 4.0,
    beam: float = 1.6,
    draft: float = 0.35,
    freeboard: float = 0.45,
    stations: int = 12,
) -> tuple[np.ndarray, np.ndarray]:
    """A closed, motorboat-like hull with a small cabin, in the body frame
    (x forward, y port, z up, m; origin near the centre of mass).

    Args:
        length: overall length, m.
        beam: maximum beam, m.
        draft: keel depth below the body origin, m.
        freeboard: deck height above the body origin, m.
        stations: cross sections from the transom to the bow.

    Returns:
        ``(vertices (V, 3) float64, faces (T, 3) int64)``, faces wound
        counter-clockwise seen from outside.
    """
    half = length / 2.0
    xs = np.linspace(-half, half * 0.82, stations)
    verts: list[list[float]] = []
    sections = []
    # section points from port gunwale over the keel to starboard gunwale
    prof_y = np.array([1.0, 0.97, 0.75, 0.0, -0.75, -0.97, -1.0])
    prof_z = np.array([1.0, 0.0, -0.55, -1.0, -0.55, 0.0, 1.0])
    for x in xs:
        s = (x + half) / (1.82 * half)  # 0 at the transom, ~1 near the bow
        b = beam / 2.0 * (1.0 - max(0.0, (s - 0.45) / 0.55) ** 2 * 0.85)
        keel = -draft * (1.0 - max(0.0, (s - 0.6) / 0.4) ** 2 * 0.7)
        top = freeboard * (1.0 + 0.25 * s * s)
        idx = []
        for py, pz in zip(prof_y, prof_z, strict=True):
            z = top * pz if pz > 0 else -keel * pz
            verts.append([x, b * py, z])
            idx.append(len(verts) - 1)
        sections.append(idx)
    tip = len(verts)
    verts.append([half, 0.0, freeboard * 1.3])
    faces: list[list[int]] = []
    m = len(prof_y)
    for a, b_ in zip(sections[:-1], sections[1:], strict=True):
        for k in range(m - 1):
            faces.append([a[k], a[k + 1], b_[k + 1]])
            faces.append([a[k], b_[k + 1], b_[k]])
        faces.append([a[0], b_[0], b_[m - 1]])  # deck
        faces.append([a[0], b_[m - 1], a[m - 1]])
    last = sections[-1]
    for k in range(m - 1):
        faces.append([last[k], last[k + 1], tip])
    faces.append([last[0], tip, last[m - 1]])
    first = sections[0]
    for k in range(1, m - 1):  # transom fan
        faces.append([first[0], first[k + 1], first[k]])
    # cabin: a box on the deck, amidships-aft
    cx0, cx1 = -0.15 * length, 0.12 * length
    cy = 0.3 * beam
    cz0, cz1 = freeboard * 0.9, freeboard + 0.55
    base = len(verts)
    for x in (cx0, cx1):
        for y in (-cy, cy):
            for z in (cz0, cz1):
                verts.append([x, y, z])
    box = [
        [0, 2, 3],
        [0, 3, 1],  # aft (x = cx0)
        [4, 5, 7],
        [4, 7, 6],  # fore
        [0, 1, 5],
        [0, 5, 4],  # starboard (y = -cy)
        [2, 6, 7],
        [2, 7, 3],  # port
        [1, 3, 7],
        [1, 7, 5],  # roof
        [0, 4, 6],
        [0, 6, 2],  # floor
    ]
    faces.extend([[base + i for i in f] for f in box])
    return np.asarray(verts, dtype=np.float64), np.asarray(faces, dtype=np.int64)


def triangle_soup(
    vertices, faces, waterline_z: float | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Expand an indexed mesh to per-triangle data for the raster kernel.

    Faces are classed as the underwater body (wholly below ``waterline_z``,
    body z in m; default 40 % of the way up the mesh's z range), deck
    (upward-facing faces above it: deck, roofs) and topsides (the rest); the
    renderer paints each class with its :class:`RenderConfig` colour (the
    topsides with the boat's own colour).

    Returns:
        ``(tris (T, 9), colours (T, 3), classes (T,))``: the body-frame
        corners of each triangle, a default albedo in [0, 1] and the class
        (``shading.TRI_TOPSIDES``, ``TRI_DECK``, ``TRI_BOTTOM``).
    """
    from boat_gym.render.shading import TRI_BOTTOM, TRI_DECK, TRI_TOPSIDES

    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces)
    if v.ndim != 2 or v.shape[1] != 3 or len(v) == 0:
        raise ValueError(f"mesh_vertices must have shape (V, 3), got {v.shape}")
    if f.ndim != 2 or f.shape[1] != 3 or len(f) == 0:
        raise ValueError(f"mesh_faces must have shape (T, 3), got {f.shape}")
    if not np.issubdtype(f.dtype, np.integer) or f.min() < 0 or f.max() >= len(v):
        raise ValueError("mesh_faces must hold integer vertex indices in [0, V)")
    if not np.all(np.isfinite(v)):
        raise ValueError("mesh_vertices must be finite")
    tri = v[f]  # (T, 3, 3)
    zmin, zmax = float(v[:, 2].min()), float(v[:, 2].max())
    wl = zmin + 0.4 * (zmax - zmin) if waterline_z is None else float(waterline_z)
    top_z = tri[:, :, 2].max(axis=1)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    nz = n[:, 2] / np.maximum(np.linalg.norm(n, axis=1), 1e-12)
    col = np.tile(np.array([0.92, 0.92, 0.90]), (len(f), 1))
    cls = np.full(len(f), TRI_TOPSIDES, dtype=np.int64)
    col[nz > 0.7] = [0.62, 0.60, 0.56]
    cls[nz > 0.7] = TRI_DECK
    col[top_z <= wl] = [0.62, 0.10, 0.08]
    cls[top_z <= wl] = TRI_BOTTOM
    return tri.reshape(-1, 9), col, cls
