"""Step + render of the default env against MuJoCo's HalfCheetah-v5; prints JSON.

    MUJOCO_GL=osmesa python benchmarks/bench_render_vs_mujoco.py [--rounds 7 --steps 10]

Times, alternately in one process (so both see the same machine load), a
block of ``--steps`` ``step`` + ``render()`` calls of ``boat_gym/Waypoint-v0``
(default sea and wake, rgb_array 640 x 480, a fixed action) and of
Gymnasium's ``HalfCheetah-v5`` (rgb_array 640 x 480, random actions), and
reports the medians over ``--rounds`` blocks and the ratio of the frame
rates (``ratio`` > 1: boat_gym is faster). It also times the pixel
observations of the native vector env (``obs_type="pixels"``, 96 x 96, one
frame per boat per step, step included). MuJoCo needs an OpenGL backend:
``MUJOCO_GL=egl`` with a GPU driver, or ``osmesa`` (``apt-get install
libosmesa6``; a software rasteriser on the CPU). Needs ``pip install mujoco``
(not a boat_gym dependency). Without MuJoCo only the boat_gym figures are given.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import COUNT  # noqa: E402  (benchmarks/ is the script's folder)


def _block(env, steps: int, action) -> float:
    t = time.perf_counter()
    for _ in range(steps):
        a = action() if callable(action) else action
        _, _, term, trunc, _ = env.step(a)
        env.render()
        if term or trunc:
            env.reset()
    return (time.perf_counter() - t) / steps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=COUNT, default=7)
    ap.add_argument("--steps", type=COUNT, default=10)
    ap.add_argument("--num-envs", type=COUNT, default=16, help="boats of the pixel-obs vector env")
    args = ap.parse_args()

    import gymnasium as gym

    import boat_gym  # noqa: F401

    boat = gym.make("boat_gym/Waypoint-v0", render_mode="rgb_array")
    boat.reset(seed=0)
    boat_action = np.array([0.8, 0.1], np.float32)
    _block(boat, 3, boat_action)  # compile
    cheetah, cheetah_err = None, None
    try:
        cheetah = gym.make("HalfCheetah-v5", render_mode="rgb_array", width=640, height=480)
        cheetah.reset(seed=0)
        cheetah.action_space.seed(0)
        _block(cheetah, 3, cheetah.action_space.sample)
    except Exception as exc:  # no mujoco, or no OpenGL backend
        cheetah, cheetah_err = None, f"{type(exc).__name__}: {exc}"
    tb, tc = [], []
    for _ in range(args.rounds):
        tb.append(_block(boat, args.steps, boat_action))
        if cheetah is not None:
            tc.append(_block(cheetah, args.steps, cheetah.action_space.sample))
    out = {
        "benchmark": "step_render_vs_halfcheetah",
        "size": [640, 480],
        "rounds": args.rounds,
        "steps_per_round": args.steps,
        "machine": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "load_1min_after_rounds": round(os.getloadavg()[0], 1),
        "boat_ms_median": round(1e3 * statistics.median(tb), 2),
        "boat_fps_median": round(1.0 / statistics.median(tb), 2),
    }
    if cheetah is not None:
        out["mujoco_gl"] = os.environ.get("MUJOCO_GL", "")
        out["halfcheetah_ms_median"] = round(1e3 * statistics.median(tc), 2)
        out["halfcheetah_fps_median"] = round(1.0 / statistics.median(tc), 2)
        out["ratio"] = round(statistics.median(tc) / statistics.median(tb), 2)
        out["ratio_per_round"] = [round(c / b, 2) for b, c in zip(tb, tc, strict=True)]
        cheetah.close()
    else:
        out["halfcheetah"] = f"not timed ({cheetah_err})"
    boat.close()

    venv = gym.make_vec(
        "boat_gym/Waypoint-v0",
        num_envs=args.num_envs,
        vectorization_mode="vector_entry_point",
        obs_type="pixels",
    )
    venv.reset(seed=0)
    acts = np.tile(boat_action, (args.num_envs, 1))
    for _ in range(3):
        venv.step(acts)
    ts = []
    for _ in range(args.rounds):
        t = time.perf_counter()
        for _ in range(args.steps):
            venv.step(acts)
        ts.append((time.perf_counter() - t) / args.steps)
    out["pixel_obs"] = {
        "num_envs": args.num_envs,
        "size": [96, 96],
        "step_ms_median": round(1e3 * statistics.median(ts), 2),
        "frames_per_s": round(args.num_envs / statistics.median(ts), 1),
    }
    venv.close()
    out["load_1min_end"] = round(os.getloadavg()[0], 1)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
