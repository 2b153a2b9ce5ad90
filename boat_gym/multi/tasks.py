"""Multi-boat tasks: K boats per world, M worlds, vectorised over all M K boats.

A :class:`MultiTask` is a :class:`boat_gym.envs.base.Task` over ``B = M K``
boats (boat ``b`` is boat ``b % K`` of world ``b // K``) that also sees the
other boats of its world: observations carry the nearest neighbours, rewards
the collisions and closest approaches. The env (:mod:`boat_gym.multi.core`)
says which boats are still racing (``alive``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from boat_gym.config import _Validated, param
from boat_gym.envs.base import Task, body_frame, euler_from_quat
from boat_gym.hull import forces as F
from boat_gym.multi.colregs import ColregsConfig, EncounterTracker, cpa

__all__ = [
    "MultiTask",
    "CrossingConfig",
    "CrossingTask",
    "RaceConfig",
    "RaceTask",
    "REASONS",
    "NEIGHBOR_FIELDS",
    "TASKS",
]

#: termination reasons (index -> ``infos[agent]["termination_reason"]``)
REASONS = ("", "success", "collision", "capsized", "out_of_area", "physics_error")
SUCCESS, COLLISION, CAPSIZED, OUT, PHYSICS = 1, 2, 3, 4, 5
#: per-neighbour observation entries
NEIGHBOR_FIELDS = (
    "x body (m)", "y body (m)", "vx body (m/s)", "vy body (m/s)",
    "sin rel. heading", "cos rel. heading", "mask",
)  # fmt: skip
_BASE = (
    "u (m/s)", "v (m/s)", "w (m/s)", "p (rad/s)", "q (rad/s)", "r (rad/s)",
    "sin roll", "cos roll", "sin pitch", "cos pitch", "sin yaw", "cos yaw",
)  # fmt: skip


@dataclass(frozen=True)
class _Common(_Validated):
    """Parameters every multi-boat task has."""

    num_neighbors: int = param(3, "", "nearest other boats in the observation (padded)", 0, 16)
    sensor_range: float = param(200.0, "m", "other boats beyond this are not observed", 1.0, 1e5)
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


@dataclass(frozen=True)
class CrossingConfig(_Common):
    """Crossing task parameters."""

    scenario_radius: float = param(
        40.0, "m", "distance from the start to the meeting point", 5.0, 1000.0
    )
    meeting_spread: float = param(
        15.0, "m", "meeting points of the pairs lie within this radius", 0.0, 1000.0
    )
    encounter_weights: tuple = param(
        (1.0, 1.0, 1.0),
        "",
        "relative frequency of head-on, crossing and overtaking pairs",
        0.0,
        100.0,
        length=3,
    )
    overtaken_thrust: float = param(
        0.5, "", "thrust factor of the slower boat of an overtaking pair", 0.05, 1.0
    )
    initial_speed: tuple = param(
        (2.0, 3.0), "m/s", "range of the initial forward speed", 0.0, 30.0, length=2
    )
    min_separation: float = param(
        10.0, "m", "closest two starts (or two goals) may be", 0.0, 1000.0
    )
    colregs_penalty: float = param(
        5.0, "", "penalty per encounter whose rule the boat broke", 0.0, 1e4
    )
    colregs_bonus: float = param(1.0, "", "reward per encounter handled by the rules", 0.0, 1e4)
    head_on_angle: float = param(
        10.0, "deg", "half-width of the head-on sector (Rule 14)", 0.1, 45.0
    )
    encounter_range: float = param(
        120.0, "m", "range within which COLREGs encounters start", 1.0, 1e5
    )
    stand_on_range: float = param(20.0, "m", "range below which a stand-on boat may act", 0.0, 1e4)
    course_tolerance: float = param(
        15.0, "deg", "heading change a stand-on boat may make", 0.0, 180.0
    )
    speed_tolerance: float = param(1.0, "m/s", "loss of speed a stand-on boat may have", 0.0, 100.0)


@dataclass(frozen=True)
class RaceConfig(_Common):
    """Race task parameters."""

    num_buoys: int = param(3, "", "buoys to round before the finish", 1, 20)
    leg_min: float = param(35.0, "m", "shortest leg of the course", 5.0, 1000.0)
    leg_max: float = param(50.0, "m", "longest leg of the course", 5.0, 1000.0)
    start_spacing: float = param(
        6.0, "m", "distance between neighbours on the start line", 2.0, 100.0
    )
    finish_bonus: float = param(20.0, "", "reward for finishing", 0.0, 1e4)
    rank_bonus: float = param(
        20.0, "", "extra reward for winning (falls linearly to 0 for the last place)", 0.0, 1e4
    )
    cpa_weight: float = param(
        0.0, "", "per-step penalty per boat at zero closest approach", 0.0, 100.0
    )
    safe_distance: float = param(
        3.0, "m", "closest approach under which the cpa penalty applies", 0.1, 1e4
    )
    arrival_bonus: float = param(5.0, "", "reward for rounding a buoy", 0.0, 1e4)
    arrival_radius: float = param(
        8.0, "m", "a buoy (or the finish) counts as rounded within this distance", 0.1, 100.0
    )


class MultiTask(Task):
    """Shared logic of the multi-boat tasks (see the module docstring)."""

    target_names: tuple[str, ...] = ()
    reward_terms = ("progress", "arrival", "collision", "cpa", "action", "time", "failure")

    def __init__(self, config, num_worlds: int, num_boats: int, physics) -> None:
        self.M, self.K = int(num_worlds), int(num_boats)
        super().__init__(config, self.M * self.K, physics)
        n = config.num_neighbors
        self.obs_names = (
            _BASE
            + self.target_names
            + ("throttle", "rudder")
            + tuple(f"neighbour {k} {f}" for k in range(n) for f in NEIGHBOR_FIELDS)
        )
        self.target = np.zeros((self.num_boats, 2))
        self.prev_dist = np.zeros(self.num_boats)
        self.origin = np.zeros((self.M, 2))
        self.box = None  # set by the core from the hull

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
        """``(B, n, 7)`` the nearest live other boats of each world (padded, masked)."""
        n = self.config.num_neighbors
        B, K = self.num_boats, self.K
        out = np.zeros((B, n, len(NEIGHBOR_FIELDS)))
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

        feats = np.concatenate(
            [rot(dn), rot(dvn), np.sin(dpsi)[..., None], np.cos(dpsi)[..., None], mask[..., None]],
            axis=-1,
        )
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


# ===================================================================== crossing
class CrossingTask(MultiTask):
    """Boats meeting head-on, crossing and overtaking on their way to goals."""

    config_cls = CrossingConfig
    target_names = ("goal x body (m)", "goal y body (m)", "goal distance (m)")
    reward_terms = MultiTask.reward_terms + ("colregs",)

    def __init__(self, config, num_worlds, num_boats, physics) -> None:
        if not 2 <= int(num_boats) <= 6:
            raise ValueError(f"num_boats must be in [2, 6] for the crossing task, got {num_boats}")
        super().__init__(config, num_worlds, num_boats, physics)
        c = config
        self.colregs = EncounterTracker(
            self.M,
            self.K,
            ColregsConfig(
                safe_distance=c.safe_distance,
                encounter_range=c.encounter_range,
                head_on_angle=c.head_on_angle,
                stand_on_range=c.stand_on_range,
                course_tolerance=c.course_tolerance,
                speed_tolerance=c.speed_tolerance,
            ),
        )
        self.kind = np.zeros(
            (self.M, self.K), dtype=np.int64
        )  # 0 head-on, 1 crossing, 2 overtaking, 3 alone
        self.last_encounters = None

    # ---------------------------------------------------------------- scenario
    def scenario(self, rng):
        """Starts (K, 2), headings (K,), goals (K, 2), speeds (K,), thrust
        factors (K,) and pair kinds (K,) of one world (origin at 0)."""
        c = self.config
        K, R = self.K, c.scenario_radius
        w = np.asarray(c.encounter_weights, dtype=np.float64)
        if w.sum() <= 0:
            raise ValueError("encounter_weights must not all be 0")
        for _ in range(100):
            starts, goals = np.zeros((K, 2)), np.zeros((K, 2))
            thrust, kind = np.ones(K), np.full(K, 3)
            npairs = K // 2
            base = float(rng.uniform(-np.pi, np.pi))
            for p in range(npairs + K % 2):
                phi = base + np.pi * p / max(npairs + K % 2, 1) + float(rng.uniform(-0.3, 0.3))
                u = np.array([np.cos(phi), np.sin(phi)])
                n = np.array([-u[1], u[0]])
                r, a = (
                    c.meeting_spread * math.sqrt(float(rng.uniform())),
                    float(rng.uniform(0, 2 * np.pi)),
                )
                mp = r * np.array([np.cos(a), np.sin(a)])
                i = 2 * p
                if i + 1 >= K:  # the odd boat crosses the meeting area alone
                    starts[i], goals[i] = mp - R * u, mp + R * u
                    continue
                k = int(rng.choice(3, p=w / w.sum()))
                kind[i] = kind[i + 1] = k
                if k == 0:  # head-on, lateral offset under a beam or two
                    off = float(rng.uniform(-2.0, 2.0)) * n
                    starts[i], goals[i] = mp - R * u, mp + R * u
                    starts[i + 1], goals[i + 1] = mp + R * u + off, mp - R * u + off
                else:
                    if k == 1:  # crossing at 45-135 deg from either side
                        ang = float(rng.uniform(np.pi / 4, 3 * np.pi / 4)) * float(
                            rng.choice([-1, 1])
                        )
                        v = np.array([np.cos(phi + ang), np.sin(phi + ang)])
                        starts[i], goals[i] = mp - R * u, mp + R * u
                        starts[i + 1], goals[i + 1] = mp - R * v, mp + R * v
                    else:  # overtaking: the slower boat starts ahead on the same track
                        off = float(rng.uniform(-1.5, 1.5)) * n
                        starts[i], goals[i] = mp - 0.45 * R * u, mp + 1.1 * R * u
                        starts[i + 1], goals[i + 1] = mp - R * u + off, mp + 1.6 * R * u + off
                        thrust[i] = c.overtaken_thrust
            sep = np.linalg.norm(starts[:, None] - starts[None], axis=-1) + np.eye(K) * 1e9
            gsep = np.linalg.norm(goals[:, None] - goals[None], axis=-1) + np.eye(K) * 1e9
            if sep.min() >= c.min_separation and gsep.min() >= c.min_separation:
                break
        else:
            raise ValueError(
                f"could not place {K} boats {c.min_separation} m apart: lower min_separation "
                "or raise scenario_radius"
            )
        d = goals - starts
        headings = np.arctan2(d[:, 1], d[:, 0])
        speeds = np.array([float(rng.uniform(*c.initial_speed)) for _ in range(K)])
        return starts, headings, goals, speeds, thrust, kind

    def reset_world(self, m: int, rng, world, options: dict | None = None) -> None:
        """Draw one world's scenario and place its boats, or take it from
        ``options``: ``starts`` and ``goals`` ((K, 2) m, world), optional
        ``headings`` ((K,) rad, default: towards the goals), ``speeds`` ((K,)
        m/s, default 0) and ``thrust`` ((K,) factors, default 1)."""
        o = {k: v for k, v in (options or {}).items() if v is not None}
        K = self.K
        given = {}
        for key, shape in (
            ("starts", (K, 2)),
            ("goals", (K, 2)),
            ("headings", (K,)),
            ("speeds", (K,)),
            ("thrust", (K,)),
        ):
            if key in o:
                v = np.asarray(o[key], dtype=np.float64)
                if v.shape != shape or not np.all(np.isfinite(v)):
                    raise ValueError(
                        f"reset option {key} must be finite with shape {shape}, got {v.shape}"
                    )
                given[key] = v
        if given:
            if "starts" not in given or "goals" not in given:
                raise ValueError("reset options starts and goals must be given together")
            starts, goals = given["starts"], given["goals"]
            d = goals - starts
            headings = given.get("headings", np.arctan2(d[:, 1], d[:, 0]))
            speeds = given.get("speeds", np.zeros(K))
            thrust = given.get("thrust", np.ones(K))
            kind = np.full(K, 3)
        else:
            starts, headings, goals, speeds, thrust, kind = self.scenario(rng)
        idx = self.boats_of(m)
        scale_thrust(world, idx, thrust)
        self._place(world, idx, starts, headings, speeds)
        self.target[idx] = goals
        self.kind[m] = kind
        self.colregs.reset([m])
        self.prev_dist[idx] = self.distance(world)[idx]

    def target_obs(self, world, R) -> np.ndarray:
        rel = np.zeros((self.num_boats, 3))
        rel[:, :2] = self.target - world.position()[:, :2]
        rb = body_frame(R, rel)
        return np.concatenate([rb[:, :2], np.linalg.norm(rel[:, :2], axis=1)[:, None]], axis=1)

    def evaluate(self, world, actions, alive):
        c = self.config
        terms, contact, reason = self.common_terms(world, actions, alive)
        dist = self.distance(world)
        progress = np.where(alive, c.progress_weight * (self.prev_dist - dist), 0.0)
        self.prev_dist = dist
        arrived = (dist <= c.arrival_radius) & alive & (reason == 0)
        reason[arrived] = SUCCESS
        enc = self.colregs.update(
            world.position()[:, :2].reshape(self.M, self.K, 2),
            world.velocity()[:, :2].reshape(self.M, self.K, 2),
            self.heading(world).reshape(self.M, self.K),
            # boats that end now (goal, contact, ...) resolve their encounters now
            (alive & (reason == 0)).reshape(self.M, self.K),
            contact,
        )
        self.last_encounters = enc
        n_res = enc["resolved"].sum(axis=-1).reshape(-1)
        n_bad = enc["violated"].sum(axis=-1).reshape(-1)
        terms["colregs"] = c.colregs_bonus * (n_res - n_bad) - c.colregs_penalty * n_bad
        terms["progress"] = progress
        terms["arrival"] = np.where(arrived, c.arrival_bonus, 0.0)
        for k in terms:
            terms[k] = np.where(alive, terms[k], 0.0)
        reward = sum(terms.values())
        done = (reason > 0) & alive
        return reward, terms, arrived & ~world.blown_up(), done, reason

    def task_info(self) -> dict:
        info = {"goal": self.target.copy(), "distance": self.prev_dist.copy()}
        enc = self.last_encounters
        if enc is not None:
            info["encounters_resolved"] = enc["resolved"].sum(axis=-1).reshape(-1)
            info["colregs_violations"] = enc["violated"].sum(axis=-1).reshape(-1)
        return info

    def goal_markers(self, m: int) -> dict:
        wp = np.zeros((self.K, 3))
        wp[:, :2] = self.target[self.boats_of(m)]
        return {"waypoints": wp, "active_waypoint": 0}


# ===================================================================== race
class RaceTask(MultiTask):
    """Boats racing round a course of buoys from a common start line."""

    config_cls = RaceConfig
    target_names = (
        "buoy x body (m)", "buoy y body (m)", "buoy distance (m)",
        "next buoy x body (m)", "next buoy y body (m)", "course done fraction",
    )  # fmt: skip
    reward_terms = MultiTask.reward_terms + ("finish",)

    def __init__(self, config, num_worlds, num_boats, physics) -> None:
        if not 1 <= int(num_boats) <= 8:
            raise ValueError(f"num_boats must be in [1, 8] for the race task, got {num_boats}")
        if config.leg_min > config.leg_max:
            raise ValueError(
                f"leg_min ({config.leg_min} m) must not exceed leg_max ({config.leg_max} m)"
            )
        super().__init__(config, num_worlds, num_boats, physics)
        n = config.num_buoys + 1  # the finish is the last mark
        self.course = np.zeros((self.M, n, 2))
        self.index = np.zeros(self.num_boats, dtype=np.int64)
        self.finished = np.zeros((self.M,), dtype=np.int64)  # finishers so far
        self.rank = np.zeros(self.num_boats, dtype=np.int64)  # 1 = winner, 0 = not finished

    def reset_world(self, m: int, rng, world, options: dict | None = None) -> None:
        """A course of ``num_buoys`` buoys turning to port, finishing at the
        start line (or ``options["buoys"]``, ``(num_buoys + 1, 2)``, the last
        being the finish); the boats start abreast behind the line."""
        c = self.config
        o = dict(options or {})
        yaw0 = float(rng.uniform(-np.pi, np.pi))
        pts, pos, bearing = [], np.zeros(2), yaw0
        for _ in range(c.num_buoys):
            pos = pos + float(rng.uniform(c.leg_min, c.leg_max)) * np.array(
                [np.cos(bearing), np.sin(bearing)]
            )
            pts.append(pos)
            bearing += 2 * np.pi / (c.num_buoys + 1) + float(rng.uniform(-0.3, 0.3))
        pts.append(np.zeros(2))
        course = np.array(pts)
        if o.get("buoys") is not None:
            course = np.asarray(o["buoys"], dtype=np.float64)
            if course.shape != self.course.shape[1:] or not np.all(np.isfinite(course)):
                raise ValueError(
                    f"reset option buoys must be finite with shape {self.course.shape[1:]}"
                )
            d0 = course[0]
            yaw0 = float(np.arctan2(d0[1], d0[0]))
        u = np.array([np.cos(yaw0), np.sin(yaw0)])
        n = np.array([-u[1], u[0]])
        off = (np.arange(self.K) - (self.K - 1) / 2) * c.start_spacing
        starts = -5.0 * u + off[:, None] * n
        idx = self.boats_of(m)
        scale_thrust(world, idx, np.ones(self.K))
        self._place(world, idx, starts, np.full(self.K, yaw0), np.zeros(self.K))
        self.course[m] = course
        self.index[idx] = 0
        self.rank[idx] = 0
        self.finished[m] = 0
        self.target[idx] = course[0]
        self.prev_dist[idx] = self.distance(world)[idx]

    def _next(self):
        n = self.course.shape[1]
        w = np.arange(self.num_boats) // self.K
        return self.course[w, np.minimum(self.index + 1, n - 1)]

    def target_obs(self, world, R) -> np.ndarray:
        p = world.position()[:, :2]
        rel = np.zeros((self.num_boats, 2, 3))
        rel[:, 0, :2] = self.target - p
        rel[:, 1, :2] = self._next() - p
        rb = body_frame(R, rel)
        n = self.course.shape[1]
        last = self.index >= n - 1
        nxt = np.where(last[:, None], 0.0, rb[:, 1, :2])
        frac = self.index / n
        return np.concatenate(
            [rb[:, 0, :2], np.linalg.norm(rel[:, 0, :2], axis=1)[:, None], nxt, frac[:, None]],
            axis=1,
        )

    def evaluate(self, world, actions, alive):
        c = self.config
        terms, contact, reason = self.common_terms(world, actions, alive)
        n = self.course.shape[1]
        dist = self.distance(world)
        progress = np.where(alive, c.progress_weight * (self.prev_dist - dist), 0.0)
        reached = (dist <= c.arrival_radius) & alive & (reason == 0)
        finished = reached & (self.index >= n - 1)
        adv = reached & ~finished
        self.index[adv] += 1
        w = np.arange(self.num_boats) // self.K
        self.target = self.course[w, np.minimum(self.index, n - 1)]
        self.prev_dist = np.where(adv, self.distance(world), dist)
        reason[finished] = SUCCESS
        finish = np.zeros(self.num_boats)
        for b in np.flatnonzero(finished):  # ties go to the lower index
            m = b // self.K
            self.finished[m] += 1
            self.rank[b] = self.finished[m]
            share = 1.0 if self.K == 1 else (self.K - self.rank[b]) / (self.K - 1)
            finish[b] = c.finish_bonus + c.rank_bonus * share
        terms["progress"] = progress
        terms["arrival"] = np.where(adv, c.arrival_bonus, 0.0)
        terms["finish"] = finish
        for k in terms:
            terms[k] = np.where(alive, terms[k], 0.0)
        reward = sum(terms.values())
        done = (reason > 0) & alive
        return reward, terms, finished & ~world.blown_up(), done, reason

    def task_info(self) -> dict:
        return {
            "buoy_index": self.index.copy(),
            "rank": self.rank.copy(),
            "distance": self.prev_dist.copy(),
        }

    def goal_markers(self, m: int) -> dict:
        wp = np.zeros((self.course.shape[1], 3))
        wp[:, :2] = self.course[m]
        idx = self.index[self.boats_of(m)]
        return {"waypoints": wp, "active_waypoint": int(idx.min())}


def scale_thrust(world, idx, factor) -> None:
    """Multiply the thrust of boats ``idx`` by ``factor`` on top of their
    randomised parameters (which :meth:`World.set_boat_params` otherwise resets)."""
    idx = np.asarray(idx)
    factor = np.asarray(factor, dtype=np.float64)
    if np.all(factor == 1.0) or world.boat.thrust_max <= 0:
        return
    bp = world.bp_np[idx]
    world.set_boat_params(
        idx,
        mass_scale=bp[:, F.BP_MASS] / world.hull.mass,
        com_shift=bp[:, F.BP_DCOM : F.BP_DCOM + 3],
        thrust_scale=bp[:, F.BP_TMAX] / world.boat.thrust_max * factor,
        current=bp[:, F.BP_CUR : F.BP_CUR + 2],
    )


#: task name -> task class
TASKS = {"crossing": CrossingTask, "race": RaceTask}
