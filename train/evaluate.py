"""Evaluate a trained policy: N episodes with the deterministic policy.

    python train/evaluate.py                                     # models/waypoint, 100 episodes
    python train/evaluate.py --model runs/wp --episodes 100 --output runs/wp/eval.json
    python train/evaluate.py --model runs/wp/checkpoints/ppo_400000_steps.zip --episodes 20

Reports the success rate with its 95% Wilson interval, mean and std of the
return, mean episode length, the mean per-episode sum of every reward term
(``info["reward_<term>"]``), the count of each termination reason
(``success``, ``capsized``, ``out_of_area``, ``physics_error`` or
``time_limit``) and every episode's seed, return, length and outcome.

Reproducibility: episode ``k`` (0-based) starts from a reset seeded with
``seed + k`` (default seed 10000, away from the training seeds 0..n_envs-1),
whichever of the ``--n-envs`` batched boats runs it; the boats do not
interact, so an episode's outcome depends only on its seed and the policy
(identical for the same ``--n-envs``, equal within float tolerance
otherwise). Observations are normalised with the saved VecNormalize
statistics, frozen (``training=False``); rewards are the env's raw rewards.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make `train` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np

from train.common import (
    DEFAULT_ENV_ID,
    DEFAULT_MODEL_DIR,
    TrainedPolicy,
    check_env_id,
    load_policy,
    set_torch_threads,
    wilson_interval,
)

__all__ = ["EVAL_SEED", "evaluate", "main"]

#: default seed of episode 0 (episode k uses EVAL_SEED + k)
EVAL_SEED = 10_000


def evaluate(
    model: str | os.PathLike | TrainedPolicy = DEFAULT_MODEL_DIR,
    episodes: int = 100,
    seed: int = EVAL_SEED,
    n_envs: int = 16,
    env_id: str | None = None,
    env_kwargs: dict | None = None,
    deterministic: bool = True,
) -> dict:
    """Run ``episodes`` episodes and return the summary (see the module doc).

    Args:
        model: a model folder, a ``.zip`` or a loaded :class:`TrainedPolicy`.
        seed: episode ``k`` is reset with ``seed + k``.
        n_envs: boats stepped together (speed only).
        env_id, env_kwargs: default to the model's ``config.yaml``;
            ``env_kwargs`` given here replace the config's entirely.
    """
    import gymnasium as gym

    import boat_gym  # noqa: F401

    policy = model if isinstance(model, TrainedPolicy) else load_policy(model, env_id=env_id)
    check_env_id(policy.env_id, env_id, model)
    env_id = env_id or policy.env_id or DEFAULT_ENV_ID
    env_kwargs = policy.env_kwargs if env_kwargs is None else dict(env_kwargs)
    episodes = int(episodes)
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    n = max(1, min(int(n_envs), episodes))
    t0 = time.perf_counter()
    venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **env_kwargs)
    venv = venv.unwrapped if hasattr(venv, "unwrapped") else venv
    try:
        obs, _ = venv.reset(seed=[seed + k for k in range(n)])
        slot_ep = list(range(n))  # which episode each boat runs (-1: idle)
        next_ep = n
        ret = np.zeros(n)
        length = np.zeros(n, dtype=np.int64)
        terms: dict[str, np.ndarray] = {}
        results: dict[int, dict] = {}
        while len(results) < episodes:
            action = policy.act(obs, deterministic=deterministic)
            obs, reward, term, trunc, info, _ = venv.step_same_step(action)
            ret += reward
            length += 1
            for k, v in info.items():
                if k.startswith("reward_"):
                    terms.setdefault(k, np.zeros(n))
                    terms[k] += v
            ended = np.flatnonzero(term | trunc)
            reseed: list = [None] * n
            for i in ended:
                ep = slot_ep[i]
                if ep >= 0:
                    reason = str(info["termination_reason"][i]) if term[i] else "time_limit"
                    results[ep] = {
                        "episode": ep,
                        "seed": seed + ep,
                        "success": bool(info["is_success"][i]),
                        "return": float(ret[i]),
                        "length": int(length[i]),
                        "reason": reason,
                        "terms": {k: float(v[i]) for k, v in terms.items()},
                    }
                ret[i] = 0.0
                length[i] = 0
                for v in terms.values():
                    v[i] = 0.0
                if next_ep < episodes:
                    slot_ep[i] = next_ep
                    reseed[i] = seed + next_ep
                    next_ep += 1
                else:
                    slot_ep[i] = -1
            if any(s is not None for s in reseed):
                mask = np.array([s is not None for s in reseed])
                obs, _ = venv.reset(seed=reseed, options={"reset_mask": mask})
    finally:
        venv.close()
    wall = time.perf_counter() - t0
    eps = [results[k] for k in range(episodes)]
    succ = sum(e["success"] for e in eps)
    lo, hi = wilson_interval(succ, episodes)
    returns = np.array([e["return"] for e in eps])
    lengths = np.array([e["length"] for e in eps])
    reasons: dict[str, int] = {}
    for e in eps:
        reasons[e["reason"]] = reasons.get(e["reason"], 0) + 1
    term_names = sorted(eps[0]["terms"])
    return {
        "env_id": env_id,
        "env_kwargs": env_kwargs,
        "model": str(model) if not isinstance(model, TrainedPolicy) else None,
        "episodes": episodes,
        "deterministic": bool(deterministic),
        "seed": int(seed),
        "seeding": f"episode k is reset with seed {seed} + k",
        "n_envs": n,
        "success_rate": succ / episodes,
        "successes": int(succ),
        "success_ci95": [lo, hi],
        "success_ci_method": "Wilson score, z = 1.96",
        "return_mean": float(returns.mean()),
        "return_std": float(returns.std()),
        "length_mean": float(lengths.mean()),
        "length_std": float(lengths.std()),
        "success_length_mean": (
            float(np.mean([e["length"] for e in eps if e["success"]])) if succ else None
        ),
        "reward_terms_mean": {
            k.removeprefix("reward_"): float(np.mean([e["terms"][k] for e in eps]))
            for k in term_names
        },
        "termination_reasons": dict(sorted(reasons.items())),
        "wall_time_s": round(wall, 2),
        "per_episode": [
            {k: e[k] for k in ("episode", "seed", "success", "return", "length", "reason")}
            for e in eps
        ],
    }


def summary_line(res: dict) -> str:
    lo, hi = res["success_ci95"]
    return (
        f"{res['env_id']}: success {res['success_rate']:.2f} [{lo:.2f}, {hi:.2f}] over "
        f"{res['episodes']} episodes; return {res['return_mean']:.1f} +- {res['return_std']:.1f}; "
        f"length {res['length_mean']:.0f}; ends {res['termination_reasons']}; {res['wall_time_s']:.0f} s"
    )


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(
        description="Evaluate a trained boat_gym PPO policy (deterministic actions).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    ap.add_argument("--model", default=str(DEFAULT_MODEL_DIR), help="model folder or .zip")
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--seed", type=int, default=EVAL_SEED, help="episode k is reset with seed + k")
    ap.add_argument("--n-envs", type=int, default=16, help="boats stepped together")
    ap.add_argument("--env", default=None, help="env id (default: the model's config)")
    ap.add_argument("--stochastic", action="store_true", help="sample actions instead")
    ap.add_argument("--output", default=None, help="write the JSON here")
    ap.add_argument("--threads", type=int, default=1, help="torch threads")
    args = ap.parse_args(argv)
    set_torch_threads(args.threads)
    res = evaluate(
        args.model,
        episodes=args.episodes,
        seed=args.seed,
        n_envs=args.n_envs,
        env_id=args.env,
        deterministic=not args.stochastic,
    )
    print(summary_line(res))
    if args.output:
        Path(args.output).parent.mkdir(parents=True, exist_ok=True)
        Path(args.output).write_text(json.dumps(res, indent=2) + "\n", encoding="utf-8")
        print(f"wrote {args.output}")
    return res


if __name__ == "__main__":
    main()
