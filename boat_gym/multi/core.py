"""M worlds of K boats in one :class:`boat_gym.world.World`: the batched
machinery under the PettingZoo env and the vectorised training env.

Boat ``b`` is boat ``b % K`` of world ``b // K``. Each world has its own
clock, ocean and wake particles; the K boats of a world share that ocean
and feel each other's wakes. One :meth:`MultiCore.step` is one
:meth:`World.step` (one set of kernel launches for all M K boats).

A boat that is out of its episode (goal reached, collision, capsize, ...)
is *parked*: moved at rest to a berth far outside the playing area
(``PARK_DISTANCE`` m from its world's origin) with the engine off, so that it
neither blocks nor pushes the boats still racing, until its world resets.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from gymnasium.utils import seeding

from boat_gym.config import suggest
from boat_gym.envs.base import EnvSpec, euler_from_quat, resolve_config
from boat_gym.envs.core import MAX_RENDERERS
from boat_gym.envs.geometry import mesh_states
from boat_gym.multi.collision import HullBox
from boat_gym.multi.crossing import CrossingTask
from boat_gym.multi.race import RaceTask
from boat_gym.multi.tasks import REASONS
from boat_gym.world import World, check_count, is_int

#: task name -> task class
TASKS = {"crossing": CrossingTask, "race": RaceTask}

__all__ = [
    "TASKS",
    "MultiCore",
    "make_spec",
    "check_reset_options",
    "check_seed",
    "ID_PREFIX",
    "PARK_DISTANCE",
    "RESET_KEYS",
    "SCENARIO_KEYS",
]

#: config ids of the multi-boat tasks: ``ID_PREFIX + task``
ID_PREFIX = "boat_gym/multi/"
#: m, distance of the parking berths from the world origin
PARK_DISTANCE = 5000.0
#: m, distance between two berths
PARK_SPACING = 50.0
#: reset options that set a scenario (crossing: the first five; race: buoys)
SCENARIO_KEYS = ("starts", "headings", "goals", "speeds", "thrust", "buoys")


def _reset_keys():
    from boat_gym.envs.randomize import RESET_OPTIONS

    return tuple(RESET_OPTIONS) + SCENARIO_KEYS


#: every key ``reset(options=...)`` accepts
RESET_KEYS = _reset_keys()


def check_reset_options(options, task: str | None = None) -> Mapping:
    """``options`` (None: none) checked to be a mapping of :data:`RESET_KEYS`
    (ValueError naming an unknown key and the closest known one) and, with
    ``task``, to hold no scenario key of another task (ValueError naming the
    task whose option it is); the values are checked where they are used."""
    if options is None:
        return {}
    keys = RESET_KEYS
    if task is not None:
        own = TASKS[task].scenario_keys
        keys = tuple(k for k in RESET_KEYS if k not in SCENARIO_KEYS or k in own)
    if not isinstance(options, Mapping):
        raise ValueError(f"reset options must be a mapping of {list(keys)}, got {options!r}")
    unknown = sorted(set(options) - set(RESET_KEYS), key=str)
    if unknown:
        raise ValueError(
            f"unknown reset option(s) {unknown}{suggest(unknown, keys)}; allowed: {list(keys)}"
        )
    other = [k for k in SCENARIO_KEYS if k in options and k not in keys]
    if other:
        whose = {k: [t for t, cls in TASKS.items() if k in cls.scenario_keys] for k in other}
        text = ", ".join(f"{k!r} is the {' and '.join(whose[k])} task's" for k in other)
        raise ValueError(
            f"reset option(s) {other} not read by the {task} task ({text}); the {task} "
            f"task's scenario options: {list(TASKS[task].scenario_keys)}"
        )
    return options


def check_seed(seed, name: str = "seed") -> int | None:
    """``seed`` as an int >= 0 or None: a Python or NumPy int (a 0-d int
    array too), not a bool, a float or a string (ValueError naming ``name``)."""
    if seed is None:
        return None
    if isinstance(seed, np.ndarray) and seed.ndim == 0:
        seed = seed.item()
    if not is_int(seed) or seed < 0:
        raise ValueError(f"{name} must be None or an int >= 0, got {seed!r}")
    return int(seed)


def make_spec(task: str, config=None, **kwargs) -> EnvSpec:
    """The validated configuration of a multi-boat task (``task`` in ``TASKS``)."""
    if task not in TASKS:
        raise ValueError(f"task must be one of {sorted(TASKS)}, got {task!r}")
    return resolve_config(TASKS[task].config_cls, config, **kwargs)


class MultiCore:
    """The world, the task and the per-world resets of M worlds of K boats.

    Args:
        task: ``"crossing"`` or ``"race"``.
        num_worlds: M. num_boats: K (boats per world).
        spec: an :class:`EnvSpec` from :func:`make_spec`.
    """

    def __init__(self, task: str, num_worlds: int, num_boats: int, spec: EnvSpec) -> None:
        num_worlds = check_count("num_worlds", num_worlds)
        num_boats = check_count("num_boats", num_boats)
        if spec.options.obs_type != "state":
            raise ValueError(
                f"obs_type must be 'state' for the multi-boat envs, got {spec.options.obs_type!r}"
            )
        self.task_name = task
        self.spec = spec
        self.M, self.K = int(num_worlds), int(num_boats)
        self.B = self.M * self.K
        self.task = TASKS[task](spec.task, self.M, self.K, spec.physics)  # validates K
        self.world_of_boat = np.repeat(np.arange(self.M), self.K)
        # the patch is sized for the strongest randomised wind, not for the
        # longest randomised peak period (the single-boat envs size it for both)
        sim = spec.sim_config().replace(max_peak_period=None)
        self._world = World.build(self.B, sim, world_of_boat=self.world_of_boat)
        self.closed = False
        self.task.box = HullBox(self.world.hull.vertices, spec.task.collision_margin)
        self.alive = np.zeros(self.B, dtype=bool)
        self.reason = np.zeros(self.B, dtype=np.int64)
        self.success = np.zeros(self.B, dtype=bool)
        self.rngs = [seeding.np_random(None)[0] for _ in range(self.M)]
        self._renderers: dict = {}
        # the ``residual`` option: the baseline each action is added to
        self._residual = None
        if getattr(spec.task, "residual", "none") == "avoid":
            from boat_gym.multi.evaluate import avoiding_policy_for

            c = spec.task
            self._residual = avoiding_policy_for(
                {"num_neighbors": c.num_neighbors, "neighbor_cpa": c.neighbor_cpa}
            )

    @property
    def world(self) -> World:
        """The world of the M K boats (RuntimeError once :meth:`close` freed it)."""
        if self.closed:
            raise RuntimeError(
                "this boat_gym multi-boat env is closed; make a new one with "
                "boat_gym.multi.parallel_env(...)"
            )
        return self._world

    @property
    def obs_dim(self) -> int:
        return self.task.obs_dim

    def seed(self, seeds) -> None:
        """One seed per world, each an int >= 0 or None (None keeps that
        world's generator); ValueError naming ``seed`` otherwise."""
        seeds = list(seeds)
        if len(seeds) != self.M:
            raise ValueError(
                f"seed must be {self.M} ints >= 0 or None (one per world), got {seeds!r}"
            )
        checked = [
            check_seed(s, "seed" if self.M == 1 else f"seed[{m}]") for m, s in enumerate(seeds)
        ]
        for m, s in enumerate(checked):
            if s is not None:
                self.rngs[m] = seeding.np_random(s)[0]

    def reset_worlds(self, worlds, options: dict | None = None) -> None:
        """Randomise, redraw the sea of, restart and place the boats of ``worlds``.

        ``options``: the single-agent reset options (``mass_scale``,
        ``sea_state``, ...; see :mod:`boat_gym.envs.randomize`) plus the
        task's scenario keys (crossing: ``starts``, ``headings``, ``goals``,
        ``speeds``, ``thrust``; race: ``buoys``).
        """
        from boat_gym.envs.randomize import RESET_OPTIONS, apply_randomization

        options = dict(check_reset_options(options, self.task_name))
        rand = {k: v for k, v in options.items() if k in RESET_OPTIONS}
        scenario = {k: v for k, v in options.items() if k not in RESET_OPTIONS}
        for m in np.atleast_1d(worlds):
            m = int(m)
            rng = self.rngs[m]
            idx = self.task.boats_of(m)
            # the first boat draws the sea of its world, the others only their parameters
            apply_randomization(self.world, idx[:1], [rng], self.spec, rand, redraw=True)
            if self.K > 1:
                apply_randomization(
                    self.world, idx[1:], [rng] * (self.K - 1), self.spec, rand, redraw=False
                )
            self.world.reset_worlds([m])
            self.task.reset_world(m, rng, self.world, scenario)
            self.alive[idx] = True
            self.reason[idx] = 0
            self.success[idx] = False

    def step(self, actions: np.ndarray):
        """One control step with ``(B, 2)`` actions (ignored for parked boats).

        Returns ``(obs, reward, terms, success, done, reason)``: the
        observations ``(B, D)`` before the boats that ended are parked, then
        ``(B,)`` arrays; ``done`` marks the boats whose episode ended in this
        step (parked afterwards)."""
        a = np.asarray(actions, dtype=np.float64)
        # the action term costs the policy's own action: with ``residual``
        # its correction to the baseline, not the sum applied
        own = np.where(self.alive[:, None], a, 0.0)
        if self._residual is None:
            a = own
        else:
            a = np.clip(self._residual(self.observations()) + a, -1.0, 1.0)
            a = np.where(self.alive[:, None], a, 0.0)
        self.world.set_controls(a[:, 0], a[:, 1])
        self.world.step()
        reward, terms, success, done, reason = self.task.evaluate(self.world, own, self.alive)
        done &= self.alive
        self.reason = np.where(done, reason, self.reason)
        self.success |= success & done
        obs = self.observations()
        ended = np.flatnonzero(done)
        self.alive[ended] = False
        self.park(ended)
        return obs, reward, terms, success & done, done, reason

    def park(self, idx) -> None:
        """Move boats ``idx`` at rest, engine off, to their berths."""
        idx = np.atleast_1d(np.asarray(idx, dtype=np.int64))
        if len(idx) == 0:
            return
        m = idx // self.K
        k = idx % self.K
        xy = self.task.origin[m] + np.stack(
            [np.full(len(idx), PARK_DISTANCE), PARK_SPACING * k.astype(np.float64)], axis=1
        )
        yaw = np.zeros(len(idx))
        self.task.place_level(self.world, idx, xy, yaw, None)

    def observations(self) -> np.ndarray:
        """``(B, obs_dim)`` float32 (zeros for parked boats)."""
        obs = self.task.observe(self.world, self.alive)
        obs = np.nan_to_num(obs, nan=0.0, posinf=0.0, neginf=0.0).astype(np.float32)
        obs[~self.alive] = 0.0
        return obs

    def infos(self, terms: dict, reason: np.ndarray) -> dict:
        """Batched infos (leading dimension B)."""
        w = self.world
        info = {
            "position": w.position().copy(),
            "velocity": w.velocity().copy(),
            "heading": euler_from_quat(w.orientation())[:, 2],
            "is_success": self.success.copy(),
            "termination_reason": np.array([REASONS[r] for r in reason], dtype=object),
            "time": w.time[self.world_of_boat].copy(),
        }
        info.update({f"reward_{k}": np.asarray(v, dtype=np.float64) for k, v in terms.items()})
        info.update(self.task.task_info())
        return info

    def zero_terms(self) -> dict:
        return {k: np.zeros(self.B) for k in self.task.reward_terms}

    # ------------------------------------------------------------------ render
    def render_frame(self, m: int, width: int, height: int, camera=None) -> np.ndarray:
        """A frame of world ``m`` showing all its boats (one colour each,
        ``RenderConfig.hull_colors`` by the boat's index in the world), their
        wakes and the task's marks."""
        from boat_gym.render import Camera, Renderer

        key = (width, height)
        r = self._renderers.pop(key, None)  # re-inserted last: the dict is an LRU
        if r is None:
            h = self.world.hull
            r = Renderer(width, height, h.vertices, h.faces)
            while len(self._renderers) >= MAX_RENDERERS:  # the sizes used longest ago
                self._renderers.pop(next(iter(self._renderers)))
        self._renderers[key] = r
        idx = self.task.boats_of(m)
        live = idx[self.alive[idx]]
        pos = self.world.position()[live if len(live) else idx, :2]
        centre = pos.mean(axis=0)
        spread = float(np.max(np.linalg.norm(pos - centre, axis=1))) if len(pos) else 0.0
        follow = int((live if len(live) else idx)[np.argmin(np.linalg.norm(pos - centre, axis=1))])
        cam = camera or Camera(
            mode="chase",
            relative=False,
            yaw=-0.9,
            pitch=0.85,
            distance=max(25.0, 1.3 * spread + 18.0),
            fov=55.0,
        )
        self.world.ambient_for_render()
        return self._renderers[key].render(
            self.world.water,
            mesh_states(self.world),
            cam,
            boat_index=follow,
            markers=self.task.goal_markers(m),
            time=float(self.world.time[self.world.world_of_boat[follow]]),
        )

    def close(self) -> None:
        """Free the world and the renderers; later resets and steps raise
        RuntimeError. Safe to call more than once."""
        self._renderers.clear()
        self._world = None
        self.closed = True
