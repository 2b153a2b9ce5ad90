"""Render speed of boat_gym.render.Renderer; prints JSON.

    python benchmarks/bench_render.py                      # 640x480 and 96x96, CPU
    python benchmarks/bench_render.py --preset thesis --width 2560 --height 1440 --arch cuda

The scene is synthetic (boat_gym.render.synthetic: a sinusoid sea with choppy
displacement and a V-shaped wake map), with waypoint, path and station markers
and the default hull, seen by the default chase camera. Preset ``default``:
ambient map 256^2 over 100 m, wake map 256^2 over 50 m; ``thesis``: 512^2 and
512^2 over 100 m (the thesis's sizes; its 115 frames/s were on an RTX 2080
Super at 2560 x 1440). Figures are medians over ``--reps`` frames after a
warm-up frame (the first one compiles the kernel).

``pixel_obs`` (unless ``--no-pixel-obs`` or one ``--width``): the 96 x 96
pixel observations of the native vector env (``gymnasium.make_vec(
"boat_gym/Waypoint-v0", num_envs=N, vectorization_mode="vector_entry_point",
obs_type="pixels")``, default sea and wake; all N frames in one kernel launch)
for each N of ``--num-envs``: frames/s of the rendering alone
(``observations()`` after a step) and of step + render (``step``), medians
over ``--obs-reps`` calls after ``--obs-warmup`` steps (default 150: 15 s,
by which the wakes of the boats running at 0.8 throttle hold their steady
number of particles, with the envs' 10 s damping; the first steps of an
episode, with young wakes, run faster), with the CPU time of the rendering
per frame (all threads; on a shared machine the wall-clock rate also
depends on the load, printed as the 1-minute load average).
Pixel observations (at most 128 x 128 px) use ``RenderConfig.observation()``
(``shading="fast"``), larger frames the full shading; ``--shading`` forces one.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import COUNT, count_list, image_side, int_at_least  # noqa: E402  (benchmarks/ is the script's folder)

PRESETS = {"default": (256, 100.0, 256, 50.0), "thesis": (512, 100.0, 512, 100.0)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--arch", default="cpu")
    ap.add_argument("--preset", choices=sorted(PRESETS), default="default")
    ap.add_argument(
        "--width", type=image_side, default=None, help="one size instead of 640x480 + 96x96"
    )
    ap.add_argument("--height", type=image_side, default=None)
    ap.add_argument("--reps", type=COUNT, default=30)
    ap.add_argument(
        "--num-envs", type=count_list, default="1,16,64,256", help="pixel-obs batch sizes"
    )
    ap.add_argument("--obs-reps", type=COUNT, default=5)
    ap.add_argument(
        "--obs-warmup", type=int_at_least(0), default=150, help="steps before the pixel-obs timing"
    )
    ap.add_argument("--no-pixel-obs", action="store_true")
    ap.add_argument("--shading", choices=("full", "fast"), default=None)
    args = ap.parse_args()

    from boat_gym import backend

    info = backend.init(arch=args.arch)
    from boat_gym.render import Camera, RenderConfig, Renderer
    from boat_gym.render.synthetic import SinusoidSea, VWake
    from boat_gym.water.water import Water

    n, patch, m, wsize = PRESETS[args.preset]
    sea = SinusoidSea(n=n, patch_size=patch)
    state = np.zeros((1, 13))
    state[0, 3], state[0, 6] = math.cos(0.15), math.sin(0.15)
    wake = VWake(1, m=m, size=wsize, amplitude=0.3)
    wake.stamp(state)
    water = Water(1, ambient=sea, wake=wake)
    state[0, 2] = water.height([[0.0, 0.0]])[0, 0]
    markers = {
        "waypoints": np.array([[15.0, 8.0, 0.0], [30.0, -5.0, 0.0], [45.0, 10.0, 0.0]]),
        "active_waypoint": 0,
        "path": np.array([[0.0, 0.0], [15.0, 8.0], [30.0, -5.0], [45.0, 10.0]]),
        "station": (8.0, -8.0, 4.0),
    }
    if (args.width is None) != (args.height is None):
        ap.error("--width and --height go together (one frame size instead of 640x480 + 96x96)")
    sizes = [(args.width, args.height)] if args.width else [(640, 480), (96, 96)]
    results = []
    for w, h in sizes:
        cfg = None
        if args.shading == "full":
            cfg = RenderConfig()
        elif args.shading == "fast":
            cfg = RenderConfig.observation()
        r = Renderer(w or 640, h or 480, config=cfg)
        cams = Camera()
        r.render(water, state, cams, markers=markers)
        ts = []
        for k in range(args.reps):
            t0 = time.perf_counter()
            r.render(water, state, Camera(yaw=0.01 * k), markers=markers)
            ts.append(time.perf_counter() - t0)
        ts = np.array(ts)
        results.append(
            {
                "width": r.width,
                "height": r.height,
                "shading": r.config.shading,
                "fps_median": round(1.0 / float(np.median(ts)), 1),
                "ms_median": round(1000 * float(np.median(ts)), 2),
                "ms_p10": round(1000 * float(np.percentile(ts, 10)), 2),
                "ms_p90": round(1000 * float(np.percentile(ts, 90)), 2),
            }
        )
    pixel_obs = []
    if not args.no_pixel_obs and not args.width:
        for num in args.num_envs:
            pixel_obs.append(_pixel_obs(num, args.obs_reps, args.obs_warmup))
    print(
        json.dumps(
            {
                "benchmark": "render",
                "arch": info.resolved,
                "precision": info.precision,
                "preset": args.preset,
                "ambient_map": n,
                "wake_map": m,
                "reps": args.reps,
                "machine": platform.processor() or platform.machine(),
                "cpu_count": os.cpu_count(),
                "load_1min": round(os.getloadavg()[0], 1),
                "results": results,
                "pixel_obs": pixel_obs,
            },
            indent=1,
        )
    )


def _pixel_obs(num: int, reps: int, warmup: int) -> dict:
    """Frames/s of the vector env's 96 x 96 pixel observations, N boats,
    after ``warmup`` steps."""
    import gymnasium as gym

    import boat_gym  # noqa: F401

    env = gym.make_vec(
        "boat_gym/Waypoint-v0",
        num_envs=num,
        vectorization_mode="vector_entry_point",
        obs_type="pixels",
    )
    env.reset(seed=0)
    acts = np.tile(np.array([0.8, 0.1], np.float32), (num, 1))
    for _ in range(max(warmup, 1)):
        env.step(acts)
    core = env.unwrapped.core
    render, step, cpu = [], [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        env.step(acts)
        t1 = time.perf_counter()
        c1 = time.process_time()
        core.observations()
        cpu.append(time.process_time() - c1)
        t2 = time.perf_counter()
        step.append(t1 - t0)
        render.append(t2 - t1)
    env.close()
    r, s = float(np.median(render)), float(np.median(step))
    return {
        "num_envs": num,
        "size": [96, 96],
        "warmup_steps": max(warmup, 1),
        "render_ms_median": round(1e3 * r, 2),
        "render_frames_per_s": round(num / r, 1),
        "render_cpu_ms_per_frame": round(1e3 * float(np.median(cpu)) / num, 3),
        "step_render_ms_median": round(1e3 * s, 2),
        "step_render_frames_per_s": round(num / s, 1),
    }


if __name__ == "__main__":
    main()
