"""Convergence of the physics with the step dt at a fixed 0.1 s control step.

For each dt (substeps = 0.1 s / dt, rounded; dt = 0.04 s runs 0.08 s control
steps) the default motorboat in calm water, no wake:

- top speed at full throttle (mean over the last 10 s of 60 s), m/s, and the
  slamming force's share of the drag in that steady running;
- turning-circle diameter at full throttle and full rudder, 2 U / r (U the
  speed, r the yaw rate, means over the last 20 s of 60 s), m;
- heave response: released 0.1 m above its equilibrium pose, engine off; the
  mean period of the first three oscillations (s), the decay of the
  amplitude over them (third peak over first), and the rms difference of
  z(t) over 6 s from the finest dt's, as a fraction of the 0.1 m release;
- slamming spike of a 1 m drop of the motorboat and of the 4 x 2 x 1 m box
  (substeps = 1): the peak force in units of m g.

Prints one JSON object. Usage: ``PYTHONPATH=. python benchmarks/bench_convergence.py``.
"""

from __future__ import annotations

import ast
import json
import sys

import numpy as np

from boat_gym.config import BoatConfig, PhysicsConfig, SeaConfig
from boat_gym.simulator import SimConfig
from boat_gym.world import World

DTS = (0.04, 0.02, 0.01, 0.005, 0.0025)
BOX = BoatConfig(hull="box", hull_params=dict(length=4, beam=2, depth=1), mass=2000.0)


def _world(dt, boat=None, substeps=None, **physics):
    sub = substeps or max(1, round(0.1 / dt))
    sim = SimConfig(
        sea=SeaConfig(sea_state=0, wake=False),
        boat=boat or BoatConfig(),
        physics=PhysicsConfig(dt=dt, substeps=sub, **physics),
    )
    w = World.build(1, sim)
    z, q = w.equilibrium_pose()
    return w, z[0], q


def steps_for(w, seconds: float) -> int:
    return int(round(seconds / w.physics.control_dt))


def top_speed(dt, **physics):
    w, z, q = _world(dt, **physics)
    w.set_state([0], (0, 0, z), q)
    n = steps_for(w, 60.0)
    speed, slam, drag = [], [], []
    for i in range(n):
        w.set_controls(1.0, 0.0)
        w.step()
        if i >= n - steps_for(w, 10.0):
            v = w.velocity()[0]
            u = v / np.linalg.norm(v)
            f = w.forces()
            speed.append(np.linalg.norm(v[:2]))
            slam.append(np.linalg.norm(f["slamming"][0]))
            drag.append(-(f["viscous"][0] + f["pressure"][0] + f["slamming"][0]) @ u)
    return float(np.mean(speed)), float(np.mean(slam) / np.mean(drag))


def turning_diameter(dt, **physics):
    w, z, q = _world(dt, **physics)
    w.set_state([0], (0, 0, z), q)
    n = steps_for(w, 60.0)
    d = []
    for i in range(n):
        w.set_controls(1.0, 1.0)
        w.step()
        if i >= n - steps_for(w, 20.0):
            d.append(2 * np.linalg.norm(w.velocity()[0, :2]) / abs(w.angular_velocity()[0, 2]))
    return float(np.mean(d))


def heave(dt, **physics):
    w, z, q = _world(dt, **physics)
    w.set_state([0], (0, 0, z + 0.1), q)
    t, zs = [], []
    for _ in range(steps_for(w, 6.0)):
        w.step()
        t.append(w.time[0])
        zs.append(w.position()[0, 2] - z)
    t, zs = np.array(t), np.array(zs)
    up = np.where((zs[:-1] < 0) & (zs[1:] >= 0))[0]
    tc = t[up] + (t[up + 1] - t[up]) * (-zs[up] / (zs[up + 1] - zs[up]))
    period = float(np.mean(np.diff(tc[:4]))) if len(tc) > 1 else float("nan")
    peaks = [zs[a:b].max() for a, b in zip(up[:-1], up[1:], strict=True)]
    decay = float(peaks[2] / peaks[0]) if len(peaks) > 2 else float("nan")
    return period, decay, t, zs


def drop_peak(dt, boat=None, **physics):
    w, z, q = _world(dt, boat, substeps=1, **physics)
    w.set_state([0], (0, 0, z + 1.0), q)
    peak = 0.0
    for _ in range(steps_for(w, 2.0)):
        w.step()
        peak = max(peak, float(np.linalg.norm(w.forces()["slamming"][0])))
    return peak / (w.hull.mass * w.physics.gravity)


def main(dts=DTS, **physics) -> dict:
    rows = {}
    ref_t = ref_z = None
    for dt in sorted(dts):
        speed, share = top_speed(dt, **physics)
        period, decay, t, zs = heave(dt, **physics)
        if ref_t is None:
            ref_t, ref_z = t, zs
        rms = float(np.sqrt(np.mean((np.interp(ref_t, t, zs) - ref_z) ** 2)) / 0.1)
        rows[dt] = dict(
            top_speed=speed,
            slamming_share_of_drag=share,
            turning_diameter=turning_diameter(dt, **physics),
            heave_period=period,
            heave_decay=decay,
            heave_rms_vs_finest=rms,
            drop_peak_motorboat_mg=drop_peak(dt, **physics),
            drop_peak_box_mg=drop_peak(dt, BOX, **physics),
        )
    finest = rows[min(rows)]
    for r in rows.values():
        for k in ("top_speed", "turning_diameter", "heave_period", "heave_decay",
                  "drop_peak_motorboat_mg",
                  "drop_peak_box_mg"):  # fmt: skip
            r[k + "_rel_err"] = r[k] / finest[k] - 1.0 if finest[k] else None
    return {"control_step_s": 0.1, "reference_dt": min(rows), "by_dt": rows}


if __name__ == "__main__":
    # optional PhysicsConfig overrides as key=value (value a Python literal), e.g. slam_time=None
    extra = {k: ast.literal_eval(v) for k, v in (a.split("=", 1) for a in sys.argv[1:])}
    print(json.dumps(main(**extra), indent=1))
