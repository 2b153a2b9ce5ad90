"""Coarse physics-mesh candidates of the convergence study (boat_gym.convergence)."""

import numpy as np
import pytest
import trimesh

from boat_gym.convergence import MOTORBOAT_RESOLUTIONS, authored_hull
from boat_gym.hull.mesh import make_hull


@pytest.mark.parametrize("res", MOTORBOAT_RESOLUTIONS)
def test_authored_hull_keeps_the_default_mass_properties(res):
    fine = make_hull("motorboat", physics_mesh="render")
    h = authored_hull(fine, *res)
    assert h.mass == fine.mass and h.area == fine.area
    np.testing.assert_array_equal(h.inertia, fine.inertia)
    np.testing.assert_array_equal(h.com, fine.com)
    np.testing.assert_array_equal(h.thrust_point, fine.thrust_point)
    mesh = trimesh.Trimesh(h.vertices, h.faces, process=False)
    assert mesh.is_watertight and mesh.volume > 0
    # the same surface at another resolution: volume within 3%, same bounding box
    assert abs(mesh.volume - fine.volume) <= 0.03 * fine.volume
    np.testing.assert_allclose(h.vertices.min(0), fine.vertices.min(0), atol=1e-9)
    np.testing.assert_allclose(h.vertices.max(0), fine.vertices.max(0), atol=1e-9)
    expected = 606 if res == (20, 4, 3) else None
    if expected:
        assert h.num_triangles == expected


def test_default_motorboat_computes_forces_on_the_coarse_mesh():
    from boat_gym.hull.mesh import PHYSICS_RESOLUTION
    from boat_gym.world import World

    fine = make_hull("motorboat", physics_mesh="render")
    w = World(1)
    pv, pf = w.hull.physics_mesh
    coarse = authored_hull(fine, **PHYSICS_RESOLUTION["motorboat"])
    assert w.faces.shape[0] == len(pf) == coarse.num_triangles < fine.num_triangles
    np.testing.assert_allclose(pv, coarse.vertices, atol=1e-12)
    # the render mesh and the mass properties are the full mesh's
    np.testing.assert_array_equal(w.hull.vertices, fine.vertices)
    np.testing.assert_array_equal(w.hull.inertia, fine.inertia)
    assert w.hull.mass == fine.mass
    # it floats: the coarse mesh's buoyancy carries the full mesh's weight
    z, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z))
    assert abs(w.forces()["buoyancy"][0, 2] - fine.mass * 9.81) <= 1e-3 * fine.mass * 9.81


def test_physics_mesh_is_validated():
    with pytest.raises(ValueError, match="physics_mesh"):
        make_hull("motorboat", physics_mesh="fine")
    r = make_hull("motorboat", physics_mesh="render")
    assert r.physics_mesh[0] is r.vertices
    # hulls without a coarse version use their render mesh
    b = make_hull("box")
    assert b.physics_mesh[1] is b.faces


def test_boat_config_chooses_the_physics_mesh_through_world_build():
    from boat_gym.config import BoatConfig, SeaConfig
    from boat_gym.simulator import SimConfig
    from boat_gym.world import World

    calm = SeaConfig(sea_state=0, wake=False)
    coarse = World.build(1, SimConfig(sea=calm))
    render = World.build(1, SimConfig(sea=calm, boat=BoatConfig(physics_mesh="render")))
    assert render.faces.shape[0] == render.hull.num_triangles == 606
    assert coarse.faces.shape[0] < 606
    with pytest.raises(ValueError, match="physics_mesh"):
        BoatConfig(physics_mesh="fine")
