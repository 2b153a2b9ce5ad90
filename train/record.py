"""Record a video of a rollout: a trained policy, a baseline controller
(:mod:`boat_gym.baselines`), random actions or a scripted P-controller, seen
by the env's camera (the chase camera unless its render options or
``--camera`` say otherwise) with the HUD (speed, heading, throttle / rudder).

    python train/record.py                                    # models/waypoint -> videos/waypoint.mp4
    python train/record.py --model runs/wp --seed 3                # -> runs/wp/video.mp4
    python train/record.py --model models/seakeeping_v1      # -> videos/seakeeping_v1.mp4
    python train/record.py --policy scripted --env-kwargs sea_state:0 --steps 200
    python train/record.py --policy random --width 320 --height 240
    python train/record.py --policy dp                        # -> videos/stationkeeping_dp.mp4
    python train/record.py --gif --width 320 --height 240     # videos/waypoint.gif, for a README

Videos are H.264 mp4 files (browsers play them) when imageio-ffmpeg is
installed (``pip install 'boat_gym[video]'``), else OpenCV's mp4v
(``--codec``); an output path ending in ``.gif``, or ``--gif``, writes an
animated GIF.

Without ``--output`` a run folder's video goes into it (``video.mp4``); a
shipped policy's (a folder under ``models/``, never written to) or a
``.zip``'s goes to ``videos/<task>.mp4`` and a controller's to
``videos/<task>_<policy>.mp4`` (``<task>``: the id's name in lower case,
``_v<N>`` from version 1 on). A video is written beside its path and renamed
to it when complete: a failed or interrupted recording leaves an earlier
video in place.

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
    add_env_kwargs_argument,
    at_least,
    check_actor_spaces,
    check_env_arg,
    is_multi,
    load_policy,
    model_arg,
    parse_overrides,
    usage_error,
    user_errors,
)
from train.report import in_models_dir  # the shipped models/: never written to

__all__ = [
    "POLICIES",
    "scripted_action",
    "make_actor",
    "rollout_frames",
    "default_output",
    "record",
    "main",
]

#: ``--policy`` choices
POLICIES = ("model", "random", "scripted", "los", "ilos", "dp", "autopilot", "baseline")
_BASELINE_NAMES = POLICIES[3:]
#: the highest frame rate a video takes (:func:`boat_gym.render.write_video`)
MAX_FPS = 1000.0
#: the largest frame side, px (``boat_gym.render.renderer.MAX_IMAGE_SIDE``, not
#: imported: the command line is checked before Taichi is loaded)
MAX_SIDE = 8192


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
        output: the mp4 or ``.gif`` (default :func:`default_output`:
            ``video.mp4`` in a run folder, ``videos/<task>.mp4`` for a shipped
            ``models/`` policy, a ``.zip`` or a controller; ``.gif`` instead
            with ``gif``).
        env_id, env_kwargs: default to the model's config (for a baseline its
            first task; Waypoint-v0 and the env defaults for random /
            scripted / baseline); ``env_kwargs`` given here are merged over
            the config's.
        steps: control steps to record, >= 1 (None: one episode).
        fps: frames/s, in (0, 1000] (default the env's ``render_fps``).
        camera: one of :data:`boat_gym.render.CAMERA_MODES` (default: the
            env's render options' camera, chase unless set).
        codec: mp4 codec (:data:`boat_gym.render.video.CODECS`).
        gif: write an animated GIF (``output``'s suffix becomes ``.gif``).
    """
    return _write_recording(
        _setup_record(policy, output, env_id, env_kwargs, steps, width, height, fps, seed, camera,
                      gif, codec),
        stats, codec,
    )  # fmt: skip


def default_output(policy, env_id: str) -> Path:
    """Where a video goes without ``output``: ``video.mp4`` in a model folder
    (a run folder), but ``videos/<task>.mp4`` for a shipped policy (a folder
    under the repository's ``models/``, which is never written to) or a
    ``.zip``, and ``videos/<task>_<controller>.mp4`` for a controller
    (``random``, ``scripted``, a baseline). ``<task>`` is the id's name in
    lower case, with ``_v<N>`` from version 1 on (``Seakeeping-v1`` ->
    ``seakeeping_v1``, as the shipped models' folders)."""
    name, _, version = env_id.split("/")[-1].rpartition("-v")
    stem = (name or env_id.split("/")[-1]).lower()
    if version not in ("", "0"):
        stem += f"_v{version}"
    if str(policy) in ("random", "scripted", *_BASELINE_NAMES):
        return REPO_ROOT / "videos" / f"{stem}_{policy}.mp4"
    p = Path(str(policy))
    if p.is_dir() and not in_models_dir(p):
        return p / "video.mp4"
    return REPO_ROOT / "videos" / f"{stem}.mp4"


