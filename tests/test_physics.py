"""Hull-water physics against analytic answers (spec sections 2-4)."""

import math

import numpy as np
import pytest

from boat_gym.config import BoatConfig, PhysicsConfig
from boat_gym.envs.base import euler_from_quat
from boat_gym.world import World, _quat_from_euler, friction_coefficient

RHO, G = 1000.0, 9.81
L, B, D = 4.0, 2.0, 1.0

STILL = dict(viscous=False, pressure_drag=False, slamming=False)


def box_world(mass=2000.0, physics=None, num_boats=1, **hull):
    params = dict(length=L, beam=B, depth=D)
    params.update(hull)
    return World(
        num_boats,
        BoatConfig(hull="box", hull_params=params, mass=mass),
        physics or PhysicsConfig(),
    )


def roll_of(world, b=0):
    return euler_from_quat(world.orientation()[b])[0]


# ---------------------------------------------------------------- immersion
@pytest.mark.parametrize(
    "z_c, heel_deg, trim_deg",
    [
        (0.0, 0, 0),
        (0.2, 0, 0),
        (-0.3, 0, 0),
        (0.1, 10, 0),
        (0.0, 0, 5),
        (-0.1, 12, -4),
        (0.15, -8, 3),
    ],
)
def test_box_submerged_volume_and_buoyancy_are_analytic(z_c, heel_deg, trim_deg):
    w = box_world()
    q = _quat_from_euler(math.radians(heel_deg), math.radians(trim_deg), 0.3)
    w.set_state([0], (1.0, -2.0, z_c), q)
    R = w.rotation()[0]
    # the waterplane cuts only the side walls here, so the submerged volume is
    # L B (D/2 - z_c / R_zz) (the linear terms integrate to zero)
    v_exact = L * B * (D / 2 - z_c / R[2, 2])
    assert w.submerged_volume()[0] == pytest.approx(v_exact, rel=1e-4)
    fb = w.forces()["buoyancy"][0]
    assert fb[2] == pytest.approx(RHO * G * v_exact, rel=1e-4)
    assert np.hypot(fb[0], fb[1]) < 1e-4 * fb[2]


def test_vertex_on_the_waterline_counts_as_submerged():
    # the bottom face exactly at z = 0: the tie rule (h <= 0) keeps its triangles
    w = box_world()
    w.set_state([0], (0.0, 0.0, D / 2))
    assert w.submerged_triangles().shape[0] > 0
    assert w.wetted_area()[0] == pytest.approx(L * B, rel=1e-5)


def test_vertical_only_buoyancy_switch():
    # heeled and trimmed: the vertical-only load is still Archimedes' rho g V
    # (the horizontal pressure it drops sums to zero on a closed hull in still
    # water), the same as the full pressure vector's vertical component
    q = _quat_from_euler(0.2, 0.05, 0.0)
    w = box_world(physics=PhysicsConfig(buoyancy_full_vector=False))
    w.set_state([0], (0.0, 0.0, 0.1), q)
    fb = w.forces()["buoyancy"][0]
    assert fb[0] == 0.0 and fb[1] == 0.0
    v = w.submerged_volume()[0]
    assert v > 0.5  # m^3: well afloat, not a sliver
    assert fb[2] == pytest.approx(RHO * G * v, rel=1e-4)
    full = box_world()
    full.set_state([0], (0.0, 0.0, 0.1), q)
    assert fb[2] == pytest.approx(full.forces()["buoyancy"][0, 2], rel=1e-5)


# ---------------------------------------------------------------- hydrostatics
def test_box_settles_at_analytic_draft():
    m = 2400.0
    w = box_world(mass=m)
    w.set_state([0], (0.0, 0.0, 0.1))  # released 0.1 m too high
    z = []
    for _ in range(400):  # 40 s
        w.step()
        z.append(w.position()[0, 2])
    # the reference pressure-drag coefficients damp heave weakly (damping ratio
    # ~0.3%): the boat floats about its equilibrium; average over the last 20 s
    draft = D / 2 - np.mean(z[200:])
    assert draft == pytest.approx(m / (RHO * L * B), rel=0.01)
    assert np.ptp(z[200:]) < np.ptp(z[:20])  # and the oscillation decays


