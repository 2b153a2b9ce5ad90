"""Evaluate a policy on the multi-boat tasks (``boat_gym/multi/<task>``) with
:func:`boat_gym.multi.evaluate.evaluate`, in the figures of
:func:`train.evaluate.evaluate`: the success rate over boat episodes with
its Wilson 95% interval and the mean episode time, beside that module's
collisions and COLREGs violations; and the boats' tracks for
``trajectories.png`` (:mod:`train.report`).

    from train.evaluate_multi import evaluate_multi
    res = evaluate_multi("scripted", "boat_gym/multi/crossing", episodes=20)
"""

from __future__ import annotations

import time

import numpy as np

from train.common import TrainedPolicy, wilson_interval
from train.evaluate import EVAL_SEED, _plain

__all__ = ["evaluate_multi", "multi_trajectories"]


def evaluate_multi(
    policy,
    env_id: str = "boat_gym/multi/crossing",
    episodes: int = 100,
    seed: int = EVAL_SEED,
    num_worlds: int = 25,
    env_kwargs: dict | None = None,
    trace: int = 0,
    name: str | None = None,
) -> dict:
    """Evaluate a policy on a multi-boat task with
    :func:`boat_gym.multi.evaluate.evaluate` (``episodes`` world episodes,
    ``num_worlds`` at a time, episode ``k`` seeded ``seed + k``), adding the success rate over
    boat episodes with its Wilson 95% interval and the mean episode time.

    Args:
        policy: ``"scripted"`` (the goal-seeking baseline), ``"avoid"``
            (crossing: :func:`boat_gym.multi.evaluate.avoiding_policy`), a
            :class:`TrainedPolicy` or ``act(obs (N, D)) -> actions (N, 2)``.
        env_id: ``"boat_gym/multi/<task>"`` (or the task name).
        env_kwargs: the env's keywords, ``num_boats`` among them (default 4).
        trace: the tracks of every boat of the first ``trace`` world
            episodes (see :func:`multi_trajectories`), under ``"trajectories"``.
    """
    from boat_gym.multi import evaluate as multi_eval
    from boat_gym.multi.core import make_spec
    from boat_gym.multi.sb3 import ID_PREFIX

    task = env_id[len(ID_PREFIX) :] if env_id.startswith(ID_PREFIX) else env_id
    kw = dict(env_kwargs or {})
    num_boats = int(kw.pop("num_boats", 4))
    if isinstance(policy, str):
        if policy not in ("scripted", "avoid"):
            raise ValueError(f"policy: expected 'scripted', 'avoid' or a policy, got {policy!r}")
        if policy == "avoid" and task != "crossing":
            raise ValueError(f"policy 'avoid' is the crossing task's, not {task!r}'s")
        kw = multi_eval.scripted_env_kwargs(kw)
        if policy == "avoid":
            act, name = multi_eval.avoiding_policy_for(kw), name or "avoid"
        else:
            act, name = multi_eval.scripted_policy, name or "scripted"
    elif isinstance(policy, TrainedPolicy):
        act, name = (lambda obs: policy.act(obs, deterministic=True)), name or "model"
    else:
        act, name = policy, name or getattr(policy, "__name__", "policy")
    t0 = time.perf_counter()
    res = multi_eval.evaluate(act, task, num_boats, int(episodes), int(num_worlds), int(seed), **kw)
    spec_kw = {k: v for k, v in kw.items() if k != "max_cycles"}  # the vector env's own
    dt = float(make_spec(task, None, **spec_kw).physics.control_dt)
    boat_eps = int(episodes) * int(res["num_boats"])
    succ = int(round(res["success_without_collision"] * boat_eps))
    lo, hi = wilson_interval(succ, boat_eps)
    res.update(
        env_id=ID_PREFIX + task,
        env_kwargs={"num_boats": num_boats, **kw},
        policy=name,
        seeding=(
            f"world episode k is reset with seed {seed} + k, whichever of the "
            f"{min(int(num_worlds), int(episodes))} worlds run together runs it"
        ),
        boat_episodes=boat_eps,
        successes=succ,
        success_rate=res["success_without_collision"],
        success_ci95=[lo, hi],
        success_ci_method="Wilson score, z = 1.96, over boat episodes taken as independent",
        return_mean=None,
        control_dt=dt,
        episode_time_mean_s=res["mean_episode_steps"] * dt,
        wall_time_s=round(time.perf_counter() - t0, 2),
    )
    if trace:
        res["trajectories"] = multi_trajectories(act, task, num_boats, seed, trace, kw)
    return res


def multi_trajectories(act, task: str, num_boats: int, seed: int, worlds: int, env_kwargs=None):
    """Every boat's track (world x, y, m) over one episode of each of
    ``worlds`` worlds (world ``m`` seeded ``seed + m``), with the marks
    (crossing: ``"goals"``, one per boat; race: the buoys as ``"waypoints"``)
    and each boat's termination reason."""
    from boat_gym.multi.vector import MultiBoatVectorEnv

    env = MultiBoatVectorEnv(task, num_worlds=int(worlds), num_boats=num_boats,
                             **(env_kwargs or {}))  # fmt: skip
    M, K = env.M, env.K
    try:
        obs, info = env.reset(seed=seed)
        markers = [_plain(env.core.task.goal_markers(m)) for m in range(M)]
        if task == "crossing":  # one goal per boat
            markers = [{"goals": [p[:2] for p in mk["waypoints"]]} for mk in markers]
        tracks = [[[info["position"][m * K + k, :2].tolist()] for k in range(K)] for m in range(M)]
        reasons = [["time_limit"] * K for _ in range(M)]
        over = np.zeros(M, dtype=bool)
        while not over.all():
            obs, _, term, trunc, info, _, world_reset = env.step(act(obs))
            for m in np.flatnonzero(~over):
                for k in range(K):
                    i = m * K + k
                    if info["alive"][i] and not term[i]:  # ended boats are parked afar
                        tracks[m][k].append(info["position"][i, :2].tolist())
                    if term[i]:
                        reasons[m][k] = str(info["termination_reason"][i])
            over |= world_reset
    finally:
        env.close()
    out = []
    for m in range(M):
        r = reasons[m]
        ok = sum(x == "success" for x in r)
        hits = sum(x == "collision" for x in r)
        out.append(
            {
                "episode": m,
                "seed": seed + m,
                "reasons": r,
                "outcome": f"{ok}/{K} reached, {hits} collided",
                "tracks": tracks[m],
                "markers": markers[m],
            }
        )
    return out
