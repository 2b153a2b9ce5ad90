"""Write frames to a video browsers play, or an animated GIF, and read back
what was written.

* ``.mp4``: H.264 (``libx264``, ``yuv420p``, ``+faststart``) through
  imageio-ffmpeg, which ships its own ffmpeg binary (``pip install
  'boat_gym[video]'``); without it, OpenCV's ``mp4v`` (MPEG-4 Part 2, which
  most browsers do not play) with a warning.
* ``.gif``: an animated GIF (Pillow, adaptive palette per frame, looping),
  for READMEs. GIF delays are whole centiseconds, so the frame rate is
  rounded to one; Pillow merges identical consecutive frames (their delays add).
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import warnings
from collections.abc import Iterable, Iterator
from pathlib import Path

import numpy as np

from boat_gym.configlang import is_real

__all__ = [
    "CODECS",
    "GIF_FPS_RANGE",
    "VIDEO_SUFFIXES",
    "check_output",
    "h264_available",
    "write_video",
    "write_gif",
    "video_codec",
    "video_frame_count",
]

#: ``codec`` choices of :func:`write_video` for mp4 files
CODECS = ("auto", "h264", "mp4v")
#: file suffixes :func:`write_video` writes a video into (and ``.gif``)
VIDEO_SUFFIXES = (".mp4", ".m4v", ".mov", ".mkv")
#: the frame rates a GIF holds: its delays are whole centiseconds, 2 to 65535
GIF_FPS_RANGE = (100.0 / 65535, 50.0)


def _check_fps(
    fps, low: float = 0.0, high: float = 1000.0, closed_low: bool = False, name: str = "fps"
) -> float:
    ok = (
        is_real(fps)
        and math.isfinite(fps)
        and (fps >= low if closed_low else fps > low)
        and fps <= high
    )
    if not ok:
        lo = "[" if closed_low else "("
        raise ValueError(f"{name} must be in {lo}{low:g}, {high:g}] frames/s, got {fps!r}")
    return float(fps)


def _check_path(path, suffixes: tuple[str, ...], name: str = "path") -> str:
    """``path`` as a string: a file path (not a folder) ending in one of ``suffixes``."""
    p = Path(os.fspath(path))
    if p.is_dir():
        raise ValueError(f"{name} {str(p)!r} is a folder; give a file name ending in {suffixes[0]}")
    if p.suffix.lower() not in suffixes:
        raise ValueError(f"{name} must end in one of {list(suffixes)}, got {str(p)!r}")
    return str(p)


def check_output(path, fps, names: tuple[str, str] = ("path", "fps")) -> str:
    """The checks :func:`write_video` makes of ``path`` and ``fps`` before it
    writes a frame (a ``.gif`` path: :func:`write_gif`'s), for a caller that
    renders the frames first: ``path`` as a string, or ValueError (naming
    the arguments by ``names``)."""
    if os.fspath(path).lower().endswith(".gif"):
        _check_fps(fps, *GIF_FPS_RANGE, closed_low=True, name=names[1])
        return _check_path(path, (".gif",), names[0])
    _check_fps(fps, name=names[1])
    return _check_path(path, VIDEO_SUFFIXES, names[0])


def h264_available() -> bool:
    """Whether :func:`write_video` can write H.264 (imageio-ffmpeg installed)."""
    return _ffmpeg_exe() is not None


class _Partial:
    """A temporary file beside ``path`` that becomes ``path`` only when the
    writing succeeds: a failed or interrupted write leaves an existing
    ``path`` as it was (and no partial file)."""

    def __init__(self, path: str) -> None:
        self.path = path
        head, tail = os.path.split(os.path.abspath(path))
        stem, suffix = os.path.splitext(tail)
        os.makedirs(head, exist_ok=True)
        # the suffix kept: the encoders choose the container by it
        self.tmp = os.path.join(head, f".{stem}.partial-{os.getpid()}{suffix}")

    def __enter__(self) -> str:
        return self.tmp

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            os.replace(self.tmp, self.path)
        else:
            try:
                os.remove(self.tmp)
            except FileNotFoundError:
                pass


def _frames(frames: Iterable[np.ndarray]) -> Iterator[np.ndarray]:
    """Check every frame (uint8 (H, W, 3), all one size) while streaming."""
    size = None
    for count, frame in enumerate(frames):
        f = np.asarray(frame)
        if f.ndim != 3 or f.shape[2] != 3 or f.dtype != np.uint8:
            raise ValueError(f"frames must be uint8 (H, W, 3), got {f.dtype} {f.shape}")
        if size is None:
            size = f.shape[:2]
        elif f.shape[:2] != size:
            raise ValueError(
                f"frame {count} is {f.shape[1]}x{f.shape[0]}, expected {size[1]}x{size[0]}"
            )
        yield np.ascontiguousarray(f)


def _ffmpeg_exe() -> str | None:
    try:
        import imageio_ffmpeg
    except ImportError:
        return None
    try:
        return imageio_ffmpeg.get_ffmpeg_exe()
    except RuntimeError:
        return None


def write_video(
    frames: Iterable[np.ndarray],
    path: str | os.PathLike,
    fps: float = 30.0,
    codec: str = "auto",
) -> str:
    """Write RGB ``uint8 (H, W, 3)`` frames (a list or any iterator; all the
    same size) to ``path`` at ``fps`` frames/s: an animated GIF if ``path``
    ends in ``.gif`` (:func:`write_gif`), else an mp4.

    The file is written beside ``path`` and renamed to it when complete: a
    failed or interrupted write leaves an existing file at ``path`` as it was.

    Args:
        path: a file ending in ``.gif`` or one of :data:`VIDEO_SUFFIXES`.
        fps: frames/s, in (0, 1000] (a GIF: :data:`GIF_FPS_RANGE`).
        codec: for mp4 files: ``"h264"`` (imageio-ffmpeg; odd frame sizes
            are padded to even numbers by repeating the last row or column),
            ``"mp4v"`` (OpenCV) or ``"auto"`` (H.264 where imageio-ffmpeg is
            installed, else mp4v with a warning).

    Returns:
        the path written, as a string.

    Raises:
        ValueError: no frames, a frame of the wrong shape or dtype, a frame
            whose size differs from the first, a bad ``fps``, ``codec`` or
            ``path`` (a folder, or another suffix).
        RuntimeError: the encoder could not be opened (or, for ``"h264"``,
            imageio-ffmpeg is missing).
    """
    if codec not in CODECS:
        raise ValueError(f"codec must be one of {list(CODECS)}, got {codec!r}")
    if os.fspath(path).lower().endswith(".gif"):
        return write_gif(frames, path, fps)
    fps = _check_fps(fps)
    path = _check_path(path, VIDEO_SUFFIXES)
    if codec != "mp4v":
        if _ffmpeg_exe() is not None:
            with _Partial(path) as tmp:
                _write_h264(frames, tmp, fps)
            return path
        if codec == "h264":
            raise RuntimeError(
                "H.264 needs imageio-ffmpeg: pip install 'boat_gym[video]' (or codec='mp4v')"
            )
        warnings.warn(
            "imageio-ffmpeg is not installed: writing mp4v (MPEG-4 Part 2), which most "
            "browsers do not play; pip install 'boat_gym[video]' for H.264",
            stacklevel=2,
        )
    with _Partial(path) as tmp:
        _write_mp4v(frames, tmp, fps)
    return path


def _write_h264(frames, path: str, fps: float) -> str:
    import imageio_ffmpeg

    writer = None
    try:
        for f in _frames(frames):
            h, w = f.shape[:2]
            if h % 2 or w % 2:  # yuv420p needs even sizes: repeat the last row / column
                f = np.pad(f, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")
            if writer is None:
                writer = imageio_ffmpeg.write_frames(
                    path,
                    (f.shape[1], f.shape[0]),
                    fps=float(fps),
                    codec="libx264",
                    pix_fmt_out="yuv420p",
                    quality=6,  # crf 20
                    macro_block_size=2,  # yuv420p needs even sizes
                    output_params=["-movflags", "+faststart"],
                )
                writer.send(None)  # start the generator
            writer.send(f)
    finally:
        if writer is not None:
            writer.close()
    if writer is None:
        raise ValueError("no frames to write")
    return path


def _write_mp4v(frames, path: str, fps: float) -> str:
    import cv2

    writer = None
    try:
        for f in _frames(frames):
            if writer is None:
                size = (f.shape[1], f.shape[0])
                writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*"mp4v"), float(fps), size)
                if not writer.isOpened():
                    raise RuntimeError(f"OpenCV could not open a mp4v writer for {path}")
            writer.write(np.ascontiguousarray(f[:, :, ::-1]))
    finally:
        if writer is not None:
            writer.release()
    if writer is None:
        raise ValueError("no frames to write")
    return path


def write_gif(frames: Iterable[np.ndarray], path: str | os.PathLike, fps: float = 10.0) -> str:
    """Write RGB ``uint8 (H, W, 3)`` frames to an animated, looping GIF.

    Each frame is reduced to a 256-colour adaptive palette as it arrives
    (one byte per pixel is kept until the file is written). The delay per
    frame is ``1 / fps`` rounded to whole centiseconds: ``fps`` in
    :data:`GIF_FPS_RANGE` (0.0015-50 frames/s). Written beside ``path`` and
    renamed to it when complete, as :func:`write_video`.
    """
    from PIL import Image

    fps = _check_fps(fps, *GIF_FPS_RANGE, closed_low=True)
    path = _check_path(path, (".gif",))
    images = [
        Image.fromarray(f).quantize(256, method=Image.Quantize.MEDIANCUT) for f in _frames(frames)
    ]
    if not images:
        raise ValueError("no frames to write")
    delay_ms = 10 * min(65535, max(2, round(100.0 / fps)))
    with _Partial(path) as tmp:
        images[0].save(
            tmp, save_all=True, append_images=images[1:], duration=delay_ms, loop=0, optimize=False
        )
    return path


def video_codec(path: str | os.PathLike) -> str:
    """The codec name of the first video stream of ``path`` (``"h264"``,
    ``"mpeg4"``, ``"gif"``, ...), as imageio-ffmpeg's ffmpeg reports it.

    Raises:
        RuntimeError: imageio-ffmpeg is missing or ffmpeg finds no video stream.
    """
    exe = _ffmpeg_exe()
    if exe is None:
        raise RuntimeError("video_codec needs imageio-ffmpeg: pip install 'boat_gym[video]'")
    proc = subprocess.run(
        [exe, "-hide_banner", "-i", os.fspath(path)],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )  # no output file: ffmpeg prints the streams and exits non-zero
    m = re.search(r"Stream #\S+.*?: Video: (\w+)", proc.stderr)
    if m is None:
        raise RuntimeError(f"ffmpeg found no video stream in {path}: {proc.stderr.strip()[-300:]}")
    return m.group(1)


def video_frame_count(path: str | os.PathLike) -> int:
    """Number of frames in the video or GIF at ``path``: a GIF's frames as
    Pillow reads them; a video's by decoding them all with OpenCV (rather
    than trusting the container's header)."""
    path = os.fspath(path)
    if path.lower().endswith(".gif"):
        from PIL import Image

        with Image.open(path) as im:
            return int(getattr(im, "n_frames", 1))
    import cv2

    cap = cv2.VideoCapture(path)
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
