"""boat_gym/Waypoint-v0 and -v1: drive through a sequence of waypoints (-v1: on
a rough sea with a current, scored by time, propulsive energy and slamming)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from boat_gym.config import _Validated, param
from boat_gym.envs.env import BoatEnv
from boat_gym.envs.geometry import body_frame
from boat_gym.envs.randomize import document_reset_options
from boat_gym.envs.task import Task
from boat_gym.envs.vector import BoatVectorEnv

__all__ = ["WaypointConfig", "WaypointTask", "WaypointEnv", "WaypointVectorEnv"]


@dataclass(frozen=True)
class WaypointConfig(_Validated):
    """Waypoint task parameters."""

    num_waypoints: int = param(3, "", "waypoints per episode", 1, 50)
    leg_min: float = param(
        20.0, "m", "shortest distance between consecutive waypoints", 1.0, 1000.0
    )
    leg_max: float = param(35.0, "m", "longest distance between consecutive waypoints", 1.0, 1000.0)
    max_turn: float = param(
        1.0, "rad", "largest change of bearing from one leg to the next", 0.0, 3.1416
    )
    arrival_radius: float = param(
        4.0, "m", "a waypoint is reached within this distance", 0.1, 100.0
    )
    area_radius: float = param(
        200.0, "m", "the episode ends beyond this distance from the start", 10.0, 1e5
    )
    capsize_angle: float = param(
        70.0, "deg", "tilt of the deck that counts as capsizing", 10.0, 180.0
    )
    progress_weight: float = param(
        1.0, "1/m", "reward per metre of progress towards the waypoint", 0.0, 100.0
    )
    arrival_bonus: float = param(10.0, "", "reward for reaching a waypoint", 0.0, 1e4)
    action_cost: float = param(0.01, "", "cost per unit squared action per step", 0.0, 10.0)
    time_cost: float = param(0.01, "", "cost per step", 0.0, 10.0)
    energy_cost: float = param(
        0.0,
        "1/kJ",
        "cost per kJ of the engine's work (|thrust . velocity through the water| over the step)",
        0.0,
        100.0,
    )
    slamming_weight: float = param(
        0.0, "", "cost per step per unit of |F_slam| / (m g)", 0.0, 100.0
    )
    throttle_change_cost: float = param(
        0.0,
        "",
        "cost per unit of change of the applied throttle over the step (|delta throttle|: "
        "a swing from full ahead to full astern costs 2x this)",
        0.0,
        100.0,
    )
    sternway_cost: float = param(
        0.0,
        "s/m",
        "cost per step per m/s of sternway (max(-u, 0), u the forward speed through the water)",
        0.0,
        100.0,
    )
    braking_cost: float = param(
        0.0,
        "s/m",
        "cost per step per unit of astern throttle per m/s of headway (max(-throttle, 0) "
        "max(u, 0), the applied throttle, u the forward speed through the water)",
        0.0,
        100.0,
    )
    failure_penalty: float = param(10.0, "", "penalty for capsizing or leaving the area", 0.0, 1e4)
    initial_speed: tuple = param(
        (0.0, 0.0), "m/s", "range of the initial forward speed", 0.0, 30.0, length=2
    )


def _norm2(v: np.ndarray) -> np.ndarray:
    """``(B,)`` lengths of ``(B, 2)`` vectors (``np.linalg.norm(v, axis=1)``, with less overhead)."""
    return np.sqrt(v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1])


class WaypointTask(Task):
    config_cls = WaypointConfig
    obs_names = (
        "u (m/s)", "v (m/s)", "w (m/s)", "p (rad/s)", "q (rad/s)", "r (rad/s)",
        "sin roll", "cos roll", "sin pitch", "cos pitch", "sin yaw", "cos yaw",
        "target x body (m)", "target y body (m)", "target distance (m)",
        "next target x body (m)", "next target y body (m)",
        "throttle", "rudder",
    )  # fmt: skip
    reward_terms = (
        "progress", "arrival", "action", "time", "energy", "slamming", "throttle_change",
        "sternway", "braking", "failure",
    )  # fmt: skip

    def __init__(self, config: WaypointConfig, num_boats: int, physics) -> None:
        super().__init__(config, num_boats, physics)
        if config.leg_min > config.leg_max:
            raise ValueError(
                f"leg_min ({config.leg_min} m) must not exceed leg_max ({config.leg_max} m)"
            )
        K = config.num_waypoints
        self.waypoints = np.zeros((num_boats, K, 2))
        self.index = np.zeros(num_boats, dtype=np.int64)
        self.start = np.zeros((num_boats, 2))
        self.prev_dist = np.zeros(num_boats)
        self.energy = np.zeros(num_boats)  # kJ of propulsive work this episode
        self.current = np.zeros((num_boats, 2))  # m/s, world frame
        self.slam_sum = np.zeros(num_boats)  # sum over the steps of |F_slam| / (m g)
        self.steps = np.zeros(num_boats, dtype=np.int64)
        self.prev_throttle = np.zeros(num_boats)  # applied throttle at the last step
        self._rows = np.arange(num_boats)

    def reset(self, idx, rngs, world) -> None:
        c = self.config
        for b, rng in zip(idx, rngs, strict=True):
            yaw = float(rng.uniform(-np.pi, np.pi))
            pos = np.zeros(2)
            bearing = yaw + float(rng.uniform(-c.max_turn, c.max_turn))
            for k in range(c.num_waypoints):
                leg = float(rng.uniform(c.leg_min, c.leg_max))
                pos = pos + leg * np.array([np.cos(bearing), np.sin(bearing)])
                self.waypoints[b, k] = pos
                bearing += float(rng.uniform(-c.max_turn, c.max_turn))
            speed = float(rng.uniform(*c.initial_speed))
            self.place_level(
                world, np.array([b]), np.zeros((1, 2)), np.array([yaw]), np.array([speed])
            )
            self.start[b] = 0.0
            self.index[b] = 0
        self.prev_dist[idx] = self._distance(world)[idx]
        self.energy[idx] = 0.0
        self.current[idx] = world.boat_params(idx)["current"][:, :2]
        self.slam_sum[idx] = 0.0
        self.steps[idx] = 0
        self.prev_throttle[idx] = world.controls_applied()[idx, 0]

    def _current(self) -> np.ndarray:
        """``(B, 2)`` the waypoint each boat is heading for, m."""
        return self.waypoints[self._rows, np.minimum(self.index, self.config.num_waypoints - 1)]

    def _targets(self):
        K = self.config.num_waypoints
        nxt = self.waypoints[self._rows, np.minimum(self.index + 1, K - 1)]
        return self._current(), nxt

    def _distance(self, world) -> np.ndarray:
        return _norm2(self._current() - world.position()[:, :2])

    def observe(self, world) -> np.ndarray:
        base, R = self.base_observation(world)
        cur, nxt = self._targets()
        p = world.position()
        rel = np.zeros((self.num_boats, 2, 3))
        rel[:, 0, :2] = cur - p[:, :2]
        rel[:, 1, :2] = nxt - p[:, :2]
        last = self.index >= self.config.num_waypoints - 1
        rb = body_frame(R, rel)
        nxt_b = np.where(last[:, None], 0.0, rb[:, 1, :2])
        dist = _norm2(rel[:, 0, :2])
        return np.concatenate(
            [base, rb[:, 0, :2], dist[:, None], nxt_b, world.controls_applied()], axis=1
        ).astype(np.float32)

    def evaluate(self, world, actions):
        c = self.config
        self.update_motion(world)
        dist = self._distance(world)
        progress = c.progress_weight * (self.prev_dist - dist)
        arrived = dist <= c.arrival_radius
        arrival = arrived * c.arrival_bonus  # 0.0 where not arrived (bonus >= 0)
        finished = arrived & (self.index >= c.num_waypoints - 1)
        # advance the waypoint of boats that arrived (and are not done)
        adv = arrived & ~finished
        self.index[adv] += 1
        if adv.any():
            self.prev_dist = np.where(adv, self._distance(world), dist)
        else:
            self.prev_dist = dist
        capsized = self.capsized(world, c.capsize_angle)
        out = _norm2(world.position()[:, :2] - self.start) > c.area_radius
        blown = world.blown_up()
        failure = 0.0 - (capsized | out | blown) * c.failure_penalty
        a = np.asarray(actions)
        action = -c.action_cost * (a[:, 0] * a[:, 0] + a[:, 1] * a[:, 1])
        time = np.full(self.num_boats, -c.time_cost)
        forces = world.forces()
        # the engine's work over the control step, kJ: the magnitude of the
        # step-averaged thrust times the velocity through the water at the
        # step's end (over ground less the current); braking with the engine
        # costs as much as driving
        vel = world.velocity()
        rel = vel[:, :2] - self.current
        thrust = forces["thrust"]
        work = np.abs(thrust[:, 0] * rel[:, 0] + thrust[:, 1] * rel[:, 1])
        work *= self.physics.control_dt * 1e-3
        self.energy += work
        energy = -c.energy_cost * work
        mg = world.boat_mass() * world.physics.gravity
        f = forces["slamming"]
        slam = np.sqrt(f[:, 0] * f[:, 0] + f[:, 1] * f[:, 1] + f[:, 2] * f[:, 2])
        slam /= np.maximum(mg, 1e-9)
        self.slam_sum += slam
        self.steps += 1
        slamming = -c.slamming_weight * slam
        throttle = world.controls_applied()[:, 0]
        throttle_change = -c.throttle_change_cost * np.abs(throttle - self.prev_throttle)
        self.prev_throttle = throttle.copy()
        # sternway: the forward speed through the water (along the body x
        # axis, the observation's u less the current), negative
        fwd = world.rotation()[:, :, 0]
        u = fwd[:, 0] * rel[:, 0] + fwd[:, 1] * rel[:, 1] + fwd[:, 2] * vel[:, 2]
        sternway = -c.sternway_cost * np.maximum(-u, 0.0)
        # braking: astern throttle while making headway (the reversed thrust
        # is vectored too, so braking with the rudder over turns the boat the
        # other way)
        braking = -c.braking_cost * np.maximum(-throttle, 0.0) * np.maximum(u, 0.0)
        terms = {
            "progress": progress,
            "arrival": arrival,
            "action": action,
            "time": time,
            "energy": energy,
            "slamming": slamming,
            "throttle_change": throttle_change,
            "sternway": sternway,
            "braking": braking,
            "failure": failure,
        }
        # at zero weights energy, slamming, throttle_change, sternway and
        # braking are -0.0: -v0's rewards unchanged
        reward = progress + arrival + action + time + energy + slamming + throttle_change
        reward = reward + sternway + braking + failure
        reason = np.zeros(self.num_boats, dtype=np.int64)
        reason[finished] = 1
        reason[out] = 3
        reason[capsized] = 2
        reason[blown] = 4
        done = reason > 0
        return reward, terms, finished & ~blown, done, reason

    def markers(self, b: int) -> dict:
        wp = np.zeros((self.config.num_waypoints, 3))
        wp[:, :2] = self.waypoints[b]
        return {"waypoints": wp, "active_waypoint": int(self.index[b])}

    def task_info(self) -> dict:
        cur = self._current()
        return {
            "waypoint_index": self.index.copy(),
            "target": cur.copy(),
            "distance": self.prev_dist.copy(),
            "energy": self.energy.copy(),
            "mean_slamming": self.slam_sum / np.maximum(self.steps, 1),
        }


@document_reset_options
class WaypointEnv(BoatEnv):
    """
    ## Description

    Drive a motorboat through a sequence of waypoints on a simulated sea. The
    boat is a 6-DOF rigid body floating on an FFT ocean (Phillips spectrum)
    with a wave-particle wake; buoyancy, skin friction (ITTC-1957), pressure
    drag and slamming act on the immersed part of the hull mesh, and the
    engine pushes at the stern in the direction set by the rudder. Each
    waypoint lies 20-35 m beyond the previous one, within 1 rad of the
    previous leg's bearing.

    ## Action Space

    ``Box(-1, 1, (2,), float32)``: ``[throttle, rudder]``. Throttle +1 is full
    ahead, -1 full astern (``reverse_fraction`` of the thrust); rudder +1
    turns the bow to port (positive yaw, counter-clockwise seen from above).
    Both pass through slew-rate limits (``throttle_rate``, ``rudder_rate``).
    Values outside [-1, 1] are clipped to it; a NaN or infinite action raises
    ``ValueError``. With ``action_type="discrete"``: ``Discrete(15)``, index
    ``3 * i + j`` = throttle ``(-1, -0.5, 0, 0.5, 1)[i]``, rudder ``(-1, 0, 1)[j]``.

    ## Observation Space

    ``Box(-inf, inf, (19,), float32)`` (``obs_type="state"``):

    | idx | observation | unit |
    |-----|-------------|------|
    | 0-2 | body-frame velocity u (forward), v (port), w (up) | m/s |
    | 3-5 | body-frame angular rates p (roll), q (pitch), r (yaw) | rad/s |
    | 6-7 | sin, cos of roll | - |
    | 8-9 | sin, cos of pitch | - |
    | 10-11 | sin, cos of heading (yaw from world +x, east) | - |
    | 12-13 | current waypoint in the body frame (x forward, y port) | m |
    | 14 | distance to the current waypoint | m |
    | 15-16 | the waypoint after it, body frame (0 at the last) | m |
    | 17-18 | applied throttle and rudder | - |

    ``obs_type="pixels"`` gives ``uint8 (96, 96, 3)`` frames from the
    renderer; ``"dict"`` gives both (``{"state", "pixels"}``).

    ## Rewards

    Per step: ``progress`` = metres gained towards the current waypoint
    (x ``progress_weight``); ``arrival`` = ``arrival_bonus`` on reaching a
    waypoint; ``action`` = ``-action_cost |a|^2``; ``time`` = ``-time_cost``;
    ``failure`` = ``-failure_penalty`` on capsizing, leaving the area or a
    physics blow-up; ``energy`` = ``-energy_cost`` x the engine's work over
    the step in kJ (the magnitude of the step-averaged thrust dotted with the
    velocity through the water, over ground less the current: braking with
    the engine costs as much as driving); ``slamming`` =
    ``-slamming_weight |F_slam| / (m g)``; ``throttle_change`` =
    ``-throttle_change_cost |delta throttle|`` (the applied throttle's change
    over the step: swinging between ahead and astern costs, holding a setting
    does not); ``sternway`` = ``-sternway_cost max(-u, 0)`` (u the forward
    speed through the water, m/s: running stern first costs); ``braking`` =
    ``-braking_cost max(-throttle, 0) max(u, 0)`` (the applied throttle astern
    while the boat makes headway: braking with the engine costs). Each term is in
    ``info["reward_<term>"]``; ``info["energy"]`` (kJ, this episode) and
    ``info["mean_slamming"]`` are measured whatever the weights.

    -v0 charges neither energy nor slamming (both weights 0) and a small time
    cost (0.01 per step), on the WMO 4 default sea without current: full ahead
    along the line of sight is close to optimal, and a PID baseline
    (``boat_gym.baselines.LOSGuidance``) finishes every episode. -v1
    (``boat_gym.registration.WAYPOINT_V1``) makes the speed a choice:
    ``sea_state=5``, a current of 0.3-1.0 m/s in a random direction each
    episode (``randomization.current_speed``; not observed: it shows in the
    drift), ``time_cost=0.1`` (1 per second), ``energy_cost=0.1`` per kJ
    (full ahead at top speed costs ~0.17 per step), ``slamming_weight=0.5``
    ``throttle_change_cost=0.5`` (a swing from full ahead to full astern
    costs 1, ten steps' time), and ``arrival_bonus=25`` (finishing outweighs the energy a slow,
    unfinished episode saves). Its score is the episode return: faster legs
    cost energy and slamming, slower ones time, and the best speed depends on
    the leg's heading to the waves and the current.

    ## Starting State

    The boat floats level at its equilibrium height over the local surface at
    the origin, heading uniformly random, at rest (``initial_speed`` range).

    {RESET_OPTIONS}

    ## Episode End

    Terminated on reaching the last waypoint (``info["is_success"] = True``),
    capsizing (deck tilted beyond ``capsize_angle``), leaving the circle of
    ``area_radius`` around the start, or a physics blow-up;
    ``info["termination_reason"]`` is ``"success"``, ``"capsized"``,
    ``"out_of_area"`` or ``"physics_error"``. Truncated after
    ``max_episode_steps`` = 600 steps (60 s at the default 0.1 s control step).

    ## Arguments

    | keyword | default | unit | meaning |
    |---------|---------|------|---------|
    | render_mode | None | - | ``"rgb_array"`` |
    | config | None | - | YAML file under ``configs/env/`` with any keys below |
    | hull | ``"motorboat"`` | - | ``box``, ``wigley``, ``motorboat`` or a mesh path |
    | hull_params | {} | m | e.g. for ``box``: ``length``, ``beam``, ``depth`` |
    | mass | hull default (900 kg for the motorboat) | kg | boat mass |
    | sea_state | 4 (moderate) | - | WMO code 0-6 (0 = calm water exactly) |
    | sea | None | m, s, rad | a sea spectrum instead of sea_state's: ``{"spectrum": "jonswap" / "pm" / "phillips", "hs", "tp", "gamma", "direction", "spreading", "swell": {...}}``; randomised by ``randomization.sea_hs / sea_tp / sea_direction`` |
    | wind_speed / wind_direction | from sea_state / 0 | m/s, rad | the wind |
    | wake | True | - | wave-particle wake on / off, or a mapping of ``WakeConfig`` keys over ``WakeConfig.rl()`` (e.g. ``{"map_size": 30.0}``) |
    | num_waypoints, leg_min, leg_max, arrival_radius, ... | see ``WaypointConfig`` | | task |
    | physics | {} | | ``PhysicsConfig`` keys (``dt``, ``substeps``, coefficients) |
    | randomization | {} | | ``RandomizationConfig`` ranges |
    | obs_type / action_type | ``"state"`` / ``"continuous"`` | | modes |

    ## Version History

    * v0: initial release.
    * v1: WMO 5 sea, a random 0.3-1.0 m/s current, energy and slamming costs,
      a time cost of 1 per second, 25 per waypoint (same observations and
      actions as v0).
    """

    task_cls = WaypointTask


class WaypointVectorEnv(BoatVectorEnv):
    """Native vector env of ``boat_gym/Waypoint-v0`` (see :class:`WaypointEnv`)."""

    task_cls = WaypointTask
