"""Record a video of a rollout: a trained policy, a baseline controller
(:mod:`boat_gym.baselines`), random actions or a scripted P-controller, seen
by the chase camera with the HUD (speed, heading, throttle / rudder).

    python train/record.py                                    # models/waypoint -> videos/waypoint.mp4
    python train/record.py --model runs/wp --output runs/wp/video.mp4 --seed 3
    python train/record.py --policy scripted --env-kwargs sea_state:0 --steps 200
    python train/record.py --policy random --width 320 --height 240
    python train/record.py --policy dp                        # StationKeeping-v0's baseline
    python train/record.py --gif --width 320 --height 240     # videos/waypoint.gif, for a README

Videos are H.264 mp4 files (browsers play them) when imageio-ffmpeg is
installed (``pip install 'boat_gym[video]'``), else OpenCV's mp4v
(``--codec``); an output path ending in ``.gif``, or ``--gif``, writes an
animated GIF.

Without ``--steps`` one episode is recorded (up to the env's time limit);
with ``--steps N`` exactly N control steps are (a new episode starts when
one ends). The video has one frame after the reset plus one per step, at the
env's ``render_fps`` (one frame per control step: real time) unless ``--fps``.

The scripted policy steers towards the current target from the observation
(Waypoint-v0 layout: entries 12, 13 are the target in the body frame):
``bearing = atan2(obs[13], obs[12])``, ``rudder = clip(2 bearing, -1, 1)``,
throttle 0.8.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make `train` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np

from train.common import (
    DEFAULT_ENV_ID,
    DEFAULT_MODEL_DIR,
    REPO_ROOT,
    load_policy,
    parse_overrides,
)

__all__ = ["POLICIES", "scripted_action", "make_actor", "rollout_frames", "record", "main"]

#: ``--policy`` choices
POLICIES = ("model", "random", "scripted", "los", "ilos", "dp", "autopilot", "baseline")
_BASELINE_NAMES = POLICIES[3:]


def scripted_action(obs: np.ndarray) -> np.ndarray:
    """P-controller to the target: rudder = clip(2 * bearing), throttle 0.8."""
    bearing = float(np.arctan2(obs[13], obs[12]))
    return np.array([0.8, np.clip(2.0 * bearing, -1.0, 1.0)], dtype=np.float32)


def make_actor(policy, env, seed: int = 0, trained=None) -> Callable[[np.ndarray], np.ndarray]:
    """``act(obs) -> action`` for ``"random"`` (the env's action space, seeded),
    ``"scripted"`` (:func:`scripted_action`), a baseline name (the
    :class:`boat_gym.baselines.Baseline` itself, whose ``reset()`` starts an
    episode) or a trained policy (deterministic; ``trained`` is the loaded
    :class:`train.common.TrainedPolicy`)."""
    if str(policy) in _BASELINE_NAMES:
        from boat_gym.baselines import make_baseline

        return make_baseline(str(policy), env.spec.id if env.spec else None, env=env)
    if str(policy) == "random":
        env.action_space.seed(seed)
        return lambda obs: env.action_space.sample()
    if str(policy) == "scripted":
        return scripted_action
    trained = trained if trained is not None else load_policy(policy)
    return lambda obs: trained.act(obs[None], deterministic=True)[0]


def rollout_frames(
    env,
    act: Callable[[np.ndarray], np.ndarray],
    steps: int | None,
    width: int,
    height: int,
    seed: int,
    camera=None,
    stats: dict | None = None,
) -> Iterator[np.ndarray]:
    """Frames (uint8 (H, W, 3), HUD drawn) of a rollout: the reset, then one
    per step; ``steps=None`` stops at the end of the first episode.
    ``stats`` (if given) receives episodes, returns and successes."""
    stats = stats if stats is not None else {}
    stats.update(episodes=[], steps=0)
    reset_memory = getattr(act, "reset", None)
    obs, _ = env.reset(seed=seed)
    if reset_memory is not None:
        reset_memory()
    yield env.unwrapped.render_frame(width, height, camera=camera, hud=True)
    ret, n = 0.0, 0
    while steps is None or stats["steps"] < steps:
        obs, reward, term, trunc, info = env.step(act(obs))
        stats["steps"] += 1
        ret += float(reward)
        n += 1
        if term or trunc:
            reason = info.get("termination_reason", "") if term else "time_limit"
            stats["episodes"].append(
                {
                    "return": ret,
                    "length": n,
                    "success": bool(info.get("is_success")),
                    "reason": reason,
                }
            )
            if steps is None:
                yield env.unwrapped.render_frame(width, height, camera=camera, hud=True)
                return
            obs, _ = env.reset()
            if reset_memory is not None:
                reset_memory()
            ret, n = 0.0, 0
        yield env.unwrapped.render_frame(width, height, camera=camera, hud=True)


def record(
    policy: str | os.PathLike = DEFAULT_MODEL_DIR,
    output: str | os.PathLike | None = None,
    env_id: str | None = None,
    env_kwargs: dict | None = None,
    steps: int | None = None,
    width: int = 640,
    height: int = 480,
    fps: float | None = None,
    seed: int = 0,
    camera: str | None = None,
    stats: dict | None = None,
    codec: str = "auto",
    gif: bool = False,
) -> tuple[str, int]:
    """Write the video; returns ``(path, number of frames)``.

    Args:
        policy: model folder / ``.zip``, ``"random"``, ``"scripted"`` or a
            baseline (``"los"``, ``"ilos"``, ``"dp"``, ``"autopilot"``,
            ``"baseline"``: the env's own).
        output: the mp4 or ``.gif`` (default ``videos/<task>.mp4``, or
            ``video.mp4`` in the model folder when that is not the shipped
            default; ``.gif`` instead with ``gif``).
        env_id, env_kwargs: default to the model's config (for a baseline its
            first task; Waypoint-v0 and the env defaults for random /
            scripted / baseline); ``env_kwargs`` given here are merged over
            the config's.
        steps: control steps to record (None: one episode).
        fps: default the env's ``render_fps``.
        camera: ``"chase"`` or ``"top"`` (default: the env's, chase).
        codec: mp4 codec (:data:`boat_gym.render.video.CODECS`).
        gif: write an animated GIF (``output``'s suffix becomes ``.gif``).
    """
    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym.baselines import BASELINES
    from boat_gym.render import Camera, write_video

    named = str(policy) in ("random", "scripted", *_BASELINE_NAMES)
    trained = None if named else load_policy(policy, env_id=env_id)
    if env_id is None and str(policy) in BASELINES:
        env_id = BASELINES[str(policy)].env_ids[0]
    env_id = env_id or (trained.env_id if trained else None) or DEFAULT_ENV_ID
    kwargs = {**(trained.env_kwargs if trained else {}), **(env_kwargs or {})}
    env = gym.make(env_id, **kwargs)
    act = make_actor(policy, env, seed, trained)
    if output is None:
        task = env_id.split("/")[-1].split("-v")[0].lower()
        p = Path(str(policy))
        if p.is_dir() and p.resolve() != DEFAULT_MODEL_DIR.resolve():
            output = p / "video.mp4"
        else:
            output = REPO_ROOT / "videos" / f"{task}.mp4"
    if gif:
        output = Path(output).with_suffix(".gif")
    cam = None
    if camera is not None:
        o = env.unwrapped.spec_cfg.options
        cam = Camera(
            mode=camera, pitch=o.camera_pitch, distance=o.camera_distance, yaw=o.camera_yaw
        )
    fps = float(fps) if fps else float(env.metadata["render_fps"])
    stats = stats if stats is not None else {}
    try:
        frames = rollout_frames(env, act, steps, width, height, seed, cam, stats)
        counter = _Counter(frames)
        path = write_video(counter, output, fps=fps, codec=codec)
    finally:
        env.close()
    stats["frames"] = counter.n
    return path, counter.n


class _Counter:
    """Iterates ``frames`` and counts them (write_video streams, no list)."""

    def __init__(self, frames):
        self.frames = frames
        self.n = 0

    def __iter__(self):
        for f in self.frames:
            self.n += 1
            yield f


def main(argv: list[str] | None = None) -> tuple[str, int]:
    ap = argparse.ArgumentParser(
        description="Record a video (H.264 mp4, or a GIF) of a boat_gym rollout (chase camera, HUD).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    ap.add_argument("--model", default=str(DEFAULT_MODEL_DIR), help="model folder or .zip")
    ap.add_argument(
        "--policy",
        choices=POLICIES,
        default="model",
        help="what acts: --model's PPO policy, random actions, the scripted P-controller, a "
        "boat_gym.baselines controller or 'baseline' (the --env task's own)",
    )
    ap.add_argument("--env", default=None, help="env id (default: the model's config)")
    ap.add_argument("--env-kwargs", nargs="*", default=None, metavar="KEY:VALUE")
    ap.add_argument(
        "--output", default=None, help="mp4 or .gif path (default videos/<task>.mp4 or .gif)"
    )
    ap.add_argument("--gif", action="store_true", help="write an animated GIF (for READMEs)")
    ap.add_argument(
        "--codec",
        choices=("auto", "h264", "mp4v"),
        default="auto",
        help="mp4 codec: auto is H.264 with imageio-ffmpeg installed, else mp4v",
    )
    ap.add_argument("--steps", type=int, default=None, help="control steps (default: one episode)")
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--fps", type=float, default=None, help="default: the env's render_fps")
    ap.add_argument("--seed", type=int, default=0, help="reset seed of the (first) episode")
    ap.add_argument("--camera", choices=("chase", "top"), default=None)
    args = ap.parse_args(argv)
    policy = args.model if args.policy == "model" else args.policy
    stats: dict = {}
    path, n = record(
        policy,
        args.output,
        env_id=args.env,
        env_kwargs=parse_overrides(args.env_kwargs, "--env-kwargs"),
        steps=args.steps,
        width=args.width,
        height=args.height,
        fps=args.fps,
        seed=args.seed,
        camera=args.camera,
        stats=stats,
        codec=args.codec,
        gif=args.gif,
    )
    for e in stats.get("episodes", []):
        print(f"episode: return {e['return']:.1f}, {e['length']} steps, {e['reason'] or 'running'}")
    print(f"wrote {path} ({n} frames)")
    return path, n


if __name__ == "__main__":
    main()
