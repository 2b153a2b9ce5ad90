"""The shared machinery of boat_gym's environments, by one import.

The pieces live in one module per idea; this module re-exports them:

- :mod:`boat_gym.envs.spec`: :class:`EnvOptions`, :class:`RandomizationConfig`,
  :class:`EnvSpec`, :func:`resolve_config` (keywords and YAML into sections);
- :mod:`boat_gym.envs.task`: :class:`Task`, ``REASONS``;
- :mod:`boat_gym.envs.geometry`: :func:`euler_from_quat`, :func:`attitude_sin_cos`, :func:`body_frame`;
- :mod:`boat_gym.envs.actions`: :func:`validate_actions`,
  :func:`discrete_to_continuous`;
- :mod:`boat_gym.envs.core`: :class:`BoatCore` (the batched core), :func:`unbatch`;
- :mod:`boat_gym.envs.env`: :class:`BoatEnv` (the single-boat env).
"""

from __future__ import annotations

from boat_gym.envs.actions import (
    DISCRETE_RUDDER,
    DISCRETE_THROTTLE,
    discrete_to_continuous,
    validate_actions,
)
from boat_gym.envs.core import NO_COPY_MESSAGE, BoatCore, unbatch
from boat_gym.envs.env import BoatEnv, _warn_no_render_mode  # noqa: F401
from boat_gym.envs.geometry import attitude_sin_cos, body_frame, euler_from_quat
from boat_gym.envs.spec import EnvOptions, EnvSpec, RandomizationConfig, resolve_config
from boat_gym.envs.task import REASONS, Task

__all__ = [
    "Task",
    "BoatCore",
    "BoatEnv",
    "EnvOptions",
    "RandomizationConfig",
    "EnvSpec",
    "resolve_config",
    "attitude_sin_cos",
    "body_frame",
    "euler_from_quat",
    "validate_actions",
    "discrete_to_continuous",
    "unbatch",
    "REASONS",
    "NO_COPY_MESSAGE",
    "DISCRETE_THROTTLE",
    "DISCRETE_RUDDER",
]
