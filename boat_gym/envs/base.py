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
    BoatConfig,
    PhysicsConfig,
    SeaConfig,
    _Validated,
    from_dict,
    load_yaml,
    param,
)
from boat_gym.world import World, quat_to_matrix

__all__ = [
    "Task",
    "BoatEnv",
    "EnvOptions",
    "RandomizationConfig",
    "EnvSpec",
    "resolve_config",
    "body_frame",
    "euler_from_quat",
]

REASONS = ("", "success", "capsized", "out_of_area", "physics_error")


@dataclass(frozen=True)
class EnvOptions(_Validated):
    """Observation and action modes, rendering."""

    obs_type: str = param("state", "", "observation: state vector, pixels, or both", choices=("state", "pixels", "dict"))
    action_type: str = param("continuous", "", "continuous Box(2) or Discrete(15)", choices=("continuous", "discrete"))
    render_width: int = param(640, "px", "rgb_array frame width", 16, 4096)
    render_height: int = param(480, "px", "rgb_array frame height", 16, 4096)
    pixel_width: int = param(96, "px", "pixel observation width", 16, 1024)
    pixel_height: int = param(96, "px", "pixel observation height", 16, 1024)
    camera: str = param("chase", "", "render camera", choices=("chase", "top"))
    camera_distance: float = param(14.0, "m", "chase camera distance", 1.0, 500.0)
    camera_pitch: float = param(0.35, "rad", "chase camera elevation", 0.0, 1.55)
    camera_yaw: float = param(0.0, "rad", "chase camera azimuth relative to the heading", -7.0, 7.0)


@dataclass(frozen=True)
class RandomizationConfig(_Validated):
    """Ranges drawn uniformly at every reset (domain randomisation); equal
    bounds switch a parameter's randomisation off."""

    mass_scale: tuple = param((1.0, 1.0), "", "factor on the hull's mass and inertia", 0.2, 5.0, length=2)
    com_shift_x: tuple = param((0.0, 0.0), "m", "centre-of-mass shift forward", -5.0, 5.0, length=2)
    com_shift_y: tuple = param((0.0, 0.0), "m", "centre-of-mass shift to port", -5.0, 5.0, length=2)
    com_shift_z: tuple = param((0.0, 0.0), "m", "centre-of-mass shift upward", -5.0, 5.0, length=2)
    thrust_scale: tuple = param((1.0, 1.0), "", "factor on thrust_max", 0.0, 5.0, length=2)
    current_speed: tuple = param((0.0, 0.0), "m/s", "water current speed (random direction)", 0.0, 5.0, length=2)
    wind_speed: tuple | None = param(None, "m/s", "wind speed range (None: the sea config's)", 0.0, 40.0, length=2)
    wind_direction: tuple | None = param(None, "rad", "wind direction range (None: fixed)", -7.0, 7.0, length=2)
    sea_state: tuple | None = param(None, "", "sea-state code range (None: fixed)", 0, 6, length=2)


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
        return {k: dataclasses.asdict(getattr(self, k)) for k in
                ("sea", "boat", "physics", "randomization", "options", "task")}


_FLAT_SECTIONS = (("sea", SeaConfig), ("boat", BoatConfig), ("options", EnvOptions))


