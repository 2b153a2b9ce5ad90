"""The shared machinery of boat_gym's environments.

A *task* (:class:`Task`) holds the logic of one kind of mission for a batch
of B boats, vectorised in numpy: initial states, observations, rewards,
termination. :class:`BoatEnv` is a thin Gymnasium env over a one-boat world
and one task; :class:`boat_gym.envs.vector.BoatVectorEnv` drives B boats with
the same task code in the same kernel launches.

Configuration: every env keyword belongs to one of the sections
:class:`~boat_gym.config.SeaConfig` (sea state, wind, wake),
:class:`~boat_gym.config.BoatConfig` (hull, mass, engine),
:class:`~boat_gym.config.PhysicsConfig` (given as ``physics={...}``),
:class:`RandomizationConfig` (``randomization={...}``), :class:`EnvOptions`
(observation / action modes, rendering) or the task's own config. A YAML file
(``config="configs/env/waypoint.yaml"``) gives the same keys; keywords
override it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from boat_gym.config import (
    COM_SHIFT,
    MASS_SCALE,
    PEAK_PERIOD,
    SEA_STATE,
    THRUST_SCALE,
    WAVE_HEIGHT,
    WIND_DIRECTION,
    WIND_SPEED,
    BoatConfig,
    PhysicsConfig,
    SeaConfig,
    _Validated,
    from_dict,
    load_yaml,
    param,
    suggest,
)
from boat_gym.world import World, quat_to_matrix

__all__ = [
    "Task",
    "BoatCore",
    "BoatEnv",
    "EnvOptions",
    "RandomizationConfig",
    "EnvSpec",
    "resolve_config",
    "body_frame",
    "euler_from_quat",
]

REASONS = ("", "success", "capsized", "out_of_area", "physics_error", "path_end")

#: why an env cannot be pickled or deep-copied
NO_COPY_MESSAGE = (
    "boat_gym envs cannot be pickled or copied (copy.deepcopy): their state lives in "
    "Taichi arrays of this process's runtime. Make another env with gymnasium.make(env_id, "
    "**kwargs) (seeded resets reproduce a state), and give subprocess vector envs a function "
    "that makes the env (AsyncVectorEnv(env_fns) / SubprocVecEnv(env_fns))."
)


@dataclass(frozen=True)
class EnvOptions(_Validated):
    """Observation and action modes, rendering."""

    obs_type: str = param(
        "state",
        "",
        "observation: state vector, pixels, or both",
        choices=("state", "pixels", "dict"),
    )
    action_type: str = param(
        "continuous", "", "continuous Box(2) or Discrete(15)", choices=("continuous", "discrete")
    )
    render_width: int = param(640, "px", "rgb_array frame width", 16, 4096)
    render_height: int = param(480, "px", "rgb_array frame height", 16, 4096)
    pixel_width: int = param(96, "px", "pixel observation width", 16, 1024)
    pixel_height: int = param(96, "px", "pixel observation height", 16, 1024)
    camera: str = param("chase", "", "render camera", choices=("chase", "top", "side", "orbit"))
    camera_distance: float = param(14.0, "m", "chase camera distance", 1.0, 500.0)
    camera_pitch: float = param(0.35, "rad", "chase camera elevation", 0.0, 1.55)
    camera_yaw: float = param(0.0, "rad", "chase camera azimuth relative to the heading", -7.0, 7.0)


@dataclass(frozen=True)
class RandomizationConfig(_Validated):
    """Ranges drawn uniformly at every reset (domain randomisation); equal
    bounds switch a parameter's randomisation off."""

    mass_scale: tuple = MASS_SCALE.param((1.0, 1.0), length=2)
    com_shift_x: tuple = COM_SHIFT.param((0.0, 0.0), "centre-of-mass shift forward", 2)
    com_shift_y: tuple = COM_SHIFT.param((0.0, 0.0), "centre-of-mass shift to port", 2)
    com_shift_z: tuple = COM_SHIFT.param((0.0, 0.0), "centre-of-mass shift upward", 2)
    thrust_scale: tuple = THRUST_SCALE.param((1.0, 1.0), length=2)
    current_speed: tuple = param(
        (0.0, 0.0), "m/s", "water current speed (random direction)", 0.0, 5.0, length=2
    )
    wind_speed: tuple | None = WIND_SPEED.param(
        None, "wind speed range (None: the sea config's)", 2
    )
    wind_direction: tuple | None = WIND_DIRECTION.param(
        None, "wind direction range (None: fixed)", 2
    )
    sea_state: tuple | None = SEA_STATE.param(None, "sea-state code range (None: fixed)", 2)
    sea_hs: tuple | None = WAVE_HEIGHT.param(
        None, "significant wave height range of the sea= spectrum (None: fixed)", 2
    )
    sea_tp: tuple | None = PEAK_PERIOD.param(
        None, "peak period range of the sea= spectrum (None: fixed)", 2
    )
    sea_direction: tuple | None = WIND_DIRECTION.param(
        None, "wave direction range of the sea= spectrum (None: fixed)", 2
    )


