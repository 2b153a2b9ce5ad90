"""Videos: H.264 mp4 (probed with imageio-ffmpeg's ffmpeg), the mp4v
fallback, animated GIFs, and train/record.py's --gif."""

import sys
from pathlib import Path

import numpy as np
import pytest

from boat_gym.render import video
from boat_gym.render.video import video_codec, video_frame_count, write_video

imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))


def frames(n, w=64, h=48):
    """n distinct frames (a bar that moves)."""
    out = []
    for i in range(n):
        f = np.full((h, w, 3), 40, np.uint8)
        f[:, 4 * i : 4 * i + 4] = (250, 200, 30)
        out.append(f)
    return out


def test_mp4_is_h264_with_every_frame(tmp_path):
    path = write_video(iter(frames(9)), tmp_path / "a.mp4", fps=10)
    assert video_codec(path) == "h264"
    assert imageio_ffmpeg.count_frames_and_secs(path) == (9, pytest.approx(0.9, abs=0.01))
    assert video_frame_count(path) == 9


def test_odd_sizes_are_padded_for_h264(tmp_path):
    path = write_video(frames(3, w=63, h=47), tmp_path / "odd.mp4", fps=10)
    reader = imageio_ffmpeg.read_frames(path)
    meta = next(reader)
    assert meta["codec"] == "h264" and tuple(meta["size"]) == (64, 48)
    reader.close()


def test_mp4v_fallback_without_imageio_ffmpeg(tmp_path, monkeypatch):
    with monkeypatch.context() as m:
        m.setattr(video, "_ffmpeg_exe", lambda: None)
        with pytest.warns(UserWarning, match="imageio-ffmpeg is not installed"):
            path = write_video(frames(5), tmp_path / "b.mp4", fps=10)
        with pytest.raises(RuntimeError, match="imageio-ffmpeg"):
            write_video(frames(2), tmp_path / "c.mp4", codec="h264")
    assert video_codec(path) == "mpeg4" and video_frame_count(path) == 5
    path = write_video(frames(4), tmp_path / "d.mp4", codec="mp4v")
    assert video_codec(path) == "mpeg4" and video_frame_count(path) == 4


def test_gif_has_every_frame_and_the_delay(tmp_path):
    from PIL import Image

    path = write_video(frames(6), tmp_path / "e.gif", fps=10)
    assert video_frame_count(path) == 6 and video_codec(path) == "gif"
    with Image.open(path) as im:
        assert im.info["duration"] == 100 and im.info["loop"] == 0


@pytest.mark.parametrize(
    "kwargs, match",
    [(dict(fps=0), "fps"), (dict(codec="vp9"), "codec"), (dict(frames=[]), "no frames")],
)
def test_bad_arguments(tmp_path, kwargs, match):
    fr = kwargs.pop("frames", frames(2))
    with pytest.raises(ValueError, match=match):
        write_video(fr, tmp_path / "f.mp4", **kwargs)
    bad = [np.zeros((8, 8, 3), np.uint8), np.zeros((8, 9, 3), np.uint8)]
    with pytest.raises(ValueError, match="frame 1 is 9x8"):
        write_video(bad, tmp_path / "g.gif")


def test_record_gif_and_h264(tmp_path):
    from train.record import main

    kw = ["sea_state:0", "wake:false"]
    common = ["--policy", "los", "--steps", "3", "--width", "64", "--height", "48"]
    path, n = main([*common, "--gif", "--output", str(tmp_path / "r.mp4"), "--env-kwargs", *kw])
    assert path.endswith("r.gif") and n == 4 and video_frame_count(path) == 4
    path, n = main([*common, "--output", str(tmp_path / "r.mp4"), "--env-kwargs", *kw])
    assert video_codec(path) == "h264" and video_frame_count(path) == n == 4


def test_record_takes_every_camera_mode(tmp_path):
    """--camera takes each of the renderer's modes (side and orbit too), and
    each gives its own view of the same first frame."""
    import imageio.v3 as iio

    from boat_gym.config import CAMERA_MODES
    from train.record import main

    kw = ["sea_state:0", "wake:false"]
    common = ["--policy", "los", "--steps", "1", "--width", "64", "--height", "48", "--gif"]
    first = {}
    for mode in CAMERA_MODES:
        path, n = main([*common, "--camera", mode, "--output", str(tmp_path / f"{mode}.gif"),
                        "--env-kwargs", *kw])  # fmt: skip
        assert n == 2
        first[mode] = iio.imread(path, index=0)
    assert set(CAMERA_MODES) == {"chase", "top", "side", "orbit"}
    for a in CAMERA_MODES:
        for b in CAMERA_MODES:
            if a < b and b != "orbit":  # orbit starts where the chase camera is
                assert not np.array_equal(first[a], first[b]), (a, b)
