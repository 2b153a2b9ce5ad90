"""Train RLlib PPO (new API stack) on a boat_gym task, on this machine or a Ray cluster.

    python train/rllib_ppo.py --config configs/rllib/waypoint.yaml           # -> runs/rllib_waypoint
    python train/rllib_ppo.py --config configs/rllib/waypoint.yaml --quick   # -> runs/rllib_waypoint_quick
    python train/rllib_ppo.py --config configs/rllib/multi_crossing.yaml --hyperparams policies:per_boat
    python train/rllib_ppo.py --config runs/rllib_waypoint/config.yaml \\
        --resume runs/rllib_waypoint/checkpoints/step_000200704
    python train/rllib_ppo.py --config configs/rllib/waypoint.yaml --address auto \\
        --hyperparams num_env_runners:8                                       # join a running cluster

Without ``--address`` a local Ray is started (``ray.init()``, sized to the
machine; ``--num-cpus`` caps it); ``--address auto`` joins the cluster
started on this node with ``ray start --head`` (``ray start
--address=<head>:6379`` on the others), ``--address ray://<head>:10001``
one reached through Ray Client. Every node needs boat_gym installed.

Each EnvRunner steps its ``num_envs_per_env_runner`` boats through the
task's native vector env (one :class:`boat_gym.world.World`, one set of
kernel launches per step; :mod:`boat_gym.rllib`); ``num_env_runners: 0``
samples in the driver process. Multi-boat tasks (``boat_gym/multi/<task>``)
use RLlib's multi-agent API over :class:`boat_gym.rllib.BoatMultiAgentEnv`
(``env_kwargs`` ``num_worlds`` worlds of ``num_boats`` boats in one World):
one policy shared by every boat (``policies: shared``) or one per boat
index (``policies: per_boat``).

The config is a YAML mapping keyed by env id (as ``configs/ppo/``) whose
keys are listed in :data:`KEYS`. The output folder receives the resolved
``config.yaml`` (loadable by ``--config``), ``checkpoints/step_<n>``
(``Algorithm.save_to_path`` every ``--save-freq`` steps), ``checkpoint/``
(the final one), ``tb/`` (TensorBoard: ``tensorboard --logdir runs``),
``progress.csv`` (one row per training iteration), ``train_stats.json``,
``eval.json`` / ``eval_baseline.json`` (the final policy and the task's
baseline over ``--eval-episodes`` seeded episodes, the JSON report of
``train/evaluate.py``; ``train/rllib_evaluate.py`` evaluates a checkpoint
again) and, with ``--record``, ``video.mp4``. Steps count boat-steps
(multi-boat: agent steps), as the SB3 pipeline does.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import platform
import sys
import time
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make `train` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np

from train.common import (
    REPO_ROOT,
    add_run_arguments,
    at_least,
    check_run_arguments,
    is_multi,
    read_env_entry,
    run_kwargs,
    save_config,
    versions,
)

__all__ = [
    "KEYS",
    "QUICK_TIMESTEPS",
    "build_config",
    "load_rllib_config",
    "init_ray",
    "train",
    "main",
]

#: config keys and their defaults (RLlib's names; ``n_timesteps`` and
#: ``env_kwargs`` as in configs/ppo). ``lr`` takes ``lin_<x>`` (linear to 0).
KEYS: dict = {
    "n_timesteps": None,
    "seed": 0,
    "num_env_runners": 0,
    "num_envs_per_env_runner": 32,
    "num_cpus_per_env_runner": 1,
    "train_batch_size": 2048,
    "minibatch_size": 512,
    "num_epochs": 10,
    "lr": 3.0e-4,
    "gamma": 0.99,
    "lambda": 0.95,
    "clip_param": 0.2,
    "vf_clip_param": 1.0e4,
    "entropy_coeff": 0.0,
    "vf_loss_coeff": 0.5,
    "grad_clip": 0.5,
    "fcnet_hiddens": [64, 64],
    "fcnet_activation": "tanh",
    "vf_share_layers": False,
    "normalize_obs": True,
    "policies": "shared",
    "env_kwargs": {},
}
_INT_KEYS = ("seed", "num_env_runners", "num_envs_per_env_runner", "train_batch_size",
             "minibatch_size", "num_epochs")  # fmt: skip
#: --quick trains this many steps (whole iterations)
QUICK_TIMESTEPS = 4096
EVAL_EPISODES = 100
QUICK_EVAL_EPISODES = 10
QUICK_EVAL_WORLDS = 4


def load_rllib_config(path, env_id: str | None = None, overrides: dict | None = None):
    """``(env_id, hyperparameters)`` of a YAML file keyed by env id, defaults
    of :data:`KEYS` filled in and ``overrides`` applied; ValueError on an
    unknown key or a bad value."""
    from boat_gym.rllib import RLLIB_IDS

    path = Path(path)
    env_id, entry = read_env_entry(path, env_id)
    if env_id not in RLLIB_IDS:
        raise ValueError(f"{path}: env id must be one of {list(RLLIB_IDS)}, got {env_id!r}")
    return env_id, validate(entry, overrides, f"{path} [{env_id}]")


def validate(hp: dict, overrides: dict | None = None, source: str = "config") -> dict:
    """Defaults filled in, overrides applied, values checked."""
    if not isinstance(hp, dict):
        raise ValueError(f"{source}: expected a mapping, got {type(hp).__name__}")
    hp = {**hp, **(overrides or {})}
    unknown = sorted(set(hp) - set(KEYS))
    if unknown:
        raise ValueError(f"{source}: unknown key(s) {unknown}; allowed: {sorted(KEYS)}")
    out = {k: hp.get(k, v) for k, v in KEYS.items()}
    if out["n_timesteps"] is None:
        raise ValueError(f"{source}: 'n_timesteps' is required")
    for k, v in out.items():
        if isinstance(v, str) and k not in ("lr", "policies", "fcnet_activation"):
            try:
                out[k] = float(v)
            except ValueError:
                pass
    if not isinstance(out["n_timesteps"], (int, float)) or out["n_timesteps"] < 1:
        raise ValueError(f"{source}: n_timesteps must be a number >= 1, got {out['n_timesteps']!r}")
    for k in _INT_KEYS:
        v = out[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or v != int(v):
            raise ValueError(f"{source}: {k} must be an integer, got {v!r}")
        out[k] = int(v)
    for k in ("num_envs_per_env_runner", "train_batch_size", "minibatch_size", "num_epochs"):
        if out[k] < 1:
            raise ValueError(f"{source}: {k} must be >= 1, got {out[k]}")
    if out["num_env_runners"] < 0:
        raise ValueError(f"{source}: num_env_runners must be >= 0, got {out['num_env_runners']}")
    if out["minibatch_size"] > out["train_batch_size"]:
        raise ValueError(
            f"{source}: minibatch_size ({out['minibatch_size']}) must be <= train_batch_size "
            f"({out['train_batch_size']})"
        )
    if out["policies"] not in ("shared", "per_boat"):
        raise ValueError(
            f"{source}: policies must be 'shared' or 'per_boat', got {out['policies']!r}"
        )
    if not isinstance(out["env_kwargs"], dict):
        raise ValueError(f"{source}: env_kwargs must be a mapping, got {out['env_kwargs']!r}")
    if not isinstance(out["fcnet_hiddens"], list) or not all(
        isinstance(h, int) and h > 0 for h in out["fcnet_hiddens"]
    ):
        raise ValueError(f"{source}: fcnet_hiddens must be a list of positive integers")
    _lr(out["lr"], out["n_timesteps"], source)
    return out


def _lr(value, total: float, source: str = "config"):
    """RLlib's ``lr``: a number, or ``lin_<x>`` as a schedule linear from x to 0."""
    if isinstance(value, str) and value.startswith("lin_"):
        x = float(value[4:])
        return [[0, x], [int(total), 0.0]]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
        raise ValueError(f"{source}: lr must be a positive number or 'lin_<x>', got {value!r}")
    return float(value)


