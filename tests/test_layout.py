"""The named layouts of the kernels' packed rows (boat_gym.layout)."""

import numpy as np
import pytest

from boat_gym.config import PhysicsConfig
from boat_gym.hull import forces as F
from boat_gym.hull import window as SW
from boat_gym.layout import Layout
from boat_gym.render import shading as K
from boat_gym.water import surface
from boat_gym.water import wake_generator as wg
from boat_gym.water import wake_particles as wp

ALL = (
    F.CFG,
    F.BP,
    F.OUT,
    SW.WINMETA,
    surface.WAKE_META,
    wp.PROW,
    wp.WINT,
    wp.BINT,
    wg.CH,
    wg.FRAME,
    wg.PAR,
    K.SCENE,
)


def test_offsets_follow_the_declaration_order():
    lay = Layout("row", (("A", 1, "a"), ("V", 3, "v, m"), ("B", 2, "b")), size=8)
    assert (lay.A, lay.V, lay.B) == (0, 1, 4)
    assert lay.used == 6 and lay.size == len(lay) == 8
    assert lay.slice("V") == slice(1, 4)
    assert "| 1 | 3 | `V` | v, m |" in lay.table()


@pytest.mark.parametrize("lay", ALL, ids=lambda lay: lay.name)
def test_every_layout_tiles_its_row(lay):
    """Fields follow one another without gaps or overlaps and fit the row."""
    end = 0
    for f in lay.fields.values():
        assert f.offset == end and f.size >= 1
        assert getattr(lay, f.name) == f.offset
        end += f.size
    assert end == lay.used <= lay.size


def test_the_kernel_buffers_have_their_layouts_sizes():
    from boat_gym.world import World

    w = World.build(2)
    assert w.cfg.shape == (F.CFG.size,)
    assert w.bp.shape == (2, F.BP.size)
    assert w.out.shape == (2, F.OUT.size)
    assert w.winmeta.shape == (2, SW.WINMETA.size)
    assert w.water.wake.meta.shape[1] == surface.WAKE_META.size
    # the force vectors come first, three floats each, in OUT_VECTORS order
    assert [F.OUT.field(n).offset for n in F.OUT_VECTORS] == [3 * i for i in range(F.NVEC)]
    assert K.HEADER == K.SCENE.size


def test_the_physics_row_holds_the_config_by_name():
    from boat_gym.world import World

    p = PhysicsConfig(crossflow_drag=0.6, transom_drag=1.0, slam_time=0.05)
    w = World.build(1)
    w.set_physics(p)
    row = F.CFG.unpack(w.cfg.to_numpy().astype(np.float64))
    assert row["DT"] == pytest.approx(p.dt)
    assert row["RHO"] == pytest.approx(p.rho)
    assert row["CROSS"] == pytest.approx(0.6)
    assert row["TRANSOM"] == pytest.approx(1.0)
    assert row["SLAMT"] == pytest.approx(0.05)
    assert row["SLAMA"] == pytest.approx(-np.expm1(-p.dt / 0.05), rel=1e-6)
    bp = F.BP.unpack(w.bp_np[0])
    assert bp["MASS"] == pytest.approx(w.hull.mass)
    np.testing.assert_allclose(
        bp["I"].reshape(3, 3) @ bp["IINV"].reshape(3, 3), np.eye(3), atol=1e-9
    )
    np.testing.assert_allclose(bp["TP"], w.hull.thrust_point)


def test_pack_fills_rows_by_name_and_broadcasts():
    lay = Layout("row", (("M", 1, "kg"), ("V", 3, "m")))
    row = lay.pack({"M": 2.0, "V": [1.0, 2.0, 3.0]})
    np.testing.assert_array_equal(row, [2, 1, 2, 3])
    rows = lay.pack({"M": [1.0, 2.0], "V": [[1, 2, 3], [4, 5, 6]]}, out=np.zeros((2, 4)))
    np.testing.assert_array_equal(rows, [[1, 1, 2, 3], [2, 4, 5, 6]])
    rows = lay.pack({"M": 5.0, "V": [0, 0, 1]}, out=np.zeros((3, 4)))
    np.testing.assert_array_equal(rows[:, 0], 5.0)


def test_pack_names_a_missing_unknown_or_misshapen_field():
    lay = Layout("test row", (("M", 1, "kg"), ("V", 3, "m")))
    with pytest.raises(KeyError, match="missing V"):
        lay.pack({"M": 1.0})
    with pytest.raises(KeyError, match="unknown W"):
        lay.pack({"M": 1.0, "V": [0, 0, 0], "W": 2})
    with pytest.raises(ValueError, match=r"test row\.V: 3 values"):
        lay.pack({"M": 1.0, "V": [0, 0]})
    with pytest.raises(ValueError, match=r"test row\.M"):
        lay.pack({"M": [1.0, 2.0], "V": [0, 0, 0]})
    with pytest.raises(ValueError, match="last axis has 5"):
        lay.pack({"M": 1.0, "V": [0, 0, 0]}, out=np.zeros(5))
    with pytest.raises(KeyError, match="no field 'X'; fields: M, V"):
        lay.slice("X")


@pytest.mark.parametrize(
    "fields, size, match",
    [
        ((("a", 1, ""),), None, "upper-case identifier"),
        ((("A", 1, ""), ("A", 2, "")), None, "declared twice"),
        ((("A", 0, ""),), None, "must be >= 1"),
        ((("A", 3, ""),), 2, "below its fields' total 3"),
    ],
)
def test_bad_layouts_are_refused(fields, size, match):
    with pytest.raises(ValueError, match=match):
        Layout("bad", fields, size=size)
