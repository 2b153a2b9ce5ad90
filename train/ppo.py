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
episode; a run resumed into its checkpoint's own folder keeps the rows up to
the checkpoint's steps), ``eval.json`` (the evaluation, with the baseline's figures under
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
import csv
import json
import os
import platform
import sys
import time
from pathlib import Path
from types import SimpleNamespace

if __package__ in (None, ""):  # run as a script: make `train` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np

from train.common import (
    BATCH_HELP,
    add_run_arguments,
    at_least,
    check_env_arg,
    check_run_arguments,
    is_multi,
    load_config,
    model_arg,
    normalize_kwargs,
    parse_overrides,
    ppo_kwargs,
    run_kwargs,
    save_config,
    set_torch_threads,
    usage_error,
    user_errors,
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


#: the line a --quick run's config.yaml header carries (train_stats.json's
#: ``"quick": true`` marks it once it has trained)
QUICK_MARK = "quick: true (a --quick smoke run)"


def _config_header(path: Path) -> list[str]:
    """The comment lines on top of a run's ``config.yaml``, without the ``# ``."""
    lines = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        lines.append(line[1:].strip())
    return lines


def _written_by_quick(config: Path) -> bool:
    """Whether a run's ``config.yaml`` is a --quick run's: its header has
    :data:`QUICK_MARK` or (written before that mark) a command with ``--quick``."""
    header = _config_header(config)
    return QUICK_MARK in header or any(
        line.startswith("command:") and "--quick" in line.split() for line in header
    )


def _refuse_full_run(out: Path) -> None:
    """ValueError when ``out`` holds files of a run that no --quick run wrote:
    a ``train_stats.json`` with ``"quick": false``, a ``config.yaml`` without
    the quick mark, or a ``model.zip`` or checkpoints that neither marks as a
    quick run's (a model of unknown origin counts as a full run's)."""
    stats, config = out / "train_stats.json", out / "config.yaml"
    marks = {}  # file -> whether it says a quick run wrote it
    if stats.is_file():
        try:
            marks[stats.name] = json.loads(stats.read_text(encoding="utf-8")).get("quick") is True
        except (ValueError, AttributeError):
            marks[stats.name] = False
    if config.is_file():
        marks[config.name] = _written_by_quick(config)
    checkpoints = out / "checkpoints"
    models = [p.name for p in (out / "model.zip",) if p.exists()]
    if checkpoints.is_dir() and any(checkpoints.iterdir()):
        models.append("checkpoints/")
    full = [name for name, quick in marks.items() if not quick]
    if not full and models and not marks:
        full = models
    if full:
        raise ValueError(
            f"--output {out} holds a full run (not written by --quick: {', '.join(full)}); "
            "a --quick run never overwrites one: pass another --output"
        )


#: seeds a run takes (sub-env i's first reset is seeded with seed + i, on
#: resume seed + num_timesteps + i: room is left above)
MAX_SEED = 2**31 - 1


def _check_seed(name: str, seed) -> None:
    """ValueError naming ``name`` unless ``seed`` is an integer in [0, MAX_SEED]."""
    ok = isinstance(seed, (int, float, np.integer)) and not isinstance(seed, bool)
    if not (ok and seed == int(seed) and 0 <= seed <= MAX_SEED):
        raise ValueError(f"{name} must be an integer in [0, {MAX_SEED}], got {seed!r}")


def _run_folder(files) -> Path:
    """The run folder of a model or checkpoint: where its config.yaml is
    (beside it, or the folder above ``checkpoints/``), else its own folder."""
    return (files.config or files.model).parent


def _earlier_curve(out: Path, files, steps: int) -> list[dict]:
    """The learning-curve rows a run resumed into its checkpoint's own run
    folder keeps: those of ``out``'s ``learning_curve.csv`` up to the
    checkpoint's ``steps``; none when resumed into another folder."""
    curve = out / CURVE_FILE
    if not curve.is_file() or _run_folder(files).resolve() != out.resolve():
        return []
    with open(curve, newline="", encoding="utf-8") as f:
        return [row for row in csv.DictReader(f) if int(row["timesteps"]) <= steps]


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
            Refused when its ``config.yaml`` names another env id than
            ``config``'s. Resumed into its own run folder, the learning curve
            keeps that folder's rows up to the checkpoint's steps.
        hyperparams: overrides of config keys (validated as the file).
        env_kwargs: overrides merged into the config's ``env_kwargs``.
        save_freq: checkpoint period in environment steps (all boats), >= 1.
        threads: torch threads.
        verbose: 0 silent, 1 one line per log dump, 2 SB3's tables.
        log_interval: rollouts between log dumps, >= 1 (default: about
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
    return _execute(_prepare(**locals()))


def _prepare(
    config, env_id, output, seed, n_timesteps, quick, resume, hyperparams, env_kwargs,
    save_freq, threads, progress_bar, verbose, log_interval, record, command, eval_episodes,
    eval_seed, eval_n_envs, baseline, plots,
) -> SimpleNamespace:  # fmt: skip
    """The set-up of :func:`train`: the arguments checked, the config resolved,
    the env and the model built, the run folder and its ``config.yaml``
    written. Raises what refuses the arguments (ValueError, FileNotFoundError,
    gymnasium's errors) before anything is written; returns what
    :func:`_execute` needs."""
    from stable_baselines3 import PPO

    t_start = time.perf_counter()
    check_run_arguments(save_freq, threads, eval_n_envs, n_timesteps)
    if log_interval is not None:
        at_least("--log-interval", 1, log_interval)
    if eval_seed is not None:
        _check_seed("--eval-seed", eval_seed)
    files = None
    if resume is not None:
        files = model_arg(resume, "--resume")
    if config is None:
        if resume is None:
            raise ValueError(
                "a --config is needed (or --resume with a config.yaml beside the checkpoint)"
            )
        config = files.config
        if config is None:
            raise ValueError(f"no config.yaml found next to {resume}; pass --config")
    env_id, hp = load_config(config, env_id)
    if not is_multi(env_id):
        check_env_arg(env_id, f"--config {config}")
    if files is not None and files.config is not None:
        trained_on = load_config(files.config)[0]
        if trained_on != env_id:
            raise ValueError(
                f"--resume {resume} was trained on {trained_on!r} (its config.yaml, "
                f"{files.config}), not on {env_id!r}, the env of --config {config}: resume "
                "it with its own config (leave --config out) or pass another checkpoint"
            )
    hp = dict(hp)
    hp.update(hyperparams or {})
    if env_kwargs:
        hp["env_kwargs"] = {**(hp.get("env_kwargs") or {}), **env_kwargs}
    if seed is not None:
        hp["seed"] = seed
    hp.setdefault("seed", 0)
    if quick:
        n_timesteps = QUICK_TIMESTEPS
    if n_timesteps is not None:
        hp["n_timesteps"] = float(n_timesteps)
    hp = validate_hyperparams(hp, f"{config} [{env_id}] with overrides")
    _check_seed("--seed" if seed is not None else "seed", hp["seed"])
    total = int(hp["n_timesteps"])
    seed = int(hp["seed"])
    if eval_episodes is None:
        eval_episodes = EVAL_EPISODES
        if quick:
            eval_episodes = QUICK_EVAL_WORLDS if is_multi(env_id) else QUICK_EVAL_EPISODES
    at_least("--eval-episodes", 0, eval_episodes)
    if record and is_multi(env_id):
        raise ValueError(
            f"--record films single-boat tasks; for {env_id} use "
            "python benchmarks/make_multi_frames.py --video <file.mp4>"
        )

    out = Path(output) if output is not None else _default_output(env_id, quick)
    if quick:
        _refuse_full_run(out)
    set_torch_threads(threads)

    kwargs = ppo_kwargs(hp)
    tb = str(out / "tb")
    sb3_verbose = 1 if verbose >= 2 else 0
    earlier: list[dict] = []
    env = None
    try:
        if files is not None:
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
            earlier = _earlier_curve(out, files, int(model.num_timesteps))
        else:
            env = make_training_env(env_id, hp, seed)
            model = PPO(env=env, tensorboard_log=tb, verbose=sb3_verbose, device="cpu", **kwargs)
            remaining = total
            reset = True
    except BaseException:
        if env is not None:
            env.close()
        raise

    out.mkdir(parents=True, exist_ok=True)
    header = (
        f"boat_gym PPO run, resolved config (loadable by train/ppo.py --config)\n"
        f"command: {command or 'train.ppo.train()'}"
    )
    if quick:
        header += f"\n{QUICK_MARK}"
    save_config(out / "config.yaml", env_id, hp, header)
    return SimpleNamespace(
        t_start=t_start, env_id=env_id, hp=hp, seed=seed, quick=quick, resume=resume, out=out,
        tb=tb, sb3_verbose=sb3_verbose, model=model, env=env, remaining=remaining, reset=reset,
        earlier=earlier, save_freq=int(save_freq), threads=int(threads), progress_bar=progress_bar,
        verbose=verbose, log_interval=log_interval, record=record, command=command,
        eval_episodes=int(eval_episodes), eval_seed=eval_seed, eval_n_envs=int(eval_n_envs),
        baseline=baseline, plots=plots,
    )  # fmt: skip


def _execute(run: SimpleNamespace) -> Path:
    """Train, save, evaluate and report the run :func:`_prepare` set up;
    returns its folder."""
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback
    from stable_baselines3.common.utils import configure_logger

    env_id, hp, seed, out, model, env = run.env_id, run.hp, run.seed, run.out, run.model, run.env
    verbose, log_interval = run.verbose, run.log_interval
    n_envs = int(model.n_envs)
    planned = planned_timesteps(run.remaining, n_envs, model.n_steps)
    updates = planned // (n_envs * model.n_steps)
    if log_interval is None:
        log_interval = max(1, -(-updates // LOG_LINES))
    steps_before = int(model.num_timesteps)
    episodes = episode_stats_callback()
    logger = configure_logger(run.sb3_verbose, run.tb, "PPO", run.reset)
    if verbose == 1:
        logger.output_formats.append(one_line_output(steps_before + planned, episodes))
    model.set_logger(logger)
    callbacks = [
        CheckpointCallback(
            save_freq=max(run.save_freq // n_envs, 1),
            save_path=str(out / "checkpoints"),
            name_prefix="ppo",
            save_vecnormalize=True,
        ),
        episodes,
    ]
    warmup = int(hp.get("critic_warmup") or 0)
    if warmup > steps_before:
        callbacks.append(critic_warmup_callback(warmup, hp.get("critic_warmup_lr")))
    if run.progress_bar:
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
        total_timesteps=run.remaining,
        callback=CallbackList(callbacks),
        log_interval=log_interval,
        tb_log_name="PPO",
        reset_num_timesteps=run.reset,
        progress_bar=False,
    )
    learn_s = time.perf_counter() - t_learn
    model.save(out / "model.zip")
    from stable_baselines3.common.vec_env import VecNormalize

    if isinstance(env, VecNormalize):
        env.save(str(out / "vecnormalize.pkl"))
    env.close()
    write_curve(out / CURVE_FILE, run.earlier + episodes.rows)
    stepped = int(model.num_timesteps) - steps_before
    recent = episodes.rows[-100:]
    stats = {
        "env_id": env_id,
        "seed": seed,
        "quick": bool(run.quick),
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
        "torch_threads": run.threads,
        "resumed_from": None if run.resume is None else str(run.resume),
        "command": run.command,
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
    if run.eval_episodes:
        t_eval = time.perf_counter()
        res, base = evaluate_run(out, env_id, hp, run.eval_episodes, run.eval_seed,
                                 run.eval_n_envs, run.baseline)  # fmt: skip
        stats["eval_wall_time_s"] = round(time.perf_counter() - t_eval, 2)
        if verbose:
            print(comparison_line(res, base), flush=True)
    if run.plots:
        pngs = write_report(out, title=f"{env_id} ({out.name})")
        if verbose and pngs:
            print("plots: " + ", ".join(str(p) for p in pngs), flush=True)
    stats["total_wall_time_s"] = round(time.perf_counter() - run.t_start, 2)
    stats_path.write_text(json.dumps(stats, indent=2) + "\n", encoding="utf-8")
    if run.record:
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
        resume="checkpoint or model .zip to continue from (of the same env id)",
        threads="torch threads",
        eval_episodes=f"seeded evaluation episodes at the end (default {EVAL_EPISODES}, "
        f"{QUICK_EVAL_EPISODES} with --quick, {QUICK_EVAL_WORLDS} with --quick on a multi-boat task; "
        "multi-boat tasks count world episodes; 0: none)",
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
    try:  # what the arguments ask for is checked, and the env built, before training
        run = _prepare(
            **run_kwargs(args, "train/ppo.py", argv, "configs/ppo"),
            progress_bar=not args.no_progress_bar,
            log_interval=args.log_interval,
            plots=not args.no_plots,
        )
    except user_errors() as exc:
        usage_error(ap, exc)
    return _execute(run)


if __name__ == "__main__":
    main()
