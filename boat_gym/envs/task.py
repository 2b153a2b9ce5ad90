"""The task interface: one kind of mission for a batch of B boats.

A :class:`Task` holds the logic of a mission, vectorised in numpy over the B
boats of a :class:`boat_gym.world.World`: initial states, observations,
rewards, termination. The single env and the vector env run the same task code.
"""

from __future__ import annotations

import math

import numpy as np

from boat_gym.config import PhysicsConfig
from boat_gym.envs.geometry import attitude_sin_cos, body_frame
from boat_gym.world import World

__all__ = ["REASONS", "Task", "kernel_reward"]

REASONS = ("", "success", "capsized", "out_of_area", "physics_error", "path_end")


def kernel_reward(error, weight: float, scale: float, linear_cost: float = 0.0) -> np.ndarray:
    """A task's reward for holding an error near zero, per boat:
    ``weight exp(-(error / scale)^2) - linear_cost |error|``. The kernel is
    flat a few ``scale`` from zero; ``linear_cost`` keeps a slope there."""
    reward = weight * np.exp(-((np.asarray(error) / scale) ** 2))
    return reward - linear_cost * np.abs(error) if linear_cost else reward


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
        R = world.rotation()
        out = np.empty((s.shape[0], 12))
        # velocity and angular velocity together: (B, 2, 3) in the body frame
        out[:, :6] = body_frame(R, s[:, 7:13].reshape(-1, 2, 3)).reshape(-1, 6)
        out[:, 6:] = attitude_sin_cos(R)  # sin roll, cos roll, sin pitch, ...
        return out, R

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
        ms = world.boat_params(idx)["mass_scale"]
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
        return world.rotation()[:, 2, 2] < math.cos(math.radians(limit_deg))
