"""A dynamic-positioning PID for StationKeeping (-v0 to -v3) with the boat's one
stern engine (no side thrust): surge by the throttle, sway by ferry-gliding (a
small heading offset against the current), heading by the rudder."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from boat_gym.baselines.autopilot import AutopilotConfig, HeadingSpeedLoops
from boat_gym.baselines.core import PID, Baseline
from boat_gym.config import param

__all__ = ["DPConfig", "DynamicPositioning"]


@dataclass(frozen=True)
class DPConfig(AutopilotConfig):
    """Surge and sway PIDs of the station keeper, and the heading loop's gains
    (the speed-loop fields are unused)."""

    surge_kp: float = param(0.05, "1/m", "throttle per m of along-ship station offset", 0.0, 100.0)
    surge_ki: float = param(0.01, "1/(m s)", "throttle per m s of integrated offset", 0.0, 100.0)
    surge_kd: float = param(0.3, "s/m", "throttle per m/s of surge speed (damping)", 0.0, 100.0)
    surge_i_limit: float = param(0.3, "", "largest throttle from the surge integral", 0.0, 1.0)
    sway_kp: float = param(
        0.05, "rad/m", "heading offset per m of sideways station offset", 0.0, 10.0
    )
    sway_ki: float = param(
        0.005, "rad/(m s)", "heading offset per m s of integrated offset", 0.0, 10.0
    )
    sway_kd: float = param(0.2, "rad s/m", "heading offset per m/s of sway speed", 0.0, 100.0)
    sway_limit: float = param(
        0.25, "rad", "largest heading offset from the target heading", 0.0, 1.5
    )
    steerage_throttle: float = param(
        0.2, "", "back-and-fill throttle amplitude while the heading error exceeds steerage_error",
        0.0, 1.0,
    )  # fmt: skip
    steerage_error: float = param(0.15, "rad", "heading error that calls for steerage", 0.0, 3.2)
    steerage_period: float = param(
        1.5, "s", "back-and-fill cycle: ahead for its first third, astern for the rest", 0.1, 60.0
    )


class DynamicPositioning(Baseline):
    """Dynamic-positioning PID for ``boat_gym/StationKeeping-v0``.

    The station is observed in the body frame, ``(x_b, y_b)`` m (entries
    12-13: ahead, to port), the heading error ``e_h`` (target heading minus
    heading, rad) as its sin and cos (entries 15-16), the body velocities
    ``u, v`` (m/s, entries 0-1) and the yaw rate ``r`` (rad/s, entry 5).

    **Surge** (the current pushes the boat astern; the integral finds the
    throttle that holds against it)::

        throttle = clip(0.05 x_b + 0.01 int(x_b) dt - 0.3 u, -1, 1)

    **Sway** by ferry-gliding: a heading offset towards the station's side
    turns part of the thrust, and the current's push, sideways::

        delta = clip(0.05 y_b + 0.005 int(y_b) dt - 0.2 v, -0.25, 0.25)   (rad, + to port)

    **Heading** (:class:`~boat_gym.baselines.autopilot.HeadingSpeedLoops`'
    PID on ``e_psi = e_h + delta``; its sign follows the applied throttle's
    (entry 17), since reversing the engine reverses the turn)::

        rudder = clip(4 e_psi + 0.05 int(e_psi) dt - 0.8 r, -1, 1)

    **Steerage.** The engine is the only source of yaw moment, and holding
    against a weak current needs little thrust, so while ``|e_psi|`` exceeds
    ``steerage_error`` (0.15 rad) the boat *backs and fills* (the single-screw
    turn on the spot): ``steerage_throttle`` (0.2) is added ahead for the
    first third of every ``steerage_period`` (1.5 s) and taken off (astern)
    for the rest. Astern thrust is half of ahead thrust (``reverse_fraction``
    0.5), so the surge pushes cancel over a cycle while the rudder, whose
    sign follows the throttle's, turns the bow the same way in both phases.
    """

    name = "dp"
    config_cls = DPConfig
    env_ids = (
        "boat_gym/StationKeeping-v0",
        "boat_gym/StationKeeping-v1",
        "boat_gym/StationKeeping-v2",
        "boat_gym/StationKeeping-v3",
    )
    obs_names = {
        "*": {
            "u": "u (m/s)",
            "v": "v (m/s)",
            "r": "r (rad/s)",
            "x": "station x body (m)",
            "y": "station y body (m)",
            "sin_he": "sin heading error",
            "cos_he": "cos heading error",
            "throttle": "throttle",
        }
    }

    def __init__(self, env_id=None, dt=0.1, config=None, **gains) -> None:
        super().__init__(env_id, dt, config, **gains)
        c = self.config
        self.loops = HeadingSpeedLoops(c)
        self.surge = PID(c.surge_kp, c.surge_ki, c.surge_kd, c.surge_i_limit)
        lim = c.sway_limit
        self.sway = PID(c.sway_kp, c.sway_ki, c.sway_kd, lim, -lim, lim)

    def _resize(self, n: int) -> None:
        self.loops.resize(n)
        self.surge.resize(n)
        self.sway.resize(n)
        self.phase = np.zeros(n)  # s into the back-and-fill cycle

    def _reset(self, mask) -> None:
        self.loops.reset(mask)
        self.surge.reset(mask)
        self.sway.reset(mask)
        self.phase[mask] = 0.0

    def _act(self, obs: np.ndarray) -> np.ndarray:
        c = self.config
        i = self.idx
        x, y = obs[:, i["x"]], obs[:, i["y"]]
        thr = self.surge(x, self.dt, rate=obs[:, i["u"]])
        delta = self.sway(y, self.dt, rate=obs[:, i["v"]])
        e_psi = np.arctan2(obs[:, i["sin_he"]], obs[:, i["cos_he"]]) + delta
        need = np.abs(e_psi) > c.steerage_error
        self.phase = np.where(need, (self.phase + self.dt) % c.steerage_period, 0.0)
        fill = np.where(self.phase < c.steerage_period / 3.0, 1.0, -1.0)
        thr = np.clip(thr + np.where(need, c.steerage_throttle * fill, 0.0), -1.0, 1.0)
        rud = self.loops.rudder(e_psi, obs[:, i["r"]], self.dt, obs[:, i["throttle"]])
        return np.stack([thr, rud], axis=1)
