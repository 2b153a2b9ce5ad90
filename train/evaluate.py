"""Evaluate a trained policy or a baseline controller: N seeded episodes.

    python train/evaluate.py                                     # models/waypoint, 100 episodes
    python train/evaluate.py --model runs/wp --episodes 100 --output runs/wp/eval.json
    python train/evaluate.py --model runs/wp/checkpoints/ppo_400000_steps.zip --episodes 20
    python train/evaluate.py --policy baseline --env boat_gym/PathFollow-v0   # the task's baseline
    python train/evaluate.py --policy dp                         # dp on StationKeeping-v0

``--policy`` picks what acts: ``model`` (the PPO model of ``--model``, the
default), a baseline controller of :mod:`boat_gym.baselines` (``los``,
``ilos``, ``dp``, ``autopilot``) or ``baseline`` (the ``--env`` task's own
baseline). A baseline's default env is its first task (Waypoint-v0 for los
and ilos). A named controller runs with its default gains; ``baseline`` runs
the task's controller with the gains tuned for that task
(``boat_gym.baselines.TASK_GAINS``: Waypoint-v1, PathFollow-v1,
StationKeeping-v2 and -v3), the figures the README's tables give. The JSON
records the controller (``controller``) and its gains (``policy_config``).

Reports the success rate with its 95% Wilson interval, mean and std of the
return, mean episode length, the mean per-episode sum of every reward term
(``info["reward_<term>"]``), the count of each termination reason
(``success``, ``capsized``, ``out_of_area``, ``physics_error``,
``path_end`` or ``time_limit``), the mean episode time in s (and that of the
successful episodes), the task's own scores (the means over episodes of the
task's ``info`` entries at each episode's end, :data:`TASK_SCORES`, e.g.
``mean_cross_track_error`` on PathFollow-v0; units in :data:`SCORE_UNITS`, also
written to the JSON as ``task_score_units``) and every episode's seed,
return, length, outcome, scores and the sum of each reward term over it
(``per_episode[k]["reward_terms"]``, which add up to its return).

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
    BATCH_HELP,
    DEFAULT_ENV_ID,
    DEFAULT_MODEL_DIR,
    TrainedPolicy,
    add_env_kwargs_argument,
    add_policy_argument,
    at_least,
    check_actor_spaces,
    check_env_arg,
    check_env_id,
    is_multi,
    load_policy,
    model_arg,
    output_arg,
    parse_overrides,
    set_torch_threads,
    usage_error,
    user_errors,
    wilson_interval,
)
from train.report import TRAJECTORY_FILE

__all__ = [
    "EVAL_SEED",
    "TASK_SCORES",
    "SCORE_UNITS",
    "POLICIES",
    "evaluate",
    "evaluate_run",
    "trace_run",
    "comparison_line",
    "summary_line",
    "main",
]

#: default seed of episode 0 (episode k uses EVAL_SEED + k)
EVAL_SEED = 10_000
#: task ``info`` entries averaged over the episodes' last steps (those the env has;
#: ``heading_error`` as its magnitude)
TASK_SCORES = (
    "waypoint_index",
    "mean_cross_track_error",
    "path_progress",
    "distance",
    "energy",
    "heading_error",
    "hold_time",
    "mean_course_error",
    "mean_speed_error",
    "mean_slamming",
)
#: the unit of each of :data:`TASK_SCORES` (the tasks' info entries)
SCORE_UNITS = {
    "waypoint_index": "index of the waypoint steered to (0-based)",
    "mean_cross_track_error": "m",
    "path_progress": "m of arc along the path",
    "distance": "m",
    "energy": "kJ",
    "heading_error": "rad",
    "hold_time": "s",
    "mean_course_error": "rad",
    "mean_speed_error": "m/s",
    "mean_slamming": "|F_slam| / (m g), per step",
}
#: ``--policy`` choices: a trained model, a named baseline, the task's baseline
POLICIES = ("model", "los", "ilos", "dp", "autopilot", "baseline")
#: episodes (multi-boat: worlds) of a run's evaluation whose tracks are kept
TRACE_EPISODES = 4
MULTI_TRACE_WORLDS = 2


def evaluate(
    model: str | os.PathLike | TrainedPolicy = DEFAULT_MODEL_DIR,
    episodes: int = 100,
    seed: int = EVAL_SEED,
    n_envs: int = 16,
    env_id: str | None = None,
    env_kwargs: dict | None = None,
    deterministic: bool = True,
    policy: str = "model",
    trace: int = 0,
    env_overrides: dict | None = None,
) -> dict:
    """Run ``episodes`` episodes and return the summary (see the module doc).

    Args:
        model: a model folder, a ``.zip``, a loaded :class:`TrainedPolicy` or
            a :class:`boat_gym.baselines.Baseline` (used when ``policy`` is
            ``"model"``).
        seed: episode ``k`` is reset with ``seed + k``.
        n_envs: boats stepped together (for speed: episode k has the same
            seed whatever the batch; its float results agree to rounding, which
            grows over a long closed-loop episode and can tip a borderline one).
        env_id, env_kwargs: default to the model's ``config.yaml`` (for a
            baseline: its first task, the env defaults); ``env_kwargs``
            given here replace the config's entirely.
        env_overrides: keywords merged over ``env_kwargs`` (the command
            line's ``--env-kwargs``). A baseline controller runs without the
            ``residual`` and ``residual_cost`` keywords (it acts alone).
        policy: one of :data:`POLICIES`; a baseline is built for ``env_id``
            with the env's control step.
        trace: record the boat's track (world x, y, m, after the reset and
            every step) and the task's marks (waypoints, path, station) of
            episodes ``0 .. trace-1``, returned under ``"trajectories"``.
    """
    return _run_evaluation(
        _setup_evaluation(model, episodes, seed, n_envs, env_id, env_kwargs, deterministic,
                          policy, env_overrides),
        trace,
    )  # fmt: skip


def _setup_evaluation(
    model, episodes, seed, n_envs, env_id, env_kwargs, deterministic, policy, env_overrides
) -> dict:
    """The set-up of :func:`evaluate`: the arguments checked, the policy
    loaded, the vector env made. Raises what refuses the arguments
    (ValueError, FileNotFoundError, gymnasium's errors)."""
    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym import baselines
    from boat_gym.baselines.core import without_residual

    if policy not in POLICIES:
        raise ValueError(f"policy must be one of {list(POLICIES)}, got {policy!r}")
    at_least("episodes", 1, episodes)
    at_least("seed", 0, seed)
    at_least("n_envs", 1, n_envs)
    if not deterministic and (policy != "model" or isinstance(model, baselines.Baseline)):
        name = policy if policy != "model" else model.name
        raise ValueError(
            f"--stochastic (deterministic=False) samples a trained model's actions; the "
            f"baseline controller {name!r} is deterministic: leave --stochastic out"
        )
    if policy != "model":
        actor = None
        if env_id is None:
            env_id = (
                DEFAULT_ENV_ID if policy == "baseline" else baselines.BASELINES[policy].env_ids[0]
            )
        model = policy
    elif isinstance(model, (TrainedPolicy, baselines.Baseline)):
        actor = model
        if isinstance(actor, TrainedPolicy):
            check_env_id(actor.env_id, env_id)
    else:
        actor = load_policy(model, env_id=env_id)
        check_env_id(actor.env_id, env_id, model)
    if actor is not None:
        env_id = env_id or actor.env_id or DEFAULT_ENV_ID
    if is_multi(env_id):
        raise ValueError(
            f"env_id {env_id!r} is a multi-boat task: evaluate it with "
            "train.evaluate_multi.evaluate_multi or python -m boat_gym.multi.evaluate --model <run>"
        )
    if env_kwargs is None:
        env_kwargs = dict(actor.env_kwargs) if actor is not None else {}
    env_kwargs = {**env_kwargs, **(env_overrides or {})}
    if policy != "model" or isinstance(actor, baselines.Baseline):
        # a residual model's config names its baseline under ``residual``
        env_kwargs = without_residual(env_kwargs)
    episodes = int(episodes)
    n = min(int(n_envs), episodes)
    t0 = time.perf_counter()
    venv = gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **env_kwargs)
    venv = venv.unwrapped if hasattr(venv, "unwrapped") else venv
    try:
        dt = float(venv.spec_cfg.physics.control_dt)
        if actor is None:
            actor = baselines.make_baseline(policy, env_id, dt=dt)
        elif isinstance(actor, baselines.Baseline) and abs(actor.dt - dt) > 1e-9:
            raise ValueError(
                f"the {actor.name} controller was made for a {actor.dt:g} s control step; "
                f"{env_id} steps {dt:g} s: make it with dt={dt:g} (or env=...)"
            )
        check_actor_spaces(actor, env_id, venv.single_observation_space, venv.single_action_space)
    except BaseException:
        venv.close()
        raise
    return {"model": model, "actor": actor, "policy": policy, "env_id": env_id,
            "env_kwargs": env_kwargs, "episodes": episodes, "seed": int(seed),
            "deterministic": deterministic, "n": n, "venv": venv, "dt": dt, "t0": t0}  # fmt: skip


