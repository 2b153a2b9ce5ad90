"""The training scripts' command lines: what they refuse (usage errors, exit
status 2, before anything runs or is written), resuming a run into its own
folder, --quick's refusal of a full run's folder and where videos go."""

import csv
import json
import shutil
import sys
import textwrap
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # `train` without -m

from train.common import DEFAULT_MODEL_DIR, REPO_ROOT  # noqa: E402

SHORT = 10  # control steps per training episode: several end in a tiny run
TINY = f"""
boat_gym/Waypoint-v0:
  n_envs: 2
  n_timesteps: 128
  policy_kwargs: "dict(net_arch=[8])"
  normalize: true
  n_steps: 64
  batch_size: 64
  n_epochs: 1
  env_kwargs: {{sea_state: 0, wake: false, max_episode_steps: {SHORT}}}
"""
BASELINE = ["--policy", "baseline", "--episodes", "1"]


def write(tmp_path, text, name="cfg.yaml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def usage_error(main, argv, capsys) -> str:
    """``main(argv)``'s usage error: exit status 2, no traceback; its stderr."""
    with pytest.raises(SystemExit) as exc:
        main(argv)
    err = capsys.readouterr().err
    assert exc.value.code == 2, err
    assert "usage:" in err and "error:" in err and "Traceback" not in err
    return err


def _shipped():
    if not (DEFAULT_MODEL_DIR / "model.zip").is_file():
        pytest.skip("no shipped model under models/waypoint")


# ------------------------------------------------------------------ evaluate.py
@pytest.mark.parametrize(
    "argv, match",
    [
        (["--episodes", "0"], "--episodes must be an integer >= 1, got 0"),
        (["--n-envs", "0"], "--n-envs must be an integer >= 1, got 0"),
        (["--n-envs", "-2"], "--n-envs must be an integer >= 1, got -2"),
        (["--model", "/nonexistent"], "--model /nonexistent: no model at"),
        (["--policy", "baseline", "--env", "boat_gym/Nope-v0"], "--env: 'boat_gym/Nope-v0'"),
        ([*BASELINE, "--env-kwargs", "a:b:c"], "unknown env key(s) ['a']"),
        ([*BASELINE, "--env-kwargs", "nosuchkey:1"], "unknown env key(s) ['nosuchkey']"),
        ([*BASELINE, "--env-kwargs", "sea_state:abc"], "sea_state must be an integer in [0, 6]"),
        ([*BASELINE, "--env-kwargs", "sea_state"], "--env-kwargs: expected key:value"),
        (["--policy", "los", "--stochastic"], "--stochastic samples a trained model's actions"),
    ],
)
def test_evaluate_refuses_bad_arguments(argv, match, capsys):
    from train.evaluate import main

    assert match in usage_error(main, argv, capsys)


def test_evaluate_refuses_a_model_of_another_env(capsys):
    from train.evaluate import main

    _shipped()
    err = usage_error(main, ["--env", "boat_gym/Seakeeping-v0", "--episodes", "1"], capsys)
    assert "trained on 'boat_gym/Waypoint-v0'" in err and "'boat_gym/Seakeeping-v0'" in err


def test_evaluate_library_refuses_a_stochastic_baseline_and_no_boats():
    from boat_gym.baselines import make_baseline
    from train.evaluate import evaluate

    with pytest.raises(ValueError, match="baseline controller 'los' is deterministic"):
        evaluate(policy="los", episodes=1, deterministic=False)
    with pytest.raises(ValueError, match="baseline controller 'los' is deterministic"):
        evaluate(make_baseline("los", "boat_gym/Waypoint-v0"), episodes=1, deterministic=False)
    with pytest.raises(ValueError, match="n_envs must be an integer >= 1, got 0"):
        evaluate(policy="los", episodes=1, n_envs=0)


def test_evaluate_keeps_the_traceback_of_an_error_during_the_episodes(monkeypatch):
    """Only the set-up's errors are usage errors: one raised while the
    episodes run is a bug and keeps its type (and traceback)."""
    import train.evaluate as ev

    def broken(setup, trace):
        setup["venv"].close()
        raise ValueError("broken during the episodes")

    monkeypatch.setattr(ev, "_run_evaluation", broken)
    with pytest.raises(ValueError, match="broken during the episodes") as exc:
        ev.main([*BASELINE, "--env-kwargs", "sea_state:0", "wake:false"])
    assert not isinstance(exc.value, SystemExit)


# ------------------------------------------------------------------ ppo.py
@pytest.mark.parametrize(
    "argv, match",
    [
        (["--hyperparams", "foo"], "--hyperparams: expected key:value, got 'foo'"),
        (["--hyperparams", "policy:Foo"], "policy must be MlpPolicy, CnnPolicy or"),
        (["--n-timesteps", "0"], "--n-timesteps must be a number >= 1, got 0"),
        (["--seed", "-1"], "--seed must be an integer in [0, 2147483647], got -1"),
        (["--save-freq", "0"], "--save-freq must be an integer >= 1, got 0"),
        (["--save-freq", "-5"], "--save-freq must be an integer >= 1, got -5"),
        (["--log-interval", "0"], "--log-interval must be an integer >= 1, got 0"),
        (["--eval-seed", "-1"], "--eval-seed must be an integer in [0, "),
        (["--env-kwargs", "nosuchkey:1"], "unknown env key(s) ['nosuchkey']"),
        (["--env-kwargs", "sea_state:abc"], "sea_state must be an integer in [0, 6]"),
        (["--resume", "/nonexistent.zip"], "--resume /nonexistent.zip: no model at"),
    ],
)
def test_ppo_refuses_bad_arguments_before_writing_anything(argv, match, tmp_path, capsys):
    from train.ppo import main

    out = tmp_path / "run"
    cfg = write(tmp_path, TINY)
    err = usage_error(main, ["--config", str(cfg), "--output", str(out), *argv], capsys)
    assert match in err
    assert not out.exists()


def test_ppo_refuses_a_missing_config(tmp_path, capsys):
    from train.ppo import main

    err = usage_error(main, ["--config", str(tmp_path / "missing.yaml")], capsys)
    assert "missing.yaml" in err and "does not exist" in err


def test_ppo_refuses_to_resume_a_checkpoint_of_another_env(tmp_path, capsys):
    """The checkpoint's config.yaml (in its run folder, above checkpoints/)
    names another env: refused before the (pickled) checkpoint is opened."""
    from train.ppo import main

    run = tmp_path / "sea"
    (run / "checkpoints").mkdir(parents=True)
    (run / "checkpoints" / "ppo_64_steps.zip").write_bytes(b"not a zip")
    shutil.copy(REPO_ROOT / "configs" / "ppo" / "seakeeping.yaml", run / "config.yaml")
    out = tmp_path / "out"
    err = usage_error(main, ["--config", str(write(tmp_path, TINY)), "--output", str(out),
                             "--resume", str(run / "checkpoints" / "ppo_64_steps.zip")],
                      capsys)  # fmt: skip
    assert "trained on 'boat_gym/Seakeeping-v0'" in err and "'boat_gym/Waypoint-v0'" in err
    assert not out.exists()


def _curve(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def test_resuming_into_the_run_folder_keeps_the_earlier_learning_curve(tmp_path):
    """A checkpoint resumed into its own run folder: the curve keeps the rows
    up to the checkpoint's steps and appends the resumed run's."""
    from train.ppo import main

    run = tmp_path / "run"
    common = ["--no-progress-bar", "-v", "0", "--eval-episodes", "0", "--no-plots"]
    main(["--config", str(write(tmp_path, TINY)), "--output", str(run), "--save-freq", "64",
          *common])  # fmt: skip
    first = _curve(run / "learning_curve.csv")
    checkpoint = run / "checkpoints" / "ppo_64_steps.zip"
    assert checkpoint.is_file()
    kept = [r for r in first if int(r["timesteps"]) <= 64]
    assert kept and len(kept) < len(first)  # rows both before and after the checkpoint
    main(["--resume", str(checkpoint), "--n-timesteps", "192", "--output", str(run),
          "--save-freq", "1000", *common])  # fmt: skip
    stats = json.loads((run / "train_stats.json").read_text())
    curve = _curve(run / "learning_curve.csv")
    assert curve[: len(kept)] == kept
    new = curve[len(kept) :]
    assert len(new) == stats["episodes_this_run"] > 0
    assert all(64 < int(r["timesteps"]) <= stats["num_timesteps"] for r in new)


def test_quick_refuses_any_trace_of_a_full_run(tmp_path, capsys):
    """A --quick run refuses an --output whose train_stats.json says quick:
    false, or that holds a full run's config.yaml or checkpoints (a run that
    has not finished); it takes a quick run's folder."""
    from train.ppo import QUICK_MARK, _refuse_full_run, main

    cfg = write(tmp_path, TINY)
    full_header = "# boat_gym PPO run\n# command: python train/ppo.py --config c.yaml\n"
    quick_header = f"# boat_gym PPO run\n# command: train.ppo.train()\n# {QUICK_MARK}\n"
    body = cfg.read_text()

    def folder(name, **files):
        d = tmp_path / name
        d.mkdir()
        for rel, text in files.items():
            p = d / rel.replace("__", "/")
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(text)
        return d

    refused = [
        folder("stats", **{"train_stats.json": json.dumps({"quick": False})}),
        folder("config", **{"config.yaml": full_header + body}),
        folder("checkpoints", **{"checkpoints__ppo_64_steps.zip": "x"}),
        folder(
            "mixed",
            **{"train_stats.json": json.dumps({"quick": True}), "config.yaml": full_header + body},
        ),  # fmt: skip
    ]
    for d in refused:
        with pytest.raises(ValueError, match="holds a full run"):
            _refuse_full_run(d)
    err = usage_error(main, ["--config", str(cfg), "--quick", "--output", str(refused[1])], capsys)
    assert "holds a full run" in err and "config.yaml" in err
    assert (refused[1] / "config.yaml").read_text() == full_header + body
    # a quick run's folder, and one of a quick run from the command line
    _refuse_full_run(folder("quick", **{"config.yaml": quick_header + body,
                                        "checkpoints__ppo_64_steps.zip": "x",
                                        "train_stats.json": json.dumps({"quick": True}),
                                        "model.zip": "x"}))  # fmt: skip
    cli = "# command: python train/ppo.py --config c.yaml --quick\n"
    _refuse_full_run(folder("quick_cli", **{"config.yaml": cli + body}))
    _refuse_full_run(tmp_path / "nothing")


# ------------------------------------------------------------------ record.py
@pytest.mark.parametrize(
    "argv, match",
    [
        (["--env-kwargs", "foo"], "--env-kwargs: expected key:value, got 'foo'"),
        (["--fps", "-5"], "--fps must be in (0, 1000] frames/s, got -5"),
        (["--fps", "0"], "--fps must be in (0, 1000] frames/s, got 0"),
        (["--steps", "0"], "--steps must be an integer >= 1, got 0"),
        (["--steps", "-3"], "--steps must be an integer >= 1, got -3"),
        (["--model", "/nonexistent"], "--model /nonexistent: no model at"),
        (["--policy", "random", "--env", "boat_gym/Nope-v0"], "--env: 'boat_gym/Nope-v0'"),
    ],
)
def test_record_refuses_bad_arguments(argv, match, tmp_path, capsys):
    from train.record import main

    out = tmp_path / "v.mp4"
    assert match in usage_error(main, [*argv, "--output", str(out)], capsys)
    assert not out.exists()


def test_record_library_refuses_no_steps_and_no_frame_rate(tmp_path):
    from train.record import record

    for kwargs, match in ((dict(steps=0), "steps must be"), (dict(fps=0), "fps must be")):
        with pytest.raises(ValueError, match=match):
            record("scripted", tmp_path / "v.mp4", **kwargs)
    assert not (tmp_path / "v.mp4").exists()


def test_record_never_writes_into_a_shipped_model_folder_by_default(tmp_path):
    from train.record import default_output

    videos = REPO_ROOT / "videos"
    shipped = REPO_ROOT / "models" / "seakeeping_v1"
    assert default_output(shipped, "boat_gym/Seakeeping-v1") == videos / "seakeeping.mp4"
    assert default_output(DEFAULT_MODEL_DIR, "boat_gym/Waypoint-v0") == videos / "waypoint.mp4"
    assert default_output("scripted", "boat_gym/Waypoint-v0") == videos / "waypoint.mp4"
    (tmp_path / "run").mkdir()
    assert (
        default_output(tmp_path / "run", "boat_gym/Waypoint-v0") == tmp_path / "run" / "video.mp4"
    )
    zip_path = tmp_path / "run" / "model.zip"
    assert default_output(zip_path, "boat_gym/Waypoint-v0") == videos / "waypoint.mp4"


# ------------------------------------------------------------------ tune_baselines.py
@pytest.mark.parametrize(
    "argv, match",
    [
        (["--policy", "foo"], "argument --policy: invalid choice: 'foo'"),
        (["--policy", "los", "--grid", "heading_kp=abc"], "--grid heading_kp: expected numbers"),
        (["--policy", "los", "--grid", "heading_kp"], "--grid: expected KEY=V1,V2"),
        (["--policy", "los", "--set", "heading_kp=1,2"], "--set heading_kp: expected one number"),
        (["--policy", "los", "--grid", "nosuch=1"], "unknown LOSConfig key(s) ['nosuch']"),
        (["--policy", "los", "--episodes", "0"], "--episodes must be an integer >= 1, got 0"),
    ],
)
def test_tune_baselines_refuses_bad_arguments(argv, match, capsys):
    from train.tune_baselines import main

    assert match in usage_error(main, argv, capsys)


# ------------------------------------------------------------------ report.py
def test_report_names_a_missing_folder_and_one_with_nothing_to_draw(tmp_path, capsys):
    from train.report import main

    err = usage_error(main, [str(tmp_path / "nonexistent")], capsys)
    assert f"run folder {tmp_path / 'nonexistent'} does not exist" in err
    (tmp_path / "empty").mkdir()
    err = usage_error(main, [str(tmp_path / "empty")], capsys)
    assert f"{tmp_path / 'empty'} holds nothing to draw" in err
    assert "learning_curve.csv" in err and "trajectories.json" in err


def test_usage_errors_are_also_value_errors():
    """Callers of main() that caught the ValueError a refusal was still can."""
    from train.common import UsageError

    err = UsageError("--x must be >= 1")
    assert isinstance(err, ValueError) and isinstance(err, SystemExit)
    assert err.code == 2 and str(err) == "--x must be >= 1"
