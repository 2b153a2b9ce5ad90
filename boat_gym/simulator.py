"""Assembling a simulated world from one description.

:class:`SimConfig` describes a world: the sea (ambient waves and wake), the
boat, the physics constants, and the most the sea and the boats will be
changed to at later resets (domain randomisation), which sizes the ocean
patch and the wake's hull windows. :func:`build_world` (``World.build``)
turns it into a :class:`boat_gym.world.World`: it builds the hull once, sizes
the wake window once, creates the ambient sea (an
:class:`~boat_gym.water.ocean.Ocean`, or :class:`~boat_gym.water.water.CalmSea`
for sea state 0) and the wake (a :class:`~boat_gym.water.wake.Wake`, or
:class:`~boat_gym.water.water.NoWake`), and hands them to the world.

Nothing here knows of Gymnasium; the envs, the benchmarks and ``play`` go
through here (the envs by :meth:`boat_gym.envs.spec.EnvSpec.sim_config`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from boat_gym.config import (
    GRAVITY,
    PEAK_PERIOD,
    WIND_SPEED,
    BoatConfig,
    PhysicsConfig,
    SeaConfig,
    _Validated,
    param,
)
from boat_gym.hull.mesh import Hull, make_hull
from boat_gym.world import World, check_count, check_flag, check_worlds

__all__ = [
    "SimConfig",
    "build_world",
    "boat_hull",
    "ocean_patch_size",
    "wake_hull_window",
    "sea_wind_speed",
    "world_spectrum",
]


def _section(cls, doc: str):
    return dataclasses.field(default_factory=cls, metadata={"unit": "", "doc": doc})


@dataclass(frozen=True)
class SimConfig(_Validated):
    """What a :class:`~boat_gym.world.World` is built from."""

    sea: SeaConfig = _section(SeaConfig, "the sea: ambient waves and the wake")
    boat: BoatConfig = _section(BoatConfig, "hull, mass, engine")
    physics: PhysicsConfig = _section(PhysicsConfig, "time step and force model")
    max_wind_speed: float | None = param(
        None,
        "m/s",
        "strongest wind the sea will be reset to: the default patch is sized for it "
        "(None: the sea's own; at most the wind_speed option's bound)",
        0.0,
        WIND_SPEED.hi,
    )
    max_peak_period: float | None = param(
        None,
        "s",
        "longest peak period a spectrum sea will be reset to: the patch holds 4 of its "
        "wavelengths (None: the sea's own; at most the tp option's bound)",
        0.0,
        PEAK_PERIOD.hi,
    )
    max_com_shift: float = param(
        0.0,
        "m",
        "longest centre-of-mass shift the boats will be given: the wake's hull windows "
        "are sized for the hull plus this",
        0.0,
        None,
    )

    def __post_init__(self):
        for name, cls in (("sea", SeaConfig), ("boat", BoatConfig), ("physics", PhysicsConfig)):
            if not isinstance(getattr(self, name), cls):
                raise TypeError(
                    f"{name} must be a {cls.__name__}, got {type(getattr(self, name)).__name__}"
                )
        super().__post_init__()


def boat_hull(boat: BoatConfig) -> Hull:
    """The hull of a boat config (ValueError for a bad mesh or hull_params)."""
    return make_hull(
        boat.hull,
        boat.hull_params,
        boat.mass,
        boat.com_offset,
        kg="default" if boat.kg is None else boat.kg,
        physics_mesh=boat.physics_mesh,
    )


def ocean_patch_size(
    sea: SeaConfig,
    wind_speed: float,
    max_wind_speed=None,
    max_peak_period=None,
    spectrum=None,
    gravity: float = GRAVITY,
):
    """The ocean patch L (m): the sea config's, else
    :func:`boat_gym.water.spectra.patch_size_for` the strongest wind and, for
    a sea of a ``spectrum``, its design wavelength and the longest reset peak
    period."""
    from boat_gym.water.spectra import patch_size_for

    if sea.ocean_patch:
        return sea.ocean_patch
    periods = [max_peak_period] if max_peak_period and spectrum is not None else []
    return patch_size_for([spectrum], [max(wind_speed, max_wind_speed or 0.0)], periods, gravity)


def wake_hull_window(sea: SeaConfig, hull: Hull, max_com_shift: float = 0.0) -> float:
    """Width (m) of the wake map rebuilt under each hull every step: the wake
    config's ``hull_window``, else the hull's reach plus the centre-of-mass
    shift allowance plus a texel, each side (at most the full map)."""
    cfg = sea.wake
    if cfg.hull_window is not None:
        return cfg.hull_window
    return min(cfg.map_size, 2.0 * (hull.reach + float(max_com_shift) + cfg.map_cell))


def build_world(
    num_boats: int,
    sim: SimConfig | None = None,
    *,
    shared_water: bool = False,
    shared_ocean: bool = False,
    world_of_boat=None,
    seeds=None,
    hull: Hull | None = None,
) -> World:
    """A :class:`World` of ``num_boats`` boats as ``sim`` describes it.

    Args:
        num_boats: B.
        sim: the description (default ``SimConfig()``: sea state 4 with a wake).
        shared_water: one sea for every boat: one ocean and one wake world
            (the boats meet each other's wakes and share a clock), instead
            of one per boat.
        shared_ocean: one ocean for every boat, each world keeping its own
            clock and wake (the ocean runs on a clock of its own): independent
            boats on one wave field. Not with ``shared_water``.
        world_of_boat: boats -> worlds, ``(num_boats,)`` ints >= 0 (default:
            one world per boat, or all on world 0 when ``shared_water``).
        seeds: per-ambient-world ocean seeds (ints; default 0, 1, ...).
        hull: the hull of ``sim.boat`` when the caller has built it already.
    """
    from boat_gym.water.water import Water

    sim = SimConfig() if sim is None else sim
    if not isinstance(sim, SimConfig):
        raise TypeError(f"sim must be a SimConfig, got {type(sim).__name__}")
    sea = sim.sea
    g = sim.physics.gravity
    B = check_count("num_boats", num_boats)
    shared_water = check_flag("shared_water", shared_water)
    shared_ocean = check_flag("shared_ocean", shared_ocean)
    if shared_water and shared_ocean:
        raise ValueError("shared_water and shared_ocean exclude each other: pick one")
    if world_of_boat is None:
        world_of_boat = np.zeros(B, dtype=np.int64) if shared_water else np.arange(B)
    world_of_boat = check_worlds(world_of_boat, B)
    num_worlds = int(world_of_boat.max()) + 1
    if hull is not None and not isinstance(hull, Hull):
        raise TypeError(f"hull must be a Hull, got {type(hull).__name__} {hull!r}")
    hull = boat_hull(sim.boat) if hull is None else hull
    ambient = None
    ambient_index = None
    u = sea_wind_speed(sea, gravity=g)
    spectrum = world_spectrum(sea, None, g)
    if u > 0.0 or (sim.max_wind_speed or 0.0) > 0.0 or spectrum is not None:
        from boat_gym.water.ocean import Ocean

        oceans = 1 if shared_ocean else num_worlds
        ambient = Ocean(
            num_worlds=oceans,
            resolution=sea.ocean_resolution,
            patch_size=ocean_patch_size(
                sea, u, sim.max_wind_speed, sim.max_peak_period, spectrum, g
            ),
            wind_speed=u,
            wind_direction=sea.wind_direction,
            choppiness=sea.choppiness,
            seed=list(seeds) if seeds is not None else list(range(oceans)),
            gravity=g,
            spectrum=spectrum,
        )
        ambient_index = np.zeros(B, dtype=np.int64) if shared_ocean else world_of_boat
    wake = None
    if sea.wake.active:
        from boat_gym.water.wake import Wake

        cfg = sea.wake
        # the hull reads the wake only under itself: rebuild just that window
        # every step (the full map is built for renders and surface queries)
        wake = Wake(
            B,
            boat_world=world_of_boat,
            config=cfg.replace(
                # the ring is per world: room for every boat of the fullest world
                capacity=cfg.capacity * int(np.bincount(world_of_boat).max()),
                speed=cfg.deep_water_speed(g) if cfg.speed is None else cfg.speed,
                hull_window=wake_hull_window(sea, hull, sim.max_com_shift),
            ),
        )
    water = Water(B, ambient=ambient, wake=wake, ambient_index=ambient_index)
    return World(
        B,
        boat=sim.boat,
        physics=sim.physics,
        water=water,
        world_of_boat=world_of_boat,
        hull=hull,
    )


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
