"""Line-of-sight (LOS) guidance and integral LOS (ILOS) for Waypoint and
PathFollow, every version (Fossen, *Handbook of Marine Craft Hydrodynamics and Motion
Control*, 2011, sec. 10.3; Borhaug, Pavlov and Pettersen, "Integral LOS
control for path following of underactuated marine surface vessels in the
presence of constant ocean currents", CDC 2008)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from boat_gym.baselines.autopilot import AutopilotConfig, HeadingSpeedLoops
from boat_gym.baselines.core import Baseline, wrap_angle
from boat_gym.config import param

__all__ = ["LOSConfig", "ILOSConfig", "LOSGuidance", "IntegralLOSGuidance"]

WAYPOINT = "boat_gym/Waypoint-v0"
WAYPOINT_V1 = "boat_gym/Waypoint-v1"
PATH = "boat_gym/PathFollow-v0"
PATH_V1 = "boat_gym/PathFollow-v1"

_BASE = {"u": "u (m/s)", "v": "v (m/s)", "r": "r (rad/s)"}
_WAYPOINT_NAMES = {
    **_BASE,
    "sin_yaw": "sin yaw",
    "cos_yaw": "cos yaw",
    "tx": "target x body (m)",
    "ty": "target y body (m)",
    "nx": "next target x body (m)",
    "ny": "next target y body (m)",
}
_PATH_NAMES = {**_BASE, "xte": "cross-track error (m)", "heading_error": "heading error (rad)"}
_NAMES = {
    WAYPOINT: _WAYPOINT_NAMES,
    WAYPOINT_V1: _WAYPOINT_NAMES,
    PATH: _PATH_NAMES,
    PATH_V1: _PATH_NAMES,
}


@dataclass(frozen=True)
class LOSConfig(AutopilotConfig):
    """LOS guidance parameters, and the heading and speed loops' gains (a
    stiffer heading loop than the autopilot's: LOS turns sharply)."""

    heading_kp: float = param(3.0, "1/rad", "rudder per rad of heading error", 0.0, 100.0)
    heading_kd: float = param(1.2, "s/rad", "rudder per rad/s of yaw rate (damping)", 0.0, 100.0)
    lookahead: float = param(12.0, "m", "LOS look-ahead distance Delta along the path", 0.1, 1e3)
    cruise_speed: float = param(
        12.0, "m/s", "commanded speed on a straight course (above the top speed: full ahead)",
        0.0, 50.0,
    )  # fmt: skip
    turn_slowdown: float = param(
        0.0, "", "fraction of cruise_speed shed at a heading error of pi/2 rad or more", 0.0, 1.0
    )


@dataclass(frozen=True)
class ILOSConfig(LOSConfig):
    """ILOS parameters: LOS's plus the integral gain."""

    sigma: float = param(
        0.2, "m/s", "ILOS integral gain sigma (cross-track drift it can cancel per s)", 0.0, 100.0
    )
    integral_limit: float = param(
        20.0, "s", "largest |y_int| (sigma y_int is at most sigma x this, m)", 0.0, 1e4
    )


