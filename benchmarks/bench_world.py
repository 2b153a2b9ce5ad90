"""Physics throughput of the batched World (issue: foundation).

Prints JSON:

- single-env steps/s (gymnasium.make, calm water, no wake);
- ``world``: boat-steps/s of World.step for B boats with the default
  motorboat in calm water, with the Taichi kernel launches per step;
- ``physics_kernel``: the hull physics kernel alone (``World._run``, one
  control step of every boat: surface window, clipping, forces,
  integration) in the default task's vector env (``Waypoint-v0`` through its
  ``vector_entry_point``: sea state 4, wake on), ms per step, and per boat.

Medians over repeats.

    python benchmarks/bench_world.py [--repeats 5] [--sizes 1 16 64 256]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from _common import COUNT, count_kernel_launches, median_time  # noqa: E402


def physics_kernel_ms(num_envs: int, steps: int, repeats: int, **env_kwargs) -> tuple:
    """Wall time (ms) of ``World._run`` per control step in the default
    Waypoint vector env of ``num_envs`` boats (driving with a fixed action):
    the median of the repeats' medians, and the fastest step (on a shared
    machine the median carries the other processes' load)."""
    import gymnasium as gym

    env = gym.make_vec(
        "boat_gym/Waypoint-v0",
        num_envs=num_envs,
        vectorization_mode="vector_entry_point",
        **env_kwargs,
    )
    env.reset(seed=0)
    world = env.unwrapped.world if hasattr(env, "unwrapped") else env.world
    times = []
    original = world._run

    def timed(*args, **kwargs):
        t = time.perf_counter()
        original(*args, **kwargs)
        times.append(time.perf_counter() - t)

    world._run = timed
    action = np.tile(np.array([0.8, 0.3], np.float32), (num_envs, 1))
    samples, fastest = [], float("inf")
    for _ in range(repeats):
        times.clear()
        for _ in range(steps):
            env.step(action)
        samples.append(statistics.median(times))
        fastest = min(fastest, min(times))
    world._run = original
    env.close()
    return 1e3 * statistics.median(samples), 1e3 * fastest


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=COUNT, default=5)
    parser.add_argument("--sizes", type=COUNT, nargs="+", default=[1, 16, 64, 256])
    parser.add_argument("--no-world", action="store_true", help="only the physics kernel rows")
    args = parser.parse_args()

    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym import backend
    from boat_gym.config import SeaConfig
    from boat_gym.simulator import SimConfig
    from boat_gym.world import World

    info = backend.init()
    out = {"arch": info.resolved, "precision": info.precision, "cpu_count": os.cpu_count()}

    if not args.no_world:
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
                    "physics_triangles": int(w.faces.shape[0]),
                }
            )
        out["world"] = rows

    rows = []
    for B in args.sizes:
        ms, fastest = physics_kernel_ms(B, max(10, 400 // B), args.repeats)
        rows.append(
            {
                "boats": B,
                "ms_per_step": round(ms, 4),
                "ms_per_boat": round(ms / B, 4),
                "ms_fastest_step": round(fastest, 4),
            }
        )
    out["physics_kernel"] = rows
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
