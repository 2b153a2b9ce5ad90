"""The envs' side of the sea: wind speeds of sea configs, the strongest sea
and the longest centre-of-mass shift a randomisation can ask for, and new
seas drawn at reset.

The world itself (hull, ocean, wake) is assembled by ``World.build``
(:mod:`boat_gym.simulator`); :func:`build_world` here is that with the
description given field by field.
"""

from __future__ import annotations

import numpy as np

from boat_gym.config import GRAVITY, BoatConfig, PhysicsConfig, SeaConfig
from boat_gym.world import World

__all__ = ["build_world", "sea_wind_speed", "world_spectrum", "redraw_sea"]


def sea_wind_speed(
    sea: SeaConfig, sea_state: int | None = None, wind_speed=None, gravity: float = GRAVITY
) -> float:
    """Wind speed (m/s) for a sea: an explicit ``wind_speed`` wins, else the
    sea-state code's (:func:`boat_gym.water.spectra.sea_state_wind_speed`
    under ``gravity``, 0 for calm). Values come checked (config fields, reset
    options)."""
    if wind_speed is not None:
        return float(wind_speed)
    if sea.wind_speed is not None and sea_state is None:
        return float(sea.wind_speed)
    from boat_gym.water.spectra import sea_state_wind_speed

    code = sea.sea_state if sea_state is None else sea_state
    return float(sea_state_wind_speed(code, gravity))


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


def world_spectrum(sea: SeaConfig, options: dict | None = None, gravity: float = GRAVITY):
    """The SeaSpectrum of one world (None: calm, or the Phillips sea of an
    explicit wind speed), at build (no ``options``) or at reset: the ``sea``
    option (a mapping); else, when the options or the config pose a sea
    state, that code's spectrum (:meth:`SeaSpectrum.from_sea_state`, the one
    sea-state table); else the config's spectrum with the randomised ``hs`` /
    ``tp`` / ``direction`` of the options."""
    from boat_gym.water.spectra import SeaSpectrum

    options = options or {}
    if options.get("sea") is not None:
        return SeaSpectrum.from_dict(options["sea"], gravity)
    if "wind_speed" in options or (sea.wind_speed is not None and "sea_state" not in options):
        return None
    if sea.sea is None or "sea_state" in options:
        code = options.get("sea_state", sea.sea_state)
        direction = options.get("wind_direction", sea.wind_direction)
        return SeaSpectrum.from_sea_state(code, direction, gravity=gravity)
    drawn = {k: options[f"sea_{k}"] for k in ("hs", "tp", "direction") if f"sea_{k}" in options}
    return SeaSpectrum.from_dict({**sea.sea, **drawn}, gravity)