@dataclass(frozen=True)
class EnvSpec:
    """All the validated sections of one env's configuration."""

    sea: SeaConfig
    boat: BoatConfig
    physics: PhysicsConfig
    randomization: RandomizationConfig
    options: EnvOptions
    task: object

    def to_dict(self) -> dict:
        return {
            k: dataclasses.asdict(getattr(self, k))
            for k in ("sea", "boat", "physics", "randomization", "options", "task")
        }


_FLAT_SECTIONS = (("sea", SeaConfig), ("boat", BoatConfig), ("options", EnvOptions))


def resolve_config(task_config_cls, config=None, **kwargs) -> EnvSpec:
    """Merge a YAML file (or mapping) and keyword overrides into an :class:`EnvSpec`.

    Flat keys go to the section that declares them; ``physics`` and
    ``randomization`` take mappings. Unknown keys raise ValueError naming them.
    A task's own defaults of env keys (the config class's ``env_defaults``,
    e.g. a rougher sea) sit below the file and the keywords.
    """
    data: dict = dict(getattr(task_config_cls, "env_defaults", {}))
    if config is not None:
        data.update(load_yaml(config) if not isinstance(config, dict) else dict(config))
    for k in ("physics", "randomization", "wake"):
        if k in kwargs and k in data and isinstance(data[k], dict) and isinstance(kwargs[k], dict):
            kwargs[k] = {**data[k], **kwargs[k]}
    data.update(kwargs)
    sections: dict[str, dict] = {"sea": {}, "boat": {}, "options": {}, "task": {}}
    task_fields = {f.name for f in dataclasses.fields(task_config_cls)}
    owners = {f.name: name for name, cls in _FLAT_SECTIONS for f in dataclasses.fields(cls)}
    owners.update({k: n for n, cls in _FLAT_SECTIONS for k in getattr(cls, "deprecated_keys", {})})
    physics = data.pop("physics", None) or {}
    rand = data.pop("randomization", None) or {}
    if not isinstance(physics, dict):
        raise ValueError(f"physics must be a mapping of PhysicsConfig keys, got {physics!r}")
    if not isinstance(rand, dict):
        raise ValueError(f"randomization must be a mapping, got {rand!r}")
    unknown = []
    for key, value in data.items():
        if key in task_fields:
            sections["task"][key] = value
        elif key in owners:
            sections[owners[key]][key] = value
        else:
            unknown.append(key)
    if unknown:
        allowed = sorted(set(owners) | task_fields | {"physics", "randomization", "config"})
        raise ValueError(
            f"unknown env key(s) {sorted(unknown)}{suggest(sorted(unknown), allowed)}; "
            f"allowed keys: {allowed}"
        )
    return EnvSpec(
        sea=from_dict(SeaConfig, sections["sea"]),
        boat=from_dict(BoatConfig, sections["boat"]),
        physics=from_dict(PhysicsConfig, physics),
        randomization=from_dict(RandomizationConfig, rand),
        options=from_dict(EnvOptions, sections["options"]),
        task=from_dict(task_config_cls, sections["task"]),
    )


# ---------------------------------------------------------------- geometry
def euler_from_quat(q: np.ndarray) -> np.ndarray:
    """(roll, pitch, yaw) in rad of (..., 4) quaternions, R = Rz(yaw) Ry(pitch) Rx(roll)."""
    w, x, y, z = np.moveaxis(np.asarray(q, dtype=np.float64), -1, 0)
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.stack([roll, pitch, yaw], axis=-1)


