"""Stable-Baselines3 adapter: every agent of M worlds of K boats is one
sub-env of an SB3 ``VecEnv`` (parameter-shared PPO: one policy drives them
all).

SB3 sees N = M K sub-envs with same-step autoreset. An agent's episode ends
(``done``, with ``infos[i]["terminal_observation"]`` and, on truncation,
``"TimeLimit.truncated"``) when it terminates or its world is truncated.
Until its world resets, an agent that is out is padding (SuperSuit's black
death): zero observations and rewards, its actions ignored; the padding
ends with ``done`` when the world resets (``infos[i]["padding"]`` is True
on those steps and no ``"episode"`` entry is written for them), so
episode statistics count real episodes only.
"""

from __future__ import annotations

import numpy as np

from boat_gym.envs.sb3 import BatchedVecEnv
from boat_gym.multi.core import ID_PREFIX
from boat_gym.multi.vector import MultiBoatVectorEnv

__all__ = ["MultiSB3VecEnv", "make_multi_sb3_vec_env", "ID_PREFIX"]


class MultiSB3VecEnv(BatchedVecEnv):
    """SB3 ``VecEnv`` over a :class:`MultiBoatVectorEnv`."""

    def __init__(self, venv: MultiBoatVectorEnv) -> None:
        if not isinstance(venv, MultiBoatVectorEnv):
            raise TypeError(f"MultiSB3VecEnv needs a MultiBoatVectorEnv, got {type(venv).__name__}")
        import gymnasium as gym

        self.venv = venv
        self.render_mode = None
        o = venv.spec_cfg.options
        act = (
            gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
            if o.action_type == "continuous"
            else gym.spaces.Discrete(15)
        )
        obs = gym.spaces.Box(-np.inf, np.inf, (venv.obs_dim,), np.float32)
        super().__init__(venv.num_agents, obs, act)
        self._actions = None
        self._seed: int | None = None
        self._ep_return = np.zeros(self.num_envs)
        self._ep_len = np.zeros(self.num_envs, dtype=np.int64)

    def reset(self):
        seed, self._seed = self._seed, None
        obs, _ = self.venv.reset(seed=seed)
        self._ep_return[:] = 0.0
        self._ep_len[:] = 0
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return obs

    def step_async(self, actions) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self):
        obs, reward, term, trunc, info, final_obs, world_reset = self.venv.step(self._actions)
        K = self.venv.K
        reset_rows = np.repeat(world_reset, K)
        padding = info["padding"]
        done = term | trunc | (padding & reset_rows)
        self._ep_return += reward
        self._ep_len += ~padding
        infos = []
        for i in range(self.num_envs):
            d = {
                "is_success": bool(info["is_success"][i]),
                "termination_reason": info["termination_reason"][i],
                "padding": bool(padding[i]),
            }
            if not padding[i]:
                d.update({k: float(v[i]) for k, v in info.items() if k.startswith("reward_")})
            if term[i] or trunc[i]:
                d["terminal_observation"] = final_obs[i]
                d["TimeLimit.truncated"] = bool(trunc[i] and not term[i])
                d["episode"] = {"r": float(self._ep_return[i]), "l": int(self._ep_len[i])}
                self._ep_return[i] = 0.0
                self._ep_len[i] = 0
            elif done[i]:  # padding ends with its world
                d["terminal_observation"] = np.zeros_like(final_obs[i])
                d["TimeLimit.truncated"] = True
            infos.append(d)
        return obs, reward.astype(np.float32), done, infos

    def close(self) -> None:
        self.venv.close()

    def seed(self, seed: int | None = None):
        self._seed = seed
        return [None if seed is None else seed + m for m in range(self.venv.M)]

    def get_images(self):
        return [None] * self.num_envs


def make_multi_sb3_vec_env(
    task: str, n_envs: int, num_boats: int = 4, seed: int | None = None, **kwargs
) -> MultiSB3VecEnv:
    """An SB3 VecEnv of ``n_envs`` agents: ``n_envs / num_boats`` worlds of
    ``num_boats`` boats (``n_envs`` must be a multiple of ``num_boats``).
    ``task`` is a task name or a config id ``"boat_gym/multi/<task>"`` (as
    keyed in ``configs/ppo/multi_*.yaml``)."""
    if task.startswith(ID_PREFIX):
        task = task[len(ID_PREFIX) :]
    n_envs, num_boats = int(n_envs), int(num_boats)
    if num_boats < 1 or n_envs < num_boats or n_envs % num_boats:
        raise ValueError(
            f"n_envs ({n_envs}) must be a positive multiple of num_boats ({num_boats})"
        )
    env = MultiSB3VecEnv(
        MultiBoatVectorEnv(task, num_worlds=n_envs // num_boats, num_boats=num_boats, **kwargs)
    )
    if seed is not None:
        env.seed(seed)
    return env
