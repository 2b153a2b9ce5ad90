"""Train Stable-Baselines3 PPO on a boat_gym task from an rl-zoo style config.

    python train/ppo.py --config configs/ppo/waypoint.yaml                  # -> runs/waypoint
    python train/ppo.py --config configs/ppo/waypoint.yaml --quick          # smoke run, 4096 steps
    python train/ppo.py --config configs/ppo/waypoint.yaml --output runs/wp --seed 3 --record
    python train/ppo.py --config runs/wp/config.yaml --resume runs/wp/checkpoints/ppo_200000_steps.zip
    python train/ppo.py --config configs/ppo/waypoint.yaml --hyperparams n_envs:8 ent_coef:0.01 \\
        --env-kwargs sea_state:0 wake:false

The N boats of ``n_envs`` are stepped together in one batched world
(:func:`boat_gym.envs.sb3.make_sb3_vec_env`). The output folder receives
``model.zip``, ``vecnormalize.pkl``, the resolved ``config.yaml`` (the config
as run: overrides applied, seed and ``n_timesteps`` filled in; it trains the
same run again), ``train_stats.json`` (wall time, steps/s, versions),
``checkpoints/`` (model + VecNormalize statistics every ``--save-freq``
steps), ``tb/`` (TensorBoard: ``tensorboard --logdir runs``) and, with
``--record``, ``video.mp4``.

Seeds: PPO (torch, numpy, action sampling) gets ``--seed``; sub-env ``i``'s
first reset is seeded with ``seed + i`` (on resume: ``seed + num_timesteps + i``),
later episodes continue each sub-env's generator.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shlex
import sys
import time
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make `train` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np

from train.common import (
    REPO_ROOT,
    load_config,
    model_files,
    normalize_kwargs,
    parse_overrides,
    ppo_kwargs,
    save_config,
    set_torch_threads,
    validate_hyperparams,
)

__all__ = ["QUICK_TIMESTEPS", "make_training_env", "train", "parse_overrides", "main"]

#: --quick trains this many steps (rounded up to whole rollouts by PPO)
QUICK_TIMESTEPS = 4096


def make_training_env(env_id: str, hp: dict, seed: int | None, vecnormalize_path=None):
    """The SB3 VecEnv of ``hp["n_envs"]`` boats, wrapped in VecNormalize when
    ``normalize`` is set (statistics loaded from ``vecnormalize_path``)."""
    from stable_baselines3.common.vec_env import VecNormalize

    import boat_gym  # noqa: F401  (registers the ids)
    from boat_gym.envs.sb3 import make_sb3_vec_env

    env = make_sb3_vec_env(
        env_id, int(hp.get("n_envs", 1)), seed=seed, **(hp.get("env_kwargs") or {})
    )
    norm = normalize_kwargs(hp.get("normalize"), hp.get("gamma", 0.99))
    if norm is None:
        return env
    if vecnormalize_path is not None:
        env = VecNormalize.load(str(vecnormalize_path), env)
        env.training = True
        env.norm_obs = norm.get("norm_obs", True)
        env.norm_reward = norm.get("norm_reward", True)
        return env
    return VecNormalize(env, **norm)


def _episode_stats_callback():
    from stable_baselines3.common.callbacks import BaseCallback

    class EpisodeStatsCallback(BaseCallback):
        """Logs, per rollout, the mean per-episode sum of every ``reward_<term>``
        and the fraction of episodes ending for each reason (``episode/...``)."""

        def _on_training_start(self) -> None:
            self._sums: dict[str, np.ndarray] = {}
            self._ended: list[tuple[dict, str]] = []

        def _on_step(self) -> bool:
            infos, dones = self.locals["infos"], self.locals["dones"]
            n = len(infos)
            for k in infos[0]:
                if k.startswith("reward_") and k not in self._sums:
                    self._sums[k] = np.zeros(n)
            for i, info in enumerate(infos):
                for k in self._sums:
                    self._sums[k][i] += info.get(k, 0.0)
                if dones[i]:
                    reason = (
                        "time_limit"
                        if info.get("TimeLimit.truncated")
                        else info.get("termination_reason", "")
                    )
                    self._ended.append(({k: s[i] for k, s in self._sums.items()}, str(reason)))
                    for s in self._sums.values():
                        s[i] = 0.0
            return True

        def _on_rollout_end(self) -> None:
            if not self._ended:
                return
            for k in self._ended[0][0]:
                self.logger.record(f"episode/{k}", float(np.mean([e[0][k] for e in self._ended])))
            reasons = [e[1] for e in self._ended]
            for r in sorted(set(reasons)):
                self.logger.record(f"episode/end_{r}", reasons.count(r) / len(reasons))
            self._ended = []

    return EpisodeStatsCallback()


def _default_output(env_id: str) -> Path:
    name = env_id.split("/")[-1].split("-v")[0].lower()
    return Path("runs") / name


def train(
    config: str | os.PathLike | None = None,
    env_id: str | None = None,
    output: str | os.PathLike | None = None,
    seed: int | None = None,
    n_timesteps: float | None = None,
    quick: bool = False,
    resume: str | os.PathLike | None = None,
    hyperparams: dict | None = None,
    env_kwargs: dict | None = None,
    save_freq: int = 100_000,
    threads: int = 1,
    progress_bar: bool = True,
    verbose: int = 1,
    log_interval: int = 5,
    record: bool = False,
    command: str | None = None,
) -> Path:
    """Train PPO; returns the output folder.

    Args:
        config: zoo-style YAML (keyed by env id). With ``resume`` and no
            config, the ``config.yaml`` next to the checkpoint's run is used.
        env_id: the entry of ``config`` (needed when it holds several).
        output: the run folder (default ``runs/<task>``).
        seed: overrides the config's ``seed`` (default 0).
        n_timesteps: overrides the config's total; ``quick`` sets it to
            :data:`QUICK_TIMESTEPS`.
        resume: an SB3 ``.zip`` (checkpoint or model) to continue from, with
            its VecNormalize statistics; trains up to the total timesteps.
        hyperparams: overrides of config keys (validated as the file).
        env_kwargs: overrides merged into the config's ``env_kwargs``.
        save_freq: checkpoint period in environment steps (all boats).
        threads: torch threads.
        record: write ``video.mp4`` of one episode of the final policy.
    """
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback

    t_start = time.perf_counter()
    if config is None:
        if resume is None:
            raise ValueError(
                "a --config is needed (or --resume with a config.yaml beside the checkpoint)"
            )
        config = model_files(resume).config
        if config is None:
            raise ValueError(f"no config.yaml found next to {resume}; pass --config")
    env_id, hp = load_config(config, env_id)
    hp = dict(hp)
    hp.update(hyperparams or {})
    if env_kwargs:
        hp["env_kwargs"] = {**(hp.get("env_kwargs") or {}), **env_kwargs}
    if seed is not None:
        hp["seed"] = int(seed)
    hp.setdefault("seed", 0)
    if quick:
        n_timesteps = QUICK_TIMESTEPS
    if n_timesteps is not None:
        hp["n_timesteps"] = float(n_timesteps)
    hp = validate_hyperparams(hp, f"{config} [{env_id}] with overrides")
    total = int(hp["n_timesteps"])
    seed = int(hp["seed"])

    out = Path(output) if output is not None else _default_output(env_id)
    out.mkdir(parents=True, exist_ok=True)
    set_torch_threads(threads)

    kwargs = ppo_kwargs(hp)
    tb = str(out / "tb")
    if resume is not None:
        files = model_files(resume)
        model = PPO.load(files.model, device="cpu", tensorboard_log=tb, verbose=verbose)
        env = make_training_env(env_id, hp, seed + int(model.num_timesteps), files.vecnormalize)
        model.set_env(env)
        remaining = max(total - int(model.num_timesteps), 0)
        reset = False
    else:
        env = make_training_env(env_id, hp, seed)
        model = PPO(env=env, tensorboard_log=tb, verbose=verbose, device="cpu", **kwargs)
        remaining = total
        reset = True

    header = (
        f"boat_gym PPO run, resolved config (loadable by train/ppo.py --config)\n"
        f"command: {command or 'train.ppo.train()'}"
    )
    save_config(out / "config.yaml", env_id, hp, header)
    n_envs = int(hp.get("n_envs", 1))
    callbacks = [
        CheckpointCallback(
            save_freq=max(int(save_freq) // n_envs, 1),
            save_path=str(out / "checkpoints"),
            name_prefix="ppo",
            save_vecnormalize=True,
        ),
        _episode_stats_callback(),
    ]
    steps_before = int(model.num_timesteps)
    t_learn = time.perf_counter()
    model.learn(
        total_timesteps=remaining,
        callback=CallbackList(callbacks),
        log_interval=log_interval,
        tb_log_name="PPO",
        reset_num_timesteps=reset,
        progress_bar=progress_bar,
    )
    learn_s = time.perf_counter() - t_learn
    model.save(out / "model.zip")
    from stable_baselines3.common.vec_env import VecNormalize

    if isinstance(env, VecNormalize):
        env.save(str(out / "vecnormalize.pkl"))
    stepped = int(model.num_timesteps) - steps_before
    success = [float(x) for x in model.ep_success_buffer]
    stats = {
        "env_id": env_id,
        "seed": seed,
        "num_timesteps": int(model.num_timesteps),
        "timesteps_this_run": stepped,
        "learn_wall_time_s": round(learn_s, 2),
        "total_wall_time_s": round(time.perf_counter() - t_start, 2),
        "steps_per_s": round(stepped / max(learn_s, 1e-9), 1),
        "final_train_success_rate": float(np.mean(success)) if success else None,
        "final_train_return_mean": (
            float(np.mean([e["r"] for e in model.ep_info_buffer])) if model.ep_info_buffer else None
        ),
        "torch_threads": int(threads),
        "resumed_from": None if resume is None else str(resume),
        "command": command,
        "versions": _versions(),
        "machine": {"platform": platform.platform(), "cpus": os.cpu_count()},
    }
    (out / "train_stats.json").write_text(json.dumps(stats, indent=2) + "\n", encoding="utf-8")
    env.close()
    if verbose:
        print(
            f"trained {stepped} steps in {learn_s:.1f} s ({stats['steps_per_s']:.0f} steps/s); "
            f"saved {out / 'model.zip'}"
        )
    if record:
        from train.record import record as record_video

        path, frames = record_video(out, out / "video.mp4")
        print(f"video: {path} ({frames} frames)")
    return out


def _versions() -> dict:
    import gymnasium
    import stable_baselines3
    import torch

    import boat_gym

    return {
        "python": platform.python_version(),
        "boat_gym": boat_gym.__version__,
        "stable_baselines3": stable_baselines3.__version__,
        "torch": torch.__version__,
        "gymnasium": gymnasium.__version__,
        "numpy": np.__version__,
    }


def main(argv: list[str] | None = None) -> Path:
    ap = argparse.ArgumentParser(
        description="Train PPO on a boat_gym task (rl-zoo style YAML config).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    ap.add_argument("--config", default=None, help="YAML under configs/ppo/ (keyed by env id)")
    ap.add_argument("--env", default=None, help="env id inside the config (when it holds several)")
    ap.add_argument("--output", default=None, help="run folder (default runs/<task>)")
    ap.add_argument("--seed", type=int, default=None, help="seed (default: the config's, else 0)")
    ap.add_argument(
        "--n-timesteps", type=float, default=None, help="override the config's n_timesteps"
    )
    ap.add_argument("--quick", action="store_true", help=f"smoke run of {QUICK_TIMESTEPS} steps")
    ap.add_argument("--resume", default=None, help="checkpoint or model .zip to continue from")
    ap.add_argument(
        "--hyperparams", nargs="*", default=None, metavar="KEY:VALUE", help="config overrides"
    )
    ap.add_argument(
        "--env-kwargs", nargs="*", default=None, metavar="KEY:VALUE", help="env_kwargs overrides"
    )
    ap.add_argument(
        "--save-freq", type=int, default=100_000, help="checkpoint every this many steps"
    )
    ap.add_argument("--threads", type=int, default=1, help="torch threads")
    ap.add_argument("--log-interval", type=int, default=5, help="rollouts between log dumps")
    ap.add_argument("--no-progress-bar", action="store_true")
    ap.add_argument("--record", action="store_true", help="write video.mp4 of the final policy")
    ap.add_argument("-v", "--verbose", type=int, default=1)
    args = ap.parse_args(argv)
    if args.config is None and args.resume is None:
        args.config = str(REPO_ROOT / "configs" / "ppo" / "waypoint.yaml")
    cmd = "python train/ppo.py " + " ".join(
        shlex.quote(a) for a in (sys.argv[1:] if argv is None else argv)
    )
    return train(
        config=args.config,
        env_id=args.env,
        output=args.output,
        seed=args.seed,
        n_timesteps=args.n_timesteps,
        quick=args.quick,
        resume=args.resume,
        hyperparams=parse_overrides(args.hyperparams),
        env_kwargs=parse_overrides(args.env_kwargs, "--env-kwargs"),
        save_freq=args.save_freq,
        threads=args.threads,
        progress_bar=not args.no_progress_bar,
        verbose=args.verbose,
        log_interval=args.log_interval,
        record=args.record,
        command=cmd,
    )


if __name__ == "__main__":
    main()
