"""boat_gym/Seakeeping-v0 (and -v1, the same task on the marine physics): hold a
course and speed through rough head or quartering seas."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from boat_gym.config import _Validated, param
from boat_gym.envs.env import BoatEnv
from boat_gym.envs.geometry import euler_from_quat
from boat_gym.envs.path_follow import wrap_angle
from boat_gym.envs.randomize import document_reset_options
from boat_gym.envs.task import Task, kernel_reward
from boat_gym.envs.vector import BoatVectorEnv

__all__ = [
    "SeakeepingConfig",
    "SeakeepingTask",
    "SeakeepingEnv",
    "SeakeepingVectorEnv",
    "DEFAULT_SEA_STATE",
]

#: the env's default WMO sea state (the other envs default to SeaConfig's 4)
DEFAULT_SEA_STATE = 5


@dataclass(frozen=True)
class SeakeepingConfig(_Validated):
    """Seakeeping task parameters."""

    #: env defaults of this task, below the config file and the keywords
    env_defaults: ClassVar[dict] = {"sea_state": DEFAULT_SEA_STATE}

    sea_angles: tuple = param(
        (0.0, 135.0), "deg",
        "angles of the commanded course off head seas, one drawn per episode (0 head, 45 bow "
        "quartering, 90 beam, 135 stern quartering, 180 following), to port or starboard at random",
        0.0, 180.0,
    )  # fmt: skip
    speed: tuple = param((3.0, 6.0), "m/s", "range of the commanded speed", 0.0, 30.0, length=2)
    initial_heading_error: float = param(0.1, "rad", "largest initial heading error", 0.0, 3.1416)
    capsize_angle: float = param(
        70.0, "deg", "tilt of the deck that counts as capsizing", 10.0, 180.0
    )
    course_weight: float = param(1.0, "", "reward per step on course (exp kernel)", 0.0, 100.0)
    course_scale: float = param(
        0.3, "rad", "width of the course kernel exp(-(e/scale)^2)", 0.01, 10.0
    )
    course_error_cost: float = param(
        0.0, "1/rad",
        "cost per step per rad of |course error| (beside the kernel, which is flat far off the "
        "course: without it a boat knocked 1 rad off course feels no pull back)",
        0.0, 100.0,
    )  # fmt: skip
    speed_weight: float = param(
        1.0, "", "reward per step at the commanded speed (exp kernel)", 0.0, 100.0
    )
    speed_scale: float = param(
        1.0, "m/s", "width of the speed kernel exp(-(e/scale)^2)", 0.01, 100.0
    )
    speed_error_cost: float = param(
        0.0, "s/m",
        "cost per step per m/s of |speed error| (beside the kernel, which is flat far from the "
        "command: without it a boat stopped 5 m/s short of the command feels no pull to go)",
        0.0, 100.0,
    )  # fmt: skip
    slamming_weight: float = param(
        2.0, "", "cost per step per unit of |F_slam| / (m g)", 0.0, 100.0
    )
    vertical_accel_weight: float = param(
        1.0, "", "cost per step per unit of (a_z / g)^2", 0.0, 100.0
    )
    roll_weight: float = param(1.0, "1/rad^2", "cost per step per rad^2 of roll", 0.0, 100.0)
    action_cost: float = param(0.01, "", "cost per unit squared action per step", 0.0, 10.0)
    failure_penalty: float = param(50.0, "", "penalty for capsizing or a physics blow-up", 0.0, 1e4)
    success_course_error: float = param(
        0.15, "rad", "success: mean |course error| below this", 0.0, 3.1416
    )
    success_speed_error: float = param(
        1.0, "m/s", "success: mean |speed error| below this", 0.0, 30.0
    )
    success_slamming: float = param(0.15, "", "success: mean |F_slam| / (m g) below this", 0.0, 1e3)
    success_min_time: float = param(
        30.0, "s", "success is judged after at least this long", 0.0, 1e5
    )
    course_marker_length: float = param(
        400.0, "m", "length of the commanded-course marker line", 1.0, 1e5
    )


class SeakeepingTask(Task):
    config_cls = SeakeepingConfig
    obs_names = (
        "u (m/s)", "v (m/s)", "w (m/s)", "p (rad/s)", "q (rad/s)", "r (rad/s)",
        "sin roll", "cos roll", "sin pitch", "cos pitch", "sin yaw", "cos yaw",
        "course error (rad)", "speed error (m/s)", "commanded speed (m/s)",
        "sin wave direction body", "cos wave direction body",
        "vertical acceleration (m/s^2)", "slamming / (m g)", "throttle", "rudder",
    )  # fmt: skip
    reward_terms = ("course", "speed", "slamming", "vertical_accel", "roll", "action", "failure")

    def __init__(self, config: SeakeepingConfig, num_boats: int, physics) -> None:
        super().__init__(config, num_boats, physics)
        if len(config.sea_angles) == 0:
            raise ValueError("sea_angles must list at least one angle in [0, 180] deg")
        if config.speed[0] > config.speed[1]:
            raise ValueError(f"speed must be an increasing range (m/s), got {config.speed}")
        self.course = np.zeros(num_boats)  # rad, commanded heading
        self.command_speed = np.zeros(num_boats)  # m/s
        self.wave_direction = np.zeros(num_boats)  # rad, where the waves travel towards
        self.sea_angle = np.zeros(num_boats)  # rad, commanded course off head seas (signed)
        self.start = np.zeros((num_boats, 2))
        self.course_error = np.zeros(num_boats)
        self.speed_error = np.zeros(num_boats)
        self.slamming = np.zeros(num_boats)  # |F_slam| / (m g)
        self.sums = np.zeros((num_boats, 3))  # |course error|, |speed error|, slamming
        self.steps = np.zeros(num_boats, dtype=np.int64)

    @staticmethod
    def _wave_directions(world) -> np.ndarray:
        """Direction (rad) each boat's ambient waves travel towards (the wind's; 0 on calm water)."""
        wd = world.water.ambient.wind_direction
        return np.asarray(wd, dtype=np.float64)[world.water.ambient_index_np]

    def reset(self, idx, rngs, world) -> None:
        c = self.config
        idx = np.asarray(idx, dtype=np.int64)
        waves = self._wave_directions(world)
        angles = np.radians(np.asarray(c.sea_angles, dtype=np.float64))
        yaw, speed = np.zeros(len(idx)), np.zeros(len(idx))
        for j, (b, rng) in enumerate(zip(idx, rngs, strict=True)):
            side = 1.0 if rng.uniform() < 0.5 else -1.0
            self.sea_angle[b] = side * angles[int(rng.integers(len(angles)))]
            self.wave_direction[b] = waves[b]
            # head seas: the bow points against the waves' travel
            self.course[b] = wrap_angle(waves[b] + np.pi + self.sea_angle[b])
            self.command_speed[b] = float(rng.uniform(*c.speed))
            yaw[j] = self.course[b] + rng.uniform(-c.initial_heading_error, c.initial_heading_error)
            speed[j] = self.command_speed[b]
        self.place_level(world, idx, np.zeros((len(idx), 2)), yaw, speed)
        self.start[idx] = world.position()[idx, :2]
        self.sums[idx] = 0.0
        self.steps[idx] = 0
        self._measure(world)

    def _measure(self, world) -> None:
        yaw = euler_from_quat(world.orientation())[:, 2]
        self.course_error = wrap_angle(self.course - yaw)
        self.speed_error = self.command_speed - np.linalg.norm(world.velocity()[:, :2], axis=1)
        mg = world.boat_mass() * world.physics.gravity
        self.slamming = np.linalg.norm(world.forces()["slamming"], axis=1) / np.maximum(mg, 1e-9)

    def observe(self, world) -> np.ndarray:
        base, _ = self.base_observation(world)
        yaw = euler_from_quat(world.orientation())[:, 2]
        rel = self.wave_direction - yaw
        cols = [self.course_error, self.speed_error, self.command_speed, np.sin(rel), np.cos(rel),
                self.vertical_accel, self.slamming]  # fmt: skip
        return np.concatenate(
            [base, np.stack(cols, axis=1), world.controls_applied()], axis=1
        ).astype(np.float32)

    def evaluate(self, world, actions):
        c = self.config
        self.update_motion(world)
        self._measure(world)
        roll = euler_from_quat(world.orientation())[:, 0]
        g = world.physics.gravity
        course = kernel_reward(
            self.course_error, c.course_weight, c.course_scale, c.course_error_cost
        )
        speed = kernel_reward(self.speed_error, c.speed_weight, c.speed_scale, c.speed_error_cost)
        slamming = -c.slamming_weight * self.slamming
        vacc = -c.vertical_accel_weight * (self.vertical_accel / g) ** 2
        roll_t = -c.roll_weight * roll**2
        action = -c.action_cost * np.sum(np.asarray(actions) ** 2, axis=1)
        capsized = self.capsized(world, c.capsize_angle)
        blown = world.blown_up()
        failure = np.where(capsized | blown, -c.failure_penalty, 0.0)
        terms = {
            "course": course, "speed": speed, "slamming": slamming, "vertical_accel": vacc,
            "roll": roll_t, "action": action, "failure": failure,
        }  # fmt: skip
        reward = course + speed + slamming + vacc + roll_t + action + failure
        self.steps += 1
        self.sums += np.stack(
            [np.abs(self.course_error), np.abs(self.speed_error), self.slamming], axis=1
        )
        mean = self.sums / self.steps[:, None]
        ok = (
            (self.steps * self.physics.control_dt >= c.success_min_time - 1e-9)
            & (mean[:, 0] <= c.success_course_error)
            & (mean[:, 1] <= c.success_speed_error)
            & (mean[:, 2] <= c.success_slamming)
        )
        reason = np.zeros(self.num_boats, dtype=np.int64)
        reason[capsized] = 2
        reason[blown] = 4
        return reward, terms, ok & ~(capsized | blown), reason > 0, reason

    def markers(self, b: int) -> dict:
        s = np.linspace(0.0, self.config.course_marker_length, 41)
        d = np.array([np.cos(self.course[b]), np.sin(self.course[b])])
        return {"path": self.start[b] + s[:, None] * d}

    def task_info(self) -> dict:
        mean = self.sums / np.maximum(self.steps, 1)[:, None]
        return {
            "commanded_course": self.course.copy(),
            "commanded_speed": self.command_speed.copy(),
            "sea_angle": self.sea_angle.copy(),
            "course_error": self.course_error.copy(),
            "speed_error": self.speed_error.copy(),
            "slamming": self.slamming.copy(),
            "vertical_accel": self.vertical_accel.copy(),
            "mean_course_error": mean[:, 0].copy(),
            "mean_speed_error": mean[:, 1].copy(),
            "mean_slamming": mean[:, 2].copy(),
        }


@document_reset_options
class SeakeepingEnv(BoatEnv):
    """
    ## Description

    Hold a commanded course and speed through rough seas while keeping the
    ride comfortable: little slamming, low vertical acceleration, little
    roll. Every episode commands a course at one of ``sea_angles`` off head
    seas (0 deg: the bow into the oncoming waves; 135 deg: stern quartering
    seas, the waves from 45 deg off the stern), to port or starboard at
    random, relative to the direction the waves travel (the wind's,
    ``wind_direction``, which ``randomization`` or reset options may vary),
    and a speed in ``speed`` m/s. The default sea is rougher than the other
    envs': ``sea_state`` 5, rough (about 3.25 m significant wave height), unless the
    keywords or the config file say otherwise. On calm water the course is
    relative to +x.

    ## Action Space

    ``Box(-1, 1, (2,), float32)``: ``[throttle, rudder]`` as in Waypoint-v0.
    With ``action_type="discrete"``: ``Discrete(15)`` as in Waypoint-v0.

    ## Observation Space

    ``Box(-inf, inf, (21,), float32)`` (``obs_type="state"``):

    | idx | observation | unit |
    |-----|-------------|------|
    | 0-2 | body-frame velocity u, v, w | m/s |
    | 3-5 | body-frame angular rates p, q, r | rad/s |
    | 6-11 | sin, cos of roll, pitch and heading | - |
    | 12 | course error: commanded course minus heading, in [-pi, pi) (+: turn to port) | rad |
    | 13 | speed error: commanded minus horizontal speed over ground | m/s |
    | 14 | commanded speed | m/s |
    | 15-16 | sin, cos of the waves' travel direction relative to the heading | - |
    | 17 | vertical acceleration of the centre of mass (over the last control step) | m/s^2 |
    | 18 | slamming force magnitude over the boat's weight, ``|F_slam| / (m g)`` | - |
    | 19-20 | applied throttle and rudder | - |

    ## Rewards

    Per step: ``course`` = ``course_weight exp(-(e_c / course_scale)^2) -
    course_error_cost |e_c|`` (``course_error_cost`` 0 in -v0, 0.5 in -v1);
    ``speed`` = ``speed_weight exp(-(e_v / speed_scale)^2) - speed_error_cost |e_v|``
    (``speed_error_cost`` 0 in -v0, 0.25 in -v1); ``slamming`` =
    ``-slamming_weight |F_slam| / (m g)``; ``vertical_accel`` =
    ``-vertical_accel_weight (a_z / g)^2``; ``roll`` = ``-roll_weight roll^2``
    (rad); ``action`` = ``-action_cost |a|^2``; ``failure`` =
    ``-failure_penalty`` on capsizing or a physics blow-up. Each term is in
    ``info["reward_<term>"]``.

    ## Starting State

    The boat floats level at the origin, heading within
    ``initial_heading_error`` rad of the commanded course, moving at the
    commanded speed.

    {RESET_OPTIONS}

    The commanded course is relative to the waves, so it follows ``wind_direction``.

    ## Episode End

    No success termination: the episode runs to truncation after
    ``max_episode_steps`` = 600 steps (60 s at the default 0.1 s control
    step), unless the boat capsizes (``"capsized"``) or the physics blows up
    (``"physics_error"``). ``info["is_success"]`` is True once at least
    ``success_min_time`` s (30) have passed and the episode's means so far
    are below the thresholds: ``|course error|`` <= ``success_course_error``
    (0.15 rad), ``|speed error|`` <= ``success_speed_error`` (1 m/s) and
    ``|F_slam| / (m g)`` <= ``success_slamming`` (0.15); its value at
    truncation is the episode's verdict. ``info`` also carries the commanded
    course and speed, ``sea_angle``, the current errors, ``slamming``,
    ``vertical_accel`` and the running means.

    ## Arguments

    | keyword | default | unit | meaning |
    |---------|---------|------|---------|
    | render_mode | None | - | ``"rgb_array"`` |
    | config | None | - | YAML file (``configs/env/seakeeping.yaml``) with any keys below |
    | sea_state | 5 (rough) | - | WMO code 0-6 (this env's default) |
    | other sea / boat keys | as Waypoint-v0 | | ``wind_speed``, ``wind_direction``, ``wake``, ``hull``, ``mass``, ... |
    | sea_angles | (0, 135) | deg | commanded course off head seas |
    | speed | (3, 6) | m/s | commanded speed range |
    | success_course_error, success_speed_error, success_slamming | 0.15, 1, 0.15 | rad, m/s, - | success |
    | course_weight, speed_weight, slamming_weight, ... | see ``SeakeepingConfig`` | | reward |
    | physics | {} | | ``PhysicsConfig`` keys |
    | randomization | {} | | ``RandomizationConfig`` ranges |
    | obs_type / action_type | ``"state"`` / ``"continuous"`` | | modes |

    ## Version History

    * v0: initial release.
    """

    task_cls = SeakeepingTask


class SeakeepingVectorEnv(BoatVectorEnv):
    """Native vector env of ``boat_gym/Seakeeping-v0`` (see :class:`SeakeepingEnv`)."""

    task_cls = SeakeepingTask
