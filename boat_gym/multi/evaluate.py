"""Evaluate a policy on the multi-boat tasks, and the scripted baseline.

    python -m boat_gym.multi.evaluate --task crossing --num-boats 4 --episodes 50
    python -m boat_gym.multi.evaluate --model runs/multi_crossing      # a trained PPO policy
    python -m boat_gym.multi.evaluate --model models/multi_crossing --baseline \
        --episodes 100 --seed 10000 --num-worlds 25   # the shipped policy beside the baseline

Prints JSON: the fraction of boats reaching their goal (crossing) or the
finish (race) without a collision, collisions per episode (boats put out
by a hull contact, halved: a contact involves two boats), COLREGs
violations per encounter (crossing: over every vessel's role in every
resolved encounter), and the mean episode length, each with a 95%
confidence interval: a percentile bootstrap over world episodes (the boats
of one world are not independent, so episodes, not boats, are resampled).
It also gives the live boats' throttle histogram and mean step-to-step
throttle change (a policy that dithers its throttle shows a large change).
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

from boat_gym.multi.vector import MultiBoatVectorEnv

__all__ = [
    "scripted_policy",
    "evaluate",
    "load_sb3_policy",
    "model_env_kwargs",
    "bootstrap_ci",
    "main",
]

#: bootstrap resamples of the confidence intervals, and their seed
BOOTSTRAP_RESAMPLES = 10000
BOOTSTRAP_SEED = 0
#: bins of the throttle histogram over [-1, 1]
THROTTLE_BINS = 10


def scripted_policy(obs: np.ndarray, gain: float = 2.0, damping: float = 0.5) -> np.ndarray:
    """The baseline: full ahead, rudder ``clip(gain bearing - damping r)``
    with the bearing (rad) of the goal (or next buoy) from observation entries
    12-13 (body x, y) and the yaw rate r (rad/s, entry 5), which keeps the
    lightly damped hull from spinning at full rudder. It ignores the other
    boats."""
    obs = np.asarray(obs, dtype=np.float64)
    bearing = np.arctan2(obs[:, 13], obs[:, 12])
    rudder = np.clip(gain * bearing - damping * obs[:, 5], -1.0, 1.0)
    return np.stack([np.ones(len(obs)), rudder], axis=1)


def load_sb3_policy(path: str):
    """A deterministic policy from an SB3 PPO run folder (``model.zip`` and,
    when present, ``vecnormalize.pkl``)."""
    import pickle

    from stable_baselines3 import PPO

    model = PPO.load(os.path.join(path, "model.zip"), device="cpu")
    norm = None
    vn = os.path.join(path, "vecnormalize.pkl")
    if os.path.exists(vn):
        with open(vn, "rb") as f:
            norm = pickle.load(f)
        norm.training = False  # frozen statistics

    dim = model.observation_space.shape[-1]

    def policy(obs):
        if np.shape(obs)[-1] != dim:
            raise ValueError(
                f"the policy in {path} takes {dim} observation entries, the env gives "
                f"{np.shape(obs)[-1]}: make the env with the run's env_kwargs "
                "(model_env_kwargs)"
            )
        o = norm.normalize_obs(obs) if norm is not None else obs
        return model.predict(o, deterministic=True)[0]

    return policy


def model_env_kwargs(path: str) -> dict:
    """The env keywords a run folder's policy was trained with: the
    ``env_kwargs`` of its ``config.yaml`` (``num_boats`` among them; {}
    without the file), so that it is evaluated on the observations it knows
    (``neighbor_cpa``, ``num_neighbors``)."""
    import yaml

    cfg = os.path.join(path, "config.yaml")
    if not os.path.exists(cfg):
        return {}
    with open(cfg) as f:
        doc = yaml.safe_load(f) or {}
    if len(doc) != 1:
        raise ValueError(f"{cfg} must hold one env id, got {list(doc)}")
    hp = next(iter(doc.values())) or {}
    kw = hp.get("env_kwargs") or {}
    if not isinstance(kw, dict):
        raise ValueError(f"env_kwargs in {cfg} must be a mapping, got {kw!r}")
    return dict(kw)


def bootstrap_ci(
    num: np.ndarray,
    den: np.ndarray | None = None,
    resamples: int = BOOTSTRAP_RESAMPLES,
    seed: int = BOOTSTRAP_SEED,
    level: float = 0.95,
) -> list[float]:
    """Percentile bootstrap interval of ``sum(num) / sum(den)`` (``den``
    default: one per episode, i.e. the mean of ``num``) over episodes
    resampled with replacement; resamples whose ``den`` sums to 0 are
    dropped."""
    num = np.asarray(num, dtype=np.float64)
    den = np.ones_like(num) if den is None else np.asarray(den, dtype=np.float64)
    if num.shape != den.shape or num.ndim != 1 or len(num) == 0:
        raise ValueError(
            f"num and den must be equal 1-D non-empty arrays, got {num.shape}, {den.shape}"
        )
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must be in (0, 1), got {level}")
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, len(num), size=(int(resamples), len(num)))
    n, d = num[idx].sum(axis=1), den[idx].sum(axis=1)
    ratio = n[d > 0] / d[d > 0]
    if len(ratio) == 0:
        return [0.0, 0.0]
    a = (1.0 - level) / 2.0
    return [float(np.quantile(ratio, a)), float(np.quantile(ratio, 1.0 - a))]


def evaluate(
    policy=scripted_policy,
    task: str = "crossing",
    num_boats: int = 4,
    episodes: int = 20,
    num_worlds: int = 8,
    seed: int = 0,
    **env_kwargs,
) -> dict:
    """Run ``episodes`` world episodes of ``num_boats`` boats (``num_worlds``
    at a time) and return the figures.

    World episode ``k`` is reset with seed ``seed + k``, whichever world runs
    it: the first ``M`` run in worlds ``0 .. M-1``, and a world whose episode
    ends takes the next episode not yet started. So the episodes, and the
    figures, are the same whatever ``num_worlds`` (up to the last bits of the
    floats); every episode ``0 .. episodes-1`` is waited for, so short
    episodes (early collisions) are not over-represented, as they would be
    by counting the first episodes to end."""
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    episodes = int(episodes)
    M = max(1, min(int(num_worlds), episodes))
    env = MultiBoatVectorEnv(task, num_worlds=M, num_boats=num_boats, **env_kwargs)
    K = env.K
    obs, _ = env.reset(seed=[seed + m for m in range(M)])
    slot_ep = np.arange(M)  # the episode each world runs (-1: none left, idle)
    next_ep = M
    acc = {k: np.zeros(M) for k in ("ok", "collided", "resolved", "violated", "steps")}
    per_episode = []  # one dict of counts per finished world episode
    # the actions of live boats: throttle histogram, step-to-step throttle change
    bins = np.linspace(-1.0, 1.0, THROTTLE_BINS + 1)
    hist = np.zeros((M, THROTTLE_BINS))
    dthr, ndthr = np.zeros(M), np.zeros(M)
    prev = np.full(M * K, np.nan)  # last throttle of each boat in this episode
    kept_hist, kept_dthr, kept_ndthr = np.zeros(THROTTLE_BINS), 0.0, 0.0
    done_eps = 0
    while done_eps < episodes:
        act = np.asarray(policy(obs), dtype=np.float64)
        if act.ndim == 2:  # continuous (throttle, rudder)
            thr = np.clip(act[:, 0], -1.0, 1.0)
            live = env.core.alive.copy()
            b = np.clip(np.digitize(thr, bins) - 1, 0, THROTTLE_BINS - 1)
            np.add.at(hist, (np.arange(M * K)[live] // K, b[live]), 1.0)
            ok = live & np.isfinite(prev)
            np.add.at(dthr, np.arange(M * K)[ok] // K, np.abs(thr - prev)[ok])
            np.add.at(ndthr, np.arange(M * K)[ok] // K, 1.0)
            prev = np.where(live, thr, np.nan)
        obs, _, term, trunc, info, _, world_reset = env.step(act)
        alive = info["alive"].reshape(M, K)
        reason = info["termination_reason"].reshape(M, K)
        ended = term.reshape(M, K)
        acc["ok"] += (ended & (reason == "success")).sum(axis=1)
        acc["collided"] += (ended & (reason == "collision")).sum(axis=1)
        if "encounters_resolved" in info:
            acc["resolved"] += info["encounters_resolved"].reshape(M, K).sum(axis=1)
            acc["violated"] += info["colregs_violations"].reshape(M, K).sum(axis=1)
        acc["steps"] += alive.any(axis=1)
        restarted = []
        for m in np.flatnonzero(world_reset):
            if slot_ep[m] >= 0:
                per_episode.append(
                    {"episode": int(slot_ep[m]), "world": int(m),
                     **{k: int(acc[k][m]) for k in acc}}
                )  # fmt: skip
                kept_hist += hist[m]
                kept_dthr += dthr[m]
                kept_ndthr += ndthr[m]
                done_eps += 1
            if next_ep < episodes:
                # the env's own reset went on with the world's generator: the
                # world restarts on the next episode's seed instead
                env.core.seed([seed + next_ep if w == m else None for w in range(M)])
                restarted.append(int(m))
                slot_ep[m] = next_ep
                next_ep += 1
            else:
                slot_ep[m] = -1
            for k in acc:
                acc[k][m] = 0.0
            hist[m], dthr[m], ndthr[m] = 0.0, 0.0, 0.0
            prev[m * K : (m + 1) * K] = np.nan
        if restarted:
            env.core.reset_worlds(np.array(restarted))
            obs = env.core.observations()
    env.close()
    n = float(episodes)
    per_episode.sort(key=lambda e: e["episode"])
    col = {k: np.array([e[k] for e in per_episode], dtype=np.float64) for k in acc}
    totals = {k: float(v.sum()) for k, v in col.items()}
    boats = np.full(len(per_episode), float(K))
    out = {
        "task": task,
        "num_boats": K,
        "episodes": episodes,
        "seed": seed,
        "success_without_collision": totals["ok"] / (n * K),
        "success_without_collision_ci95": bootstrap_ci(col["ok"], boats),
        # the same under the names of the single-boat evaluations (train.evaluate)
        "success_rate": totals["ok"] / (n * K),
        "success_ci95": bootstrap_ci(col["ok"], boats),
        "collisions_per_episode": totals["collided"] / 2.0 / n,
        "collisions_per_episode_ci95": bootstrap_ci(col["collided"] / 2.0),
        "mean_episode_steps": totals["steps"] / n,
    }
    if task == "crossing":
        out["encounters_per_episode"] = totals["resolved"] / n
        out["colregs_violations_per_encounter"] = (
            totals["violated"] / totals["resolved"] if totals["resolved"] > 0 else 0.0
        )
        out["colregs_violations_per_encounter_ci95"] = bootstrap_ci(
            col["violated"], col["resolved"]
        )
    if kept_hist.sum() > 0:
        out["throttle_histogram"] = {
            "bin_edges": [round(float(x), 3) for x in bins],
            "fraction": (kept_hist / kept_hist.sum()).round(4).tolist(),
        }
        out["throttle_change_per_step_mean"] = kept_dthr / max(kept_ndthr, 1.0)
    out["ci_method"] = (
        f"percentile bootstrap over world episodes, {BOOTSTRAP_RESAMPLES} resamples, "
        f"seed {BOOTSTRAP_SEED}"
    )
    out["per_episode"] = per_episode
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    p.add_argument("--task", default="crossing", choices=("crossing", "race"), help="the task")
    p.add_argument(
        "--num-boats",
        type=int,
        default=None,
        help="boats in each world (default: the --model run's, else 4)",
    )
    p.add_argument("--episodes", type=int, default=50, help="world episodes to run")
    p.add_argument(
        "--num-worlds",
        type=int,
        default=8,
        help="worlds stepped together (for speed only: episode k is the same whatever the number)",
    )
    p.add_argument("--seed", type=int, default=0, help="world episode k is reset with seed + k")
    p.add_argument(
        "--model", default=None, help="SB3 run folder; without it the scripted baseline acts"
    )
    p.add_argument(
        "--baseline",
        action="store_true",
        help="with --model: also evaluate the scripted baseline on the same worlds "
        "(its figures under 'baseline')",
    )
    p.add_argument("--output", default=None, help="also write the JSON here")
    a = p.parse_args(argv)
    if a.baseline and not a.model:
        p.error("--baseline needs --model")
    policy = load_sb3_policy(a.model) if a.model else scripted_policy
    # the model's observations: the env keywords it was trained with
    kw = model_env_kwargs(a.model) if a.model else {}
    trained_k = kw.pop("num_boats", None)
    k = a.num_boats if a.num_boats is not None else int(trained_k or 4)
    res = evaluate(policy, a.task, k, a.episodes, a.num_worlds, a.seed, **kw)
    res["policy"] = a.model or "scripted"
    if kw:
        res["env_kwargs"] = kw
    if a.baseline:
        base = evaluate(scripted_policy, a.task, k, a.episodes, a.num_worlds, a.seed, **kw)
        base["policy"] = "scripted"
        res["baseline"] = base
    res["command"] = "python -m boat_gym.multi.evaluate " + " ".join(
        sys.argv[1:] if argv is None else list(argv)
    )
    text = json.dumps(res, indent=2)
    print(text)
    if a.output:
        with open(a.output, "w") as f:
            f.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
