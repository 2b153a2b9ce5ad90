"""Render the multi-boat README picture and a rollout video from real simulations.

    PYTHONPATH=. python benchmarks/make_multi_frames.py                 # docs/img/multi_*.png
    PYTHONPATH=. python benchmarks/make_multi_frames.py --video runs/multi/crossing.mp4
    PYTHONPATH=. python benchmarks/make_multi_frames.py --model models/multi_crossing \
        --video docs/multi_crossing.mp4        # the shipped shared policy drives the crossing

The crossing picture: four boats on one sea (driven by ``--model``, a PPO
run folder, or by default the scripted baseline: each heads straight for its
goal), each hull in its colour, with their wakes and their goals (buoys);
the race picture: four boats abreast after the start (scripted), sailing in
each other's wakes. The video is the whole crossing episode.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import SEED, image_side  # noqa: E402  (benchmarks/ is the script's folder)


def _act(env, obs, policy=None):
    from boat_gym.multi.evaluate import scripted_policy

    ag = list(env.agents)
    a = np.asarray((policy or scripted_policy)(np.stack([obs[x] for x in ag])), dtype=np.float32)
    return dict(zip(ag, a, strict=True))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "docs", "img"))
    ap.add_argument("--width", type=image_side, default=960)
    ap.add_argument("--height", type=image_side, default=540)
    ap.add_argument("--seed", type=SEED, default=3)
    ap.add_argument("--video", default=None, help="also write the crossing rollout to this mp4")
    ap.add_argument(
        "--model", default=None, help="PPO run folder driving the crossing (default: scripted)"
    )
    a = ap.parse_args(argv)

    import cv2

    from boat_gym import multi
    from boat_gym.multi.evaluate import load_sb3_policy, model_env_kwargs
    from boat_gym.render import Camera, write_video

    os.makedirs(a.out, exist_ok=True)
    kw = dict(render_mode="rgb_array", render_width=a.width, render_height=a.height)

    # ---- crossing: the picture after 4.5 s, boats closing on each other
    policy = load_sb3_policy(a.model) if a.model else None
    # the env keywords the policy was trained with (its observations)
    trained = model_env_kwargs(a.model) if a.model else {}
    trained.pop("num_boats", None)
    env = multi.parallel_env("crossing", num_boats=4, **kw, **trained)
    obs, _ = env.reset(seed=a.seed)
    frames, picture = [], None
    step = 0
    while env.agents:
        obs, *_ = env.step(_act(env, obs, policy))
        step += 1
        if a.video and env.agents:  # (the last boat out is parked at once)
            frames.append(env.render())
        if step == 45:
            # closer than the default overview, so that the wakes show
            cam = Camera(
                mode="chase", relative=False, yaw=-1.2, pitch=0.75, distance=55.0, fov=55.0
            )
            picture = env.core.render_frame(0, a.width, a.height, camera=cam)
            if not a.video:
                break
    if picture is None:
        picture = env.render()
    path = os.path.join(a.out, "multi_crossing.png")
    cv2.imwrite(path, picture[:, :, ::-1])
    print("wrote", path)
    if a.video:
        write_video(frames, a.video, fps=env.metadata["render_fps"])
        print("wrote", a.video, len(frames), "frames")

    # ---- race: four boats abreast, 4 s after the start, seen from astern
    env = multi.parallel_env("race", num_boats=4, start_spacing=7.0, **kw)
    obs, _ = env.reset(seed=a.seed)
    for _ in range(40):
        obs, *_ = env.step(_act(env, obs))
    cam = Camera(mode="chase", yaw=0.35, pitch=0.5, distance=36.0, fov=55.0)
    frame = env.core.render_frame(0, a.width, a.height, camera=cam)
    path = os.path.join(a.out, "multi_race.png")
    cv2.imwrite(path, frame[:, :, ::-1])
    print("wrote", path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