def body_frame(R: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """World vectors (B, ..., 3) expressed in the body frames R (B, 3, 3)."""
    return np.einsum("bji,b...j->b...i", R, vectors)


# ---------------------------------------------------------------- tasks
class Task:
    """Vectorised task logic for B boats. Subclasses define the config class,
    the observation layout and the reward."""

    config_cls: type = None
    #: names of the state-observation entries (with units), in order
    obs_names: tuple[str, ...] = ()
    reward_terms: tuple[str, ...] = ()

    def __init__(self, config, num_boats: int, physics: PhysicsConfig) -> None:
        self.config = config
        self.num_boats = num_boats
        self.physics = physics
        self.prev_velocity = np.zeros((num_boats, 3))
        self.vertical_accel = np.zeros(num_boats)

    @property
    def obs_dim(self) -> int:
        return len(self.obs_names)

    # subclasses -----------------------------------------------------------
    def reset(self, idx: np.ndarray, rngs: list, world: World) -> None:
        """Choose initial states (and goals) for boats ``idx``; place them."""
        raise NotImplementedError

    def observe(self, world: World) -> np.ndarray:
        raise NotImplementedError

    def evaluate(self, world: World, actions: np.ndarray):
        """Returns (reward (B,), terms {name: (B,)}, success (B,) bool,
        done (B,) bool, reason (B,) int index into REASONS)."""
        raise NotImplementedError

    def markers(self, b: int) -> dict:
        return {}

    def task_info(self) -> dict:
        """Batched task-specific info entries ((B, ...) arrays)."""
        return {}

    # shared helpers -------------------------------------------------------
    def base_observation(self, world: World) -> tuple[np.ndarray, np.ndarray]:
        """Body-frame velocities and rates, attitude sin/cos: (B, 12) and R."""
        s = world.state_np
        R = quat_to_matrix(s[:, 3:7])
        v_b = body_frame(R, s[:, 7:10])
        w_b = body_frame(R, s[:, 10:13])
        e = euler_from_quat(s[:, 3:7])
        att = np.stack(
            [
                np.sin(e[:, 0]),
                np.cos(e[:, 0]),
                np.sin(e[:, 1]),
                np.cos(e[:, 1]),
                np.sin(e[:, 2]),
                np.cos(e[:, 2]),
            ],
            axis=1,
        )
        return np.concatenate([v_b, w_b, att], axis=1), R

    def place_level(
        self,
        world: World,
        idx: np.ndarray,
        xy: np.ndarray,
        yaw: np.ndarray,
        speed: np.ndarray | None = None,
    ) -> None:
        """Put boats level at their floating height over the local surface."""
        z_eq, a_wp = world.equilibrium_height()
        ms = world.bp_np[idx, 0] / world.hull.mass
        # heavier boats sit deeper: linear waterplane correction
        z = z_eq - (ms - 1.0) * world.hull.mass / (world.physics.rho * max(a_wp, 1e-6))
        pts = np.zeros((world.num_boats, 1, 2))
        pts[idx, 0] = xy
        h = world.surface_height(pts)[idx, 0]
        q = np.stack(
            [np.cos(yaw / 2), np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2)], axis=1
        )
        vel = None
        if speed is not None:
            vel = np.stack([speed * np.cos(yaw), speed * np.sin(yaw), np.zeros_like(yaw)], axis=1)
        world.set_state(idx, np.column_stack([xy, z + h]), q, vel)
        self.prev_velocity[idx] = 0.0 if vel is None else vel
        self.vertical_accel[idx] = 0.0

    def update_motion(self, world: World) -> None:
        v = world.velocity()
        self.vertical_accel = (v[:, 2] - self.prev_velocity[:, 2]) / self.physics.control_dt
        self.prev_velocity = v.copy()

    @staticmethod
    def capsized(world: World, limit_deg: float) -> np.ndarray:
        """Boats whose body z axis is tilted more than ``limit_deg`` from vertical."""
        R = quat_to_matrix(world.orientation())
        return R[:, 2, 2] < math.cos(math.radians(limit_deg))


# ---------------------------------------------------------------- the env
DISCRETE_THROTTLE = (-1.0, -0.5, 0.0, 0.5, 1.0)
DISCRETE_RUDDER = (-1.0, 0.0, 1.0)


