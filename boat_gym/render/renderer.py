"""The rgb_array renderer: Taichi kernels only (no OpenGL, Vulkan, EGL or
display), so it runs headless in CI and on any Taichi arch.

One :meth:`Renderer.render` call is one kernel launch (see
:mod:`boat_gym.render.kernels`) plus one small host upload (camera, poses,
markers) and one ``to_numpy`` of the image; the optional HUD text is drawn
afterwards with OpenCV.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from boat_gym import backend
from boat_gym.render import shading as K
from boat_gym.render.camera import Camera, camera_frame, project_points
from boat_gym.render.foam import FoamStore
from boat_gym.render.kernels import render_kernel
from boat_gym.render.mesh import default_boat_mesh, triangle_soup

__all__ = ["FoamStore", "RenderConfig", "Renderer"]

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
    grid_step: float = 3.0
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


def _header(cfg: RenderConfig, frame, width: int, height: int, station) -> np.ndarray:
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


def _parse_markers(markers) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """-> (waypoints (K, 4) [x, y, z, status], path (P, 2), station (3,) or None)."""
    wps = np.zeros((0, 4))
    path = np.zeros((0, 2))
    station = None
    if not markers:
        return wps, path, station
    unknown = set(markers) - {"waypoints", "active_waypoint", "path", "station"}
    if unknown:
        raise ValueError(f"unknown marker keys {sorted(unknown)}")
    if markers.get("waypoints") is not None:
        w = np.asarray(markers["waypoints"], dtype=np.float64)
        if w.ndim != 2 or w.shape[1] not in (2, 3):
            raise ValueError(
                f"markers['waypoints'] must have shape (K, 3) or (K, 2), got {w.shape}"
            )
        if w.shape[1] == 2:
            w = np.concatenate([w, np.zeros((len(w), 1))], axis=1)
        active = markers.get("active_waypoint")
        status = np.zeros(len(w))
        if active is not None and active >= 0:
            status[: min(int(active), len(w))] = 2.0
            if active < len(w):
                status[int(active)] = 1.0
        wps = np.concatenate([w, status[:, None]], axis=1)
    if markers.get("path") is not None:
        path = np.asarray(markers["path"], dtype=np.float64)
        if path.ndim != 2 or path.shape[1] < 2:
            raise ValueError(f"markers['path'] must have shape (K, 2), got {path.shape}")
        path = path[:, :2]
    if markers.get("station") is not None:
        station = np.asarray(markers["station"], dtype=np.float64).reshape(-1)
        if station.shape != (3,):
            raise ValueError("markers['station'] must be (x, y, radius)")
    for name, a in (("waypoints", wps), ("path", path), ("station", station)):
        if a is not None and not np.all(np.isfinite(a)):
            raise ValueError(f"markers['{name}'] must be finite")
    return wps, path, station


class Renderer:
    """Headless rgb_array renderer of a boat_gym world.

    Args:
        width, height: image size in pixels (also use this for pixel
            observations, e.g. 96 x 96: the image is rendered at that size).
        mesh_vertices: ``(V, 3)`` hull vertices in the body frame (m, origin
            at the centre of mass); default :func:`default_boat_mesh`.
        mesh_faces: ``(T, 3)`` int vertex indices.
        config: :class:`RenderConfig`.
        foam_store: a :class:`FoamStore` to share the foam history with
            other renderers of the same scene (e.g. a pixel-observation and an
            rgb_array renderer); default: the renderer's own.
    """

    def __init__(
        self,
        width: int = 640,
        height: int = 480,
        mesh_vertices=None,
        mesh_faces=None,
        config: RenderConfig | None = None,
        foam_store: FoamStore | None = None,
    ) -> None:
        import taichi as ti

        backend.init()
        self.width, self.height = int(width), int(height)
        if self.width < 1 or self.height < 1 or self.width * self.height > 2**26:
            raise ValueError(f"bad image size {width} x {height}")
        self.config = config if config is not None else RenderConfig()
        if (mesh_vertices is None) != (mesh_faces is None):
            raise ValueError("give both mesh_vertices and mesh_faces, or neither")
        if mesh_vertices is None:
            mesh_vertices, mesh_faces = default_boat_mesh()
        tri, col, cls = triangle_soup(mesh_vertices, mesh_faces, self.config.waterline_z)
        self.num_triangles = len(tri)
        #: body x of the transom (m): where the prop wash starts
        self.stern_x = float(np.asarray(mesh_vertices, dtype=np.float64)[:, 0].min())
        real = backend.real()
        self._real_np = backend.real_np()
        self._tris = ti.ndarray(real, (self.num_triangles, 13))
        soup = np.concatenate([tri, col, cls[:, None].astype(np.float64)], axis=1)
        self._tris.from_numpy(soup.astype(self._real_np))
        self._zbuf = ti.ndarray(ti.i64, (2, self.height, self.width))
        # the kernel leaves the depth buffers cleared after each frame
        self._zbuf.from_numpy(np.full((2, self.height, self.width), K.ZCLEAR, dtype=np.int64))
        cfg = self.config
        self._margin = cfg.grid_margin * max(self.width, self.height)
        gw = int(math.ceil((self.width + 2 * self._margin) / cfg.grid_step)) + 1
        # rows below the screen: a crest near the camera lifts water from there
        gh = int(math.ceil((self.height + (1 + BOTTOM_MARGIN) * self._margin) / cfg.grid_step)) + 1
        if gw >= 2**15 or gh >= 2**15:
            raise ValueError("image too large for the water grid; raise RenderConfig.grid_step")
        self._vbuf = ti.ndarray(real, (gh, gw, 12))
        self._scratch = None
        self._scene = None
        self.foam = foam_store if foam_store is not None else FoamStore()
        self._view_key = None
        self._view_maps = None

    def _wake_view(self, water, state: np.ndarray, time: float | None):
        """The wake's full maps (``Wake.view``) for this frame; frames of
        the same wake, boat states and time (the boats of one step, seen one
        after another) share one build."""
        view = getattr(water.wake, "view", None)
        if view is None:
            return water.wake.maps, water.wake.meta
        key = (id(water.wake), time, state.tobytes())
        if time is None or self._view_key != key:
            self._view_maps = view(state)
            self._view_key = key
        return self._view_maps

    def reset_foam(self) -> None:
        """Forget the accumulated foam (the next frame starts a new history)."""
        self.foam.clear()

    def _ensure(self, attr: str, size: int):
        import taichi as ti

        arr = getattr(self, attr)
        if arr is None or arr.shape[0] < size:
            arr = ti.ndarray(
                backend.real(), (max(size, 2 * (arr.shape[0] if arr is not None else 0)),)
            )
            arr.fill(0)
            setattr(self, attr, arr)
        return arr

    def _marker_boxes(self, frame, wps: np.ndarray) -> np.ndarray:
        """Append each waypoint's screen bounding box [i0, i1, j0, j1] (px)."""
        out = np.zeros((len(wps), K.WP_STRIDE))
        out[:, :4] = wps
        out[:, 4:] = [-1e9, 1e9, -1e9, 1e9]
        cfg = self.config
        pixang = 2.0 * math.tan(math.radians(frame.fov) / 2.0) / self.height
        for k, (x, y, z, _) in enumerate(wps):
            dist = float(np.linalg.norm(np.array([x, y, z]) - frame.eye))
            r = max(cfg.buoy_radius, cfg.pole_radius, (dist + cfg.pole_height) * pixang) * 1.2
            corners = np.array(
                [
                    [x + sx * r, y + sy * r, zz]
                    for sx in (-1, 1)
                    for sy in (-1, 1)
                    for zz in (z - r, z + cfg.pole_height + r)
                ]
            )
            uv, depth = project_points(frame, self.width, self.height, corners)
            if np.all(depth > frame.near):
                out[k, 4:] = [
                    uv[:, 0].min() - 2,
                    uv[:, 0].max() + 2,
                    uv[:, 1].min() - 2,
                    uv[:, 1].max() + 2,
                ]
        return out

    def render(
        self,
        water,
        state_np,
        camera: Camera | None = None,
        boat_index: int = 0,
        markers: dict | None = None,
        hud: dict | None = None,
        throttle=None,
        time: float | None = None,
    ) -> np.ndarray:
        """Render the world seen by ``camera`` around boat ``boat_index``.

        Args:
            water: a :class:`boat_gym.water.water.Water` (its ambient map of
                the boat's world and the wake maps of the boats drawn).
            state_np: ``(B, 13)`` boat states (``docs/CONTRACTS.md``).
            camera: a :class:`Camera` (default: the default chase camera).
            boat_index: the boat the camera follows. Every boat on the same
                ambient world (and the same wake world, where the wake model
                says) is drawn; boats of other worlds are not.
            markers: optional task markers: ``"waypoints"`` (K, 3) world m
                (buoys with poles; (K, 2) puts them at z = 0),
                ``"active_waypoint"`` (int: earlier ones are drawn as
                reached), ``"path"`` (K, 2) polyline on the water,
                ``"station"`` (x, y, radius) ring on the water.
            hud: optional ``{label: value}`` text lines drawn top-left
                (floats are shown with 2 decimals).
            throttle: optional ``(B,)`` throttle in [-1, 1]: a boat with
                forward throttle leaves prop-wash foam at its transom.
            time: s, the world time of this frame (default: the ambient
                model's clock of the boat's world). Foam grows and decays
                over the time elapsed since the previous frame of this
                renderer for the same water and boat.

        Returns:
            ``uint8 (height, width, 3)`` RGB image (a fresh array).
        """
        camera = camera if camera is not None else Camera()
        state = np.asarray(state_np, dtype=np.float64)
        if state.ndim != 2 or state.shape[1] != 13:
            raise ValueError(f"state_np must have shape (B, 13), got {state.shape}")
        nboats = state.shape[0]
        if nboats != water.num_boats:
            raise ValueError(f"state has {nboats} boats, the water {water.num_boats}")
        if not 0 <= int(boat_index) < nboats:
            raise ValueError(f"boat_index {boat_index} out of range [0, {nboats})")
        boat_index = int(boat_index)
        if not np.all(np.isfinite(state[:, :7])):
            raise ValueError("state_np positions and quaternions must be finite")
        amb_idx = water.ambient_index_np
        same = amb_idx == amb_idx[boat_index]
        wake_world = getattr(water.wake, "boat_world", None)
        if wake_world is not None:
            ww = np.asarray(wake_world).reshape(-1)
            if ww.shape == (nboats,):
                same &= ww == ww[boat_index]
        others = [b for b in np.nonzero(same)[0] if b != boat_index]
        visible = np.array([boat_index] + others, dtype=np.int64)

        frame = camera_frame(camera, state[boat_index], state[visible])
        wps, path, station = _parse_markers(markers)
        wps = self._marker_boxes(frame, wps)
        poses = np.zeros((len(visible), K.POSE_STRIDE))
        q = state[visible, 3:7]
        poses[:, :3] = state[visible, :3]
        poses[:, 3:7] = q / np.maximum(np.linalg.norm(q, axis=1, keepdims=True), 1e-12)
        poses[:, 7] = visible
        if throttle is not None:
            thr = np.asarray(throttle, dtype=np.float64).reshape(-1)
            if thr.shape != (nboats,) or not np.all(np.isfinite(thr)):
                raise ValueError(f"throttle must be {nboats} finite values in [-1, 1]")
            poses[:, 8] = np.clip(thr[visible], -1.0, 1.0)
        if time is None:
            clock = getattr(water.ambient, "time", None)
            if clock is not None:
                time = float(np.asarray(clock).reshape(-1)[int(amb_idx[boat_index])])
        foam, tags, fdt, forig = self.foam.window(
            self.config, water, boat_index, time, state[boat_index]
        )
        header = _header(self.config, frame, self.width, self.height, station)
        header[K.S_FOAMORIG : K.S_FOAMORIG + 2] = forig
        header[K.S_STERNX] = self.stern_x
        header[K.S_WCAP0 : K.S_WCAP1 + 1] = self.foam.whitecap_ramp(
            water.ambient, int(amb_idx[boat_index]), self.config.whitecap_coverage
        )
        scene_np = np.concatenate(
            [
                header,
                poses.ravel(),
                wps.ravel(),
                path.ravel(),
            ]
        )
        scene = self._ensure("_scene", len(scene_np))
        buf = np.zeros(scene.shape[0], dtype=self._real_np)
        buf[: len(scene_np)] = scene_np
        scene.from_numpy(buf)
        scratch = self._ensure("_scratch", 8 + 6 * len(visible) * self.num_triangles)
        cfg = self.config
        img = np.empty((self.height, self.width, 3), dtype=np.uint8)
        wake_maps, wake_meta = self._wake_view(water, state, time)
        render_kernel(
            water.ambient.maps,
            wake_maps,
            wake_meta,
            scene,
            self._tris,
            self._zbuf,
            self._vbuf,
            scratch,
            img,
            foam,
            tags,
            fdt,
            int(amb_idx[boat_index]),
            float(water.ambient.patch_size),
            len(visible),
            self.num_triangles,
            len(wps),
            len(path),
            0 if station is None else 1,
            float(cfg.grid_step),
            float(self._margin),
        )
        if hud:
            draw_hud(img, hud, cfg.hud_scale)
        return img


def draw_hud(img: np.ndarray, hud: dict, scale: float = 0.55) -> np.ndarray:
    """Draw ``{label: value}`` lines top-left on ``img`` in place (OpenCV):
    white text on a darkened box."""
    import cv2

    s = scale * img.shape[0] / 480.0
    font = cv2.FONT_HERSHEY_SIMPLEX
    lines = [f"{k}: {v:.2f}" if isinstance(v, float) else f"{k}: {v}" for k, v in hud.items()]
    sizes = [cv2.getTextSize(t, font, s, 1)[0] for t in lines]
    step = int(max(h for _, h in sizes) * 1.7) + 1
    pad = max(2, int(6 * s))
    x1 = min(img.shape[1], pad * 2 + max(w for w, _ in sizes))
    y1 = min(img.shape[0], pad * 2 + step * len(lines))
    img[:y1, :x1] = (img[:y1, :x1] * 0.45).astype(np.uint8)
    for k, text in enumerate(lines):
        org = (pad, pad + step * k + sizes[k][1] + 2)
        cv2.putText(img, text, org, font, s, (255, 255, 255), 1, cv2.LINE_AA)
    return img
