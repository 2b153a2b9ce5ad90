"""Hull meshes: closed, outward, with mass properties from the mesh."""

import numpy as np
import pytest
import trimesh

from boat_gym.hull.mesh import HULL_NAMES, box, load_mesh, make_hull, motorboat, wigley


@pytest.mark.parametrize("name", HULL_NAMES)
def test_builtin_hulls_are_closed_and_outward(name):
    hull = make_hull(name)
    mesh = trimesh.Trimesh(hull.vertices, hull.faces, process=False)
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume > 0  # outward normals give a positive signed volume
    # body frame: origin at the centre of mass (uniform solid, no offset)
    np.testing.assert_allclose(mesh.center_mass, 0.0, atol=1e-9)


def test_box_mass_properties_are_analytic():
    L, B, D, m = 4.0, 2.0, 1.0, 3000.0
    hull = make_hull("box", dict(length=L, beam=B, depth=D), mass=m)
    assert hull.volume == pytest.approx(L * B * D, rel=1e-12)
    expected = m / 12 * np.diag([B**2 + D**2, L**2 + D**2, L**2 + B**2])
    np.testing.assert_allclose(hull.inertia, expected, rtol=1e-9, atol=1e-9)


def test_com_offset_applies_parallel_axis():
    m = 1000.0
    h0 = make_hull("box", dict(length=4, beam=2, depth=1), mass=m)
    h1 = make_hull("box", dict(length=4, beam=2, depth=1), mass=m, com_offset=(0, 0, -0.2))
    assert h1.com[2] == pytest.approx(-0.2)
    # I_xx grows by m d^2 about the shifted point
    assert h1.inertia[0, 0] == pytest.approx(h0.inertia[0, 0] + m * 0.04, rel=1e-9)
    assert h1.vertices[:, 2].min() == pytest.approx(h0.vertices[:, 2].min() + 0.2)


def test_wigley_underwater_volume_is_analytic():
    # below the design waterline the Wigley hull holds 4/9 L B T; above it the
    # vertical walls of freeboard F add F times the waterplane area 2/3 L B
    L, B, T, F = 4.0, 0.4, 0.25, 0.1
    mesh = wigley(L, B, T, freeboard=F, nx=64, nz=32)
    assert mesh.volume == pytest.approx(4 / 9 * L * B * T + 2 / 3 * L * B * F, rel=2e-3)


def test_motorboat_default_resolution_and_shape():
    hull = make_hull("motorboat")
    assert hull.num_triangles >= 500
    assert hull.length == pytest.approx(5.0, rel=1e-6)
    # V bottom: the keel is the lowest line amidships; the transom is flat at the stern
    mesh = motorboat()
    v = mesh.vertices
    mid = np.abs(v[:, 0]) < 0.3
    keel = v[mid & (np.abs(v[:, 1]) < 1e-9)][:, 2].min()
    chine = v[mid & (np.abs(v[:, 1]) > 0.9)][:, 2].min()
    assert chine - keel == pytest.approx(1.0 * np.tan(np.radians(15.0)), rel=0.05)


def test_resolution_is_adjustable():
    assert len(motorboat(stations=40).faces) > len(motorboat(stations=20).faces)
    assert len(box(divisions=8).faces) > len(box(divisions=2).faces)


def test_mesh_file_roundtrip_and_rejection(tmp_path):
    good = tmp_path / "hull.stl"
    box(3, 1, 1).export(good)
    hull = make_hull(str(good), mass=500.0)
    assert hull.volume == pytest.approx(3.0, rel=1e-6)
    # an open mesh (one face removed) is rejected
    open_mesh = box(3, 1, 1)
    open_mesh.update_faces(np.arange(len(open_mesh.faces)) != 0)
    bad = tmp_path / "open.obj"
    open_mesh.export(bad)
    with pytest.raises(ValueError, match="not watertight"):
        load_mesh(str(bad))
    # inconsistent winding (one face flipped) is rejected
    flipped = box(3, 1, 1)
    faces = flipped.faces.copy()
    faces[0] = faces[0][::-1]
    bad2 = tmp_path / "flipped.ply"
    trimesh.Trimesh(flipped.vertices, faces, process=False).export(bad2)
    with pytest.raises(ValueError, match="watertight|oriented"):
        load_mesh(str(bad2))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(hull="box", hull_params=dict(length=-1)), "length must be in"),
        (dict(hull="box", hull_params=dict(width=2)), "unknown hull_params"),
        (dict(hull="canoe"), "hull must be one of"),
        (dict(hull="box", mass=0.0), "mass must be in"),
        (dict(hull="missing.obj"), "does not exist"),
    ],
)
def test_bad_hull_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        make_hull(**kwargs)
