"""Attitude and frame helpers the tasks build observations from (numpy only)."""

from __future__ import annotations

import numpy as np

__all__ = ["euler_from_quat", "attitude_sin_cos", "body_frame", "mesh_states"]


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


def _unit_pair(s: np.ndarray, c: np.ndarray, out_s: np.ndarray, out_c: np.ndarray) -> None:
    """(sin, cos) of atan2(s, c) into ``out_s``, ``out_c``; atan2(0, 0) = 0 as numpy's."""
    h = np.sqrt(s * s + c * c)
    zero = h == 0.0
    if zero.any():
        h[zero] = 1.0
        s = np.where(zero, 0.0, s)
        c = np.where(zero, 1.0, c)
    np.divide(s, h, out=out_s)
    np.divide(c, h, out=out_c)


def attitude_sin_cos(R: np.ndarray) -> np.ndarray:
    """``(B, 6)`` [sin roll, cos roll, sin pitch, cos pitch, sin yaw, cos yaw]
    of body -> world rotation matrices ``(B, 3, 3)``: the sines and cosines of
    :func:`euler_from_quat`'s angles (R = Rz(yaw) Ry(pitch) Rx(roll)), read
    off the matrix without the inverse trig (roll = atan2(R21, R22), pitch =
    asin(-R20), yaw = atan2(R10, R00))."""
    R = np.asarray(R, dtype=np.float64)
    out = np.empty((R.shape[0], 6))
    _unit_pair(R[:, 2, 1], R[:, 2, 2], out[:, 0], out[:, 1])
    sp = np.minimum(np.maximum(-R[:, 2, 0], -1.0), 1.0)
    out[:, 2] = sp
    out[:, 3] = np.sqrt(1.0 - sp * sp)
    _unit_pair(R[:, 1, 0], R[:, 0, 0], out[:, 4], out[:, 5])
    return out


def body_frame(R: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """World vectors (B, ..., 3) expressed in the body frames R (B, 3, 3)."""
    v = np.asarray(vectors, dtype=np.float64)
    # v_b[b, ..., i] = sum_j R[b, j, i] v[b, ..., j]: row vectors times R
    return np.matmul(v.reshape(v.shape[0], -1, 3), R).reshape(v.shape)


def mesh_states(world) -> np.ndarray:
    """``world.state_np`` with each boat's position moved from its centre of
    mass to its mesh's origin, ``p - R com_shift``: the physics puts a hull
    vertex ``v`` at ``R (v - com_shift) + p``, so a renderer that draws
    ``R v + p`` draws the hull where the physics has it. The state itself
    where no boat's centre of mass is shifted (the default)."""
    state = world.state_np
    shift = world.boat_params()["com_shift"]
    if not np.any(shift):
        return state
    out = np.array(state, dtype=np.float64)
    out[:, :3] -= np.matmul(world.rotation(), shift[:, :, None])[:, :, 0]
    return out
