"""Registration of the boat_gym environment ids with Gymnasium."""

from __future__ import annotations

import warnings

import gymnasium as gym

#: the marine extensions of the thesis's hull model that every -v1 id turns
#: on (docs/physics.md, Forces): the hull's crossflow drag in sway and yaw
#: (C_D, without it a hard turn ends in a pivot) and the transom's form drag
#: in sternway (C_T, without it the boat backs at 0.7 of its speed ahead)
MARINE_PHYSICS = {"crossflow_drag": 0.6, "transom_drag": 1.0}

#: keyword defaults of boat_gym/Waypoint-v1 over Waypoint-v0's (the task's
#: ``WaypointConfig``, the env's sea, randomisation and physics); registered
#: as the id's ``env_defaults``, under a YAML file and the keywords, merged
#: key by key
WAYPOINT_V1 = {
    "sea_state": 5,
    "randomization": {"current_speed": (0.3, 1.0)},
    "time_cost": 0.1,
    "energy_cost": 0.1,
    "slamming_weight": 0.5,
    "throttle_change_cost": 0.5,
    "arrival_bonus": 25.0,
    "physics": dict(MARINE_PHYSICS),
}

#: PathFollow-v1 and StationKeeping-v1: their -v0 task on the marine
#: physics, nothing else changed
V1_PHYSICS_ONLY = {"physics": dict(MARINE_PHYSICS)}

#: StationKeeping-v2: StationKeeping-v1 with the heading free. The boat has
#: one stern engine and no side thrust, so it cannot push sideways against a
#: current or waves from abeam at a heading fixed to within 0.35 rad: a
#: policy held that station and heading 0.56 of the time after 9e6 steps,
#: the DP PID 0.10 (and 0.12 scored on position alone). -v2 scores the
#: position only, as a single-screw boat holds a mark (weathervaning: it
#: chooses the heading the current and waves let it hold); the target heading
#: stays in the observation as advice. Its own reward is the shaping -v1's
#: policy was trained with: a kernel as wide as the station radius, a linear
#: distance cost and the bonuses inside the circle
STATION_KEEPING_V2 = {
    "physics": dict(MARINE_PHYSICS),
    "heading_tolerance": 3.1416,
    "heading_weight": 0.0,
    "position_scale": 3.0,
    "distance_cost": 0.05,
    "inside_bonus": 0.5,
    "hold_bonus": 1.0,
}

#: StationKeeping-v3: StationKeeping-v2 on a slight sea (WMO 3, Hs 0.875 m)
#: instead of a moderate one (WMO 4, Hs 1.875 m). The motorboat is 5 m
#: long: in -v2's sea each wave surges it by metres, and the best policy
#: found holds the 3 m circle for 20 s in 0.78 of the episodes (the DP PID
#: 0.40); the same policy holds it in 0.90 at WMO 3 (DP 0.53) and 0.35 at
#: WMO 5. -v3 is the task a policy can master; -v2 stays the harder one
STATION_KEEPING_V3 = {**STATION_KEEPING_V2, "sea_state": 3}

#: Seakeeping-v1: Seakeeping-v0 on the marine physics with linear costs of
#: the speed and course errors beside their kernels. The kernels
#: exp(-(e/scale)^2) are flat far from the command: a policy trained without
#: the costs stopped dead in 1 episode in 6 (5 m/s short of the command), and
#: one trained with the speed cost alone held a course more than 1 rad off the
#: commanded one (as a mean over the episode) in 26 episodes of 100
SEAKEEPING_V1 = {
    "physics": dict(MARINE_PHYSICS),
    "speed_error_cost": 0.25,
    "course_error_cost": 0.5,
}

#: (id, entry point, vector entry point, max_episode_steps[, kwargs])
_ENVS = (
    ("boat_gym/Waypoint-v0", "boat_gym.envs.waypoint:WaypointEnv", "boat_gym.envs.waypoint:WaypointVectorEnv", 600),
    ("boat_gym/Waypoint-v1", "boat_gym.envs.waypoint:WaypointEnv", "boat_gym.envs.waypoint:WaypointVectorEnv", 600, WAYPOINT_V1),
    ("boat_gym/PathFollow-v0", "boat_gym.envs.path_follow:PathFollowEnv", "boat_gym.envs.path_follow:PathFollowVectorEnv", 600),
    ("boat_gym/PathFollow-v1", "boat_gym.envs.path_follow:PathFollowEnv", "boat_gym.envs.path_follow:PathFollowVectorEnv", 600, V1_PHYSICS_ONLY),
    ("boat_gym/StationKeeping-v0", "boat_gym.envs.station_keeping:StationKeepingEnv", "boat_gym.envs.station_keeping:StationKeepingVectorEnv", 600),
    ("boat_gym/StationKeeping-v1", "boat_gym.envs.station_keeping:StationKeepingEnv", "boat_gym.envs.station_keeping:StationKeepingVectorEnv", 600, V1_PHYSICS_ONLY),
    ("boat_gym/StationKeeping-v2", "boat_gym.envs.station_keeping:StationKeepingEnv", "boat_gym.envs.station_keeping:StationKeepingVectorEnv", 600, STATION_KEEPING_V2),
    ("boat_gym/StationKeeping-v3", "boat_gym.envs.station_keeping:StationKeepingEnv", "boat_gym.envs.station_keeping:StationKeepingVectorEnv", 600, STATION_KEEPING_V3),
    ("boat_gym/Seakeeping-v0", "boat_gym.envs.seakeeping:SeakeepingEnv", "boat_gym.envs.seakeeping:SeakeepingVectorEnv", 600),
    ("boat_gym/Seakeeping-v1", "boat_gym.envs.seakeeping:SeakeepingEnv", "boat_gym.envs.seakeeping:SeakeepingVectorEnv", 600, SEAKEEPING_V1),
)  # fmt: skip

ENV_IDS: tuple[str, ...] = tuple(e[0] for e in _ENVS)


#: Gymnasium's notice for an id with a higher version registered (the
#: message of ``gymnasium.make``'s ``logger.deprecation``), boat_gym's ids only
OUT_OF_DATE_NOTICE = r".*The environment boat_gym/\S+ is out of date"


def register_envs() -> None:
    """Register every boat_gym id (idempotent).

    Each version of a boat_gym task stays registered as a task of its own
    (a -vN changes the task: the README's task table), not as a deprecated
    revision, so Gymnasium's "out of date, consider upgrading" notice is
    silenced for boat_gym's ids (other ids keep it)."""
    warnings.filterwarnings("ignore", message=OUT_OF_DATE_NOTICE, category=DeprecationWarning)
    for env_id, entry, vec_entry, steps, *kwargs in _ENVS:
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point=entry,
            vector_entry_point=vec_entry,
            max_episode_steps=steps,
            kwargs={"env_defaults": dict(kwargs[0])} if kwargs else {},
        )
