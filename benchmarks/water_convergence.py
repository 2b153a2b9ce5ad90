"""Convergence of the water with its resolutions; prints JSON.

    PYTHONPATH=. python benchmarks/water_convergence.py [--part hs|wake|all] [--quick]

**hs**: 4 std(h) where the hulls sample the sea (``Ocean.height``: the
bilinear, choppy-inverted sampler of ``surface.ambient_sample``) over the
Pierson-Moskowitz Hs, at uniformly random points and at the grid points, for
sea states 3-6 at the default patch, against the ocean grid N, with and
without the interpolation gain (:func:`hs_ratios`).

**wake**: the half-angle of the V in the height field over ``asin(c/U)`` and
the mean crest height behind the boat (:func:`boat_gym.water.wake_shape.wake_half_angle`) at
6.5 and 9.16 m/s against the silhouette S, the map resolution M (40 m map),
the minimum particle amplitude and the ring capacity, one at a time from the
envs' defaults, and the particles alive.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.dirname(__file__))

__all__ = ["hs_ratios"]


def hs_ratios(
    sea_state: int,
    resolution: int = 64,
    interpolation_gain: bool = True,
    choppiness: float = 1.0,
    worlds: int = 16,
    points: int = 1000,
    times=(0.0, 7.3, 19.1),
    seed: int = 100,
) -> dict:
    """4 std(h) / Hs of ``worlds`` seas of a sea state at the default
    patch, sampled at ``points`` random points and as many grid points per
    world at each of ``times`` (s). Returns ``{"random", "nodes", "patch",
    "cell"}`` (ratios; m)."""
    from boat_gym.water.ocean import Ocean
    from boat_gym.water.spectra import sea_state_hs

    sea = Ocean.from_sea_state(
        sea_state,
        resolution=resolution,
        choppiness=choppiness,
        num_worlds=worlds,
        seed=list(range(seed, seed + worlds)),
        interpolation_gain=interpolation_gain,
    )
    patch = sea.patch_size
    rng = np.random.default_rng(0)
    rand, nodes = [], []
    for t in times:
        sea.advance(t)
        rand.append(sea.height(rng.uniform(0.0, patch, size=(worlds, points, 2))))
        grid = rng.integers(0, resolution, size=(worlds, points, 2)) * (patch / resolution)
        nodes.append(sea.height(grid))
    hs = sea_state_hs(sea_state)
    return {
        "random": float(4.0 * np.std(rand) / hs),
        "nodes": float(4.0 * np.std(nodes) / hs),
        "patch": patch,
        "cell": patch / resolution,
    }


def _hs_part(quick: bool) -> dict:
    sizes = (32, 64, 128) if quick else (32, 64, 128, 256)
    out = {}
    for gain in (True, False):
        rows = {}
        for n in sizes:
            rows[n] = {
                s: {k: round(v, 4) for k, v in hs_ratios(s, n, gain).items()} for s in (3, 4, 5, 6)
            }
        out["gain" if gain else "no_gain"] = rows
    return out


def _wake_part(quick: bool) -> dict:
    from boat_gym.config import SeaConfig
    from boat_gym.water.wake_shape import wake_half_angle

    base = SeaConfig()
    sweeps = {
        "wake_silhouette": (8, 16, 32) if quick else (8, 16, 32, 64),
        "wake_resolution": (32, 64, 128),
        "wake_min_amplitude": (1e-3, 5e-4, 3e-4, 2e-4, 1e-4, 1e-5),
        "wake_capacity": (4096, 8192, 16384, 65536),
    }
    if quick:
        sweeps["wake_min_amplitude"] = (1e-3, 2e-4, 1e-5)
        sweeps["wake_capacity"] = (8192, 65536)
    field = {old: key for old, (_, key) in SeaConfig.deprecated_keys.items()}

    def with_wake(sea, **changes):
        return sea.replace(wake=sea.wake.replace(**{field[k]: v for k, v in changes.items()}))

    out = {"defaults": {k: getattr(base.wake, field[k]) for k in sweeps}, "sweeps": {}}
    for name, values in sweeps.items():
        rows = []
        for v in values:
            sea = with_wake(base, **{name: v})
            if name == "wake_min_amplitude" and v < 1e-4:
                sea = with_wake(sea, wake_capacity=65536)
            row = {"value": v, "wake_capacity": sea.wake.capacity}
            for u in (6.5, 9.16):
                r = wake_half_angle(u, sea)
                row[f"ratio_{u}"] = round(r["ratio"], 3)
                row[f"crest_mm_{u}"] = round(1e3 * r["crest"], 2)
                row[f"particles_{u}"] = r["particles"]
            rows.append(row)
            print(name, row, file=sys.stderr, flush=True)
        out["sweeps"][name] = rows
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", choices=("hs", "wake", "all"), default="all")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    import boat_gym._taichi  # noqa: F401  (banner to stderr)

    out = {}
    if args.part in ("hs", "all"):
        out["hs"] = _hs_part(args.quick)
    if args.part in ("wake", "all"):
        out["wake"] = _wake_part(args.quick)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
