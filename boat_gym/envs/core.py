"""The batched env core: a world, a task, per-boat resets, observations, infos.

:class:`BoatCore` is everything an env does for B boats;
:class:`boat_gym.envs.env.BoatEnv` wraps it with B = 1 and
:class:`boat_gym.envs.vector.BoatVectorEnv` with B = num_envs.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

from boat_gym import backend
from boat_gym.envs.geometry import euler_from_quat, mesh_states
from boat_gym.envs.spec import EnvSpec
from boat_gym.envs.task import REASONS
from boat_gym.world import FORCE_NAMES, World

#: ``info["forces"]`` entries: the world's forces (World.forces) less gravity
INFO_FORCES = tuple(k for k in FORCE_NAMES if k != "gravity")
#: renderers (one per frame size, each with its frame buffers) an env keeps
MAX_RENDERERS = 4

__all__ = ["NO_COPY_MESSAGE", "BoatCore", "unbatch"]

#: why an env cannot be pickled or deep-copied
NO_COPY_MESSAGE = (
    "boat_gym envs cannot be pickled or copied (copy.deepcopy): their state lives in "
    "Taichi arrays of this process's runtime. Make another env with gymnasium.make(env_id, "
    "**kwargs) (seeded resets reproduce a state), and give subprocess vector envs a function "
    "that makes the env (AsyncVectorEnv(env_fns) / SubprocVecEnv(env_fns))."
)


class BoatCore:
    """Everything an env does, batched over B boats: the world, the task, the
    per-boat resets, observations and infos. :class:`BoatEnv` wraps it with
    B = 1, :class:`boat_gym.envs.vector.BoatVectorEnv` with B = num_envs."""

    def __init__(
        self,
        task_cls,
        num_boats: int,
        spec: EnvSpec,
        shared_water: bool = False,
        serial_physics: bool = False,
    ) -> None:
        from boat_gym.simulator import boat_hull

        self.serial_physics = bool(serial_physics)  # World.serial_physics
        self.spec = spec
        self.num_boats = int(num_boats)
        self.shared_water = bool(shared_water)
        # the hull is built now (a bad mesh path raises here) and handed to the
        # world, which (and with it the Taichi runtime) is built at the first reset
        self._hull = boat_hull(spec.boat)
        # a boat heavier than its hull's full displacement sinks: refused at make
        heaviest = spec.randomization.mass_scale[1]
        self._hull.check_floats(
            spec.physics.rho, heaviest, "mass" if heaviest == 1.0 else "randomization mass_scale"
        )
        self._world: World | None = None
        self.closed = False
        self.task = task_cls(spec.task, self.num_boats, spec.physics)
        self._renderers: dict = {}
        self._foam = None  # the renderers' shared foam history
        o = spec.options
        self.action_space = (
            gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
            if o.action_type == "continuous"
            else gym.spaces.Discrete(15)
        )
        self.residual = self._residual_baseline(o)
        state_space = gym.spaces.Box(-np.inf, np.inf, (self.task.obs_dim,), np.float32)
        pix_space = gym.spaces.Box(0, 255, (o.pixel_height, o.pixel_width, 3), np.uint8)
        self.observation_space = {
            "state": state_space,
            "pixels": pix_space,
            "dict": gym.spaces.Dict({"state": state_space, "pixels": pix_space}),
        }[o.obs_type]

    def _residual_baseline(self, o):
        """The baseline controller of ``options.residual`` (None for ``"none"``),
        with its default gains."""
        if o.residual == "none":
            if o.residual_cost != 0.0:
                raise ValueError(
                    f"residual_cost ({o.residual_cost}) costs a correction to a baseline: it "
                    "needs a residual baseline (residual='los', ...), got residual='none'"
                )
            return None
        from boat_gym.baselines import BASELINES
        from boat_gym.baselines.core import task_class

        if o.action_type != "continuous":
            raise ValueError(
                f"residual={o.residual!r} adds a correction to a continuous action: it needs "
                f"action_type='continuous', got {o.action_type!r}"
            )
        cls = BASELINES[o.residual]
        ids = [i for i in cls.env_ids if task_class(i) is type(self.task)]
        if not ids:
            raise ValueError(
                f"residual={o.residual!r} is a baseline of {list(cls.env_ids)}, not of this "
                f"{type(self.task).__name__.removesuffix('Task')} env: choose one that drives "
                "it (boat_gym.baselines.TASK_BASELINES) or 'none'"
            )
        # sized for the boats at its first act, which follows their first resets
        return cls(ids[0], dt=self.spec.physics.control_dt)

    def applied_actions(self, actions: np.ndarray) -> np.ndarray:
        """The ``(B, 2)`` controls that ``actions`` command: the actions
        themselves, or with ``residual`` the baseline's action for the
        present state observations plus them, clipped to [-1, 1] (the
        baseline's memory advances by one step)."""
        if self.residual is None:
            return actions
        obs = np.array(self.task.observe(self.world), dtype=np.float64)
        obs[~np.isfinite(obs)] = 0.0
        return np.clip(self.residual.act(obs) + actions, -1.0, 1.0)

    @property
    def world(self) -> World:
        """The simulated world, built (and Taichi started) on first use."""
        if self.closed:
            raise RuntimeError(
                "this boat_gym env is closed; make a new one with gymnasium.make(...)"
            )
        if self._world is None:
            self._world = World.build(
                self.num_boats,
                self.spec.sim_config(),
                # sub-envs share the wave field, never a wake or a clock
                shared_ocean=self.shared_water,
                hull=self._hull,
            )
            self._world.serial_physics = self.serial_physics
        else:
            backend._check_process()
        return self._world

    def __getstate__(self):
        raise TypeError(NO_COPY_MESSAGE)

    @property
    def control_dt(self) -> float:
        return self.spec.physics.control_dt

    def reset_boats(self, idx, rngs, options: dict | None = None) -> None:
        """Randomise, restart the clocks of and place boats ``idx``."""
        from boat_gym.envs.randomize import apply_randomization

        idx = np.atleast_1d(np.asarray(idx, dtype=np.int64))
        apply_randomization(self.world, idx, rngs, self.spec, options, redraw=not self.shared_water)
        self.world.reset_worlds(np.unique(self.world.world_of_boat[idx]))
        self.task.reset(idx, rngs, self.world)
        if self.residual is not None:
            self.residual.reset(idx)

    def step(self, actions: np.ndarray):
        """One control step of every boat with ``(B, 2)`` [throttle, rudder]
        (with ``residual``: the corrections to the baseline's; the task's
        reward, its action cost included, is of the controls applied, plus
        the term ``correction``, ``-residual_cost |actions|^2``)."""
        applied = self.applied_actions(actions)
        self.world.set_controls(applied[:, 0], applied[:, 1])
        self.world.step()
        out = self.task.evaluate(self.world, applied)
        if self.residual is None:
            return out
        reward, terms, success, done, reason = out
        a = np.asarray(actions, dtype=np.float64)
        correction = -self.spec.options.residual_cost * (a[:, 0] * a[:, 0] + a[:, 1] * a[:, 1])
        return reward + correction, {**terms, "correction": correction}, success, done, reason

    def observations(self, boats=None):
        """Batched observations in the configured mode."""
        t = self.spec.options.obs_type
        state = None
        if t in ("state", "dict"):
            state = np.array(self.task.observe(self.world), dtype=np.float32)
            finite = np.isfinite(state)
            if not finite.all():  # NaN and +-inf (also float32 overflow) read as 0
                state[~finite] = 0.0
            if t == "state":
                return state
        pixels = self.render_frames()
        return pixels if t == "pixels" else {"state": state, "pixels": pixels}

    def infos(
        self, terms: dict, success: np.ndarray, reason: np.ndarray, copy: bool = True
    ) -> dict:
        """Batched info: every entry has a leading boat dimension. With
        ``copy=False`` some entries are views of the world's host arrays, for
        a caller that copies what it keeps (as :func:`unbatch` does)."""
        w = self.world
        f = w.forces()
        c = np.copy if copy else np.asarray
        info = {
            "position": c(w.position()),
            "velocity": c(w.velocity()),
            "orientation": c(w.orientation()),
            "angular_velocity": c(w.angular_velocity()),
            "submerged_volume": c(w.submerged_volume()),
            "forces": {k: c(f[k]) for k in INFO_FORCES},
            "is_success": np.array(success, dtype=bool),
            "termination_reason": np.array([REASONS[r] for r in reason], dtype=object),
            "time": w.time[w.world_of_boat],
            "num_wave_particles": self.wave_particles(),
        }
        info.update({f"reward_{k}": np.array(v, dtype=np.float64) for k, v in terms.items()})
        info.update(self.task.task_info())
        return info

    def info_of(self, terms: dict, success: np.ndarray, reason: np.ndarray, b: int = 0) -> dict:
        """Boat ``b``'s info: ``unbatch(self.infos(terms, success, reason), b)``
        (the same keys, Python scalars and array copies), built directly
        (the single env's per-step path; about 0.6x the time of building the
        batched info and unbatching it)."""
        w = self.world
        f = w.forces()
        info = {
            "position": w.position()[b].copy(),
            "velocity": w.velocity()[b].copy(),
            "orientation": w.orientation()[b].copy(),
            "angular_velocity": w.angular_velocity()[b].copy(),
            "submerged_volume": float(w.submerged_volume()[b]),
            "forces": {k: f[k][b].copy() for k in INFO_FORCES},
            "is_success": bool(success[b]),
            "termination_reason": REASONS[reason[b]],
            "time": float(w.time[w.world_of_boat[b]]),
            "num_wave_particles": int(self.wave_particles()[b]),
        }
        for k, v in terms.items():
            info[f"reward_{k}"] = float(v[b])
        info.update(unbatch(self.task.task_info(), b))
        return info

    def zero_terms(self) -> dict:
        terms = {k: np.zeros(self.num_boats) for k in self.task.reward_terms}
        if self.residual is not None:
            terms["correction"] = np.zeros(self.num_boats)
        return terms

    def wave_particles(self) -> np.ndarray:
        """Live wave particles of each boat's world, ``(B,)`` int."""
        n = np.asarray(self.world.water.wake.num_particles, dtype=np.int64).ravel()
        if n.size == 1:
            return np.full(self.num_boats, int(n[0]))
        return n[self.world.world_of_boat]

    def _renderer(self, width: int, height: int):
        from boat_gym.render import FoamStore, Renderer

        if self._foam is None:
            self._foam = FoamStore()
        key = (width, height)
        r = self._renderers.pop(key, None)  # re-inserted last: the dict is an LRU
        if r is None:
            h = self.world.hull
            r = Renderer(width, height, h.vertices, h.faces, foam_store=self._foam)
            while len(self._renderers) >= MAX_RENDERERS:  # frame buffers of sizes used longest ago
                self._renderers.pop(next(iter(self._renderers)))
        self._renderers[key] = r
        return r

    def _camera(self, camera=None):
        """The render camera: ``camera`` as given, or the one the env's options
        set, which must keep its eye outside the hull's bounding sphere: a
        ``camera_distance`` of at least the hull's reach from the centre of
        mass plus the look-at height and the near plane (its 4 m minimum is
        that of the default hull; a bigger hull needs more)."""
        from boat_gym.render import Camera

        if camera is not None:
            return camera
        o = self.spec.options
        cam = Camera(
            mode=o.camera, yaw=o.camera_yaw, pitch=o.camera_pitch, distance=o.camera_distance
        )
        reach = self.world.hull.reach
        least = reach + float(cam.target_height) + float(cam.near)
        if float(cam.distance) < least:
            raise ValueError(
                f"camera_distance must be at least {least:.2f} m for this hull (its reach from "
                f"the centre of mass {reach:.2f} m + the look-at height {cam.target_height:g} m "
                f"+ the near plane {cam.near:g} m: nearer, the eye is inside the hull's bounding "
                f"sphere), got {float(cam.distance):g} m"
            )
        return cam

    def render_frames(self) -> np.ndarray:
        """The pixel observations: ``uint8 (B, pixel_height, pixel_width, 3)``,
        one chase frame per boat, all rendered in one kernel launch (the
        same images as :meth:`render_frame` of each boat)."""
        o = self.spec.options
        w = self.world
        w.ambient_for_render()
        times = w.time[w.world_of_boat]
        return self._renderer(o.pixel_width, o.pixel_height).render_batch(
            w.water,
            mesh_states(w),
            self._camera(),
            markers=[self.task.markers(b) for b in range(self.num_boats)],
            throttle=w.controls_applied()[:, 0],
            times=[float(t) for t in times],
        )

    def render_frame(
        self, b: int, width: int, height: int, camera=None, hud: bool = False
    ) -> np.ndarray:
        """One uint8 (height, width, 3) frame centred on boat ``b``."""
        cam = self._camera(camera)
        hud_lines = self.hud(b) if hud else None
        w = self.world
        w.ambient_for_render()
        return self._renderer(width, height).render(
            w.water,
            mesh_states(w),
            cam,
            boat_index=b,
            markers=self.task.markers(b),
            hud=hud_lines,
            throttle=w.controls_applied()[:, 0],
            time=float(w.time[w.world_of_boat[b]]),
        )

    def hud(self, b: int) -> dict:
        s = self.world.state_np[b]
        e = euler_from_quat(s[3:7])
        thr, rud = self.world.controls_applied()[b]
        return {
            "speed": f"{np.linalg.norm(s[7:9]):5.2f} m/s",
            # rounded before the wrap: 359.96 deg shows as 0.0, not 360.0
            "heading": f"{round(math.degrees(e[2]), 1) % 360:5.1f} deg",
            "throttle": f"{thr:+.2f}",
            "rudder": f"{rud:+.2f}",
        }

    def close(self) -> None:
        """Free the world and the renderers; later resets and steps raise.
        Safe to call more than once."""
        self._renderers.clear()
        self._foam = None
        self._world = None
        self.closed = True


def unbatch(info: dict, b: int = 0) -> dict:
    """Entry ``b`` of a batched info dict, with Python scalars."""
    out = {}
    for k, v in info.items():
        if isinstance(v, dict):
            out[k] = unbatch(v, b)
        else:
            x = v[b]
            if isinstance(x, np.generic):
                x = x.item()
            elif isinstance(x, np.ndarray):
                x = x.copy()
            out[k] = x
    return out
