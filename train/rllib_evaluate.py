"""Evaluate an RLlib checkpoint of ``train/rllib_ppo.py``: the same seeded
episodes and the same JSON report as ``train/evaluate.py``.

    python train/rllib_evaluate.py --model runs/rllib_waypoint               # its checkpoint/
    python train/rllib_evaluate.py --model runs/rllib_waypoint/checkpoints/step_000200704 \\
        --episodes 20 --output runs/rllib_waypoint/eval_200k.json
    python train/rllib_evaluate.py --model runs/rllib_waypoint --video runs/rllib_waypoint/video.mp4
    python train/rllib_evaluate.py --model runs/rllib_multi_crossing      # multi-boat: world episodes

``--model`` is a run folder (its ``checkpoint/``) or a checkpoint folder;
the env id and env keywords come from the run's ``config.yaml``. Single-boat
tasks: :func:`train.evaluate.evaluate` (episode k reset with seed + k,
deterministic actions, ``--n-envs`` boats in one batched World);
multi-boat tasks: :func:`train.evaluate_multi.evaluate_multi` (world m
seeded with seed + m). Observations are normalised with the checkpoint's
frozen ``MeanStdFilter`` statistics. Needs ``pip install 'boat_gym[ray]'``
(no Ray cluster is started: the policy runs in this process).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make `train` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np
import yaml

from train.common import BATCH_HELP, TrainedPolicy, is_multi, set_torch_threads

__all__ = ["RLlibTrainedPolicy", "load_rllib_policy", "evaluate_run", "record_video", "main"]


class RLlibTrainedPolicy(TrainedPolicy):
    """:class:`train.common.TrainedPolicy` over a :class:`boat_gym.rllib.RLlibPolicy`
    (what :func:`train.evaluate.evaluate` and ``evaluate_multi`` take)."""

    def __init__(self, policy, env_id, hyperparams):
        super().__init__(policy, None, env_id, hyperparams)

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        return self.model.normalize(obs)

    def act(self, obs: np.ndarray, deterministic: bool = True) -> np.ndarray:
        return self.model.act(obs, deterministic=deterministic)


def _checkpoint_and_config(path) -> tuple[Path, Path]:
    p = Path(path)
    if (p / "checkpoint" / "rllib_checkpoint.json").is_file():
        p = p / "checkpoint"
    if not (p / "rllib_checkpoint.json").is_file():
        raise ValueError(f"--model must be a run folder or an RLlib checkpoint folder, got {path}")
    for d in (p, *p.resolve().parents[:3]):
        if (d / "config.yaml").is_file():
            return p, d / "config.yaml"
    raise ValueError(f"no config.yaml found next to {path}")


def load_rllib_policy(path) -> RLlibTrainedPolicy:
    """The policy of a run folder or checkpoint (env id and hyperparameters from its config)."""
    from boat_gym.rllib import RLlibPolicy

    ckpt, cfg = _checkpoint_and_config(path)
    data = yaml.safe_load(cfg.read_text(encoding="utf-8"))
    env_id, hp = next(iter(data.items()))
    boats = int((hp.get("env_kwargs") or {}).get("num_boats", 4)) if is_multi(env_id) else 1
    return RLlibTrainedPolicy(RLlibPolicy(ckpt, env_id, hp, num_boats=boats), env_id, hp)


def evaluate_policy(policy: RLlibTrainedPolicy, episodes: int, seed=None, n_envs: int = 32,
                    trace: int = 0) -> dict:  # fmt: skip
    """The report of :func:`train.evaluate.evaluate` (multi-boat: of
    ``evaluate_multi``, ``episodes`` world episodes) for ``policy``."""
    from train.evaluate import EVAL_SEED, evaluate
    from train.evaluate_multi import evaluate_multi

    seed = EVAL_SEED if seed is None else int(seed)
    kw = policy.env_kwargs
    if is_multi(policy.env_id):
        kw = {k: v for k, v in kw.items() if k != "num_worlds"}
        worlds = max(1, int(n_envs) // int(kw.get("num_boats", 4)))
        res = evaluate_multi(policy, policy.env_id, episodes, seed, worlds, kw, trace)
    else:
        res = evaluate(policy, episodes, seed, n_envs, policy.env_id, kw, trace=trace)
    res["policy"] = "RLlib PPO"
    return res


def evaluate_run(out, episodes: int = 100, seed=None, n_envs: int = 32, baseline: bool = True):
    """Evaluate the run folder ``out`` (its ``checkpoint/``) and the task's
    baseline over the same episodes; writes ``eval.json`` (the baseline's
    figures under ``"baseline"``) and ``eval_baseline.json``. Returns
    ``(policy result, baseline result or None)``."""
    from train.evaluate import EVAL_SEED, _baseline_summary, evaluate
    from train.evaluate_multi import evaluate_multi

    out = Path(out)
    seed = EVAL_SEED if seed is None else int(seed)
    policy = load_rllib_policy(out)
    res = evaluate_policy(policy, episodes, seed, n_envs)
    res["model"] = str(out / "checkpoint")
    base = None
    if baseline:
        kw = {k: v for k, v in policy.env_kwargs.items() if k != "num_worlds"}
        if is_multi(policy.env_id):
            worlds = max(1, int(n_envs) // int(kw.get("num_boats", 4)))
            base = evaluate_multi("scripted", policy.env_id, episodes, seed, worlds, kw)
        else:
            from boat_gym.baselines import TASK_BASELINES

            if policy.env_id in TASK_BASELINES:
                base = evaluate(None, episodes, seed, n_envs, policy.env_id, kw, policy="baseline")
                base["policy"] = TASK_BASELINES[policy.env_id]
    if base is not None:
        res["baseline"] = _baseline_summary(base)
        res["baseline"]["file"] = "eval_baseline.json"
        (out / "eval_baseline.json").write_text(json.dumps(base, indent=2) + "\n", encoding="utf-8")
    (out / "eval.json").write_text(json.dumps(res, indent=2) + "\n", encoding="utf-8")
    return res, base


def record_video(model, output, seed: int = 0, width: int = 640, height: int = 480,
                 steps: int | None = None) -> tuple[str, int]:  # fmt: skip
    """A video of one episode (or ``steps`` steps) of the policy of a run
    folder or checkpoint (single-boat tasks), as ``train/record.py`` films."""
    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym.render import write_video
    from train.record import _Counter, rollout_frames

    policy = load_rllib_policy(model)
    if is_multi(policy.env_id):
        raise ValueError("videos film single-boat tasks; use benchmarks/make_multi_frames.py")
    env = gym.make(policy.env_id, **policy.env_kwargs)
    try:
        frames = rollout_frames(env, lambda o: policy.act(o[None])[0], steps, width, height, seed)
        counter = _Counter(frames)
        path = write_video(counter, output, fps=float(env.metadata["render_fps"]))
    finally:
        env.close()
    return path, counter.n


def main(argv: list[str] | None = None) -> dict:
    from train.evaluate import EVAL_SEED, summary_line

    ap = argparse.ArgumentParser(
        description="Evaluate an RLlib boat_gym checkpoint over seeded episodes (JSON report).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    ap.add_argument("--model", required=True, help="run folder or RLlib checkpoint folder")
    ap.add_argument("--episodes", type=int, default=100,
                    help="episodes (multi-boat tasks: world episodes)")  # fmt: skip
    ap.add_argument("--seed", type=int, default=EVAL_SEED, help="episode k is reset with seed + k")
    ap.add_argument(
        "--n-envs",
        type=int,
        default=32,
        help=f"boats stepped together {BATCH_HELP}",
    )
    ap.add_argument("--output", default=None, help="write the JSON report to this path")
    ap.add_argument("--video", default=None, help="also write a video of one episode (mp4 / gif)")
    ap.add_argument("--threads", type=int, default=1, help="torch threads")
    args = ap.parse_args(argv)
    if args.episodes < 1:
        raise ValueError(f"--episodes must be >= 1, got {args.episodes}")
    set_torch_threads(args.threads)
    res = evaluate_policy(load_rllib_policy(args.model), args.episodes, args.seed, args.n_envs)
    res["model"] = str(args.model)
    if "boat_episodes" in res:
        lo, hi = res["success_ci95"]
        print(f"{res['env_id']} (RLlib PPO): success {res['success_rate']:.2f} [{lo:.2f}, {hi:.2f}] "
              f"over {res['episodes']} world episodes")  # fmt: skip
    else:
        print(summary_line(res))
    if args.output:
        Path(args.output).parent.mkdir(parents=True, exist_ok=True)
        Path(args.output).write_text(json.dumps(res, indent=2) + "\n", encoding="utf-8")
        print(f"wrote {args.output}")
    if args.video:
        path, n = record_video(args.model, args.video)
        print(f"video: {path} ({n} frames)")
    return res


if __name__ == "__main__":
    os.environ.setdefault("RAY_DEDUP_LOGS", "0")
    main()
