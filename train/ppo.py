"""Train Stable-Baselines3 PPO on a boat_gym task from an rl-zoo style config.

    python train/ppo.py --config configs/ppo/waypoint.yaml                  # -> runs/waypoint
    python train/ppo.py --config configs/ppo/waypoint.yaml --quick          # -> runs/waypoint_quick
    python train/ppo.py --config configs/ppo/waypoint.yaml --output runs/wp --seed 3 --record
    python train/ppo.py --config runs/wp/config.yaml --resume runs/wp/checkpoints/ppo_200000_steps.zip
    python train/ppo.py --config configs/ppo/waypoint.yaml --hyperparams n_envs:8 ent_coef:0.01 \\
        --env-kwargs sea_state:0 wake:false
    python train/ppo.py --config configs/ppo/multi_crossing.yaml --quick    # several boats, one policy

The N boats of ``n_envs`` are stepped together in one batched world
(:func:`boat_gym.envs.sb3.make_sb3_vec_env`). The multi-boat ids
``boat_gym/multi/<task>`` train one policy shared by every boat: ``n_envs``
agents are ``n_envs / num_boats`` worlds of ``num_boats`` boats
(:func:`boat_gym.multi.sb3.make_multi_sb3_vec_env`).

The run reports itself. The console shows a progress bar over the steps PPO
will run (the total rounded up to whole rollouts of ``n_steps x n_envs``)
and one line per log dump (about 50 per run: steps, mean return, success
rate, episode length, ends, steps/s, time left); ``--verbose`` shows SB3's
tables instead. At the end the policy is evaluated over ``--eval-episodes``
seeded episodes (default 100; episode k reset with seed 10000 + k, in the
native vector env, :func:`train.evaluate.evaluate`; multi-boat tasks with
:func:`boat_gym.multi.evaluate.evaluate`), the task's baseline controller
over the same seeds, and one line compares them.

The output folder receives ``model.zip``, ``vecnormalize.pkl``, the resolved
``config.yaml`` (the config as run: overrides applied, seed and
``n_timesteps`` filled in; it trains the same run again), ``train_stats.json``
(wall time, steps/s, versions), ``learning_curve.csv`` (one row per training
episode), ``eval.json`` (the evaluation, with the baseline's figures under
``"baseline"``; ``eval_baseline.json`` holds the baseline's in full),
``trajectories.json``, the PNGs ``learning_curve.png`` and
``trajectories.png`` (:mod:`train.report`; skipped with a notice without
matplotlib), ``checkpoints/`` (model + VecNormalize statistics every
``--save-freq`` steps), ``tb/`` (TensorBoard: ``tensorboard --logdir runs``)
and, with ``--record``, ``video.mp4``. ``--quick`` runs go to
``runs/<task>_quick`` and refuse to write into a folder holding a full run.

Seeds: PPO (torch, numpy, action sampling) gets ``--seed``; sub-env ``i``'s
first reset is seeded with ``seed + i`` (multi-boat: world ``m`` with
``seed + m``; on resume: ``seed + num_timesteps + i``), later episodes
continue each sub-env's generator.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make `train` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np

from train.common import (
    BATCH_HELP,
    add_run_arguments,
    is_multi,
    load_config,
    model_files,
    normalize_kwargs,
    parse_overrides,
    ppo_kwargs,
    run_kwargs,
    save_config,
    set_torch_threads,
    validate_hyperparams,
    versions,
)

# the run's end (evaluation, plots) is imported with its start, so that a run
# of hours evaluates with the code it started with even if the files change
from train.evaluate import comparison_line, evaluate_run
from train.evaluate_multi import evaluate_multi  # noqa: F401  (evaluate_run's multi-boat path)
from train.progress import (
    episode_stats_callback,
    one_line_output,
    planned_timesteps,
    progress_bar_callback,
)
from train.report import CURVE_FILE, write_curve, write_report

__all__ = [
    "RESUMED_KEYS",
    "QUICK_TIMESTEPS",
    "QUICK_EVAL_EPISODES",
    "EVAL_EPISODES",
    "is_multi",
    "make_training_env",
    "planned_timesteps",
    "train",
    "parse_overrides",
    "main",
]

#: --quick trains this many steps (rounded up to whole rollouts by PPO)
QUICK_TIMESTEPS = 4096
#: evaluation episodes at the end of a run, and of a --quick run
EVAL_EPISODES = 100
QUICK_EVAL_EPISODES = 10
#: --quick evaluation of a multi-boat task: world episodes (of num_boats boat episodes each)
QUICK_EVAL_WORLDS = 4
#: console lines per run (the log interval is chosen to give about this many)
LOG_LINES = 50


def make_training_env(env_id: str, hp: dict, seed: int | None, vecnormalize_path=None):
    """The SB3 VecEnv of ``hp["n_envs"]`` boats (multi-boat ids: agents),
    wrapped in VecNormalize when ``normalize`` is set (statistics loaded from
    ``vecnormalize_path``)."""
    from stable_baselines3.common.vec_env import VecNormalize

    import boat_gym  # noqa: F401  (registers the ids)

    n_envs = int(hp.get("n_envs", 1))
    kwargs = hp.get("env_kwargs") or {}
    if is_multi(env_id):
        from boat_gym.multi.sb3 import make_multi_sb3_vec_env

        env = make_multi_sb3_vec_env(env_id, n_envs, seed=seed, **kwargs)
    else:
        from boat_gym.envs.sb3 import make_sb3_vec_env

        env = make_sb3_vec_env(env_id, n_envs, seed=seed, **kwargs)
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


def _default_output(env_id: str, quick: bool = False) -> Path:
    name = env_id.split("/")[-1].split("-v")[0].lower()
    if is_multi(env_id):
        name = f"multi_{name}"
    return Path("runs") / (f"{name}_quick" if quick else name)


def _refuse_full_run(out: Path) -> None:
    """ValueError when ``out`` holds a model that no --quick run wrote."""
    if not (out / "model.zip").exists():
        return
    stats = out / "train_stats.json"
    prev = json.loads(stats.read_text(encoding="utf-8")) if stats.is_file() else {}
    if not prev.get("quick"):
        raise ValueError(
            f"--output {out} holds a full run (its model.zip was not written by --quick); "
            "a --quick run never overwrites one: pass another --output"
        )


#: PPO settings of the config that a resumed model takes (the rest of PPO_KEYS:
#: ``seed``, set by the run, and ``use_sde`` / ``sde_sample_freq`` /
#: ``stats_window_size``, kept as saved)
RESUMED_KEYS = (
    "learning_rate", "n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda", "clip_range",
    "clip_range_vf", "normalize_advantage", "ent_coef", "vf_coef", "max_grad_norm", "target_kl",
)  # fmt: skip


def actor_parameters(policy) -> list:
    """The parameters of an SB3 actor-critic policy that shape its actions:
    the policy branch of the MLP extractor, the action head, the log std and
    the features extractor the actor reads (shared with the critic or not)."""
    import torch

    params = list(policy.mlp_extractor.policy_net.parameters())
    params += list(policy.action_net.parameters())
    if isinstance(getattr(policy, "log_std", None), torch.nn.Parameter):
        params.append(policy.log_std)
    extractor = getattr(policy, "pi_features_extractor", None) or policy.features_extractor
    params += list(extractor.parameters())
    return params


def critic_warmup_callback(steps: int, learning_rate: float | None = None):
    """An SB3 callback under which the updates of the first ``steps``
    environment steps of a run train the value function alone: the actor's
    parameters (:func:`actor_parameters`) are frozen, so the rollouts keep the
    initial policy (e.g. a residual policy's zero correction to its baseline)
    while the critic learns its returns; ``learning_rate`` replaces the run's
    schedule meanwhile. A policy-gradient step taken with an untrained
    critic follows noise, and one that starts from a good baseline mostly
    makes it worse."""
    from stable_baselines3.common.callbacks import BaseCallback

    class CriticWarmup(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.frozen = False
            self._schedule = None

        def _set(self, frozen: bool) -> None:
            for p in actor_parameters(self.model.policy):
                p.requires_grad_(not frozen)
            if learning_rate:
                if frozen:
                    self._schedule = self.model.lr_schedule
                    self.model.lr_schedule = lambda _progress: float(learning_rate)
                elif self._schedule is not None:
                    self.model.lr_schedule = self._schedule
            self.frozen = frozen

        def _on_training_start(self) -> None:
            if self.model.num_timesteps < steps:
                self._set(True)

        def _on_rollout_end(self) -> None:
            # the update of the rollout that passes ``steps`` trains the actor too
            if self.frozen and self.model.num_timesteps > steps:
                self._set(False)

        def _on_training_end(self) -> None:
            if self.frozen:
                self._set(False)

        def _on_step(self) -> bool:
            return True

    return CriticWarmup()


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
    log_interval: int | None = None,
    record: bool = False,
    command: str | None = None,
    eval_episodes: int | None = None,
    eval_seed: int | None = None,
    eval_n_envs: int = 32,
    baseline: bool = True,
    plots: bool = True,
) -> Path:
    """Train PPO, evaluate the result and draw its plots; returns the output folder.

    Args:
        config: zoo-style YAML (keyed by env id). With ``resume`` and no
            config, the ``config.yaml`` next to the checkpoint's run is used.
        env_id: the entry of ``config`` (needed when it holds several).
        output: the run folder (default ``runs/<task>``, ``runs/<task>_quick``
            with ``quick``; a quick run refuses a folder holding a full run).
        seed: overrides the config's ``seed`` (default 0).
        n_timesteps: overrides the config's total; ``quick`` sets it to
            :data:`QUICK_TIMESTEPS`.
        resume: an SB3 ``.zip`` (checkpoint or model) to continue from, with
            its VecNormalize statistics; trains up to the total timesteps,
            with the config's :data:`RESUMED_KEYS` (learning rate, epochs,
            ...) in place of the saved ones; the network stays the saved one.
        hyperparams: overrides of config keys (validated as the file).
        env_kwargs: overrides merged into the config's ``env_kwargs``.
        save_freq: checkpoint period in environment steps (all boats).
        threads: torch threads.
        verbose: 0 silent, 1 one line per log dump, 2 SB3's tables.
        log_interval: rollouts between log dumps (default: about
            :data:`LOG_LINES` dumps per run).
        record: write ``video.mp4`` of one episode of the final policy
            (single-boat tasks).
        eval_episodes: evaluation episodes at the end (default
            :data:`EVAL_EPISODES`; with ``quick`` :data:`QUICK_EVAL_EPISODES`,
            multi-boat :data:`QUICK_EVAL_WORLDS`; multi-boat tasks count world
            episodes; 0 skips the evaluation and the trajectory plot).
        eval_seed: episode k of the evaluation is reset with ``eval_seed + k``
            (default :data:`train.evaluate.EVAL_SEED`).
        eval_n_envs: boats evaluated together (for speed: episode k has the same
            seed whatever the batch; its float results agree to rounding, which
            grows over a long closed-loop episode and can tip a borderline one).
        baseline: evaluate the task's baseline over the same seeds too.
        plots: draw ``learning_curve.png`` and ``trajectories.png``.
    """
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback
    from stable_baselines3.common.utils import configure_logger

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
    if eval_episodes is None:
        eval_episodes = EVAL_EPISODES
        if quick:
            eval_episodes = QUICK_EVAL_WORLDS if is_multi(env_id) else QUICK_EVAL_EPISODES
    if int(eval_episodes) < 0:
        raise ValueError(f"eval_episodes must be >= 0, got {eval_episodes}")
    if record and is_multi(env_id):
        raise ValueError(
            f"--record films single-boat tasks; for {env_id} use "
            "python benchmarks/make_multi_frames.py --video <file.mp4>"
        )

    out = Path(output) if output is not None else _default_output(env_id, quick)
    if quick:
        _refuse_full_run(out)
    out.mkdir(parents=True, exist_ok=True)
    set_torch_threads(threads)

    kwargs = ppo_kwargs(hp)
    tb = str(out / "tb")
    sb3_verbose = 1 if verbose >= 2 else 0
    if resume is not None:
        files = model_files(resume)
        # the config's training settings replace the saved ones (the network,
        # policy and policy_kwargs, stays the saved one; schedules go on from
        # the resumed fraction of n_timesteps, as in a run from scratch)
        resumed = {k: v for k, v in kwargs.items() if k in RESUMED_KEYS}
        model = PPO.load(files.model, device="cpu", tensorboard_log=tb, verbose=sb3_verbose,
                         custom_objects=resumed)  # fmt: skip
        env = make_training_env(env_id, hp, seed + int(model.num_timesteps), files.vecnormalize)
        model.set_env(env)
        remaining = max(total - int(model.num_timesteps), 0)
        reset = False
    else:
        env = make_training_env(env_id, hp, seed)
        model = PPO(env=env, tensorboard_log=tb, verbose=sb3_verbose, device="cpu", **kwargs)
        remaining = total
        reset = True

    header = (
        f"boat_gym PPO run, resolved config (loadable by train/ppo.py --config)\n"
        f"command: {command or 'train.ppo.train()'}"
    )
    save_config(out / "config.yaml", env_id, hp, header)
    n_envs = int(model.n_envs)
    planned = planned_timesteps(remaining, n_envs, model.n_steps)
    updates = planned // (n_envs * model.n_steps)
    if log_interval is None:
        log_interval = max(1, -(-updates // LOG_LINES))
    steps_before = int(model.num_timesteps)
    episodes = episode_stats_callback()
    logger = configure_logger(sb3_verbose, tb, "PPO", reset)
    if verbose == 1:
        logger.output_formats.append(one_line_output(steps_before + planned, episodes))
    model.set_logger(logger)
    callbacks = [
        CheckpointCallback(
            save_freq=max(int(save_freq) // n_envs, 1),
            save_path=str(out / "checkpoints"),
            name_prefix="ppo",
            save_vecnormalize=True,
        ),
        episodes,
    ]
    warmup = int(hp.get("critic_warmup") or 0)
    if warmup > steps_before:
        callbacks.append(critic_warmup_callback(warmup, hp.get("critic_warmup_lr")))
    if progress_bar:
        callbacks.append(progress_bar_callback(planned))
    if verbose:
        what = "agents" if is_multi(env_id) else "boats"
        print(
            f"PPO on {env_id}: {n_envs} {what}, {planned:,d} steps "
            f"({updates} update{'s' if updates != 1 else ''} of {n_envs} x {model.n_steps}), "
            f"seed {seed} -> {out}",
            flush=True,
        )
    t_learn = time.perf_counter()
    model.learn(
        total_timesteps=remaining,
        callback=CallbackList(callbacks),
        log_interval=log_interval,
        tb_log_name="PPO",
        reset_num_timesteps=reset,
        progress_bar=False,
    )
    learn_s = time.perf_counter() - t_learn
    model.save(out / "model.zip")
    from stable_baselines3.common.vec_env import VecNormalize

    if isinstance(env, VecNormalize):
        env.save(str(out / "vecnormalize.pkl"))
    env.close()
    write_curve(out / CURVE_FILE, episodes.rows)
    stepped = int(model.num_timesteps) - steps_before
    recent = episodes.rows[-100:]
    stats = {
        "env_id": env_id,
        "seed": seed,
        "quick": bool(quick),
        "num_timesteps": int(model.num_timesteps),
        "timesteps_this_run": stepped,
        "learn_wall_time_s": round(learn_s, 2),
        "steps_per_s": round(stepped / max(learn_s, 1e-9), 1),
        "episodes_this_run": len(episodes.rows),
        "final_train_success_rate": (
            float(np.mean([r["success"] for r in recent])) if recent else None
        ),
        "final_train_return_mean": (
            float(np.mean([r["return"] for r in recent])) if recent else None
        ),
        "torch_threads": int(threads),
        "resumed_from": None if resume is None else str(resume),
        "command": command,
        "versions": versions("stable_baselines3", "torch", "gymnasium"),
        "machine": {"platform": platform.platform(), "cpus": os.cpu_count()},
    }
    stats_path = out / "train_stats.json"
    stats_path.write_text(json.dumps(stats, indent=2) + "\n", encoding="utf-8")
    if verbose:
        print(
            f"trained {stepped:,d} steps in {learn_s:.1f} s ({stats['steps_per_s']:.0f} steps/s); "
            f"saved {out / 'model.zip'}",
            flush=True,
        )
    if eval_episodes:
        t_eval = time.perf_counter()
        res, base = evaluate_run(out, env_id, hp, int(eval_episodes), eval_seed, eval_n_envs,
                                 baseline)  # fmt: skip
        stats["eval_wall_time_s"] = round(time.perf_counter() - t_eval, 2)
        if verbose:
            print(comparison_line(res, base), flush=True)
    if plots:
        pngs = write_report(out, title=f"{env_id} ({out.name})")
        if verbose and pngs:
            print("plots: " + ", ".join(str(p) for p in pngs), flush=True)
    stats["total_wall_time_s"] = round(time.perf_counter() - t_start, 2)
    stats_path.write_text(json.dumps(stats, indent=2) + "\n", encoding="utf-8")
    if record:
        from train.record import record as record_video

        path, frames = record_video(out, out / "video.mp4")
        if verbose:
            print(f"video: {path} ({frames} frames)")
    return out


def main(argv: list[str] | None = None) -> Path:
    ap = argparse.ArgumentParser(
        description="Train PPO on a boat_gym task (rl-zoo style YAML config).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    add_run_arguments(
        ap,
        configs="configs/ppo",
        output="runs/<task>",
        quick=f"smoke run: {QUICK_TIMESTEPS} steps, a short evaluation, output "
        "runs/<task>_quick (never a folder holding a full run)",
        resume="checkpoint or model .zip to continue from",
        threads="torch threads",
        eval_episodes=f"seeded evaluation episodes at the end (default {EVAL_EPISODES}, "
        f"{QUICK_EVAL_EPISODES} with --quick, multi-boat {QUICK_EVAL_WORLDS}; multi-boat tasks "
        "count world episodes; 0: none)",
        eval_n_envs=f"boats evaluated together {BATCH_HELP}",
    )
    ap.add_argument(
        "--log-interval",
        type=int,
        default=None,
        help=f"rollouts between log dumps (default: about {LOG_LINES} per run)",
    )
    ap.add_argument("--no-progress-bar", action="store_true")
    ap.add_argument(
        "--no-baseline", action="store_true", help="do not evaluate the task's baseline beside it"
    )
    ap.add_argument("--no-plots", action="store_true", help="do not draw the PNGs")
    ap.add_argument(
        "-v",
        "--verbose",
        type=int,
        nargs="?",
        const=2,
        default=1,
        help="0 quiet, 1 one line per log dump, 2 (--verbose alone) SB3's tables",
    )
    args = ap.parse_args(argv)
    return train(
        **run_kwargs(args, "train/ppo.py", argv, "configs/ppo"),
        progress_bar=not args.no_progress_bar,
        log_interval=args.log_interval,
        plots=not args.no_plots,
    )


if __name__ == "__main__":
    main()
