"""Cameras for the software renderer: a chase camera behind a boat, a side
camera beside it, a top-down camera, a free orbit camera for play, and the
pinhole projection the renderer's kernels use.

Frames and units: world x east, y north, z up (m); angles in radians except
the field of view (degrees, vertical). The camera frame is right-handed in the
sense ``right = forward x up_world`` (screen x grows along ``right``, screen y
grows *down*, i.e. along ``-up``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from boat_gym.config import CAMERA_MODES
from boat_gym.configlang import is_real

__all__ = [
    "CAMERA_MODES",
    "Camera",
    "CameraFrame",
    "camera_frame",
    "camera_frames",
    "heading",
    "project_points",
]


@dataclass
class Camera:
    """Where the renderer looks from (a plain, mutable dataclass so that an
    interactive viewer can orbit it; :func:`camera_frame` validates it).

    Attributes:
        mode: ``"chase"`` (orbit the boat at ``distance``, ``yaw``, ``pitch``),
            ``"side"`` (the chase camera turned a quarter to the boat's port
            side, ``yaw`` added), ``"top"`` (look straight down from
            ``distance`` above the boat) or ``"orbit"`` (a free camera: world
            fixed ``yaw`` and ``pitch`` around ``center``, or around the boat
            when ``center`` is None; the play mode's mouse moves it).
        yaw: rad. Chase: azimuth of the eye around the boat; 0 puts the eye
            behind the boat (``relative=True``) or west of it, looking east
            (``relative=False``); positive turns the eye counter-clockwise
            seen from above. Side: the same, from the boat's port beam (or
            north of it when ``relative=False``). Orbit: the same, always
            world-fixed (``relative`` is ignored): 0 = west of the target,
            looking east. Top: rotation of the image about the vertical
            (0 = boat heading, or world north when ``relative=False``, points
            up in the image).
        pitch: rad, elevation of the eye above the horizontal plane through
            the target (chase, side, orbit; top ignores it and looks
            straight down); positive = looking down on the boat.
        distance: m, eye to target (chase, side, orbit) or height above the
            target (top); ``frame_all`` may move the eye farther. The
            renderer does not keep the eye out of the hull: the envs'
            ``camera_distance`` is at least 4 m for that (the default hull's
            bounding radius is 2.88 m), and at least a bigger hull's reach
            plus the look-at height and the near plane.
        fov: deg, vertical field of view (the horizontal one follows from the
            image aspect ratio).
        relative: True: ``yaw`` is measured from the boat's heading (the
            camera turns with the boat); False: world-fixed.
        target_height: m, the look-at point is this far above the boat's
            centre of mass.
        near: m, near clipping distance (hull triangles nearer are dropped).
        center: ``(x, y, z)`` world m, the orbit camera's look-at point
            (None: the boat's centre of mass plus ``target_height``).
        frame_all: True: look at the centre of all the boats drawn and move
            back (``distance`` at least) until all of them are in view.
    """

    mode: str = "chase"
    yaw: float = 0.0
    pitch: float = 0.3
    distance: float = 12.0
    fov: float = 60.0
    relative: bool = True
    target_height: float = 0.5
    near: float = 0.05
    center: tuple[float, float, float] | None = None
    frame_all: bool = False

    def validate(self) -> None:
        """Raise ValueError on an unknown mode or out-of-range values."""
        if self.mode not in CAMERA_MODES:
            raise ValueError(f"Camera.mode must be one of {CAMERA_MODES}, got {self.mode!r}")
        for name in ("fov", "distance", "near", "yaw", "pitch", "target_height"):
            v = getattr(self, name)
            if not is_real(v):
                raise ValueError(f"Camera.{name} must be a number, got {v!r}")
        for name in ("relative", "frame_all"):
            v = getattr(self, name)
            if not isinstance(v, (bool, np.bool_)):
                raise ValueError(f"Camera.{name} must be True or False, got {v!r}")
        if not (-math.pi / 2 <= float(self.pitch) <= math.pi / 2):
            raise ValueError(
                f"Camera.pitch must be in [-pi/2, pi/2] rad (eye below / above the target), "
                f"got {self.pitch}"
            )
        if not (0.0 < float(self.fov) < 179.0):
            raise ValueError(f"Camera.fov must be in (0, 179) deg, got {self.fov}")
        if not (float(self.distance) > 0.0):
            raise ValueError(f"Camera.distance must be > 0 m, got {self.distance}")
        if not (float(self.near) > 0.0):
            raise ValueError(f"Camera.near must be > 0 m, got {self.near}")
        for name in ("yaw", "pitch", "target_height"):
            if not math.isfinite(float(getattr(self, name))):
                raise ValueError(f"Camera.{name} must be finite")
        if self.center is not None:
            c = np.asarray(self.center, dtype=np.float64)
            if c.shape != (3,) or not np.all(np.isfinite(c)):
                raise ValueError(
                    f"Camera.center must be a finite (x, y, z) in m, got {self.center}"
                )


@dataclass(frozen=True)
class CameraFrame:
    """A camera's pose in the world: ``eye`` (m) and the unit vectors
    ``forward``, ``right``, ``up`` (world frame), with the vertical field of
    view ``fov`` (deg) and ``near`` (m)."""

    eye: np.ndarray
    forward: np.ndarray
    right: np.ndarray
    up: np.ndarray
    fov: float
    near: float


def heading(state_row) -> float:
    """Heading of a boat (rad in (-pi, pi], counter-clockwise from world x /
    east seen from above: north pi/2; not a compass bearing) from its state
    row ``[px, py, pz, qw, qx, qy, qz, ...]``: the azimuth of the body x axis
    (the bow). The envs' HUD shows this angle in degrees, in [0, 360)
    (:func:`boat_gym.render.draw_hud`)."""
    _, _, _, w, x, y, z = (float(v) for v in np.asarray(state_row)[:7])
    return math.atan2(2.0 * (x * y + w * z), 1.0 - 2.0 * (y * y + z * z))


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b of two 3-vectors (np.cross's arithmetic, without its overhead)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def _basis(forward: np.ndarray, up_hint: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    right = _cross(forward, up_hint)
    n = np.linalg.norm(right)
    if n < 1e-9:  # looking straight along up_hint: pick any perpendicular
        right = _cross(forward, np.array([1.0, 0.0, 0.0]))
        n = np.linalg.norm(right)
    right = right / n
    up = _cross(right, forward)
    return right, up / np.linalg.norm(up)


def camera_frame(camera: Camera, state_row, group=None) -> CameraFrame:
    """Eye position and orientation of ``camera`` for the boat whose state row
    (``(13,)``, the layout of ``docs/CONTRACTS.md``) is ``state_row``;
    ``group`` ``(K, 13)``: the states of all the boats drawn (used by
    ``frame_all``)."""
    camera.validate()
    s = np.asarray(state_row, dtype=np.float64)
    lift = np.array([0.0, 0.0, float(camera.target_height)])
    target = s[:3] + lift
    distance = float(camera.distance)
    if camera.frame_all and group is not None and len(group) > 1:
        pos = np.asarray(group, dtype=np.float64)[:, :3]
        target = pos.mean(axis=0) + lift
        radius = float(np.linalg.norm(pos[:, :2] - target[:2], axis=1).max()) + 4.0
        distance = max(distance, radius / math.tan(math.radians(camera.fov) / 2.0) * 1.15)
    if camera.mode == "orbit" and camera.center is not None:
        target = np.asarray(camera.center, dtype=np.float64)
    psi = heading(s) if camera.relative and camera.mode != "orbit" else 0.0
    if camera.mode in ("chase", "side", "orbit"):
        az = float(camera.yaw) + psi - (math.pi / 2.0 if camera.mode == "side" else 0.0)
        pitch = float(camera.pitch)
        cp = math.cos(pitch)
        offset = np.array([-math.cos(az) * cp, -math.sin(az) * cp, math.sin(pitch)])
        eye = target + distance * offset
        forward = -offset
        right, up = _basis(forward, np.array([0.0, 0.0, 1.0]))
    else:
        eye = target + np.array([0.0, 0.0, distance])
        forward = np.array([0.0, 0.0, -1.0])
        # image-up direction: heading (relative) or north (world), turned by yaw
        a = float(camera.yaw) + (psi if camera.relative else math.pi / 2.0)
        up = np.array([math.cos(a), math.sin(a), 0.0])
        right = _cross(forward, up)
    return CameraFrame(
        eye=eye, forward=forward, right=right, up=up, fov=float(camera.fov), near=float(camera.near)
    )


def camera_frames(camera: Camera, rows, groups=None) -> dict:
    """:func:`camera_frame` of many boats at once (numpy over the frames).

    Args:
        camera: the :class:`Camera` (one for every frame).
        rows: ``(N, 13)`` the followed boats' state rows.
        groups: optional list of N ``(K, 13)`` arrays, the boats drawn in
            each frame (used by ``frame_all``).

    Returns:
        ``{"eye", "forward", "right", "up": (N, 3)}`` (m, unit vectors), the
        same poses as :func:`camera_frame` row by row.
    """
    camera.validate()
    s = np.asarray(rows, dtype=np.float64).reshape(-1, 13)
    n = len(s)
    target = s[:, :3] + np.array([0.0, 0.0, float(camera.target_height)])
    distance = np.full(n, float(camera.distance))
    if camera.frame_all and groups is not None:
        for k, g in enumerate(groups):
            if g is not None and len(g) > 1:
                pos = np.asarray(g, dtype=np.float64)[:, :3]
                target[k] = pos.mean(axis=0) + [0.0, 0.0, float(camera.target_height)]
                radius = float(np.linalg.norm(pos[:, :2] - target[k, :2], axis=1).max()) + 4.0
                distance[k] = max(
                    distance[k], radius / math.tan(math.radians(camera.fov) / 2.0) * 1.15
                )
    if camera.mode == "orbit" and camera.center is not None:
        target[:] = np.asarray(camera.center, dtype=np.float64)
    if camera.relative and camera.mode != "orbit":
        w, x, y, z = s[:, 3], s[:, 4], s[:, 5], s[:, 6]
        psi = np.arctan2(2.0 * (x * y + w * z), 1.0 - 2.0 * (y * y + z * z))
    else:
        psi = np.zeros(n)
    if camera.mode in ("chase", "side", "orbit"):
        az = float(camera.yaw) + psi - (math.pi / 2.0 if camera.mode == "side" else 0.0)
        pitch = float(camera.pitch)
        cp = math.cos(pitch)
        offset = np.stack([-np.cos(az) * cp, -np.sin(az) * cp, np.full(n, math.sin(pitch))], 1)
        eye = target + distance[:, None] * offset
        forward = -offset
        right = np.stack([forward[:, 1], -forward[:, 0], np.zeros(n)], 1)  # forward x z
        rn = np.linalg.norm(right, axis=1)
        flat = rn < 1e-9  # looking straight up or down: forward x (1, 0, 0)
        if np.any(flat):
            right[flat] = np.stack([np.zeros(flat.sum()), forward[flat, 2], -forward[flat, 1]], 1)
            rn[flat] = np.linalg.norm(right[flat], axis=1)
        right /= rn[:, None]
        up = np.cross(right, forward)
        up /= np.linalg.norm(up, axis=1, keepdims=True)
    else:
        eye = target + np.array([0.0, 0.0, 1.0]) * distance[:, None]
        forward = np.tile([0.0, 0.0, -1.0], (n, 1))
        a = float(camera.yaw) + (psi if camera.relative else np.full(n, math.pi / 2.0))
        up = np.stack([np.cos(a), np.sin(a), np.zeros(n)], 1)
        right = np.cross(forward, up)
    return {"eye": eye, "forward": forward, "right": right, "up": up}


def project_points(frame: CameraFrame, width: int, height: int, points) -> tuple:
    """Project world points ``(K, 3)`` (m) to pixel coordinates.

    Returns ``(uv, depth)``: ``uv`` ``(K, 2)`` float pixel coordinates
    (column, row; pixel (i, j) covers ``[i, i+1) x [j, j+1)``, so its centre is
    ``(i + 0.5, j + 0.5)``) and ``depth`` ``(K,)``, the distance along
    ``forward`` (m; points with depth <= near are behind the camera and their
    ``uv`` is meaningless). The same projection as the renderer's kernels.
    """
    p = np.asarray(points, dtype=np.float64).reshape(-1, 3) - frame.eye
    xc = p @ frame.right
    yc = p @ frame.up
    zc = p @ frame.forward
    tany = math.tan(math.radians(frame.fov) / 2.0)
    tanx = tany * width / height
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (xc / zc / tanx + 1.0) * 0.5 * width
        v = (1.0 - yc / zc / tany) * 0.5 * height
    return np.stack([u, v], axis=1), zc
