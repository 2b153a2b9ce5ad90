"""boat_gym/PathFollow-v0 (and -v1, the same task on the marine physics): follow a
smooth random path with small cross-track error."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from boat_gym.config import _Validated, param
from boat_gym.envs.env import BoatEnv
from boat_gym.envs.geometry import body_frame, euler_from_quat
from boat_gym.envs.randomize import document_reset_options
from boat_gym.envs.task import Task
from boat_gym.envs.vector import BoatVectorEnv

__all__ = ["PathFollowConfig", "PathFollowTask", "PathFollowEnv", "PathFollowVectorEnv"]


def wrap_angle(a):
    """Angles wrapped to [-pi, pi)."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


@dataclass(frozen=True)
class PathFollowConfig(_Validated):
    """Path-following task parameters."""

    path_length: float = param(150.0, "m", "arc length of the path", 10.0, 5000.0)
    path_spacing: float = param(1.0, "m", "distance between the path's polyline points", 0.1, 20.0)
    path_modes: int = param(3, "", "sine components of the path's curvature", 1, 10)
    max_curvature: float = param(
        0.03, "1/m", "largest curvature of the path (1 / turn radius)", 0.0, 1.0
    )
    wavelength: tuple = param(
        (60.0, 200.0), "m", "range of the curvature components' wavelengths", 1.0, 1e4, length=2
    )
    lookahead: tuple = param(
        (5.0, 15.0, 30.0),
        "m",
        "arc distances ahead of the closest point that are observed",
        0.0,
        1000.0,
        length=3,
    )
    initial_offset: float = param(
        2.0, "m", "largest lateral offset of the start from the path", 0.0, 100.0
    )
    initial_heading_error: float = param(
        0.3, "rad", "largest heading error to the path tangent at the start", 0.0, 3.1416
    )
    initial_speed: tuple = param(
        (0.0, 0.0), "m/s", "range of the initial forward speed", 0.0, 30.0, length=2
    )
    end_tolerance: float = param(
        2.0, "m", "the end is reached within this arc length of it", 0.0, 100.0
    )
    success_cross_track: float = param(
        2.0, "m", "success: mean |cross-track error| over the episode below this", 0.0, 100.0
    )
    max_cross_track: float = param(
        20.0, "m", "the episode ends beyond this distance from the path", 1.0, 1e4
    )
    search_back: float = param(
        5.0, "m", "closest-point search: arc length behind the last one", 0.0, 1e3
    )
    search_ahead: float = param(
        25.0, "m", "closest-point search: arc length ahead of the last one", 1.0, 1e3
    )
    capsize_angle: float = param(
        70.0, "deg", "tilt of the deck that counts as capsizing", 10.0, 180.0
    )
    progress_weight: float = param(
        1.0, "1/m", "reward per metre of progress along the path", 0.0, 100.0
    )
    cross_track_weight: float = param(
        0.05, "1/m", "cost per metre of |cross-track error| per step", 0.0, 100.0
    )
    cross_track_clip: float = param(
        10.0, "m", "the cross-track cost stops growing beyond this", 0.1, 1e4
    )
    heading_weight: float = param(0.05, "", "cost per step of 1 - cos(heading error)", 0.0, 100.0)
    action_cost: float = param(0.01, "", "cost per unit squared action per step", 0.0, 10.0)
    completion_bonus: float = param(20.0, "", "reward for reaching the end successfully", 0.0, 1e4)
    failure_penalty: float = param(
        10.0, "", "penalty for capsizing, leaving the path or a blow-up", 0.0, 1e4
    )


