"""The transom's form drag in sternway (PhysicsConfig.transom_drag) against
the stagnation-pressure closed form on a box's flat stern, and what it does
to the motorboat's speed astern."""

import math

import numpy as np
import pytest
from box_world import MASS, RHO, B, D, G, L, T, at, box_world

from boat_gym.config import BoatConfig, PhysicsConfig
from boat_gym.world import World

CT = 1.1


def box(divisions=4, **physics):
    return box_world(divisions, transom_drag=CT, **physics)


def axes(heading):
    fwd = np.array([math.cos(heading), math.sin(heading), 0.0])
    side = np.array([-math.sin(heading), math.cos(heading), 0.0])
    return fwd, side


@pytest.mark.parametrize("u", [0.5, 2.0, 3.0])
@pytest.mark.parametrize("heading", [0.0, 0.7])
@pytest.mark.parametrize("divisions", [2, 4])
def test_sternway_force_is_half_rho_ct_transom_area_u_squared(u, heading, divisions):
    w = box(divisions)
    fwd, _ = axes(heading)
    f = at(w, velocity=tuple(-u * fwd), heading=heading)
    exact = 0.5 * RHO * CT * (B * T) * u * u  # pushes the box ahead, against its sternway
    ft = f["transom"][0]
    assert np.dot(ft, fwd) == pytest.approx(exact, rel=1e-5)
    assert np.linalg.norm(ft - np.dot(ft, fwd) * fwd) < 1e-5 * exact
    # a uniform pressure on the stern acts at the centroid of its wetted part,
    # L/2 aft and T/2 below the waterline; the centre of mass is D/2 - T below it
    r_z = -T / 2 - (D / 2 - T)
    _, side = axes(heading)
    pitch = np.dot(f["torque"][0], side)  # body +y: bow-down positive
    assert pitch == pytest.approx(r_z * exact, rel=1e-5, abs=1e-6 * MASS * G * L)
    assert f["total"][0] == pytest.approx(
        f["buoyancy"][0] + ft + f["gravity"][0], rel=1e-6, abs=1e-3
    )


def test_only_the_normal_flow_counts_in_oblique_sternway():
    # backing at 2 m/s with 1.5 m/s of sway: the stern meets 2 m/s of normal flow
    w = box()
    f = at(w, velocity=(-2.0, 1.5, 0.0))
    assert f["transom"][0][0] == pytest.approx(0.5 * RHO * CT * B * T * 4.0, rel=1e-5)
    assert abs(f["transom"][0][1]) < 1e-6


def test_no_transom_drag_in_headway_sway_or_heave():
    # ahead, the bow meets the flow but is not a transom; the stern trails
    w = box()
    for vel in ((4.0, 0.0, 0.0), (0.0, 2.0, 0.0), (0.0, -2.0, 0.0), (0.0, 0.0, 0.3)):
        f = at(w, velocity=vel)
        assert np.all(f["transom"][0] == 0.0), vel


def test_off_by_default_and_zero_coefficient_is_off():
    w = World(1, BoatConfig(hull="box", hull_params=dict(length=L, beam=B, depth=D), mass=MASS))
    assert PhysicsConfig().transom_drag == 0.0
    f = at(w, velocity=(-3.0, 0.0, 0.0))
    assert np.all(f["transom"][0] == 0.0)


def test_rejects_a_coefficient_outside_its_range():
    with pytest.raises(ValueError, match="transom_drag"):
        PhysicsConfig(transom_drag=-0.1)
    with pytest.raises(ValueError, match="transom_drag"):
        PhysicsConfig(transom_drag=50.0)


def _steady_speed(ct, throttle, seconds=40.0):
    w = World(1, BoatConfig(hull="motorboat"), PhysicsConfig(crossflow_drag=0.6, transom_drag=ct))
    z, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z))
    speeds = []
    for _ in range(int(round(seconds / w.physics.control_dt))):
        w.set_controls(throttle, 0.0)
        w.step()
        speeds.append(float(w.velocity()[0, 0]))
    return float(np.mean(speeds[-25:])), w


def test_transom_drag_slows_the_motorboat_astern_and_not_ahead():
    # full astern (half the thrust) backs the motorboat at 7.7 m/s without the
    # term, two thirds of its top speed ahead, because the thesis's pressure
    # drag gives its flat transom ~160 N; with C_T = 1 it backs at ~3 m/s
    ahead0, _ = _steady_speed(0.0, 1.0)
    ahead1, _ = _steady_speed(1.0, 1.0)
    astern0, _ = _steady_speed(0.0, -1.0)
    astern1, w = _steady_speed(1.0, -1.0)
    # (the stern bobbing as the boat gets under way meets the water briefly)
    assert ahead1 == pytest.approx(ahead0, rel=1e-5)
    assert astern0 < -0.6 * ahead0
    assert -0.35 * ahead0 < astern1 < -0.15 * ahead0
    # steady sternway: the transom's drag carries most of the reverse thrust
    thrust = -float(w.forces()["thrust"][0][0])
    assert float(w.forces()["transom"][0][0]) == pytest.approx(thrust, rel=0.3)
