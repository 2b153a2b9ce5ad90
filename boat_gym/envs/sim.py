"""Building a simulated world (boats + water) from the env configuration.

This is the one place where the environments turn a :class:`SeaConfig`,
:class:`BoatConfig` and :class:`PhysicsConfig` into a
:class:`boat_gym.world.World` with its :class:`boat_gym.water.water.Water`.
"""

from __future__ import annotations

import numpy as np

from boat_gym.config import BoatConfig, PhysicsConfig, SeaConfig
from boat_gym.world import World

__all__ = ["build_world", "sea_wind_speed", "redraw_sea"]


def sea_wind_speed(sea: SeaConfig, sea_state: int | None = None, wind_speed=None) -> float:
    """Wind speed (m/s) for a sea: an explicit ``wind_speed`` wins, else the
    sea-state code's (0 for calm)."""
    if wind_speed is not None:
        return float(wind_speed)
    if sea.wind_speed is not None and sea_state is None:
        return float(sea.wind_speed)
    code = sea.sea_state if sea_state is None else int(sea_state)
    if code == 0:
        return 0.0
    from boat_gym.water.ocean import wind_speed_for_sea_state

    return float(wind_speed_for_sea_state(code))


def build_world(
    num_boats: int,
    sea: SeaConfig,
    boat: BoatConfig,
    physics: PhysicsConfig,
    shared_water: bool = False,
    seeds=None,
    world_of_boat=None,
) -> World:
    """A :class:`World` of ``num_boats`` boats on the configured sea.

    Args:
        shared_water: one ocean (and one wake world) for every boat instead
            of one per boat.
        seeds: per-ambient-world ocean seeds (ints).
        world_of_boat: boats -> worlds (default: one world per boat, or all
            on world 0 when ``shared_water``).
    """
    from boat_gym.water.water import Water

    B = int(num_boats)
    if world_of_boat is None:
        world_of_boat = np.zeros(B, dtype=np.int64) if shared_water else np.arange(B)
    world_of_boat = np.asarray(world_of_boat, dtype=np.int64)
    num_worlds = int(world_of_boat.max()) + 1
    ambient = None
    ambient_index = None
    u = sea_wind_speed(sea)
    if u > 0.0:
        from boat_gym.water.ocean import Ocean

        n_amb = num_worlds
        ambient = Ocean(
            num_worlds=n_amb,
            resolution=sea.ocean_resolution,
            patch_size=sea.ocean_patch,
            wind_speed=u,
            wind_direction=sea.wind_direction,
            choppiness=sea.choppiness,
            seed=seeds if seeds is not None else 0,
        )
        ambient_index = world_of_boat
    wake = None
    if sea.wake:
        from boat_gym.water.wake import Wake, WakeConfig

        wake = Wake(
            B,
            boat_world=world_of_boat,
            config=WakeConfig.rl(
                capacity=sea.wake_capacity,
                map_resolution=sea.wake_resolution,
                map_size=sea.wake_size,
                damping_time=sea.wake_damping_time,
            ),
        )
    water = Water(B, ambient=ambient, wake=wake, ambient_index=ambient_index)
    return World(B, boat=boat, physics=physics, water=water, world_of_boat=world_of_boat)


def redraw_sea(world: World, worlds, rngs, sea: SeaConfig, options: dict | None = None) -> None:
    """Draw new ambient seas for some worlds at reset (new spectra from each
    world's generator; sea state / wind from ``options`` when given)."""
    amb = world.water.ambient
    if world.water.calm or not hasattr(amb, "reset"):
        return
    options = options or {}
    u = sea_wind_speed(sea, options.get("sea_state"), options.get("wind_speed"))
    direction = float(options.get("wind_direction", sea.wind_direction))
    for w, rng in zip(np.atleast_1d(worlds), rngs, strict=True):
        amb.reset(
            worlds=[int(w)],
            seed=int(rng.integers(0, 2**31 - 1)),
            wind_speed=u,
            wind_direction=direction,
        )
