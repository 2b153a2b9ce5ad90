"""Env throughput of the boat_gym tasks; prints JSON.

    python benchmarks/bench_envs.py            # default sea (each env's), wakes on
    python benchmarks/bench_envs.py --calm     # calm water, no wake
    python benchmarks/bench_envs.py --quick    # fewer steps and repeats, N up to 64

Single env: ``gymnasium.make(id)`` steps/s of every task (a fixed action,
reset when an episode ends), median over ``--repeats`` runs of ``--steps``
steps after a warm-up. Vector env: ``gymnasium.make_vec(id, num_envs=N,
vectorization_mode="vector_entry_point")`` boat-steps/s (N x steps/s) for
N = 1, 16, 64, 256 (``--sizes``), same medians, for ``--vector-tasks``
(default: Waypoint and Seakeeping). Every sub-env has its own sea and wake;
``--shared-water`` puts one ocean under all of them. The speed targets are
ratios to MuJoCo's HalfCheetah-v5 timed in the same run: ``bench_speed.py``
checks them (this script reports every task's throughput, without a target).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import platform
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import COUNT  # noqa: E402  (benchmarks/ is the script's folder)

sys.path.insert(0, os.path.dirname(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))

TASKS = ("Waypoint", "PathFollow", "StationKeeping", "Seakeeping")


def _median_rate(run, steps: int, repeats: int) -> tuple[float, float, float]:
    """(median, min, max) of steps / wall time over ``repeats`` runs."""
    run(max(2, steps // 5))  # warm-up (kernel compilation)
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        run(steps)
        rates.append(steps / (time.perf_counter() - t))
    return statistics.median(rates), min(rates), max(rates)


def bench_single(env_id: str, kw: dict, steps: int, repeats: int) -> dict:
    import gymnasium as gym

    env = gym.make(env_id, **kw)
    env.reset(seed=0)
    action = np.array([0.5, 0.1], np.float32)

    def run(n: int) -> None:
        for _ in range(n):
            _, _, term, trunc, _ = env.step(action)
            if term or trunc:
                env.reset()

    med, lo, hi = _median_rate(run, steps, repeats)
    env.close()
    return {"steps_per_s": round(med, 1), "min": round(lo, 1), "max": round(hi, 1)}


def bench_vector(env_id: str, n: int, kw: dict, steps: int, repeats: int, shared: bool) -> dict:
    import gymnasium as gym

    t0 = time.perf_counter()
    venv = gym.make_vec(
        env_id, num_envs=n, vectorization_mode="vector_entry_point", shared_water=shared, **kw
    )
    venv.reset(seed=0)
    build_s = time.perf_counter() - t0
    actions = np.tile(np.array([0.5, 0.1], np.float32), (n, 1))

    def run(k: int) -> None:
        for _ in range(k):
            venv.step(actions)  # next-step autoreset inside

    med, lo, hi = _median_rate(run, steps, repeats)
    venv.close()
    return {
        "num_envs": n,
        "boat_steps_per_s": round(med * n, 1),
        "env_steps_per_s": round(med, 2),
        "min_boat_steps_per_s": round(lo * n, 1),
        "max_boat_steps_per_s": round(hi * n, 1),
        "build_and_reset_s": round(build_s, 2),
    }


def main() -> None:
    """Runs the benchmarks with stdout sent to stderr (Taichi prints banners
    there), then prints the JSON alone on stdout. boat_gym (and Taichi) is
    imported first: Taichi imported under a redirected stdout would take it
    for a notebook and flush a print buffer around every kernel call."""
    import boat_gym._taichi  # noqa: F401

    with contextlib.redirect_stdout(sys.stderr):
        out = run()
    print(json.dumps(out, indent=2))


def run() -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calm", action="store_true", help="calm water, no wake")
    ap.add_argument("--quick", action="store_true", help="fewer steps and repeats, N up to 64")
    ap.add_argument("--sizes", type=COUNT, nargs="+", default=None)
    ap.add_argument("--repeats", type=COUNT, default=None)
    ap.add_argument("--steps", type=COUNT, default=None, help="single-env steps per repeat")
    ap.add_argument("--vector-tasks", nargs="+", choices=TASKS, default=["Waypoint", "Seakeeping"])
    ap.add_argument(
        "--shared-water",
        action="store_true",
        help="one ocean for all sub-envs (each keeps its own wake)",
    )
    ap.add_argument("--arch", default="cpu")
    args = ap.parse_args()
    repeats = args.repeats or (3 if args.quick else 5)
    steps = args.steps or (50 if args.quick else 200)
    sizes = args.sizes or ([1, 16, 64] if args.quick else [1, 16, 64, 256])

    import boat_gym  # noqa: F401
    from boat_gym import backend

    info = backend.init(arch=args.arch)
    kw = dict(sea_state=0, wake=False) if args.calm else {}
    out = {
        "arch": info.resolved,
        "precision": getattr(info, "precision", None),
        "cpu_count": os.cpu_count(),
        "python": platform.python_version(),
        "sea": "calm, no wake"
        if args.calm
        else "each env's default sea (Seakeeping: WMO 5, else 4), wakes on",
        "repeats": repeats,
        "single_env": {},
        "vector_env": {},
        "targets": "see benchmarks/bench_speed.py (ratios to HalfCheetah-v5)",
    }
    for name in TASKS:
        out["single_env"][name] = bench_single(f"boat_gym/{name}-v0", kw, steps, repeats)
    for name in args.vector_tasks:
        rows = []
        for n in sizes:
            vsteps = max(5, (steps * 2) // max(n, 1)) if n > 1 else steps
            rows.append(
                bench_vector(
                    f"boat_gym/{name}-v0", n, kw, max(vsteps, 10), repeats, args.shared_water
                )
            )
        out["vector_env"][name] = rows
    return out


if __name__ == "__main__":
    main()
