"""Baseline controllers from marine control, one per task, usable as policies.

| name | class | tasks | control law |
|------|-------|-------|-------------|
| ``los`` | :class:`LOSGuidance` | Waypoint-v0, -v1, PathFollow-v0, -v1 | line-of-sight guidance, heading PID, speed PI |
| ``ilos`` | :class:`IntegralLOSGuidance` | Waypoint-v0, -v1, PathFollow-v0, -v1 | integral LOS (cancels current and drift) |
| ``dp`` | :class:`DynamicPositioning` | StationKeeping-v0, -v1, -v2, -v3 | surge PID, ferry-glide sway PID, heading PID |
| ``autopilot`` | :class:`Autopilot` | Seakeeping-v0, -v1 | heading PID, speed PI with feedforward |

Each reads the state observation only and acts on batches::

    import gymnasium as gym
    import numpy as np
    from boat_gym.baselines import make_baseline

    venv = gym.make_vec("boat_gym/PathFollow-v0", num_envs=8, vectorization_mode="vector_entry_point")
    ctrl = make_baseline("baseline", "boat_gym/PathFollow-v0")  # the task's: los
    obs, _ = venv.reset(seed=0)
    starting, ended = None, np.zeros(8, dtype=bool)
    for _ in range(600):
        action = ctrl.act(obs, episode_start=starting)  # (8, 23) -> (8, 2)
        obs, reward, term, trunc, info = venv.step(action)
        # next-step autoreset: an env that ended now returns its new
        # episode's first observation at the next step
        starting, ended = ended, term | trunc

(``ctrl.reset(mask)`` does the same as ``episode_start``; with SB3-style
same-step autoreset the ended envs' observations are first ones at once.)
``python train/evaluate.py --policy baseline --env boat_gym/PathFollow-v0``
evaluates one like a trained policy; ``train/tune_baselines.py`` re-tunes
the gains. ``make_baseline("baseline", env_id)`` is the task's controller
with the gains tuned for that task (:data:`TASK_GAINS`); a controller made
by its name (``make_baseline("los", env_id)``) has its default gains.
"""

from __future__ import annotations

from boat_gym.baselines.autopilot import Autopilot, AutopilotConfig, HeadingSpeedLoops
from boat_gym.baselines.core import PID, Baseline, obs_layout, wrap_angle
from boat_gym.baselines.dp import DPConfig, DynamicPositioning
from boat_gym.baselines.los import ILOSConfig, IntegralLOSGuidance, LOSConfig, LOSGuidance

__all__ = [
    "BASELINES",
    "TASK_BASELINES",
    "TASK_GAINS",
    "make_baseline",
    "Baseline",
    "PID",
    "HeadingSpeedLoops",
    "LOSGuidance",
    "IntegralLOSGuidance",
    "DynamicPositioning",
    "Autopilot",
    "LOSConfig",
    "ILOSConfig",
    "DPConfig",
    "AutopilotConfig",
    "obs_layout",
    "wrap_angle",
]

#: baseline name -> class
BASELINES: dict[str, type[Baseline]] = {
    c.name: c for c in (LOSGuidance, IntegralLOSGuidance, DynamicPositioning, Autopilot)
}

#: env id -> the name of its baseline (``make_baseline("baseline", env_id)``)
TASK_BASELINES: dict[str, str] = {
    "boat_gym/Waypoint-v0": "los",
    "boat_gym/Waypoint-v1": "los",
    "boat_gym/PathFollow-v0": "los",
    "boat_gym/PathFollow-v1": "los",
    "boat_gym/StationKeeping-v0": "dp",
    "boat_gym/StationKeeping-v1": "dp",
    "boat_gym/StationKeeping-v2": "dp",
    "boat_gym/StationKeeping-v3": "dp",
    "boat_gym/Seakeeping-v0": "autopilot",
    "boat_gym/Seakeeping-v1": "autopilot",
}

#: env id -> the gains its baseline is tuned with (over the baseline's defaults)
TASK_GAINS: dict[str, dict] = {
    "boat_gym/Waypoint-v1": {"cruise_speed": 9.5},  # train/tune_baselines.py, 32 episodes per value
    # train/tune_baselines.py, 16 episodes each: --grid lookahead=6,9,12 heading_kp=3,6,
    # then --grid lookahead=4,6 heading_kp=6,10
    "boat_gym/PathFollow-v1": {"heading_kp": 6.0, "lookahead": 6.0},
    # train/tune_baselines.py, 16 episodes each: --grid sway_limit=0.25,0.5,1 sway_kp=0.05,0.15
    # surge_kp=0.05,0.15, then sway_limit=1,1.5 sway_kp=0.15,0.3 surge_kp=0.15,0.3, then
    # sway_kp=0.3,0.6 surge_kp=0.3,0.6 surge_kd=0.3,0.6 (8 / 16 held at best; the -v0 gains 2)
    "boat_gym/StationKeeping-v2": {"surge_kp": 0.3, "sway_kp": 0.3, "sway_limit": 1.5},
}
# -v2's gains on -v3 (the same task on a slighter sea)
TASK_GAINS["boat_gym/StationKeeping-v3"] = dict(TASK_GAINS["boat_gym/StationKeeping-v2"])


def make_baseline(
    name: str, env_id: str | None = None, env=None, dt: float | None = None, **gains
) -> Baseline:
    """A baseline controller by name for one task.

    Args:
        name: ``"los"``, ``"ilos"``, ``"dp"``, ``"autopilot"`` (default
            gains) or ``"baseline"`` (the task's own, :data:`TASK_BASELINES`,
            with the task's tuned gains, :data:`TASK_GAINS`).
        env_id: the task (default: the env's, else the baseline's first task).
        env: an env or vector env to take the id and the control step from.
        dt: the control step, s (default: the env's, else 0.1).
        **gains: fields of the baseline's config (e.g. ``lookahead=10.0``).
    """
    if env is not None:
        u = getattr(env, "unwrapped", env)
        dt = float(u.spec_cfg.physics.control_dt) if dt is None else dt
        spec = getattr(env, "spec", None) or getattr(u, "spec", None)
        if env_id is None and spec is not None:
            env_id = spec.id
    if name == "baseline":
        if env_id not in TASK_BASELINES:
            raise ValueError(
                f"env_id must be one of {list(TASK_BASELINES)} for the task's baseline, got {env_id!r}"
            )
        name = TASK_BASELINES[env_id]
        gains = {**TASK_GAINS.get(env_id, {}), **gains}
    if name not in BASELINES:
        raise ValueError(f"name must be one of {[*BASELINES, 'baseline']}, got {name!r}")
    return BASELINES[name](env_id, dt=0.1 if dt is None else dt, **gains)
