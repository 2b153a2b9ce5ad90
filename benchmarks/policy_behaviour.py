"""How a Waypoint policy drives: stern-first running, throttle astern, yaw and drift.

Runs the seeded evaluation episodes (episode k reset with seed + k, as
``train/evaluate.py``) of a trained model or a baseline in the single env,
deterministic actions, and prints one JSON object:

- ``episodes_stern_first`` / ``episodes_stern_first_over_20pct``: episodes
  with any step (more than a fifth of their steps) running stern-first:
  speed over ground above 2 m/s with the track more than 120 deg off the bow;
- ``stern_first_share``: such steps over all steps;
- ``astern_share``: steps whose commanded throttle is negative;
- ``yaw_rate_mean`` (rad/s, |r|) and ``drift_mean_deg`` (the angle between
  bow and track over the steps faster than 1 m/s);
- ``success_rate`` and ``episode_time_mean_s``.

    python benchmarks/policy_behaviour.py --model models/waypoint_v1
    python benchmarks/policy_behaviour.py --policy baseline --env boat_gym/Waypoint-v1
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


def behaviour(act, env_id: str, episodes: int, seed: int, reset=None) -> dict:
    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym.envs.base import euler_from_quat
    from boat_gym.envs.path_follow import wrap_angle

    env = gym.make(env_id)
    dt = env.unwrapped.spec_cfg.physics.control_dt
    stern, astern, yaw, drift, succ, steps = [], [], [], [], [], []
    for k in range(episodes):
        obs, info = env.reset(seed=seed + k)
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
    env.close()
    stern_a = np.array(stern)
    w = np.array(steps, dtype=float)
    return {
        "env_id": env_id,
        "episodes": episodes,
        "seed": seed,
        "episodes_stern_first": int((stern_a > 0).sum()),
        "episodes_stern_first_over_20pct": int((stern_a > 0.2).sum()),
        "stern_first_share": float(np.sum(stern_a * w) / w.sum()),
        "astern_share": float(np.sum(np.array(astern) * w) / w.sum()),
        "yaw_rate_mean": float(np.mean(yaw)),
        "drift_mean_deg": math.degrees(float(np.mean(drift))) if drift else float("nan"),
        "success_rate": float(np.mean(succ)),
        "episode_time_mean_s": float(np.mean(steps) * dt),
    }


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(
        description=__doc__.splitlines()[0],
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    ap.add_argument("--model", default=None, help="a trained model folder (train/ppo.py's)")
    ap.add_argument(
        "--policy", default="model", help="'model' (--model) or a boat_gym.baselines name"
    )
    ap.add_argument("--env", default=None, help="env id (default: the model's)")
    ap.add_argument("--episodes", type=int, default=100, help="number of episodes")
    ap.add_argument("--seed", type=int, default=10_000, help="episode k is reset with seed + k")
    args = ap.parse_args(argv)
    reset = None
    if args.policy == "model":
        if args.model is None:
            ap.error("--model is required with --policy model")
        from train.common import load_policy

        pol = load_policy(args.model, env_id=args.env)
        env_id = args.env or pol.env_id

        def act(o):
            return pol.act(o[None])[0]

    else:
        from boat_gym.baselines import make_baseline

        if args.env is None:
            ap.error("--env is required with a baseline")
        env_id = args.env
        ctrl = make_baseline(args.policy, env_id)
        act = ctrl if callable(ctrl) else ctrl.act
        reset = getattr(ctrl, "reset", None)
    res = behaviour(act, env_id, args.episodes, args.seed, reset)
    res["policy"] = args.model if args.policy == "model" else args.policy
    print(json.dumps(res, indent=1))
    return res


if __name__ == "__main__":
    main()
