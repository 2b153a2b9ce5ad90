"""Tune a baseline controller's gains by a small grid search.

    python train/tune_baselines.py --policy los                 # its default grid, Waypoint-v0
    python train/tune_baselines.py --policy ilos --env boat_gym/PathFollow-v0 \\
        --grid lookahead=6,8,12 sigma=0.2,0.5,1 --episodes 16
    python train/tune_baselines.py --policy dp --grid surge_kp=0.05,0.1 --set sway_limit=0.2

Every combination of the ``--grid`` values (fields of the baseline's config,
:mod:`boat_gym.baselines`) is evaluated with ``train/evaluate.py``'s
:func:`~train.evaluate.evaluate` over ``--episodes`` episodes seeded from
``--seed`` (default 20000, away from the evaluation seeds 10000 + k, so the
published figures are measured on episodes the tuning never saw). The
combinations are ranked by success rate, then by the task's objective
(:data:`OBJECTIVES`: the mean episode time on Waypoint-v0, minus the mean
return on Waypoint-v1 (its time, energy and slamming costs), the mean
cross-track error on PathFollow, the final distance on StationKeeping,
the mean course error on Seakeeping; lower is better). One JSON line is
printed per combination, then the best; copy its gains into the config's
defaults (or pass them to ``make_baseline``).
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make `train` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

__all__ = ["OBJECTIVES", "DEFAULT_GRIDS", "tune", "main"]

#: env id -> (what is minimised after the success rate, from evaluate()'s result)
OBJECTIVES = {
    "boat_gym/Waypoint-v0": "episode_time_mean_s",
    "boat_gym/Waypoint-v1": "-return_mean",
    "boat_gym/PathFollow-v0": "mean_cross_track_error",
    "boat_gym/PathFollow-v1": "mean_cross_track_error",
    "boat_gym/StationKeeping-v0": "distance",
    "boat_gym/StationKeeping-v1": "distance",
    "boat_gym/StationKeeping-v2": "distance",
    "boat_gym/StationKeeping-v3": "distance",
    "boat_gym/Seakeeping-v0": "mean_course_error",
    "boat_gym/Seakeeping-v1": "mean_course_error",
}

#: the grids the shipped gains were chosen from (16 episodes each, seeds 20000 + k;
#: the fields not in a grid at their defaults)
DEFAULT_GRIDS = {
    "los": {"heading_kp": [1.5, 2.0, 3.0, 4.0, 8.0], "heading_kd": [0.5, 0.6, 1.0, 1.2, 1.5]},
    "ilos": {"sigma": [0.2, 0.5, 1.0]},
    # dp: every combination held 0-2 of 16 episodes on the default sea (within noise);
    # steerage_throttle 0.2 is kept for its steadier heading on calm water
    "dp": {"sway_limit": [0.1, 0.25], "steerage_throttle": [0.1, 0.2]},
    "autopilot": {"heading_kp": [1.5, 4.0, 8.0], "heading_kd": [0.3, 0.8]},
}


def _objective(res: dict, env_id: str) -> float:
    key = OBJECTIVES.get(env_id, "episode_time_mean_s")
    if key.startswith("-"):  # a figure to maximise
        return -float(res[key[1:]])
    if key in res:
        return float(res[key])
    return float(res["task_scores_mean"].get(key, 0.0))


def tune(
    policy: str,
    env_id: str | None = None,
    grid: dict | None = None,
    fixed: dict | None = None,
    episodes: int = 16,
    seed: int = 20_000,
    n_envs: int = 16,
    out=sys.stdout,
) -> dict:
    """Grid-search ``policy``'s gains; returns the best result (with ``gains``)."""
    env_id, combos = _setup_tune(policy, env_id, grid, fixed, episodes, seed, n_envs)
    return _run_tune(env_id, combos, episodes, seed, n_envs, out)


