"""The single-boat Gymnasium env over a one-boat :class:`BoatCore`."""

from __future__ import annotations

from numbers import Real

import gymnasium as gym
import numpy as np

from boat_gym.envs.actions import validate_actions
from boat_gym.envs.core import NO_COPY_MESSAGE, BoatCore
from boat_gym.envs.spec import resolve_config
from boat_gym.envs.task import Task
from boat_gym.world import World

__all__ = ["BoatEnv", "numeric_actions"]


def _warn_no_render_mode(env) -> None:
    """Gymnasium's warning for ``render()`` on an env made without a render mode."""
    env_id = env.spec.id if getattr(env, "spec", None) is not None else type(env).__name__
    gym.logger.warn(
        "You are calling render method without specifying any render mode. "
        "You can specify the render_mode at initialization, "
        f'e.g. gym.make("{env_id}", render_mode="rgb_array")'
    )


def numeric_actions(actions, action_type: str, space):
    """``actions`` as an array for :func:`validate_actions`, refused (ValueError
    naming the action space ``space``) when it is not numeric: strings,
    bytes, objects other than real numbers (NumPy would turn ``["1", "0"]``
    into numbers). One dtype-kind check (the elements of an object array
    only are looked at); what NumPy cannot make an array of goes on to
    ``validate_actions``, which says what is wrong with it."""
    try:
        a = np.asarray(actions)
    except (TypeError, ValueError):
        return actions
    kind = a.dtype.kind
    if kind in "SUV" or (kind == "O" and not all(isinstance(x, Real) for x in a.flat)):
        what = (
            "an integer in [0, 14]"
            if action_type == "discrete"
            else "numbers [throttle, rudder] in [-1, 1]"
        )
        raise ValueError(
            f"action must be {what} (action space {space}), got {actions!r} (dtype {a.dtype})"
        )
    return a


class BoatEnv(gym.Env):
    """Base Gymnasium env: one boat, one task (see the task envs' docstrings)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}
    task_cls: type = Task

    def __init__(self, render_mode: str | None = None, config=None, **kwargs) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}"
            )
        self.render_mode = render_mode
        spec = resolve_config(self.task_cls.config_cls, config, **kwargs)
        # one boat: its physics on the calling thread (World.serial_physics)
        self.core = BoatCore(self.task_cls, 1, spec, serial_physics=True)
        self.spec_cfg = spec
        self.task = self.core.task
        self.metadata = dict(self.metadata, render_fps=round(1.0 / spec.physics.control_dt))
        self.action_space = self.core.action_space
        self.observation_space = self.core.observation_space
        self._needs_reset = True  # step() before the first reset() raises

    @property
    def world(self) -> World:
        """The simulated one-boat world (built at the first reset)."""
        return self.core.world

    def __getstate__(self):
        raise TypeError(NO_COPY_MESSAGE)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self.core.world  # noqa: B018  (raises if closed or in a forked child)
        if isinstance(seed, (bool, np.bool_)):  # a bool is an int to Python, not a seed
            raise ValueError(f"seed must be an int or None, got {seed!r}")
        if isinstance(seed, np.integer):  # Gymnasium's seeding takes Python ints only
            seed = int(seed)
        super().reset(seed=seed)
        self.core.reset_boats([0], [self.np_random], options)
        self._needs_reset = False
        info = self.core.info_of(self.core.zero_terms(), np.zeros(1, bool), np.zeros(1, int))
        return self._obs(), info

    def step(self, action):
        if self._needs_reset:
            if self.core.closed:
                self.core.world  # noqa: B018  (raises: the env is closed)
            raise gym.error.ResetNeeded("Cannot call step() before reset(): call reset() first")
        t = self.spec_cfg.options.action_type
        a = validate_actions(numeric_actions(action, t, self.action_space), t, 1)
        reward, terms, success, done, reason = self.core.step(a)
        info = self.core.info_of(terms, success, reason)
        return self._obs(), float(reward[0]), bool(done[0]), False, info

    def _obs(self):
        obs = self.core.observations()
        if isinstance(obs, dict):
            return {k: v[0] for k, v in obs.items()}
        return obs[0]

    def render(self):
        if self.render_mode is None:
            _warn_no_render_mode(self)
            return None
        if self._needs_reset:  # as gymnasium.make's OrderEnforcing says, unwrapped too
            raise gym.error.ResetNeeded("Cannot call render() before reset(): call reset() first")
        o = self.spec_cfg.options
        return self.core.render_frame(0, o.render_width, o.render_height)

    def render_frame(self, width: int, height: int, camera=None, hud: bool = False) -> np.ndarray:
        """A frame of any size and camera (the HUD drawn when ``hud``)."""
        return self.core.render_frame(0, width, height, camera, hud)

    def water_height(self, points) -> np.ndarray:
        """Total surface height z (m) at (K, 2) world (x, y) points, at the
        env's current time: ``(K,)``."""
        return self.world.surface_height(points)[0]

    def close(self) -> None:
        self.core.close()
