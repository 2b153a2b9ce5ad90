"""Hydrostatics of a :class:`~boat_gym.world.World`'s boats in calm water.

The loads come from the physics kernel itself (buoyancy only, flat water):
the net vertical force ``F_z`` and the moments ``M_x, M_y`` about the centre
of mass as functions of the pose ``x = (z, roll, pitch)`` (centre-of-mass
height in m, angles in rad, ``R = Ry(pitch) Rx(roll)``). From them:

- :func:`equilibrium_pose`: the pose where weight and buoyancy balance and
  the moments vanish (Newton's method on the three residuals with a
  finite-difference Jacobian), per boat, so that boats with randomised mass
  or centre of mass get their own;
- :func:`metacentric_heights`: the transverse and longitudinal metacentric
  heights GM = C / (m g), C the rotational stiffness ``-dM/dangle`` with heave
  free (the Schur complement ``C_aa - C_az C_za / C_zz`` of the 3 x 3
  stiffness matrix), which for a wall-sided hull is ``KB + BM - KG`` with
  ``BM = I_waterplane / V``.

Each function saves and restores the world's state, slamming history and
outputs, so it may be called at any time.
"""

from __future__ import annotations

import numpy as np

from boat_gym.hull import forces as F

__all__ = ["calm_loads", "equilibrium_pose", "metacentric_heights", "pose_quaternion"]


def pose_quaternion(roll, pitch) -> np.ndarray:
    """``(n, 4)`` unit quaternions (w, x, y, z) of ``R = Ry(pitch) Rx(roll)``."""
    roll, pitch = np.broadcast_arrays(np.asarray(roll, float), np.asarray(pitch, float))
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    return np.stack([cr * cp, sr * cp, cr * sp, -sr * sp], axis=-1)


class _Saved:
    """Context manager: the world's state, history, outputs, physics and controls."""

    def __init__(self, world) -> None:
        self.w = world

    def __enter__(self):
        w = self.w
        self.arrays = [(a, a.to_numpy()) for a in (w.state, w.tribuf, w.out)]
        self.host = (w._state_np.copy(), w._out_np.copy(), w._controls_np.copy())
        self.physics = w.physics
        w.set_physics(w.physics.replace(viscous=False, pressure_drag=False, slamming=False))
        return self

    def __exit__(self, *exc) -> None:
        w = self.w
        w.set_physics(self.physics)
        for arr, value in self.arrays:
            arr.from_numpy(value)
        w._state_np, w._out_np, w._controls_np = self.host
        w._controls[:] = w._controls_np


def calm_loads(world, pose: np.ndarray) -> np.ndarray:
    """``(B, 3)`` buoyancy minus weight ``F_z`` (N) and the moments ``M_x, M_y``
    about the centre of mass (N m, world axes) of each boat at ``pose (B, 3)``
    (z, roll, pitch) in calm water. Leaves the boats at those poses: use
    inside :class:`_Saved`."""
    pose = np.asarray(pose, dtype=np.float64)
    B = world.num_boats
    pos = np.zeros((B, 3))
    pos[:, 2] = pose[:, 0]
    world.set_state(np.arange(B), pos, pose_quaternion(pose[:, 1], pose[:, 2]), evaluate=False)
    world._evaluate(calm=True)
    o = world._out_np
    weight = world.bp_np[:, F.BP.MASS] * world.physics.gravity
    return np.stack(
        [o[:, F.OUT.BUOY + 2] - weight, o[:, F.OUT.TORQUE], o[:, F.OUT.TORQUE + 1]], axis=1
    )


def _jacobian(world, pose: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """``(B, 3, 3)`` central-difference d(F_z, M_x, M_y) / d(z, roll, pitch)."""
    jac = np.zeros((world.num_boats, 3, 3))
    for k in range(3):
        d = np.zeros(3)
        d[k] = steps[k]
        jac[:, :, k] = (calm_loads(world, pose + d) - calm_loads(world, pose - d)) / (2 * steps[k])
    return jac


def _scales(world) -> tuple[np.ndarray, float]:
    h = world.hull
    depth = float(np.ptp(h.vertices[:, 2]))
    return np.array([1e-3 * depth, 1e-2, 1e-2]), max(h.length, h.beam, depth)


def equilibrium_pose(world, z0=None, iterations: int = 20) -> np.ndarray:
    """``(B, 3)`` equilibrium pose (z in m, roll and pitch in rad) of each boat
    in calm water, heading +x, from Newton's method started level at ``z0``
    (default: :meth:`World.equilibrium_height`). Stops when the force is below
    1e-6 m g and the moments below 1e-6 m g L (L the largest hull extent) or
    after ``iterations``."""
    B = world.num_boats
    steps, length = _scales(world)
    mg = world.bp_np[:, F.BP.MASS] * world.physics.gravity
    tol = np.stack([1e-6 * mg, 1e-6 * mg * length, 1e-6 * mg * length], axis=1)
    pose = np.zeros((B, 3))
    with _Saved(world):
        pose[:, 0] = world.equilibrium_height()[0] if z0 is None else z0
        for _ in range(iterations):
            r = calm_loads(world, pose)
            if np.all(np.abs(r) <= tol):
                break
            jac = _jacobian(world, pose, steps)
            dx = -np.linalg.solve(jac, r[:, :, None])[:, :, 0]
            # no step larger than a tenth of the depth or 0.1 rad
            lim = np.array([100 * steps[0], 0.1, 0.1])
            pose = pose + np.clip(dx, -lim, lim)
    return pose


def metacentric_heights(world, pose: np.ndarray | None = None) -> np.ndarray:
    """``(B, 2)`` transverse and longitudinal metacentric heights GM_T, GM_L
    (m) of each boat about its equilibrium ``pose`` (default
    :func:`equilibrium_pose`)."""
    if pose is None:
        pose = equilibrium_pose(world)
    steps, _ = _scales(world)
    with _Saved(world):
        stiff = -_jacobian(world, pose, steps)
    mg = world.bp_np[:, F.BP.MASS] * world.physics.gravity
    gm = np.zeros((world.num_boats, 2))
    for col, k in enumerate((1, 2)):
        c = stiff[:, k, k] - stiff[:, k, 0] * stiff[:, 0, k] / stiff[:, 0, 0]
        gm[:, col] = c / mg
    return gm
