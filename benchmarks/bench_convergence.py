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

Prints one JSON object: ``control_step_s``, ``reference_dt`` (the finest
dt) and ``by_dt`` (per dt the figures above and each one's ``_rel_err``, its
relative difference from the finest dt's).

    PYTHONPATH=. python benchmarks/bench_convergence.py [--dts 0.04,0.01,...] [key=value ...]

``key=value`` overrides a PhysicsConfig field (value a Python literal, e.g.
``slam_time=None``) in every run; ``"dts=(0.05, 0.01)"`` is another way of
giving ``--dts``.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import json
import os
import sys

import numpy as np

from boat_gym.config import BoatConfig, PhysicsConfig, SeaConfig
from boat_gym.simulator import SimConfig
from boat_gym.world import World

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import float_in, float_list  # noqa: E402  (benchmarks/ is the script's folder)

DTS = (0.04, 0.02, 0.01, 0.005, 0.0025)
BOX = BoatConfig(hull="box", hull_params=dict(length=4, beam=2, depth=1), mass=2000.0)


def _world(dt, boat=None, substeps=None, **physics):
    sub = substeps or substeps_for(dt)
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


def substeps_for(dt: float) -> int:
    """Physics steps per control step of about 0.1 s at ``dt``."""
    return max(1, round(0.1 / dt))


def run(dts=DTS, **physics) -> dict:
    """The figures of every dt in ``dts`` with the PhysicsConfig overrides ``physics``."""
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


#: PhysicsConfig fields key=value may set (dt and substeps come from --dts)
OVERRIDABLE = tuple(
    f.name for f in dataclasses.fields(PhysicsConfig) if f.name not in ("dt", "substeps")
)
DT = float_in(0.0, 0.05)


def _override(text: str) -> tuple[str, object]:
    """An argparse type: ``key=value``, the value a Python literal."""
    key, eq, value = text.partition("=")
    key = key.strip()
    if not eq or key not in ("dts", *OVERRIDABLE):
        raise argparse.ArgumentTypeError(
            f"expected key=value with key dts or a PhysicsConfig field "
            f"({', '.join(OVERRIDABLE)}), got {text!r}"
        )
    try:
        parsed = ast.literal_eval(value.strip())
    except (ValueError, SyntaxError):
        raise argparse.ArgumentTypeError(
            f"{key}: the value must be a Python literal (a number, True, None, ...), got {value!r}"
        ) from None
    if key == "dts":
        items = parsed if isinstance(parsed, (tuple, list)) else None
        if not items or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in items):
            raise argparse.ArgumentTypeError(
                f"dts: expected a non-empty tuple of numbers, got {value!r}"
            )
        parsed = tuple(DT(repr(float(v))) for v in items)
    return key, parsed


def parse_args(argv=None) -> argparse.Namespace:
    """The command line: ``dts`` (a tuple, finest last) and ``physics`` (the overrides)."""
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--dts", type=float_list(0.0, 0.05), default=None, metavar="DT,DT,...",
                    help=f"physics steps to compare, s, comma-separated, each in (0, 0.05] and "
                         f"at least 0.002 (at most 50 substeps) "
                         f"(default: {','.join(map(str, DTS))})")  # fmt: skip
    ap.add_argument("overrides", type=_override, nargs="*", metavar="key=value",
                    help="a PhysicsConfig field for every run, the value a Python literal "
                         "(e.g. slam_time=None), or dts=(...)")  # fmt: skip
    args = ap.parse_args(argv)
    physics = {}
    for key, value in args.overrides:
        if key in physics or (key == "dts" and args.dts is not None):
            ap.error(f"{key} is given twice" + (" (--dts and dts=)" if key == "dts" else ""))
        physics[key] = value
    dts = physics.pop("dts", None) or args.dts or DTS
    for dt in dts:
        try:
            PhysicsConfig(dt=dt, substeps=substeps_for(dt), **physics)
        except (TypeError, ValueError) as exc:
            ap.error(f"dt = {dt:g} s ({substeps_for(dt)} substeps) with {physics}: {exc}")
    args.dts, args.physics = tuple(dts), physics
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    print(json.dumps(run(args.dts, **args.physics), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
