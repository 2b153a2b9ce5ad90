"""Render the README pictures and the gallery to docs/img from real simulations.

    python benchmarks/make_readme_frames.py [--out docs/img] [--width 960 --height 540]

Every picture is a frame of a boat_gym env (FFT ocean, wave-particle wake,
simulated hull) after a scripted controller has driven it for a while. A
small frame is rendered at every control step on the way, so the foam
history (wake foam, prop wash, whitecaps) is that of a rollout at the
control rate. Writes the README's ``render_*.png``, the gallery
``gallery_*.png`` (calm, WMO 4, WMO 6, the V from above, a turn, two boats
crossing wakes) and ``rollout.gif`` (needs Pillow).
"""

from __future__ import annotations

import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import image_side  # noqa: E402  (benchmarks/ is the script's folder)

TRACK = (64, 48)  # px, the frames that carry the foam history between pictures


def drive(env, steps: int, seed: int | None = 0, rudder=None, frames=None, every: int = 1):
    """Steer towards the task's target with a P-controller (or hold
    ``rudder``), rendering a small frame each step; ``frames`` (a list) also
    collects every ``every``-th chase frame."""
    core = env.unwrapped.core
    obs, _ = env.reset(seed=seed) if seed is not None else (env.unwrapped._last_obs, None)
    for k in range(steps):
        bearing = math.atan2(obs[13], obs[12])
        r = np.clip(2.0 * bearing, -1, 1) if rudder is None else rudder
        obs, _, term, trunc, _ = env.step(np.array([0.9, r], np.float32))
        core.render_frame(0, *TRACK)
        if frames is not None and k % every == 0:
            frames.append(core.render_frame(0, 400, 225))
        if term or trunc:
            obs, _ = env.reset()
    env.unwrapped._last_obs = obs
    return env


def crossing(width: int, height: int, steps: int = 125):
    """Two boats on one sea (one ocean and one wake world: each meets the
    other's wake), their courses crossing at right angles, under Waypoint-v0's
    boat and physics on a sea of state 1."""
    import gymnasium as gym

    from boat_gym.render import Camera, FoamStore, Renderer
    from boat_gym.world import World

    env = gym.make("boat_gym/Waypoint-v0", sea_state=1)
    sim = env.unwrapped.spec_cfg.sim_config()
    env.close()
    world = World.build(2, sim, shared_water=True)
    q = [[1.0, 0.0, 0.0, 0.0], [math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)]]
    world.set_state([0, 1], [[-45.0, 0.0, 0.0], [0.0, -35.0, 0.0]], orientation=q)
    foam = FoamStore()
    h = world.hull
    track, final = (
        Renderer(w, hh, h.vertices, h.faces, foam_store=foam) for w, hh in (TRACK, (width, height))
    )
    chase = Camera()

    def frame(renderer, camera):
        world.ambient_for_render()
        return renderer.render(
            world.water,
            world.state_np,
            camera,
            boat_index=0,
            throttle=world.controls_applied()[:, 0],
            time=float(world.time[0]),
        )

    for _ in range(steps):
        world.set_controls(np.ones(2), np.zeros(2))
        world.step()
        frame(track, chase)
    return frame(final, Camera(mode="top", distance=60.0, relative=False, frame_all=True))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "docs", "img"))
    ap.add_argument("--width", type=image_side, default=960)
    ap.add_argument("--height", type=image_side, default=540)
    ap.add_argument("--no-gif", action="store_true")
    args = ap.parse_args()

    import cv2
    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym.render import Camera

    os.makedirs(args.out, exist_ok=True)
    w, h = args.width, args.height

    def save(name, frame):
        path = os.path.join(args.out, name)
        cv2.imwrite(path, np.ascontiguousarray(frame[:, :, ::-1]))
        print(path)

    side = Camera(mode="side", yaw=0.5, pitch=0.2, distance=16.0)
    top = Camera(mode="top", distance=60.0)

    env = drive(gym.make("boat_gym/Waypoint-v0"), 60, seed=2).unwrapped
    save("render_chase.png", env.render_frame(w, h, hud=True))
    save("render_side.png", env.render_frame(w, h, camera=side))
    save("render_top.png", env.render_frame(w, h, camera=top))
    save("render_obs_96.png", env.render_frame(96, 96))
    rough = drive(gym.make("boat_gym/Waypoint-v0", sea_state=5), 40, seed=3).unwrapped
    save("render_rough.png", rough.render_frame(w, h, camera=side, hud=True))

    frames: list = []
    calm = drive(
        gym.make("boat_gym/Waypoint-v0", sea_state=0),
        120,
        seed=1,
        rudder=0.0,
        frames=frames,
        every=2,
    ).unwrapped
    save("gallery_calm.png", calm.render_frame(w, h, camera=Camera(pitch=0.3, distance=18.0)))
    save("gallery_v_top.png", calm.render_frame(w, h, camera=Camera(mode="top", distance=45.0)))
    drive(calm, 60, seed=None, rudder=0.7, frames=frames, every=3)
    save("gallery_turn.png", calm.render_frame(w, h, camera=Camera(pitch=0.9, distance=40.0)))
    for code in (4, 6):
        e = drive(gym.make("boat_gym/Waypoint-v0", sea_state=code), 60, seed=4).unwrapped
        save(f"gallery_wmo{code}.png", e.render_frame(w, h, camera=side, hud=True))
    save("gallery_crossing.png", crossing(w, h))
    if not args.no_gif:
        from PIL import Image

        path = os.path.join(args.out, "rollout.gif")
        imgs = [Image.fromarray(f).quantize(colors=128) for f in frames]
        imgs[0].save(path, save_all=True, append_images=imgs[1:], duration=200, loop=0)
        print(path)


if __name__ == "__main__":
    main()
