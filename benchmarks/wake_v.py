"""The V of a boat's wake, measured from the height field the envs read.

    PYTHONPATH=. python benchmarks/wake_v.py [--speeds 6.5 9.16] [--json]

:func:`wake_half_angle` builds a one-boat world exactly as the envs do
(:func:`boat_gym.envs.sim.build_world` from a :class:`SeaConfig`, calm
water), tows the default boat straight along +x at a constant speed U,
samples :meth:`World.surface_height` (ambient + the wake's full map, the
``water_height`` path) on a grid behind it, finds the wake's edge at several
stations behind the boat (the outermost point where ``|dz|`` exceeds a
fraction of the peak behind the boat) and fits the half-angle of the edge line.
With the particle speed c the envelope of the wake is the Mach cone of
half-angle ``asin(c / U)``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

__all__ = ["tow", "wake_half_angle", "edge_half_angle"]


def tow(speed: float, sea=None, steps: int = 60, boat=None, physics=None):
    """A world with one boat towed at ``speed`` (m/s) along +x for ``steps``
    control steps in calm water (speed, heading, y and attitude held each
    step; heave free). Returns the :class:`World`."""
    from boat_gym.config import BoatConfig, PhysicsConfig, SeaConfig
    from boat_gym.envs.sim import build_world

    sea = SeaConfig() if sea is None else sea
    sea = dataclasses.replace(sea, sea_state=0, wind_speed=None)
    w = build_world(1, sea, boat or BoatConfig(), physics or PhysicsConfig())
    z, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z), velocity=(speed, 0.0, 0.0))
    for _ in range(int(steps)):
        w.step()
        s = w.state_np[0]
        w.set_state([0], (s[0], 0.0, s[2]), velocity=(speed, 0.0, s[9]), evaluate=False)
    return w


def edge_half_angle(
    dz: np.ndarray,
    behind: np.ndarray,
    lateral: np.ndarray,
    stations: np.ndarray,
    fraction: float = 0.1,
) -> dict:
    """Half-angle (deg) of the wake's edge in a height field.

    Args:
        dz: ``(S, K)`` surface heights, m, at distances ``behind[s]`` (m)
            behind the boat and lateral offsets ``lateral[k]`` (m, both signs).
        stations: indices into ``behind`` to use.
        fraction: the edge is the outermost ``|lateral|`` where ``|dz|``
            exceeds ``fraction`` x the peak ``|dz|`` over all the stations.

    Returns ``{"angle": deg, "edge": (len(stations),) m, "behind": m, "peak": m}``
    (angle of the least-squares line through the edges on both sides).
    """
    edge, peak = [], []
    level = fraction * float(np.abs(dz[stations]).max())
    for s in stations:
        a = np.abs(dz[s])
        peak.append(float(a.max()))
        left = lateral[(a > level) & (lateral > 0)]
        right = lateral[(a > level) & (lateral < 0)]
        e_l = float(left.max()) if left.size else 0.0
        e_r = float(-right.min()) if right.size else 0.0
        edge.append(0.5 * (e_l + e_r))
    d = behind[stations]
    slope = np.polyfit(d, np.asarray(edge), 1)[0]
    return {
        "angle": math.degrees(math.atan(slope)),
        "edge": np.asarray(edge),
        "behind": d,
        "peak": np.asarray(peak),
    }


def wake_half_angle(
    speed: float,
    sea=None,
    steps: int = 60,
    near: float = 10.0,
    far: float = 18.0,
    fraction: float = 0.1,
    cell: float = 0.25,
) -> dict:
    """Tow the envs' boat at ``speed`` (m/s) with the wake settings of ``sea``
    (a :class:`SeaConfig`; default the envs') and measure the V.

    Args:
        steps: control steps towed (the wake must reach ``far`` behind).
        near, far: stations from ``near`` to ``far`` m behind the centre of
            mass (within the 40 m map's rear half by default).
        fraction: edge threshold, fraction of the peak |dz| behind the boat.
        cell: sampling spacing of the height field, m.

    Returns ``{"angle": deg, "expected": asin(c/U) deg, "ratio", "peak": m,
    "edge": m, "behind": m, "particles": live count}``.
    """
    w = tow(speed, sea, steps)
    wake = w.water.wake
    c = wake.config.particle_speed
    x0 = float(w.position()[0, 0])
    half = 0.5 * wake.config.map_size - 1.0
    behind = np.arange(near, far + 1e-9, 1.0)
    lateral = np.arange(-half, half + 1e-9, cell)
    bb, ll = np.meshgrid(behind, lateral, indexing="ij")
    pts = np.stack([x0 - bb, ll], -1).reshape(-1, 2)
    dz = w.surface_height(pts)[0].reshape(bb.shape)
    out = edge_half_angle(dz, behind, lateral, np.arange(behind.size), fraction)
    expected = math.degrees(math.asin(min(1.0, c / speed)))
    out.update(
        expected=expected,
        ratio=out["angle"] / expected,
        speed=float(speed),
        particle_speed=c,
        particles=int(wake.num_particles[0]),
        max_dz=float(np.abs(dz).max()),
    )
    return out


def main(argv=None) -> None:
    from boat_gym.config import SeaConfig

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", type=float, nargs="+", default=[6.5, 9.16])
    ap.add_argument("--silhouette", type=int, default=None)
    ap.add_argument("--min-amplitude", type=float, default=None)
    ap.add_argument("--resolution", type=int, default=None)
    args = ap.parse_args(argv)
    kw = {}
    if args.silhouette is not None:
        kw["wake_silhouette"] = args.silhouette
    if args.min_amplitude is not None:
        kw["wake_min_amplitude"] = args.min_amplitude
    if args.resolution is not None:
        kw["wake_resolution"] = args.resolution
    sea = SeaConfig(**kw)
    res = []
    for u in args.speeds:
        r = wake_half_angle(u, sea)
        res.append(
            {
                k: (v.round(3).tolist() if isinstance(v, np.ndarray) else v)
                for k, v in r.items()
            }
        )
    print(json.dumps({"sea": dataclasses.asdict(sea), "runs": res}, indent=1))


if __name__ == "__main__":
    main()
