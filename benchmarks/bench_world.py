"""Physics throughput of the batched World (issue: foundation).

Prints JSON: single-env steps/s (gymnasium.make, calm water, no wake), and
boat-steps/s of World.step for B = 1, 16, 256 boats with the default
motorboat, with the Taichi kernel launches per step. Medians over repeats.

    python benchmarks/bench_world.py [--repeats 5] [--sizes 1 16 256]
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from _common import count_kernel_launches, median_time  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--sizes", type=int, nargs="+", default=[1, 16, 256])
    args = parser.parse_args()

    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym import backend
    from boat_gym.config import SeaConfig
    from boat_gym.simulator import SimConfig
    from boat_gym.world import World

    info = backend.init()
    out = {"arch": info.resolved, "precision": info.precision, "cpu_count": os.cpu_count()}

    env = gym.make("boat_gym/Waypoint-v0", sea_state=0, wake=False)
    env.reset(seed=0)
    action = np.array([0.7, 0.2], np.float32)

    def env_step():
        _, _, term, trunc, _ = env.step(action)
        if term or trunc:
            env.reset()

    t = median_time(env_step, args.repeats, 100)
    out["single_env_steps_per_s"] = round(1.0 / t, 1)

    rows = []
    for B in args.sizes:
        w = World.build(B, SimConfig(sea=SeaConfig(sea_state=0, wake=False)))
        z, _ = w.equilibrium_height()
        w.set_state(np.arange(B), np.tile([0.0, 0.0, z], (B, 1)))
        w.set_controls(np.full(B, 0.7), np.full(B, 0.2))
        t = median_time(w.step, args.repeats, max(3, 200 // B))
        with count_kernel_launches() as c:
            w.step()
        rows.append(
            {
                "boats": B,
                "ms_per_step": round(t * 1e3, 3),
                "boat_steps_per_s": round(B / t, 1),
                "physics_steps_per_s": round(B * w.physics.substeps / t, 1),
                "kernel_launches_per_step": c["n"],
                "triangles": w.hull.num_triangles,
            }
        )
    out["world"] = rows
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
