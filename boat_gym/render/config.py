"""Look and cost of the renderer: :class:`RenderConfig`, and the scene
header (the fields of :data:`boat_gym.render.shading.SCENE`) it fills."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from boat_gym.config import _Validated, param
from boat_gym.render import shading as K

__all__ = [
    "BOTTOM_MARGIN",
    "OBSERVATION_PIXELS",
    "RenderConfig",
    "frame_headers",
    "scene_header",
    "static_header",
]

Colour = tuple[float, float, float]

#: the water grid reaches this many margins below the screen (one elsewhere)
BOTTOM_MARGIN = 3.0
#: images of at most this many pixels (pixel observations: 96 x 96, 128 x 128)
#: are drawn with RenderConfig.observation() unless a config is given
OBSERVATION_PIXELS = 128 * 128
#: the observation config's grid spacing, px
OBSERVATION_GRID_STEP = 6.0
#: the observation config's wake map, texels per side over the wake's map_size
#: (32 over the envs' 40 m: 1.25 m texels; the wake's crests are particles of
#: radius 2 m, whose shape these texels keep, and the map costs a quarter)
OBSERVATION_WAKE_VIEW = 32


def _colour(default: Colour, doc: str, hi: float = 1.0):
    return param(default, "", doc, 0.0, hi, length=3)


@dataclass(frozen=True)
class RenderConfig(_Validated):
    """Look and cost of the renderer. Colours are linear RGB in [0, 1].

    Every field is declared with :func:`boat_gym.config.param` (unit, range,
    meaning: ``boat_gym.config.describe(RenderConfig)`` lists them) and
    validated on construction like the simulation configs.
    """

    sky_zenith: Colour = _colour((0.18, 0.38, 0.72), "sky colour straight up")
    sky_horizon: Colour = _colour(
        (0.74, 0.83, 0.91), "sky colour at the horizon; also the fog colour"
    )
    sun_color: Colour = _colour(
        (1.0, 0.95, 0.85), "sun light colour (scales the sun disc and the specular)", hi=10.0
    )
    sun_azimuth: float = param(
        35.0, "deg", "direction towards the sun, counter-clockwise from east", -360.0, 360.0
    )
    sun_elevation: float = param(30.0, "deg", "sun elevation above the horizon", -90.0, 90.0)
    water_deep: Colour = _colour((0.01, 0.07, 0.12), "colour of deep water seen straight down")
    water_scatter: Colour = _colour(
        (0.0, 0.20, 0.22), "light scattered back by the water (added, more on crests)"
    )
    fresnel_f0: float = param(
        0.02, "", "Schlick reflectance of water at normal incidence (about 0.02)", 0.0, 1.0
    )
    fog_density: float = param(
        0.003, "1/m", "distance fog 1 - exp(-fog_density * distance)", 0.0, 1.0
    )
    sun_roughness: float = param(
        0.01,
        "",
        "slope variance of the water's unresolved ripples (a Beckmann lobe; Cox and Munk measured "
        "0.003 + 0.00512 U for wind U in m/s, part of which the maps resolve): spreads the sun's "
        "reflection into glitter instead of a mirror disc",
        0.0,
        1.0,
        lo_open=True,
    )
    spec_strength: float = param(0.5, "", "sun specular gain", 0.0, 100.0)
    spec_max: float = param(
        0.45, "", "cap of the sun's specular radiance (in sky-colour units)", 0.0, 100.0
    )
    tone_shoulder: float = param(
        0.75,
        "",
        "linear output up to this level, then a smooth roll-off below white (no clipped highlights)",
        0.0,
        0.97,
        lo_open=True,
        hi_open=True,
    )
    crest_gain: float = param(
        0.35, "1/m", "how much wave height above the mean lightens the water", 0.0, 100.0
    )
    foam_source_start: float = param(
        0.05, "m", "wake strength (|dz| + 0.5 m |grad dz|) at which foam starts to form", 0.0, 10.0
    )
    foam_source_full: float = param(
        0.25, "m", "wake strength of the fastest foam growth (above foam_source_start)", 0.0, 10.0
    )
    foam_rate: float = param(0.8, "1/s", "foam growth rate at full source", 0.0, 100.0)
    foam_decay: float = param(
        20.0, "s", "e-folding time of foam once the source is gone", 0.0, 1e4, lo_open=True
    )
    foam_map_size: int = param(
        160,
        "",
        "texels per side of the foam window around the followed boat (world-fixed texels: the "
        "trail stays where it formed)",
        4,
        4096,
    )
    foam_map_cell: float = param(0.5, "m", "foam texel size", 0.0, 100.0, lo_open=True)
    wake_view_resolution: int | None = param(
        None,
        "",
        "texels per side of the wake map the renderer samples, over the wake's map_size (None: "
        "the wake's own map_resolution; larger values are capped at it); coarser is cheaper",
        4,
        4096,
    )
    foam_warmup: float = param(
        2.0,
        "s",
        "foam growth time credited to the first frame of a scene (no history yet); later frames "
        "use the world time elapsed since the previous frame, at most foam_max_dt",
        0.0,
        1e3,
    )
    foam_max_dt: float = param(
        2.0, "s", "longest interval credited between two frames", 0.0, 1e3, lo_open=True
    )
    prop_wash: float = param(
        2.5,
        "1/s",
        "foam growth rate per unit throttle in the prop wash (a stripe shading.WASH_LENGTH m long "
        "aft of the transom)",
        0.0,
        100.0,
    )
    whitecap_coverage: float = param(
        1.0,
        "",
        "multiplier on the whitecap fraction of Monahan and O'Muircheartaigh (1980), W = 3.84e-6 "
        "U^3.41 (U the ambient model's wind speed at 10 m, m/s; none below W = 1e-4, about "
        "3.3 m/s): the crests whose Jacobian of the choppy displacement is in the lowest "
        "fraction W of the map's carry foam",
        0.0,
        100.0,
    )
    wake_relief: float = param(
        4.0,
        "",
        "the wake's height is exaggerated this many times in the water's normals (not in its "
        "geometry) so that its centimetre crests, the V, show in the shading",
        0.0,
        100.0,
    )
    wake_crest_gain: float = param(
        4.0, "1/m", "how much wake height lightens the water", 0.0, 100.0
    )
    foam_color: Colour = _colour((0.96, 0.98, 1.0), "albedo of foam")
    foam_frequency: float = param(
        2.5, "1/m", "spatial frequency of the foam texture", 0.0, 100.0, lo_open=True
    )
    absorption: float = param(
        1.5, "1/m", "attenuation of a submerged hull seen through water", 0.0, 100.0
    )
    underwater_tint: Colour = _colour((0.25, 0.55, 0.6), "colour filter on submerged objects")
    ambient_light: float = param(
        0.35, "", "fraction of light that is ambient (hull, markers, foam)", 0.0, 1.0
    )
    grid_step: float = param(
        4.0,
        "px",
        "spacing of the projected water grid (screen-space rays through z = 0, displaced by the "
        "maps and rasterised; smaller = finer waves, slower)",
        0.0,
        100.0,
        lo_open=True,
    )
    grid_margin: float = param(
        0.12,
        "",
        "extra grid around the screen, as a fraction of the larger image side, three times that "
        "below the screen (displaced water may enter from off-screen)",
        0.0,
        10.0,
    )
    shading: str = param(
        "full",
        "",
        "full: the water shaded per pixel (the look of rgb_array frames; an odd pixel between "
        "two plain water pixels takes the mean of their water colours; the foam's and the "
        "whitecaps' strength at the grid's vertices, interpolated, their texture per pixel); "
        "fast: the pixel-observation mode, less work per pixel: the water lit at the grid's "
        "vertices and interpolated, bilinear map samples, whitecaps from the grid's own "
        "Jacobian, foam without its texture (the same sea, wake, foam, "
        "hulls and markers, with less detail)",
        choices=("full", "fast"),
    )
    far: float = param(
        3000.0, "m", "rays travel at most this far (then horizon colour)", 0.0, 1e6, lo_open=True
    )
    line_width: float = param(
        0.2,
        "m",
        "half width of the path line and the station ring (never thinner than about a pixel)",
        0.0,
        100.0,
        lo_open=True,
    )
    pole_radius: float = param(0.06, "m", "waypoint pole radius", 0.0, 100.0, lo_open=True)
    pole_height: float = param(
        2.0, "m", "waypoint pole height above the waypoint", 0.0, 1000.0, lo_open=True
    )
    buoy_radius: float = param(0.35, "m", "waypoint buoy (sphere) radius", 0.0, 100.0, lo_open=True)
    path_color: Colour = _colour((1.0, 0.85, 0.1), "path overlay colour")
    station_color: Colour = _colour((0.2, 1.0, 0.9), "station overlay colour")
    waypoint_active: Colour = _colour((0.1, 0.9, 0.2), "marker colour of the active waypoint")
    waypoint_pending: Colour = _colour((1.0, 0.45, 0.05), "marker colour of later waypoints")
    waypoint_reached: Colour = _colour((0.55, 0.55, 0.55), "marker colour of reached waypoints")
    waterline_z: float | None = param(
        None,
        "m",
        "body z below which the hull is painted with bottom_color (None: 40 % up the mesh's height)",
        -100.0,
        100.0,
    )
    hull_colors: tuple[Colour, ...] = param(
        (
            (0.80, 0.22, 0.08),
            (0.92, 0.92, 0.90),
            (0.95, 0.72, 0.08),
            (0.10, 0.22, 0.55),
            (0.12, 0.55, 0.25),
            (0.55, 0.18, 0.60),
        ),
        "",
        "topside colours, the k-th boat of a world (0-based) gets hull_colors[k % len] "
        f"(1 to {K.MAX_COLOURS} RGB triples)",
        0.0,
        1.0,
        item_length=3,
    )
    deck_color: Colour = _colour(
        (0.85, 0.80, 0.70),
        "albedo of upward-facing faces (deck, cabin roof), mixed with shading.DECK_TINT of the "
        "boat's own colour",
    )
    bottom_color: Colour = _colour(
        (0.35, 0.08, 0.07), "albedo of the underwater body (antifouling)"
    )
    hull_specular: float = param(0.35, "", "hull sun highlight gain (Blinn-Phong)", 0.0, 100.0)
    hull_shininess: float = param(
        40.0, "", "hull highlight exponent (wet hull: 4x)", 0.0, 1e4, lo_open=True
    )
    wet_band: float = param(
        0.12, "m", "height above the water up to which the hull looks wet", 0.0, 100.0, lo_open=True
    )
    wet_darkening: float = param(0.6, "", "albedo factor of the wet hull", 0.0, 1.0)
    waterline_width: float = param(
        0.02, "m", "half width of the light line where hull meets water", 0.0, 10.0
    )
    hud_scale: float = param(
        0.55, "", "OpenCV font scale of the HUD per 480 px of image height", 0.0, 10.0, lo_open=True
    )

    @classmethod
    def observation(cls, **overrides) -> RenderConfig:
        """The pixel-observation config (what a :class:`Renderer` of at most
        ``OBSERVATION_PIXELS`` pixels uses by default): ``shading="fast"``, a
        grid every ``OBSERVATION_GRID_STEP`` px and the wake map at
        ``OBSERVATION_WAKE_VIEW`` texels per side; ``overrides`` as for the
        constructor."""
        kw = {
            "shading": "fast",
            "grid_step": OBSERVATION_GRID_STEP,
            "wake_view_resolution": OBSERVATION_WAKE_VIEW,
        }
        kw.update(overrides)
        return cls(**kw)

    def __post_init__(self) -> None:
        super().__post_init__()
        if not 1 <= len(self.hull_colors) <= K.MAX_COLOURS:
            raise ValueError(
                f"hull_colors must be 1 to {K.MAX_COLOURS} RGB triples, got {self.hull_colors!r}"
            )
        if self.foam_source_full <= self.foam_source_start:
            raise ValueError(
                f"foam_source_full must exceed foam_source_start = {self.foam_source_start:g} m, "
                f"got {self.foam_source_full!r}"
            )

    @property
    def sun_direction(self) -> np.ndarray:
        """Unit vector towards the sun (world frame)."""
        az, el = math.radians(self.sun_azimuth), math.radians(self.sun_elevation)
        return np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])


def static_header(cfg: RenderConfig) -> np.ndarray:
    """The part of a frame's scene header that only the config sets (look,
    colours, sun); :func:`frame_headers` adds the camera and the station."""
    h = np.zeros(K.HEADER, dtype=np.float64)
    h[K.SCENE.FAR] = cfg.far
    h[K.SCENE.SUN : K.SCENE.SUN + 3] = cfg.sun_direction
    for off, name in (
        (K.SCENE.ZENITH, "sky_zenith"),
        (K.SCENE.HORIZON, "sky_horizon"),
        (K.SCENE.SUNCOL, "sun_color"),
        (K.SCENE.DEEP, "water_deep"),
        (K.SCENE.SCATTER, "water_scatter"),
        (K.SCENE.FOAMCOL, "foam_color"),
        (K.SCENE.PATHCOL, "path_color"),
        (K.SCENE.STATIONCOL, "station_color"),
        (K.SCENE.WPACTIVE, "waypoint_active"),
        (K.SCENE.WPPENDING, "waypoint_pending"),
        (K.SCENE.WPDONE, "waypoint_reached"),
        (K.SCENE.UWTINT, "underwater_tint"),
    ):
        h[off : off + 3] = getattr(cfg, name)
    h[K.SCENE.F0], h[K.SCENE.FOG] = cfg.fresnel_f0, cfg.fog_density
    h[K.SCENE.ROUGH], h[K.SCENE.SPEC], h[K.SCENE.SPECMAX] = (
        cfg.sun_roughness,
        cfg.spec_strength,
        cfg.spec_max,
    )
    h[K.SCENE.SHOULDER] = cfg.tone_shoulder
    h[K.SCENE.slice("WCAP")] = -1e6, -2e6  # no whitecaps (see FoamStore.whitecap_ramp)
    h[K.SCENE.WAKEGAIN], h[K.SCENE.WAKECREST] = cfg.wake_relief, cfg.wake_crest_gain
    h[K.SCENE.HULLSPEC], h[K.SCENE.HULLSHINE] = cfg.hull_specular, cfg.hull_shininess
    h[K.SCENE.DECKCOL : K.SCENE.DECKCOL + 3] = cfg.deck_color
    h[K.SCENE.BOTTOMCOL : K.SCENE.BOTTOMCOL + 3] = cfg.bottom_color
    h[K.SCENE.WETBAND], h[K.SCENE.WETDARK] = cfg.wet_band, cfg.wet_darkening
    h[K.SCENE.WLWIDTH] = cfg.waterline_width
    h[K.SCENE.FOAMCELL], h[K.SCENE.WASH] = cfg.foam_map_cell, cfg.prop_wash
    h[K.SCENE.FOAMRATE], h[K.SCENE.FOAMDECAY] = cfg.foam_rate, cfg.foam_decay
    h[K.SCENE.FOAMSRC0], h[K.SCENE.FOAMSRC1] = cfg.foam_source_start, cfg.foam_source_full
    cols = np.asarray(cfg.hull_colors, dtype=np.float64)
    h[K.SCENE.NCOL] = len(cols)
    h[K.SCENE.PALETTE : K.SCENE.PALETTE + cols.size] = cols.ravel()
    h[K.SCENE.ABSORB], h[K.SCENE.AMBIENT] = cfg.absorption, cfg.ambient_light
    h[K.SCENE.CREST] = cfg.crest_gain
    h[K.SCENE.LINEW], h[K.SCENE.POLER] = cfg.line_width, cfg.pole_radius
    h[K.SCENE.POLEH], h[K.SCENE.BUOYR] = cfg.pole_height, cfg.buoy_radius
    h[K.SCENE.FOAMFREQ] = cfg.foam_frequency
    return h


def frame_headers(
    base: np.ndarray, frames: dict, fov: float, near: float, width: int, height: int
) -> np.ndarray:
    """``(N, HEADER)`` scene headers: ``base`` (:func:`static_header`) with
    the camera poses ``frames`` (:func:`boat_gym.render.camera.camera_frames`),
    vertical field of view ``fov`` (deg) and ``near`` (m) for an image of
    ``width`` x ``height`` px."""
    n = len(frames["eye"])
    h = np.repeat(base[None, :], n, axis=0)
    tany = math.tan(math.radians(fov) / 2.0)
    h[:, K.SCENE.EYE : K.SCENE.EYE + 3] = frames["eye"]
    h[:, K.SCENE.FWD : K.SCENE.FWD + 3] = frames["forward"]
    h[:, K.SCENE.RIGHT : K.SCENE.RIGHT + 3] = frames["right"]
    h[:, K.SCENE.UP : K.SCENE.UP + 3] = frames["up"]
    h[:, K.SCENE.TANX], h[:, K.SCENE.TANY] = tany * width / height, tany
    h[:, K.SCENE.NEAR] = near
    h[:, K.SCENE.PIXANG] = 2.0 * tany / height
    return h


def scene_header(cfg: RenderConfig, frame, width: int, height: int, station) -> np.ndarray:
    """The scene array's header for one frame (camera ``frame``, image size px,
    station ring ``(x, y, r)`` m or None)."""
    poses = {
        "eye": frame.eye[None],
        "forward": frame.forward[None],
        "right": frame.right[None],
        "up": frame.up[None],
    }
    h = frame_headers(static_header(cfg), poses, frame.fov, frame.near, width, height)[0]
    if station is not None:
        h[K.SCENE.STATION : K.SCENE.STATION + 3] = station
    return h
