"""Sampling and training throughput of RLlib PPO beside the SB3 pipeline; prints JSON.

    PYTHONPATH=. python benchmarks/bench_rllib.py                  # Waypoint-v0, 32 boats per EnvRunner
    PYTHONPATH=. python benchmarks/bench_rllib.py --boats 16 --runners 0 1 2 --quick

Boat-steps per second (env steps x boats) of, on one env id with N boats:

* ``native_random``: the native vector env alone (random actions, no policy);
* ``sb3_sampling``: the SB3 pipeline's rollout loop (``PPO.policy.predict`` +
  the VecEnv of train/ppo.py, :func:`boat_gym.envs.sb3.make_sb3_vec_env`);
  ``sb3_train``: ``PPO.learn`` of whole rollouts (sampling and updates, the
  configs/ppo settings: ``n_steps`` 64, 10 epochs, minibatches of 512);
* per ``--runners`` R: ``rllib_sampling`` (R = 0: the driver's EnvRunner;
  R >= 1: R remote EnvRunners sampling at once, each a World of N boats),
  ``rllib_train`` (``Algorithm.train()`` iterations of 2048 x R' steps,
  R' = max(R, 1); the configs/rllib settings).

Medians over ``--repeats`` after a warm-up. A local Ray is started with
``--num-cpus`` (default: all cores). The figures depend on what else the
machine runs: compare them within one invocation.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))


def _median_rate(fn, steps: int, repeats: int) -> float:
    fn()  # warm-up (kernel compilation)
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        rates.append(steps / (time.perf_counter() - t))
    return round(statistics.median(rates), 1)


def native_random(env_id: str, boats: int, steps: int, repeats: int, kwargs: dict) -> float:
    import gymnasium as gym

    env = gym.make_vec(env_id, num_envs=boats, vectorization_mode="vector_entry_point", **kwargs)
    env.reset(seed=0)
    rng = np.random.default_rng(0)

    def run():
        for _ in range(steps):
            env.step(rng.uniform(-1, 1, (boats, 2)))

    try:
        return _median_rate(run, steps * boats, repeats)
    finally:
        env.close()


def sb3(env_id: str, boats: int, steps: int, repeats: int, kwargs: dict) -> dict:
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from boat_gym.envs.sb3 import make_sb3_vec_env

    env = VecNormalize(make_sb3_vec_env(env_id, boats, seed=0, **kwargs))
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=512, n_epochs=10, device="cpu",
                policy_kwargs={"net_arch": [64, 64]}, verbose=0, seed=0)  # fmt: skip
    obs = env.reset()
    state = {"obs": obs}

    def sample():
        for _ in range(steps):
            a, _ = model.policy.predict(state["obs"], deterministic=False)
            state["obs"], _, _, _ = env.step(a)

    rollout = 64 * boats

    def learn():
        model.learn(total_timesteps=2 * rollout, reset_num_timesteps=False)

    try:
        return {
            "sb3_sampling": _median_rate(sample, steps * boats, repeats),
            "sb3_train": _median_rate(learn, 2 * rollout, repeats),
        }
    finally:
        env.close()


def rllib(env_id: str, boats: int, runners: int, steps: int, repeats: int, kwargs: dict) -> dict:
    import boat_gym.rllib as br
    from train.rllib_ppo import build_config, load_rllib_config

    cfg_file = Path(__file__).resolve().parent.parent / "configs" / "rllib" / "waypoint.yaml"
    _, hp = load_rllib_config(cfg_file, overrides={
        "num_env_runners": runners, "num_envs_per_env_runner": boats, "env_kwargs": kwargs,
        "train_batch_size": 2048 * max(runners, 1), "n_timesteps": 1e9,
    })  # fmt: skip
    algo = build_config(env_id, hp).build_algo()
    try:
        group = algo.env_runner_group
        if runners == 0:
            worlds = [br.vector_world(algo.env_runner.env).num_boats]

            def sample():
                algo.env_runner.sample(num_timesteps=steps * boats, random_actions=False)

        else:
            worlds = group.foreach_env_runner(
                lambda er: br.vector_world(er.env).num_boats, local_env_runner=False
            )

            def sample():
                group.foreach_env_runner(
                    lambda er: len(er.sample(num_timesteps=steps * boats)),
                    local_env_runner=False,
                )

        total = steps * boats * max(runners, 1)
        batch = hp["train_batch_size"]
        return {
            "boats_per_env_runner_world": [int(w) for w in worlds],
            "rllib_sampling": _median_rate(sample, total, repeats),
            "rllib_train": _median_rate(algo.train, batch, repeats),
        }
    finally:
        algo.stop()


#: --steps and --repeats: the defaults, and --quick's defaults
DEFAULTS = {"steps": 64, "repeats": 3}
QUICK = {"steps": 16, "repeats": 1}


def _json_object(text: str) -> dict:
    """An argparse type: a JSON object (the env's keywords)."""
    try:
        value = json.loads(text)
    except json.JSONDecodeError as exc:
        raise argparse.ArgumentTypeError(f"expected a JSON object, got {text!r} ({exc})") from None
    if not isinstance(value, dict):
        raise argparse.ArgumentTypeError(f"expected a JSON object, got {text!r}")
    return value


def parse_args(argv=None) -> argparse.Namespace:
    """The command line, with ``--quick``'s defaults filled in where no value was given."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from _common import COUNT, int_at_least

    from boat_gym.registration import ENV_IDS

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--env", default="boat_gym/Waypoint-v0", choices=ENV_IDS, metavar="ID",
                    help=f"env id ({', '.join(ENV_IDS)})")  # fmt: skip
    ap.add_argument(
        "--boats", type=COUNT, default=32, help="N: boats per EnvRunner / in the VecEnv"
    )
    ap.add_argument("--runners", type=int_at_least(0), nargs="+", default=[0, 1, 2],
                    help="EnvRunner counts (0: sampling in the driver)")  # fmt: skip
    ap.add_argument("--steps", type=COUNT, default=None,
                    help=f"env steps per timed repetition (default {DEFAULTS['steps']}; "
                         f"--quick {QUICK['steps']})")  # fmt: skip
    ap.add_argument(
        "--repeats",
        type=COUNT,
        default=None,
        help=f"default {DEFAULTS['repeats']}; --quick {QUICK['repeats']}",
    )
    ap.add_argument("--num-cpus", type=COUNT, default=None, help="CPUs of the local Ray")
    ap.add_argument("--quick", action="store_true",
                    help="smaller defaults for --steps and --repeats; a value given explicitly "
                         "is kept")  # fmt: skip
    ap.add_argument("--env-kwargs", type=_json_object, default={},
                    help="env keywords as a JSON object")  # fmt: skip
    args = ap.parse_args(argv)
    for key, default in DEFAULTS.items():
        if getattr(args, key) is None:
            setattr(args, key, QUICK[key] if args.quick else default)
    return args


def main(argv=None) -> dict:
    args = parse_args(argv)
    kwargs = args.env_kwargs
    try:
        import ray
    except ImportError:
        sys.exit(
            "bench_rllib.py needs Ray RLlib (not a boat_gym dependency): pip install 'ray[rllib]'"
        )
    import torch

    import boat_gym  # noqa: F401
    from train.rllib_ppo import init_ray

    torch.set_num_threads(1)
    init_ray(num_cpus=args.num_cpus)
    out = {
        "benchmark": "bench_rllib",
        "env_id": args.env,
        "boats": args.boats,
        "steps": args.steps,
        "repeats": args.repeats,
        "unit": "boat-steps/s",
        "native_random": native_random(args.env, args.boats, args.steps, args.repeats, kwargs),
        **sb3(args.env, args.boats, args.steps, args.repeats, kwargs),
        "rllib": {},
    }
    for r in args.runners:
        out["rllib"][f"env_runners_{r}"] = rllib(args.env, args.boats, r, args.steps,
                                                 args.repeats, kwargs)  # fmt: skip
    out["machine"] = {
        "platform": platform.platform(),
        "cpus": os.cpu_count(),
        "load_avg_1min": round(os.getloadavg()[0], 2),
        "ray": ray.__version__,
        "torch_threads": 1,
    }
    print(json.dumps(out, indent=2))
    ray.shutdown()
    return out


if __name__ == "__main__":
    main()
