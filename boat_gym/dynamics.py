"""6-DOF rigid-body integration (spec section 4) as Taichi functions.

State per boat: position of the centre of mass p (world, m), unit quaternion q
(body -> world, ``(w, x, y, z)``), linear velocity v (world, m/s), angular
velocity omega (world, rad/s). Integration is semi-implicit (symplectic)
Euler: forces at the start of the step update the momenta first, the new
velocities then move the pose. The angular update solves Euler's equations
``I dw/dt + w x I w = tau`` in the body frame with the gyroscopic term
``w x I w`` implicit (one Newton step of backward Euler, as Bullet's implicit
gyroscopic force): torque-free, the body precesses at Euler's rate (within
3e-4 at the default step), its rotational energy never grows and its angular
momentum is kept within O(dt) (``boat_gym.validation.check_rigid_body``). The
quaternion is renormalised every step.
"""

import taichi as ti

__all__ = ["quat_to_mat", "quat_mul", "integrate", "is_finite_state"]


@ti.func
def quat_to_mat(q: ti.math.vec4) -> ti.math.mat3:
    w, x, y, z = q[0], q[1], q[2], q[3]
    return ti.math.mat3(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


@ti.func
def quat_mul(a: ti.math.vec4, b: ti.math.vec4) -> ti.math.vec4:
    return ti.math.vec4(
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    )


@ti.func
def _skew(a: ti.math.vec3) -> ti.math.mat3:
    """The cross-product matrix: ``_skew(a) @ b == a.cross(b)``."""
    return ti.math.mat3([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


@ti.func
def integrate(
    p: ti.math.vec3,
    q: ti.math.vec4,
    v: ti.math.vec3,
    w: ti.math.vec3,
    force: ti.math.vec3,
    torque: ti.math.vec3,
    mass: float,
    inertia: ti.math.mat3,
    inertia_inv: ti.math.mat3,
    dt: float,
):
    """One semi-implicit Euler step (force, torque: world frame, N and N m;
    ``inertia`` and ``inertia_inv`` body frame, kg m^2); returns the new
    (p, q, v, w)."""
    R = quat_to_mat(q)
    v_new = v + force / mass * dt
    # Euler's equations in the body frame, I dw/dt + w x I w = tau, the
    # gyroscopic term w x I w implicit (one Newton step of the backward-Euler
    # residual I (w' - w) + dt w' x I w' = 0, as Bullet's implicit gyroscopic
    # force): stable at any step and never adding rotational energy; then the
    # torque's impulse
    wb = R.transpose() @ w
    iw = inertia @ wb
    jac = inertia + dt * (_skew(wb) @ inertia - _skew(iw))
    wb = wb - jac.inverse() @ (dt * wb.cross(iw))
    wb = wb + inertia_inv @ (R.transpose() @ torque) * dt
    w_new = R @ wb
    p_new = p + v_new * dt
    dq = quat_mul(ti.math.vec4(0.0, w_new[0], w_new[1], w_new[2]), q)
    q_new = q + 0.5 * dt * dq
    q_new = q_new / q_new.norm()
    return p_new, q_new, v_new, w_new


@ti.func
def is_finite_state(
    p: ti.math.vec3, q: ti.math.vec4, v: ti.math.vec3, w: ti.math.vec3, vmax: float
) -> bool:
    ok = True
    for i in ti.static(range(3)):
        # NaN fails every comparison; inf fails the bound
        if not (ti.abs(p[i]) < 1e9 and ti.abs(v[i]) < vmax and ti.abs(w[i]) < 1e3):
            ok = False
    for i in ti.static(range(4)):
        if not (ti.abs(q[i]) <= 1.0 + 1e-3):
            ok = False
    return ok
