"""Coarse physics-mesh candidates of the convergence study (boat_gym.convergence)."""

import numpy as np
import pytest
import trimesh

from boat_gym.convergence import MOTORBOAT_RESOLUTIONS, authored_hull
from boat_gym.hull.mesh import make_hull


@pytest.mark.parametrize("res", MOTORBOAT_RESOLUTIONS)
def test_authored_hull_keeps_the_default_mass_properties(res):
    fine = make_hull("motorboat")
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