class LOSGuidance(Baseline):
    """Lookahead-based line-of-sight guidance over a heading PID and a speed PI.

    **Guidance.** The boat steers towards a point on the path ``lookahead``
    = Delta m (12) ahead of its projection on the path. With the path's
    tangent angle ``alpha`` (rad) and the cross-track error ``e`` (m, + with
    the boat to port of the path) the desired heading is::

        psi_d = alpha - atan(e / Delta)


    * PathFollow-v0: ``alpha - psi`` and ``e`` are observed (entries 13, 12).
    * Waypoint-v0: the path is the leg from the previous waypoint (the start,
      for the first) to the current one. The leg's direction is kept in
      memory: at the first step it is the bearing of the first waypoint;
      when the observed target becomes the previously observed next
      waypoint, it is the direction from the old target to the new one
      (both from the body-frame entries 12-13 and 15-16, turned to the world
      frame by the observed heading, entries 10-11). Within Delta of the
      waypoint (along the leg) the boat steers straight at it, so every
      waypoint is approached, never passed by.

    **Inner loops** (:class:`~boat_gym.baselines.autopilot.HeadingSpeedLoops`,
    default gains)::

        rudder   = clip(3 e_psi + 0.05 int(e_psi) dt - 1.2 r, -1, 1),  e_psi = psi_d - psi
        throttle = clip(0.08 U_d + 0.3 (U_d - U) + 0.1 int(U_d - U) dt, -1, 1)

    with ``U = |(u, v)|`` (m/s, observed entries 0-1) and the commanded speed
    ``U_d = cruise_speed (1 - turn_slowdown min(|e_psi| / (pi/2), 1))``; the
    default cruise speed (12 m/s) is above the boat's top speed: full ahead.

    Reads only the state observation (``obs_type="state"``).
    """

    name = "los"
    config_cls = LOSConfig
    env_ids = (WAYPOINT, PATH, WAYPOINT_V1, PATH_V1)
    obs_names = _NAMES

    def __init__(self, env_id=None, dt=0.1, config=None, **gains) -> None:
        super().__init__(env_id, dt, config, **gains)
        self.loops = HeadingSpeedLoops(self.config)
        self.waypoint_mode = self.env_id in (WAYPOINT, WAYPOINT_V1)

    # memory: the leg's direction (world, rad), the last observed target and
    # next target (world-frame vectors from the boat, m), the ILOS integral
    def _resize(self, n: int) -> None:
        self.loops.resize(n)
        self.alpha = np.zeros(n)
        self.started = np.zeros(n, dtype=bool)
        self.last_target = np.zeros((n, 2))
        self.last_next = np.zeros((n, 2))
        self.has_next = np.zeros(n, dtype=bool)
        self.y_int = np.zeros(n)

    def _reset(self, mask) -> None:
        self.loops.reset(mask)
        self.started[mask] = False
        self.y_int[mask] = 0.0

    def _integral_offset(self, e: np.ndarray) -> np.ndarray:
        """``sigma y_int`` (m) added to the cross-track error (0 for LOS)."""
        return np.zeros_like(e)

    def _waypoint_geometry(self, obs):
        """(alpha - psi, e, along-track distance to the waypoint s, bearing of
        the waypoint relative to the heading) for Waypoint-v0."""
        i = self.idx
        psi = np.arctan2(obs[:, i["sin_yaw"]], obs[:, i["cos_yaw"]])
        c, s = np.cos(psi), np.sin(psi)

        def world(x, y):
            return np.stack([c * x - s * y, s * x + c * y], axis=1)

        tgt = world(obs[:, i["tx"]], obs[:, i["ty"]])
        nx, ny = obs[:, i["nx"]], obs[:, i["ny"]]
        nxt = world(nx, ny)
        new = ~self.started
        self.alpha[new] = np.arctan2(tgt[new, 1], tgt[new, 0])
        # the target switched: it is now (near) the next target seen last step
        switched = (
            self.started
            & self.has_next
            & (
                np.linalg.norm(tgt - self.last_next, axis=1)
                < np.linalg.norm(tgt - self.last_target, axis=1)
            )
        )
        leg = self.last_next - self.last_target
        self.alpha = np.where(switched, np.arctan2(leg[:, 1], leg[:, 0]), self.alpha)
        self.y_int[switched] = 0.0
        self.started[:] = True
        self.last_target = tgt
        self.last_next = nxt
        self.has_next = (nx != 0.0) | (ny != 0.0)
        t = np.stack([np.cos(self.alpha), np.sin(self.alpha)], axis=1)
        along = np.sum(t * tgt, axis=1)  # m, to the waypoint along the leg
        e = t[:, 1] * tgt[:, 0] - t[:, 0] * tgt[:, 1]  # + with the boat to port of the leg
        bearing = np.arctan2(obs[:, i["ty"]], obs[:, i["tx"]])
        return wrap_angle(self.alpha - psi), e, along, bearing

    def _act(self, obs: np.ndarray) -> np.ndarray:
        c = self.config
        i = self.idx
        delta = c.lookahead
        if self.waypoint_mode:
            rel_alpha, e, along, bearing = self._waypoint_geometry(obs)
        else:
            rel_alpha = obs[:, i["heading_error"]]
            e = obs[:, i["xte"]]
        e_eff = e + self._integral_offset(e)
        e_psi = wrap_angle(rel_alpha - np.arctan(e_eff / delta))
        if self.waypoint_mode:
            e_psi = np.where(along <= delta, bearing, e_psi)
        speed = np.hypot(obs[:, i["u"]], obs[:, i["v"]])
        u_d = c.cruise_speed * (
            1.0 - c.turn_slowdown * np.minimum(np.abs(e_psi) / (np.pi / 2), 1.0)
        )
        thr = self.loops.throttle(u_d, speed, self.dt)
        rud = self.loops.rudder(e_psi, obs[:, i["r"]], self.dt)
        return np.stack([thr, rud], axis=1)


class IntegralLOSGuidance(LOSGuidance):
    """Integral LOS (ILOS): :class:`LOSGuidance` with an integral of the
    cross-track error, which cancels a steady cross-track drift (a current,
    waves, wind, a lag on curved paths) that plain LOS leaves as an offset::

        psi_d = alpha - atan((e + sigma y_int) / Delta)
        d y_int / dt = Delta e / (Delta^2 + (e + sigma y_int)^2)

    (Borhaug et al. 2008: the integral grows slowly far from the path, so it
    does not wind up in the approach; ``|y_int|`` is also clamped to
    ``integral_limit`` s). ``sigma`` (m/s, default 0.2) is the integral
    gain; Delta, the inner loops and the speed command are LOS's. On
    Waypoint-v0 the integral restarts with every leg.
    """

    name = "ilos"
    config_cls = ILOSConfig

    def _integral_offset(self, e: np.ndarray) -> np.ndarray:
        c = self.config
        off = c.sigma * self.y_int
        rate = c.lookahead * e / (c.lookahead**2 + (e + off) ** 2)
        self.y_int = np.clip(self.y_int + rate * self.dt, -c.integral_limit, c.integral_limit)
        return off