class PathFollowTask(Task):
    config_cls = PathFollowConfig
    obs_names = (
        "u (m/s)", "v (m/s)", "w (m/s)", "p (rad/s)", "q (rad/s)", "r (rad/s)",
        "sin roll", "cos roll", "sin pitch", "cos pitch", "sin yaw", "cos yaw",
        "cross-track error (m)", "heading error (rad)",
        "look-ahead 1 x body (m)", "look-ahead 1 y body (m)",
        "look-ahead 2 x body (m)", "look-ahead 2 y body (m)",
        "look-ahead 3 x body (m)", "look-ahead 3 y body (m)",
        "remaining path length (m)", "throttle", "rudder",
    )  # fmt: skip
    reward_terms = ("progress", "cross_track", "heading", "action", "completion", "failure")

    def __init__(self, config: PathFollowConfig, num_boats: int, physics) -> None:
        super().__init__(config, num_boats, physics)
        if config.wavelength[0] > config.wavelength[1]:
            raise ValueError(f"wavelength must be an increasing range (m), got {config.wavelength}")
        self.num_segments = max(1, int(round(config.path_length / config.path_spacing)))
        self.ds = config.path_length / self.num_segments  # m, exact segment length
        K = self.num_segments + 1
        self.points = np.zeros((num_boats, K, 2))  # m, world
        self.tangent = np.zeros((num_boats, K - 1))  # rad, heading of each segment
        self.s = np.zeros(num_boats)  # m, arc length of the closest point
        self.xte = np.zeros(num_boats)  # m, signed cross-track error (+: boat to port of the path)
        self.heading_error = np.zeros(num_boats)  # rad, tangent - yaw
        self.xte_sum = np.zeros(num_boats)  # m, sum of |xte| over the steps
        self.steps = np.zeros(num_boats, dtype=np.int64)
        self.completed = np.zeros(num_boats, dtype=bool)

    # ------------------------------------------------------------------ reset
    def reset(self, idx, rngs, world) -> None:
        c = self.config
        n = self.num_segments
        s_mid = (np.arange(n) + 0.5) * self.ds
        xy0 = np.zeros((len(idx), 2))
        yaw0 = np.zeros(len(idx))
        speed0 = np.zeros(len(idx))
        for j, (b, rng) in enumerate(zip(idx, rngs, strict=True)):
            heading0 = float(rng.uniform(-np.pi, np.pi))
            lam = rng.uniform(c.wavelength[0], c.wavelength[1], c.path_modes)
            amp = rng.uniform(-1.0, 1.0, c.path_modes)
            phase = rng.uniform(-np.pi, np.pi, c.path_modes)
            kappa = (
                amp[None, :] * np.sin(2 * np.pi * s_mid[:, None] / lam[None, :] + phase[None, :])
            ).sum(1)
            kappa *= c.max_curvature / c.path_modes
            theta = heading0 + np.cumsum(kappa * self.ds)
            steps = self.ds * np.stack([np.cos(theta), np.sin(theta)], axis=1)
            self.points[b, 0] = 0.0
            self.points[b, 1:] = np.cumsum(steps, axis=0)
            self.tangent[b] = theta
            offset = float(rng.uniform(-c.initial_offset, c.initial_offset))
            xy0[j] = offset * np.array([-np.sin(theta[0]), np.cos(theta[0])])
            yaw0[j] = theta[0] + float(
                rng.uniform(-c.initial_heading_error, c.initial_heading_error)
            )
            speed0[j] = float(rng.uniform(*c.initial_speed))
        idx = np.asarray(idx, dtype=np.int64)
        self.place_level(world, idx, xy0, yaw0, speed0)
        self.s[idx] = 0.0
        self.xte_sum[idx] = 0.0
        self.steps[idx] = 0
        self.completed[idx] = False
        self._project(world, idx)

    # ------------------------------------------------------------------ geometry
    def _project(self, world, idx=None) -> None:
        """Closest point on the path (searched near the last one) of boats ``idx``."""
        c = self.config
        B = self.num_boats
        idx = np.arange(B) if idx is None else idx
        pos = world.position()[idx, :2]
        p0 = self.points[idx, :-1]  # (n, S, 2)
        d = self.points[idx, 1:] - p0
        rel = pos[:, None, :] - p0
        t = np.clip(np.einsum("nsk,nsk->ns", rel, d) / self.ds**2, 0.0, 1.0)
        foot = p0 + t[..., None] * d
        dist2 = np.sum((pos[:, None, :] - foot) ** 2, axis=2)
        s_seg = (np.arange(self.num_segments)[None, :] + t) * self.ds
        s_prev = self.s[idx, None]
        window = (s_seg >= s_prev - c.search_back) & (s_seg <= s_prev + c.search_ahead)
        k = np.argmin(np.where(window, dist2, np.inf), axis=1)
        r = np.arange(len(idx))
        dk = d[r, k] / self.ds
        off = pos - foot[r, k]
        self.xte[idx] = dk[:, 0] * off[:, 1] - dk[:, 1] * off[:, 0]
        self.s[idx] = s_seg[r, k]
        yaw = euler_from_quat(world.orientation()[idx])[:, 2]
        self.heading_error[idx] = wrap_angle(self.tangent[idx, k] - yaw)

    def _point_at(self, s: np.ndarray) -> np.ndarray:
        """Path points (B, M, 2) at arc lengths s (B, M), clamped to the path."""
        s = np.clip(s, 0.0, self.config.path_length)
        u = s / self.ds
        k = np.minimum(np.floor(u).astype(np.int64), self.num_segments - 1)
        f = (u - k)[..., None]
        b = np.arange(self.num_boats)[:, None]
        return (1 - f) * self.points[b, k] + f * self.points[b, k + 1]

    # ------------------------------------------------------------------ step
    def observe(self, world) -> np.ndarray:
        base, R = self.base_observation(world)
        ahead = self._point_at(self.s[:, None] + np.asarray(self.config.lookahead)[None, :])
        rel = np.zeros((self.num_boats, 3, 3))
        rel[:, :, :2] = ahead - world.position()[:, None, :2]
        la = body_frame(R, rel)[:, :, :2].reshape(self.num_boats, 6)
        remaining = self.config.path_length - self.s
        return np.concatenate(
            [base, self.xte[:, None], self.heading_error[:, None], la, remaining[:, None],
             world.controls_applied()],
            axis=1,
        ).astype(np.float32)  # fmt: skip

    def evaluate(self, world, actions):
        c = self.config
        self.update_motion(world)
        s_prev = self.s.copy()
        self._project(world)
        self.steps += 1
        self.xte_sum += np.abs(self.xte)
        mean_xte = self.xte_sum / self.steps
        progress = c.progress_weight * (self.s - s_prev)
        cross = -c.cross_track_weight * np.minimum(np.abs(self.xte), c.cross_track_clip)
        heading = -c.heading_weight * (1.0 - np.cos(self.heading_error))
        action = -c.action_cost * np.sum(np.asarray(actions) ** 2, axis=1)
        at_end = self.s >= c.path_length - c.end_tolerance
        succeeded = at_end & (mean_xte <= c.success_cross_track)
        capsized = self.capsized(world, c.capsize_angle)
        off_path = np.abs(self.xte) > c.max_cross_track
        blown = world.blown_up()
        failed = capsized | off_path | blown
        completion = np.where(succeeded & ~failed, c.completion_bonus, 0.0)
        failure = np.where(failed, -c.failure_penalty, 0.0)
        terms = {
            "progress": progress, "cross_track": cross, "heading": heading,
            "action": action, "completion": completion, "failure": failure,
        }  # fmt: skip
        reward = progress + cross + heading + action + completion + failure
        reason = np.zeros(self.num_boats, dtype=np.int64)
        reason[at_end] = 5  # "path_end": the end reached without the accuracy
        reason[succeeded] = 1
        reason[off_path] = 3
        reason[capsized] = 2
        reason[blown] = 4
        self.completed = at_end
        # reaching the end always ends the episode
        done = reason > 0
        return reward, terms, succeeded & ~failed, done, reason

    def markers(self, b: int) -> dict:
        return {"path": self.points[b].copy()}

    def task_info(self) -> dict:
        mean = self.xte_sum / np.maximum(self.steps, 1)
        return {
            "cross_track_error": self.xte.copy(),
            "heading_error": self.heading_error.copy(),
            "path_progress": self.s.copy(),
            "mean_cross_track_error": mean,
            "path_completed": self.completed.copy(),
        }


