"""Hull-hull contact: oriented bounding boxes and the separating-axis test.

Each hull is bounded by the box of its mesh vertices in the body frame
(body x forward, y port, z up; origin at the centre of mass), moved to the
boat's pose. Two boxes overlap exactly when no axis among the 3 + 3 face
normals and the 9 edge cross products separates their projections (the
separating-axis theorem); touching boxes (a gap of 0) count as overlapping.
Everything is numpy, batched over the pairs of every world.
"""

from __future__ import annotations

import numpy as np

__all__ = ["HullBox", "boxes_overlap", "pair_indices", "collisions"]


class HullBox:
    """The body-frame bounding box of a hull mesh.

    Args:
        vertices: ``(V, 3)`` hull vertices, body frame, m.
        margin: m, added to every half extent (a positive margin makes the
            test conservative: boats closer than ``2 * margin`` collide).
    """

    def __init__(self, vertices, margin: float = 0.0) -> None:
        v = np.asarray(vertices, dtype=np.float64)
        if v.ndim != 2 or v.shape[1] != 3 or len(v) < 1:
            raise ValueError(f"vertices must have shape (V, 3), got {v.shape}")
        if not np.isfinite(margin) or margin < 0:
            raise ValueError(f"margin must be >= 0 m, got {margin}")
        lo, hi = v.min(axis=0), v.max(axis=0)
        #: box centre in the body frame, m
        self.center = 0.5 * (lo + hi)
        #: half extents along body x, y, z, m
        self.half = 0.5 * (hi - lo) + float(margin)

    def world_centers(self, position, rotation) -> np.ndarray:
        """Box centres in the world frame, ``(..., 3)``, from CoM positions
        ``(..., 3)`` and body -> world rotations ``(..., 3, 3)``."""
        return np.asarray(position) + np.einsum("...ij,j->...i", rotation, self.center)


def boxes_overlap(c1, r1, h1, c2, r2, h2, eps: float = 1e-9) -> np.ndarray:
    """Separating-axis test of pairs of oriented boxes.

    Args:
        c1, c2: ``(n, 3)`` box centres, world, m.
        r1, r2: ``(n, 3, 3)`` rotations (columns: the box axes in the world).
        h1, h2: ``(3,)`` or ``(n, 3)`` half extents, m.
        eps: tolerance for near-parallel edge pairs.

    Returns:
        ``(n,)`` bool: the boxes intersect or touch.
    """
    c1, c2 = np.atleast_2d(c1), np.atleast_2d(c2)
    n = len(c1)
    h1 = np.broadcast_to(np.asarray(h1, dtype=np.float64), (n, 3))
    h2 = np.broadcast_to(np.asarray(h2, dtype=np.float64), (n, 3))
    a1 = np.swapaxes(np.asarray(r1, dtype=np.float64), -1, -2)  # rows: box axes
    a2 = np.swapaxes(np.asarray(r2, dtype=np.float64), -1, -2)
    cross = np.cross(a1[:, :, None, :], a2[:, None, :, :]).reshape(n, 9, 3)
    norm = np.linalg.norm(cross, axis=-1, keepdims=True)
    valid = norm[..., 0] > eps  # parallel edges give no axis (a face axis covers them)
    cross = np.where(norm > eps, cross / np.maximum(norm, eps), 0.0)
    axes = np.concatenate([a1, a2, cross], axis=1)  # (n, 15, 3)
    d = c2 - c1
    dist = np.abs(np.einsum("nak,nk->na", axes, d))
    rad1 = np.sum(np.abs(np.einsum("nak,nbk->nab", axes, a1)) * h1[:, None, :], axis=-1)
    rad2 = np.sum(np.abs(np.einsum("nak,nbk->nab", axes, a2)) * h2[:, None, :], axis=-1)
    separated = (dist > rad1 + rad2 + eps) & np.concatenate(
        [np.ones((n, 6), dtype=bool), valid], axis=1
    )
    return ~np.any(separated, axis=1)


def pair_indices(num_boats: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``K (K - 1) / 2`` unordered pairs ``(i < j)`` of K boats."""
    i, j = np.triu_indices(int(num_boats), k=1)
    return i, j


def collisions(box: HullBox, position, rotation, alive) -> np.ndarray:
    """Which boats touch another live boat of their world.

    Args:
        box: the hull's :class:`HullBox`.
        position: ``(M, K, 3)`` centres of mass, m. rotation: ``(M, K, 3, 3)``.
        alive: ``(M, K)`` bool, boats that take part.

    Returns:
        ``(M, K, K)`` bool contact matrix (symmetric, False on the diagonal).
    """
    pos = np.asarray(position, dtype=np.float64)
    M, K = pos.shape[:2]
    out = np.zeros((M, K, K), dtype=bool)
    if K < 2:
        return out
    i, j = pair_indices(K)
    centres = box.world_centers(pos, rotation)
    # cheap bounding-sphere cull before the box test
    reach = 2.0 * float(np.linalg.norm(box.half))
    near = np.linalg.norm(centres[:, i] - centres[:, j], axis=-1) <= reach
    near &= alive[:, i] & alive[:, j]
    m, p = np.nonzero(near)
    if len(m) == 0:
        return out
    hit = boxes_overlap(
        centres[m, i[p]], rotation[m, i[p]], box.half, centres[m, j[p]], rotation[m, j[p]], box.half
    )
    out[m[hit], i[p[hit]], j[p[hit]]] = True
    out[m[hit], j[p[hit]], i[p[hit]]] = True
    return out
