"""What evaluate.py and record.py refuse before the first step: a policy that
cannot read the env's observations or give its actions, an output that
cannot be written; a video written beside its path (an earlier one survives
a failed recording); the baselines' own input checks."""

import shutil
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # `train` without -m

from cli_helpers import require_shipped_model, usage_error  # noqa: E402

from boat_gym.baselines import DPConfig, LOSGuidance, make_baseline  # noqa: E402
from train.common import DEFAULT_MODEL_DIR, REPO_ROOT, load_policy  # noqa: E402

CALM = ["sea_state:0", "wake:false"]
FAST = {"sea_state": 0, "wake": False}


def _shipped():
    require_shipped_model()


# ------------------------------------------------------------------ evaluate.py
@pytest.mark.parametrize(
    "kwargs, match",
    [
        (["obs_type:pixels"], "the los controller reads boat_gym/Waypoint-v0's state observations"),
        (["obs_type:dict"], "leave obs_type and action_type out of --env-kwargs"),
        (["action_type:discrete"], "acts in Discrete(15)"),
    ],
)
def test_evaluate_refuses_a_baseline_the_env_cannot_serve(kwargs, match, capsys):
    from train.evaluate import main

    argv = ["--policy", "los", "--episodes", "1", "--n-envs", "1", "--env-kwargs", *CALM, *kwargs]
    assert match in usage_error(main, argv, capsys)


def test_evaluate_refuses_a_model_on_other_observations(capsys):
    _shipped()
    from train.evaluate import main

    argv = ["--model", str(DEFAULT_MODEL_DIR), "--episodes", "1", "--n-envs", "1",
            "--env-kwargs", *CALM, "obs_type:pixels"]  # fmt: skip
    err = usage_error(main, argv, capsys)
    assert "the model observes Box(-inf, inf, (19,), float32)" in err
    assert "observes Box(0, 255, (96, 96, 3), uint8)" in err


def test_evaluate_refuses_a_bare_zip_on_another_task(tmp_path, capsys):
    """A model.zip without its config.yaml carries no env id: the observation
    spaces (19 entries against PathFollow's 23) refuse it before a step."""
    _shipped()
    from train.evaluate import main

    shutil.copy(DEFAULT_MODEL_DIR / "model.zip", tmp_path / "m.zip")
    argv = ["--model", str(tmp_path / "m.zip"), "--env", "boat_gym/PathFollow-v0",
            "--episodes", "1", "--n-envs", "1", "--env-kwargs", *CALM]  # fmt: skip
    with pytest.warns(UserWarning, match="no config.yaml and no vecnormalize.pkl"):
        err = usage_error(main, argv, capsys)
    assert "observes Box(-inf, inf, (23,), float32)" in err


def test_a_model_trained_on_normalised_observations_needs_its_statistics(tmp_path):
    _shipped()
    cfg = yaml.safe_load((DEFAULT_MODEL_DIR / "config.yaml").read_text())
    assert cfg[next(iter(cfg))]["normalize"]  # the shipped policy was trained normalised
    shutil.copy(DEFAULT_MODEL_DIR / "model.zip", tmp_path / "model.zip")
    shutil.copy(DEFAULT_MODEL_DIR / "config.yaml", tmp_path / "config.yaml")
    with pytest.raises(FileNotFoundError, match="no vecnormalize.pkl is beside"):
        load_policy(tmp_path)
    shutil.copy(DEFAULT_MODEL_DIR / "vecnormalize.pkl", tmp_path / "vecnormalize.pkl")
    assert load_policy(tmp_path).vecnormalize is not None


@pytest.mark.parametrize("where", ["folder", "under_a_file"])
def test_evaluate_checks_its_output_before_the_episodes(where, tmp_path, capsys, monkeypatch):
    import train.evaluate as ev

    def never(*args, **kwargs):
        raise AssertionError("the episodes ran before --output was checked")

    monkeypatch.setattr(ev, "_run_evaluation", never)
    (tmp_path / "f").write_text("x")
    out = tmp_path if where == "folder" else tmp_path / "f" / "eval.json"
    argv = ["--policy", "los", "--episodes", "1", "--n-envs", "1", "--env-kwargs", *CALM,
            "--output", str(out)]  # fmt: skip
    err = usage_error(ev.main, argv, capsys)
    assert ("is a folder" if where == "folder" else "is a file, not a folder") in err


def test_evaluate_api_refuses_a_controller_made_for_another_task():
    from train.evaluate import evaluate

    los = make_baseline("los", "boat_gym/Waypoint-v0")
    with pytest.raises(ValueError, match="made for 'boat_gym/Waypoint-v0', not 'boat_gym/Stat"):
        evaluate(los, episodes=1, n_envs=1, env_id="boat_gym/StationKeeping-v0", env_kwargs=FAST)
    slow = make_baseline("los", "boat_gym/Waypoint-v0", dt=0.2)
    with pytest.raises(ValueError, match="made for a 0.2 s control step"):
        evaluate(slow, episodes=1, n_envs=1, env_id="boat_gym/Waypoint-v0", env_kwargs=FAST)


