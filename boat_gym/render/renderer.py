"""The rgb_array renderer: Taichi kernels only (no OpenGL, Vulkan, EGL or
display), so it runs headless in CI and on any Taichi arch.

One :meth:`Renderer.render` call is one kernel launch (see
:mod:`boat_gym.render.kernels`; plus the wake's ``view`` build, once for all
the frames of one step), and so is one :meth:`Renderer.render_batch` call,
which draws one frame per followed boat (pixel observations of a vector
env); the scene rows (camera, poses, markers) are read by the kernel in
place and the images written in place; the optional HUD text is drawn
afterwards with OpenCV (:func:`draw_hud`: any ``{label: value}`` lines; the
envs' ``heading`` line is in degrees counter-clockwise from world +x / east,
the convention of :func:`boat_gym.render.heading`, not a compass bearing).
Foam has a history (:mod:`boat_gym.render.foam`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from boat_gym import backend
from boat_gym.configlang import is_int, is_real
from boat_gym.render import shading as K
from boat_gym.render.camera import Camera, camera_frames
from boat_gym.render.config import (
    BOTTOM_MARGIN,
    OBSERVATION_PIXELS,
    RenderConfig,
    frame_headers,
    static_header,
)
from boat_gym.render.foam import FoamStore
from boat_gym.render.kernels import pixel_run, render_kernel, wake_foam_cells
from boat_gym.render.mesh import default_boat_mesh, triangle_soup

#: largest image side (px) a Renderer draws (8192 x 8192 is 2**26 pixels)
MAX_IMAGE_SIDE = 8192

#: the smallest norm of a boat's quaternion the renderer takes (it draws the
#: normalised quaternion; a unit one is expected)
MIN_QUATERNION_NORM = 1e-6

__all__ = [
    "AMBIENT_EXTRAPOLATION",
    "MAX_IMAGE_SIDE",
    "MIN_QUATERNION_NORM",
    "FoamStore",
    "RenderConfig",
    "Renderer",
]

#: the largest gap (s) between a frame's time and its ambient maps' time over
#: which the renderer extrapolates the height by dh/dt (half an env control
#: step is 0.05 s; a larger gap draws the maps as they are)
AMBIENT_EXTRAPOLATION = 0.25

# the 8 corners of a waypoint's box: signs along x, y, and top / bottom
_SX = np.repeat([-1.0, 1.0], 4)
_SY = np.tile(np.repeat([-1.0, 1.0], 2), 2)
_TOP = np.tile([False, True], 4)
#: the box's 12 edges: the corner pairs that differ in one of x, y, top
_EDGES = np.array(
    [
        (a, b)
        for a in range(8)
        for b in range(a + 1, 8)
        if (_SX[a] != _SX[b]) + (_SY[a] != _SY[b]) + (_TOP[a] != _TOP[b]) == 1
    ]
)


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
        if active is not None and not (is_int(active) and -1 <= active <= len(w)):
            raise ValueError(
                f"markers['active_waypoint'] must be None, -1 (no waypoint active or reached) "
                f"or an int in [0, {len(w)}] (the number of waypoints: every one reached), "
                f"got {active!r}"
            )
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
    if station is not None and station[2] < 0.0:
        raise ValueError(
            f"markers['station'] radius must be a finite number >= 0 m, got {float(station[2])}"
        )
    return wps, path, station


def _parse_marker_batch(markers: list) -> tuple:
    """:func:`_parse_markers` of every frame's markers, numpy over the frames
    where they all have the same keys and shapes (a vector env's tasks).

    Returns ``(waypoints (sum K, 4), nwp (N,), paths, npath (N,), stations (N,
    3), has_station (N,) bool)``: the frames' waypoint rows one after another,
    ``paths[k]`` frame k's (P, 2) path.
    """
    n = len(markers)
    fast = _parse_uniform(markers)
    if fast is not None:
        return fast
    parsed = [_parse_markers(mk) for mk in markers]
    nwp = np.array([len(p[0]) for p in parsed], dtype=np.int64)
    npath = np.array([len(p[1]) for p in parsed], dtype=np.int64)
    wps = np.concatenate([p[0] for p in parsed]) if nwp.sum() else np.zeros((0, 4))
    stations = np.zeros((n, 3))
    has = np.array([p[2] is not None for p in parsed], dtype=bool)
    for k, p in enumerate(parsed):
        if p[2] is not None:
            stations[k] = p[2]
    return wps, nwp, [p[1] for p in parsed], npath, stations, has


def _parse_uniform(markers: list):
    """:func:`_parse_marker_batch` in numpy when every frame's markers are a
    dict with the same keys and same-shaped arrays, all valid; None
    otherwise (the caller then parses them one by one, which also raises
    the errors)."""
    n = len(markers)
    first = markers[0] if n else None
    if not first or not isinstance(first, dict):
        return None
    keys = set(first)
    if not keys <= {"waypoints", "active_waypoint", "path", "station"}:
        return None
    for mk in markers:
        if not isinstance(mk, dict) or mk.keys() != keys:
            return None
    wps = np.zeros((0, 4))
    nwp = np.zeros(n, dtype=np.int64)
    paths = np.zeros((n, 0, 2))
    npath = np.zeros(n, dtype=np.int64)
    stations = np.zeros((n, 3))
    has = np.zeros(n, dtype=bool)
    try:
        if "waypoints" in keys:
            w = np.asarray([mk["waypoints"] for mk in markers], dtype=np.float64)
            if w.ndim != 3 or w.shape[2] not in (2, 3) or not np.all(np.isfinite(w)):
                return None
            kw = w.shape[1]
            if w.shape[2] == 2:
                w = np.concatenate([w, np.zeros((n, kw, 1))], axis=2)
            status = np.zeros((n, kw))
            if "active_waypoint" in keys:
                # ints only (None, bools or floats: one frame at a time)
                a = np.asarray([mk["active_waypoint"] for mk in markers])
                if a.ndim != 1 or not np.issubdtype(a.dtype, np.integer):
                    return None
                if a.min() < -1 or a.max() > kw:  # out of range: raised frame by frame
                    return None
                idx = np.arange(kw)[None, :]
                on = (a >= 0)[:, None]
                status[(idx < a[:, None]) & on] = 2.0
                status[(idx == a[:, None]) & on] = 1.0
            wps = np.concatenate([w, status[:, :, None]], axis=2).reshape(-1, 4)
            nwp[:] = kw
        if "path" in keys:
            p = np.asarray([mk["path"] for mk in markers], dtype=np.float64)
            if p.ndim != 3 or p.shape[2] < 2 or not np.all(np.isfinite(p)):
                return None
            paths = p[:, :, :2]
            npath[:] = p.shape[1]
        if "station" in keys:
            st = np.asarray([mk["station"] for mk in markers], dtype=np.float64)
            if st.shape != (n, 3) or not np.all(np.isfinite(st)) or np.any(st[:, 2] < 0.0):
                return None
            stations = st
            has[:] = True
    except (TypeError, ValueError):  # ragged or not numbers
        return None
    return wps, nwp, paths, npath, stations, has


class Renderer:
    """Headless rgb_array renderer of a boat_gym world.

    Args:
        width, height: image size in pixels (also use this for pixel
            observations, e.g. 96 x 96: the image is rendered at that size).
        mesh_vertices: ``(V, 3)`` hull vertices in the body frame (m, origin
            at the centre of mass); default :func:`default_boat_mesh`.
        mesh_faces: ``(T, 3)`` int vertex indices.
        config: :class:`RenderConfig` (default: ``RenderConfig()``, or
            :meth:`RenderConfig.observation`, the cheaper ``fast`` shading,
            for images of at most ``OBSERVATION_PIXELS`` = 128 x 128 px:
            pixel observations).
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

        backend.init()
        for name, v in (("width", width), ("height", height)):
            if (
                isinstance(v, bool)
                or not isinstance(v, (int, np.integer))
                or not 1 <= v <= MAX_IMAGE_SIDE
            ):
                raise ValueError(f"{name} must be an int in [1, {MAX_IMAGE_SIDE}] px, got {v!r}")
        self.width, self.height = int(width), int(height)
        if config is None:
            small = self.width * self.height <= OBSERVATION_PIXELS
            config = RenderConfig.observation() if small else RenderConfig()
        self.config = config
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
        self._tris = backend.ndarray(real, (self.num_triangles, 13))
        soup = np.concatenate([tri, col, cls[:, None].astype(np.float64)], axis=1)
        self._tris.from_numpy(soup.astype(self._real_np))
        cfg = self.config
        self._margin = cfg.grid_margin * max(self.width, self.height)
        gw = int(math.ceil((self.width + 2 * self._margin) / cfg.grid_step)) + 1
        # rows below the screen: a crest near the camera lifts water from there
        gh = int(math.ceil((self.height + (1 + BOTTOM_MARGIN) * self._margin) / cfg.grid_step)) + 1
        if gw >= 2**15 or gh >= 2**15:
            raise ValueError("image too large for the water grid; raise RenderConfig.grid_step")
        self._grid = (gh, gw)
        # per frame of a batch (grown as needed): depth buffers (the kernel
        # leaves them cleared), the projected grid, the hull triangles' shading
        self._zbuf = self._vbuf = self._scratch = None
        self._buffers(1, 8)
        self.foam = foam_store if foam_store is not None else FoamStore()
        self._view_key = None
        self._view_maps = None
        self._base_header = None
        self._fov, self._near = 60.0, 0.05

    def _wake_view(self, water, state: np.ndarray, time):
        """The wake's full maps (``Wake.view``) for these frames; frames of
        the same wake, boat states and times (the boats of one step, seen one
        after another) share one build (``time`` None: always built)."""
        view = getattr(water.wake, "view", None)
        if view is None:
            return water.wake.maps, water.wake.meta
        res = self.config.wake_view_resolution
        key = (id(water.wake), time, state.tobytes(), res)
        if time is None or self._view_key != key:
            self._view_maps = (
                view(state) if res is None else self._coarse_view(water.wake, state, res)
            )
            self._view_key = key
        return self._view_maps

    @staticmethod
    def _coarse_view(wake, state, res: int):
        """``wake.view`` at ``res`` texels per side, at most the wake's own
        (``docs/CONTRACTS.md``: every wake model's ``view`` takes a
        ``resolution``, which one with nothing finer may ignore)."""
        own = getattr(getattr(wake, "config", None), "map_resolution", None)
        return wake.view(state, resolution=res if own is None else min(res, int(own)))

    def reset_foam(self) -> None:
        """Forget the accumulated foam (the next frame starts a new history)."""
        self.foam.clear()

    def _buffers(self, frames: int, scratch: int) -> None:
        """Room for a batch of ``frames`` frames, ``scratch`` floats each."""
        import taichi as ti

        have = 0 if self._zbuf is None else self._zbuf.shape[0]
        if frames > have:
            cap = max(frames, 2 * have)
            if cap * max(2 * self.height * self.width, int(np.prod(self._grid)) * 14) >= 2**31:
                # the kernels index these buffers with 32-bit ints
                raise ValueError(
                    f"a batch of {frames} frames of {self.width} x {self.height} px is too large "
                    "to render in one launch; render fewer frames at a time"
                )
            zb = np.full((cap, 2, self.height, self.width), K.ZCLEAR, dtype=np.int64)
            self._zbuf = backend.ndarray(ti.i64, zb.shape)
            self._zbuf.from_numpy(zb)
            self._vbuf = backend.ndarray(backend.real(), (cap, *self._grid, 14))
        cap = self._zbuf.shape[0]
        if self._scratch is None or self._scratch.shape != (
            cap,
            max(scratch, self._scratch.shape[1]),
        ):
            width = scratch if self._scratch is None else max(scratch, self._scratch.shape[1])
            self._scratch = backend.ndarray(backend.real(), (cap, width))
            self._scratch.fill(0)

    def _marker_boxes(self, frames: dict, fidx: np.ndarray, wps: np.ndarray) -> np.ndarray:
        """Waypoints ``wps`` (K, 4) of frames ``fidx`` (K,) (camera poses
        ``frames``) with their screen bounding boxes: (K, WP_STRIDE) rows
        ``[x, y, z, status, i0, i1, j0, j1]`` (px): the projected box of the
        part of the marker's bounding box in front of the camera's near plane
        (an empty box where none is)."""
        out = np.zeros((len(wps), K.WP_STRIDE))
        out[:, :4] = wps
        if len(wps) == 0:
            return out
        cfg = self.config
        tany = math.tan(math.radians(self._fov) / 2.0)
        pixang = 2.0 * tany / self.height
        eye = frames["eye"][fidx]
        dist = np.linalg.norm(wps[:, :3] - eye, axis=1)
        r = np.maximum(max(cfg.buoy_radius, cfg.pole_radius), (dist + cfg.pole_height) * pixang)
        r = r[:, None] * 1.2
        # the 8 corners of a box around buoy and pole
        z = wps[:, 2:3]
        corners = (
            np.stack(
                [
                    wps[:, 0:1] + _SX * r,
                    wps[:, 1:2] + _SY * r,
                    np.where(_TOP, z + cfg.pole_height + r, z - r),
                ],
                axis=-1,
            )
            - eye[:, None, :]
        )
        xc = np.einsum("kcd,kd->kc", corners, frames["right"][fidx])
        yc = np.einsum("kcd,kd->kc", corners, frames["up"][fidx])
        zc = np.einsum("kcd,kd->kc", corners, frames["forward"][fidx])
        # the part of the box in front of the near plane (the hulls are clipped
        # there too): its corners there and its edges' crossings of the plane
        near = self._near
        za, zb = zc[:, _EDGES[:, 0]], zc[:, _EDGES[:, 1]]
        cross = (za - near) * (zb - near) < 0.0
        f = np.where(cross, (near - za) / np.where(cross, zb - za, 1.0), 0.0)
        px = np.concatenate(
            [xc, xc[:, _EDGES[:, 0]] + f * (xc[:, _EDGES[:, 1]] - xc[:, _EDGES[:, 0]])], axis=1
        )
        py = np.concatenate(
            [yc, yc[:, _EDGES[:, 0]] + f * (yc[:, _EDGES[:, 1]] - yc[:, _EDGES[:, 0]])], axis=1
        )
        pz = np.concatenate([zc, np.full_like(za, near)], axis=1)
        keep = np.concatenate([zc >= near, cross], axis=1)
        zs = np.where(keep, pz, 1.0)
        u = (px / zs / (tany * self.width / self.height) + 1.0) * 0.5 * self.width
        v = (1.0 - py / zs / tany) * 0.5 * self.height
        ok = keep.any(axis=1)
        out[:, 4:] = [1e9, -1e9, 1e9, -1e9]  # nothing in front: an empty box
        out[ok, 4] = np.where(keep, u, np.inf)[ok].min(axis=1) - 2
        out[ok, 5] = np.where(keep, u, -np.inf)[ok].max(axis=1) + 2
        out[ok, 6] = np.where(keep, v, np.inf)[ok].min(axis=1) - 2
        out[ok, 7] = np.where(keep, v, -np.inf)[ok].max(axis=1) + 2
        np.clip(out[:, 4:], -1e9, 1e9, out=out[:, 4:])  # the kernel casts them to int32
        return out

    def _marker_extents(self, boxes: np.ndarray) -> tuple[int, int]:
        """The marker pass's extents, px: the widest and the tallest screen box
        of ``boxes`` (K, WP_STRIDE) clipped to the screen (at least 1). The
        kernel starts a box at its floored corner (at least 0), as here, from
        the box as the scene row holds it (in the kernels' precision)."""
        if len(boxes) == 0:
            return 1, 1
        b = boxes[:, 4:8].astype(self._real_np).astype(np.float64)
        ext = []
        for lo, hi, size in ((b[:, 0], b[:, 1], self.width), (b[:, 2], b[:, 3], self.height)):
            first = np.maximum(np.floor(lo), 0.0)
            last = np.minimum(np.floor(hi), size - 1.0)
            ext.append(int(max(1.0, (last - first + 1.0).max())))
        return ext[0], ext[1]

    def render(
        self,
        water,
        state_np,
        camera: Camera | None = None,
        boat_index: int = 0,
        markers: dict | None = None,
        hud: Mapping | None = None,
        throttle=None,
        time: float | None = None,
    ) -> np.ndarray:
        """Render the world seen by ``camera`` around boat ``boat_index``.

        Args:
            water: a :class:`boat_gym.water.water.Water` (its ambient map of
                the boat's world and the wake maps of the boats drawn).
            state_np: ``(B, 13)`` boat states (``docs/CONTRACTS.md``); the
                poses (columns 0:7) must be finite and each quaternion
                nonzero (it is normalised), or ValueError.
            camera: a :class:`Camera` or a mode name (``"chase"``, ``"top"``,
                ...: that camera's defaults; default: the default chase camera).
            boat_index: the boat the camera follows, an int in ``[0, B)``
                (not a bool or a float: ValueError). Every boat on the same
                ambient world (and the same wake world, where the wake model
                says) is drawn; boats of other worlds are not.
            markers: optional task markers: ``"waypoints"`` (K, 3) world m
                (buoys with poles; (K, 2) puts them at z = 0),
                ``"active_waypoint"`` (an int in ``[0, K]``: that waypoint
                is drawn as active and the earlier ones as reached, ``K``
                every one reached; None or -1, as leaving it out: none
                active or reached; ignored without waypoints; any other
                value, a bool or a float: ValueError), ``"path"`` (K, 2)
                polyline on the water,
                ``"station"`` (x, y, radius) ring on the water (world m;
                the radius a finite number >= 0, or ValueError).
            hud: optional ``{label: value}`` text lines drawn top-left
                (floats are shown with 2 decimals; see :func:`draw_hud`, which
                also gives the envs' HUD lines and the convention of their
                heading: deg counter-clockwise from world +x / east); None
                or ``{}``: none; not a mapping: TypeError.
            throttle: optional ``(B,)`` throttle in [-1, 1]: a boat with
                forward throttle leaves prop-wash foam at its transom.
            time: s, the world time of this frame (default: the ambient
                model's clock of the boat's world). Foam grows and decays
                over the time elapsed since the previous frame of this
                renderer for the same water and boat. Ambient maps up to
                ``AMBIENT_EXTRAPOLATION`` s from it are drawn at it (h + tau
                dh/dt, as the hull reads them within a control step).

        Returns:
            ``uint8 (height, width, 3)`` RGB image (a fresh array).
        """
        state = self._check_state(water, state_np)
        if hud is not None:
            _check_hud(hud)
        n = state.shape[0]
        if not (is_int(boat_index) and 0 <= boat_index < n):
            raise ValueError(
                f"boat_index must be an int in [0, {n}) (the index of one of the {n} boats "
                f"of state_np), got {boat_index!r}"
            )
        img = self._render_frames(
            water, state, camera, [int(boat_index)], [markers], throttle, [time]
        )[0]
        if hud:
            draw_hud(img, hud, self.config.hud_scale)
        return img

    def render_batch(
        self,
        water,
        state_np,
        camera: Camera | None = None,
        boats=None,
        markers=None,
        throttle=None,
        times=None,
    ) -> np.ndarray:
        """Render one frame per boat of ``boats`` in one kernel launch: frame
        ``k`` is what :meth:`render` draws for ``boat_index=boats[k]``
        (each with its own camera pose, markers, time and foam history).

        Args:
            water, state_np, camera, throttle: as for :meth:`render`.
            boats: distinct boat indices (default: every boat).
            markers: one marker dict (or None) per frame, or None.
            times: one world time (s, or None) per frame, or None.

        Returns:
            ``uint8 (N, height, width, 3)`` RGB images (a fresh array).
        """
        state = self._check_state(water, state_np)
        nboats = state.shape[0]
        boats = np.arange(nboats) if boats is None else np.asarray(boats).reshape(-1)
        if boats.size == 0:
            return np.zeros((0, self.height, self.width, 3), dtype=np.uint8)
        if not np.issubdtype(boats.dtype, np.integer):
            raise TypeError(f"boats must be integer boat indices, got dtype {boats.dtype}")
        if boats.min() < 0 or boats.max() >= nboats or len(np.unique(boats)) != len(boats):
            raise ValueError(f"boats must be distinct indices in [0, {nboats}), got {boats}")
        n = len(boats)
        markers = [None] * n if markers is None else list(markers)
        times = [None] * n if times is None else list(times)
        if len(markers) != n or len(times) != n:
            raise ValueError(f"markers and times must have one entry per frame ({n})")
        return self._render_frames(
            water, state, camera, [int(b) for b in boats], markers, throttle, times
        )

    @staticmethod
    def _check_state(water, state_np) -> np.ndarray:
        state = np.asarray(state_np, dtype=np.float64)
        if state.ndim != 2 or state.shape[1] != 13:
            raise ValueError(f"state_np must have shape (B, 13), got {state.shape}")
        if state.shape[0] != water.num_boats:
            raise ValueError(f"state has {state.shape[0]} boats, the water {water.num_boats}")
        bad = np.flatnonzero(~np.isfinite(state[:, :7]).all(axis=1))
        if len(bad):
            raise ValueError(
                "state_np positions and quaternions must be finite (columns 0:7, the poses the "
                f"renderer draws); boat(s) {bad.tolist()} are not"
            )
        qn = np.linalg.norm(state[:, 3:7], axis=1)
        bad = np.flatnonzero(qn < MIN_QUATERNION_NORM)
        if len(bad):
            raise ValueError(
                "state_np quaternions (columns 3:7, [qw, qx, qy, qz]) must be nonzero: the "
                f"renderer normalises them, so a norm under {MIN_QUATERNION_NORM:g} has no "
                f"orientation; boat(s) {bad.tolist()} have norm {qn[bad].tolist()}"
            )
        return state

    def _visible(self, water, nboats: int) -> tuple[list, np.ndarray]:
        """For each boat, the boats drawn in its frames: those on its ambient
        world (and its wake world, where the wake model says), itself first;
        and each boat's rank among the boats of its world (its colour,
        ``RenderConfig.hull_colors[rank % len]``: the first boat of every
        world is drawn alike, so sub-env ``i`` of a vector env looks as a
        single env does)."""
        amb_idx = np.asarray(water.ambient_index_np).reshape(-1)
        key = amb_idx.astype(np.int64)
        wake_world = getattr(water.wake, "boat_world", None)
        if wake_world is not None:
            ww = np.asarray(wake_world).reshape(-1)
            if ww.shape == (nboats,):
                key = key * (int(ww.max(initial=0)) + 1) + ww
        groups: dict = {}
        for b, k in enumerate(key.tolist()):
            groups.setdefault(k, []).append(b)
        out = []
        rank = np.zeros(nboats, dtype=np.int64)
        for b, k in enumerate(key.tolist()):
            g = groups[k]
            out.append(np.array([b] + [o for o in g if o != b], dtype=np.int64))
            rank[b] = g.index(b)
        return out, rank

    @staticmethod
    def _wake_foam_boxes(meta: np.ndarray, wake_meta, wake_maps, m: int, src0: float) -> np.ndarray:
        """(B, 2, 2) ``[[x0, y0], [x1, y1]]`` m: the world box of each boat's
        wake-map cells where foam can grow (``wake_foam_cells``; lo > hi:
        none)."""
        nb = meta.shape[0]
        out = np.empty((nb, 2, 2))
        out[:, 0] = np.inf
        out[:, 1] = -np.inf
        if m < 4 or not (meta[:, 3] > 0.0).any():
            return out
        cells = np.empty((nb, 4), dtype=np.int32)
        wake_foam_cells(wake_maps, wake_meta, src0, cells)
        ok = cells[:, 0] <= cells[:, 1]
        # cell i spans u in [i, i + 1) texels: world origin + (u + 0.5) cell
        org, cl = meta[ok, :2], meta[ok, 2:3]
        out[ok, 0] = org + (cells[ok][:, [0, 2]] + 0.5) * cl
        out[ok, 1] = org + (cells[ok][:, [1, 3]] + 1.5) * cl
        return out

    @staticmethod
    def _ambient_offsets(times, clock, worlds) -> np.ndarray:
        """(N,) s: each frame's time less the time its ambient maps hold,
        where that is at most ``AMBIENT_EXTRAPOLATION`` s (the maps are then
        drawn with h extrapolated by dh/dt over it, the surface the hull read
        at that time within its control step); 0 otherwise, or without a
        frame time or an ambient clock (the maps drawn as they are)."""
        if clock is None:
            return np.zeros(len(times))
        held = clock[np.asarray(worlds, dtype=np.int64)] if clock.size > 1 else clock[0]
        tau = np.array(times, dtype=np.float64) - held  # a time of None: NaN
        return np.where(np.abs(tau) <= AMBIENT_EXTRAPOLATION, tau, 0.0)

    def _growth_rects(self, wake_meta, wake_maps, poses, nvis, origins, thr_on, grow) -> np.ndarray:
        """(N, 4) int ``[i0, j0, ni, nj]``: the window texels of each frame
        that grows foam (``grow``, (N,) bool) where foam may grow (the cells
        of a visible boat's wake map strong enough for it, and within
        prop-wash reach of a visible boat with its throttle on); 0 elsewhere."""
        from boat_gym.render.shading import WASH_LENGTH

        cfg = self.config
        f = int(cfg.foam_map_size)
        cell = float(cfg.foam_map_cell)
        n = len(nvis)
        out = np.zeros((n, 4), dtype=np.int64)
        if not np.any(grow):
            return out
        meta = wake_meta if isinstance(wake_meta, np.ndarray) else wake_meta.to_numpy()
        meta = np.asarray(meta, dtype=np.float64)
        m = int(wake_maps.shape[1])
        reach = abs(self.stern_x) + WASH_LENGTH + 1.0
        boxes = self._wake_foam_boxes(meta, wake_meta, wake_maps, m, float(cfg.foam_source_start))
        # over the frames' visible boats (k, q) at once: each frame's box of
        # its boats' wake boxes and prop-wash reaches
        on = grow[:, None] & (np.arange(poses.shape[1])[None, :] < np.asarray(nvis)[:, None])
        bx = boxes[poses[:, :, 7].astype(np.int64)]  # (N, Q, 2, 2)
        wk = (on & (bx[:, :, 0, 0] <= bx[:, :, 1, 0]))[:, :, None]
        th = (on & thr_on)[:, :, None]
        xy = poses[:, :, :2]
        lo = np.minimum(
            np.where(wk, bx[:, :, 0], np.inf).min(axis=1),
            np.where(th, xy - reach, np.inf).min(axis=1),
        )
        hi = np.maximum(
            np.where(wk, bx[:, :, 1], -np.inf).max(axis=1),
            np.where(th, xy + reach, -np.inf).max(axis=1),
        )
        ok = np.all(np.isfinite(lo), axis=1)
        if np.any(ok):
            # texel i of the window is centred at origin + (i + 0.5) cell
            i0 = np.floor((lo[ok] - origins[ok]) / cell - 0.5).astype(np.int64) - 1
            i1 = np.ceil((hi[ok] - origins[ok]) / cell - 0.5).astype(np.int64) + 2
            i0 = np.clip(i0, 0, f)
            i1 = np.clip(i1, 0, f)
            out[ok, :2] = i0
            out[ok, 2:] = np.maximum(i1 - i0, 0)
        return out

    def _render_frames(self, water, state, camera, boats, markers, throttle, times):
        if camera is None:
            camera = Camera()
        elif isinstance(camera, str):  # a mode name: that camera's defaults
            camera = Camera(mode=camera)
        elif not isinstance(camera, Camera):
            raise TypeError(
                f"camera must be a boat_gym.render.Camera or a mode name, got {type(camera).__name__}"
            )
        for t in times:  # before any state (the foam's clock) changes
            if t is not None and not (is_real(t) and math.isfinite(t)):
                raise ValueError(f"time must be a finite number of seconds or None, got {t!r}")
        cfg = self.config
        nboats = state.shape[0]
        thr = None
        if throttle is not None:
            thr = np.asarray(throttle, dtype=np.float64).reshape(-1)
            if thr.shape != (nboats,) or not np.all(np.isfinite(thr)):
                raise ValueError(f"throttle must be {nboats} finite values in [-1, 1]")
        n = len(boats)
        bidx = np.asarray(boats, dtype=np.int64)
        self.foam.reserve(cfg, n)
        vis_all, rank = self._visible(water, nboats)
        vis = [vis_all[b] for b in boats]
        nvis = np.array([len(v) for v in vis])
        nbmax = int(nvis.max())
        groups = [state[v] for v in vis] if camera.frame_all else None
        frames = camera_frames(camera, state[bidx], groups)
        self._fov, self._near = float(camera.fov), float(camera.near)
        # markers: waypoints of every frame at once, paths and stations
        wps, nwp, paths, npath, stations, has_station = _parse_marker_batch(markers)
        fidx = np.repeat(np.arange(n), nwp)
        boxes = self._marker_boxes(frames, fidx, wps)
        # visible boats' poses: entry (fr[e], col[e]) is boat vflat[e]
        poses = np.zeros((n, nbmax, K.POSE_STRIDE))
        amb_idx = np.asarray(water.ambient_index_np).reshape(-1)
        vflat = np.concatenate(vis)
        fr = np.repeat(np.arange(n), nvis)
        col = np.arange(len(vflat)) - np.repeat(np.cumsum(nvis) - nvis, nvis)
        q = state[vflat, 3:7]
        poses[fr, col, :3] = state[vflat, :3]
        poses[fr, col, 3:7] = q / np.maximum(np.linalg.norm(q, axis=1, keepdims=True), 1e-12)
        poses[fr, col, 7] = vflat
        if thr is not None:
            poses[fr, col, 8] = np.clip(thr[vflat], -1.0, 1.0)
        poses[fr, col, 9] = rank[vflat]
        # the frames' world times (default: the ambient model's clock)
        clock = getattr(water.ambient, "time", None)
        clock = None if clock is None else np.asarray(clock, dtype=np.float64).reshape(-1)
        used = []
        for b, t in zip(boats, times, strict=True):
            if t is None and clock is not None:
                t = float(clock[int(amb_idx[b])])
            used.append(t)
        foam, tags, slots, fdts, origins, keeps, scales = self.foam.windows(
            cfg, water, boats, used, state[bidx, :2]
        )
        if self._base_header is None:
            self._base_header = static_header(cfg)
        h = frame_headers(self._base_header, frames, self._fov, self._near, self.width, self.height)
        h[has_station, K.SCENE.STATION : K.SCENE.STATION + 3] = stations[has_station]
        h[has_station, K.SCENE.HASSTATION] = 1
        h[:, K.SCENE.FOAMORIG : K.SCENE.FOAMORIG + 2] = origins
        h[:, K.SCENE.STERNX] = self.stern_x
        worlds = amb_idx[bidx]
        h[:, K.SCENE.slice("WCAP")] = self.foam.whitecap_ramps(
            water.ambient, worlds, cfg.whitecap_coverage
        )
        h[:, K.SCENE.WORLD] = worlds
        h[:, K.SCENE.AMBTAU] = self._ambient_offsets(used, clock, worlds)
        h[:, K.SCENE.FDT] = fdts
        h[:, K.SCENE.NB] = nvis
        h[:, K.SCENE.NWP] = nwp
        h[:, K.SCENE.NPATH] = npath
        h[:, K.SCENE.FSLOT] = slots
        h[:, K.SCENE.FOAMKEEP] = keeps
        h[:, K.SCENE.FOAMSCALE] = scales
        key = None if any(t is None for t in used) else tuple(used)
        wake_maps, wake_meta = self._wake_view(water, state, key)
        thr_on = (poses[:, :, 8] > 0.02) & (np.arange(nbmax)[None, :] < nvis[:, None])
        rects = self._growth_rects(wake_meta, wake_maps, poses, nvis, origins, thr_on, fdts > 0.0)
        h[:, K.SCENE.FRECT : K.SCENE.FRECT + 4] = rects
        # the scene rows: header | poses | waypoints | path
        if np.all(nvis == nbmax) and np.all(nwp == nwp[0]) and np.all(npath == npath[0]):
            parts = [h, poses.reshape(n, -1), boxes.reshape(n, -1)]
            if npath[0]:
                parts.append(np.asarray(paths).reshape(n, -1))
            scene = np.concatenate(parts, axis=1).astype(self._real_np)
        else:
            wp_at = np.concatenate([[0], np.cumsum(nwp)])
            rows = [
                np.concatenate(
                    [
                        h[k],
                        poses[k, : nvis[k]].ravel(),
                        boxes[wp_at[k] : wp_at[k + 1]].ravel(),
                        np.asarray(paths[k]).ravel(),
                    ]
                )
                for k in range(n)
            ]
            scene = np.zeros((n, max(len(r) for r in rows)), dtype=self._real_np)
            for k, r in enumerate(rows):
                scene[k, : len(r)] = r
        self._buffers(n, 8 + 6 * nbmax * self.num_triangles)
        mk_i, mk_j = self._marker_extents(boxes)
        img = np.empty((n, self.height, self.width, 3), dtype=np.uint8)
        render_kernel(
            water.ambient.maps,
            wake_maps,
            wake_meta,
            scene,
            self._tris,
            self._zbuf,
            self._vbuf,
            self._scratch,
            img,
            foam,
            tags,
            float(water.ambient.patch_size),
            nbmax,
            self.num_triangles,
            float(cfg.grid_step),
            float(self._margin),
            max(1, int(rects[:, 2].max())),
            max(1, int(rects[:, 3].max())),
            max(1, int(nwp.max())),
            mk_i,
            mk_j,
            pixel_run(self.width, n * self.height),
            cfg.shading == "fast",
        )
        return img


def _check_hud(hud) -> None:
    """TypeError unless ``hud`` is a ``{label: value}`` mapping."""
    if not isinstance(hud, Mapping):
        raise TypeError(
            f"hud must be a mapping of {{label: value}} lines (any labels; {{}} draws nothing), "
            f"got {type(hud).__name__} {hud!r}"
        )


def draw_hud(img: np.ndarray, hud: Mapping, scale: float = 0.55) -> np.ndarray:
    """Draw ``{label: value}`` lines top-left on ``img`` in place (OpenCV):
    white text on a darkened box, one ``"label: value"`` line per entry in
    the mapping's order (floats with 2 decimals, anything else as ``str``).

    The labels are free: no key is required or expected, and an empty
    mapping draws nothing (``img`` is returned unchanged); a ``hud`` that is
    not a mapping is a TypeError naming it.

    The envs' HUD (``render_frame(..., hud=True)``, the play mode, the
    recorded videos) draws four lines: ``speed`` (m/s, the horizontal speed
    over ground, ``|(vx, vy)|``), ``heading`` (deg in [0, 360): the yaw of
    the body x axis (the bow) measured counter-clockwise from world +x
    (east), seen from above; the mathematical convention of
    :func:`boat_gym.render.heading` (which gives it in rad, in (-pi, pi]),
    not a compass bearing: east 0, north 90, west 180, south 270; the
    compass bearing, clockwise from north, is ``(90 - heading) % 360``),
    ``throttle`` and ``rudder`` (the applied controls in [-1, 1], after the
    slew-rate limits; rudder +1 turns the bow to port).
    """
    import cv2

    _check_hud(hud)
    if not hud:
        return img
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