def test_equilibrium_height_matches_analytic_draft():
    m = 2000.0
    z_eq, a_wp = box_world(mass=m).equilibrium_height()
    assert D / 2 - z_eq == pytest.approx(m / (RHO * L * B), rel=1e-4)
    assert a_wp == pytest.approx(L * B, rel=1e-3)


def test_small_heave_period():
    m = 2000.0
    phys = PhysicsConfig(substeps=1, **STILL)
    w = box_world(mass=m, physics=phys)
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq - 0.02))
    z = []
    for _ in range(400):  # 8 s at dt = 0.02
        w.step()
        z.append(w.position()[0, 2] - z_eq)
    z = np.array(z)
    up = np.where((z[:-1] < 0) & (z[1:] >= 0))[0]
    t_cross = (up + (-z[up] / (z[up + 1] - z[up]))) * phys.dt
    period = np.mean(np.diff(t_cross))
    expected = 2 * math.pi * math.sqrt(m / (RHO * G * L * B))
    assert period == pytest.approx(expected, rel=0.10)


def test_positive_gm_rights_itself():
    # L 4, B 2, D 1, draft 0.25: GM = KB + BM - KG = 0.125 + 1.333 - 0.5 > 0
    w = box_world(mass=2000.0)
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq), _quat_from_euler(math.radians(20), 0.0, 0.0))
    roll = []
    for _ in range(300):
        w.step()
        roll.append(math.degrees(roll_of(w)))
    roll = np.array(roll)
    # lightly damped: it swings back through upright and oscillates about 0 deg
    assert roll.min() < -5.0
    assert abs(np.mean(roll[-100:])) < 1.0
    assert np.abs(roll[-100:]).max() < 20.0


def test_negative_gm_capsizes():
    # B 0.6, D 2, draft 1: GM = 0.5 + 0.03 - 1.0 < 0
    m = RHO * L * 0.6 * 1.0
    w = box_world(mass=m, beam=0.6, depth=2.0)
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq), _quat_from_euler(math.radians(3), 0.0, 0.0))
    for _ in range(300):
        w.step()
    assert abs(math.degrees(roll_of(w))) > 45.0


# ---------------------------------------------------------------- viscous
@pytest.mark.parametrize(
    "rn, cf", [(1e6, 0.0046875), (1e7, 0.0030), (1e8, 0.0020833), (1e9, 0.0015306)]
)
def test_ittc1957_reference_values(rn, cf):
    assert friction_coefficient(rn)[0] == pytest.approx(cf, rel=1e-4)


def test_ittc1957_guarded_at_low_reynolds():
    cf = friction_coefficient([0.0, 50.0, 100.0, 1e3], reynolds_min=1e4)
    assert np.all(np.isfinite(cf))
    np.testing.assert_allclose(cf, friction_coefficient(1e4)[0], rtol=1e-6)


def _towed(hull, params, mass, velocity, angular=(0, 0, 0), physics=None):
    w = World(1, BoatConfig(hull=hull, hull_params=params, mass=mass), physics or PhysicsConfig())
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq), velocity=velocity, angular_velocity=angular)
    return w


def test_viscous_force_is_tangential_to_each_triangle():
    w = _towed("box", dict(length=L, beam=B, depth=D), 2000.0, (3.0, 1.0, -0.5), (0.1, 0.2, 0.3))
    sub = w.submerged_triangles()
    f = w.triangle_forces()[0, : len(sub), 0:3]
    n = sub[:, 3:6]
    mag = np.linalg.norm(f, axis=1)
    assert mag.max() > 1.0
    np.testing.assert_allclose(np.sum(f * n, axis=1), 0.0, atol=1e-5 * mag.max())


