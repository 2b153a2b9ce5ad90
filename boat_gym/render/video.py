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

import os
import re
import subprocess
import warnings
from collections.abc import Iterable, Iterator

import numpy as np

__all__ = ["CODECS", "write_video", "write_gif", "video_codec", "video_frame_count"]

#: ``codec`` choices of :func:`write_video` for mp4 files
CODECS = ("auto", "h264", "mp4v")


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

    Args:
        codec: for mp4 files: ``"h264"`` (imageio-ffmpeg; frame sizes are
            padded to even numbers), ``"mp4v"`` (OpenCV) or ``"auto"``
            (H.264 where imageio-ffmpeg is installed, else mp4v with a warning).

    Returns:
        the path written, as a string.

    Raises:
        ValueError: no frames, a frame of the wrong shape or dtype, a frame
            whose size differs from the first, a bad ``fps`` or ``codec``.
        RuntimeError: the encoder could not be opened (or, for ``"h264"``,
            imageio-ffmpeg is missing).
    """
    path = os.fspath(path)
    if not (isinstance(fps, (int, float)) and 0.0 < fps <= 1000.0):
        raise ValueError(f"fps must be in (0, 1000] frames/s, got {fps!r}")
    if codec not in CODECS:
        raise ValueError(f"codec must be one of {list(CODECS)}, got {codec!r}")
    if path.lower().endswith(".gif"):
        return write_gif(frames, path, fps)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    if codec != "mp4v":
        if _ffmpeg_exe() is not None:
            return _write_h264(frames, path, fps)
        if codec == "h264":
            raise RuntimeError(
                "H.264 needs imageio-ffmpeg: pip install 'boat_gym[video]' (or codec='mp4v')"
            )
        warnings.warn(
            "imageio-ffmpeg is not installed: writing mp4v (MPEG-4 Part 2), which most "
            "browsers do not play; pip install 'boat_gym[video]' for H.264",
            stacklevel=2,
        )
    return _write_mp4v(frames, path, fps)


def _write_h264(frames, path: str, fps: float) -> str:
    import imageio_ffmpeg

    writer = None
    try:
        for f in _frames(frames):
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
    frame is ``1 / fps`` rounded to whole centiseconds (at least 2).
    """
    from PIL import Image

    path = os.fspath(path)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    images = [
        Image.fromarray(f).quantize(256, method=Image.Quantize.MEDIANCUT) for f in _frames(frames)
    ]
    if not images:
        raise ValueError("no frames to write")
    delay_ms = 10 * max(2, round(100.0 / float(fps)))
    images[0].save(
        path, save_all=True, append_images=images[1:], duration=delay_ms, loop=0, optimize=False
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
