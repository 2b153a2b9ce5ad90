"""The native batched vector env: N boats stepped in the same kernel launches.

``gymnasium.make_vec("boat_gym/Waypoint-v0", num_envs=N,
vectorization_mode="vector_entry_point")`` builds a :class:`BoatVectorEnv`:
one :class:`boat_gym.world.World` of N boats (no Python loop over sub-envs in
the physics), Gymnasium 1.x next-step autoreset, per-sub-env seeds, and
independent water per sub-env (one ocean world and one wake world per boat),
or one ocean shared by every sub-env with ``shared_water=True`` (each sub-env
still has its own wake and clock: its boat never meets another's wake).

Sub-env ``i`` seeded with ``seed + i`` reproduces a single env seeded with
``seed + i`` (same initial state, same sea, same rollout under the same
actions) within float tolerance.

Each task's vector env is a subclass naming its task, kept in the task's
module next to the single env (``boat_gym.envs.waypoint.WaypointVectorEnv``,
...), as Gymnasium keeps ``CartPoleVectorEnv`` in ``cartpole.py``.
"""

from __future__ import annotations

from collections.abc import Mapping

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from boat_gym.envs.actions import validate_actions
from boat_gym.envs.core import NO_COPY_MESSAGE, BoatCore
from boat_gym.envs.env import _warn_no_render_mode, numeric_actions
from boat_gym.envs.randomize import sea_randomized
from boat_gym.envs.spec import resolve_config
from boat_gym.world import check_count, check_flag, is_int

__all__ = ["BoatVectorEnv", "make_vector"]


