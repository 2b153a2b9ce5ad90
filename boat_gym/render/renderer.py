"""The rgb_array renderer: Taichi kernels only (no OpenGL, Vulkan, EGL or
display), so it runs headless in CI and on any Taichi arch.

One :meth:`Renderer.render` call is one kernel launch (see
:mod:`boat_gym.render.kernels`; plus the wake's ``view`` build, once for all
the frames of one step), and so is one :meth:`Renderer.render_batch` call,
which draws one frame per followed boat (pixel observations of a vector
env); the scene rows (camera, poses, markers) are read by the kernel in
place and the images written in place; the optional HUD text is drawn
afterwards with OpenCV. Foam has a history (:mod:`boat_gym.render.foam`).
"""

from __future__ import annotations

import math

import numpy as np

from boat_gym import backend
from boat_gym.render import shading as K
from boat_gym.render.camera import Camera, camera_frame, project_points
from boat_gym.render.config import BOTTOM_MARGIN, RenderConfig, scene_header
from boat_gym.render.foam import FoamStore
from boat_gym.render.kernels import render_kernel
from boat_gym.render.mesh import default_boat_mesh, triangle_soup

__all__ = ["FoamStore", "RenderConfig", "Renderer"]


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

    def _wake_view(self, water, state: np.ndarray, time):
        """The wake's full maps (``Wake.view``) for these frames; frames of
        the same wake, boat states and times (the boats of one step, seen one
        after another) share one build (``time`` None: always built)."""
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

    def _buffers(self, frames: int, scratch: int) -> None:
        """Room for a batch of ``frames`` frames, ``scratch`` floats each."""
        import taichi as ti

        have = 0 if self._zbuf is None else self._zbuf.shape[0]
        if frames > have:
            cap = max(frames, 2 * have)
            zb = np.full((cap, 2, self.height, self.width), K.ZCLEAR, dtype=np.int64)
            self._zbuf = backend.ndarray(ti.i64, zb.shape)
            self._zbuf.from_numpy(zb)
            self._vbuf = backend.ndarray(backend.real(), (cap, *self._grid, 12))
        cap = self._zbuf.shape[0]
        if self._scratch is None or self._scratch.shape != (
            cap,
            max(scratch, self._scratch.shape[1]),
        ):
            width = scratch if self._scratch is None else max(scratch, self._scratch.shape[1])
            self._scratch = backend.ndarray(backend.real(), (cap, width))
            self._scratch.fill(0)

    def _marker_boxes(self, frame, wps: np.ndarray) -> np.ndarray:
        """Append each waypoint's screen bounding box [i0, i1, j0, j1] (px)."""
        out = np.zeros((len(wps), K.WP_STRIDE))
        out[:, :4] = wps
        out[:, 4:] = [-1e9, 1e9, -1e9, 1e9]
        if len(wps) == 0:
            return out
        cfg = self.config
        pixang = 2.0 * math.tan(math.radians(frame.fov) / 2.0) / self.height
        dist = np.linalg.norm(wps[:, :3] - frame.eye, axis=1)
        r = np.maximum(max(cfg.buoy_radius, cfg.pole_radius), (dist + cfg.pole_height) * pixang)
        r = r[:, None] * 1.2
        # the 8 corners of a box around buoy and pole
        sx = np.repeat([-1.0, 1.0], 4)
        sy = np.tile(np.repeat([-1.0, 1.0], 2), 2)
        top = np.tile([0.0, 1.0], 4)
        z = wps[:, 2:3]
        corners = np.stack(
            [
                wps[:, 0:1] + sx * r,
                wps[:, 1:2] + sy * r,
                np.where(top > 0.0, z + cfg.pole_height + r, z - r),
            ],
            axis=-1,
        )
        uv, depth = project_points(frame, self.width, self.height, corners.reshape(-1, 3))
        uv = uv.reshape(len(wps), 8, 2)
        ok = np.all(depth.reshape(len(wps), 8) > frame.near, axis=1)
        out[ok, 4] = uv[ok, :, 0].min(axis=1) - 2
        out[ok, 5] = uv[ok, :, 0].max(axis=1) + 2
        out[ok, 6] = uv[ok, :, 1].min(axis=1) - 2
        out[ok, 7] = uv[ok, :, 1].max(axis=1) + 2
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
        state = self._check_state(water, state_np)
        if not 0 <= int(boat_index) < state.shape[0]:
            raise ValueError(f"boat_index {boat_index} out of range [0, {state.shape[0]})")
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
        if not np.all(np.isfinite(state[:, :7])):
            raise ValueError("state_np positions and quaternions must be finite")
        return state

    def _frame_row(self, water, state, camera, boat_index, markers, thr, time, slot_time):
        """The kernel's scene row of one frame (and its visible-boat count)."""
        nboats = state.shape[0]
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
        if thr is not None:
            poses[:, 8] = np.clip(thr[visible], -1.0, 1.0)
        if time is None:
            clock = getattr(water.ambient, "time", None)
            if clock is not None:
                time = float(np.asarray(clock).reshape(-1)[int(amb_idx[boat_index])])
        slot_time.append(time)
        _, _, slot, fdt, forig = self.foam.window(
            self.config, water, boat_index, time, state[boat_index]
        )
        header = scene_header(self.config, frame, self.width, self.height, station)
        header[K.S_FOAMORIG : K.S_FOAMORIG + 2] = forig
        header[K.S_STERNX] = self.stern_x
        header[K.S_WCAP0 : K.S_WCAP1 + 1] = self.foam.whitecap_ramp(
            water.ambient, int(amb_idx[boat_index]), self.config.whitecap_coverage
        )
        header[K.S_WORLD] = int(amb_idx[boat_index])
        header[K.S_FDT] = fdt
        header[K.S_NB] = len(visible)
        header[K.S_NWP] = len(wps)
        header[K.S_NPATH] = len(path)
        header[K.S_HASSTATION] = 0 if station is None else 1
        header[K.S_FSLOT] = slot
        # in the kernel's precision, once per frame rather than per texel
        real = self._real_np
        header[K.S_FOAMKEEP] = np.exp(-real(fdt) / real(header[K.S_FOAMDECAY]))
        return np.concatenate([header, poses.ravel(), wps.ravel(), path.ravel()]), len(visible)

    def _render_frames(self, water, state, camera, boats, markers, throttle, times):
        camera = camera if camera is not None else Camera()
        nboats = state.shape[0]
        thr = None
        if throttle is not None:
            thr = np.asarray(throttle, dtype=np.float64).reshape(-1)
            if thr.shape != (nboats,) or not np.all(np.isfinite(thr)):
                raise ValueError(f"throttle must be {nboats} finite values in [-1, 1]")
        self.foam.reserve(self.config, len(boats))
        used_times: list = []
        rows, nvis = [], []
        for b, mk, t in zip(boats, markers, times, strict=True):
            row, nv = self._frame_row(water, state, camera, b, mk, thr, t, used_times)
            rows.append(row)
            nvis.append(nv)
        scene = np.zeros((len(rows), max(len(r) for r in rows)), dtype=self._real_np)
        for k, r in enumerate(rows):
            scene[k, : len(r)] = r
        nbmax = max(nvis)
        self._buffers(len(rows), 8 + 6 * nbmax * self.num_triangles)
        img = np.empty((len(rows), self.height, self.width, 3), dtype=np.uint8)
        key = None if any(t is None for t in used_times) else tuple(used_times)
        wake_maps, wake_meta = self._wake_view(water, state, key)
        foam, tags = self.foam.arrays()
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
            float(self.config.grid_step),
            float(self._margin),
        )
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