def discrete_to_continuous(a: np.ndarray) -> np.ndarray:
    """Discrete(15) indices -> (throttle, rudder): index = 3 * throttle_i + rudder_i."""
    a = np.asarray(a, dtype=np.int64)
    return np.stack([np.take(DISCRETE_THROTTLE, a // 3), np.take(DISCRETE_RUDDER, a % 3)], axis=-1)


def validate_actions(actions, action_type: str, num: int) -> np.ndarray:
    """(num, 2) float64 [throttle, rudder] from user actions; ValueError on bad input."""
    if action_type == "discrete":
        a = np.asarray(actions)
        if a.shape not in ((num,), () if num == 1 else (num,)):
            raise ValueError(
                f"action must be an integer in [0, 14] (shape {(num,) if num > 1 else ()}), got shape {a.shape}"
            )
        if not np.issubdtype(a.dtype, np.integer):
            if not np.all(np.isfinite(a.astype(np.float64))) or np.any(a != np.round(a)):
                raise ValueError(f"action must be an integer in [0, 14], got {actions!r}")
        a = a.astype(np.int64).reshape(num)
        if np.any(a < 0) or np.any(a > 14):
            raise ValueError(f"action must be an integer in [0, 14], got {actions!r}")
        return discrete_to_continuous(a)
    if np.iscomplexobj(actions):
        raise ValueError(
            f"action must be real numbers [throttle, rudder] in [-1, 1], got {actions!r}"
        )
    try:
        a = np.asarray(actions, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(
            f"action must be numbers [throttle, rudder] in [-1, 1], got {actions!r}"
        ) from exc
    expect = (2,) if num == 1 else (num, 2)
    if a.shape != expect and not (num == 1 and a.shape == (1, 2)):
        raise ValueError(
            f"action must have shape {expect} ([throttle, rudder] in [-1, 1]), got {a.shape}"
        )
    a = a.reshape(num, 2)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"action must be finite [throttle, rudder] in [-1, 1], got {actions!r}")
    return np.clip(a, -1.0, 1.0)


class BoatCore:
    """Everything an env does, batched over B boats: the world, the task, the
    per-boat resets, observations and infos. :class:`BoatEnv` wraps it with
    B = 1, :class:`boat_gym.envs.vector.BoatVectorEnv` with B = num_envs."""

    def __init__(self, task_cls, num_boats: int, spec: EnvSpec, shared_water: bool = False) -> None:
        from boat_gym.hull.mesh import make_hull

        self.spec = spec
        self.num_boats = int(num_boats)
        self.shared_water = bool(shared_water)
        # the hull is checked now (a bad mesh path raises here); the world,
        # and with it the Taichi runtime, is built at the first reset
        make_hull(
            spec.boat.hull,
            spec.boat.hull_params,
            spec.boat.mass,
            spec.boat.com_offset,
            kg="default" if spec.boat.kg is None else spec.boat.kg,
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
        state_space = gym.spaces.Box(-np.inf, np.inf, (self.task.obs_dim,), np.float32)
        pix_space = gym.spaces.Box(0, 255, (o.pixel_height, o.pixel_width, 3), np.uint8)
        self.observation_space = {
            "state": state_space,
            "pixels": pix_space,
            "dict": gym.spaces.Dict({"state": state_space, "pixels": pix_space}),
        }[o.obs_type]

    @property
    def world(self) -> World:
        """The simulated world, built (and Taichi started) on first use."""
        if self.closed:
            raise RuntimeError(
                "this boat_gym env is closed; make a new one with gymnasium.make(...)"
            )
        if self._world is None:
            from boat_gym.envs.sim import build_world, max_com_shift, max_wind_speed

            spec = self.spec
            self._world = build_world(
                self.num_boats,
                spec.sea,
                spec.boat,
                spec.physics,
                shared_water=self.shared_water,
                max_wind_speed=max_wind_speed(spec.sea, spec.randomization),
                max_peak_period=spec.randomization.sea_tp[1] if spec.randomization.sea_tp else None,
                max_com_shift=max_com_shift(spec.randomization),
            )
        else:
            from boat_gym import backend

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
        worlds = np.unique(self.world.world_of_boat[idx])
        if not self.shared_water:
            self.world.reset_worlds(worlds)
        self.task.reset(idx, rngs, self.world)

    def step(self, actions: np.ndarray):
        """One control step of every boat with ``(B, 2)`` [throttle, rudder]."""
        self.world.set_controls(actions[:, 0], actions[:, 1])
        self.world.step()
        return self.task.evaluate(self.world, actions)

    def observations(self, boats=None):
        """Batched observations in the configured mode."""
        t = self.spec.options.obs_type
        state = None
        if t in ("state", "dict"):
            state = self.task.observe(self.world)
            state = np.nan_to_num(state, nan=0.0, posinf=0.0, neginf=0.0).astype(np.float32)
            if t == "state":
                return state
        o = self.spec.options
        pixels = np.stack(
            [self.render_frame(b, o.pixel_width, o.pixel_height) for b in range(self.num_boats)]
        )
        return pixels if t == "pixels" else {"state": state, "pixels": pixels}

    def infos(self, terms: dict, success: np.ndarray, reason: np.ndarray) -> dict:
        """Batched info: every entry has a leading boat dimension."""
        w = self.world
        f = w.forces()
        info = {
            "position": w.position().copy(),
            "velocity": w.velocity().copy(),
            "orientation": w.orientation().copy(),
            "angular_velocity": w.angular_velocity().copy(),
            "submerged_volume": w.submerged_volume().copy(),
            "forces": {
                k: f[k].copy() for k in ("buoyancy", "viscous", "pressure", "slamming", "thrust")
            },
            "is_success": np.asarray(success, dtype=bool).copy(),
            "termination_reason": np.array([REASONS[r] for r in reason], dtype=object),
            "time": w.time[w.world_of_boat].copy(),
            "num_wave_particles": self.wave_particles(),
        }
        info.update(
            {f"reward_{k}": np.asarray(v, dtype=np.float64).copy() for k, v in terms.items()}
        )
        info.update(self.task.task_info())
        return info

    def zero_terms(self) -> dict:
        return {k: np.zeros(self.num_boats) for k in self.task.reward_terms}

    def wave_particles(self) -> np.ndarray:
        """Live wave particles of each boat's world, ``(B,)`` int."""
        wake = self.world.water.wake
        n = np.asarray(getattr(wake, "num_particles", np.zeros(1)), dtype=np.int64).ravel()
        if n.size == 1:
            return np.full(self.num_boats, int(n[0]))
        return n[self.world.world_of_boat]

    def render_frame(
        self, b: int, width: int, height: int, camera=None, hud: bool = False
    ) -> np.ndarray:
        """One uint8 (height, width, 3) frame centred on boat ``b``."""
        from boat_gym.render import Camera, FoamStore, Renderer

        if self._foam is None:
            self._foam = FoamStore()
        key = (width, height)
        if key not in self._renderers:
            h = self.world.hull
            self._renderers[key] = Renderer(
                width, height, h.vertices, h.faces, foam_store=self._foam
            )
        o = self.spec.options
        cam = camera or Camera(
            mode=o.camera, yaw=o.camera_yaw, pitch=o.camera_pitch, distance=o.camera_distance
        )
        hud_lines = self.hud(b) if hud else None
        w = self.world
        w.advance_ambient(0.0)
        return self._renderers[key].render(
            w.water,
            w.state_np,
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
            "heading": f"{math.degrees(e[2]) % 360:5.1f} deg",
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


def _warn_no_render_mode(env) -> None:
    """Gymnasium's warning for ``render()`` on an env made without a render mode."""
    env_id = env.spec.id if getattr(env, "spec", None) is not None else type(env).__name__
    gym.logger.warn(
        "You are calling render method without specifying any render mode. "
        "You can specify the render_mode at initialization, "
        f'e.g. gym.make("{env_id}", render_mode="rgb_array")'
    )


class BoatEnv(gym.Env):
    """Base Gymnasium env: one boat, one task (see the task envs' docstrings)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}
    task_cls: type = Task

    def __init__(self, render_mode: str | None = None, config=None, **kwargs) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}"
            )
        self.render_mode = render_mode
        spec = resolve_config(self.task_cls.config_cls, config, **kwargs)
        self.core = BoatCore(self.task_cls, 1, spec)
        self.spec_cfg = spec
        self.task = self.core.task
        self.metadata = dict(self.metadata, render_fps=round(1.0 / spec.physics.control_dt))
        self.action_space = self.core.action_space
        self.observation_space = self.core.observation_space

    @property
    def world(self) -> World:
        """The simulated one-boat world (built at the first reset)."""
        return self.core.world

    def __getstate__(self):
        raise TypeError(NO_COPY_MESSAGE)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self.core.world  # noqa: B018  (raises if closed or in a forked child)
        super().reset(seed=seed)
        self.core.reset_boats([0], [self.np_random], options)
        info = unbatch(self.core.infos(self.core.zero_terms(), np.zeros(1, bool), np.zeros(1, int)))
        return self._obs(), info

    def step(self, action):
        a = validate_actions(action, self.spec_cfg.options.action_type, 1)
        reward, terms, success, done, reason = self.core.step(a)
        info = unbatch(self.core.infos(terms, success, reason))
        return self._obs(), float(reward[0]), bool(done[0]), False, info

    def _obs(self):
        obs = self.core.observations()
        if isinstance(obs, dict):
            return {k: v[0] for k, v in obs.items()}
        return obs[0]

    def render(self):
        if self.render_mode is None:
            _warn_no_render_mode(self)
            return None
        o = self.spec_cfg.options
        return self.core.render_frame(0, o.render_width, o.render_height)

    def render_frame(self, width: int, height: int, camera=None, hud: bool = False) -> np.ndarray:
        """A frame of any size and camera (the HUD drawn when ``hud``)."""
        return self.core.render_frame(0, width, height, camera, hud)

    def water_height(self, points) -> np.ndarray:
        """Total surface height z (m) at (K, 2) world (x, y) points, at the
        env's current time: ``(K,)``."""
        return self.world.surface_height(points)[0]

    def close(self) -> None:
        self.core.close()