def test_no_viscous_force_at_rest():
    w = _towed("box", dict(length=L, beam=B, depth=D), 2000.0, (0.0, 0.0, 0.0))
    assert np.all(w.forces()["viscous"][0] == 0.0)
    assert np.all(np.isfinite(w.forces()["viscous"][0]))


def test_towed_wigley_friction_matches_ittc():
    Lw, Bw, Tw = 4.0, 0.4, 0.25
    mass = RHO * 4 / 9 * Lw * Bw * Tw
    U = 2.0
    w = _towed("wigley", dict(length=Lw, beam=Bw, draft=Tw, nx=48, nz=12), mass, (U, 0.0, 0.0))
    s_wet = w.wetted_area()[0]
    rn = U * w.waterline_length()[0] / 1.0533e-6
    expected = 0.5 * RHO * friction_coefficient(rn)[0] * s_wet * U**2
    fx = -w.forces()["viscous"][0, 0]
    assert fx == pytest.approx(expected, rel=0.02)
    assert w.waterline_length()[0] == pytest.approx(Lw, rel=0.01)


# ---------------------------------------------------------------- engine
def _motorboat(**phys):
    w = World(1, physics=PhysicsConfig(**phys))
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq))
    return w


def test_positive_rudder_turns_to_port():
    w = _motorboat()
    yaws = []
    for i in range(60):
        w.set_controls(0.6, 0.0 if i < 20 else 1.0)
        w.step()
        yaws.append(euler_from_quat(w.orientation()[0])[2])
    assert w.angular_velocity()[0, 2] > 0.1  # positive yaw = counter-clockwise
    # the heading turned counter-clockwise (unwrapped: about 3.1 rad, near the
    # +-pi wrap of the Euler yaw)
    turned = np.unwrap(np.array(yaws))
    assert turned[-1] - turned[19] > 0.3
    assert np.all(np.diff(turned[20:]) > -1e-3)  # never back to starboard


def _rudder_run(rudder):
    w = _motorboat()
    for i in range(60):
        w.set_controls(0.6, 0.0 if i < 20 else rudder)
        w.step()
    return w


def test_negative_rudder_turns_to_starboard():
    port, stbd = _rudder_run(1.0), _rudder_run(-1.0)
    assert stbd.angular_velocity()[0, 2] < -0.1
    # the hull, engine and rudder are symmetric about the centre line: the
    # starboard turn is the port turn's mirror image in the x-z plane (y, v,
    # roll rate and yaw rate change sign; x, z, u, w and pitch rate do not)
    mirror = np.array([1.0, -1.0, 1.0])
    np.testing.assert_allclose(stbd.position()[0], mirror * port.position()[0], atol=1e-4)
    np.testing.assert_allclose(stbd.velocity()[0], mirror * port.velocity()[0], atol=1e-4)
    np.testing.assert_allclose(
        stbd.angular_velocity()[0], -mirror * port.angular_velocity()[0], atol=1e-4
    )
    assert abs(port.position()[0, 1]) > 0.5  # the turn moved the boat off its line
    yaw_p = euler_from_quat(port.orientation()[0])[2]
    yaw_s = euler_from_quat(stbd.orientation()[0])[2]
    assert math.sin(yaw_s) == pytest.approx(-math.sin(yaw_p), abs=1e-4)
    assert math.cos(yaw_s) == pytest.approx(math.cos(yaw_p), abs=1e-4)


def test_reverse_throttle_backs():
    w = _motorboat()
    for _ in range(40):
        w.set_controls(-1.0, 0.0)
        w.step()
    R = w.rotation()[0]
    u = R[:, 0] @ w.velocity()[0]
    assert u < -0.5


def test_thrust_only_with_propeller_in_water():
    w = World(1)
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq + 1.5))  # lifted clear of the water
    w.set_controls(1.0, 0.0)
    w.step()
    assert not w.propeller_submerged()[0]
    assert np.all(w.forces()["thrust"][0] == 0.0)