def resolve_config(task_config_cls, config=None, **kwargs) -> EnvSpec:
    """Merge a YAML file (or mapping) and keyword overrides into an :class:`EnvSpec`.

    Flat keys go to the section that declares them; ``physics`` and
    ``randomization`` take mappings. Unknown keys raise ValueError naming them.
    """
    data: dict = {}
    if config is not None:
        data.update(load_yaml(config) if not isinstance(config, dict) else dict(config))
    for k in ("physics", "randomization"):
        if k in kwargs and k in data and isinstance(data[k], dict) and isinstance(kwargs[k], dict):
            kwargs[k] = {**data[k], **kwargs[k]}
    data.update(kwargs)
    sections: dict[str, dict] = {"sea": {}, "boat": {}, "options": {}, "task": {}}
    task_fields = {f.name for f in dataclasses.fields(task_config_cls)}
    owners = {f.name: name for name, cls in _FLAT_SECTIONS for f in dataclasses.fields(cls)}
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
        raise ValueError(f"unknown env key(s) {sorted(unknown)}; allowed keys: {allowed}")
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

    def task_info(self, b: int) -> dict:
        return {}

    # shared helpers -------------------------------------------------------
    def base_observation(self, world: World) -> tuple[np.ndarray, np.ndarray]:
        """Body-frame velocities and rates, attitude sin/cos: (B, 12) and R."""
        s = world.state_np
        R = quat_to_matrix(s[:, 3:7])
        v_b = body_frame(R, s[:, 7:10])
        w_b = body_frame(R, s[:, 10:13])
        e = euler_from_quat(s[:, 3:7])
        att = np.stack([np.sin(e[:, 0]), np.cos(e[:, 0]), np.sin(e[:, 1]), np.cos(e[:, 1]),
                        np.sin(e[:, 2]), np.cos(e[:, 2])], axis=1)
        return np.concatenate([v_b, w_b, att], axis=1), R

    def place_level(self, world: World, idx: np.ndarray, xy: np.ndarray, yaw: np.ndarray,
                    speed: np.ndarray | None = None) -> None:
        """Put boats level at their floating height over the local surface."""
        z_eq, a_wp = world.equilibrium_height()
        ms = world.bp_np[idx, 0] / world.hull.mass
        # heavier boats sit deeper: linear waterplane correction
        z = z_eq - (ms - 1.0) * world.hull.mass / (world.physics.rho * max(a_wp, 1e-6))
        pts = np.zeros((world.num_boats, 1, 2))
        pts[idx, 0] = xy
        h = world.surface_height(pts)[idx, 0]
        q = np.stack([np.cos(yaw / 2), np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2)], axis=1)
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
            raise ValueError(f"action must be an integer in [0, 14] (shape {(num,) if num > 1 else ()}), got shape {a.shape}")
        if not np.issubdtype(a.dtype, np.integer):
            if not np.all(np.isfinite(a.astype(np.float64))) or np.any(a != np.round(a)):
                raise ValueError(f"action must be an integer in [0, 14], got {actions!r}")
        a = a.astype(np.int64).reshape(num)
        if np.any(a < 0) or np.any(a > 14):
            raise ValueError(f"action must be an integer in [0, 14], got {actions!r}")
        return discrete_to_continuous(a)
    try:
        a = np.asarray(actions, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"action must be numbers [throttle, rudder] in [-1, 1], got {actions!r}") from exc
    expect = (2,) if num == 1 else (num, 2)
    if a.shape != expect and not (num == 1 and a.shape == (1, 2)):
        raise ValueError(f"action must have shape {expect} ([throttle, rudder] in [-1, 1]), got {a.shape}")
    a = a.reshape(num, 2)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"action must be finite [throttle, rudder] in [-1, 1], got {actions!r}")
    return np.clip(a, -1.0, 1.0)


