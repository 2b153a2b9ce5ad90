"""Shared pieces of the baseline controllers: the batched controller base
class, a PID loop with anti-windup, and the observation layout lookup.

Every controller here is a *policy*: it reads the state observation only
(``obs_type="state"``), and acts on a batch ``(N, obs_dim)`` of observations
with a batch ``(N, 2)`` of ``[throttle, rudder]`` actions in ``[-1, 1]``. The
controllers with memory (integrators, the current leg of a waypoint route)
keep one entry per sub-env; :meth:`Baseline.reset` (or ``episode_start``)
clears the entries of sub-envs that start a new episode.

Observation entries are found by their names in the task's ``obs_names``
(``boat_gym.envs.<task>.<Task>.obs_names``), so a layout change in a task
either carries over or fails at construction with a :class:`ValueError`.
"""

from __future__ import annotations

import dataclasses
import importlib
from collections.abc import Mapping

import numpy as np

from boat_gym.configlang import is_real
from boat_gym.envs.path_follow import wrap_angle

__all__ = [
    "Baseline", "PID", "wrap_angle", "task_class", "obs_layout", "RESIDUAL_KEYS",
    "without_residual",
]  # fmt: skip

#: env keywords that make an env add its actions to a baseline's (residual
#: control: the single-boat envs' ``residual`` and ``residual_cost``, the
#: multi-boat crossing's ``residual``)
RESIDUAL_KEYS = ("residual", "residual_cost")


def without_residual(env_kwargs) -> dict:
    """``env_kwargs`` without :data:`RESIDUAL_KEYS`: the env a baseline or
    scripted controller is evaluated in (it acts alone, not as the residual
    of itself)."""
    return {k: v for k, v in env_kwargs.items() if k not in RESIDUAL_KEYS}


def task_class(env_id: str):
    """The :class:`~boat_gym.envs.task.Task` subclass behind a registered id."""
    import gymnasium as gym

    import boat_gym  # noqa: F401  (registers the ids)

    try:
        spec = gym.spec(env_id)
    except gym.error.Error as exc:
        raise ValueError(f"env_id must be a registered boat_gym id, got {env_id!r}") from exc
    entry = spec.entry_point
    if not isinstance(entry, str) or ":" not in entry:
        raise ValueError(f"env_id {env_id!r} has no 'module:Class' entry point")
    mod, name = entry.split(":")
    cls = getattr(importlib.import_module(mod), name)
    task = getattr(cls, "task_cls", None)
    if task is None or not getattr(task, "obs_names", ()):
        raise ValueError(f"env_id {env_id!r} is not a boat_gym task env")
    return task


def obs_layout(env_id: str, names: dict[str, str]) -> dict[str, int]:
    """Indices of the state observation entries ``names`` ({key: obs name}).

    Raises:
        ValueError: an entry the task does not observe (naming it and the task).
    """
    obs_names = task_class(env_id).obs_names
    out = {}
    for key, name in names.items():
        if name not in obs_names:
            raise ValueError(
                f"{env_id} does not observe {name!r} (its observation: {list(obs_names)})"
            )
        out[key] = obs_names.index(name)
    return out


class PID:
    """A batched PID loop ``y = kp e + ki I - kd m`` with a clamped integral.

    ``e`` is the error, ``m`` the measured rate (the derivative term acts on
    the measurement, not on the error, so set-point steps do not kick).
    The integral ``I`` (the time integral of ``e``) is clamped so that
    ``|ki I| <= i_limit`` (anti-windup), and is not advanced while the output
    is saturated in the direction the error pushes it (conditional
    integration).
    """

    def __init__(self, kp: float, ki: float, kd: float, i_limit: float, lo=-1.0, hi=1.0):
        for name, v in (("kp", kp), ("ki", ki), ("kd", kd), ("i_limit", i_limit)):
            if not (is_real(v) and np.isfinite(v) and v >= 0.0):
                raise ValueError(f"{name} must be a finite number >= 0, got {v!r}")
        if not (is_real(lo) and is_real(hi) and np.isfinite(lo) and np.isfinite(hi) and lo < hi):
            raise ValueError(f"lo and hi must be finite with lo < hi, got lo={lo!r}, hi={hi!r}")
        self.kp, self.ki, self.kd = float(kp), float(ki), float(kd)
        self.i_limit = float(i_limit)
        self.lo, self.hi = float(lo), float(hi)
        self.integral = np.zeros(0)

    def resize(self, n: int) -> None:
        self.integral = np.zeros(n)

    def reset(self, mask: np.ndarray) -> None:
        self.integral[mask] = 0.0

    def __call__(self, e, dt: float, rate=0.0, feedforward=0.0, integrate=True) -> np.ndarray:
        e = np.asarray(e, dtype=np.float64)
        if self.integral.shape != e.shape:
            if self.integral.size:
                raise ValueError(
                    f"e must have the shape the PID was sized for, {self.integral.shape}, got "
                    f"{e.shape} (resize() to change it)"
                )
            self.integral = np.zeros(e.shape)  # first call: sized by its error
        raw = feedforward + self.kp * e + self.ki * self.integral - self.kd * np.asarray(rate)
        y = np.clip(raw, self.lo, self.hi)
        if self.ki > 0.0:
            pushing_out = ((raw > self.hi) & (e > 0)) | ((raw < self.lo) & (e < 0))
            step = np.where(pushing_out | ~np.asarray(integrate, dtype=bool), 0.0, e * dt)
            lim = self.i_limit / self.ki
            self.integral = np.clip(self.integral + step, -lim, lim)
        return y