def _run_evaluation(setup: dict, trace: int) -> dict:
    """The episodes of an evaluation :func:`_setup_evaluation` set up, and
    their summary (the vector env closed at the end)."""
    from boat_gym import baselines

    model, actor, policy, env_id, env_kwargs, episodes, seed, deterministic, n, venv, dt, t0 = (
        setup[k] for k in ("model", "actor", "policy", "env_id", "env_kwargs", "episodes", "seed",
                           "deterministic", "n", "venv", "dt", "t0")
    )  # fmt: skip
    reset_memory = getattr(actor, "reset", None)
    try:
        obs, _ = venv.reset(seed=[seed + k for k in range(n)])
        slot_ep = list(range(n))  # which episode each boat runs (-1: idle)
        next_ep = n
        ret = np.zeros(n)
        length = np.zeros(n, dtype=np.int64)
        terms: dict[str, np.ndarray] = {}
        results: dict[int, dict] = {}
        if reset_memory is not None:
            reset_memory()
        tracks: dict[int, dict] = {}

        def start_track(i: int, ep: int) -> None:
            if ep < trace:
                tracks[ep] = {
                    "xy": [venv.world.position()[i, :2].tolist()],
                    "markers": _plain(venv.task.markers(int(i))),
                }

        for i in range(n):
            start_track(i, i)
        while len(results) < episodes:
            action = actor.act(obs, deterministic=deterministic)
            obs, reward, term, trunc, info, _ = venv.step_same_step(action)
            ret += reward
            length += 1
            for i, ep in enumerate(slot_ep):
                if ep in tracks and ep not in results:
                    tracks[ep]["xy"].append(info["position"][i, :2].tolist())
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
                        "scores": {
                            k: float(abs(info[k][i]) if k == "heading_error" else info[k][i])
                            for k in TASK_SCORES
                            if k in info
                        },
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
                for i in np.flatnonzero(mask):
                    start_track(int(i), slot_ep[i])
            if reset_memory is not None and len(ended):
                reset_memory(ended)  # these boats start new episodes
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
    succ_lengths = [e["length"] for e in eps if e["success"]]
    out = {
        "env_id": env_id,
        "env_kwargs": env_kwargs,
        "policy": policy if policy != "model" else getattr(actor, "name", None) or "model",
        "policy_config": (
            dict(actor.config.to_dict()) if isinstance(actor, baselines.Baseline) else None
        ),
        "controller": actor.name if isinstance(actor, baselines.Baseline) else None,
        "model": str(model) if not isinstance(model, (TrainedPolicy, baselines.Baseline)) else None,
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
        "success_length_mean": float(np.mean(succ_lengths)) if succ else None,
        "control_dt": dt,
        "episode_time_mean_s": float(lengths.mean() * dt),
        "success_time_mean_s": float(np.mean(succ_lengths) * dt) if succ else None,
        "task_scores_mean": {
            k: float(np.mean([e["scores"][k] for e in eps])) for k in sorted(eps[0]["scores"])
        },
        "task_score_units": {k: SCORE_UNITS.get(k) for k in sorted(eps[0]["scores"])},
        "reward_terms_mean": {
            k.removeprefix("reward_"): float(np.mean([e["terms"][k] for e in eps]))
            for k in term_names
        },
        "termination_reasons": dict(sorted(reasons.items())),
        "wall_time_s": round(wall, 2),
        "per_episode": [
            {
                **{
                    k: e[k]
                    for k in ("episode", "seed", "success", "return", "length", "reason", "scores")
                },
                "reward_terms": {k.removeprefix("reward_"): v for k, v in e["terms"].items()},
            }
            for e in eps
        ],
    }
    if trace:
        out["trajectories"] = [
            {
                "episode": ep,
                "seed": seed + ep,
                "success": results[ep]["success"],
                "reason": results[ep]["reason"],
                "tracks": [tracks[ep]["xy"]],
                "markers": tracks[ep]["markers"],
            }
            for ep in sorted(tracks)
        ]
    return out


