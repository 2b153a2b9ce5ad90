"""The V of a boat's wake, measured from the height field the envs read
(:mod:`boat_gym.water.wake_shape`); prints JSON (without the height field).

    python benchmarks/wake_v.py [--speeds 6.5 9.16] [--silhouette S]
        [--min-amplitude A] [--resolution M] [--capacity N]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from boat_gym.water.wake_shape import wake_half_angle  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import COUNT, float_in  # noqa: E402  (benchmarks/ is the script's folder)


def main(argv=None) -> None:
    import boat_gym._taichi  # noqa: F401  (banner to stderr)
    from boat_gym.config import SeaConfig

    ap = argparse.ArgumentParser(description=" ".join(__doc__.split("\n\n")[0].split()))
    ap.add_argument("--speeds", type=float_in(0.0, 50.0), nargs="+", default=[6.5, 9.16])
    ap.add_argument("--silhouette", type=COUNT, default=None)
    ap.add_argument("--min-amplitude", type=float_in(0.0, 1.0), default=None)
    ap.add_argument("--resolution", type=COUNT, default=None)
    ap.add_argument("--capacity", type=COUNT, default=None)
    args = ap.parse_args(argv)
    kw = {}
    if args.silhouette is not None:
        kw["silhouette_resolution"] = args.silhouette
    if args.min_amplitude is not None:
        kw["min_amplitude"] = args.min_amplitude
    if args.resolution is not None:
        kw["map_resolution"] = args.resolution
    if args.capacity is not None:
        kw["capacity"] = args.capacity
    sea = SeaConfig(wake=kw)
    res = []
    for u in args.speeds:
        r = wake_half_angle(u, sea)
        res.append(
            {
                k: (np.round(v, 4).tolist() if isinstance(v, np.ndarray) else v)
                for k, v in r.items()
                if k not in ("dz", "lateral", "behind")
            }
        )
    print(json.dumps({"sea": dataclasses.asdict(sea), "runs": res}, indent=1))


if __name__ == "__main__":
    main()