def _check_scripted(env_id: str, env) -> None:
    """ValueError unless the scripted P-controller can drive ``env``: a
    Waypoint task's state observations (the target at entries 12, 13) and
    continuous actions."""
    from gymnasium import spaces

    from boat_gym.baselines.core import task_class

    names = task_class(env_id).obs_names
    target = tuple(names[12:14]) == ("target x body (m)", "target y body (m)")
    box = isinstance(env.observation_space, spaces.Box) and env.observation_space.shape == (
        len(names),
    )
    cont = isinstance(env.action_space, spaces.Box) and env.action_space.shape == (2,)
    if not (target and box and cont):
        raise ValueError(
            f"--policy scripted steers to a Waypoint task's target (state observations, its "
            f"entries 12 and 13, and continuous actions); {env_id} as made here does not have "
            "them: use --policy baseline (the task's own controller) or random"
        )


def _setup_record(
    policy, output, env_id, env_kwargs, steps, width, height, fps, seed, camera, gif,
    codec="auto", names=("output", "fps"),
) -> dict:  # fmt: skip
    """The set-up of :func:`record`: the arguments checked, the policy loaded,
    the env made. Raises what refuses the arguments (ValueError,
    FileNotFoundError, gymnasium's errors)."""
    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym.baselines import BASELINES, Baseline
    from boat_gym.render import Camera
    from boat_gym.render.renderer import MAX_IMAGE_SIDE
    from boat_gym.render.video import CODECS, check_output, h264_available

    if steps is not None:
        at_least("steps", 1, steps)
    if fps is not None and not (
        isinstance(fps, (int, float)) and not isinstance(fps, bool) and 0.0 < fps <= MAX_FPS
    ):
        raise ValueError(f"fps must be a number in (0, {MAX_FPS:g}] frames/s, got {fps!r}")
    for name, v in (("width", width), ("height", height)):
        at_least(name, 1, v)
        if v > MAX_IMAGE_SIDE:
            raise ValueError(f"{name} must be an integer in [1, {MAX_IMAGE_SIDE}] px, got {v!r}")
    at_least("seed", 0, seed)
    if codec not in CODECS:
        raise ValueError(f"codec must be one of {list(CODECS)}, got {codec!r}")
    named = str(policy) in ("random", "scripted", *_BASELINE_NAMES)
    trained = None if named else load_policy(policy, env_id=env_id)
    if env_id is None and str(policy) in BASELINES:
        env_id = BASELINES[str(policy)].env_ids[0]
    env_id = env_id or (trained.env_id if trained else None) or DEFAULT_ENV_ID
    if is_multi(env_id):
        raise ValueError(
            f"{env_id} is a multi-boat task: film it with python benchmarks/make_multi_frames.py "
            f"--model {policy if trained else '<run>'} --video <file.mp4>"
        )
    kwargs = {**(trained.env_kwargs if trained else {}), **(env_kwargs or {})}
    env = gym.make(env_id, **kwargs)
    try:
        act = make_actor(policy, env, seed, trained)
        if isinstance(act, Baseline):
            check_actor_spaces(act, env_id, env.observation_space, env.action_space)
        elif trained is not None:
            check_actor_spaces(trained, env_id, env.observation_space, env.action_space)
        elif str(policy) == "scripted":
            _check_scripted(env_id, env)
        fps = float(fps) if fps is not None else float(env.metadata["render_fps"])
        if output is None:
            output = default_output(policy, env_id)
        if gif:
            output = Path(output).with_suffix(".gif")
        output = check_output(output, fps, names)
        if codec == "h264" and not output.lower().endswith(".gif") and not h264_available():
            raise ValueError(
                "--codec h264 needs imageio-ffmpeg: pip install 'boat_gym[video]' (or --codec mp4v)"
            )
        cam = None
        if camera is not None:
            o = env.unwrapped.spec_cfg.options
            cam = Camera(
                mode=camera, pitch=o.camera_pitch, distance=o.camera_distance, yaw=o.camera_yaw
            )
    except BaseException:
        env.close()
        raise
    return {"env": env, "act": act, "output": output, "cam": cam, "fps": fps, "steps": steps,
            "width": int(width), "height": int(height), "seed": int(seed)}  # fmt: skip


