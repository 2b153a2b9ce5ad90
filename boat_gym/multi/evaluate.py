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
import shlex
import sys

import numpy as np

from boat_gym.multi.vector import MultiBoatVectorEnv

__all__ = [
    "scripted_policy",
    "avoiding_policy",
    "avoiding_policy_for",
    "evaluate",
    "load_sb3_policy",
    "model_env_kwargs",
    "model_task",
    "scripted_env_kwargs",
    "bootstrap_ci",
    "paired_difference",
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


#: first neighbour entry of the crossing observation (12 own + 3 goal + 2 controls)
_NEIGHBOURS0 = 17


def avoiding_policy(
    obs: np.ndarray,
    num_neighbors: int = 3,
    cruise: float = 9.0,
    safe: float = 16.0,
    horizon: float = 15.0,
    gain: float = 2.0,
    damping: float = 0.5,
    port_cost: float = 1.5,
    speed_cost: float = 0.6,
    risk_weight: float = 4.0,
    speeds: tuple = (1.0, 0.5),
    fields: int = 7,
) -> np.ndarray:
    """The crossing task's collision-avoiding baseline: velocity obstacles
    with a COLREGs bias, from the observation alone.

    Each step every boat scores candidate velocities: headings from the
    goal's bearing -90 to +90 deg in 15 deg steps, at each fraction in
    ``speeds`` of ``cruise`` (m/s). The cost of a candidate: the turn away
    from the goal (1 - cos of it), ``speed_cost`` per unit of speed given up,
    ``port_cost`` per rad of turn to port (rules 14-16: head-on and give-way
    vessels alter course to starboard), and ``risk_weight`` times, summed over
    the observed neighbours (each moving on as it moves now), how far the
    predicted closest approach within ``horizon`` s falls under ``safe`` m
    (1 - dcpa / safe, at least 0), weighted 2 - tcpa / horizon (sooner is
    worse). The best candidate is steered with the goal-seeking baseline's
    rudder law (``gain`` per rad of heading error, ``damping`` per rad/s of
    yaw rate) at throttle = its speed fraction. Tuned once, on 100 world
    episodes of 4 boats seeded 0-39 and 100-159 (not the evaluation's 10000
    on).

    Reads the own body velocity (entries 0-1) and yaw rate (5), the goal in
    the body frame (12-13), and each neighbour's relative position and
    velocity in the own heading frame and mask (from entry 17,
    ``fields`` entries per neighbour: 7, or 9 with ``neighbor_cpa``).
    """
    obs = np.asarray(obs, dtype=np.float64)
    B = len(obs)
    bearing = np.arctan2(obs[:, 13], obs[:, 12])
    v_own = obs[:, 0:2]
    n = int(num_neighbors)
    if obs.ndim != 2 or obs.shape[1] != _NEIGHBOURS0 + fields * n:
        raise ValueError(
            f"avoiding_policy reads the crossing task's observations of {_NEIGHBOURS0} + "
            f"{fields} x {n} entries (num_neighbors={n}, fields={fields}), got shape "
            f"{obs.shape}"
        )
    nb = obs[:, _NEIGHBOURS0 : _NEIGHBOURS0 + fields * n].reshape(B, n, fields)
    d, dv, mask = nb[..., 0:2], nb[..., 2:4], nb[..., 6] > 0.5
    v_other = dv + v_own[:, None, :]  # (B, n, 2), heading frame
    offs = np.deg2rad(np.arange(-90.0, 91.0, 15.0))
    speeds = np.asarray(speeds, dtype=np.float64)
    th = bearing[:, None, None] + offs[None, :, None]  # (B, H, 1)
    s = np.broadcast_to(speeds[None, None, :], (B, len(offs), len(speeds)))
    vc = np.stack([cruise * s * np.cos(th), cruise * s * np.sin(th)], axis=-1)  # (B, H, S, 2)
    rel = v_other[:, None, None, :, :] - vc[:, :, :, None, :]  # (B, H, S, n, 2)
    dd = d[:, None, None, :, :]
    vv = np.sum(rel * rel, axis=-1)
    t = np.clip(-np.sum(dd * rel, axis=-1) / np.maximum(vv, 1e-9), 0.0, horizon)
    dcpa = np.linalg.norm(dd + rel * t[..., None], axis=-1)
    risk = np.clip(1.0 - dcpa / safe, 0.0, 1.0) * (2.0 - t / horizon)
    risk = np.where(mask[:, None, None, :], risk, 0.0).sum(axis=-1)  # (B, H, S)
    port = np.maximum(offs, 0.0)[None, :, None]  # y is to port: a positive offset turns to port
    cost = (
        (1.0 - np.cos(offs))[None, :, None]
        + port_cost * port
        + speed_cost * (1.0 - s)
        + risk_weight * risk
    )  # fmt: skip
    best = np.argmin(cost.reshape(B, -1), axis=1)
    hi, si = np.divmod(best, len(speeds))
    rudder = np.clip(gain * (bearing + offs[hi]) - damping * obs[:, 5], -1.0, 1.0)
    return np.stack([speeds[si], rudder], axis=1)


def avoiding_policy_for(env_kwargs: dict | None = None):
    """:func:`avoiding_policy` on the observation layout of a crossing env made
    with ``env_kwargs`` (its ``num_neighbors`` and ``neighbor_cpa``)."""
    import functools

    from boat_gym.multi.tasks import neighbor_fields

    kw = env_kwargs or {}
    act = functools.partial(
        avoiding_policy,
        num_neighbors=int(kw.get("num_neighbors", 3)),
        fields=len(neighbor_fields(bool(kw.get("neighbor_cpa", False)))),
    )
    act.__name__ = "avoid"
    return act


#: the scripted policies of the command line (``--scripted``), each made
#: for the env keywords of the run
SCRIPTED = {"goal": lambda env_kwargs: scripted_policy, "avoid": avoiding_policy_for}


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


def _model_config(path: str) -> tuple[str, dict] | None:
    """The env id and hyperparameters of a run folder's ``config.yaml``
    (None without the file)."""
    from boat_gym.configlang import load_yaml

    cfg = os.path.join(path, "config.yaml")
    if not os.path.exists(cfg):
        return None
    doc = load_yaml(cfg)
    if not isinstance(doc, dict) or len(doc) != 1:
        raise ValueError(f"{cfg} must hold one env id, got {list(doc or ())}")
    env_id, hp = next(iter(doc.items()))
    return str(env_id), hp or {}


def model_task(path: str) -> str | None:
    """The multi-boat task a run folder's policy was trained on: the env id
    of its ``config.yaml`` (``boat_gym/multi/<task>``; None without the
    file). ValueError for the id of another env."""
    from boat_gym.multi.core import ID_PREFIX, TASKS

    found = _model_config(path)
    if found is None:
        return None
    env_id = found[0]
    task = env_id[len(ID_PREFIX) :] if env_id.startswith(ID_PREFIX) else None
    if task not in TASKS:
        raise ValueError(
            f"{os.path.join(path, 'config.yaml')} is for {env_id!r}, not a multi-boat task "
            f"(one of {[ID_PREFIX + t for t in TASKS]})"
        )
    return task


def model_env_kwargs(path: str) -> dict:
    """The env keywords a run folder's policy was trained with: the
    ``env_kwargs`` of its ``config.yaml`` (``num_boats`` among them; {}
    without the file), so that it is evaluated on the observations it knows
    (``neighbor_cpa``, ``num_neighbors``)."""
    found = _model_config(path)
    if found is None:
        return {}
    cfg = os.path.join(path, "config.yaml")
    env_id, hp = found
    if not isinstance(hp, dict):
        raise ValueError(f"the settings of {env_id} in {cfg} must be a mapping, got {hp!r}")
    kw = hp.get("env_kwargs") or {}
    if not isinstance(kw, dict):
        raise ValueError(f"env_kwargs in {cfg} must be a mapping, got {kw!r}")
    return dict(kw)


def scripted_env_kwargs(env_kwargs: dict) -> dict:
    """The env keywords a scripted policy is evaluated with: ``env_kwargs``
    without ``residual`` (a scripted policy acts alone, not as the residual
    of itself; :func:`boat_gym.baselines.core.without_residual`)."""
    from boat_gym.baselines.core import without_residual

    return without_residual(env_kwargs)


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


def paired_difference(res: dict, base: dict) -> dict:
    """The policy's figures less the baseline's on the same world episodes
    (two :func:`evaluate` records of one seed and episode count), each with a
    paired percentile bootstrap interval: the world episodes are resampled
    together for both, so the interval is of the difference itself and is
    narrower than the two records' intervals side by side (much of an
    episode's difficulty is shared)."""
    pa, pb = res["per_episode"], base["per_episode"]
    if [e["episode"] for e in pa] != [e["episode"] for e in pb] or res["seed"] != base["seed"]:
        raise ValueError("paired_difference needs two evaluations of the same world episodes")
    k = float(res["num_boats"])
    ok = np.array([e["ok"] for e in pa], float) - np.array([e["ok"] for e in pb], float)
    col = (np.array([e["collided"] for e in pa], float)
           - np.array([e["collided"] for e in pb], float)) / 2.0  # fmt: skip
    return {
        "success_without_collision": float(ok.sum() / (k * len(ok))),
        "success_without_collision_ci95": bootstrap_ci(ok, np.full(len(ok), k)),
        "collisions_per_episode": float(col.mean()),
        "collisions_per_episode_ci95": bootstrap_ci(col),
        "method": "policy less baseline; paired percentile bootstrap over world episodes",
    }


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
    from boat_gym.world import check_count, is_int

    episodes = check_count("episodes", episodes)
    num_worlds = check_count("num_worlds", num_worlds)
    if not is_int(seed) or seed < 0:
        raise ValueError(f"seed must be an int >= 0, got {seed!r}")
    seed = int(seed)
    M = min(num_worlds, episodes)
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


def command_of(argv: list[str]) -> str:
    """The shell command that reruns an evaluation, each argument quoted as
    the shell needs (a path with a space stays one argument)."""
    return shlex.join(["python", "-m", "boat_gym.multi.evaluate", *argv])


def _check_args(p: argparse.ArgumentParser, a) -> tuple[str, dict, int]:
    """The task, the env keywords and the number of boats of the command line
    ``a``, every flag checked before anything is simulated (``p.error``, exit
    status 2, on a bad value)."""
    from boat_gym.multi.core import TASKS

    if a.episodes < 1:
        p.error(f"--episodes must be an int >= 1, got {a.episodes}")
    if a.num_worlds < 1:
        p.error(f"--num-worlds must be an int >= 1, got {a.num_worlds}")
    if a.seed < 0:
        p.error(f"--seed must be an int >= 0, got {a.seed}")
    if a.baseline and not a.model:
        p.error("--baseline needs --model")
    kw, trained_task = {}, None
    if a.model:
        if not os.path.isfile(os.path.join(a.model, "model.zip")):
            p.error(f"--model must be an SB3 run folder holding model.zip, got {a.model!r}")
        try:
            trained_task = model_task(a.model)
            # the model's observations: the env keywords it was trained with
            kw = model_env_kwargs(a.model)
        except ValueError as exc:
            p.error(f"--model {a.model}: {exc}")
        if trained_task is not None and a.task is not None and a.task != trained_task:
            p.error(
                f"--task {a.task} contradicts the --model run, which was trained on the "
                f"{trained_task} task (its config.yaml is for boat_gym/multi/{trained_task}): "
                f"leave --task out or give --task {trained_task}"
            )
    task = a.task or trained_task or "crossing"
    if a.scripted == "avoid" and task != "crossing":
        p.error("--scripted avoid is for --task crossing")
    trained_k = kw.pop("num_boats", None)
    k = a.num_boats if a.num_boats is not None else int(trained_k or 4)
    lo, hi = TASKS[task].num_boats_range
    if not lo <= k <= hi:
        src = "--num-boats" if a.num_boats is not None else "the --model run's num_boats"
        p.error(f"{src} must be in [{lo}, {hi}] for the {task} task, got {k}")
    if a.output:
        folder = os.path.dirname(os.path.abspath(a.output))
        if not os.path.isdir(folder) or not os.access(folder, os.W_OK):
            p.error(f"--output {a.output}: the folder {folder} does not exist or is not writable")
        if os.path.isdir(a.output):
            p.error(f"--output {a.output} is a folder, not a file name")
    return task, kw, k


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    p.add_argument(
        "--task",
        default=None,
        choices=("crossing", "race"),
        help="the task (default: the --model run's, else crossing)",
    )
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
    p.add_argument(
        "--scripted",
        default="goal",
        choices=tuple(SCRIPTED),
        help="the scripted policy that acts without --model and is the --baseline: goal "
        "(straight for the goal, blind to the others) or avoid (crossing only: velocity "
        "obstacles with a COLREGs bias, avoiding_policy)",
    )
    p.add_argument("--output", default=None, help="also write the JSON here")
    a = p.parse_args(argv)
    task, kw, k = _check_args(p, a)
    scripted = SCRIPTED[a.scripted](kw)  # on the run's observation layout
    policy = load_sb3_policy(a.model) if a.model else scripted
    res = evaluate(policy, task, k, a.episodes, a.num_worlds, a.seed, **kw)
    name = "scripted" if a.scripted == "goal" else "scripted avoid"
    res["policy"] = a.model or name
    if kw:
        res["env_kwargs"] = kw
    if a.baseline:  # the scripted policy acts alone, on the same worlds
        base_kw = scripted_env_kwargs(kw)
        base = evaluate(scripted, task, k, a.episodes, a.num_worlds, a.seed, **base_kw)
        base["policy"] = name
        res["baseline"] = base
        res["difference_to_baseline"] = paired_difference(res, base)
    res["command"] = command_of(sys.argv[1:] if argv is None else list(argv))
    text = json.dumps(res, indent=2)
    print(text)
    if a.output:
        with open(a.output, "w") as f:
            f.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
