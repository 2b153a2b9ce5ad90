"""Stable-Baselines3 adapter: the native vector env as an SB3 ``VecEnv``.

SB3 expects same-step autoreset (the returned observation of an ended
sub-env is already the first of its next episode; the last one is in
``infos[i]["terminal_observation"]``) and ``infos[i]["TimeLimit.truncated"]``
on truncation. :class:`SB3VecEnv` gives exactly that over
:meth:`boat_gym.envs.vector.BoatVectorEnv.step_same_step`, so PPO consumes N
boats stepped in one set of kernel launches.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from boat_gym.envs.vector import BoatVectorEnv

__all__ = ["SB3VecEnv", "make_sb3_vec_env"]


class BatchedVecEnv(VecEnv):
    """An SB3 ``VecEnv`` over one batched boat_gym env ``self.venv``: every
    sub-env shares its attributes and methods (one object steps them all)."""

    def get_attr(self, attr_name: str, indices=None):
        return [getattr(self.venv, attr_name)] * len(self._get_indices(indices))

    def set_attr(self, attr_name: str, value, indices=None) -> None:
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs):
        fn = getattr(self.venv, method_name)
        return [fn(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False] * len(self._get_indices(indices))


class SB3VecEnv(BatchedVecEnv):
    """SB3 ``VecEnv`` over a :class:`BoatVectorEnv`."""

    def __init__(self, venv: BoatVectorEnv) -> None:
        venv = venv.unwrapped if hasattr(venv, "unwrapped") else venv
        if not isinstance(venv, BoatVectorEnv):
            raise TypeError(f"SB3VecEnv needs a boat_gym BoatVectorEnv, got {type(venv).__name__}")
        self.venv = venv
        self.render_mode = venv.render_mode
        super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)
        self._actions = None
        self._seeds: list | None = None
        self._ep_return = np.zeros(self.num_envs)
        self._ep_len = np.zeros(self.num_envs, dtype=np.int64)

    # -------------------------------------------------------------- VecEnv API
    def reset(self):
        seed = self._seeds
        self._seeds = None
        obs, _ = self.venv.reset(seed=seed)
        self._ep_return[:] = 0.0
        self._ep_len[:] = 0
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return obs

    def step_async(self, actions) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self):
        obs, reward, terminated, truncated, info, final_obs = self.venv.step_same_step(
            self._actions
        )
        done = terminated | truncated
        self._ep_return += reward
        self._ep_len += 1
        infos = []
        for i in range(self.num_envs):
            d = {
                "is_success": bool(info["is_success"][i]),
                "termination_reason": info["termination_reason"][i],
            }
            d.update({k: float(v[i]) for k, v in info.items() if k.startswith("reward_")})
            if done[i]:
                d["terminal_observation"] = (
                    {k: v[i] for k, v in final_obs.items()}
                    if isinstance(final_obs, dict)
                    else final_obs[i]
                )
                d["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
                d["episode"] = {"r": float(self._ep_return[i]), "l": int(self._ep_len[i])}
                self._ep_return[i] = 0.0
                self._ep_len[i] = 0
            infos.append(d)
        return obs, reward.astype(np.float32), done, infos

    def close(self) -> None:
        self.venv.close()

    def seed(self, seed: int | None = None):
        self._seeds = seed
        return [None if seed is None else seed + i for i in range(self.num_envs)]

    def get_images(self):
        frames = self.venv.render()
        return list(frames) if frames is not None else [None] * self.num_envs


def make_sb3_vec_env(env_id: str, num_envs: int, seed: int | None = None, **kwargs) -> SB3VecEnv:
    """An :class:`SB3VecEnv` of ``num_envs`` boats of ``env_id``."""
    venv = gym.make_vec(
        env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", **kwargs
    )
    env = SB3VecEnv(venv)
    if seed is not None:
        env.seed(seed)
    return env