def _fragment(hp: dict, agents_per_env: int = 1) -> int:
    runners = max(1, hp["num_env_runners"])
    per_step = runners * hp["num_envs_per_env_runner"] * agents_per_env
    return max(1, -(-hp["train_batch_size"] // per_step))


def build_config(env_id: str, hp: dict):
    """The ``PPOConfig`` of a validated config."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

    import boat_gym.rllib as br

    br.register()
    multi = is_multi(env_id)
    env_config = dict(hp["env_kwargs"])
    cfg = PPOConfig().environment(env_id, env_config=env_config, disable_env_checking=multi)
    if multi:
        probe = br.make_multi_agent_env(env_id, env_config)
        agents, boats = len(probe.possible_agents), probe.K
        probe.close()
        mode = "sync"
        num_envs = 1  # the worlds of one env are batched (env_kwargs num_worlds)
    else:
        agents, boats = 1, 1
        mode = "vector_entry_point"
        num_envs = hp["num_envs_per_env_runner"]
    hp_frag = dict(hp, num_envs_per_env_runner=num_envs)
    connector = None
    if hp["normalize_obs"]:
        connector = _mean_std_multi if multi else _mean_std
    cfg = cfg.env_runners(
        num_env_runners=hp["num_env_runners"],
        num_envs_per_env_runner=num_envs,
        num_cpus_per_env_runner=hp["num_cpus_per_env_runner"],
        gym_env_vectorize_mode=mode,
        rollout_fragment_length=_fragment(hp_frag, agents),
        env_to_module_connector=connector,
    )
    cfg = cfg.learners(num_learners=0)
    cfg = cfg.training(
        lr=_lr(hp["lr"], hp["n_timesteps"]),
        gamma=hp["gamma"],
        lambda_=hp["lambda"],
        clip_param=hp["clip_param"],
        vf_clip_param=hp["vf_clip_param"],
        entropy_coeff=hp["entropy_coeff"],
        vf_loss_coeff=hp["vf_loss_coeff"],
        grad_clip=hp["grad_clip"],
        train_batch_size_per_learner=-(-hp["train_batch_size"] // agents),
        # multi-boat: the learner slices minibatch_size agent steps per module
        # from a batch RLlib counts in env steps; its check compares the two
        # as one unit, so the size goes as a numpy integer (the check skips it)
        minibatch_size=np.int64(hp["minibatch_size"]) if multi else hp["minibatch_size"],
        num_epochs=hp["num_epochs"],
    )
    cfg = cfg.rl_module(
        model_config=DefaultModelConfig(
            fcnet_hiddens=list(hp["fcnet_hiddens"]),
            fcnet_activation=hp["fcnet_activation"],
            vf_share_layers=bool(hp["vf_share_layers"]),
        )
    )
    if multi:
        modules = (
            {br.SHARED_MODULE}
            if hp["policies"] == "shared"
            else {f"boat_{k}" for k in range(boats)}
        )
        # counted in env steps (RLlib 2.61's agent-step count fails on an
        # agent absent from a whole sample call); train_batch_size and the
        # rollout fragment are converted from agent steps (see .training)
        cfg = cfg.multi_agent(policies=modules, policy_mapping_fn=br.policy_mapping(hp["policies"]))
    cfg = cfg.callbacks(on_episode_end=br.log_success)
    cfg = cfg.debugging(seed=hp["seed"], log_level="ERROR")
    cfg = cfg.reporting(metrics_num_episodes_for_smoothing=100)
    return cfg


def _mean_std(env=None, spaces=None, device=None):
    from ray.rllib.connectors.env_to_module import MeanStdFilter

    return MeanStdFilter()


def _mean_std_multi(env=None, spaces=None, device=None):
    from ray.rllib.connectors.env_to_module import MeanStdFilter

    return MeanStdFilter(multi_agent=True)


def init_ray(address: str | None = None, num_cpus: int | None = None) -> None:
    """Start a local Ray (``address`` None; ``num_cpus`` caps it) or join the
    cluster at ``address`` (``"auto"``, ``"<host>:6379"``, ``"ray://<host>:10001"``)."""
    import ray

    if ray.is_initialized():
        return
    env = {"env_vars": {"PYTHONPATH": str(REPO_ROOT)}}
    if address is None:  # a new local instance, even where `ray start` left a cluster
        ray.init(address="local", num_cpus=num_cpus, include_dashboard=False,
                 log_to_driver=False, runtime_env=env)  # fmt: skip
    else:
        ray.init(address=address, runtime_env=env)


def _metric(r: dict, key: str):
    v = r.get("env_runners", {}).get(key)
    if isinstance(v, dict):  # per agent / per module (NaN: none this iteration)
        v = sum(float(x) for x in v.values() if not math.isnan(float(x)))
    return None if v is None or (isinstance(v, float) and math.isnan(v)) else float(v)


def _steps(r: dict, multi: bool) -> int:
    key = "num_agent_steps_sampled_lifetime" if multi else "num_env_steps_sampled_lifetime"
    return int(_metric(r, key) or 0)


def _restored_steps(algo, multi: bool) -> int:
    """Steps sampled before a restored checkpoint."""
    key = "num_agent_steps_sampled_lifetime" if multi else "num_env_steps_sampled_lifetime"
    try:
        v = algo.metrics.peek(("env_runners", key), default=0)
    except (KeyError, ValueError):
        return 0
    if isinstance(v, dict):
        v = sum(v.values())
    return int(v or 0)


def _default_output(env_id: str, quick: bool) -> Path:
    task, _, version = env_id.split("/")[-1].partition("-v")
    name = task.lower() + (f"_v{version}" if version not in ("", "0") else "")
    name = f"rllib_multi_{name}" if is_multi(env_id) else f"rllib_{name}"
    return Path("runs") / (f"{name}_quick" if quick else name)


def train(
    config=None,
    env_id: str | None = None,
    output=None,
    seed: int | None = None,
    n_timesteps: float | None = None,
    quick: bool = False,
    resume=None,
    hyperparams: dict | None = None,
    env_kwargs: dict | None = None,
    save_freq: int = 100_000,
    threads: int = 1,
    address: str | None = None,
    num_cpus: int | None = None,
    verbose: int = 1,
    record: bool = False,
    command: str | None = None,
    eval_episodes: int | None = None,
    eval_seed: int | None = None,
    eval_n_envs: int = 32,
    baseline: bool = True,
) -> Path:
    """Train, checkpoint and evaluate; returns the output folder (see the module doc).

    ``resume``: an RLlib checkpoint folder to continue from (its config is
    the one beside it unless ``config`` is given); trains up to the total.
    ``threads``: torch threads of the driver (its learner and, with
    ``num_env_runners: 0``, its EnvRunner)."""
    import torch
    from ray.rllib.algorithms.algorithm import Algorithm

    t_start = time.perf_counter()
    # the checks of train/ppo.py: refused before anything is written or Ray starts
    check_run_arguments(save_freq, threads, eval_n_envs, n_timesteps)
    if eval_episodes is not None:
        at_least("--eval-episodes", 0, eval_episodes)
    if config is None:
        if resume is None:
            raise ValueError("a --config is needed (or --resume of a run with a config.yaml)")
        config = _run_config(resume)
    overrides = dict(hyperparams or {})
    if seed is not None:
        overrides["seed"] = int(seed)
    if quick:
        n_timesteps = QUICK_TIMESTEPS
    if n_timesteps is not None:
        overrides["n_timesteps"] = float(n_timesteps)
    env_id, hp = load_rllib_config(config, env_id, overrides)
    if env_kwargs:
        hp["env_kwargs"] = {**hp["env_kwargs"], **env_kwargs}
    multi = is_multi(env_id)
    if record and multi:
        raise ValueError(
            f"--record films single-boat tasks; for {env_id} use "
            "python benchmarks/make_multi_frames.py --video <file.mp4>"
        )
    if eval_episodes is None:
        eval_episodes = (
            (QUICK_EVAL_WORLDS if multi else QUICK_EVAL_EPISODES) if quick else EVAL_EPISODES
        )
    total = int(hp["n_timesteps"])
    out = Path(output) if output is not None else _default_output(env_id, quick)
    if quick and (out / "checkpoint").exists():
        prev = out / "train_stats.json"
        if not (prev.is_file() and json.loads(prev.read_text()).get("quick")):
            raise ValueError(f"--output {out} holds a full run; a --quick run never overwrites one")
    out.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(int(threads))
    init_ray(address, num_cpus)
    save_config(
        out / "config.yaml",
        env_id,
        hp,
        "boat_gym RLlib PPO run, resolved config (loadable by train/rllib_ppo.py --config)\n"
        f"command: {command or 'train.rllib_ppo.train()'}",
    )
    import boat_gym.rllib as br

    br.register()
    if resume is not None:
        algo = Algorithm.from_checkpoint(str(Path(resume).resolve()))
    else:
        algo = build_config(env_id, hp).build_algo()
    from torch.utils.tensorboard import SummaryWriter

    tb = SummaryWriter(str(out / "tb" / "RLlibPPO"))
    rows: list[dict] = []
    steps = steps_before = _restored_steps(algo, multi) if resume is not None else 0
    if verbose:
        what = "agents" if multi else "boats"
        runners = hp["num_env_runners"]
        print(
            f"RLlib PPO on {env_id}: {max(runners, 1)} EnvRunner(s) "
            f"({'driver' if runners == 0 else 'remote'}) x "
            f"{hp['num_envs_per_env_runner'] if not multi else 'one World of'} {what}, "
            f"{total:,d} steps, seed {hp['seed']} -> {out}",
            flush=True,
        )
    next_save = (steps // save_freq + 1) * save_freq
    t_learn = time.perf_counter()
    r = {}
    while steps < total:
        r = algo.train()
        steps = _steps(r, multi)
        row = {
            "iteration": int(r.get("training_iteration", len(rows) + 1)),
            "steps": steps,
            "time_s": round(time.perf_counter() - t_learn, 2),
            "return_mean": _metric(r, "episode_return_mean"),
            "length_mean": _metric(r, "episode_len_mean"),
            "success": _metric(r, "success"),
            "episodes": int(_metric(r, "num_episodes_lifetime") or 0),
        }
        rows.append(row)
        for k in ("return_mean", "length_mean", "success"):
            if row[k] is not None:
                tb.add_scalar(f"rollout/{k}", row[k], steps)
        tb.add_scalar("time/steps_per_s", (steps - steps_before) / max(row["time_s"], 1e-9), steps)
        for mid, m in (r.get("learners") or {}).items():
            for k in ("policy_loss", "vf_loss", "entropy", "mean_kl_loss"):
                if isinstance(m, dict) and k in m:
                    tb.add_scalar(f"train/{mid}/{k}", float(m[k]), steps)
        if verbose:
            print(
                f"iter {row['iteration']:4d}  steps {steps:>9,d}  return "
                f"{_fmt(row['return_mean'])}  success {_fmt(row['success'], 2)}  "
                f"len {_fmt(row['length_mean'], 0)}  "
                f"{(steps - steps_before) / max(row['time_s'], 1e-9):.0f} steps/s",
                flush=True,
            )
        if steps >= next_save and steps < total:
            algo.save_to_path(str((out / "checkpoints" / f"step_{steps:09d}").resolve()))
            next_save = (steps // save_freq + 1) * save_freq
    learn_s = time.perf_counter() - t_learn
    tb.close()
    ckpt = (out / "checkpoint").resolve()
    algo.save_to_path(str(ckpt))
    if rows:
        with open(out / "progress.csv", "w", newline="", encoding="utf-8") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    algo.stop()
    recent = [x for x in rows if x["success"] is not None]
    stats = {
        "env_id": env_id,
        "seed": hp["seed"],
        "quick": bool(quick),
        "framework": "rllib",
        "num_timesteps": steps,
        "timesteps_this_run": steps - steps_before,
        "iterations_this_run": len(rows),
        "learn_wall_time_s": round(learn_s, 2),
        "steps_per_s": round((steps - steps_before) / max(learn_s, 1e-9), 1),
        "num_env_runners": hp["num_env_runners"],
        "num_envs_per_env_runner": hp["num_envs_per_env_runner"],
        "final_train_success_rate": recent[-1]["success"] if recent else None,
        "final_train_return_mean": rows[-1]["return_mean"] if rows else None,
        "checkpoint": str(ckpt),
        "resumed_from": None if resume is None else str(resume),
        "ray_address": address,
        "torch_threads": int(threads),
        "command": command,
        "versions": versions("ray", "torch", "gymnasium"),
        "machine": {"platform": platform.platform(), "cpus": os.cpu_count()},
    }
    stats_path = out / "train_stats.json"
    stats_path.write_text(json.dumps(stats, indent=2) + "\n", encoding="utf-8")
    if verbose:
        print(f"trained {steps - steps_before:,d} steps in {learn_s:.1f} s "
              f"({stats['steps_per_s']:.0f} steps/s); saved {ckpt}", flush=True)  # fmt: skip
    if eval_episodes:
        from train.evaluate import comparison_line
        from train.rllib_evaluate import evaluate_run

        t_eval = time.perf_counter()
        res, base = evaluate_run(out, int(eval_episodes), eval_seed, eval_n_envs, baseline)
        stats["eval_wall_time_s"] = round(time.perf_counter() - t_eval, 2)
        stats["eval_success_rate"] = res["success_rate"]
        if verbose:
            print(comparison_line(res, base), flush=True)
    stats["total_wall_time_s"] = round(time.perf_counter() - t_start, 2)
    stats_path.write_text(json.dumps(stats, indent=2) + "\n", encoding="utf-8")
    if record:
        from train.rllib_evaluate import record_video

        path, frames = record_video(out, out / "video.mp4")
        if verbose:
            print(f"video: {path} ({frames} frames)")
    return out


def _fmt(v, digits: int = 1) -> str:
    return "   -  " if v is None else f"{v:6.{digits}f}"


def _run_config(checkpoint) -> Path:
    """The ``config.yaml`` of the run a checkpoint belongs to."""
    p = Path(checkpoint).resolve()
    for d in (p, *p.parents[:3]):
        if (d / "config.yaml").is_file():
            return d / "config.yaml"
    raise ValueError(f"no config.yaml found next to {checkpoint}; pass --config")


def main(argv: list[str] | None = None) -> Path:
    ap = argparse.ArgumentParser(
        description="Train RLlib PPO on a boat_gym task (local Ray or a cluster).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    add_run_arguments(
        ap,
        configs="configs/rllib",
        output="runs/rllib_<task>",
        quick=f"smoke run: {QUICK_TIMESTEPS} steps, a short evaluation, output runs/<...>_quick",
        resume="RLlib checkpoint folder to continue from",
        threads="torch threads of the driver",
        eval_episodes=f"seeded evaluation episodes (default {EVAL_EPISODES}, "
        f"{QUICK_EVAL_EPISODES} with --quick; multi-boat: world episodes; 0: none)",
        eval_n_envs="boats evaluated together",
    )
    ap.add_argument(
        "--address",
        default=None,
        help="Ray cluster to join ('auto', '<host>:6379', 'ray://<host>:10001'); "
        "default: start a local Ray",
    )
    ap.add_argument(
        "--num-cpus", type=int, default=None, help="CPUs of the local Ray (default: all)"
    )
    ap.add_argument("--no-baseline", action="store_true", help="skip the baseline's evaluation")
    ap.add_argument(
        "-v", "--verbose", type=int, default=1, help="0 quiet, 1 one line per iteration"
    )
    args = ap.parse_args(argv)
    return train(
        **run_kwargs(args, "train/rllib_ppo.py", argv, "configs/rllib"),
        address=args.address,
        num_cpus=args.num_cpus,
    )


if __name__ == "__main__":
    main()
