"""How a Waypoint policy drives: stern-first running, throttle astern, yaw and drift.

Runs the seeded evaluation episodes of ``train/evaluate.py`` (episode k
reset with seed + k, the model's ``config.yaml`` ``env_kwargs`` with
``--env-kwargs`` merged over them, a baseline built with the env's control
step) of a trained model or a baseline, one boat at a time in the single
env, deterministic actions, and prints one JSON object:

- ``episodes_stern_first`` / ``episodes_stern_first_over_20pct``: episodes
  with any step (more than a fifth of their steps) running stern-first:
  speed over ground above 2 m/s with the track more than 120 deg off the bow;
- ``stern_first_share``: such steps over all steps;
- ``astern_share``: steps whose commanded throttle is negative;
- ``yaw_rate_mean`` (rad/s, |r|) and ``drift_mean_deg`` (the angle between
  bow and track over the steps faster than 1 m/s; null when no step is);
- ``success_rate`` and ``episode_time_mean_s``;
- ``env_id``, ``env_kwargs`` and ``control_dt`` of the episodes.

    python benchmarks/policy_behaviour.py --model models/waypoint_v1
    python benchmarks/policy_behaviour.py --policy baseline --env boat_gym/Waypoint-v1
    python benchmarks/policy_behaviour.py --model models/waypoint --env-kwargs sea_state:0

Single-boat tasks only; the arguments are refused as ``train/evaluate.py``
refuses them (a usage error, exit status 2).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402


def _finite(x):
    """``x`` as a float, None where it is not finite (JSON has no NaN)."""
    x = float(x)
    return x if math.isfinite(x) else None


def behaviour(
    act, env_id: str, episodes: int, seed: int, reset=None, env_kwargs=None, env=None
) -> dict:
    """The figures of the module doc over ``episodes`` episodes of ``env_id``
    (episode k reset with ``seed + k``).

    Args:
        act: ``act(obs) -> [throttle, rudder]`` for one observation.
        reset: called after each reset (a baseline's memory), or None.
        env_kwargs: the env's keywords (``gymnasium.make``'s).
        env: an env made already (``env_id`` and ``env_kwargs`` describe it;
            the caller closes it), else one is made and closed here.

    Raises:
        ValueError: ``episodes`` below 1 or ``seed`` below 0 (named).
    """
    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym.envs.base import euler_from_quat
    from boat_gym.envs.path_follow import wrap_angle
    from train.common import at_least

    at_least("episodes", 1, episodes)
    at_least("seed", 0, seed)
    env_kwargs = dict(env_kwargs or {})
    own = env is None
    if own:
        env = gym.make(env_id, **env_kwargs)
    try:
        dt = float(env.unwrapped.spec_cfg.physics.control_dt)
        stern, astern, yaw, drift, succ, steps = [], [], [], [], [], []
        for k in range(int(episodes)):
            obs, info = env.reset(seed=int(seed) + k)
            if reset is not None:
                reset()
            n = back = ast = 0
            while True:
                a = np.asarray(act(obs)).ravel()
                obs, _, term, trunc, info = env.step(a)
                n += 1
                ast += a[0] < 0
                v = info["velocity"][:2]
                u = float(np.linalg.norm(v))
                psi = float(euler_from_quat(info["orientation"])[2])
                off = abs(float(wrap_angle(math.atan2(v[1], v[0]) - psi)))
                back += u > 2.0 and off > math.radians(120)
                yaw.append(abs(float(info["angular_velocity"][2])))
                if u > 1.0:
                    drift.append(off)
                if term or trunc:
                    break
            stern.append(back / n)
            astern.append(ast / n)
            succ.append(bool(info["is_success"]))
            steps.append(n)
    finally:
        if own:
            env.close()
    stern_a = np.array(stern)
    w = np.array(steps, dtype=float)
    return {
        "env_id": env_id,
        "env_kwargs": env_kwargs,
        "control_dt": dt,
        "episodes": int(episodes),
        "seed": int(seed),
        "episodes_stern_first": int((stern_a > 0).sum()),
        "episodes_stern_first_over_20pct": int((stern_a > 0.2).sum()),
        "stern_first_share": _finite(np.sum(stern_a * w) / w.sum()),
        "astern_share": _finite(np.sum(np.array(astern) * w) / w.sum()),
        "yaw_rate_mean": _finite(np.mean(yaw)),
        "drift_mean_deg": _finite(math.degrees(float(np.mean(drift)))) if drift else None,
        "success_rate": _finite(np.mean(succ)),
        "episode_time_mean_s": _finite(np.mean(steps) * dt),
    }


def build_parser() -> argparse.ArgumentParser:
    """The command line of :func:`main`."""
    from train.common import add_env_kwargs_argument, add_policy_argument
    from train.evaluate import EVAL_SEED, POLICIES

    ap = argparse.ArgumentParser(
        prog="policy_behaviour.py",
        description=__doc__.splitlines()[0],
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    ap.add_argument(
        "--model",
        default=None,
        help="a trained model folder (train/ppo.py's) or .zip (required with --policy model)",
    )
    add_policy_argument(ap, POLICIES)
    ap.add_argument(
        "--env",
        default=None,
        help="single-boat env id (default: the model's config.yaml, Waypoint-v0 without one; "
        "a baseline's first task; Waypoint-v0 for 'baseline')",
    )
    add_env_kwargs_argument(ap, "as train/evaluate.py's --env-kwargs")
    ap.add_argument("--episodes", type=int, default=100, help="number of episodes")
    ap.add_argument("--seed", type=int, default=EVAL_SEED, help="episode k is reset with seed + k")
    return ap


def _setup(args) -> tuple:
    """``(act, reset, env_id, env_kwargs, env, name)`` of the arguments, the
    policy loaded and the env made; raises what refuses them (ValueError,
    FileNotFoundError, gymnasium's errors), the env closed then."""
    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym import baselines
    from train.common import (
        DEFAULT_ENV_ID,
        at_least,
        check_actor_spaces,
        check_env_arg,
        check_env_id,
        load_policy,
        model_arg,
        parse_overrides,
        set_torch_threads,
    )

    at_least("--episodes", 1, args.episodes)
    at_least("--seed", 0, args.seed)
    if args.env is not None:
        _refuse_multi(args.env, "--env")
        check_env_arg(args.env)
    overrides = parse_overrides(args.env_kwargs, "--env-kwargs")
    pol = None
    if args.policy == "model":
        if args.model is None:
            raise ValueError("--model is required with --policy model (a model folder or .zip)")
        model_arg(args.model)
        set_torch_threads(1)
        pol = load_policy(args.model, env_id=args.env)
        check_env_id(pol.env_id, args.env, args.model)
        env_id = args.env or pol.env_id or DEFAULT_ENV_ID
        _refuse_multi(env_id, f"--model {args.model}")
        env_kwargs = {**pol.env_kwargs, **overrides}
        name = str(args.model)
    else:
        env_id = args.env or (
            DEFAULT_ENV_ID
            if args.policy == "baseline"
            else baselines.BASELINES[args.policy].env_ids[0]
        )
        env_kwargs = dict(overrides)
        name = args.policy
    env = gym.make(env_id, **env_kwargs)
    try:
        if pol is not None:
            check_actor_spaces(pol, env_id, env.observation_space, env.action_space)

            def act(o):
                return pol.act(o[None])[0]

            reset = None
        else:
            dt = float(env.unwrapped.spec_cfg.physics.control_dt)
            ctrl = baselines.make_baseline(args.policy, env_id, dt=dt)
            check_actor_spaces(ctrl, env_id, env.observation_space, env.action_space)
            act, reset = ctrl.act, getattr(ctrl, "reset", None)
    except BaseException:
        env.close()
        raise
    return act, reset, env_id, env_kwargs, env, name


def _refuse_multi(env_id: str, what: str) -> None:
    from train.common import is_multi

    if is_multi(env_id):
        raise ValueError(
            f"{what}: {env_id!r} is a multi-boat task; this script measures single-boat "
            "policies: evaluate it with python -m boat_gym.multi.evaluate --model <run>"
        )


def main(argv=None) -> dict:
    from train.common import usage_error, user_errors

    ap = build_parser()
    args = ap.parse_args(argv)
    try:  # the arguments, the policy and the env are checked before the first episode
        act, reset, env_id, env_kwargs, env, name = _setup(args)
    except user_errors() as exc:
        usage_error(ap, exc)
    try:
        res = behaviour(act, env_id, args.episodes, args.seed, reset, env_kwargs, env=env)
    finally:
        env.close()
    res["policy"] = name
    print(json.dumps(res, indent=1, allow_nan=False))
    return res


if __name__ == "__main__":
    main()
