"""The envs' side of the sea: the strongest sea
and the longest centre-of-mass shift a randomisation can ask for, and new
seas drawn at reset.

The world itself (hull, ocean, wake) and the sea of a config (its wind speed
and spectrum) are made in the simulator layer: ``World.build``
(:mod:`boat_gym.simulator`); :func:`build_world` here is that with the
description given field by field.
"""

from __future__ import annotations

import numpy as np

from boat_gym.config import GRAVITY, BoatConfig, PhysicsConfig, SeaConfig
from boat_gym.simulator import sea_wind_speed, world_spectrum
from boat_gym.world import World

__all__ = ["build_world", "sea_wind_speed", "world_spectrum", "redraw_sea"]


def build_world(
    num_boats: int,
    sea: SeaConfig,
    boat: BoatConfig,
    physics: PhysicsConfig,
    shared_water: bool = False,
    seeds=None,
    world_of_boat=None,
    max_wind_speed: float | None = None,
    max_com_shift: float = 0.0,
    max_peak_period: float | None = None,
) -> World:
    """``World.build`` with the description given field by field: a
    :class:`boat_gym.simulator.SimConfig` of ``sea``, ``boat``, ``physics``
    and the ``max_*`` bounds (see :func:`boat_gym.simulator.build_world`)."""
    from boat_gym.simulator import SimConfig

    sim = SimConfig(
        sea=sea,
        boat=boat,
        physics=physics,
        max_wind_speed=max_wind_speed,
        max_peak_period=max_peak_period,
        max_com_shift=max_com_shift,
    )
    return World.build(
        num_boats, sim, shared_water=shared_water, world_of_boat=world_of_boat, seeds=seeds
    )


#: centre-of-mass shift (m) every env allows in reset options, beyond its
#: randomisation ranges
COM_SHIFT_ALLOWANCE = 1.0


def max_com_shift(randomization) -> float:
    """The longest centre-of-mass shift (m) an env must allow: its
    randomisation ranges' corner, at least :data:`COM_SHIFT_ALLOWANCE`."""
    r = randomization
    corner = [max(abs(lo), abs(hi)) for lo, hi in (r.com_shift_x, r.com_shift_y, r.com_shift_z)]
    return max(COM_SHIFT_ALLOWANCE, float(np.linalg.norm(corner)))


def max_wind_speed(sea: SeaConfig, randomization, gravity: float = GRAVITY) -> float:
    """The strongest wind (m/s) a sea config and its randomisation ranges can
    ask for (sea states under ``gravity``)."""
    u = sea_wind_speed(sea, gravity=gravity)
    if randomization.sea_state is not None:
        u = max(u, sea_wind_speed(sea, randomization.sea_state[1], gravity=gravity))
    if randomization.wind_speed is not None:
        u = max(u, float(randomization.wind_speed[1]))
    return u


def redraw_sea(world: World, worlds, rngs, sea: SeaConfig, options=None) -> None:
    """Draw new ambient seas for some worlds at reset, in one batched reset:
    new spectra from each world's generator, sea state / wind from that
    world's entry of ``options`` (a dict for all, or one dict per world)."""
    worlds = [int(w) for w in np.atleast_1d(worlds)]
    if options is None or isinstance(options, dict):
        options = [options or {}] * len(worlds)
    amb = world.water.ambient
    g = world.physics.gravity
    winds = [sea_wind_speed(sea, o.get("sea_state"), o.get("wind_speed"), g) for o in options]
    spectra = [world_spectrum(sea, o, g) for o in options]
    if world.water.calm:
        if max(winds, default=0.0) > 0.0 or any(sp is not None for sp in spectra):
            raise ValueError(
                "this env was made with calm water (sea_state=0): make it with sea_state in "
                "[1, 6] (or randomization.sea_state) to draw waves at reset"
            )
        return
    if not worlds:
        return
    seeds = [int(rng.integers(0, 2**31 - 1)) for rng in rngs]
    if len(seeds) != len(worlds):
        raise ValueError(
            f"redraw_sea needs one generator per world, got {len(seeds)} for {len(worlds)}"
        )
    directions = [float(o.get("wind_direction", sea.wind_direction)) for o in options]
    amb.reset(
        worlds=worlds, seed=seeds, wind_speed=winds, wind_direction=directions, spectrum=spectra
    )