class Baseline:
    """A controller acting on batches of state observations.

    Subclasses set ``config_cls`` (a frozen, validated dataclass of gains,
    each declared with :func:`boat_gym.config.param` and its unit), the
    ``env_ids`` they serve and ``obs_names`` (the observation entries they
    read), and implement :meth:`_act` (and :meth:`_reset` for memory).

    Args:
        env_id: the task this controller drives (one of ``env_ids``).
        dt: control step, s (the env's ``physics.control_dt``; 0.1 by default).
        config: a ``config_cls`` instance or a mapping of its fields;
            keyword arguments override single fields.
    """

    #: short name (``train/evaluate.py --policy <name>``)
    name: str = ""
    config_cls: type = None
    env_ids: tuple[str, ...] = ()
    #: {key: observation name} of the entries read, per env id (or one for all)
    obs_names: dict = {}

    def __init__(self, env_id: str | None = None, dt: float = 0.1, config=None, **gains) -> None:
        from boat_gym.config import from_dict

        env_id = env_id or self.env_ids[0]
        if env_id not in self.env_ids:
            raise ValueError(
                f"env_id for {self.name} must be one of {list(self.env_ids)}, got {env_id!r}"
            )
        if not (is_real(dt) and 0.0 < dt <= 10.0):
            raise ValueError(f"dt must be a control step in (0, 10] s, got {dt!r}")
        self.env_id = env_id
        self.dt = float(dt)
        if isinstance(config, self.config_cls):
            base = dataclasses.asdict(config)
        elif config is None or isinstance(config, Mapping):
            base = dict(config or {})
        else:
            raise TypeError(
                f"config for {self.name} must be a {self.config_cls.__name__} or a mapping of "
                f"its fields, got {type(config).__name__}"
            )
        self.config = from_dict(self.config_cls, base, **gains)
        names = self.obs_names.get(env_id, self.obs_names.get("*"))
        self.idx = obs_layout(env_id, names)
        self.obs_dim = len(task_class(env_id).obs_names)
        self.num_envs = 0

    # --------------------------------------------------------------- policy API
    @property
    def env_kwargs(self) -> dict:
        """Env keyword arguments this controller needs (none: the env defaults)."""
        return {}

    def reset(self, mask=None) -> None:
        """Forget the memory of the sub-envs in ``mask`` ((N,) bool or indices;
        None: all) - call it when they start a new episode."""
        if self.num_envs == 0:
            return
        if mask is None:
            m = np.ones(self.num_envs, dtype=bool)
        else:
            m = np.zeros(self.num_envs, dtype=bool)
            a = np.asarray(mask)
            if a.dtype == bool:
                if a.shape != (self.num_envs,):
                    raise ValueError(f"mask must have shape ({self.num_envs},), got {a.shape}")
                m = a.copy()
            else:
                idx = a.reshape(-1)
                if idx.size and (
                    not np.issubdtype(idx.dtype, np.integer)
                    or idx.min() < 0
                    or idx.max() >= self.num_envs
                ):
                    raise ValueError(
                        f"mask must be ({self.num_envs},) bools or sub-env indices in "
                        f"[0, {self.num_envs - 1}], got {mask!r}"
                    )
                m[idx] = True
        self._reset(m)

    def act(self, obs, deterministic: bool = True, episode_start=None) -> np.ndarray:
        """``[throttle, rudder]`` for a batch ``(N, obs_dim)`` of state observations
        (or one observation ``(obs_dim,)`` -> ``(2,)``), float32 in [-1, 1].

        ``episode_start`` ((N,) bool) marks observations that are the first of
        an episode: their memory is cleared first. ``deterministic`` is
        accepted for symmetry with trained policies (the controllers are).
        """
        o = np.asarray(obs, dtype=np.float64)
        single = o.ndim == 1
        if single:
            o = o[None]
        if o.ndim != 2 or o.shape[1] != self.obs_dim:
            raise ValueError(
                f"obs must be {self.env_id} state observations of shape (N, {self.obs_dim}) "
                f"or ({self.obs_dim},), got {np.asarray(obs).shape}"
            )
        bad = ~np.isfinite(o)
        if bad.any():
            rows, cols = np.nonzero(bad)
            raise ValueError(
                f"obs must be finite: entries {sorted(set(cols.tolist()))} of observation(s) "
                f"{sorted(set(rows.tolist()))} are not"
            )
        if episode_start is not None:
            start = np.asarray(episode_start)
            if start.size != o.shape[0]:
                raise ValueError(
                    f"episode_start must hold one flag per observation ({o.shape[0]}), "
                    f"got shape {start.shape}"
                )
        if o.shape[0] != self.num_envs:
            self.num_envs = o.shape[0]
            self._resize(self.num_envs)
            self._reset(np.ones(self.num_envs, dtype=bool))
        if episode_start is not None:
            self.reset(start.astype(bool).reshape(self.num_envs))
        a = np.clip(self._act(o), -1.0, 1.0).astype(np.float32)
        return a[0] if single else a

    __call__ = act

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        """Stable-Baselines3's ``predict`` signature: ``(actions, None)``."""
        return self.act(observation, deterministic, episode_start), None

    # --------------------------------------------------------------- subclasses
    def _resize(self, n: int) -> None:
        pass

    def _reset(self, mask: np.ndarray) -> None:
        pass

    def _act(self, obs: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.env_id!r}, dt={self.dt}, {self.config})"
