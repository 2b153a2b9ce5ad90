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
(not a boat_gym dependency). Without MuJoCo, or where its offscreen rendering
fails (no OpenGL / OSMesa / EGL library, no display for the default glfw),
only the boat_gym figures are given: the HalfCheetah figures are null,
``halfcheetah_error`` says why and ``halfcheetah_hint`` (also on stderr)
what to install or set.
"""

from __future__ import annotations

import argparse
import contextlib
import gc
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


OSMESA = "MUJOCO_GL=osmesa with the OSMesa library (apt install libosmesa6)"
EGL = "MUJOCO_GL=egl with an EGL driver (a GPU driver, or Mesa's libegl1)"


def mujoco_hint(error: str, mujoco_gl: str) -> str:
    """What to install or set, for MuJoCo's failure ``error`` under ``MUJOCO_GL``."""
    text = error.lower()
    gl = mujoco_gl.strip().lower()
    if "mujoco_gl" in text and ("invalid" in text or "must be one of" in text):
        return f"MUJOCO_GL must be egl, osmesa or glfw: use {EGL}, or {OSMESA}"
    if "not installed" in text or "no module named 'mujoco'" in text:
        return "pip install mujoco (not a boat_gym dependency)"
    if "osmesa" in text or gl == "osmesa":
        return f"MUJOCO_GL=osmesa found no OSMesa library: apt install libosmesa6; or use {EGL}"
    if "egl" in text or gl == "egl":
        return (
            f"MUJOCO_GL=egl found no EGL driver (a GPU driver, or Mesa's libegl1); or use {OSMESA}"
        )
    return (
        f"MuJoCo's offscreen rendering found no OpenGL context (MUJOCO_GL={gl or 'unset'}, "
        f"glfw needs a display): use {EGL}, or {OSMESA}"
    )


@contextlib.contextmanager
def _quiet_unraisable():
    """Drop the 'Exception ignored in __del__' reports of MuJoCo's and
    gymnasium's half-made GL contexts, collected on the way out."""
    hook = sys.unraisablehook
    sys.unraisablehook = lambda unraisable: None
    try:
        yield
    finally:
        gc.collect()
        sys.unraisablehook = hook


def open_halfcheetah(warmup: int = 3):
    """``(env, None, None)`` with HalfCheetah-v5 made, reset and rendered
    ``warmup`` times, or ``(None, error, hint)`` where that fails."""
    import gymnasium as gym

    cheetah = None
    with _quiet_unraisable():
        try:
            cheetah = gym.make("HalfCheetah-v5", render_mode="rgb_array", width=640, height=480)
            cheetah.reset(seed=0)
            cheetah.action_space.seed(0)
            _block(cheetah, warmup, cheetah.action_space.sample)
            return cheetah, None, None
        except Exception as exc:  # no mujoco, or no OpenGL backend
            error = f"{type(exc).__name__}: {exc}"
        if cheetah is not None:
            with contextlib.suppress(Exception):
                cheetah.close()
            cheetah = None
    return None, error, mujoco_hint(error, os.environ.get("MUJOCO_GL", ""))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--rounds", type=COUNT, default=7)
    ap.add_argument("--steps", type=COUNT, default=10)
    ap.add_argument("--num-envs", type=COUNT, default=16, help="boats of the pixel-obs vector env")
    args = ap.parse_args(argv)

    import gymnasium as gym

    import boat_gym  # noqa: F401

    boat = gym.make("boat_gym/Waypoint-v0", render_mode="rgb_array")
    boat.reset(seed=0)
    boat_action = np.array([0.8, 0.1], np.float32)
    _block(boat, 3, boat_action)  # compile
    cheetah, cheetah_err, cheetah_hint = open_halfcheetah()
    if cheetah is None:
        print(f"HalfCheetah-v5 not timed: {cheetah_err}\nhint: {cheetah_hint}", file=sys.stderr)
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
    out["mujoco_gl"] = os.environ.get("MUJOCO_GL", "")
    out.update(halfcheetah_ms_median=None, halfcheetah_fps_median=None, ratio=None,
               ratio_per_round=None, halfcheetah_error=cheetah_err,
               halfcheetah_hint=cheetah_hint)  # fmt: skip
    if cheetah is not None:
        out["halfcheetah_ms_median"] = round(1e3 * statistics.median(tc), 2)
        out["halfcheetah_fps_median"] = round(1.0 / statistics.median(tc), 2)
        out["ratio"] = round(statistics.median(tc) / statistics.median(tb), 2)
        out["ratio_per_round"] = [round(c / b, 2) for b, c in zip(tb, tc, strict=True)]
        cheetah.close()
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
    return 0


if __name__ == "__main__":
    sys.exit(main())
