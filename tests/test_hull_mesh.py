"""Hull meshes: closed, outward, with mass properties from the mesh."""

import numpy as np
import pytest
import trimesh

from boat_gym.hull.mesh import (
    HULL_NAMES,
    box,
    default_kg,
    load_mesh,
    make_hull,
    motorboat,
    shell_properties,
    wigley,
)


@pytest.mark.parametrize("name", HULL_NAMES)
def test_builtin_hulls_are_closed_and_outward(name):
    hull = make_hull(name)
    mesh = trimesh.Trimesh(hull.vertices, hull.faces, process=False)
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume > 0  # outward normals give a positive signed volume
    kg = default_kg(name)
    if kg is None:
        # body frame: origin at the centre of mass (uniform solid, no offset)
        np.testing.assert_allclose(mesh.center_mass, 0.0, atol=1e-9)
    else:
        # shell-plus-ballast loading: the centre of gravity kg above the keel,
        # on the centre line
        assert hull.kg == pytest.approx(kg, abs=1e-12)
        assert abs(hull.vertices[:, 1].max() + hull.vertices[:, 1].min()) < 1e-9


def test_default_loading_carries_the_weight_low():
    # the uniform solid puts the motorboat's centre of mass 0.53 m above the
    # keel of a 0.9 m hull; its default loading 0.4 depth
    solid = make_hull("motorboat", kg=None)
    assert solid.kg == pytest.approx(0.53, abs=0.01)
    assert make_hull("motorboat").kg == pytest.approx(0.36, abs=1e-12)
    assert make_hull("motorboat", dict(depth=1.2)).kg == pytest.approx(0.48, abs=1e-12)
    assert make_hull("wigley", dict(draft=0.3)).kg == pytest.approx(0.15, abs=1e-12)


def _box_shell_inertia(L, B, D, sigma=1.0):
    """Thin-shell inertia of a closed L x B x D box about its centre (areal density sigma)."""

    def axis(a, b, c):  # about the axis along a; faces normal to a, b, c
        return sigma * (
            2 * b * c * (b**2 + c**2) / 12  # the two faces normal to the axis
            + 2 * a * c * (c**2 / 12 + (b / 2) ** 2)  # faces normal to b
            + 2 * a * b * (b**2 / 12 + (c / 2) ** 2)  # faces normal to c
        )

    return np.diag([axis(L, B, D), axis(B, L, D), axis(D, L, B)])


@pytest.mark.parametrize("divisions", [1, 4])
def test_shell_properties_of_a_box_are_analytic(divisions):
    L, B, D = 4.0, 2.0, 1.0
    area, centroid, inertia = shell_properties(box(L, B, D, divisions=divisions))
    assert area == pytest.approx(2 * (L * B + L * D + B * D), rel=1e-12)
    np.testing.assert_allclose(centroid, 0.0, atol=1e-12)
    np.testing.assert_allclose(inertia, _box_shell_inertia(L, B, D), rtol=1e-10, atol=1e-9)


@pytest.mark.parametrize("kg", [0.1, 0.3, 0.5, 0.8])
def test_shell_plus_ballast_box(kg):
    # the shell's centroid is mid-depth: below it a keel ballast, above it a
    # deck weight makes up the rest; I_zz is the shell's (both points on the z axis)
    L, B, D, m = 4.0, 2.0, 1.0, 2000.0
    hull = make_hull("box", dict(length=L, beam=B, depth=D), mass=m, kg=kg)
    assert hull.kg == pytest.approx(kg, abs=1e-12)
    np.testing.assert_allclose(hull.com[:2], 0.0, atol=1e-12)
    z_w = 0.0 if kg <= D / 2 else D  # the point weight, above the keel
    m_w = m * (D / 2 - kg) / (D / 2 - z_w)
    m_s = m - m_w
    shell = _box_shell_inertia(L, B, D, sigma=m_s / (2 * (L * B + L * D + B * D)))
    d_s, d_w = D / 2 - kg, z_w - kg
    expected_xx = shell[0, 0] + m_s * d_s**2 + m_w * d_w**2
    assert hull.inertia[0, 0] == pytest.approx(expected_xx, rel=1e-9)
    assert hull.inertia[2, 2] == pytest.approx(shell[2, 2], rel=1e-9)


@pytest.mark.parametrize("kg", [0.0, 1.0, -0.1, float("nan")])
def test_kg_outside_the_hull_is_rejected(kg):
    with pytest.raises(ValueError, match="kg must be in"):
        make_hull("box", dict(length=4, beam=2, depth=1), mass=1000.0, kg=kg)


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
