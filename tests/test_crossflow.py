"""The hull's crossflow drag (PhysicsConfig.crossflow_drag) against the
crossflow principle's closed forms on a box, and what it does to a turn."""

import math

import numpy as np
import pytest
from box_world import MASS, RHO, B, D, G, L, T, at, box_world

from boat_gym.config import BoatConfig, PhysicsConfig
from boat_gym.world import World

CD = 0.8


def box(divisions=4, **physics):
    return box_world(divisions, crossflow_drag=CD, **physics)


@pytest.mark.parametrize("v", [0.5, 2.0, -3.0])
@pytest.mark.parametrize("heading", [0.0, 0.7])
def test_sway_force_is_half_rho_cd_lateral_area_v_squared(v, heading):
    w = box()
    side = np.array([-math.sin(heading), math.cos(heading), 0.0])  # body +y in the world
    f = at(w, velocity=tuple(v * side), heading=heading)
    exact = -0.5 * RHO * CD * (L * T) * v * abs(v)
    fc = f["crossflow"][0]
    assert np.dot(fc, side) == pytest.approx(exact, rel=1e-5)
    assert np.linalg.norm(fc - np.dot(fc, side) * side) < 1e-5 * abs(exact)
    # a uniform load on the side face acts at its centroid, T / 2 below the
    # waterline; the centre of mass is D / 2 - T below it
    r_z = -T / 2 - (D / 2 - T)
    roll = f["torque"][0]
    fwd = np.array([math.cos(heading), math.sin(heading), 0.0])
    # only crossflow and buoyancy act; buoyancy of the level box has no moment
    assert np.dot(roll, fwd) == pytest.approx(-r_z * exact, rel=1e-5, abs=1e-6 * MASS * G * L)
    assert f["total"][0] == pytest.approx(
        f["buoyancy"][0] + fc + f["gravity"][0], rel=1e-6, abs=1e-3
    )


def test_no_crossflow_in_surge_or_heave():
    w = box()
    for vel in ((4.0, 0.0, 0.0), (-2.0, 0.0, 0.0), (0.0, 0.0, 0.3)):
        f = at(w, velocity=vel)
        assert np.all(f["crossflow"][0] == 0.0), vel


def test_off_by_default_and_zero_coefficient_is_off():
    w = World(1, BoatConfig(hull="box", hull_params=dict(length=L, beam=B, depth=D), mass=MASS))
    assert PhysicsConfig().crossflow_drag == 0.0
    f = at(w, velocity=(0.0, 3.0, 0.0))
    assert np.all(f["crossflow"][0] == 0.0)


def yaw_moment_exact(r):
    # each half's windward side: integral of 1/2 rho C_D T (r x)^2 x dx over 0..L/2, twice
    return -np.sign(r) * RHO * CD * T * r * r * (L / 2) ** 4 / 4


@pytest.mark.parametrize("r", [0.5, -1.2])
def test_yaw_moment_converges_to_the_crossflow_integral(r):
    # the centroid rule on the side faces' triangles: second order in the
    # triangle size, so the error falls about 4x per halving of the mesh
    errs = []
    for div in (2, 4, 8, 16):
        f = at(box(divisions=div), omega=(0.0, 0.0, r))
        n = f["torque"][0][2]
        errs.append(abs(n / yaw_moment_exact(r) - 1.0))
        # a pure yaw gives no net sway force (the two halves cancel)
        assert abs(f["crossflow"][0][1]) < 1e-5 * abs(yaw_moment_exact(r))
    assert errs[-1] < 0.01
    for a, b in zip(errs[:-1], errs[1:], strict=True):
        assert b < 0.5 * a


def test_rejects_a_coefficient_outside_its_range():
    with pytest.raises(ValueError, match="crossflow_drag"):
        PhysicsConfig(crossflow_drag=-0.1)
    with pytest.raises(ValueError, match="crossflow_drag"):
        PhysicsConfig(crossflow_drag=50.0)


def _steady_turn(cd, throttle=1.0):
    w = World(1, BoatConfig(hull="motorboat"), PhysicsConfig(crossflow_drag=cd))
    z, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z))
    for _ in range(300):
        w.set_controls(throttle, 0.0)
        w.step()
    straight = float(np.linalg.norm(w.velocity()[0, :2]))
    drift, speed = [], []
    for k in range(600):
        w.set_controls(throttle, 1.0)
        w.step()
        if k >= 400:
            v = w.velocity()[0, :2]
            fwd = w.rotation()[0][:2, 0]
            drift.append(math.atan2(fwd[0] * v[1] - fwd[1] * v[0], np.dot(fwd, v)))
            speed.append(np.linalg.norm(v))
    return straight, float(np.mean(speed)), abs(float(np.mean(drift)))


@pytest.mark.slow
def test_crossflow_turns_the_motorboat_instead_of_spinning_it():
    # without crossflow drag a full-rudder turn at full throttle ends with the
    # hull pivoting nearly on the spot, sliding sideways (drift past 90 deg);
    # Waypoint-v1's coefficient keeps the bow ahead of the track at speed, and
    # leaves the top speed in a straight line as it was
    s0, u0, drift0 = _steady_turn(0.0)
    s1, u1, drift1 = _steady_turn(0.6)
    assert drift0 > math.radians(90) and u0 < 1.0
    assert drift1 < math.radians(45) and u1 > 0.4 * s1
    assert s1 == pytest.approx(s0, rel=1e-3)