def _plain(x):
    """``x`` with numpy arrays and scalars as lists and Python numbers (for JSON)."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    return x


def _baseline_summary(base: dict) -> dict:
    return {k: v for k, v in base.items() if k not in ("per_episode", "trajectories")}


def _evaluate_pair(
    out: Path,
    env_id: str,
    env_kwargs: dict,
    episodes: int,
    seed: int,
    n_envs: int,
    baseline: bool,
    trace: int,
) -> tuple[dict, dict | None, dict]:
    """The model in ``out`` and (``baseline``) the task's baseline over the
    same seeded episodes, the first ``trace`` episodes (multi-boat: worlds)
    traced; returns ``(policy result, baseline result or None, trajectories)``
    with the tracks moved out of the results into the ``trajectories.json``
    layout."""
    from train.evaluate_multi import evaluate_multi

    policy = load_policy(out, env_id=env_id)
    if is_multi(env_id):
        worlds = max(1, int(n_envs) // int(env_kwargs.get("num_boats", 4)))
        res = evaluate_multi(policy, env_id, episodes, seed, worlds, env_kwargs, trace)
        res["model"] = str(out)
        base = (
            evaluate_multi(
                # the strongest scripted baseline of the task
                "avoid" if env_id.endswith("/crossing") else "scripted",
                env_id,
                episodes,
                seed,
                worlds,
                env_kwargs,
                trace,
            )
            if baseline
            else None
        )
    else:
        from boat_gym.baselines import TASK_BASELINES

        res = evaluate(policy, episodes, seed, n_envs, env_id, env_kwargs, trace=trace)
        res["model"] = str(out)
        base = None
        if baseline and env_id in TASK_BASELINES:
            base = evaluate(None, episodes, seed, n_envs, env_id, env_kwargs, policy="baseline",
                            trace=trace)  # fmt: skip
            base["policy"] = TASK_BASELINES[env_id]
    traj = {"names": {"policy": "PPO"}, "policy": res.pop("trajectories", [])}
    if base is not None:
        traj["names"]["baseline"] = f"baseline ({base['policy']})"
        traj["baseline"] = base.pop("trajectories", [])
    return res, base, traj


def evaluate_run(
    out: str | os.PathLike,
    env_id: str,
    hp: dict,
    episodes: int = 100,
    seed: int | None = None,
    n_envs: int = 32,
    baseline: bool = True,
) -> tuple[dict, dict | None]:
    """Evaluate the model in the run folder ``out`` and the task's baseline
    over the same seeded episodes; write ``eval.json`` (the baseline's
    figures under ``"baseline"``), ``eval_baseline.json`` and
    ``trajectories.json``. Returns ``(policy result, baseline result or None)``.

    Single-boat tasks: :func:`train.evaluate.evaluate` (``n_envs`` boats at a
    time), baseline :data:`boat_gym.baselines.TASK_BASELINES`; multi-boat
    tasks: :func:`train.evaluate_multi.evaluate_multi` (``n_envs / num_boats``
    worlds at a time; ``episodes`` world episodes), the strongest scripted baseline (crossing: the avoiding one, else the goal-seeking one).
    The first :data:`TRACE_EPISODES` episodes (multi-boat:
    :data:`MULTI_TRACE_WORLDS` worlds) are traced."""
    out = Path(out)
    seed = EVAL_SEED if seed is None else int(seed)
    env_kwargs = dict(hp.get("env_kwargs") or {})
    trace = min(MULTI_TRACE_WORLDS if is_multi(env_id) else TRACE_EPISODES, episodes)
    res, base, traj = _evaluate_pair(out, env_id, env_kwargs, episodes, seed, n_envs, baseline,
                                     trace)  # fmt: skip
    if base is not None:
        res["baseline"] = _baseline_summary(base)
        res["baseline"]["file"] = "eval_baseline.json"
        if is_multi(env_id):  # the same world episodes: the difference, paired
            from boat_gym.multi.evaluate import paired_difference

            res["difference_to_baseline"] = paired_difference(res, base)
        (out / "eval_baseline.json").write_text(json.dumps(base, indent=2) + "\n", encoding="utf-8")
    (out / "eval.json").write_text(json.dumps(res, indent=2) + "\n", encoding="utf-8")
    (out / TRAJECTORY_FILE).write_text(json.dumps(traj) + "\n", encoding="utf-8")
    return res, base


def trace_run(out: str | os.PathLike) -> Path:
    """Trace again the evaluation episodes a run's ``trajectories.json``
    holds, for a model folder that has an ``eval.json`` but no tracks (a
    shipped ``models/<name>`` folder; ``train/evaluate.py`` writes none):
    the first :data:`TRACE_EPISODES` episodes of that evaluation (its env id,
    env keywords and seed), the policy's and the task's baseline's. Writes
    and returns ``out/trajectories.json``; ``eval.json`` is left as it is.

    The evaluation's first batch is run again (its ``n_envs`` boats stepped
    together), so the traced episodes are those it scored, identical on the
    same machine; an outcome that differs from ``eval.json``'s (float
    rounding on another CPU can tip a borderline episode) is printed.

    Raises:
        ValueError: ``out`` cannot be traced (:func:`train.report.check_traceable`:
            no ``eval.json``, a baseline's or a multi-boat model's evaluation,
            or no ``model.zip``), the message naming the file and what to run.
    """
    from train.report import check_traceable

    out = Path(out)
    check_traceable(out)
    path = out / "eval.json"
    ev = json.loads(path.read_text(encoding="utf-8"))
    env_id = ev["env_id"]
    episodes = int(ev.get("episodes", TRACE_EPISODES))
    n_envs = int(ev.get("n_envs", 16))
    trace = min(TRACE_EPISODES, episodes)
    _, _, traj = _evaluate_pair(out, env_id, dict(ev.get("env_kwargs") or {}),
                                min(episodes, max(trace, n_envs)), int(ev.get("seed", EVAL_SEED)),
                                n_envs, True, trace)  # fmt: skip
    scored = {e["seed"]: e.get("success") for e in ev.get("per_episode", [])}
    for e in traj["policy"]:
        if e["seed"] in scored and bool(scored[e["seed"]]) != bool(e["success"]):
            print(f"note: episode seed {e['seed']} traced with success {e['success']}, "
                  f"{path} scored {scored[e['seed']]}")  # fmt: skip
    target = out / TRAJECTORY_FILE
    target.write_text(json.dumps(traj) + "\n", encoding="utf-8")
    return target


def comparison_line(res: dict, base: dict | None) -> str:
    """One line: the policy's success with its 95% interval, mean return and
    mean episode time, and the baseline's beside them."""

    def figures(r: dict) -> str:
        lo, hi = r["success_ci95"]
        parts = [f"success {r['success_rate']:.2f} [{lo:.2f}, {hi:.2f}]"]
        if r.get("return_mean") is not None:
            parts.append(f"return {r['return_mean']:.1f}")
        else:
            parts.append(f"collisions/episode {r['collisions_per_episode']:.2f}")
        parts.append(f"mean time {r['episode_time_mean_s']:.1f} s")
        return ", ".join(parts)

    if "boat_episodes" in res:  # several boats
        what = (f"{res['episodes']} world episodes x {res['num_boats']} boats "
                f"(seeds {res['seed']}+k)")  # fmt: skip
    else:
        what = f"{res['episodes']} episodes (seeds {res['seed']}+k)"
    line = f"{res['env_id']}, {what}: PPO {figures(res)}"
    if base is not None:
        line += f" | baseline {base.get('policy', '')}: {figures(base)}"
    return line


