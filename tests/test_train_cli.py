"""The training scripts' command lines: what they refuse (usage errors, exit
status 2, before anything runs or is written), resuming a run into its own
folder, --quick's refusal of a full run's folder and where videos go."""

import csv
import json
import shutil
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # `train` without -m

from cli_helpers import require_shipped_model, usage_error  # noqa: E402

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


def _shipped():
    require_shipped_model()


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
    assert default_output(shipped, "boat_gym/Seakeeping-v1") == videos / "seakeeping_v1.mp4"
    assert default_output(DEFAULT_MODEL_DIR, "boat_gym/Waypoint-v0") == videos / "waypoint.mp4"
    assert default_output("scripted", "boat_gym/Waypoint-v0") == videos / "waypoint_scripted.mp4"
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


# ------------------------------------------------------------------ policy_behaviour.py
CALM = ["sea_state:0", "wake:false"]


def _behaviour_main():
    sys.path.insert(0, str(REPO_ROOT / "benchmarks"))
    from policy_behaviour import main

    return main


def _strict_json(text: str):
    """``json.loads`` refusing NaN and infinities (not JSON)."""

    def refuse(name):
        raise ValueError(f"{name} in the JSON output")

    return json.loads(text, parse_constant=refuse)


def _copy_model(src: Path, dst: Path, env_kwargs: dict | None = None) -> Path:
    """The files of the model folder ``src`` in ``dst``, its config.yaml's
    env_kwargs replaced by ``env_kwargs`` when given."""
    dst.mkdir(parents=True)
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml"):
        shutil.copy(src / name, dst / name)
    if env_kwargs is not None:
        import yaml

        cfg = yaml.safe_load((dst / "config.yaml").read_text())
        (entry,) = cfg.values()
        entry["env_kwargs"] = env_kwargs
        (dst / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    return dst


# what policy_behaviour.py and evaluate.py both refuse, with the same message
SAME_REFUSALS = [
    (["--episodes", "0"], "--episodes must be an integer >= 1, got 0"),
    (["--episodes", "-2"], "--episodes must be an integer >= 1, got -2"),
    (["--seed", "-3"], "--seed must be an integer >= 0, got -3"),
    (["--policy", "pid"], "argument --policy: invalid choice: 'pid'"),
    (["--policy", "los", "--env", "boat_gym/StationKeeping-v0"], "env_id for los must be one of"),
    (["--policy", "baseline", "--env", "boat_gym/Nope-v0"], "--env: 'boat_gym/Nope-v0' is not a"),
    (["--model", "/nonexistent/x"], "--model /nonexistent/x: no model at"),
    (["--model", str(DEFAULT_MODEL_DIR), "--env", "boat_gym/PathFollow-v0"],
     "was trained on 'boat_gym/Waypoint-v0' (its config.yaml), not on the env asked for"),
    (["--policy", "los", "--env-kwargs", "nosuchkey:1"], "unknown env key(s) ['nosuchkey']"),
    (["--policy", "los", "--env-kwargs", "sea_state"], "--env-kwargs: expected key:value"),
]  # fmt: skip


@pytest.mark.parametrize("argv, match", SAME_REFUSALS)
def test_policy_behaviour_refuses_what_evaluate_refuses(argv, match, capsys):
    from train.evaluate import main as evaluate_main

    if "--model" in argv and str(DEFAULT_MODEL_DIR) in argv:
        _shipped()
    err = usage_error(_behaviour_main(), argv, capsys)
    assert match in err
    ours = err.strip().splitlines()[-1].split("error: ", 1)[1]
    theirs = usage_error(evaluate_main, [*argv, "--n-envs", "1"], capsys)
    assert theirs.strip().splitlines()[-1].split("error: ", 1)[1] == ours


def test_policy_behaviour_refuses_multi_boat_models_and_a_missing_model(capsys):
    main = _behaviour_main()
    err = usage_error(main, ["--policy", "los", "--env", "boat_gym/multi/crossing"], capsys)
    assert "--env: 'boat_gym/multi/crossing' is a multi-boat task" in err
    assert "python -m boat_gym.multi.evaluate --model" in err
    multi = REPO_ROOT / "models" / "multi_crossing"
    if (multi / "model.zip").is_file():
        err = usage_error(main, ["--model", str(multi)], capsys)
        assert f"--model {multi}: 'boat_gym/multi/crossing' is a multi-boat task" in err
    err = usage_error(main, ["--policy", "model"], capsys)
    assert "--model is required with --policy model" in err


def test_policy_behaviour_runs_a_bare_model_zip_on_the_default_env(tmp_path, capsys):
    """A model.zip without config.yaml runs on Waypoint-v0, as evaluate.py runs it."""
    _shipped()
    folder = _copy_model(DEFAULT_MODEL_DIR, tmp_path / "bare")
    (folder / "config.yaml").unlink()
    argv = ["--model", str(folder / "model.zip"), "--episodes", "1", "--env-kwargs",
            *CALM, "max_episode_steps:5"]  # fmt: skip
    res = _behaviour_main()(argv)
    assert res["env_id"] == "boat_gym/Waypoint-v0"
    assert res["episode_time_mean_s"] == pytest.approx(0.5)


def test_policy_behaviour_runs_evaluate_episodes_on_the_model_env_kwargs(tmp_path, capsys):
    """The model's config.yaml env_kwargs, --env-kwargs merged over them: the
    same episodes as train/evaluate.py (the id's defaults give ~30 s episodes,
    one waypoint ~7 s)."""
    from train.evaluate import evaluate

    _shipped()
    folder = _copy_model(DEFAULT_MODEL_DIR, tmp_path / "wp0",
                         {"num_waypoints": 1, "sea_state": 0})  # fmt: skip
    res = _behaviour_main()(
        ["--model", str(folder), "--episodes", "2", "--env-kwargs", "wake:false"]
    )
    printed = _strict_json(capsys.readouterr().out)
    assert printed == res
    want = {"num_waypoints": 1, "sea_state": 0, "wake": False}
    assert res["env_kwargs"] == want and res["control_dt"] == 0.1
    ev = evaluate(folder, episodes=2, n_envs=2, env_overrides={"wake": False})
    assert ev["env_kwargs"] == want
    assert res["episode_time_mean_s"] == pytest.approx(ev["episode_time_mean_s"], abs=0.15)
    assert res["episode_time_mean_s"] < 15.0
    assert res["success_rate"] == ev["success_rate"]


def test_policy_behaviour_gives_a_baseline_the_env_control_step(monkeypatch, capsys):
    import boat_gym.baselines as baselines

    made = []
    real = baselines.make_baseline

    def spy(*args, **kwargs):
        made.append(kwargs.get("dt"))
        return real(*args, **kwargs)

    monkeypatch.setattr(baselines, "make_baseline", spy)
    argv = ["--policy", "los", "--episodes", "1", "--env-kwargs", *CALM,
            "max_episode_steps:4", "physics:{substeps: 5}"]  # fmt: skip
    res = _behaviour_main()(argv)
    assert made == [pytest.approx(0.125)]  # dt 0.025 s x 5 substeps
    assert res["control_dt"] == pytest.approx(0.125)
    assert res["episode_time_mean_s"] == pytest.approx(4 * 0.125)
    assert res["env_id"] == "boat_gym/Waypoint-v0" and res["policy"] == "los"


def test_policy_behaviour_drift_is_null_when_no_step_is_fast(capsys):
    """A boat that never exceeds 1 m/s has no drift angle: null, not NaN."""
    _behaviour_main()  # benchmarks/ importable
    from policy_behaviour import behaviour

    kw = {"sea_state": 0, "wake": False, "initial_speed": [0.0, 0.0], "max_episode_steps": 5}
    res = behaviour(lambda o: np.zeros(2), "boat_gym/Waypoint-v0", 1, 10_000, env_kwargs=kw)
    assert res["drift_mean_deg"] is None and res["astern_share"] == 0.0
    json.dumps(res, allow_nan=False)
    with pytest.raises(ValueError, match="episodes must be an integer >= 1, got 0"):
        behaviour(lambda o: np.zeros(2), "boat_gym/Waypoint-v0", 0, 10_000, env_kwargs=kw)


# ------------------------------------------------------------------ report.py's refusals
CURVE_ROW = "timesteps,return,length,success,reason\n5,1.5,5,1,success\n"


def test_report_refuses_to_trace_a_baseline_evaluation(tmp_path, capsys):
    """A baseline's eval.json has no model to run again: refused, named."""
    from train.evaluate import main as evaluate_main
    from train.report import main

    out = tmp_path / "b" / "eval.json"
    evaluate_main(["--policy", "los", "--episodes", "1", "--n-envs", "1", "--output", str(out),
                   "--env-kwargs", *CALM, "max_episode_steps:3"])  # fmt: skip
    capsys.readouterr()
    err = usage_error(main, [str(out.parent), "--trace"], capsys)
    assert f"{out} is the evaluation of the baseline controller 'los'" in err
    assert "cannot trace a baseline's evaluation without a model" in err
    assert not (out.parent / "trajectories.json").exists()


def test_report_refuses_to_trace_without_the_model_or_an_eval(tmp_path, capsys):
    from train.report import main

    err = usage_error(main, [str(tmp_path), "--trace"], capsys)
    assert f"{tmp_path} has no eval.json to trace" in err
    (tmp_path / "eval.json").write_text(json.dumps({"env_id": "boat_gym/Waypoint-v0",
                                                    "policy": "model", "episodes": 2}))  # fmt: skip
    err = usage_error(main, [str(tmp_path), "--trace"], capsys)
    assert f"{tmp_path / 'model.zip'} does not exist" in err


def test_report_trace_names_a_multi_boat_model_and_its_tools(tmp_path, capsys):
    from train.report import main

    src = REPO_ROOT / "models" / "multi_crossing"
    if not (src / "eval.json").is_file():
        pytest.skip("no shipped models/multi_crossing")
    for name in ("eval.json", "config.yaml", "learning_curve.csv"):
        shutil.copy(src / name, tmp_path / name)
    err = usage_error(main, [str(tmp_path), "--trace"], capsys)
    assert "is the evaluation of a multi-boat model (boat_gym/multi/crossing)" in err
    assert f"python -m boat_gym.multi.evaluate --model {tmp_path}" in err
    assert "benchmarks/make_multi_frames.py" in err and "env_id None" not in err
    # the training run's eval.json names its env id; without a config.yaml too
    (tmp_path / "config.yaml").unlink()
    (tmp_path / "eval.json").write_text(json.dumps({"env_id": "boat_gym/multi/crossing"}))
    assert "multi-boat model" in usage_error(main, [str(tmp_path), "--trace"], capsys)


@pytest.mark.parametrize(
    "name, text, match",
    [
        ("learning_curve.csv", "timesteps,return,success,reason\n5,1.0,1,success\n",
         "learning_curve.csv: missing column(s) ['length']"),
        ("learning_curve.csv", CURVE_ROW.replace("1.5", "abc"),
         "learning_curve.csv line 2: return must be a number, got 'abc'"),
        ("trajectories.json", json.dumps({"policy": [{"seed": 1, "success": True}]}),
         "trajectories.json: policy[0] has no 'tracks'"),
        ("trajectories.json", json.dumps({"policy": [{"seed": 1, "tracks": [[1, 2, 3]]}]}),
         "trajectories.json: policy[0]: tracks[0] must be a list of [x, y] points"),
        ("trajectories.json", "[1, 2]", "trajectories.json: expected a JSON object, got list"),
        ("eval.json", '{"env_id": ', "eval.json: not valid JSON (Expecting value"),
        ("eval.json", json.dumps({"env_id": "boat_gym/Waypoint-v0"}),
         "eval.json: 'success_rate' must be a number, got None"),
    ],
)  # fmt: skip
def test_report_names_the_file_it_cannot_read(tmp_path, capsys, name, text, match):
    from train.report import main

    if name != "learning_curve.csv":
        (tmp_path / "learning_curve.csv").write_text(CURVE_ROW)
    (tmp_path / name).write_text(text)
    err = usage_error(main, [str(tmp_path)], capsys)
    assert f"{tmp_path / name.split(':')[0]}" in err and match in err
    assert not list(tmp_path.glob("*.png"))


def test_report_refuses_the_shipped_models_folder_without_force(tmp_path, monkeypatch, capsys):
    import train.report as report

    err = usage_error(report.main, [str(DEFAULT_MODEL_DIR), "--trace"], capsys)
    assert "is under the repository's models/" in err and "--force" in err
    assert "cp -r" in err
    assert not (DEFAULT_MODEL_DIR / "trajectories.json").exists()
    # --force writes there (a stand-in models/ folder here)
    monkeypatch.setattr(report, "MODELS_DIR", tmp_path / "models")
    run = tmp_path / "models" / "wp"
    run.mkdir(parents=True)
    (run / "learning_curve.csv").write_text(CURVE_ROW)
    assert "is under the repository's models/" in usage_error(report.main, [str(run)], capsys)
    assert not list(run.glob("*.png"))
    assert report.main([str(run), "--force"]) == [run / "learning_curve.png"]


def test_report_docs_copy_a_shipped_folder_first():
    import train.report as report

    assert "python train/report.py models/" not in report.__doc__
    assert "cp -r models/waypoint /tmp/wp && python train/report.py /tmp/wp --trace" in (
        report.__doc__
    )
    readme = (REPO_ROOT / "README.md").read_text(encoding="utf-8")
    assert "cp -r models/waypoint /tmp/wp && python train/report.py /tmp/wp --trace" in readme
    assert "python train/report.py models/" not in readme
