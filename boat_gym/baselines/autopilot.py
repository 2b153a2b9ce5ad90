"""A heading autopilot (PID) and a speed controller (PI with feedforward): the
inner loops of every baseline, and on their own the Seakeeping-v0 baseline."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from boat_gym.baselines.core import PID, Baseline
from boat_gym.config import _Validated, param

__all__ = ["AutopilotConfig", "HeadingSpeedLoops", "Autopilot"]


@dataclass(frozen=True)
class AutopilotConfig(_Validated):
    """Gains of the heading and speed loops (rudder and throttle are fractions
    of their full range, 1 = full)."""

    heading_kp: float = param(4.0, "1/rad", "rudder per rad of heading error", 0.0, 100.0)
    heading_ki: float = param(
        0.05, "1/(rad s)", "rudder per rad s of integrated heading error", 0.0, 100.0
    )
    heading_kd: float = param(0.8, "s/rad", "rudder per rad/s of yaw rate (damping)", 0.0, 100.0)
    heading_i_limit: float = param(0.3, "", "largest rudder from the heading integral", 0.0, 1.0)
    speed_kp: float = param(0.3, "s/m", "throttle per m/s of speed error", 0.0, 100.0)
    speed_ki: float = param(0.1, "1/m", "throttle per m of integrated speed error", 0.0, 100.0)
    speed_i_limit: float = param(1.0, "", "largest throttle from the speed integral", 0.0, 2.0)
    speed_ff: float = param(
        0.08, "s/m", "feedforward throttle per m/s of commanded speed", 0.0, 10.0
    )


class HeadingSpeedLoops:
    """The inner loops, batched over N boats.

    Heading (PID on the heading error ``e = psi_d - psi``, rad, wrapped; the
    derivative term on the measured yaw rate ``r``, rad/s)::

        rudder = clip(heading_kp e + heading_ki int(e) dt - heading_kd r, -1, 1)

    A positive rudder turns the bow to port (+yaw) while the engine pushes
    ahead; in reverse (applied throttle < 0) the turn reverses, so the
    rudder's sign follows the throttle's.

    Speed (PI on the speed error ``e_U = U_d - U``, m/s, with feedforward on
    the commanded speed ``U_d``)::

        throttle = clip(speed_ff U_d + speed_kp e_U + speed_ki int(e_U) dt, -1, 1)

    Both integrals are clamped (``*_i_limit``) and frozen while their loop's
    output is saturated in the direction of the error.
    """

    def __init__(self, c) -> None:
        self.heading = PID(c.heading_kp, c.heading_ki, c.heading_kd, c.heading_i_limit)
        self.speed = PID(c.speed_kp, c.speed_ki, 0.0, c.speed_i_limit)
        self.speed_ff = c.speed_ff

    def resize(self, n: int) -> None:
        self.heading.resize(n)
        self.speed.resize(n)

    def reset(self, mask) -> None:
        self.heading.reset(mask)
        self.speed.reset(mask)

    def rudder(self, heading_error, yaw_rate, dt: float, throttle_applied=None) -> np.ndarray:
        y = self.heading(heading_error, dt, rate=yaw_rate)
        if throttle_applied is not None:
            y = np.where(np.asarray(throttle_applied) < 0.0, -y, y)
        return y

    def throttle(self, speed_command, speed, dt: float) -> np.ndarray:
        u_d = np.asarray(speed_command, dtype=np.float64)
        return self.speed(u_d - speed, dt, feedforward=self.speed_ff * u_d)


class Autopilot(Baseline):
    """Heading and speed autopilot for ``boat_gym/Seakeeping-v0``.

    Holds the commanded course and speed with :class:`HeadingSpeedLoops`
    (gains in :class:`AutopilotConfig`): the heading error is the observed
    course error (commanded course minus heading, rad), the speed error the
    observed speed error (commanded minus horizontal speed over ground, m/s),
    the commanded speed ``U_d`` is observed too (feedforward), and the yaw
    rate ``r`` (rad/s) damps the heading loop::

        rudder   = clip(4 e_c + 0.05 int(e_c) dt - 0.8 r, -1, 1)
        throttle = clip(0.08 U_d + 0.3 e_U + 0.1 int(e_U) dt, -1, 1)

    Reads observation entries 5 (r), 12 (course error), 13 (speed error)
    and 14 (commanded speed).
    """

    name = "autopilot"
    config_cls = AutopilotConfig
    env_ids = ("boat_gym/Seakeeping-v0", "boat_gym/Seakeeping-v1")
    obs_names = {
        "*": {
            "r": "r (rad/s)",
            "course_error": "course error (rad)",
            "speed_error": "speed error (m/s)",
            "speed_command": "commanded speed (m/s)",
        }
    }

    def __init__(self, env_id=None, dt=0.1, config=None, **gains) -> None:
        super().__init__(env_id, dt, config, **gains)
        self.loops = HeadingSpeedLoops(self.config)

    def _resize(self, n: int) -> None:
        self.loops.resize(n)

    def _reset(self, mask) -> None:
        self.loops.reset(mask)

    def _act(self, obs: np.ndarray) -> np.ndarray:
        i = self.idx
        u_d = obs[:, i["speed_command"]]
        speed = u_d - obs[:, i["speed_error"]]
        thr = self.loops.throttle(u_d, speed, self.dt)
        rud = self.loops.rudder(obs[:, i["course_error"]], obs[:, i["r"]], self.dt)
        return np.stack([thr, rud], axis=1)
