"""Hydrostatic moments, equilibrium and metacentric height (spec 3.1 and 4).

The buoyancy moment of each submerged triangle is integrated exactly from the
linear pressure field, so a floating hull at rest feels no moment at its
equilibrium whatever its triangulation, and its stiffness gives the
metacentric height of naval architecture.
"""

import numpy as np
import pytest
import trimesh

from boat_gym.config import BoatConfig, PhysicsConfig
from boat_gym.hull.mesh import HULL_NAMES, Hull, box
from boat_gym.world import World, _quat_from_euler

RHO, G = 1000.0, 9.81


def irregular_box(L=4.0, B=2.0, D=1.0, jitter=0.15, seed=0):
    """A box whose triangulation is not mirror-symmetric: the vertices of a
    subdivided box moved at random within their faces (edges stay straight)."""
    mesh = box(L, B, D, divisions=2)
    v = mesh.vertices.copy()
    half = np.array([L, B, D]) / 2
    rng = np.random.default_rng(seed)
    free = np.abs(np.abs(v) - half) > 1e-9  # coordinates not on a face plane
    v[free] += rng.uniform(-jitter, jitter, size=free.sum())
    return trimesh.Trimesh(v, mesh.faces, process=False)


CASES = {
    "box 4x2x1/4": BoatConfig(hull="box", hull_params=dict(length=4, beam=2, depth=1), mass=2000.0),
    "box 6x2.5x1.2/2": BoatConfig(
        hull="box", hull_params=dict(length=6, beam=2.5, depth=1.2, divisions=2), mass=3000.0
    ),
    "box 3x1.5x1/8": BoatConfig(
        hull="box", hull_params=dict(length=3, beam=1.5, depth=1, divisions=8), mass=1000.0
    ),
    "wigley": BoatConfig(hull="wigley"),
    "motorboat": BoatConfig(),
    "irregular box": None,
}


def _world(case, physics=None):
    boat = CASES[case]
    if boat is None:
        boat = Hull.from_mesh(irregular_box(), 2000.0, name="irregular box")
    return World(1, boat, physics or PhysicsConfig())


def _scale(w):
    h = w.hull
    return h.mass * G * max(h.length, h.beam)  # m g L, N m


@pytest.mark.parametrize("case", list(CASES))
def test_hull_at_rest_feels_no_moment_and_does_not_spin_up(case):
    w = _world(case)
    z, q = w.equilibrium_pose()
    w.set_state([0], (0.0, 0.0, z[0]), q)
    f = w.forces()
    assert np.abs(f["torque"][0]).max() < 1e-4 * _scale(w)
    assert abs(f["total"][0, 2]) < 1e-4 * w.hull.mass * G
    omega = 0.0
    for _ in range(1200):  # 120 s, engine off
        w.step()
        omega = max(omega, float(np.abs(w.angular_velocity()[0]).max()))
    assert omega < 1e-4  # rad/s, yaw and roll and pitch


def test_irregular_triangulation_gives_the_box_moment():
    # heeled and trimmed: the exact moment does not depend on the triangulation
    q = _quat_from_euler(0.2, -0.05, 0.3)
    torques = []
    for boat in (
        Hull.from_mesh(irregular_box(), 2000.0),
        Hull.from_mesh(box(4, 2, 1, divisions=1), 2000.0),
        Hull.from_mesh(box(4, 2, 1, divisions=8), 2000.0),
    ):
        w = World(1, boat, PhysicsConfig(viscous=False, pressure_drag=False, slamming=False))
        w.set_state([0], (0.0, 0.0, 0.1), q)
        torques.append(w.forces()["torque"][0])
    scale = 2000.0 * G * 4.0
    np.testing.assert_allclose(torques[0], torques[1], atol=1e-5 * scale)
    np.testing.assert_allclose(torques[2], torques[1], atol=1e-5 * scale)


def test_vertical_only_buoyancy_moment_is_that_of_the_vertical_load():
    # with buoyancy_full_vector off, a heeled box's moment is r_cp x F_z only:
    # about the vertical axis it vanishes, and roll/pitch match the full vector's
    # (the horizontal pressure of the side walls is level with the centre of
    # pressure's depth and largely cancels, but not exactly)
    q = _quat_from_euler(0.15, 0.05, 0.4)
    w = World(
        1,
        BoatConfig(hull="box", hull_params=dict(length=4, beam=2, depth=1), mass=2000.0),
        PhysicsConfig(buoyancy_full_vector=False, viscous=False, pressure_drag=False),
    )
    w.set_state([0], (0.0, 0.0, 0.1), q)
    f = w.forces()
    fb = f["buoyancy"][0]
    assert fb[0] == 0.0 and fb[1] == 0.0
    assert abs(f["torque"][0, 2]) < 1e-5 * _scale(w)
    assert np.abs(f["torque"][0, :2]).max() > 100.0  # a real righting moment


