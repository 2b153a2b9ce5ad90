"""The native batched form: M worlds of K boats in one World, as a flat
batch of N = M K agents (agent ``i`` is boat ``i % K`` of world ``i // K``).

:class:`MultiBoatVectorEnv` steps every agent of every world in one set of
kernel launches and resets a world (same-step: the returned observations
are already the new episode's) when all its agents are out or the world
reaches ``max_cycles``. An agent that ended before its world did is
*padding* until then (SuperSuit's "black death"): zero observation, zero
reward, its actions ignored, ``alive`` False.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from boat_gym.envs.base import validate_actions
from boat_gym.envs.env import numeric_actions
from boat_gym.multi.core import MultiCore, check_reset_options, make_spec
from boat_gym.multi.env import MAX_CYCLES
from boat_gym.world import check_count, is_int

__all__ = ["MultiBoatVectorEnv"]


class MultiBoatVectorEnv:
    """M worlds of K boats of one task.

    Args:
        task: ``"crossing"`` or ``"race"``.
        num_worlds: M. num_boats: K.
        max_cycles: steps per world episode (default per task).
        config, **kwargs: as for :class:`boat_gym.multi.env.MultiBoatParallelEnv`.
    """

    def __init__(
        self,
        task: str = "crossing",
        num_worlds: int = 1,
        num_boats: int = 4,
        max_cycles: int | None = None,
        config=None,
        **kwargs,
    ) -> None:
        spec = make_spec(task, config, **kwargs)
        self.spec_cfg = spec
        self.core = MultiCore(task, num_worlds, num_boats, spec)
        self.M, self.K, self.num_agents = self.core.M, self.core.K, self.core.B
        self.max_cycles = check_count(
            "max_cycles", max_cycles if max_cycles is not None else MAX_CYCLES[task]
        )
        self.cycles = np.zeros(self.M, dtype=np.int64)
        self._was_reset = False
        n = self.num_agents
        self._action_text = (
            f"Discrete(15) per agent, shape ({n},)"
            if spec.options.action_type == "discrete"
            else f"Box(-1.0, 1.0, (2,), float32) per agent, shape ({n}, 2)"
        )
        self.render_mode = None

    @property
    def obs_dim(self) -> int:
        return self.core.obs_dim

    @property
    def alive(self) -> np.ndarray:
        """``(N,)`` bool, agents in their episode (False: padding)."""
        return self.core.alive.copy()

    def reset(self, seed=None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        """Reset every world (world ``m`` seeded with ``seed + m``, or with
        ``seed[m]`` for a list of per-world seeds, None keeping its generator)."""
        options = check_reset_options(options, self.core.task_name)  # before the seeds are used
        if seed is not None:
            self.core.seed(self._seeds(seed))
        self._was_reset = False  # a reset that fails part way leaves nothing to step
        self.core.reset_worlds(np.arange(self.M), options)
        self._was_reset = True
        self.cycles[:] = 0
        return self.core.observations(), self.core.infos(
            self.core.zero_terms(), np.zeros(self.num_agents, np.int64)
        )

    def _seeds(self, seed) -> list:
        """The per-world seeds of ``reset(seed=...)``: an int >= 0 (world ``m``
        gets ``seed + m``) or a list of ``M`` ints >= 0 or None (checked by
        :meth:`MultiCore.seed`); ValueError naming ``seed`` otherwise."""
        if isinstance(seed, np.ndarray) and seed.ndim == 0:
            seed = seed.item()
        if isinstance(seed, (list, tuple)) or (isinstance(seed, np.ndarray) and seed.ndim == 1):
            if len(seed) != self.M:
                raise ValueError(
                    f"seed must be an int >= 0 or a list of {self.M} ints >= 0 or None "
                    f"(one per world), got {len(seed)} entries: {seed!r}"
                )
            return list(seed)
        if not is_int(seed) or seed < 0:
            raise ValueError(
                f"seed must be None, an int >= 0 or a list of {self.M} ints >= 0 or None "
                f"(one per world), got {seed!r}"
            )
        return [int(seed) + m for m in range(self.M)]

    def step(self, actions):
        """One step of every world with ``(N, 2)`` actions (or ``(N,)`` discrete).

        Returns ``(obs, reward, terminated, truncated, info, final_obs,
        world_reset)``: ``terminated`` / ``truncated`` (N,) mark the agents
        whose episode ended now; ``final_obs`` are the observations before
        any reset; ``world_reset`` (M,) the worlds that were reset (their
        rows of ``obs`` start the next episode); ``info`` is batched and has
        ``alive`` (before the step) and ``padding`` (agents that were
        already out)."""
        if not self._was_reset:
            raise gym.error.ResetNeeded("Cannot call step() before reset(): call reset() first")
        t = self.spec_cfg.options.action_type
        a = validate_actions(numeric_actions(actions, t, self._action_text), t, self.num_agents)
        was_alive = self.core.alive.copy()
        obs, reward, terms, success, done, reason = self.core.step(a)
        self.cycles += 1
        expired = np.repeat(self.cycles >= self.max_cycles, self.K)
        truncated = expired & was_alive & ~done
        info = self.core.infos(terms, reason)
        info["alive"] = was_alive
        info["padding"] = ~was_alive
        final_obs = obs
        world_over = (~self.core.alive.reshape(self.M, self.K)).all(axis=1) | (
            self.cycles >= self.max_cycles
        )
        worlds = np.flatnonzero(world_over)
        if len(worlds):
            self.core.reset_worlds(worlds)
            self.cycles[worlds] = 0
            obs = self.core.observations()
        return (
            obs,
            reward.astype(np.float64),
            done & was_alive,
            truncated,
            info,
            final_obs,
            world_over,
        )

    def close(self) -> None:
        self.core.close()