# ---------------------------------------------------------------- batching / guards
def test_batched_boats_are_independent():
    w = box_world(mass=2000.0, num_boats=3)
    z_eq, _ = w.equilibrium_height()
    w.set_state([0, 1, 2], [(0, 0, z_eq), (10, 0, z_eq + 0.1), (20, 0, z_eq - 0.1)])
    single = box_world(mass=2000.0)
    single.set_state([0], (10, 0, z_eq + 0.1))
    for _ in range(20):
        w.step()
        single.step()
    np.testing.assert_allclose(w.state_np[1], single.state_np[0], atol=1e-5)


def test_blow_up_is_detected_and_state_stays_finite():
    w = box_world(mass=2000.0, physics=PhysicsConfig(max_speed=1.0))
    w.set_state([0], (0.0, 0.0, 5.0))  # free fall soon exceeds 1 m/s
    for _ in range(20):
        w.step()
    assert w.blown_up()[0]
    assert np.all(np.isfinite(w.state_np))


def test_attitude_sin_cos_are_those_of_the_euler_angles():
    """The observations' attitude terms, read off the rotation matrix, are the
    sines and cosines of ``euler_from_quat``'s angles: random attitudes, pitch
    within 1e-6 rad of +-90 deg, and exact gimbal lock (where numpy's
    atan2(0, 0) = 0 gives roll and yaw 0 from a matrix with R21 = R22 = 0)."""
    from boat_gym.envs.geometry import attitude_sin_cos
    from boat_gym.world import quat_to_matrix

    rng = np.random.default_rng(3)
    q = rng.normal(size=(500, 4))
    # near gimbal lock: pitch +-(pi/2 - 1e-6), roll and yaw random
    roll, yaw = rng.uniform(-np.pi, np.pi, (2, 40))
    pitch = np.where(np.arange(40) % 2 == 0, 1.0, -1.0) * (np.pi / 2 - 1e-6)
    cr, sr, cp, sp, cy, sy = (f(a / 2) for a in (roll, pitch, yaw) for f in (np.cos, np.sin))
    near = np.stack(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ],
        axis=1,
    )
    q = np.concatenate([q, near, [[1.0, 0.0, 0.0, 0.0]]])
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    e = euler_from_quat(q)
    want = np.stack([np.sin(e[:, 0]), np.cos(e[:, 0]), np.sin(e[:, 1]), np.cos(e[:, 1]),
                     np.sin(e[:, 2]), np.cos(e[:, 2])], axis=1)  # fmt: skip
    got = attitude_sin_cos(quat_to_matrix(q))
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
    np.testing.assert_allclose(euler_from_quat(q[500:540])[:, 1], pitch, rtol=0, atol=1e-8)
    # exact gimbal lock: the matrix's R21 = R22 = 0 and R10 = R00 = 0
    R = np.zeros((1, 3, 3))
    R[0, 0, 2] = R[0, 1, 1] = 1.0
    R[0, 2, 0] = -1.0
    np.testing.assert_array_equal(attitude_sin_cos(R), [[0.0, 1.0, 1.0, 0.0, 0.0, 1.0]])


def test_torque_free_rotation_follows_eulers_equations_and_converges_in_dt():
    """Euler's equations: the body-frame angular velocity of a symmetric body
    precesses about its axis at (I_xx - I_yy) / I_yy * omega_x = -1.2 rad/s;
    the angular momentum is kept within O(dt) (the error halves with the
    step) and the rotational energy never grows."""
    from boat_gym.validation import torque_free_spin

    coarse, fine = (torque_free_spin(dt, seconds=5.0) for dt in (0.025, 0.0125))
    for spin in (coarse, fine):
        np.testing.assert_allclose(spin["hull_inertia"], spin["inertia"], rtol=1e-9, atol=1e-6)
        assert spin["expected_rate"] == pytest.approx(-1.2)
        assert spin["rate"] == pytest.approx(-1.2, rel=2e-3)
        assert spin["drift"] < 0.02
        assert spin["energy_gain"] <= 1e-6
    assert 1.6 < coarse["drift"] / fine["drift"] < 2.4  # first order in dt
