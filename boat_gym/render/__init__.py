"""Headless software renderer (Taichi kernels): water, wake and whitecap foam,
hulls, sky, task markers; chase, side, top and orbit cameras; mp4 output."""

import boat_gym._taichi  # noqa: F401  (Taichi's banner to stderr)
from boat_gym.render.camera import (
    CAMERA_MODES,
    Camera,
    CameraFrame,
    camera_frame,
    heading,
    project_points,
)
from boat_gym.render.foam import FoamStore
from boat_gym.render.mesh import default_boat_mesh
from boat_gym.render.renderer import RenderConfig, Renderer, draw_hud
from boat_gym.render.video import video_frame_count, write_video

__all__ = [
    "CAMERA_MODES",
    "Camera",
    "CameraFrame",
    "FoamStore",
    "RenderConfig",
    "Renderer",
    "camera_frame",
    "default_boat_mesh",
    "draw_hud",
    "heading",
    "project_points",
    "video_frame_count",
    "write_video",
]
