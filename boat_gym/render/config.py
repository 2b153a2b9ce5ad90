"""Look and cost of the renderer: :class:`RenderConfig`, and the scene
header (the ``S_*`` slots of :mod:`boat_gym.render.shading`) it fills."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from boat_gym.render import shading as K

__all__ = ["BOTTOM_MARGIN", "RenderConfig", "scene_header"]

Colour = tuple[float, float, float]

#: the water grid reaches this many margins below the screen (one elsewhere)
BOTTOM_MARGIN = 3.0


@dataclass(frozen=True)
class RenderConfig:
    """Look and cost of the renderer. Colours are linear RGB in [0, 1].

    Attributes:
        sky_zenith: sky colour straight up.
        sky_horizon: sky colour at the horizon; also the fog colour.
        sun_color: sun light colour (scales the sun disc and the specular).
        sun_azimuth: deg, direction towards the sun, counter-clockwise from east.
        sun_elevation: deg above the horizon.
        water_deep: colour of deep water seen straight down.
        water_scatter: light scattered back by the water (added, more on crests).
        fresnel_f0: Schlick reflectance of water at normal incidence (about 0.02).
        fog_density: 1/m, distance fog ``1 - exp(-fog_density * distance)``.
        sun_roughness: slope variance of the water's unresolved ripples (a
            Beckmann lobe; Cox and Munk measured 0.003 + 0.00512 U for wind U
            in m/s, part of which the maps resolve): spreads the sun's
            reflection into glitter instead of a mirror disc.
        spec_strength: sun specular gain.
        spec_max: cap of the sun's specular radiance (in sky-colour units).
        tone_shoulder: linear output up to this level, then a smooth roll-off
            below white (no clipped highlights).
        crest_gain: 1/m, how much wave height above the mean lightens the water.
        foam_source_start: m, wake strength (``|dz| + 0.5 m |grad dz|``) at
            which foam starts to form.
        foam_source_full: m, wake strength of the fastest foam growth.
        foam_rate: 1/s, foam growth rate at full source.
        foam_decay: s, e-folding time of foam once the source is gone.
        foam_map_size: texels per side of the foam window around the
            followed boat (world-fixed texels: the trail stays where it formed).
        foam_map_cell: m, foam texel size.
        foam_warmup: s, foam growth time credited to the first frame of a
            scene (no history yet); later frames use the world time elapsed
            since the previous frame, at most ``foam_max_dt``.
        foam_max_dt: s, longest interval credited between two frames.
        prop_wash: 1/s per unit throttle, foam growth rate in the prop wash (a
            stripe ``shading.WASH_LENGTH`` m long aft of the transom).
        whitecap_coverage: multiplier on the whitecap fraction of Monahan and
            O'Muircheartaigh (1980), ``W = 3.84e-6 U^3.41`` (U wind speed at
            10 m, m/s, from the ambient model's ``wind_speed``; none below
            ``W = 1e-4``, about 3.3 m/s): the crests whose Jacobian of the
            choppy displacement (Tessendorf) is in the lowest fraction W of
            the map's Jacobian distribution carry foam.
        wake_relief: the wake's height is exaggerated this many times in the
            water's normals (not in its geometry) so that its centimetre
            crests, the V, show in the shading.
        wake_crest_gain: 1/m, how much wake height lightens the water.
        foam_color: albedo of foam.
        foam_frequency: 1/m, spatial frequency of the foam texture.
        absorption: 1/m, attenuation of a submerged hull seen through water.
        underwater_tint: colour filter on submerged objects.
        ambient_light: fraction of light that is ambient (hull, markers, foam).
        grid_step: px, spacing of the projected water grid (the water is a
            grid of screen-space rays through z = 0, displaced by the maps
            and rasterised; smaller = finer waves, slower).
        grid_margin: extra grid around the screen, as a fraction of the
            larger image side, three times that below the screen (displaced
            water may enter from off-screen).
        far: m, rays travel at most this far (then horizon colour).
        line_width: m, half width of the path line and the station ring (they
            never get thinner than about a pixel).
        pole_radius: m, waypoint pole radius.
        pole_height: m, waypoint pole height above the waypoint.
        buoy_radius: m, waypoint buoy (sphere) radius.
        path_color, station_color: overlay colours.
        waypoint_active, waypoint_pending, waypoint_reached: marker colours.
        waterline_z: body z (m) below which the hull is painted with
            ``bottom_color``; None: 40 % up the mesh's height.
        hull_colors: topside colours, boat ``b`` gets ``hull_colors[b % len]``
            (at most 8).
        deck_color: albedo of upward-facing faces (deck, cabin roof), mixed
            with ``shading.DECK_TINT`` of the boat's own colour.
        bottom_color: albedo of the underwater body (antifouling).
        hull_specular: hull sun highlight gain (Blinn-Phong).
        hull_shininess: hull highlight exponent (wet hull: 4x).
        wet_band: m, height above the water up to which the hull looks wet.
        wet_darkening: albedo factor of the wet hull.
        waterline_width: m, half width of the light line where hull meets water.
        hud_scale: OpenCV font scale of the HUD per 480 px of image height.
    """

    sky_zenith: Colour = (0.18, 0.38, 0.72)
    sky_horizon: Colour = (0.74, 0.83, 0.91)
    sun_color: Colour = (1.0, 0.95, 0.85)
    sun_azimuth: float = 35.0
    sun_elevation: float = 30.0
    water_deep: Colour = (0.01, 0.07, 0.12)
    water_scatter: Colour = (0.0, 0.20, 0.22)
    fresnel_f0: float = 0.02
    fog_density: float = 0.003
    sun_roughness: float = 0.01
    spec_strength: float = 0.5
    spec_max: float = 0.45
    tone_shoulder: float = 0.75
    crest_gain: float = 0.35
    foam_source_start: float = 0.05
    foam_source_full: float = 0.25
    foam_rate: float = 0.8
    foam_decay: float = 20.0
    foam_map_size: int = 160
    foam_map_cell: float = 0.5
    foam_warmup: float = 2.0
    foam_max_dt: float = 2.0
    prop_wash: float = 2.5
    whitecap_coverage: float = 1.0
    wake_relief: float = 4.0
    wake_crest_gain: float = 4.0
    foam_color: Colour = (0.96, 0.98, 1.0)
    foam_frequency: float = 2.5
    absorption: float = 1.5
    underwater_tint: Colour = (0.25, 0.55, 0.6)
    ambient_light: float = 0.35
    grid_step: float = 4.0
    grid_margin: float = 0.12
    far: float = 3000.0
    line_width: float = 0.2
    pole_radius: float = 0.06
    pole_height: float = 2.0
    buoy_radius: float = 0.35
    path_color: Colour = (1.0, 0.85, 0.1)
    station_color: Colour = (0.2, 1.0, 0.9)
    waypoint_active: Colour = (0.1, 0.9, 0.2)
    waypoint_pending: Colour = (1.0, 0.45, 0.05)
    waypoint_reached: Colour = (0.55, 0.55, 0.55)
    waterline_z: float | None = None
    hull_colors: tuple[Colour, ...] = (
        (0.80, 0.22, 0.08),
        (0.92, 0.92, 0.90),
        (0.95, 0.72, 0.08),
        (0.10, 0.22, 0.55),
        (0.12, 0.55, 0.25),
        (0.55, 0.18, 0.60),
    )
    deck_color: Colour = (0.85, 0.80, 0.70)
    bottom_color: Colour = (0.35, 0.08, 0.07)
    hull_specular: float = 0.35
    hull_shininess: float = 40.0
    wet_band: float = 0.12
    wet_darkening: float = 0.6
    waterline_width: float = 0.02
    hud_scale: float = 0.55

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name == "waterline_z" and v is None:
                continue
            arr = np.asarray(v, dtype=np.float64)
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"RenderConfig.{f.name} must be finite, got {v!r}")
            if f.name == "hull_colors":
                if arr.ndim != 2 or arr.shape[1] != 3 or not 1 <= len(arr) <= K.MAX_COLOURS:
                    raise ValueError(
                        f"RenderConfig.hull_colors must be 1 to {K.MAX_COLOURS} RGB triples, "
                        f"got {v!r}"
                    )
            elif isinstance(f.default, tuple) and arr.shape != (3,):
                raise ValueError(f"RenderConfig.{f.name} must be an RGB triple, got {v!r}")
        if not 0.0 <= self.fresnel_f0 <= 1.0:
            raise ValueError("RenderConfig.fresnel_f0 must be in [0, 1]")
        if self.foam_source_full <= self.foam_source_start:
            raise ValueError("RenderConfig.foam_source_full must exceed foam_source_start")
        if self.whitecap_coverage < 0 or self.wake_relief < 0:
            raise ValueError("RenderConfig.whitecap_coverage and wake_relief must be >= 0")
        if not 0.0 < self.tone_shoulder < 0.97:
            raise ValueError("RenderConfig.tone_shoulder must be in (0, 0.97)")
        if not 4 <= int(self.foam_map_size) <= 4096:
            raise ValueError("RenderConfig.foam_map_size must be in [4, 4096] texels")
        for name in (
            "grid_step",
            "far",
            "sun_roughness",
            "foam_decay",
            "foam_map_cell",
            "foam_max_dt",
            "wet_band",
        ):
            if getattr(self, name) <= 0:
                raise ValueError(f"RenderConfig.{name} must be > 0")
        if self.grid_margin < 0:
            raise ValueError("RenderConfig.grid_margin must be >= 0")

    @property
    def sun_direction(self) -> np.ndarray:
        """Unit vector towards the sun (world frame)."""
        az, el = math.radians(self.sun_azimuth), math.radians(self.sun_elevation)
        return np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])


def scene_header(cfg: RenderConfig, frame, width: int, height: int, station) -> np.ndarray:
    """The scene array's header for one frame (camera ``frame``, image size px,
    station ring ``(x, y, r)`` m or None)."""
    h = np.zeros(K.HEADER, dtype=np.float64)
    tany = math.tan(math.radians(frame.fov) / 2.0)
    h[K.S_EYE : K.S_EYE + 3] = frame.eye
    h[K.S_FWD : K.S_FWD + 3] = frame.forward
    h[K.S_RIGHT : K.S_RIGHT + 3] = frame.right
    h[K.S_UP : K.S_UP + 3] = frame.up
    h[K.S_TANX], h[K.S_TANY] = tany * width / height, tany
    h[K.S_NEAR], h[K.S_FAR] = frame.near, cfg.far
    h[K.S_SUN : K.S_SUN + 3] = cfg.sun_direction
    h[K.S_PIXANG] = 2.0 * tany / height
    for off, name in (
        (K.S_ZENITH, "sky_zenith"),
        (K.S_HORIZON, "sky_horizon"),
        (K.S_SUNCOL, "sun_color"),
        (K.S_DEEP, "water_deep"),
        (K.S_SCATTER, "water_scatter"),
        (K.S_FOAMCOL, "foam_color"),
        (K.S_PATHCOL, "path_color"),
        (K.S_STATIONCOL, "station_color"),
        (K.S_WPACTIVE, "waypoint_active"),
        (K.S_WPPENDING, "waypoint_pending"),
        (K.S_WPDONE, "waypoint_reached"),
        (K.S_UWTINT, "underwater_tint"),
    ):
        h[off : off + 3] = getattr(cfg, name)
    h[K.S_F0], h[K.S_FOG] = cfg.fresnel_f0, cfg.fog_density
    h[K.S_ROUGH], h[K.S_SPEC], h[K.S_SPECMAX] = cfg.sun_roughness, cfg.spec_strength, cfg.spec_max
    h[K.S_SHOULDER] = cfg.tone_shoulder
    h[K.S_WCAP0], h[K.S_WCAP1] = -1e6, -2e6  # no whitecaps (see Renderer._whitecaps)
    h[K.S_WAKEGAIN], h[K.S_WAKECREST] = cfg.wake_relief, cfg.wake_crest_gain
    h[K.S_HULLSPEC], h[K.S_HULLSHINE] = cfg.hull_specular, cfg.hull_shininess
    h[K.S_DECKCOL : K.S_DECKCOL + 3] = cfg.deck_color
    h[K.S_BOTTOMCOL : K.S_BOTTOMCOL + 3] = cfg.bottom_color
    h[K.S_WETBAND], h[K.S_WETDARK] = cfg.wet_band, cfg.wet_darkening
    h[K.S_WLWIDTH] = cfg.waterline_width
    h[K.S_FOAMCELL], h[K.S_WASH] = cfg.foam_map_cell, cfg.prop_wash
    h[K.S_FOAMRATE], h[K.S_FOAMDECAY] = cfg.foam_rate, cfg.foam_decay
    h[K.S_FOAMSRC0], h[K.S_FOAMSRC1] = cfg.foam_source_start, cfg.foam_source_full
    cols = np.asarray(cfg.hull_colors, dtype=np.float64)
    h[K.S_NCOL] = len(cols)
    h[K.S_PALETTE : K.S_PALETTE + cols.size] = cols.ravel()
    h[K.S_ABSORB], h[K.S_AMBIENT] = cfg.absorption, cfg.ambient_light
    h[K.S_CREST] = cfg.crest_gain
    h[K.S_LINEW], h[K.S_POLER] = cfg.line_width, cfg.pole_radius
    h[K.S_POLEH], h[K.S_BUOYR] = cfg.pole_height, cfg.buoy_radius
    h[K.S_FOAMFREQ] = cfg.foam_frequency
    if station is not None:
        h[K.S_STATION : K.S_STATION + 3] = station
    return h
