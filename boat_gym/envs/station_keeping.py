"""boat_gym/StationKeeping-v0 (and -v1, the same task on the marine physics; -v2,
-v1 with the heading free; -v3, -v2 on a slighter sea): hold a position and heading
against a current and the waves of the wind (there is no wind force on the boat)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from boat_gym.config import _Validated, param
from boat_gym.envs.env import BoatEnv
from boat_gym.envs.geometry import body_frame, euler_from_quat
from boat_gym.envs.path_follow import wrap_angle
from boat_gym.envs.randomize import document_reset_options
from boat_gym.envs.task import Task, kernel_reward
from boat_gym.envs.vector import BoatVectorEnv

__all__ = [
    "StationKeepingConfig",
    "StationKeepingTask",
    "StationKeepingEnv",
    "StationKeepingVectorEnv",
]


@dataclass(frozen=True)
class StationKeepingConfig(_Validated):
    """Station-keeping task parameters."""

    current_speed: tuple = param(
        (0.2, 0.6), "m/s", "range of the task's water current (random direction; see Starting State)",
        0.0, 5.0, length=2,
    )  # fmt: skip
    heading_offset: float = param(
        0.2,
        "rad",
        "largest angle between the target heading and the upstream direction",
        0.0,
        3.1416,
    )
    initial_distance: tuple = param(
        (0.0, 5.0), "m", "range of the start's distance from the station", 0.0, 1e3, length=2
    )
    initial_heading_error: float = param(0.5, "rad", "largest initial heading error", 0.0, 3.1416)
    station_radius: float = param(
        3.0, "m", "success: within this distance of the station", 0.1, 100.0
    )
    heading_tolerance: float = param(
        0.35, "rad", "success: within this heading error", 0.01, 3.1416
    )
    hold_time: float = param(
        20.0, "s", "success: inside both tolerances for this long, without a break", 0.0, 1e4
    )
    area_radius: float = param(
        50.0, "m", "the episode ends beyond this distance from the station", 1.0, 1e5
    )
    capsize_angle: float = param(
        70.0, "deg", "tilt of the deck that counts as capsizing", 10.0, 180.0
    )
    position_weight: float = param(
        1.0, "", "reward per step at the station (exp kernel)", 0.0, 100.0
    )
    position_scale: float = param(
        4.0, "m", "width of the position kernel exp(-(d/scale)^2)", 0.1, 1e3
    )
    heading_weight: float = param(
        0.5, "", "reward per step on the target heading (exp kernel)", 0.0, 100.0
    )
    heading_scale: float = param(
        0.4, "rad", "width of the heading kernel exp(-(e/scale)^2)", 0.01, 10.0
    )
    distance_cost: float = param(
        0.0, "1/m",
        "cost per step per m of distance to the station (beside the position kernel, which is "
        "flat a few position_scale away)",
        0.0, 100.0,
    )  # fmt: skip
    heading_error_cost: float = param(
        0.0, "1/rad",
        "cost per step per rad of |heading error| (beside the heading kernel, which is flat a "
        "few heading_scale off)",
        0.0, 100.0,
    )  # fmt: skip
    inside_bonus: float = param(
        0.0, "", "reward per step while within station_radius and heading_tolerance", 0.0, 100.0
    )
    hold_bonus: float = param(
        0.0, "",
        "reward per step while inside both tolerances, times the unbroken hold so far over "
        "hold_time (capped at 1): a break of the hold forfeits it",
        0.0, 100.0,
    )  # fmt: skip
    effort_cost: float = param(0.05, "", "cost per unit squared action per step", 0.0, 10.0)
    failure_penalty: float = param(
        50.0, "", "penalty for capsizing, leaving the area or a blow-up", 0.0, 1e4
    )


class StationKeepingTask(Task):
    config_cls = StationKeepingConfig
    obs_names = (
        "u (m/s)", "v (m/s)", "w (m/s)", "p (rad/s)", "q (rad/s)", "r (rad/s)",
        "sin roll", "cos roll", "sin pitch", "cos pitch", "sin yaw", "cos yaw",
        "station x body (m)", "station y body (m)", "station distance (m)",
        "sin heading error", "cos heading error", "throttle", "rudder",
    )  # fmt: skip
    reward_terms = ("position", "heading", "inside", "effort", "failure")

    def __init__(self, config: StationKeepingConfig, num_boats: int, physics) -> None:
        super().__init__(config, num_boats, physics)
        for name in ("current_speed", "initial_distance"):
            lo, hi = getattr(config, name)
            if lo > hi:
                raise ValueError(f"{name} must be an increasing range, got {(lo, hi)}")
        self.station = np.zeros((num_boats, 2))  # m, world
        self.target_heading = np.zeros(num_boats)  # rad
        self.hold_steps = np.zeros(num_boats, dtype=np.int64)
        self.distance = np.zeros(num_boats)
        self.heading_error = np.zeros(num_boats)

    def reset(self, idx, rngs, world) -> None:
        c = self.config
        idx = np.asarray(idx, dtype=np.int64)
        n = len(idx)
        xy, yaw = np.zeros((n, 2)), np.zeros(n)
        for j, (b, rng) in enumerate(zip(idx, rngs, strict=True)):
            cur = world.boat_params([b])["current"][0]
            ang = float(rng.uniform(-np.pi, np.pi))
            speed = float(rng.uniform(*c.current_speed))
            if not np.any(cur):
                # no current from the domain randomisation: the task's own
                cur = speed * np.array([np.cos(ang), np.sin(ang)])
                self._set_current(world, int(b), cur)
            upstream = float(np.arctan2(-cur[1], -cur[0])) if np.any(cur) else ang
            self.target_heading[b] = wrap_angle(
                upstream + rng.uniform(-c.heading_offset, c.heading_offset)
            )
            dist = float(rng.uniform(*c.initial_distance))
            bearing = float(rng.uniform(-np.pi, np.pi))
            xy[j] = dist * np.array([np.cos(bearing), np.sin(bearing)])
            yaw[j] = self.target_heading[b] + rng.uniform(
                -c.initial_heading_error, c.initial_heading_error
            )
            self.station[b] = 0.0
        self.place_level(world, idx, xy, yaw)
        self.hold_steps[idx] = 0
        self._errors(world)

    @staticmethod
    def _set_current(world, b: int, current: np.ndarray) -> None:
        """Change boat ``b``'s current, keeping its other (randomised) parameters."""
        world.update_boat_params([b], current=current)

    def _errors(self, world) -> None:
        d = self.station - world.position()[:, :2]
        self.distance = np.linalg.norm(d, axis=1)
        yaw = euler_from_quat(world.orientation())[:, 2]
        self.heading_error = wrap_angle(self.target_heading - yaw)

    def observe(self, world) -> np.ndarray:
        base, R = self.base_observation(world)
        rel = np.zeros((self.num_boats, 3))
        rel[:, :2] = self.station - world.position()[:, :2]
        rb = body_frame(R, rel)
        he = self.heading_error
        return np.concatenate(
            [base, rb[:, :2], self.distance[:, None], np.sin(he)[:, None], np.cos(he)[:, None],
             world.controls_applied()],
            axis=1,
        ).astype(np.float32)  # fmt: skip

    def evaluate(self, world, actions):
        c = self.config
        self.update_motion(world)
        self._errors(world)
        position = kernel_reward(
            self.distance, c.position_weight, c.position_scale, c.distance_cost
        )
        heading = kernel_reward(
            self.heading_error, c.heading_weight, c.heading_scale, c.heading_error_cost
        )
        effort = -c.effort_cost * np.sum(np.asarray(actions) ** 2, axis=1)
        inside = (self.distance <= c.station_radius) & (
            np.abs(self.heading_error) <= c.heading_tolerance
        )
        self.hold_steps = np.where(inside, self.hold_steps + 1, 0)
        hold_s = self.hold_steps * self.physics.control_dt  # unbroken hold, this step included
        held_share = np.minimum(hold_s / max(c.hold_time, 1e-9), 1.0)
        bonus = np.where(inside, c.inside_bonus + c.hold_bonus * held_share, 0.0)
        capsized = self.capsized(world, c.capsize_angle)
        out = self.distance > c.area_radius
        blown = world.blown_up()
        failed = capsized | out | blown
        failure = np.where(failed, -c.failure_penalty, 0.0)
        terms = {
            "position": position, "heading": heading, "inside": bonus, "effort": effort,
            "failure": failure,
        }  # fmt: skip
        reward = position + heading + bonus + effort + failure
        reason = np.zeros(self.num_boats, dtype=np.int64)
        reason[out] = 3
        reason[capsized] = 2
        reason[blown] = 4
        held = hold_s >= c.hold_time - 1e-9
        return reward, terms, held & ~failed, reason > 0, reason

    def markers(self, b: int) -> dict:
        x, y = self.station[b]
        return {"station": (float(x), float(y), float(self.config.station_radius))}

    def task_info(self) -> dict:
        return {
            "station": self.station.copy(),
            "target_heading": self.target_heading.copy(),
            "distance": self.distance.copy(),
            "heading_error": self.heading_error.copy(),
            "hold_time": self.hold_steps * self.physics.control_dt,
        }


