"""Render the README pictures to docs/img/*.png.

    python benchmarks/make_readme_frames.py [--out docs/img] [--real]

By default the sea is synthetic (boat_gym.render.synthetic: sinusoids with
choppy displacement, and a V-shaped wake map). ``--real`` uses the project's
ocean (``boat_gym.water.ocean.Ocean``) when it exists; rerun with it once the
ocean and the wake simulation are in.
"""

from __future__ import annotations

import argparse
import math
import os

import numpy as np


def make_water(real: bool):
    from boat_gym.render.synthetic import SinusoidSea, VWake
    from boat_gym.water.water import Water

    ambient = None
    if real:
        from boat_gym.water.ocean import Ocean  # provided by the ocean component

        ambient = Ocean()
        ambient.advance(10.0)
    else:
        ambient = SinusoidSea(n=256, patch_size=100.0)
    wake = VWake(1, m=256, size=60.0, amplitude=0.3)
    return Water(1, ambient=ambient, wake=wake), wake


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "docs", "img"))
    ap.add_argument("--real", action="store_true", help="use boat_gym.water.ocean.Ocean")
    ap.add_argument("--width", type=int, default=960)
    ap.add_argument("--height", type=int, default=540)
    args = ap.parse_args()

    from boat_gym import backend

    backend.init()
    import cv2

    from boat_gym.render import Camera, Renderer

    water, wake = make_water(args.real)
    yaw = 0.35
    state = np.zeros((1, 13))
    state[0, 3], state[0, 6] = math.cos(yaw / 2), math.sin(yaw / 2)
    state[0, 7:9] = [4.0 * math.cos(yaw), 4.0 * math.sin(yaw)]
    wake.stamp(state)
    state[0, 2] = water.height([[0.0, 0.0]])[0, 0]
    markers = {
        "waypoints": np.array([[18.0, 10.0, 0.0], [34.0, -2.0, 0.0], [50.0, 14.0, 0.0]]),
        "active_waypoint": 0,
        "path": np.array([[0.0, 0.0], [18.0, 10.0], [34.0, -2.0], [50.0, 14.0]]),
        "station": (10.0, -10.0, 5.0),
    }
    hud = {"speed": "4.00 m/s", "heading": f"{math.degrees(yaw):.0f} deg", "throttle": 0.6}
    shots = {
        "chase": (Camera(yaw=0.45, pitch=0.28, distance=11.0), markers, hud),
        "side": (Camera(yaw=1.9, pitch=0.12, distance=9.0), None, None),
        "top": (Camera(mode="top", distance=45.0), markers, None),
    }
    os.makedirs(args.out, exist_ok=True)
    r = Renderer(args.width, args.height)
    for name, (cam, mk, hd) in shots.items():
        img = r.render(water, state, cam, markers=mk, hud=hd)
        path = os.path.join(args.out, f"render_{name}.png")
        cv2.imwrite(path, img[:, :, ::-1])
        print(path)
    obs = Renderer(96, 96).render(water, state, Camera(), markers=markers)
    path = os.path.join(args.out, "render_obs_96.png")
    cv2.imwrite(path, obs[:, :, ::-1])
    print(path)


if __name__ == "__main__":
    main()
