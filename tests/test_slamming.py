"""Slamming (spec 3.4) with a physical impact time in place of dt: an impact
force that converges as dt -> 0 and is silent in steady running."""

import numpy as np
import pytest

from boat_gym.config import BoatConfig, PhysicsConfig
from boat_gym.world import World

G = 9.81
BOX = BoatConfig(hull="box", hull_params=dict(length=4, beam=2, depth=1), mass=2000.0)


def _placed(boat, physics, lift=0.0):
    w = World(1, boat, physics)
    z, q = w.equilibrium_pose()
    w.set_state([0], (0.0, 0.0, z[0] + lift), q)
    return w


def test_slamming_zero_while_floating_steadily():
    w = _placed(BOX, PhysicsConfig())
    for _ in range(50):
        w.step()
    assert np.linalg.norm(w.forces()["slamming"][0]) < 1e-3 * 2000.0 * G


def test_slamming_spikes_on_a_drop_and_never_exceeds_f_stop():
    m = 2000.0
    phys = PhysicsConfig(substeps=1)
    w = _placed(BOX, phys, lift=1.0)  # 1 m above its floating height
    peak = 0.0
    for _ in range(100):
        w.step()
        fs = np.linalg.norm(w.forces()["slamming"][0])
        # F_stop = m |v_j| 2 A_j / (S_b tau) summed over this step's triangles
        tb = w.tribuf.to_numpy()[0, (w._parity + 1) % 2]
        f_stop = np.sum(m * tb[:, 2] * 2 * tb[:, 1] / w.hull.area / phys.slam_time)
        assert fs <= f_stop * (1 + 1e-4) + 1e-6
        peak = max(peak, fs)
    assert peak > 1.0 * m * G  # a spike of the order of the weight


def _drop_peak(boat, dt):
    w = _placed(boat, PhysicsConfig(dt=dt, substeps=1), lift=1.0)
    peak = 0.0
    for _ in range(int(round(1.5 / dt))):
        w.step()
        peak = max(peak, float(np.linalg.norm(w.forces()["slamming"][0])))
    return peak / (w.hull.mass * G)


@pytest.mark.parametrize("boat", [BOX, BoatConfig()], ids=["box", "motorboat"])
def test_drop_spike_converges_with_dt(boat):
    peaks = [_drop_peak(boat, dt) for dt in (0.02, 0.01, 0.005)]
    assert min(peaks) > 1.0  # m g
    assert max(peaks) / min(peaks) - 1.0 < 0.10


def _steady_running(dt):
    w = _placed(BoatConfig(), PhysicsConfig(dt=dt, substeps=round(0.1 / dt)))
    speed, slam, drag = [], [], []
    for i in range(400):  # 40 s at full throttle
        w.set_controls(1.0, 0.0)
        w.step()
        if i >= 300:
            v = w.velocity()[0]
            f = w.forces()
            speed.append(np.linalg.norm(v[:2]))
            slam.append(np.linalg.norm(f["slamming"][0]))
            drag.append(
                -(f["viscous"][0] + f["pressure"][0] + f["slamming"][0]) @ (v / np.linalg.norm(v))
            )
    return np.mean(speed), np.mean(slam) / np.mean(drag)


def test_top_speed_converges_and_slamming_is_no_drag_in_steady_running():
    runs = [_steady_running(dt) for dt in (0.04, 0.02, 0.01, 0.005)]
    speeds = np.array([r[0] for r in runs])
    assert speeds.min() > 5.0
    assert speeds.max() / speeds.min() - 1.0 < 0.02
    assert max(r[1] for r in runs) < 0.05  # slamming share of the drag


def test_thesis_form_is_the_one_step_limit():
    # slam_time=None uses tau = dt without smoothing: F_stop grows as 1 / dt,
    # so the drop spike of the box grows as the step shrinks
    peaks = []
    for dt in (0.02, 0.005):
        w = _placed(BOX, PhysicsConfig(dt=dt, substeps=1, slam_time=None), lift=1.0)
        p = 0.0
        for _ in range(int(round(1.5 / dt))):
            w.step()
            p = max(p, float(np.linalg.norm(w.forces()["slamming"][0])))
        peaks.append(p)
    assert peaks[1] > 2.0 * peaks[0]


def test_slam_time_is_validated():
    with pytest.raises(ValueError, match="slam_time"):
        PhysicsConfig(slam_time=0.0)