@document_reset_options
class PathFollowEnv(BoatEnv):
    """
    ## Description

    Follow a smooth random path on a simulated sea with a motorboat (the
    6-DOF hull-water simulation of :class:`~boat_gym.envs.waypoint.WaypointEnv`).
    Every episode draws a new path from the env's generator: a curve of
    ``path_length`` m starting at the boat, whose curvature is a sum of
    ``path_modes`` sines with random amplitudes, phases and wavelengths in
    ``wavelength``, scaled so that it never exceeds ``max_curvature`` (1/m).
    The path is sampled as a polyline every ``path_spacing`` m.

    ## Action Space

    ``Box(-1, 1, (2,), float32)``: ``[throttle, rudder]`` as in Waypoint-v0
    (rudder +1 turns the bow to port). With ``action_type="discrete"``:
    ``Discrete(15)``, index ``3 * i + j`` = throttle ``(-1, -0.5, 0, 0.5, 1)[i]``,
    rudder ``(-1, 0, 1)[j]``.

    ## Observation Space

    ``Box(-inf, inf, (23,), float32)`` (``obs_type="state"``):

    | idx | observation | unit |
    |-----|-------------|------|
    | 0-2 | body-frame velocity u (forward), v (port), w (up) | m/s |
    | 3-5 | body-frame angular rates p (roll), q (pitch), r (yaw) | rad/s |
    | 6-7 | sin, cos of roll | - |
    | 8-9 | sin, cos of pitch | - |
    | 10-11 | sin, cos of heading (yaw from world +x, east) | - |
    | 12 | signed cross-track error (+: the boat is to port of the path) | m |
    | 13 | heading error: path tangent minus heading, in [-pi, pi) (+: turn to port) | rad |
    | 14-19 | the path points ``lookahead`` m (5, 15, 30) ahead of the closest point, body frame (x forward, y port) | m |
    | 20 | path length remaining after the closest point | m |
    | 21-22 | applied throttle and rudder | - |

    The closest point is searched within ``search_back`` .. ``search_ahead``
    m of arc around the previous one, so a path that comes back near itself
    is not short-cut. ``obs_type="pixels"`` / ``"dict"`` as in Waypoint-v0.

    ## Rewards

    Per step: ``progress`` = metres of arc gained along the path
    (x ``progress_weight``; negative when going back); ``cross_track`` =
    ``-cross_track_weight min(|e|, cross_track_clip)``; ``heading`` =
    ``-heading_weight (1 - cos(heading error))``; ``action`` =
    ``-action_cost |a|^2``; ``completion`` = ``completion_bonus`` on a
    successful finish; ``failure`` = ``-failure_penalty`` on capsizing,
    straying more than ``max_cross_track`` m from the path or a physics
    blow-up. Each term is in ``info["reward_<term>"]``.

    ## Starting State

    The boat floats level at the start of the path, offset sideways by up to
    ``initial_offset`` m, heading along the path's first tangent within
    ``initial_heading_error`` rad, at ``initial_speed`` (default at rest).

    {RESET_OPTIONS}

    ## Episode End

    Terminated when the closest point comes within ``end_tolerance`` m of the
    path's end. ``info["is_success"]`` is True (termination reason
    ``"success"``) if the mean ``|cross-track error|`` over the episode's steps
    is at most ``success_cross_track`` m (default 2 m); otherwise the episode
    ends with ``is_success`` False and ``termination_reason`` ``"path_end"``
    (``info["path_completed"]`` also tells that the end was reached). Also
    terminated on capsizing, ``|e| > max_cross_track`` (``"out_of_area"``) or
    a physics blow-up (``"physics_error"``). Truncated after
    ``max_episode_steps`` = 600 steps (60 s at the default 0.1 s control step;
    the 150 m path needs a mean speed of 2.5 m/s).

    ``info`` also carries ``cross_track_error``, ``heading_error``,
    ``path_progress`` (m of arc), ``mean_cross_track_error`` and
    ``path_completed``.

    ## Arguments

    | keyword | default | unit | meaning |
    |---------|---------|------|---------|
    | render_mode | None | - | ``"rgb_array"`` |
    | config | None | - | YAML file (``configs/env/path_follow.yaml``) with any keys below |
    | sea / boat keys | as Waypoint-v0 | | ``sea_state`` (3), ``wind_speed``, ``wake``, ``hull``, ``mass``, ... |
    | path_length | 150 | m | arc length of the path |
    | max_curvature | 0.03 | 1/m | largest path curvature |
    | path_modes, wavelength | 3, (60, 200) | -, m | curvature's sine components |
    | lookahead | (5, 15, 30) | m | observed points ahead |
    | success_cross_track | 2 | m | success threshold on the mean error |
    | max_cross_track | 20 | m | leaving the path ends the episode |
    | progress_weight, cross_track_weight, heading_weight, ... | see ``PathFollowConfig`` | | reward |
    | physics | {} | | ``PhysicsConfig`` keys |
    | randomization | {} | | ``RandomizationConfig`` ranges |
    | obs_type / action_type | ``"state"`` / ``"continuous"`` | | modes |

    ## Version History

    * v0: initial release.
    """

    task_cls = PathFollowTask


class PathFollowVectorEnv(BoatVectorEnv):
    """Native vector env of ``boat_gym/PathFollow-v0`` (see :class:`PathFollowEnv`)."""

    task_cls = PathFollowTask