class BoatVectorEnv(VectorEnv):
    """N boats of one task in one batched world.

    Args:
        num_envs: N.
        render_mode: ``"rgb_array"`` (``render()`` returns a tuple of N frames).
        max_episode_steps: truncation length (given by ``make_vec`` from the
            registered id).
        shared_water: one ocean for every sub-env (its waves drawn once and
            never re-drawn at a reset; each sub-env keeps its own wake and
            clock, so sub-envs stay independent).
        config, **kwargs: as for the single env.
    """

    metadata = {
        "render_modes": ["rgb_array"],
        "render_fps": 10,
        "autoreset_mode": AutoresetMode.NEXT_STEP,
    }
    task_cls: type = None

    def __init__(
        self,
        num_envs: int = 1,
        render_mode: str | None = None,
        max_episode_steps: int | None = None,
        shared_water: bool = False,
        config=None,
        **kwargs,
    ) -> None:
        num_envs = check_count("num_envs", num_envs)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}"
            )
        if max_episode_steps is not None:
            max_episode_steps = check_count("max_episode_steps", max_episode_steps)
        shared_water = check_flag("shared_water", shared_water)
        self.num_envs = num_envs
        self.render_mode = render_mode
        self.max_episode_steps = max_episode_steps
        spec = resolve_config(self.task_cls.config_cls, config, **kwargs)
        self.spec_cfg = spec
        drawn = sea_randomized(spec.randomization) if shared_water else []
        if drawn:
            raise ValueError(
                f"randomization {drawn[0]} re-draws each sub-env's sea at every reset, but "
                "with shared_water=True every sub-env floats on one ocean that is never "
                "re-drawn: drop the range or shared_water"
            )
        self.core = BoatCore(self.task_cls, self.num_envs, spec, shared_water=shared_water)
        self.task = self.core.task
        self.metadata = dict(self.metadata, render_fps=round(1.0 / spec.physics.control_dt))
        self.single_action_space = self.core.action_space
        self.single_observation_space = self.core.observation_space
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self._rngs = [seeding.np_random(None)[0] for _ in range(self.num_envs)]
        self._elapsed = np.zeros(self.num_envs, dtype=np.int64)
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._was_reset = np.zeros(self.num_envs, dtype=bool)

    @property
    def world(self):
        """The batched world of the N boats (built at the first reset)."""
        return self.core.world

    def __getstate__(self):
        raise TypeError(NO_COPY_MESSAGE)

    # ------------------------------------------------------------------ seeding
    def _seed(self, seed) -> None:
        """One generator per sub-env from an int (sub-env ``i`` gets ``seed +
        i``) or ``num_envs`` ints or None (None keeps that sub-env's); NumPy
        ints and 1-D int arrays become the Python ints Gymnasium's seeding takes."""
        if seed is None:
            return
        if isinstance(seed, np.ndarray) and seed.ndim == 0:
            seed = seed.item()
        if isinstance(seed, (bool, np.bool_)):
            raise ValueError(f"seed must be an int or a list of {self.num_envs} ints, got {seed!r}")
        if is_int(seed):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            try:
                seeds = list(seed)
            except TypeError:
                seeds = None
            if seeds is None or (isinstance(seed, np.ndarray) and seed.ndim != 1):
                raise ValueError(
                    f"seed must be an int or a list of {self.num_envs} ints, got {seed!r}"
                )
            if any(s is not None and not is_int(s) for s in seeds):
                raise ValueError(
                    f"seed must be an int or a list of {self.num_envs} ints (or None), got {seed!r}"
                )
            seeds = [None if s is None else int(s) for s in seeds]
        if len(seeds) != self.num_envs:
            raise ValueError(f"seed must be an int or a list of {self.num_envs} ints, got {seed!r}")
        self._rngs = [
            seeding.np_random(s)[0] if s is not None else self._rngs[i] for i, s in enumerate(seeds)
        ]

    @property
    def np_random_generators(self) -> list[np.random.Generator]:
        """Each sub-env's random generator."""
        return self._rngs

    # ------------------------------------------------------------------ API
    def reset(self, *, seed=None, options: dict | None = None):
        """Reset every sub-env; ``options["reset_mask"]``, an (N,) bool array
        (as Gymnasium's vector envs take it; a list of N bools too), resets
        only those, the other options go to each sub-env's reset."""
        self.core.world  # noqa: B018  (raises if closed or in a forked child)
        if options is not None and not isinstance(options, Mapping):
            raise ValueError(
                f"options must be a mapping (reset options, reset_mask), got {options!r}"
            )
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        idx = np.arange(self.num_envs) if mask is None else np.flatnonzero(self._check_mask(mask))
        self._seed(seed)
        self._reset_idx(idx, options)
        zero = self.core.zero_terms()
        info = self.core.infos(zero, np.zeros(self.num_envs, bool), np.zeros(self.num_envs, int))
        return self.core.observations(), self._with_masks(info)

    def _check_mask(self, mask) -> np.ndarray:
        """The ``reset_mask`` option as an (N,) bool array (ValueError otherwise:
        no casting of ints or strings, no broadcasting of a scalar)."""
        m = np.asarray(mask)
        if m.dtype != np.bool_ or m.shape != (self.num_envs,):
            raise ValueError(
                f"reset_mask must be a ({self.num_envs},) bool array (one per sub-env), got "
                f"{mask!r} (shape {m.shape}, dtype {m.dtype})"
            )
        if not m.any():
            raise ValueError(
                "reset_mask must have at least one True entry (a sub-env to reset), "
                "as Gymnasium's vector envs require"
            )
        return m

    def _reset_idx(self, idx: np.ndarray, options: dict | None = None) -> None:
        if len(idx) == 0:
            return
        self.core.reset_boats(idx, [self._rngs[i] for i in idx], options)
        self._was_reset[idx] = True
        self._elapsed[idx] = 0
        self._autoreset[idx] = False

    def _check_reset(self) -> None:
        if not self._was_reset.all():
            never = np.flatnonzero(~self._was_reset).tolist()
            raise gym.error.ResetNeeded(
                f"Cannot call step() before reset(): sub-env(s) {never} were never reset"
            )

    def step(self, actions):
        self._check_reset()
        t = self.spec_cfg.options.action_type
        a = validate_actions(numeric_actions(actions, t, self.action_space), t, self.num_envs)
        # next-step autoreset: sub-envs that ended last step restart now and
        # report their first observation (reward 0, not terminated)
        resetting = np.flatnonzero(self._autoreset)
        a[resetting] = 0.0
        reward, terms, success, done, reason = self.core.step(a)
        self._elapsed += 1
        truncated = np.zeros(self.num_envs, dtype=bool)
        if self.max_episode_steps is not None:
            truncated = (self._elapsed >= self.max_episode_steps) & ~done
        terminated = done.copy()
        if len(resetting):
            self._reset_idx(resetting)
            reward[resetting] = 0.0
            terminated[resetting] = False
            truncated[resetting] = False
            success[resetting] = False
            reason[resetting] = 0
            for v in terms.values():
                v[resetting] = 0.0
        self._autoreset = terminated | truncated
        info = self.core.infos(terms, success, reason)
        return (
            self.core.observations(),
            reward.astype(np.float64),
            terminated,
            truncated,
            self._with_masks(info),
        )

    def step_same_step(self, actions):
        """A step with same-step autoreset (as SB3 expects): ended sub-envs are
        reset at once; their last observation is returned separately.

        Returns ``(obs, reward, terminated, truncated, info, final_obs)``;
        ``final_obs`` is the batch of observations *before* the resets.
        """
        self._check_reset()
        t = self.spec_cfg.options.action_type
        a = validate_actions(numeric_actions(actions, t, self.action_space), t, self.num_envs)
        reward, terms, success, done, reason = self.core.step(a)
        self._elapsed += 1
        truncated = np.zeros(self.num_envs, dtype=bool)
        if self.max_episode_steps is not None:
            truncated = (self._elapsed >= self.max_episode_steps) & ~done
        info = self.core.infos(terms, success, reason)
        final_obs = self.core.observations()
        ended = np.flatnonzero(done | truncated)
        obs = final_obs
        if len(ended):
            self._reset_idx(ended)
            obs = self.core.observations()
        return obs, reward.astype(np.float64), done, truncated, info, final_obs

    def render(self):
        if self.render_mode is None:
            _warn_no_render_mode(self)
            return None
        if not self._was_reset.all():
            never = np.flatnonzero(~self._was_reset).tolist()
            raise gym.error.ResetNeeded(
                f"Cannot call render() before reset(): sub-env(s) {never} were never reset"
            )
        o = self.spec_cfg.options
        return tuple(
            self.core.render_frame(b, o.render_width, o.render_height) for b in range(self.num_envs)
        )

    def water_height(self, points) -> np.ndarray:
        """Surface height (m) at (K, 2) or (N, K, 2) world (x, y) points: ``(N, K)``."""
        return self.world.surface_height(points)

    def close_extras(self, **kwargs) -> None:
        self.core.close()

    def _with_masks(self, info: dict) -> dict:
        out = {}
        for k, v in info.items():
            out[k] = self._with_masks(v) if isinstance(v, dict) else v
            out[f"_{k}"] = np.ones(self.num_envs, dtype=bool)
        return out


def make_vector(env_id: str, num_envs: int, **kwargs) -> BoatVectorEnv:
    """Shorthand for ``gymnasium.make_vec(env_id, num_envs, vectorization_mode="vector_entry_point")``."""
    return gym.make_vec(
        env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", **kwargs
    )


def __getattr__(name: str):
    # each task's vector env lives in the task's module; this name stays
    # importable from here for code written before the move
    if name == "WaypointVectorEnv":
        from boat_gym.envs.waypoint import WaypointVectorEnv

        return WaypointVectorEnv
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