def _setup_tune(policy, env_id, grid, fixed, episodes, seed, n_envs) -> tuple[str, list]:
    """The set-up of :func:`tune`: the arguments checked and every
    combination's controller built (an unknown field is refused before the
    first evaluation); returns ``(env_id, [(gains, controller), ...])``."""
    from boat_gym.baselines import BASELINES, TASK_BASELINES, make_baseline
    from train.common import at_least

    at_least("episodes", 1, episodes)
    at_least("seed", 0, seed)
    at_least("n_envs", 1, n_envs)
    if policy == "baseline":
        env_id = env_id or "boat_gym/Waypoint-v0"
        if env_id not in TASK_BASELINES:
            raise ValueError(f"env_id must be one of {list(TASK_BASELINES)}, got {env_id!r}")
    name = TASK_BASELINES[env_id] if policy == "baseline" else policy
    if name not in BASELINES:
        raise ValueError(f"policy must be one of {[*BASELINES, 'baseline']}, got {policy!r}")
    env_id = env_id or BASELINES[name].env_ids[0]
    grid = grid if grid is not None else DEFAULT_GRIDS[name]
    keys = sorted(grid)
    combos = []
    for values in itertools.product(*(grid[k] for k in keys)):
        gains = {**(fixed or {}), **dict(zip(keys, values, strict=True))}
        combos.append((gains, make_baseline(name, env_id, **gains)))
    return env_id, combos


def _run_tune(env_id: str, combos: list, episodes: int, seed: int, n_envs: int, out) -> dict:
    """Evaluate every ``(gains, controller)`` of ``combos``; one JSON line
    each, then the best; returns the best."""
    from train.evaluate import evaluate

    best = None
    for gains, ctrl in combos:
        res = evaluate(ctrl, episodes=episodes, seed=seed, n_envs=n_envs, env_id=env_id)
        row = {
            "gains": gains,
            "success_rate": res["success_rate"],
            "objective": _objective(res, env_id),
            "episode_time_mean_s": res["episode_time_mean_s"],
            "return_mean": res["return_mean"],
            "task_scores_mean": res["task_scores_mean"],
        }
        print(json.dumps(row), file=out, flush=True)
        if best is None or (row["success_rate"], -row["objective"]) > (
            best["success_rate"],
            -best["objective"],
        ):
            best = row
    print(json.dumps({"best": best}), file=out, flush=True)
    return best


def _parse_grid(items: list[str] | None, single: bool = False, what: str = "--grid") -> dict:
    """``["key=v1,v2", ...]`` -> ``{key: [v1, v2]}`` (``single``: ``{key: v}``);
    ValueError naming ``what`` on a malformed item."""
    form = "KEY=V" if single else "KEY=V1,V2,..."
    out: dict = {}
    for item in items or []:
        k, sep, v = item.partition("=")
        if not sep or not k:
            raise ValueError(f"{what}: expected {form}, got {item!r}")
        try:
            vals = [float(x) for x in v.split(",") if x]
        except ValueError:
            vals = []
        if not vals or (single and len(vals) != 1):
            raise ValueError(
                f"{what} {k}: expected {'one number' if single else 'numbers'} ({form}), got {v!r}"
            )
        out[k] = vals[0] if single else vals
    return out


def main(argv: list[str] | None = None) -> dict:
    from boat_gym.baselines import BASELINES
    from train.common import at_least, check_env_arg, usage_error, user_errors

    ap = argparse.ArgumentParser(
        description="Grid-search a boat_gym baseline controller's gains.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    ap.add_argument(
        "--policy",
        required=True,
        choices=[*BASELINES, "baseline"],
        help="los, ilos, dp, autopilot or baseline (the --env task's)",
    )
    ap.add_argument("--env", default=None, help="env id (default: the baseline's first task)")
    ap.add_argument(
        "--grid", nargs="*", default=None, metavar="KEY=V1,V2",
        help="config fields and their values to try (default: DEFAULT_GRIDS)",
    )  # fmt: skip
    ap.add_argument(
        "--set", nargs="*", default=None, metavar="KEY=V", help="fields held at one value"
    )
    ap.add_argument("--episodes", type=int, default=16, help="episodes per combination")
    ap.add_argument("--seed", type=int, default=20_000, help="episode k is reset with seed + k")
    ap.add_argument("--n-envs", type=int, default=16, help="boats stepped together")
    args = ap.parse_args(argv)
    try:  # every combination's controller is built before the first evaluation
        at_least("--episodes", 1, args.episodes)
        at_least("--seed", 0, args.seed)
        at_least("--n-envs", 1, args.n_envs)
        if args.env is not None:
            check_env_arg(args.env)
        grid = _parse_grid(args.grid) if args.grid else None
        fixed = _parse_grid(args.set, single=True, what="--set")
        env_id, combos = _setup_tune(args.policy, args.env, grid, fixed, args.episodes,
                                     args.seed, args.n_envs)  # fmt: skip
    except user_errors() as exc:
        usage_error(ap, exc)
    return _run_tune(env_id, combos, args.episodes, args.seed, args.n_envs, sys.stdout)


if __name__ == "__main__":
    main()
