"""Carry a trained PPO policy over to an id whose observation appends entries.

    python train/extend_observation.py --model models/station_keeping_v2 \\
        --env boat_gym/StationKeeping-v4 --output runs/sk4_start

The first layer of each of the policy's networks (actor and critic) gets a
zero weight for every appended entry, and the observation normalisation
(``vecnormalize.pkl``) a mean of 0 and a variance of ``--variance`` for them
(its count stays the old one's). The new model acts as the old one did, its
value estimates are the old ones, whatever the new entries read, until
training gives them weight: ``train/ppo.py --config <the new id's config>
--resume <output>/model.zip``. Adam's moments start afresh (the optimiser
state is rebuilt for the widened layers); the step count carries over.

The old observation must be a prefix of the new one (same entries, same
order, the new ones at the end): the script checks the two tasks'
``obs_names`` when both ids are boat_gym task envs.
"""

from __future__ import annotations

import argparse
import pickle
import sys
from pathlib import Path

import numpy as np

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from train.common import model_files, read_env_entry  # noqa: E402

__all__ = ["extend_observation", "main"]


def _widen_first_layers(policy, old_dim: int, new_dim: int) -> int:
    """Zero-weight input columns for the appended entries in every Linear layer
    that reads the observation; returns how many layers were widened."""
    import torch
    from torch import nn

    widened = 0
    for extractor in (policy.mlp_extractor.policy_net, policy.mlp_extractor.value_net):
        for i, layer in enumerate(extractor):
            if isinstance(layer, nn.Linear):
                if layer.in_features != old_dim:
                    raise ValueError(
                        f"the first layer reads {layer.in_features} inputs, not the old "
                        f"observation's {old_dim}: only MlpPolicy networks on a flat "
                        "observation are supported"
                    )
                new = nn.Linear(new_dim, layer.out_features, bias=layer.bias is not None)
                with torch.no_grad():
                    new.weight.zero_()
                    new.weight[:, :old_dim] = layer.weight
                    if layer.bias is not None:
                        new.bias.copy_(layer.bias)
                extractor[i] = new
                widened += 1
                break
    return widened


def _check_prefix(old_env: str | None, new_env: str) -> None:
    from boat_gym.baselines.core import task_class

    try:
        old_names = task_class(old_env).obs_names if old_env else None
        new_names = task_class(new_env).obs_names
    except ValueError:
        return  # not boat_gym task envs: only the sizes are checked
    if old_names is not None and tuple(new_names[: len(old_names)]) != tuple(old_names):
        raise ValueError(
            f"{new_env}'s observation does not begin with {old_env}'s: "
            f"{list(new_names)} against {list(old_names)}"
        )


def extend_observation(
    model: str | Path, env_id: str, output: str | Path, variance: float = 1.0
) -> dict:
    """Write ``output``/model.zip (and vecnormalize.pkl) for ``env_id``; returns
    a summary (the old and new sizes, the step count)."""
    import gymnasium as gym
    from stable_baselines3 import PPO

    import boat_gym  # noqa: F401  (registers the ids)

    if not (isinstance(variance, (int, float)) and 0.0 < variance < 1e12):
        raise ValueError(f"variance must be in (0, 1e12), got {variance!r}")
    files = model_files(model)
    old_env = None
    if files.config is not None:
        old_env, _ = read_env_entry(files.config)
    ppo = PPO.load(files.model, device="cpu")
    old_space = ppo.observation_space
    env = gym.make(env_id)
    new_space = env.observation_space
    env.close()
    if not isinstance(old_space, gym.spaces.Box) or not isinstance(new_space, gym.spaces.Box):
        raise ValueError("only flat (Box) observations can be extended")
    old_dim, new_dim = int(old_space.shape[0]), int(new_space.shape[0])
    if len(old_space.shape) != 1 or len(new_space.shape) != 1 or new_dim <= old_dim:
        raise ValueError(
            f"{env_id}'s observation {new_space.shape} must append entries to the "
            f"model's {old_space.shape}"
        )
    _check_prefix(old_env, env_id)

    policy = ppo.policy
    widened = _widen_first_layers(policy, old_dim, new_dim)
    if widened != 2:
        raise ValueError(f"expected an actor and a critic network, widened {widened} layers")
    ppo.observation_space = new_space
    policy.observation_space = new_space
    policy.features_extractor._observation_space = new_space
    policy.features_extractor._features_dim = new_dim
    policy.features_dim = new_dim
    policy.optimizer = policy.optimizer_class(
        policy.parameters(), lr=ppo.lr_schedule(1.0), **policy.optimizer_kwargs
    )
    out = Path(output)
    out.mkdir(parents=True, exist_ok=True)
    ppo.save(out / "model.zip")

    if files.vecnormalize is not None:
        with open(files.vecnormalize, "rb") as f:
            norm = pickle.load(f)
        rms = norm.obs_rms
        if rms.mean.shape != (old_dim,):
            raise ValueError(
                f"the normalisation holds {rms.mean.shape} statistics, not ({old_dim},)"
            )
        rms.mean = np.concatenate([rms.mean, np.zeros(new_dim - old_dim)])
        rms.var = np.concatenate([rms.var, np.full(new_dim - old_dim, float(variance))])
        norm.observation_space = new_space
        # an unpickled VecNormalize has no env; its pickled state is this
        # dict, without the env and what depends on it
        state = {
            k: v
            for k, v in norm.__dict__.items()
            if k not in ("venv", "class_attributes", "returns")
        }
        fresh = type(norm).__new__(type(norm))
        fresh.__dict__.update(state)
        fresh.venv = None
        fresh.class_attributes = {}
        fresh.returns = np.zeros(1)
        with open(out / "vecnormalize.pkl", "wb") as f:
            pickle.dump(fresh, f)
    return {
        "model": str(files.model),
        "from_env": old_env,
        "env": env_id,
        "old_dim": old_dim,
        "new_dim": new_dim,
        "num_timesteps": int(ppo.num_timesteps),
        "output": str(out),
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument(
        "--model", required=True, help="model folder or .zip (with its vecnormalize.pkl)"
    )
    p.add_argument("--env", required=True, help="the id whose observation appends entries")
    p.add_argument("--output", required=True, help="folder for model.zip and vecnormalize.pkl")
    p.add_argument(
        "--variance",
        type=float,
        default=1.0,
        help="normalisation variance of the appended entries, in their unit squared (default 1)",
    )
    args = p.parse_args(argv)
    summary = extend_observation(args.model, args.env, args.output, args.variance)
    print(
        f"{summary['env']}: {summary['old_dim']} -> {summary['new_dim']} observation entries, "
        f"{summary['num_timesteps']} steps, written to {summary['output']}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
