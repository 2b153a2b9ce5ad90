"""Bad input to the low-level API (World, Hull, Wake, Ocean, SeaSpectrum,
SimConfig) is refused with an error naming the parameter and its range;
nothing is silently coerced, stored out of range or written out of bounds.
Valid input keeps working (and the rollouts stay bit-identical:
tests/test_rollout_digest.py)."""

import numpy as np
import pytest

from boat_gym.config import BoatConfig, PhysicsConfig
from boat_gym.hull.mesh import make_hull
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
