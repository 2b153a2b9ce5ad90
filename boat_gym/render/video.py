"""Write frames to an mp4 with OpenCV (codec mp4v) and count them back."""

from __future__ import annotations

import os
from collections.abc import Iterable

import numpy as np

__all__ = ["write_video", "video_frame_count"]


def write_video(frames: Iterable[np.ndarray], path: str | os.PathLike, fps: float = 30.0) -> str:
    """Write RGB ``uint8 (H, W, 3)`` frames (a list or any iterator; all the
    same size) to ``path`` as an mp4 (``mp4v``) at ``fps`` frames/s.

    Returns:
        the path written, as a string.

    Raises:
        ValueError: no frames, a frame of the wrong shape or dtype, or a
            frame whose size differs from the first.
        RuntimeError: OpenCV could not open the writer.
    """
    import cv2

    path = os.fspath(path)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    writer = None
    size = None
    count = 0
    try:
        for frame in frames:
            f = np.asarray(frame)
            if f.ndim != 3 or f.shape[2] != 3 or f.dtype != np.uint8:
                raise ValueError(f"frames must be uint8 (H, W, 3), got {f.dtype} {f.shape}")
            if writer is None:
                size = (f.shape[1], f.shape[0])
                writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*"mp4v"), float(fps), size)
                if not writer.isOpened():
                    raise RuntimeError(f"OpenCV could not open a mp4v writer for {path}")
            elif (f.shape[1], f.shape[0]) != size:
                raise ValueError(f"frame {count} is {f.shape[1]}x{f.shape[0]}, expected {size}")
            writer.write(np.ascontiguousarray(f[:, :, ::-1]))
            count += 1
    finally:
        if writer is not None:
            writer.release()
    if count == 0:
        raise ValueError("no frames to write")
    return path


def video_frame_count(path: str | os.PathLike) -> int:
    """Number of frames OpenCV decodes from the video at ``path`` (decodes
    them all rather than trusting the container's header)."""
    import cv2

    cap = cv2.VideoCapture(os.fspath(path))
    if not cap.isOpened():
        raise RuntimeError(f"OpenCV could not open {path}")
    n = 0
    try:
        while True:
            ok, _ = cap.read()
            if not ok:
                break
            n += 1
    finally:
        cap.release()
    return n