def test_evaluate_api_refuses_a_policy_trained_on_another_task():
    _shipped()
    from train.evaluate import evaluate

    pol = load_policy(DEFAULT_MODEL_DIR)
    with pytest.raises(ValueError, match="trained on 'boat_gym/Waypoint-v0'"):
        evaluate(pol, episodes=1, n_envs=1, env_id="boat_gym/StationKeeping-v0", env_kwargs=FAST)


def test_evaluate_json_names_the_controller_and_the_score_units():
    from train.evaluate import SCORE_UNITS, TASK_SCORES, evaluate

    assert set(SCORE_UNITS) == set(TASK_SCORES)
    res = evaluate(
        None, episodes=1, n_envs=1, env_id="boat_gym/PathFollow-v1", env_kwargs=FAST,
        policy="baseline",
    )  # fmt: skip
    assert res["controller"] == "los" and res["policy"] == "baseline"
    # the task's tuned gains (TASK_GAINS), not the controller's defaults
    assert res["policy_config"]["heading_kp"] == 6.0
    assert res["task_score_units"]["mean_cross_track_error"] == "m"
    assert set(res["task_score_units"]) == set(res["task_scores_mean"])


# ------------------------------------------------------------------ record.py
def _record(argv, capsys):
    from train.record import main

    return usage_error(main, ["--steps", "2", "--width", "64", "--height", "48", *argv], capsys)


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--policy", "los", "--env-kwargs", *CALM, "obs_type:pixels"],
         "the los controller reads boat_gym/Waypoint-v0's state observations"),
        (["--policy", "scripted", "--env", "boat_gym/Seakeeping-v0"],
         "--policy scripted steers to a Waypoint task's target"),
        (["--policy", "scripted", "--env-kwargs", *CALM, "action_type:discrete"],
         "--policy scripted steers to a Waypoint task's target"),
        (["--policy", "los", "--output", "clip.avi"], "--output must end in one of ['.mp4'"),
        (["--policy", "los", "--output", "noext"], "--output must end in one of"),
        (["--policy", "los", "--gif", "--fps", "60"], "--fps must be in [0.0015259, 50]"),
        (["--policy", "los", "--width", "100000"], "--width must be an integer in [1, 8192] px"),
    ],
)  # fmt: skip
def test_record_refuses_before_the_first_frame(argv, match, capsys):
    assert match in _record(argv, capsys)


def test_record_refuses_a_folder_as_output(tmp_path, capsys):
    assert "is a folder" in _record(["--policy", "los", "--output", str(tmp_path)], capsys)


def test_a_failed_recording_leaves_the_earlier_video(tmp_path, monkeypatch):
    import train.record as rec
    from boat_gym.render import video_frame_count

    out = tmp_path / "clip.mp4"
    kw = dict(steps=3, width=64, height=48, env_kwargs=FAST, output=out)
    rec.record("los", **kw)
    before = out.read_bytes()
    assert video_frame_count(out) == 4

    real = rec.rollout_frames

    def breaks(*args, **kwargs):
        for k, frame in enumerate(real(*args, **kwargs)):
            if k == 2:
                raise RuntimeError("the rollout broke")
            yield frame

    monkeypatch.setattr(rec, "rollout_frames", breaks)
    with pytest.raises(RuntimeError, match="the rollout broke"):
        rec.record("los", **{**kw, "steps": 10})
    assert out.read_bytes() == before  # untouched, and no partial file left beside it
    assert sorted(p.name for p in tmp_path.iterdir()) == ["clip.mp4"]


def test_record_checks_frame_sides_against_the_renderer_limit():
    from boat_gym.render.renderer import MAX_IMAGE_SIDE
    from train.record import MAX_SIDE

    assert MAX_SIDE == MAX_IMAGE_SIDE


def test_default_video_names_keep_the_version_and_the_controller():
    from train.record import default_output

    videos = REPO_ROOT / "videos"
    assert default_output(REPO_ROOT / "models" / "waypoint", "boat_gym/Waypoint-v0") == (
        videos / "waypoint.mp4"
    )
    assert default_output(REPO_ROOT / "models" / "seakeeping_v1", "boat_gym/Seakeeping-v1") == (
        videos / "seakeeping_v1.mp4"
    )
    assert default_output("dp", "boat_gym/StationKeeping-v2") == (
        videos / "stationkeeping_v2_dp.mp4"
    )
    assert default_output("scripted", "boat_gym/Waypoint-v0") == videos / "waypoint_scripted.mp4"


