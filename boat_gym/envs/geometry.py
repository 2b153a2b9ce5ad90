"""Attitude and frame helpers the tasks build observations from (numpy only)."""

from __future__ import annotations

import numpy as np

__all__ = ["euler_from_quat", "body_frame"]


def euler_from_quat(q: np.ndarray) -> np.ndarray:
    """(roll, pitch, yaw) in rad of (..., 4) quaternions, R = Rz(yaw) Ry(pitch) Rx(roll)."""
    q = np.asarray(q, dtype=np.float64)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    out = np.empty(q.shape[:-1] + (3,))
    out[..., 0] = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    # np.clip to [-1, 1], without its wrapper's overhead on small arrays
    out[..., 1] = np.arcsin(np.minimum(np.maximum(2 * (w * y - z * x), -1.0), 1.0))
    out[..., 2] = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return out


def body_frame(R: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """World vectors (B, ..., 3) expressed in the body frames R (B, 3, 3)."""
    v = np.asarray(vectors, dtype=np.float64)
    # v_b[b, ..., i] = sum_j R[b, j, i] v[b, ..., j]: row vectors times R
    return np.matmul(v.reshape(v.shape[0], -1, 3), R).reshape(v.shape)