@pytest.mark.parametrize("start", ["rest", "spin"])
def test_engine_off_energy_never_grows(start):
    w = _world("box 4x2x1/4")
    z, q = w.equilibrium_pose()
    if start == "rest":
        w.set_state([0], (0.0, 0.0, z[0]), q)
    else:
        q = _quat_from_euler(np.radians(15), np.radians(4), 0.0)
        w.set_state(
            [0], (0.0, 0.0, z[0] + 0.15), q, velocity=(1.0, 0.5, 0.0), angular_velocity=(0, 0, 0.3)
        )
    e0 = w.mechanical_energy()[0]
    scale = 2000.0 * G * 1.0  # m g D, J
    energies = []
    for _ in range(600):  # 60 s
        w.step()
        w.evaluate()
        energies.append(w.mechanical_energy()[0])
    energies = np.array(energies)
    assert np.all(energies <= e0 + 1e-4 * scale)
    assert np.all(np.diff(np.maximum.accumulate(energies)) <= 1e-4 * scale)
    if start == "rest":
        assert np.abs(energies - e0).max() < 1e-4 * scale  # nothing to dissipate
    else:
        assert energies[-1] < e0  # the drag terms dissipate


# ---------------------------------------------------------------- metacentric height
@pytest.mark.parametrize(
    "L, B, D, m, kg",
    [
        (4.0, 2.0, 1.0, 2000.0, None),  # uniform solid: KG = D / 2
        (4.0, 2.0, 1.0, 2000.0, 0.3),
        (6.0, 2.5, 1.2, 4500.0, 0.7),
        (3.0, 1.2, 1.0, 1500.0, 0.25),
    ],
)
def test_box_metacentric_height_is_analytic(L, B, D, m, kg):
    w = World(1, BoatConfig(hull="box", hull_params=dict(length=L, beam=B, depth=D), mass=m, kg=kg))
    T = m / (RHO * L * B)  # draft
    KG = D / 2 if kg is None else kg
    gm_t = T / 2 + B**2 / (12 * T) - KG  # KB + BM - KG, BM = I_wp / V
    gm_l = T / 2 + L**2 / (12 * T) - KG
    gm = w.metacentric_height()[0]
    assert gm[0] == pytest.approx(gm_t, abs=1e-3 * max(1.0, gm_t))
    assert gm[1] == pytest.approx(gm_l, abs=1e-3 * gm_l)


def test_metacentric_height_restores_the_world():
    w = World(1, BoatConfig(hull="box", hull_params=dict(length=4, beam=2, depth=1), mass=2000.0))
    w.set_state([0], (1.0, 2.0, 0.3), velocity=(0.5, 0.0, 0.0))
    w.step()
    before = w.state_np.copy()
    w.metacentric_height()
    np.testing.assert_array_equal(w.state_np, before)
    w.step()
    ref = World(1, BoatConfig(hull="box", hull_params=dict(length=4, beam=2, depth=1), mass=2000.0))
    ref.set_state([0], (1.0, 2.0, 0.3), velocity=(0.5, 0.0, 0.0))
    ref.step()
    ref.step()
    np.testing.assert_allclose(w.state_np, ref.state_np, atol=1e-6)


@pytest.mark.parametrize("name", HULL_NAMES)
def test_builtin_hulls_at_default_loading_are_stable(name):
    gm = World(1, BoatConfig(hull=name)).metacentric_height()[0]
    assert gm[0] > 0.05 and gm[1] > 0.05  # m


def test_negative_gm_is_reported_for_a_lolling_hull():
    # the Wigley hull as a uniform solid (freeboard = draft) has GM_T < 0
    gm = World(1, Hull.from_mesh(*_wigley_solid())).metacentric_height()[0]
    assert gm[0] < 0.0


def _wigley_solid():
    from boat_gym.hull.mesh import wigley

    mesh = wigley()
    return mesh, 0.5 * RHO * mesh.volume


def test_randomised_boats_get_their_own_equilibrium_and_gm():
    w = World(2, BoatConfig(hull="box", hull_params=dict(length=4, beam=2, depth=1), mass=2000.0))
    w.set_boat_params(boats=[1], mass_scale=1.2, com_shift=(0.0, 0.0, -0.1))
    z, q = w.equilibrium_pose()
    gm = w.metacentric_height()
    T0, T1 = 0.25, 0.3
    assert 0.5 - z[0] == pytest.approx(T0, rel=1e-4)  # draft from the CoM height
    assert 0.4 - z[1] == pytest.approx(T1, rel=1e-4)
    assert gm[0, 0] == pytest.approx(T0 / 2 + 4 / (12 * T0) - 0.5, abs=1e-3)
    assert gm[1, 0] == pytest.approx(T1 / 2 + 4 / (12 * T1) - 0.4, abs=1e-3)
