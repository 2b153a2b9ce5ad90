"""The surface window (boat_gym.hull.window) against sampling the surface at
every hull vertex at every substep: the same forces and motions on a rough
sea with a wake, the same numbers in calm water, and the window's cover."""

import numpy as np
import pytest

from boat_gym.config import BoatConfig, PhysicsConfig, SeaConfig
from boat_gym.envs.sim import build_world
from boat_gym.hull import window as SW

ROUGH = SeaConfig(sea_state=6, wake=True)


def _pair(sea, physics=PhysicsConfig(), boats=2):
    """Two identical worlds, one with the window, one sampling every vertex."""
    worlds = []
    for cell in (physics.surface_window_cell, None):
        w = build_world(boats, sea, BoatConfig(), physics.replace(surface_window_cell=cell))
        z, q = w.equilibrium_pose()
        w.set_state(np.arange(boats), np.c_[np.zeros(boats), 3.0 * np.arange(boats), z], q)
        worlds.append(w)
    return worlds


def _drive(w, steps, throttle=1.0, rudder=0.5):
    track = []
    for _ in range(steps):
        w.set_controls(throttle, rudder)
        w.step()
        track.append(w.state_np.copy())
    return np.array(track)


def test_window_forces_match_per_vertex_sampling_on_a_rough_sea():
    """From the same state, one control step's averaged buoyancy agrees within
    1% of the weight, the torque within 2% of m g L, per boat."""
    win, direct = _pair(ROUGH)
    _drive(win, 30)
    direct.set_state(
        np.arange(2), win.position(), win.orientation(), win.velocity(), win.angular_velocity()
    )
    for w in (win, direct):
        w.time[:] = 3.0
        w.shared_clock = 3.0
    # the same wake maps and slamming history in both: copy them over
    direct.water.wake.maps.from_numpy(win.water.wake.maps.to_numpy())
    direct.water.wake.meta.from_numpy(win.water.wake.meta.to_numpy())
    direct.tribuf.from_numpy(win.tribuf.to_numpy())
    win.set_state(
        np.arange(2), win.position(), win.orientation(), win.velocity(), win.angular_velocity()
    )
    win.tribuf.from_numpy(direct.tribuf.to_numpy())
    for w in (win, direct):
        w.set_controls(1.0, 0.5)
        w.step()
    fw, fd = win.forces(), direct.forces()
    weight = win.hull.mass * win.physics.gravity
    assert np.all(np.abs(fw["buoyancy"] - fd["buoyancy"]) <= 0.01 * weight)
    assert np.all(np.abs(fw["torque"] - fd["torque"]) <= 0.02 * weight * win.hull.length)
    assert np.abs(fd["buoyancy"][:, 2]).max() > 0.5 * weight  # the comparison is not vacuous


def _roll(s):
    qw, qx, qy, qz = np.moveaxis(s[..., 3:7], -1, 0)
    return np.degrees(np.arctan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy)))


@pytest.mark.parametrize("sea_state", [4, 6])
def test_window_motions_match_per_vertex_sampling(sea_state):
    """5 s of driving at half rudder, four boats, on the envs' default sea
    (sea state 4) and a rough one (6), wake on: the tracks agree within 2% of
    the distance run, heave within 5 cm and roll within 3 deg at every step
    (measured: 0.9% / 2.3 cm / 1.9 deg at worst). Further on, the steep-sea
    motions are sensitive enough that a 0.1 mm shift of the start parts the
    tracks, so only the first seconds can be compared step by step."""
    win, direct = _pair(SeaConfig(sea_state=sea_state, wake=True), boats=4)
    n = int(round(5.0 / win.physics.control_dt))
    a, b = _drive(win, n), _drive(direct, n)
    run = np.linalg.norm(a[-1, :, :2] - a[0, :, :2], axis=1)
    assert np.all(run > 5.0)
    assert np.all(np.linalg.norm(a[:, :, :2] - b[:, :, :2], axis=2) <= 0.02 * run)
    assert np.abs(a[:, :, 2] - b[:, :, 2]).max() <= 0.05
    assert np.abs(_roll(a) - _roll(b)).max() <= 3.0
    # the sea moves the boats: the comparison is not one of flat-water runs
    assert a[:, :, 2].std(0).min() > 0.05 and _roll(a).std(0).min() > 1.0


def test_window_is_exact_in_calm_water():
    win, direct = _pair(SeaConfig(sea_state=0, wake=False), boats=1)
    a, b = _drive(win, 20), _drive(direct, 20)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-5)
    assert win.winmeta.to_numpy()[0, SW.WINMETA.MODE] == SW.MODE_CALM


def test_window_covers_the_hull_and_sits_on_the_wake_texels():
    win, _ = _pair(SeaConfig(sea_state=4, wake=True), boats=1)
    _drive(win, 10)
    meta = win.winmeta.to_numpy()[0]
    wake = win.water.wake.meta.to_numpy()[0]
    assert meta[SW.WINMETA.MODE] == SW.MODE_WINDOW
    cell = meta[SW.WINMETA.CELL]
    k = wake[2] / cell
    assert cell <= win.physics.surface_window_cell + 1e-6 and abs(k - round(k)) < 1e-4
    # node (0, 0) on a wake texel centre (within float32 rounding)
    for axis in (0, 1):
        off = (meta[axis] - wake[axis]) / cell - 0.5 * k
        assert abs(off - round(off)) < 1e-3
    # every hull point of the last state lies inside the window
    pts = win.position()[0] + win.hull.vertices @ win.rotation()[0].T
    lo = meta[[SW.WINMETA.OX, SW.WINMETA.OY]]
    hi = lo + (meta[SW.WINMETA.N] - 1) * cell
    assert np.all(pts[:, :2] > lo) and np.all(pts[:, :2] < hi)


def test_window_cell_is_validated():
    with pytest.raises(ValueError, match="surface_window_cell"):
        PhysicsConfig(surface_window_cell=0.0)