@document_reset_options
class StationKeepingEnv(BoatEnv):
    """
    ## Description

    Hold a motorboat on a station (a point and a heading) against a water
    current, the wind's waves and the boat's own wake, using only its stern
    engine (throttle and rudder: the boat is under-actuated, it has no side
    thrust). The 6-DOF hull-water simulation is that of Waypoint-v0; the
    current enters the drag forces as the velocity of the water.

    Unless the domain randomisation already set one (``randomization=
    {"current_speed": ...}`` or ``reset(options={"current": ...})``), every
    episode draws a current of ``current_speed`` m/s (default 0.2-0.6) in a
    random direction. Because the boat cannot push sideways, the target
    heading faces the current (upstream) within ``heading_offset`` rad; with
    zero action the boat drifts off at the current's speed.

    ## Action Space

    ``Box(-1, 1, (2,), float32)``: ``[throttle, rudder]`` as in Waypoint-v0.
    With ``action_type="discrete"``: ``Discrete(15)`` as in Waypoint-v0.

    ## Observation Space

    ``Box(-inf, inf, (19,), float32)`` (``obs_type="state"``):

    | idx | observation | unit |
    |-----|-------------|------|
    | 0-2 | body-frame velocity (over ground) u, v, w | m/s |
    | 3-5 | body-frame angular rates p, q, r | rad/s |
    | 6-11 | sin, cos of roll, pitch and heading | - |
    | 12-13 | the station in the body frame (x forward, y port) | m |
    | 14 | distance to the station | m |
    | 15-16 | sin, cos of the heading error (target minus heading; + turn to port) | - |
    | 17-18 | applied throttle and rudder | - |

    The current is not observed (it shows in the drift). ``obs_type="pixels"``
    / ``"dict"`` as in Waypoint-v0.

    ## Rewards

    Per step: ``position`` = ``position_weight exp(-(d / position_scale)^2)
    - distance_cost d`` (d: distance to the station, m); ``heading`` =
    ``heading_weight exp(-(e / heading_scale)^2) - heading_error_cost |e|``
    (e: heading error, rad); ``inside`` = ``inside_bonus + hold_bonus
    min(h / hold_time, 1)`` while within both success tolerances (h: the
    unbroken hold so far, s, this step included), else 0 (the three costs
    and both bonuses are 0 in -v0 and -v1, so those rewards are the kernels
    alone; -v2 sets ``distance_cost`` 0.05, ``inside_bonus`` 0.5,
    ``hold_bonus`` 1, ``position_scale`` 3 and ``heading_weight`` 0);
    ``effort`` =
    ``-effort_cost |a|^2``; ``failure`` = ``-failure_penalty`` on capsizing,
    leaving the ``area_radius`` circle or a physics blow-up. With the default
    (zero) costs the tracking terms are positive, so ending the episode early
    never pays. Each term is
    in ``info["reward_<term>"]``.

    ## Starting State

    The station is at the origin. The boat floats level, at rest, at a
    distance of ``initial_distance`` m (0-5) in a random direction, heading
    within ``initial_heading_error`` rad of the target heading.

    {RESET_OPTIONS}

    A ``current`` option replaces the task's own current draw.

    ## Episode End

    No success termination: the boat holds station until truncation after
    ``max_episode_steps`` = 600 steps (60 s at the default 0.1 s control
    step). ``info["is_success"]`` is True while the boat has been within
    ``station_radius`` (3 m) of the station and ``heading_tolerance``
    (0.35 rad) of the target heading without a break for at least
    ``hold_time`` s (20 s); its value at truncation is the episode's verdict
    (held for the last 20 s). Terminated on capsizing (``"capsized"``),
    leaving the area (``"out_of_area"``) or a physics blow-up
    (``"physics_error"``). ``info`` also carries ``station``,
    ``target_heading``, ``distance``, ``heading_error`` and ``hold_time`` (s).

    ## Arguments

    | keyword | default | unit | meaning |
    |---------|---------|------|---------|
    | render_mode | None | - | ``"rgb_array"`` |
    | config | None | - | YAML file (``configs/env/station_keeping.yaml``) with any keys below |
    | sea / boat keys | as Waypoint-v0 | | ``sea_state`` (3), ``wind_speed``, ``wake``, ``hull``, ``mass``, ... |
    | current_speed | (0.2, 0.6) | m/s | the task's current range (``(0, 0)``: none) |
    | heading_offset | 0.2 | rad | target heading off the upstream direction |
    | station_radius, heading_tolerance, hold_time | 3, 0.35, 20 | m, rad, s | success |
    | position_weight, position_scale, heading_weight, ... | see ``StationKeepingConfig`` | | reward |
    | physics | {} | | ``PhysicsConfig`` keys |
    | randomization | {} | | ``RandomizationConfig`` ranges |
    | obs_type / action_type | ``"state"`` / ``"continuous"`` | | modes |

    ## Version History

    * v0: initial release.
    * v1: the marine physics (``boat_gym.registration.MARINE_PHYSICS``:
      crossflow drag in sway and yaw, transom drag in sternway); the task
      unchanged.
    * v2: -v1 with the heading free (``heading_tolerance`` 3.1416, so any
      heading counts; ``heading_weight`` 0): success is ``station_radius``
      alone, held for ``hold_time``. A single-screw boat without side thrust
      holds a mark by weathervaning, at the heading the current and the
      waves let it hold; at a heading fixed within 0.35 rad of upstream a
      policy held station and heading in 0.56 of the episodes after 9e6
      steps, the DP baseline in 0.10. The target heading (upstream within
      ``heading_offset``) stays in the observation as advice. The reward is
      -v1's training shaping (see Rewards): a kernel as wide as the station
      radius, a linear distance cost, the bonuses inside the circle.
    * v3: -v2 on a slight sea (``sea_state`` 3, Hs 0.875 m) instead of a
      moderate one (4, Hs 1.875 m). In -v2's sea every wave surges the 5 m
      boat by metres and the best policy found holds the 3 m circle for the
      last 20 s in 0.78 of the episodes (the DP baseline 0.40); the same
      policy holds it in 0.90 at sea state 3 and 0.35 at 5. -v2 stays the
      harder task.
    """

    task_cls = StationKeepingTask


class StationKeepingVectorEnv(BoatVectorEnv):
    """Native vector env of ``boat_gym/StationKeeping-v0`` (see :class:`StationKeepingEnv`)."""

    task_cls = StationKeepingTask
