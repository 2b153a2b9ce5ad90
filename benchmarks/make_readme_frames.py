"""Render the README pictures to docs/img/*.png from real simulations.

    python benchmarks/make_readme_frames.py [--out docs/img] [--width 960 --height 540]

Each picture is a frame of a boat_gym env (FFT ocean, wave-particle wake,
simulated hull) after a scripted controller has driven it for a while.
"""

from __future__ import annotations

import argparse
import math
import os

import numpy as np


def drive(env, steps: int, seed: int = 0):
    """Steer towards the task's target with a P-controller."""
    obs, _ = env.reset(seed=seed)
    for _ in range(steps):
        bearing = math.atan2(obs[13], obs[12])
        obs, _, term, trunc, _ = env.step(
            np.array([0.9, np.clip(2.0 * bearing, -1, 1)], np.float32)
        )
        if term or trunc:
            obs, _ = env.reset()
    return env


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "docs", "img"))
    ap.add_argument("--width", type=int, default=960)
    ap.add_argument("--height", type=int, default=540)
    args = ap.parse_args()

    import cv2
    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym.render import Camera

    os.makedirs(args.out, exist_ok=True)

    def save(name, frame):
        path = os.path.join(args.out, name)
        cv2.imwrite(path, np.ascontiguousarray(frame[:, :, ::-1]))
        print(path)

    env = drive(gym.make("boat_gym/Waypoint-v0"), 60, seed=2).unwrapped
    save("render_chase.png", env.render_frame(args.width, args.height, hud=True))
    side = Camera(mode="chase", yaw=2.1, pitch=0.25, distance=16.0)
    save("render_side.png", env.render_frame(args.width, args.height, camera=side))
    save(
        "render_top.png",
        env.render_frame(args.width, args.height, camera=Camera(mode="top", distance=60.0)),
    )
    save("render_obs_96.png", env.render_frame(96, 96))
    rough = drive(gym.make("boat_gym/Waypoint-v0", sea_state=5), 40, seed=3).unwrapped
    save("render_rough.png", rough.render_frame(args.width, args.height, camera=side, hud=True))


if __name__ == "__main__":
    main()