def summary_line(res: dict) -> str:
    lo, hi = res["success_ci95"]
    scores = ", ".join(f"{k} {v:.3g}" for k, v in res.get("task_scores_mean", {}).items())
    return (
        f"{res['env_id']} ({res.get('policy', 'model')}): success {res['success_rate']:.2f} "
        f"[{lo:.2f}, {hi:.2f}] over {res['episodes']} episodes; return {res['return_mean']:.1f} "
        f"+- {res['return_std']:.1f}; length {res['length_mean']:.0f} "
        f"({res.get('episode_time_mean_s', float('nan')):.1f} s); scores: {scores}; "
        f"ends {res['termination_reasons']}; {res['wall_time_s']:.0f} s"
    )


def build_parser() -> argparse.ArgumentParser:
    """The command line of :func:`main` (every argument with its help)."""
    ap = argparse.ArgumentParser(
        description="Evaluate a trained boat_gym PPO policy (deterministic actions) or a "
        "baseline controller over seeded episodes; prints a summary and writes the JSON.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    add_policy_argument(ap, POLICIES)
    ap.add_argument(
        "--model", default=str(DEFAULT_MODEL_DIR), help="model folder or .zip (--policy model)"
    )
    ap.add_argument("--episodes", type=int, default=100, help="number of episodes")
    ap.add_argument("--seed", type=int, default=EVAL_SEED, help="episode k is reset with seed + k")
    ap.add_argument(
        "--n-envs",
        type=int,
        default=16,
        help=f"boats stepped together {BATCH_HELP}",
    )
    ap.add_argument(
        "--env",
        default=None,
        help="env id (default: the model's config; a baseline's first task; Waypoint-v0 for "
        "'baseline')",
    )
    add_env_kwargs_argument(
        ap, "e.g. inside_bonus:0 to score a shaped policy on the id's own reward"
    )
    ap.add_argument(
        "--stochastic", action="store_true", help="sample the model's actions instead of its mean"
    )
    ap.add_argument("--output", default=None, help="write the JSON summary to this path")
    ap.add_argument("--threads", type=int, default=1, help="torch intra-op threads")
    return ap


def main(argv: list[str] | None = None) -> dict:
    ap = build_parser()
    args = ap.parse_args(argv)
    try:  # the arguments, the policy and the env are checked before the first episode
        at_least("--episodes", 1, args.episodes)
        at_least("--seed", 0, args.seed)
        at_least("--n-envs", 1, args.n_envs)
        at_least("--threads", 1, args.threads)
        if args.stochastic and args.policy != "model":
            raise ValueError(
                f"--stochastic samples a trained model's actions; --policy {args.policy} is a "
                "deterministic baseline controller: leave --stochastic out"
            )
        if args.env is not None:
            check_env_arg(args.env)
        if args.policy == "model":
            model_arg(args.model)
        if args.output:
            output_arg(args.output)
        overrides = parse_overrides(args.env_kwargs, "--env-kwargs")
        set_torch_threads(args.threads)
        setup = _setup_evaluation(
            args.model,
            episodes=args.episodes,
            seed=args.seed,
            n_envs=args.n_envs,
            env_id=args.env,
            env_kwargs=None,
            env_overrides=overrides,
            deterministic=not args.stochastic,
            policy=args.policy,
        )
    except user_errors() as exc:
        usage_error(ap, exc)
    res = _run_evaluation(setup, trace=0)
    print(summary_line(res))
    if args.output:
        Path(args.output).parent.mkdir(parents=True, exist_ok=True)
        Path(args.output).write_text(json.dumps(res, indent=2) + "\n", encoding="utf-8")
        print(f"wrote {args.output}")
    return res


if __name__ == "__main__":
    main()