def _write_recording(setup: dict, stats: dict | None, codec: str) -> tuple[str, int]:
    """The rollout :func:`_setup_record` set up, written as the video (the env
    closed at the end); returns ``(path, number of frames)``."""
    from boat_gym.render import write_video

    env = setup["env"]
    stats = stats if stats is not None else {}
    try:
        frames = rollout_frames(env, setup["act"], setup["steps"], setup["width"],
                                setup["height"], setup["seed"], setup["cam"], stats)  # fmt: skip
        counter = _Counter(frames)
        path = write_video(counter, setup["output"], fps=setup["fps"], codec=codec)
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


class _HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Shows an argument's default unless it is None or False (those say
    their default in their help)."""

    def _get_help_string(self, action):
        if action.default is None or action.default is False:
            return action.help
        return super()._get_help_string(action)


def main(argv: list[str] | None = None) -> tuple[str, int]:
    from boat_gym.config import CAMERA_MODES

    ap = argparse.ArgumentParser(
        description="Record a video (H.264 mp4, or a GIF) of a boat_gym rollout (with the HUD).",
        formatter_class=_HelpFormatter,
    )
    ap.add_argument("--model", default=str(DEFAULT_MODEL_DIR), help="model folder or .zip")
    ap.add_argument(
        "--policy",
        choices=POLICIES,
        default="model",
        help="what acts: --model's PPO policy, random actions, the scripted P-controller, a "
        "boat_gym.baselines controller or 'baseline' (the --env task's own)",
    )
    ap.add_argument(
        "--env",
        default=None,
        help="env id (default: the model's config; a baseline's first task; Waypoint-v0)",
    )
    add_env_kwargs_argument(ap, "e.g. sea_state:5")
    ap.add_argument(
        "--output",
        default=None,
        help="a .mp4 (.m4v, .mov, .mkv) or .gif path (default: video.mp4 in a --model run "
        "folder; videos/<task>.mp4 for a shipped models/ policy or a .zip, "
        "videos/<task>_<policy>.mp4 for a controller; .gif with --gif)",
    )
    ap.add_argument("--gif", action="store_true", help="write an animated GIF (for READMEs)")
    ap.add_argument(
        "--codec",
        choices=("auto", "h264", "mp4v"),
        default="auto",
        help="mp4 codec: auto is H.264 with imageio-ffmpeg installed, else mp4v",
    )
    ap.add_argument(
        "--steps", type=int, default=None, help="control steps, >= 1 (default: one episode)"
    )
    ap.add_argument("--width", type=int, default=640, help=f"frame width, px, in [1, {MAX_SIDE}]")
    ap.add_argument("--height", type=int, default=480, help=f"frame height, px, in [1, {MAX_SIDE}]")
    ap.add_argument(
        "--fps",
        type=float,
        default=None,
        help=f"frames/s, in (0, {MAX_FPS:g}]; a GIF's in [0.0016, 50] (default: the env's "
        "render_fps, one frame per control step)",
    )
    ap.add_argument("--seed", type=int, default=0, help="reset seed of the (first) episode")
    ap.add_argument(
        "--camera",
        choices=CAMERA_MODES,
        default=None,
        help="camera: chase (behind the boat), top (from above), side (beside it) or orbit "
        "(world-fixed, around it), at the env's camera distance, pitch and yaw (default: the "
        "env's render options' camera, chase unless set)",
    )
    args = ap.parse_args(argv)
    policy = args.model if args.policy == "model" else args.policy
    try:  # the arguments, the policy and the env are checked before the first frame
        if args.steps is not None:
            at_least("--steps", 1, args.steps)
        if args.fps is not None and not 0.0 < args.fps <= MAX_FPS:
            raise ValueError(f"--fps must be in (0, {MAX_FPS:g}] frames/s, got {args.fps:g}")
        for name, v in (("--width", args.width), ("--height", args.height)):
            at_least(name, 1, v)
            if v > MAX_SIDE:
                raise ValueError(f"{name} must be an integer in [1, {MAX_SIDE}] px, got {v}")
        at_least("--seed", 0, args.seed)
        if args.env is not None:
            check_env_arg(args.env)
        if args.policy == "model":
            model_arg(args.model)
        setup = _setup_record(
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
            gif=args.gif,
            codec=args.codec,
            names=("--output", "--fps"),
        )
    except user_errors() as exc:
        usage_error(ap, exc)
    stats: dict = {}
    path, n = _write_recording(setup, stats, args.codec)
    for e in stats.get("episodes", []):
        print(f"episode: return {e['return']:.1f}, {e['length']} steps, {e['reason'] or 'running'}")
    print(f"wrote {path} ({n} frames)")
    return path, n


if __name__ == "__main__":
    main()
