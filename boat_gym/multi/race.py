"""The race task: boats racing round a course of buoys from a common start
line, in each other's wakes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from boat_gym.config import param
from boat_gym.envs.base import body_frame
from boat_gym.multi.tasks import SUCCESS, MultiTask, _Common, check_positions, scale_thrust

__all__ = ["RaceConfig", "RaceTask"]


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


class RaceTask(MultiTask):
    """Boats racing round a course of buoys from a common start line."""

    config_cls = RaceConfig
    target_names = (
        "buoy x body (m)", "buoy y body (m)", "buoy distance (m)",
        "next buoy x body (m)", "next buoy y body (m)", "course done fraction",
    )  # fmt: skip
    reward_terms = MultiTask.reward_terms + ("finish",)
    scenario_keys = ("buoys",)
    num_boats_range = (1, 8)

    def __init__(self, config, num_worlds, num_boats, physics) -> None:
        lo, hi = self.num_boats_range
        if not lo <= int(num_boats) <= hi:
            raise ValueError(
                f"num_boats must be in [{lo}, {hi}] for the race task, got {num_boats}"
            )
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
        being the finish, each within ``area_radius`` of the origin); the boats
        start abreast behind the line."""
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
            shape = self.course.shape[1:]
            try:
                course = np.asarray(o["buoys"], dtype=np.float64)
            except (TypeError, ValueError):
                course = None
            if course is None or course.shape != shape or not np.all(np.isfinite(course)):
                raise ValueError(
                    f"reset option buoys must be finite numbers of shape {shape} (num_buoys + 1 "
                    f"marks, the last the finish), got {o['buoys']!r}"
                )
            check_positions("buoys", course, c.area_radius)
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
