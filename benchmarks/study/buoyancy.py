"""Full-vector vs vertical-only buoyancy -> drift in beam seas.

    python benchmarks/study/buoyancy.py [--quick] [--out DIR]

``PhysicsConfig.buoyancy_full_vector``: True integrates the hydrostatic
pressure over the wetted hull as a vector (the default); False keeps only its
vertical component, as the source thesis does. The box (4 x 2 x 1 m,
2000 kg) and the default motorboat, engine off, heading +x, released at rest
in beam seas travelling towards +y: a regular wave (15 m, 0.4 m amplitude; one
boat, as every boat in it moves alike) and the irregular sea of WMO sea state
4 (128 boats, each on its own sea, seeds 400-527). Reported per row: the sway
drift (slope of a straight line through the boats' mean y(t) after 10 s, m/s,
positive with the waves) with, over the boats, the standard error of their
own slopes and how many of them are positive; the final y of every boat, its
mean, median, min and max; the scatter of y about each boat's straight line
(standard deviation, m); the largest heading change (deg); and the mean track
y(t) with the band of the middle half of the boats (25-75 %).
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import _study as C  # noqa: E402

#: the boats of the irregular sea (each on its own seeded sea)
SEA_BOATS = 128
SEED0 = 400


def _boat(name):
    """The boat config of a hull name: the 4 x 2 x 1 m, 2000 kg box, or the
    named hull with its defaults."""
    from boat_gym.config import BoatConfig

    if name == "box":
        return BoatConfig(
            hull="box", hull_params=dict(length=4.0, beam=2.0, depth=1.0), mass=2000.0
        )
    return BoatConfig(hull=name)


def drift(boat, hull, full: bool, sea: str, seconds: float, settle: float, boats: int) -> dict:
    from boat_gym.config import PhysicsConfig, SeaConfig
    from boat_gym.simulator import SimConfig
    from boat_gym.world import World

    physics = PhysicsConfig(buoyancy_full_vector=full)
    seeds = []
    if sea == "regular":
        w = C.wave_world(hull, physics, C.regular_wave(math.pi / 2, 15.0, 0.4), num_boats=boats)
    else:
        sim = SimConfig(
            boat=boat,
            sea=SeaConfig(sea_state=4, wind_direction=math.pi / 2, wake=False),
            physics=physics,
        )
        seeds = list(range(SEED0, SEED0 + boats))
        w = World.build(boats, sim, seeds=seeds, hull=hull)
        z_eq, _ = w.equilibrium_height()
        h0 = w.surface_height(np.zeros((1, 2)))[:, 0]
        pos = np.zeros((boats, 3))
        pos[:, 2] = z_eq + h0
        w.set_state(np.arange(boats), pos)
    dt = w.physics.control_dt
    t, y, yaw = [], [], []
    for i in range(int(round(seconds / dt))):
        w.step()
        t.append((i + 1) * dt)
        y.append(w.position()[:, 1].copy())
        yaw.append(C.euler(w)[:, 2])
    t, y = np.array(t), np.array(y)  # (T,), (T, B)
    yaw = np.degrees(np.unwrap(np.array(yaw), axis=0))
    tail = t >= settle
    fit = np.polyfit(t[tail], y[tail], 1)  # (2, B): each boat's slope and intercept
    slopes = fit[0]
    resid = y[tail] - (t[tail, None] * fit[0] + fit[1])
    final = y[-1]
    turn = np.abs(yaw - yaw[0]).max(axis=0)  # (B,) largest heading change of each boat, deg
    every = max(1, len(t) // 200)
    row = {
        "boats": boats,
        "seeds": seeds,
        # the slope of the mean track is the mean of the boats' slopes
        "drift_velocity": float(slopes.mean()),
        "drift_velocity_boats": slopes.tolist(),
        "sway_std": float(np.mean(np.std(resid, axis=0))),
        "final_y": float(final.mean()),
        "final_y_median": float(np.median(final)),
        "final_y_min": float(final.min()),
        "final_y_max": float(final.max()),
        "final_y_boats": final.tolist(),
        "boats_down_wave": int(np.sum(slopes > 0)),
        "yaw_max_deg": float(turn.max()),
        "yaw_median_deg": float(np.median(turn)),
        "boats_yawed_90": int(np.sum(turn > 90.0)),
        "yaw_max_deg_boats": turn.tolist(),
        "t": t[::every],
        "y": y[::every].mean(axis=1),
        "y_q25": np.percentile(y[::every], 25, axis=1),
        "y_q75": np.percentile(y[::every], 75, axis=1),
    }
    if boats > 1:
        row["drift_velocity_sem"] = float(slopes.std(ddof=1) / math.sqrt(boats))
    return row


def run(quick: bool) -> dict:
    from boat_gym.simulator import boat_hull

    seconds, settle = (6.0, 2.0) if quick else (120.0, 10.0)
    hulls = ["box"] if quick else ["box", "motorboat"]
    seas = ["regular"] if quick else ["regular", "sea_state_4"]
    rows = []
    for name in hulls:
        boat = _boat(name)
        hull = boat_hull(boat)
        for sea in seas:
            for full in (True, False):
                n = 1 if sea == "regular" else SEA_BOATS
                r = drift(boat, hull, full, sea, seconds, settle, n)
                rows.append({"hull": name, "sea": sea, "full_vector": full, **r})
    return {"rows": rows, "seconds": seconds, "settle": settle}


def plot(data: dict, out) -> list:
    plt = C.pyplot()
    rows = data["rows"]
    combos = sorted({(r["hull"], r["sea"]) for r in rows})
    fig, axes = plt.subplots(1, len(combos), figsize=(4.5 * len(combos), 4), squeeze=False)
    for ax, (hull, sea) in zip(axes[0], combos, strict=True):
        for r in rows:
            if (r["hull"], r["sea"]) != (hull, sea):
                continue
            color = "tab:blue" if r["full_vector"] else "tab:orange"
            lab = "full vector" if r["full_vector"] else "vertical only (thesis)"
            v = f"{r['drift_velocity'] * 100:+.1f}"
            if r["boats"] > 1:
                v += f" +/- {r['drift_velocity_sem'] * 100:.1f}"
                ax.fill_between(r["t"], r["y_q25"], r["y_q75"], color=color, alpha=0.2, lw=0)
                lab += f" (mean of {r['boats']})"
            ax.plot(r["t"], r["y"], color=color, label=f"{lab}: {v} cm/s")
        ax.set(xlabel="time (s)", ylabel="sway y (m), waves towards +y", title=f"{hull}, {sea}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Drift in beam seas, engine off (band: 25-75 % of the boats)")
    fig.tight_layout()
    p = os.path.join(out, "buoyancy.png")
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return [p]


def main(argv=None) -> dict:
    return C.main("buoyancy", __doc__, run, plot, argv)


if __name__ == "__main__":
    main()