# ------------------------------------------------------------------ the video writer
def test_video_paths_and_frame_rates_are_checked(tmp_path):
    from boat_gym.render import write_video
    from boat_gym.render.video import write_gif

    frames = [np.zeros((8, 8, 3), np.uint8)] * 2
    with pytest.raises(ValueError, match=r"path must end in one of \['.mp4'"):
        write_video(frames, tmp_path / "a.avi")
    with pytest.raises(ValueError, match="is a folder"):
        write_video(frames, tmp_path)
    for bad in (0, -5, float("nan"), True):
        with pytest.raises(ValueError, match="fps must be in"):
            write_gif(frames, tmp_path / "a.gif", fps=bad)
    with pytest.raises(ValueError, match=r"fps must be in \[0.0015259, 50\]"):
        write_video(frames, tmp_path / "a.gif", fps=60)
    assert write_gif(frames, tmp_path / "a.gif", fps=np.float32(10)) == str(tmp_path / "a.gif")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.gif"]  # no partial files


def test_odd_frame_sizes_are_padded_to_even_in_h264(tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    import cv2

    from boat_gym.render import write_video

    # vertical stripes 8 px wide: a rescale to an even width would move them
    x = np.arange(63)
    frame = np.zeros((41, 63, 3), np.uint8)
    frame[:, (x // 8) % 2 == 1] = 255
    path = write_video([frame] * 3, tmp_path / "odd.mp4", fps=10, codec="h264")
    cap = cv2.VideoCapture(path)
    assert (cap.get(cv2.CAP_PROP_FRAME_WIDTH), cap.get(cv2.CAP_PROP_FRAME_HEIGHT)) == (64, 42)
    ok, first = cap.read()
    cap.release()
    assert ok
    # padded (the last row and column repeated), not rescaled: the stripes
    # stay where they were, to H.264's loss
    diff = np.abs(first[:41, :63].astype(float) - frame[:, :, ::-1])
    assert diff.mean() < 8.0, diff.mean()
    assert np.abs(first[:41, 63].astype(float) - frame[:, 62, ::-1]).mean() < 16.0


# ------------------------------------------------------------------ baselines
def test_baseline_refuses_non_finite_observations():
    b = make_baseline("los")
    obs = np.zeros((2, 19))
    obs[1, 4] = np.nan
    with pytest.raises(
        ValueError, match=r"obs must be finite: entries \[4\] of observation\(s\) \[1\]"
    ):
        b.act(obs)
    with pytest.raises(ValueError, match="obs must be finite"):
        b.act(np.full(19, np.inf))


def test_baseline_checks_its_arguments():
    with pytest.raises(ValueError, match=r"dt must be a control step in \(0, 10\] s, got True"):
        make_baseline("los", dt=True)
    assert make_baseline("los", dt=np.float32(0.1)).dt == pytest.approx(0.1)
    with pytest.raises(TypeError, match="config for los must be a LOSConfig or a mapping"):
        LOSGuidance(config=DPConfig())
    b = make_baseline("los")
    b.act(np.zeros((4, 19)))
    for bad in ([0.5], [7], [-1]):
        with pytest.raises(ValueError, match=r"sub-env indices in \[0, 3\]"):
            b.reset(bad)
    b.reset([1, 2])
    with pytest.raises(ValueError, match=r"episode_start must hold one flag per observation \(4\)"):
        b.act(np.zeros((4, 19)), episode_start=np.zeros(3, bool))


@pytest.mark.parametrize("script", ["evaluate", "record"])
def test_a_multi_boat_id_names_the_multi_boat_tools(script, capsys):
    import importlib

    main = importlib.import_module(f"train.{script}").main
    argv = ["--env", "boat_gym/multi/crossing", "--policy", "los"]
    err = usage_error(main, argv, capsys)
    assert "a multi-boat task (not a Gymnasium id)" in err
    assert "python -m boat_gym.multi.evaluate --model <run>" in err


def test_record_names_the_multi_boat_film_tool_for_a_multi_boat_model(capsys):
    model = REPO_ROOT / "models" / "multi_crossing"
    if not (model / "model.zip").is_file():
        pytest.skip("no shipped multi-boat model")
    from train.record import main

    err = usage_error(main, ["--model", str(model), "--steps", "2"], capsys)
    assert "benchmarks/make_multi_frames.py --model" in err


def test_pid_checks_its_gains_and_sizes_itself_on_first_use():
    from boat_gym.baselines import PID

    # before resize() the first error sizes the integral (it had returned an empty array)
    np.testing.assert_allclose(PID(2.0, 0.0, 0.0, 0.0)(np.array([0.25, -0.1]), 0.1), [0.5, -0.2])
    for args, match in (
        ((-1.0, 0.0, 0.0, 0.0), "kp must be a finite number >= 0, got -1.0"),
        ((1.0, np.nan, 0.0, 0.0), "ki must be a finite number >= 0"),
        ((1.0, 0.0, 0.0, 0.0, 1.0, -1.0), "lo and hi must be finite with lo < hi"),
    ):
        with pytest.raises(ValueError, match=match):
            PID(*args)
    p = PID(1.0, 1.0, 0.0, 1.0)
    p.resize(3)
    with pytest.raises(ValueError, match=r"sized for, \(3,\), got \(2,\)"):
        p(np.ones(2), 0.1)