class BoatEnv(gym.Env):
    """Base Gymnasium env: one boat, one task (see the task envs' docstrings)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}
    task_cls: type = Task

    def __init__(self, render_mode: str | None = None, config=None, **kwargs) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        self.render_mode = render_mode
        self.spec_cfg = resolve_config(self.task_cls.config_cls, config, **kwargs)
        from boat_gym.envs.sim import build_world

        s = self.spec_cfg
        self.world = build_world(1, s.sea, s.boat, s.physics)
        self.task = self.task_cls(s.task, 1, s.physics)
        self.metadata = dict(self.metadata, render_fps=round(1.0 / s.physics.control_dt))
        self.action_space = (
            gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
            if s.options.action_type == "continuous"
            else gym.spaces.Discrete(15)
        )
        state_space = gym.spaces.Box(-np.inf, np.inf, (self.task.obs_dim,), np.float32)
        o = s.options
        pix_space = gym.spaces.Box(0, 255, (o.pixel_height, o.pixel_width, 3), np.uint8)
        self.observation_space = {
            "state": state_space,
            "pixels": pix_space,
            "dict": gym.spaces.Dict({"state": state_space, "pixels": pix_space}),
        }[o.obs_type]
        self._renderers: dict = {}
        self._closed = False
        self._last_info: dict = {}

    # ------------------------------------------------------------------ gym API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        idx = np.array([0])
        rngs = [self.np_random]
        from boat_gym.envs.randomize import apply_randomization

        apply_randomization(self.world, idx, rngs, self.spec_cfg, options)
        self.world.reset_worlds(idx)
        self.task.reset(idx, rngs, self.world)
        obs = self._observation()
        zero = {k: 0.0 for k in self.task.reward_terms}
        info = self._info(zero, False, 0)
        return obs, info

    def step(self, action):
        a = validate_actions(action, self.spec_cfg.options.action_type, 1)
        self.world.set_controls(a[:, 0], a[:, 1])
        self.world.step()
        reward, terms, success, done, reason = self.task.evaluate(self.world, a)
        obs = self._observation()
        info = self._info({k: float(v[0]) for k, v in terms.items()}, bool(success[0]), int(reason[0]))
        return obs, float(reward[0]), bool(done[0]), False, info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        o = self.spec_cfg.options
        return self.render_frame(o.render_width, o.render_height)

    def close(self) -> None:
        self._renderers.clear()
        self._closed = True

    # ------------------------------------------------------------------ helpers
    def water_height(self, points) -> np.ndarray:
        """Total surface height z (m) at (K, 2) world (x, y) points, at the
        env's current time: ``(K,)``."""
        return self.world.surface_height(points)[0]

    def render_frame(self, width: int, height: int, camera=None, hud: bool = False) -> np.ndarray:
        """One uint8 (height, width, 3) frame of boat 0 from the configured camera."""
        from boat_gym.render import Camera, Renderer

        key = (width, height)
        if key not in self._renderers:
            self._renderers[key] = Renderer(width, height, self.world.hull.vertices, self.world.hull.faces)
        o = self.spec_cfg.options
        cam = camera or Camera(mode=o.camera, yaw=o.camera_yaw, pitch=o.camera_pitch, distance=o.camera_distance)
        hud_lines = None
        if hud:
            s = self.world.state_np[0]
            e = euler_from_quat(s[3:7])
            thr, rud = self.world.controls_applied()[0]
            hud_lines = {
                "speed": f"{np.linalg.norm(s[7:9]):5.2f} m/s",
                "heading": f"{math.degrees(e[2]) % 360:5.1f} deg",
                "throttle": f"{thr:+.2f}  rudder {rud:+.2f}",
            }
        self.world.water.ambient.advance(self.world._ambient_times(0.0))
        return self._renderers[key].render(
            self.world.water, self.world.state_np, cam, boat_index=0,
            markers=self.task.markers(0), hud=hud_lines,
        )

    def _observation(self):
        t = self.spec_cfg.options.obs_type
        state = None
        if t in ("state", "dict"):
            state = np.nan_to_num(self.task.observe(self.world)[0], posinf=0.0, neginf=0.0).astype(np.float32)
            if t == "state":
                return state
        o = self.spec_cfg.options
        pixels = self.render_frame(o.pixel_width, o.pixel_height)
        return pixels if t == "pixels" else {"state": state, "pixels": pixels}

    def _info(self, terms: dict, success: bool, reason: int) -> dict:
        w = self.world
        f = w.forces()
        info = {
            "position": w.position()[0].copy(),
            "velocity": w.velocity()[0].copy(),
            "orientation": w.orientation()[0].copy(),
            "angular_velocity": w.angular_velocity()[0].copy(),
            "submerged_volume": float(w.submerged_volume()[0]),
            "forces": {k: f[k][0].copy() for k in ("buoyancy", "viscous", "pressure", "slamming", "thrust")},
            "is_success": bool(success),
            "termination_reason": REASONS[reason],
            "time": float(w.time[0]),
            "num_wave_particles": int(np.asarray(getattr(w.water.wake, "num_particles", [0])).sum()),
        }
        info.update({f"reward_{k}": float(v) for k, v in terms.items()})
        info.update(self.task.task_info(0))
        self._last_info = info
        return info
