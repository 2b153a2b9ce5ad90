"""Bad input to the low-level API (World, Hull, Wake, Ocean, SeaSpectrum,
SimConfig) is refused with an error naming the parameter and its range;
nothing is silently coerced, stored out of range or written out of bounds.
Valid input keeps working (and the rollouts stay bit-identical:
tests/test_rollout_digest.py)."""

import numpy as np
import pytest
import trimesh

from boat_gym.config import BoatConfig, PhysicsConfig
from boat_gym.hull.mesh import Hull, box, make_hull
from boat_gym.world import World

BOX = BoatConfig(hull="box", hull_params=dict(length=4.0, beam=2.0, depth=1.0), mass=2000.0)


@pytest.fixture(scope="module")
def world():
    return World(2, BOX)


@pytest.fixture(scope="module")
def box_hull():
    return make_hull("box", dict(length=4.0, beam=2.0, depth=1.0), 2000.0)


# ---------------------------------------------------------------- 3: blow-up


def test_a_blown_up_boat_reports_zero_forces_and_the_other_boat_is_untouched():
    phys = PhysicsConfig(max_speed=1.0)
    w = World(2, BOX, phys)
    alone = World(2, BOX, phys)
    z, _ = w.equilibrium_height()
    for x in (w, alone):
        x.set_state([0, 1], [(0.0, 0.0, 5.0), (20.0, 0.0, z)])  # boat 0 falls past 1 m/s
    alone.set_state([0], (0.0, 0.0, z))
    for _ in range(10):
        w.step()
        alone.step()
    assert w.blown_up().tolist() == [True, False]
    for name, f in w.forces().items():
        assert np.all(np.isfinite(f)), name
        assert np.all(f[0] == 0.0), name
        np.testing.assert_array_equal(f[1], alone.forces()[name][1])
    for get in ("submerged_volume", "wetted_area", "waterline_length", "friction_coefficient"):
        assert getattr(w, get)()[0] == 0.0
    assert np.all(np.isfinite(w.mechanical_energy()))
    np.testing.assert_array_equal(w.state_np[1], alone.state_np[1])


# ---------------------------------------------------------------- 8, 9: hulls


def _open_box():
    m = box(4.0, 2.0, 1.0, divisions=1)
    m.update_faces(np.arange(len(m.faces)) != 0)
    return m


def test_from_mesh_refuses_an_open_mesh():
    with pytest.raises(ValueError, match="not watertight"):
        Hull.from_mesh(_open_box(), 2000.0)


def test_from_mesh_uses_an_inverted_mesh_turned_outward(box_hull):
    m = box(4.0, 2.0, 1.0)
    inverted = m.copy()
    inverted.invert()
    assert inverted.volume < 0
    hull = Hull.from_mesh(inverted, 2000.0)
    assert inverted.volume < 0  # the caller's mesh is left as it was
    assert hull.volume == pytest.approx(8.0, rel=1e-9)
    np.testing.assert_allclose(hull.inertia, box_hull.inertia, rtol=1e-9)


def test_from_mesh_refuses_an_inconsistent_winding():
    m = box(4.0, 2.0, 1.0, divisions=1)
    faces = m.faces.copy()
    faces[0] = faces[0][::-1]
    with pytest.raises(ValueError, match="watertight|oriented"):
        Hull.from_mesh(trimesh.Trimesh(m.vertices, faces, process=False), 2000.0)


def test_from_mesh_names_a_zero_volume():
    v = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0.3, 0.3, 0]])
    f = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])  # a closed, flat tetrahedron
    flat = trimesh.Trimesh(v, f, process=False)
    assert flat.is_watertight
    with pytest.raises(ValueError, match="encloses no volume"):
        Hull.from_mesh(flat, 2000.0)


def test_from_mesh_keeps_the_centre_of_mass_within_the_extents():
    m = box(4.0, 2.0, 1.0)
    with pytest.raises(ValueError, match="com_offset must keep the centre of mass within"):
        Hull.from_mesh(m, 2000.0, com_offset=(3.9, 0.0, 0.0))  # 1.9 m outside the 4 m box
    Hull.from_mesh(m, 2000.0, com_offset=(1.9, 0.0, 0.0))  # inside: fine


@pytest.mark.parametrize("mass", [True, "1000", None, np.nan, 0.5])
def test_from_mesh_mass_must_be_a_number(mass):
    with pytest.raises(ValueError, match="mass must be"):
        Hull.from_mesh(box(4.0, 2.0, 1.0), mass)


def test_from_mesh_takes_a_trimesh():
    with pytest.raises(TypeError, match="mesh must be a trimesh.Trimesh"):
        Hull.from_mesh("box", 2000.0)
