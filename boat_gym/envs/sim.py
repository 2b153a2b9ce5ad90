"""Building a simulated world (boats + water) from the env configuration.

This is the one place where the environments turn a :class:`SeaConfig`,
:class:`BoatConfig` and :class:`PhysicsConfig` into a
:class:`boat_gym.world.World` with its :class:`boat_gym.water.water.Water`.
"""

from __future__ import annotations

import numpy as np

from boat_gym.config import GRAVITY, BoatConfig, PhysicsConfig, SeaConfig
from boat_gym.world import World

__all__ = ["build_world", "sea_wind_speed", "redraw_sea"]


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
    """A :class:`World` of ``num_boats`` boats on the configured sea.

    Args:
        shared_water: one ocean (and one wake world) for every boat instead
            of one per boat.
        max_wind_speed: the strongest wind (m/s) the sea will be reset to
            (domain randomisation): the default patch is sized for it.
        max_peak_period: the longest peak period (s) a spectrum sea will be
            reset to (randomisation of ``sea_tp``): the patch holds 4 of its
            wavelengths.
        max_com_shift: the longest centre-of-mass shift (m) randomisation
            will ask for: the wake's hull windows are sized for the hull
            plus this.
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
    g = physics.gravity
    u = sea_wind_speed(sea, gravity=g)
    spectrum = _world_spectrum(sea, {}, g)
    if u > 0.0 or (max_wind_speed or 0.0) > 0.0 or spectrum is not None:
        from boat_gym.water.ocean import Ocean
        from boat_gym.water.spectra import patch_size_for

        periods = [max_peak_period] if max_peak_period and spectrum is not None else []
        patch = sea.ocean_patch or patch_size_for(
            [spectrum], [max(u, max_wind_speed or 0.0)], periods, g
        )
        ambient = Ocean(
            num_worlds=num_worlds,
            resolution=sea.ocean_resolution,
            patch_size=patch,
            wind_speed=u,
            wind_direction=sea.wind_direction,
            choppiness=sea.choppiness,
            seed=list(seeds) if seeds is not None else list(range(num_worlds)),
            gravity=g,
            spectrum=spectrum,
        )
        ambient_index = world_of_boat
    wake = None
    if sea.wake.active:
        from boat_gym.hull.mesh import make_hull
        from boat_gym.water.wake import Wake

        cfg = sea.wake
        window = cfg.hull_window
        if window is None:
            # the hull reads the wake only under itself: rebuild just that window
            # every step (the full map is built for renders and surface queries)
            h = make_hull(
                boat.hull,
                boat.hull_params,
                boat.mass,
                boat.com_offset,
                kg="default" if boat.kg is None else boat.kg,
            )
            window = min(cfg.map_size, 2.0 * (h.reach + float(max_com_shift) + cfg.map_cell))
        wake = Wake(
            B,
            boat_world=world_of_boat,
            config=cfg.replace(
                # the ring is per world: room for every boat of the fullest world
                capacity=cfg.capacity * int(np.bincount(world_of_boat).max()),
                speed=cfg.deep_water_speed(g) if cfg.speed is None else cfg.speed,
                hull_window=window,
            ),
        )
    water = Water(B, ambient=ambient, wake=wake, ambient_index=ambient_index)
    return World(B, boat=boat, physics=physics, water=water, world_of_boat=world_of_boat)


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
    spectra = [_world_spectrum(sea, o, g) for o in options]
    if world.water.calm or not hasattr(amb, "reset"):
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


def _world_spectrum(sea: SeaConfig, options: dict, gravity: float = GRAVITY):
    """The SeaSpectrum of one world at reset (None: calm, or the Phillips sea
    of an explicit wind speed): the ``sea`` option (a mapping); else, when the
    options or the config pose a sea state, that code's spectrum
    (:meth:`SeaSpectrum.from_sea_state`, the one sea-state table); else the
    config's spectrum with the randomised ``hs`` / ``tp`` / ``direction`` of
    the options."""
    from boat_gym.water.spectra import SeaSpectrum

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
