"""Multi-boat tasks: K boats per world, M worlds, vectorised over all M K boats.

A :class:`MultiTask` is a :class:`boat_gym.envs.task.Task` over ``B = M K``
boats (boat ``b`` is boat ``b % K`` of world ``b // K``) that also sees the
other boats of its world: observations carry the nearest neighbours, rewards
the collisions and closest approaches. The env (:mod:`boat_gym.multi.core`)
says which boats are still racing (``alive``). The tasks themselves:
:mod:`boat_gym.multi.crossing` and :mod:`boat_gym.multi.race`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from boat_gym.config import THRUST_SCALE, _Validated, param
from boat_gym.envs.base import Task, euler_from_quat
from boat_gym.multi.colregs import cpa

__all__ = [
    "MultiTask",
    "REASONS",
    "NEIGHBOR_FIELDS",
    "NEIGHBOR_CPA_FIELDS",
    "neighbor_fields",
    "scale_thrust",
    "check_positions",
]

#: termination reasons (index -> ``infos[agent]["termination_reason"]``)
REASONS = ("", "success", "collision", "capsized", "out_of_area", "physics_error")
SUCCESS, COLLISION, CAPSIZED, OUT, PHYSICS = 1, 2, 3, 4, 5
#: per-neighbour observation entries
NEIGHBOR_FIELDS = (
    "x body (m)", "y body (m)", "vx body (m/s)", "vy body (m/s)",
    "sin rel. heading", "cos rel. heading", "mask",
)  # fmt: skip
#: per-neighbour entries added by ``neighbor_cpa``: the predicted closest point
#: of approach at the present velocities (``boat_gym.multi.colregs.cpa``)
NEIGHBOR_CPA_FIELDS = ("time to cpa (s)", "distance at cpa (m)")


def neighbor_fields(neighbor_cpa: bool = False) -> tuple[str, ...]:
    """The observation entries of one neighbour (with or without ``neighbor_cpa``)."""
    return NEIGHBOR_FIELDS + (NEIGHBOR_CPA_FIELDS if neighbor_cpa else ())


_BASE = (
    "u (m/s)", "v (m/s)", "w (m/s)", "p (rad/s)", "q (rad/s)", "r (rad/s)",
    "sin roll", "cos roll", "sin pitch", "cos pitch", "sin yaw", "cos yaw",
)  # fmt: skip


@dataclass(frozen=True)
class _Common(_Validated):
    """Parameters every multi-boat task has."""

    num_neighbors: int = param(3, "", "nearest other boats in the observation (padded)", 0, 16)
    sensor_range: float = param(200.0, "m", "other boats beyond this are not observed", 1.0, 1e5)
    neighbor_cpa: bool = param(
        False,
        "",
        "also observe each neighbour's predicted closest point of approach: time to it "
        "(s, in [0, cpa_horizon]) and distance at it (m)",
    )
    arrival_radius: float = param(
        4.0, "m", "a goal or buoy is reached within this distance", 0.1, 100.0
    )
    area_radius: float = param(
        250.0, "m", "a boat beyond this distance from the world origin is out", 10.0, 1e5
    )
    capsize_angle: float = param(70.0, "deg", "deck tilt that counts as capsizing", 10.0, 180.0)
    progress_weight: float = param(
        1.0, "1/m", "reward per metre of progress to the target", 0.0, 100.0
    )
    arrival_bonus: float = param(
        10.0, "", "reward for reaching the goal (crossing) or a buoy (race)", 0.0, 1e4
    )
    collision_penalty: float = param(
        20.0, "", "penalty for a hull contact (the boat is out)", 0.0, 1e4
    )
    safe_distance: float = param(
        10.0, "m", "closest approach under which the cpa penalty applies", 0.1, 1e4
    )
    cpa_weight: float = param(
        0.05, "", "per-step penalty per boat at zero closest approach", 0.0, 100.0
    )
    cpa_horizon: float = param(20.0, "s", "look-ahead of the closest-approach prediction", 0.0, 1e4)
    action_cost: float = param(0.01, "", "cost per unit squared action per step", 0.0, 10.0)
    time_cost: float = param(0.01, "", "cost per step", 0.0, 10.0)
    failure_penalty: float = param(
        10.0, "", "penalty for capsizing, leaving the area or a blow-up", 0.0, 1e4
    )
    collision_margin: float = param(
        0.0, "m", "added to the hull box half extents in the contact test", 0.0, 10.0
    )


class MultiTask(Task):
    """Shared logic of the multi-boat tasks (see the module docstring)."""

    target_names: tuple[str, ...] = ()
    #: the scenario keys of ``reset(options=...)`` the task reads
    scenario_keys: tuple[str, ...] = ()
    #: the numbers of boats per world the task takes (inclusive)
    num_boats_range: tuple[int, int] = (1, 1)
    reward_terms = ("progress", "arrival", "collision", "cpa", "action", "time", "failure")

    def __init__(self, config, num_worlds: int, num_boats: int, physics) -> None:
        self.M, self.K = int(num_worlds), int(num_boats)
        super().__init__(config, self.M * self.K, physics)
        n = config.num_neighbors
        self.obs_names = (
            _BASE
            + self.target_names
            + ("throttle", "rudder")
            + tuple(f"neighbour {k} {f}" for k in range(n) for f in self.neighbor_fields)
        )
        self.target = np.zeros((self.num_boats, 2))
        self.prev_dist = np.zeros(self.num_boats)
        self.origin = np.zeros((self.M, 2))
        self.box = None  # set by the core from the hull

    @property
    def neighbor_fields(self) -> tuple[str, ...]:
        """The observation entries of one neighbour."""
        return neighbor_fields(self.config.neighbor_cpa)

    # -------------------------------------------------------------- helpers
    def world_of(self, idx) -> np.ndarray:
        return np.asarray(idx) // self.K

    def boats_of(self, m: int) -> np.ndarray:
        return np.arange(m * self.K, (m + 1) * self.K)

    def heading(self, world) -> np.ndarray:
        return euler_from_quat(world.orientation())[:, 2]

    def distance(self, world) -> np.ndarray:
        return np.linalg.norm(self.target - world.position()[:, :2], axis=1)

    def target_obs(self, world, R) -> np.ndarray:
        """``(B, len(target_names))`` task targets in the body frame."""
        raise NotImplementedError

    def neighbours(self, world, R, alive) -> np.ndarray:
        """``(B, n f)`` the nearest live other boats of each world (padded,
        masked; f = ``len(self.neighbor_fields)``: 7, or 9 with ``neighbor_cpa``)."""
        n = self.config.num_neighbors
        B, K = self.num_boats, self.K
        out = np.zeros((B, n, len(self.neighbor_fields)))
        if n == 0 or K < 2:
            return out.reshape(B, -1)
        p = world.position()[:, :2].reshape(self.M, K, 2)
        v = world.velocity()[:, :2].reshape(self.M, K, 2)
        psi = self.heading(world).reshape(self.M, K)
        a = np.asarray(alive, dtype=bool).reshape(self.M, K)
        d = p[:, None, :, :] - p[:, :, None, :]  # [m, i, j] = p_j - p_i
        dv = v[:, None, :, :] - v[:, :, None, :]
        rng = np.linalg.norm(d, axis=-1)
        seen = a[:, None, :] & ~np.eye(K, dtype=bool)[None] & (rng <= self.config.sensor_range)
        key = np.where(seen, rng, np.inf)
        order = np.argsort(key, axis=-1, kind="stable")[:, :, :n]  # (M, K, n')
        m_idx = np.arange(self.M)[:, None, None]
        i_idx = np.arange(K)[None, :, None]
        dn = d[m_idx, i_idx, order]
        dvn = dv[m_idx, i_idx, order]
        mask = seen[m_idx, i_idx, order]
        dpsi = psi[m_idx, order] - psi[:, :, None]
        c, s = np.cos(psi)[..., None], np.sin(psi)[..., None]

        def rot(x):  # world -> heading frame (level-boat body x, y)
            return np.stack([c * x[..., 0] + s * x[..., 1], -s * x[..., 0] + c * x[..., 1]], -1)

        parts = [
            rot(dn),
            rot(dvn),
            np.sin(dpsi)[..., None],
            np.cos(dpsi)[..., None],
            mask[..., None],
        ]
        if self.config.neighbor_cpa:
            horizon = self.config.cpa_horizon
            tcpa, dcpa = cpa(dn, dvn, horizon)
            parts += [np.clip(tcpa, 0.0, horizon)[..., None], dcpa[..., None]]
        feats = np.concatenate(parts, axis=-1)
        feats = np.where(mask[..., None], feats, 0.0)
        k = order.shape[-1]
        out[:, :k] = feats.reshape(B, k, -1)
        return out.reshape(B, -1)

    def observe(self, world, alive=None) -> np.ndarray:
        base, R = self.base_observation(world)
        alive = np.ones(self.num_boats, bool) if alive is None else alive
        return np.concatenate(
            [
                base,
                self.target_obs(world, R),
                world.controls_applied(),
                self.neighbours(world, R, alive),
            ],
            axis=1,
        ).astype(np.float32)

    def _place(self, world, idx, starts, headings, speeds) -> None:
        self.place_level(
            world, np.asarray(idx), np.asarray(starts), np.asarray(headings), np.asarray(speeds)
        )

    def contacts(self, world, alive) -> np.ndarray:
        from boat_gym.multi.collision import collisions

        pos = world.position().reshape(self.M, self.K, 3)
        rot = world.rotation().reshape(self.M, self.K, 3, 3)
        return collisions(self.box, pos, rot, np.asarray(alive).reshape(self.M, self.K))

    def cpa_penalty(self, world, alive) -> np.ndarray:
        """``(B,)`` sum over the live others of ``cpa_weight (1 - dcpa / safe)``
        for predicted closest approaches (within ``cpa_horizon``) under
        ``safe_distance``."""
        c = self.config
        K = self.K
        p = world.position()[:, :2].reshape(self.M, K, 2)
        v = world.velocity()[:, :2].reshape(self.M, K, 2)
        a = np.asarray(alive, dtype=bool).reshape(self.M, K)
        d = p[:, None] - p[:, :, None]
        dv = v[:, None] - v[:, :, None]
        _, dcpa = cpa(d, dv, c.cpa_horizon)
        pair = a[:, :, None] & a[:, None, :] & ~np.eye(K, dtype=bool)[None]
        pen = np.where(pair, np.clip(1.0 - dcpa / c.safe_distance, 0.0, 1.0), 0.0)
        return -c.cpa_weight * pen.sum(axis=-1).reshape(-1)

    def common_terms(self, world, actions, alive):
        """Shared reward terms and failures: (terms, contact (M, K, K), reason (B,))."""
        c = self.config
        self.update_motion(world)
        alive = np.asarray(alive, dtype=bool)
        contact = self.contacts(world, alive)
        collided = contact.any(axis=-1).reshape(-1) & alive
        capsized = self.capsized(world, c.capsize_angle)
        origin = np.repeat(self.origin, self.K, axis=0)
        out = np.linalg.norm(world.position()[:, :2] - origin, axis=1) > c.area_radius
        blown = world.blown_up()
        reason = np.zeros(self.num_boats, dtype=np.int64)
        reason[out] = OUT
        reason[capsized] = CAPSIZED
        reason[collided] = COLLISION
        reason[blown] = PHYSICS
        reason[~alive] = 0
        terms = {
            "collision": np.where(collided, -c.collision_penalty, 0.0),
            "cpa": self.cpa_penalty(world, alive),
            "action": -c.action_cost * np.sum(np.asarray(actions) ** 2, axis=1),
            "time": np.full(self.num_boats, -c.time_cost),
            "failure": np.where((reason >= CAPSIZED) & alive, -c.failure_penalty, 0.0),
        }
        return terms, contact, reason

    def goal_markers(self, m: int) -> dict:
        return {}


def scale_thrust(world, idx, factor) -> None:
    """Multiply the thrust of boats ``idx`` by ``factor`` on top of their
    randomised parameters (which :meth:`World.set_boat_params` otherwise resets)."""
    idx = np.asarray(idx)
    factor = np.asarray(factor, dtype=np.float64)
    if np.all(factor == 1.0) or world.boat.thrust_max <= 0:
        return
    scale = world.boat_params(idx)["thrust_scale"]
    scaled = scale * factor
    if np.any(scaled > THRUST_SCALE.hi + 1e-9):
        raise ValueError(
            f"reset option thrust times the randomised thrust_scale must be in "
            f"[{THRUST_SCALE.lo:g}, {THRUST_SCALE.hi:g}], got {factor.tolist()} x "
            f"{scale.tolist()}"
        )
    world.update_boat_params(idx, thrust_scale=scaled)


def check_positions(key: str, points: np.ndarray, area_radius: float) -> None:
    """Reset option ``key``'s ``(n, 2)`` world positions (m) checked to lie
    within ``area_radius`` of the world origin (ValueError naming the option,
    the point and the radius): a boat, goal or buoy beyond it is out of the area."""
    r = np.linalg.norm(np.asarray(points, dtype=np.float64).reshape(-1, 2), axis=1)
    far = np.flatnonzero(r > area_radius)
    if len(far):
        i = int(far[0])
        raise ValueError(
            f"reset option {key}[{i}] must lie within area_radius ({area_radius:g} m) of the "
            f"world origin, got {np.asarray(points)[i].tolist()} ({r[i]:g} m from it)"
        )
