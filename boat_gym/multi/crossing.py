"""The crossing task: boats meeting head-on, crossing and overtaking on
their way to their goals, scored on collisions, closest approaches and the
COLREGs (:mod:`boat_gym.multi.colregs`)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from boat_gym.config import THRUST_SCALE, check_number, param
from boat_gym.envs.base import body_frame
from boat_gym.multi.colregs import ColregsConfig, EncounterTracker
from boat_gym.multi.tasks import SUCCESS, MultiTask, _Common, check_positions, scale_thrust

__all__ = ["CrossingConfig", "CrossingTask"]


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
    residual: str = param(
        "none",
        "",
        "residual control: avoid adds the avoiding baseline's action for the present "
        "observation (boat_gym.multi.evaluate.avoiding_policy) to each action, clipped to "
        "[-1, 1], so that a policy learns a correction to it, and action_cost costs the "
        "correction (which keeps it at 0 where the clip makes it idle); none: the actions as given",
        choices=("none", "avoid"),
    )


#: m/s, the declared range of ``initial_speed``: that of the ``speeds`` reset option
_SPEED_RANGE = next(
    (f.metadata["lo"], f.metadata["hi"])
    for f in dataclasses.fields(CrossingConfig)
    if f.name == "initial_speed"
)


class CrossingTask(MultiTask):
    """Boats meeting head-on, crossing and overtaking on their way to goals."""

    config_cls = CrossingConfig
    target_names = ("goal x body (m)", "goal y body (m)", "goal distance (m)")
    reward_terms = MultiTask.reward_terms + ("colregs",)
    scenario_keys = ("starts", "headings", "goals", "speeds", "thrust")
    num_boats_range = (2, 6)

    def __init__(self, config, num_worlds, num_boats, physics) -> None:
        lo, hi = self.num_boats_range
        if not lo <= int(num_boats) <= hi:
            raise ValueError(
                f"num_boats must be in [{lo}, {hi}] for the crossing task, got {num_boats}"
            )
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
        m/s in ``initial_speed``'s declared range, default 0) and ``thrust``
        ((K,) factors on the randomised ``thrust_scale``, each and their
        products in ``THRUST_SCALE``'s range, default 1). Starts and goals lie within ``area_radius`` of the
        origin, no two starts closer than ``min_separation``."""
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
                try:
                    v = np.asarray(o[key], dtype=np.float64)
                except (TypeError, ValueError):
                    v = None
                if v is None or v.shape != shape or not np.all(np.isfinite(v)):
                    raise ValueError(
                        f"reset option {key} must be finite numbers of shape {shape}, "
                        f"got {o[key]!r}"
                    )
                given[key] = v
        for i, factor in enumerate(given.get("thrust", ())):
            # a factor on the boat's thrust_scale: thrust_scale's declared range
            THRUST_SCALE.check(float(factor), f"reset option thrust[{i}]")
        lo, hi = _SPEED_RANGE
        for i, speed in enumerate(given.get("speeds", ())):
            # a start speed: initial_speed's declared range
            check_number(f"reset option speeds[{i}]", float(speed), lo, hi, "m/s")
        if given:
            if "starts" not in given or "goals" not in given:
                raise ValueError("reset options starts and goals must be given together")
            starts, goals = given["starts"], given["goals"]
            self.check_starts(starts, goals)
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

    def check_starts(self, starts: np.ndarray, goals: np.ndarray) -> None:
        """The ``starts`` and ``goals`` reset options checked: every one within
        ``area_radius`` of the world origin, no two starts closer than
        ``min_separation`` (as the drawn scenarios); ValueError naming the option."""
        c = self.config
        check_positions("starts", starts, c.area_radius)
        check_positions("goals", goals, c.area_radius)
        sep = np.linalg.norm(starts[:, None] - starts[None], axis=-1)
        sep[np.eye(self.K, dtype=bool)] = np.inf
        i, j = np.unravel_index(int(np.argmin(sep)), sep.shape)
        if sep[i, j] < c.min_separation:
            raise ValueError(
                f"reset option starts: boats {min(i, j)} and {max(i, j)} start {sep[i, j]:g} m "
                f"apart, closer than min_separation ({c.min_separation:g} m); lower "
                "min_separation to start them closer"
            )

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
