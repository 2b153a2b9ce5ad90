"""Several boats on one sea: multi-agent boat_gym (PettingZoo).

    from boat_gym import multi
    env = multi.parallel_env("crossing", num_boats=4)   # PettingZoo ParallelEnv
    aec = multi.env("race", num_boats=3)                 # the AEC form

All boats of an env share one :class:`boat_gym.world.World` (one ocean, one
pool of wake particles, one set of kernel launches per step). Batched
training: :class:`boat_gym.multi.vector.MultiBoatVectorEnv` (M worlds of K
boats) and :class:`boat_gym.multi.sb3.MultiSB3VecEnv` (each agent a sub-env
of a Stable-Baselines3 VecEnv, parameters shared).
"""

from __future__ import annotations

from boat_gym.multi.env import MultiBoatParallelEnv

__all__ = ["parallel_env", "env", "raw_env", "MultiBoatParallelEnv", "TASK_NAMES"]

TASK_NAMES = ("crossing", "race")


def parallel_env(task: str = "crossing", num_boats: int = 4, **kwargs) -> MultiBoatParallelEnv:
    """A :class:`MultiBoatParallelEnv` of ``num_boats`` boats on ``task``."""
    return MultiBoatParallelEnv(task, num_boats, **kwargs)


raw_env = parallel_env


def env(task: str = "crossing", num_boats: int = 4, **kwargs):
    """The AEC form (as ``pettingzoo.utils.conversions.parallel_to_aec``
    makes it: :class:`boat_gym.multi.env.MultiBoatAECEnv` under PettingZoo's
    ``OrderEnforcingWrapper``); each agent's action is checked at its own step."""
    from pettingzoo.utils.wrappers import OrderEnforcingWrapper

    from boat_gym.multi.env import MultiBoatAECEnv

    return OrderEnforcingWrapper(MultiBoatAECEnv(parallel_env(task, num_boats, **kwargs)))
