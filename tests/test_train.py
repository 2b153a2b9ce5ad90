"""The training scripts: config loading, schedules, a whole train-save-load-
evaluate-record pipeline on calm water, and the shipped default policy."""

import json
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml

import boat_gym  # noqa: F401  (registers the ids)
from boat_gym.render import video_frame_count
from train.common import (
    DEFAULT_MODEL_DIR,
    load_config,
    load_policy,
    model_files,
    normalize_kwargs,
    parse_policy_kwargs,
    parse_schedule,
    ppo_kwargs,
    validate_hyperparams,
    wilson_interval,
)
from train.ppo import planned_timesteps
from train.report import read_curve

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # `train` without -m

CALM = {"sea_state": 0, "wake": False}


def write(tmp_path, text, name="cfg.yaml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


# ------------------------------------------------------------------ parsing
def test_linear_schedule():
    s = parse_schedule("lin_3e-4")
    assert s(1.0) == pytest.approx(3e-4)
    assert s(0.5) == pytest.approx(1.5e-4)
    assert s(0.0) == pytest.approx(0.0)
    assert parse_schedule("lin_0.2")(0.25) == pytest.approx(0.05)
    assert parse_schedule(0.2) == 0.2
    assert parse_schedule("1e-3") == 1e-3  # a YAML string without !!float
    for bad in ("lin_", "lin_x", "exp_1e-3", True, None, [1]):
        with pytest.raises(ValueError, match=r"schedule: expected a number or 'lin_<number>'"):
            parse_schedule(bad)


def test_policy_kwargs_parsed_without_eval():
    pk = parse_policy_kwargs("dict(net_arch=[64, 64], activation_fn=nn.Tanh, ortho_init=False)")
    assert pk == {"net_arch": [64, 64], "activation_fn": torch.nn.Tanh, "ortho_init": False}
    pk = parse_policy_kwargs("dict(net_arch=dict(pi=[32], vf=[32, 32]), log_std_init=-0.5)")
    assert pk == {"net_arch": {"pi": [32], "vf": [32, 32]}, "log_std_init": -0.5}
    assert parse_policy_kwargs({"net_arch": [8]}) == {"net_arch": [8]}
    assert parse_policy_kwargs(None) == {}
    for bad, match in (
        ("__import__('os').system('true')", r"only dict\(key=value, \.\.\.\) calls are allowed"),
        ("dict(a=os.system)", r"unknown name 'os\.system'.*allowed: \['nn\.ELU'"),
        ("dict(a=open('x'))", r"only dict\(key=value, \.\.\.\) calls are allowed"),
        ("[1, 2]", r"expected dict\(\.\.\.\) or \{\.\.\.\}, got '\[1, 2\]'"),
        ("dict(net_arch=[64,", r"cannot parse 'dict\(net_arch=\[64,'"),
    ):
        with pytest.raises(ValueError, match=match):
            parse_policy_kwargs(bad)


def test_normalize_kwargs():
    assert normalize_kwargs(True, 0.98) == {"gamma": 0.98}
    assert normalize_kwargs(False) is None and normalize_kwargs(None) is None
    assert normalize_kwargs({"norm_reward": False}, 0.9) == {"norm_reward": False, "gamma": 0.9}
    assert normalize_kwargs("dict(norm_obs=True, clip_obs=5.0)") == {
        "norm_obs": True,
        "clip_obs": 5.0,
    }
    with pytest.raises(ValueError, match="norm_rewards"):
        normalize_kwargs({"norm_rewards": False})


def test_wilson_interval():
    lo, hi = wilson_interval(95, 100)
    assert lo == pytest.approx(0.8882, abs=1e-3) and hi == pytest.approx(0.9785, abs=1e-3)
    assert wilson_interval(0, 10)[0] == 0.0
    assert wilson_interval(10, 10)[1] == pytest.approx(1.0)


# ------------------------------------------------------------------ config loader
def test_config_loader_reads_zoo_format(tmp_path):
    p = write(
        tmp_path,
        """
        boat_gym/Waypoint-v0:
          n_envs: 8
          n_timesteps: !!float 2e5
          policy: MlpPolicy
          policy_kwargs: "dict(net_arch=[32, 32])"
          normalize: true
          learning_rate: lin_1e-3
          clip_range: lin_0.2
          batch_size: 256
          ent_coef: 1e-3
          env_kwargs: {sea_state: 0}
        """,
    )
    env_id, hp = load_config(p)
    assert env_id == "boat_gym/Waypoint-v0"
    assert hp["n_timesteps"] == 2e5 and hp["n_envs"] == 8
    assert hp["ent_coef"] == 1e-3  # "1e-3" (a string to YAML) converted
    kw = ppo_kwargs(hp)
    assert kw["learning_rate"](1.0) == pytest.approx(1e-3)
    assert kw["clip_range"](0.5) == pytest.approx(0.1)
    assert kw["policy_kwargs"] == {"net_arch": [32, 32]}
    assert "n_envs" not in kw and "env_kwargs" not in kw and "normalize" not in kw


def test_config_loader_rejects_unknown_keys(tmp_path):
    p = write(tmp_path, "boat_gym/Waypoint-v0:\n  n_timesteps: 1000\n  n_step: 64\n")
    with pytest.raises(ValueError, match="n_step"):
        load_config(p)
    p = write(tmp_path, "boat_gym/Waypoint-v0:\n  n_timesteps: 1000\n  frame_stack: 4\n")
    with pytest.raises(ValueError, match="frame_stack"):
        load_config(p)
    with pytest.raises(ValueError, match="n_timesteps"):
        validate_hyperparams({"n_envs": 2})
    with pytest.raises(ValueError, match="learning_rate"):
        validate_hyperparams({"n_timesteps": 10, "learning_rate": "cos_1e-3"})
    with pytest.raises(ValueError, match="n_envs"):
        validate_hyperparams({"n_timesteps": 10, "n_envs": 2.5})
    with pytest.raises(ValueError, match="unknown name"):
        validate_hyperparams({"n_timesteps": 10, "policy_kwargs": "dict(activation_fn=nn.Foo)"})
    with pytest.raises(ValueError, match="critic_warmup must be a number >= 0"):
        validate_hyperparams({"n_timesteps": 10, "critic_warmup": -5})
    hp = validate_hyperparams({"n_timesteps": 10, "critic_warmup": "1e3", "critic_warmup_lr": 1e-3})
    assert hp["critic_warmup"] == 1000.0 and "critic_warmup" not in ppo_kwargs(hp)


def test_critic_warmup_trains_the_value_function_alone():
    """During the warm-up the actor (policy branch, action head, log std) keeps
    its initial parameters while the critic's change, at the warm-up's
    learning rate; the first update past it trains the actor too."""
    from stable_baselines3 import PPO

    from train.ppo import actor_parameters, critic_warmup_callback

    def snapshot(model):
        actor = {id(p) for p in actor_parameters(model.policy)}
        a = [p.detach().clone() for p in model.policy.parameters() if id(p) in actor]
        c = [p.detach().clone() for p in model.policy.parameters() if id(p) not in actor]
        return a, c

    def changed(before, after):
        return [not torch.equal(x, y) for x, y in zip(before, after, strict=True)]

    model = PPO("MlpPolicy", "Pendulum-v1", n_steps=64, batch_size=64, n_epochs=2,
                learning_rate=1e-4, seed=0, device="cpu")  # fmt: skip
    a0, c0 = snapshot(model)
    assert len(a0) == 7 and len(c0) == 6  # 2 hidden layers and a head (w, b); the log std
    model.learn(128, callback=critic_warmup_callback(128, 3e-3))
    a1, c1 = snapshot(model)
    assert not any(changed(a0, a1)) and all(changed(c0, c1))
    assert model.logger.name_to_value["train/learning_rate"] == pytest.approx(3e-3)
    assert all(p.requires_grad for p in model.policy.parameters())
    assert model.lr_schedule(1.0) == pytest.approx(1e-4)  # the run's schedule restored
    model.learn(128, callback=critic_warmup_callback(128, 3e-3), reset_num_timesteps=False)
    a2, _ = snapshot(model)
    assert all(changed(a1, a2))
    assert model.logger.name_to_value["train/learning_rate"] == pytest.approx(1e-4)


def test_config_loader_env_selection(tmp_path):
    p = write(tmp_path, "a/A-v0:\n  n_timesteps: 10\nb/B-v0:\n  n_timesteps: 20\n")
    with pytest.raises(ValueError, match="--env"):
        load_config(p)
    assert load_config(p, "b/B-v0") == ("b/B-v0", {"n_timesteps": 20})
    with pytest.raises(ValueError, match="c/C-v0"):
        load_config(p, "c/C-v0")


def test_shipped_configs_load():
    from train.common import REPO_ROOT

    paths = sorted((REPO_ROOT / "configs" / "ppo").glob("*.yaml"))
    assert any(p.name == "waypoint.yaml" for p in paths)
    for p in paths:
        env_id, hp = load_config(p)
        assert env_id.startswith("boat_gym/")
        ppo_kwargs(hp)


@pytest.mark.parametrize("folder", ["ppo", "rllib"])
def test_every_registered_id_has_a_config(folder):
    # without Ray too: tests/test_rllib.py validates the RLlib configs' keys
    # only where Ray is installed
    from boat_gym.registration import ENV_IDS
    from train.common import REPO_ROOT, read_env_entry

    ids = {read_env_entry(p)[0] for p in (REPO_ROOT / "configs" / folder).glob("*.yaml")}
    assert set(ENV_IDS) | {"boat_gym/multi/crossing"} <= ids


# ------------------------------------------------------------------ the pipeline
#: episodes of the toy runs end after at most this many steps (40 s of sim time at 0.1 s)
TINY_STEPS = 40
TINY = f"""
boat_gym/Waypoint-v0:
  n_envs: 2
  n_timesteps: 256
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=[16])"
  normalize: true
  n_steps: 64
  batch_size: 64
  n_epochs: 2
  learning_rate: lin_3e-4
  env_kwargs: {{sea_state: 0, wake: false, max_episode_steps: {TINY_STEPS}}}
"""
TINY_KWARGS = {"sea_state": 0, "wake": False, "max_episode_steps": TINY_STEPS}
REASONS = {"success", "capsized", "out_of_area", "physics_error", "path_end", "time_limit"}


def test_train_save_load_resume_evaluate_record(tmp_path, capsys):
    """The whole pipeline at toy size (a few hundred steps): the CLI trains,
    saves, evaluates the policy and the baseline and draws the plots; the
    saved config reloads, a checkpoint resumes, evaluation and recording read
    the folder."""
    from train.evaluate import evaluate
    from train.ppo import main
    from train.record import record

    cfg = write(tmp_path, TINY)
    out = tmp_path / "run"
    main(["--config", str(cfg), "--output", str(out), "--seed", "3", "--save-freq", "128",
          "--no-progress-bar", "--eval-episodes", "2"])  # fmt: skip
    console = capsys.readouterr().out
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml", "train_stats.json",
                 "eval.json", "eval_baseline.json", "learning_curve.csv", "trajectories.json",
                 "learning_curve.png", "trajectories.png"):  # fmt: skip
        assert (out / name).is_file(), name
    # one line per log dump (2 updates: 2 dumps), no SB3 table; the comparison line
    assert "rollout/" not in console and "---" not in console
    lines = console.strip().splitlines()
    assert sum("/256 steps (" in x for x in lines) == 2, console
    (line,) = [x for x in lines if "PPO success" in x]
    assert "2 episodes (seeds 10000+k)" in line and "| baseline los: success" in line
    assert len(lines) <= 6, console
    assert (out / "checkpoints" / "ppo_128_steps.zip").is_file()
    assert (out / "checkpoints" / "ppo_vecnormalize_128_steps.pkl").is_file()
    assert any((out / "tb").rglob("events.out.tfevents*"))
    env_id, hp = load_config(out / "config.yaml")  # the resolved config is a valid config
    assert env_id == "boat_gym/Waypoint-v0" and hp["seed"] == 3 and hp["n_timesteps"] == 256
    stats = json.loads((out / "train_stats.json").read_text())
    assert stats["num_timesteps"] == 256 and stats["steps_per_s"] > 0
    assert stats["quick"] is False and stats["eval_wall_time_s"] > 0

    # the learning curve: every boat ran 128 steps in episodes of at most 40 steps,
    # so at least 3 ended per boat; rows in time order, within the run
    curve = read_curve(out / "learning_curve.csv")
    assert len(curve["timesteps"]) >= 6 == 2 * (128 // TINY_STEPS)
    assert np.all(np.diff(curve["timesteps"]) >= 0) and curve["timesteps"].max() <= 256
    assert np.all((curve["length"] >= 1) & (curve["length"] <= TINY_STEPS))
    assert set(curve["reason"]) <= REASONS and set(curve["success"]) <= {0, 1}
    assert stats["episodes_this_run"] == len(curve["timesteps"])

    # eval.json: the policy over 2 seeded episodes, the baseline's figures beside it
    ev = json.loads((out / "eval.json").read_text())
    base = json.loads((out / "eval_baseline.json").read_text())
    assert ev["episodes"] == 2 and ev["seed"] == 10_000 and ev["env_kwargs"] == TINY_KWARGS
    for r in (ev, base):
        lo, hi = r["success_ci95"]
        assert 0.0 <= lo <= r["success_rate"] <= hi <= 1.0
        assert r["episode_time_mean_s"] == pytest.approx(r["length_mean"] * 0.1)
        assert 0.0 < r["episode_time_mean_s"] <= TINY_STEPS * 0.1 + 1e-9
    assert base["policy"] == "los" and ev["baseline"]["policy"] == "los"
    assert ev["baseline"]["success_rate"] == base["success_rate"]
    assert [e["seed"] for e in base["per_episode"]] == [e["seed"] for e in ev["per_episode"]]
    # trajectories: the reset position then one per step, with the episode's waypoints
    traj = json.loads((out / "trajectories.json").read_text())
    assert [e["seed"] for e in traj["policy"]] == [10_000, 10_001]
    for which, res in (("policy", ev), ("baseline", base)):
        for e, rec in zip(traj[which], res["per_episode"], strict=True):
            (track,) = e["tracks"]
            assert len(track) == rec["length"] + 1 and e["success"] == rec["success"]
            assert np.array(e["markers"]["waypoints"]).shape == (3, 3)
    assert traj["baseline"][0]["markers"] == traj["policy"][0]["markers"]  # same seed, same task
    # a folder with an eval.json and no tracks (a shipped model folder) is traced
    # again by report.py --trace: the same episodes, eval.json untouched
    from train.evaluate import trace_run
    from train.report import main as report_main

    (out / "trajectories.json").unlink()
    eval_text = (out / "eval.json").read_text()
    report_main([str(out), "--trace"])
    assert (out / "eval.json").read_text() == eval_text
    again = json.loads((out / "trajectories.json").read_text())
    assert again["names"] == traj["names"]
    for which in ("policy", "baseline"):
        assert [e["seed"] for e in again[which]] == [e["seed"] for e in traj[which]]
        for e, f in zip(again[which], traj[which], strict=True):
            assert e["success"] == f["success"] and e["markers"] == f["markers"]
            np.testing.assert_allclose(e["tracks"], f["tracks"], atol=1e-3)
    with pytest.raises(ValueError, match="no eval.json"):
        trace_run(tmp_path)
    (tmp_path / "eval.json").write_text(json.dumps({"task": "crossing", "episodes": 2}))
    with pytest.raises(ValueError, match="multi-boat model .*boat_gym.multi.evaluate"):
        trace_run(tmp_path)

    policy = load_policy(out)
    assert policy.env_kwargs == TINY_KWARGS
    assert policy.vecnormalize is not None and not policy.vecnormalize.training
    obs = np.zeros((3, 19), np.float32)
    a = policy.act(obs)
    assert a.shape == (3, 2) and np.all(np.abs(a) <= 1)
    # deterministic: same obs, same action
    np.testing.assert_array_equal(a, policy.act(obs))

    # resume from the first checkpoint (its VecNormalize statistics found beside it)
    files = model_files(out / "checkpoints" / "ppo_128_steps.zip")
    assert files.vecnormalize.name == "ppo_vecnormalize_128_steps.pkl"
    assert files.config == out / "config.yaml"
    out2 = tmp_path / "resumed"
    main(["--resume", str(files.model), "--n-timesteps", "384", "--output", str(out2),
          "--no-progress-bar", "-v", "0", "--eval-episodes", "0",
          "--hyperparams", "learning_rate:2e-5", "n_epochs:3"])  # fmt: skip
    assert json.loads((out2 / "train_stats.json").read_text())["num_timesteps"] == 384
    # the resumed model trained with the overridden settings, and saved them
    from stable_baselines3 import PPO

    saved = PPO.load(out / "model.zip", device="cpu")
    resumed = PPO.load(out2 / "model.zip", device="cpu")
    assert resumed.n_epochs == 3 != saved.n_epochs
    assert resumed.lr_schedule(0.5) == pytest.approx(2e-5)
    assert saved.lr_schedule(0.5) != pytest.approx(2e-5)
    assert not (out2 / "eval.json").exists() and (out2 / "learning_curve.png").is_file()

    res = evaluate(out, episodes=3, n_envs=2, seed=5)
    assert res["episodes"] == 3 and len(res["per_episode"]) == 3
    assert [e["seed"] for e in res["per_episode"]] == [5, 6, 7]
    assert sum(res["termination_reasons"].values()) == 3
    assert set(res["reward_terms_mean"]) == {
        "progress",
        "arrival",
        "action",
        "time",
        "energy",
        "slamming",
        "throttle_change",
        "sternway",
        "braking",
        "failure",
    }
    terms = res["reward_terms_mean"]
    assert terms["energy"] == terms["slamming"] == terms["throttle_change"] == 0.0  # -v0
    assert terms["sternway"] == terms["braking"] == 0.0
    lo, hi = res["success_ci95"]
    assert 0.0 <= lo <= res["success_rate"] <= hi <= 1.0
    # episode returns are the sums of the reward terms
    total = sum(res["reward_terms_mean"].values())
    assert total == pytest.approx(res["return_mean"], rel=1e-6, abs=1e-6)
    for e in res["per_episode"]:  # and so is each episode's
        assert set(e["reward_terms"]) == set(terms)
        assert sum(e["reward_terms"].values()) == pytest.approx(e["return"], rel=1e-6, abs=1e-6)

    path, n = record(out, tmp_path / "v.mp4", steps=4, width=64, height=48)
    assert n == 5 and video_frame_count(path) == 5


def test_evaluation_is_reproducible_and_batch_independent(tmp_path):
    """Episode k's outcome depends on its seed only, not on the batching."""
    from train.evaluate import evaluate
    from train.ppo import train

    out = train(write(tmp_path, TINY), output=tmp_path / "r", progress_bar=False, verbose=0,
                n_timesteps=100, eval_episodes=0, plots=False)  # fmt: skip
    # PPO runs whole rollouts: 100 steps asked, one rollout of 2 x 64
    stats = json.loads((out / "train_stats.json").read_text())
    assert stats["num_timesteps"] == planned_timesteps(100, 2, 64) == 128
    a = evaluate(out, episodes=3, n_envs=3, seed=11)
    b = evaluate(out, episodes=3, n_envs=2, seed=11)
    for x, y in zip(a["per_episode"], b["per_episode"], strict=True):
        assert x["seed"] == y["seed"] and x["length"] == y["length"] and x["reason"] == y["reason"]
        assert x["return"] == pytest.approx(y["return"], rel=1e-3, abs=1e-3)


def test_evaluation_on_the_default_sea_is_batch_independent():
    """On the default sea with the wake, episode k is the same whether it
    runs alone in a batch slot after other episodes (n_envs 1) or beside
    them from the start (n_envs 3): a reset world keeps nothing of its last
    episode (before the wake reset cleared its map layout, LOS's second
    Waypoint-v0 episode took 301 steps in one and 333 in the other)."""
    from train.evaluate import evaluate

    a = evaluate(policy="baseline", env_id="boat_gym/Waypoint-v0", episodes=3, n_envs=1, seed=10000)
    b = evaluate(policy="baseline", env_id="boat_gym/Waypoint-v0", episodes=3, n_envs=3, seed=10000)
    for x, y in zip(a["per_episode"], b["per_episode"], strict=True):
        assert x["seed"] == y["seed"] and x["length"] == y["length"] and x["reason"] == y["reason"]
        assert x["return"] == pytest.approx(y["return"], rel=1e-5, abs=1e-5)


def test_planned_timesteps_are_whole_rollouts():
    assert planned_timesteps(5e5, 32, 64) == 245 * 2048 == 501_760
    assert planned_timesteps(4096, 32, 64) == 4096
    assert planned_timesteps(4097, 32, 64) == 6144
    assert planned_timesteps(0, 32, 64) == 0


def test_quick_runs_go_to_their_own_folder_and_never_over_a_full_run(tmp_path):
    from train.ppo import _default_output, main

    assert _default_output("boat_gym/Waypoint-v0", quick=True) == Path("runs/waypoint_quick")
    assert _default_output("boat_gym/Waypoint-v0") == Path("runs/waypoint")
    assert _default_output("boat_gym/multi/crossing", True) == Path("runs/multi_crossing_quick")
    full = tmp_path / "full"
    full.mkdir()
    (full / "model.zip").write_bytes(b"a full run")
    (full / "train_stats.json").write_text(json.dumps({"quick": False}))
    with pytest.raises(ValueError, match="full run"):
        main(["--config", str(write(tmp_path, TINY)), "--quick", "--output", str(full)])
    assert (full / "model.zip").read_bytes() == b"a full run"
    (full / "train_stats.json").unlink()  # a model of unknown origin counts as a full run
    with pytest.raises(ValueError, match="full run"):
        main(["--config", str(write(tmp_path, TINY)), "--quick", "--output", str(full)])


def test_binned_curve_means():
    from train.report import binned_curve

    curve = {
        "timesteps": np.array([10, 20, 30, 90, 100]),
        "return": np.array([1.0, 2.0, 3.0, 10.0, 20.0]),
        "success": np.array([0, 0, 1, 1, 1]),
    }
    b = binned_curve(curve, bins=2)  # edges 0, 50, 100
    np.testing.assert_allclose(b["steps"], [25.0, 75.0])
    np.testing.assert_allclose(b["return"], [2.0, 15.0])
    np.testing.assert_allclose(b["success"], [1 / 3, 1.0])
    np.testing.assert_allclose(b["episodes"], [3, 2])
    assert len(binned_curve({**curve, "timesteps": np.zeros(0, int)})["steps"]) == 0


def test_read_curve_names_the_file_and_what_is_wrong(tmp_path):
    """A learning curve without a column, or with a value that is not a
    number, is a ValueError naming the file (no KeyError)."""
    import train.report as report

    path = tmp_path / report.CURVE_FILE
    path.write_text("timesteps,return,success,reason\n5,1.0,1,success\n")
    with pytest.raises(ValueError, match=r"learning_curve.csv: missing column\(s\) \['length'\]"):
        report.read_curve(path)
    path.write_text("timesteps,return,length,success,reason\n5,1.0,x,1,success\n")
    with pytest.raises(ValueError, match="line 2: length must be an integer, got 'x'"):
        report.read_curve(path)
    path.write_text("")
    with pytest.raises(ValueError, match="missing column"):
        report.read_curve(path)
    report.write_curve(path, [
        {"timesteps": 5, "return": 1.5, "length": 5, "success": 1, "reason": "success"}])  # fmt: skip
    assert report.read_curve(path)["length"].tolist() == [5]


def test_report_checks_a_folder_before_writing_into_it(tmp_path):
    """write_report reads every file first: a bad one is named and nothing is
    drawn; check_traceable tells a baseline's, a multi-boat model's and a
    model-less eval.json apart; in_models_dir spots the shipped models/."""
    import train.report as report

    report.write_curve(tmp_path / report.CURVE_FILE, [
        {"timesteps": 5, "return": 1.5, "length": 5, "success": 1, "reason": "success"}])  # fmt: skip
    (tmp_path / report.TRAJECTORY_FILE).write_text(json.dumps({"policy": [{"tracks": []}]}))
    with pytest.raises(ValueError, match=r"trajectories.json: policy\[0\] has no 'seed'"):
        report.write_report(tmp_path)
    assert not list(tmp_path.glob("*.png"))
    (tmp_path / report.TRAJECTORY_FILE).unlink()
    (tmp_path / "eval.json").write_text("{not json")
    with pytest.raises(ValueError, match=f"{tmp_path / 'eval.json'}: not valid JSON"):
        report.write_report(tmp_path)
    ev = {"env_id": "boat_gym/Waypoint-v0", "policy": "dp", "episodes": 2, "success_rate": 1.0}
    (tmp_path / "eval.json").write_text(json.dumps(ev))
    with pytest.raises(ValueError, match="evaluation of the baseline controller 'dp'"):
        report.check_traceable(tmp_path)
    (tmp_path / "eval.json").write_text(json.dumps({**ev, "policy": "model"}))
    with pytest.raises(ValueError, match="model.zip does not exist"):
        report.check_traceable(tmp_path)
    (tmp_path / "eval.json").write_text(json.dumps({"task": "crossing", "episodes": 2}))
    with pytest.raises(ValueError, match="multi-boat model .the crossing task."):
        report.check_traceable(tmp_path)
    assert report.in_models_dir(report.MODELS_DIR / "waypoint")
    assert not report.in_models_dir(tmp_path)


def test_report_without_matplotlib_skips_the_pngs(tmp_path, monkeypatch, capsys):
    import train.report as report

    report.write_curve(tmp_path / report.CURVE_FILE, [
        {"timesteps": 5, "return": 1.5, "length": 5, "success": 1, "reason": "success"}])  # fmt: skip
    monkeypatch.setattr(report, "have_matplotlib", lambda: False)
    assert report.write_report(tmp_path) == []
    assert "matplotlib is not installed" in capsys.readouterr().out
    assert not list(tmp_path.glob("*.png"))
    monkeypatch.undo()
    assert report.write_report(tmp_path) == [tmp_path / "learning_curve.png"]


def test_report_finds_the_recorded_baseline_of_a_shipped_model(tmp_path):
    """A shipped model folder's eval.json (train/evaluate.py's, no "baseline"
    entry) gets the recorded baseline evaluation of the same id, seed and
    episode count; with env keywords that change the task its return is
    dropped, with keywords that restate the id's defaults it is kept."""
    from train.report import BASELINES_DIR, recorded_baseline

    rec = json.loads((BASELINES_DIR / "eval_station_keeping_v2.json").read_text())
    ev = {
        "env_id": rec["env_id"],
        "seed": rec["seed"],
        "episodes": rec["episodes"],
        "env_kwargs": {},
    }
    got = recorded_baseline(ev, tmp_path)
    assert got["success_rate"] == rec["success_rate"] and got["policy"] == "dp"
    assert got["return_mean"] == rec["return_mean"]
    other = recorded_baseline({**ev, "env_kwargs": {"hold_bonus": 0}}, tmp_path)
    assert other["success_rate"] == rec["success_rate"] and other["return_mean"] is None
    # keywords that restate the id's defaults (-v2's hold bonus is 1) keep the return
    same = recorded_baseline({**ev, "env_kwargs": {"hold_bonus": 1.0}}, tmp_path)
    assert same["return_mean"] == rec["return_mean"]
    assert recorded_baseline({**ev, "seed": 1}, tmp_path) is None
    assert recorded_baseline({**ev, "baseline": {"success_rate": 0.3}}, tmp_path) == {
        "success_rate": 0.3
    }
    (tmp_path / "eval_baseline.json").write_text(json.dumps({"success_rate": 0.2}))
    assert recorded_baseline(ev, tmp_path) == {"success_rate": 0.2}


TINY_MULTI = f"""
boat_gym/multi/crossing:
  n_envs: 4
  n_timesteps: 256
  policy: MlpPolicy
  policy_kwargs: "dict(net_arch=[16])"
  normalize: true
  n_steps: 32
  batch_size: 64
  n_epochs: 1
  env_kwargs: {{num_boats: 2, sea_state: 0, wake: false, max_cycles: {TINY_STEPS}}}
"""


def test_multi_boat_run_trains_a_shared_policy_and_evaluates_it(tmp_path, capsys):
    """A multi-boat id routes to the multi-boat adapter (4 agents = 2 worlds of
    2 boats, one policy); the run is evaluated with boat_gym.multi.evaluate
    against the task's strongest scripted baseline (crossing: the avoiding
    one) over the same worlds."""
    from train.ppo import main

    out = tmp_path / "multi"
    main(["--config", str(write(tmp_path, TINY_MULTI)), "--output", str(out),
          "--no-progress-bar", "--eval-episodes", "2", "--eval-n-envs", "4"])  # fmt: skip
    line = [x for x in capsys.readouterr().out.splitlines() if "PPO success" in x]
    assert len(line) == 1 and "2 world episodes x 2 boats" in line[0]
    assert "baseline avoid" in line[0]
    for name in ("model.zip", "vecnormalize.pkl", "eval.json", "eval_baseline.json",
                 "learning_curve.csv", "learning_curve.png", "trajectories.png"):  # fmt: skip
        assert (out / name).is_file(), name
    stats = json.loads((out / "train_stats.json").read_text())
    assert stats["num_timesteps"] == 256 and stats["env_id"] == "boat_gym/multi/crossing"
    policy = load_policy(out)  # one policy for every boat
    (dim,) = policy.model.observation_space.shape
    a = policy.act(np.zeros((3, dim), np.float32))
    assert a.shape == (3, 2) and np.all(np.abs(a) <= 1)
    ev = json.loads((out / "eval.json").read_text())
    base = json.loads((out / "eval_baseline.json").read_text())
    for r in (ev, base):
        assert r["env_id"] == "boat_gym/multi/crossing" and r["episodes"] == 2
        assert r["num_boats"] == 2 and r["boat_episodes"] == 4 and r["seed"] == 10_000
        lo, hi = r["success_ci95"]
        assert 0.0 <= lo <= r["success_rate"] <= hi <= 1.0
        assert r["successes"] == round(4 * r["success_rate"])
        assert 1 <= r["mean_episode_steps"] <= TINY_STEPS
        assert r["episode_time_mean_s"] == pytest.approx(0.1 * r["mean_episode_steps"])
        assert 0.0 <= r["collisions_per_episode"] <= 1.0  # 2 boats: at most one contact
    assert ev["policy"] == "model" and base["policy"] == "avoid"
    assert ev["baseline"]["success_rate"] == base["success_rate"]
    diff = ev["difference_to_baseline"]
    assert diff["success_without_collision"] == pytest.approx(
        ev["success_rate"] - base["success_rate"]
    )
    lo, hi = diff["success_without_collision_ci95"]
    assert lo <= diff["success_without_collision"] <= hi
    # episodes of the curve are real ones (padding is none), each within the world's
    # 40 cycles: each of the 4 agents ran 64 steps, so ended at least one
    curve = read_curve(out / "learning_curve.csv")
    assert len(curve["timesteps"]) >= 4 and curve["length"].max() <= TINY_STEPS
    traj = json.loads((out / "trajectories.json").read_text())
    assert [e["seed"] for e in traj["policy"]] == [10_000, 10_001]
    for e in traj["policy"] + traj["baseline"]:
        assert len(e["tracks"]) == 2 and len(e["markers"]["goals"]) == 2
        assert all(1 <= len(t) <= TINY_STEPS + 1 for t in e["tracks"])
        assert all(r in REASONS | {"collision"} for r in e["reasons"])


def test_multi_boat_record_is_refused_before_training(tmp_path):
    from train.ppo import main

    with pytest.raises(ValueError, match="make_multi_frames"):
        main(["--config", str(write(tmp_path, TINY_MULTI)), "--output", str(tmp_path / "m"),
              "--record"])  # fmt: skip
    assert not (tmp_path / "m").exists()


@pytest.mark.parametrize("policy", ["scripted", "random"])
def test_record_writes_readable_mp4(tmp_path, policy):
    from train.record import main

    out = tmp_path / f"{policy}.mp4"
    path, n = main(["--policy", policy, "--env-kwargs", "sea_state:0", "wake:false", "--steps", "12",
                    "--width", "96", "--height", "64", "--output", str(out)])  # fmt: skip
    assert n == 13 and video_frame_count(path) == 13


def test_record_one_episode_ends_with_the_episode(tmp_path):
    """Without --steps one whole episode is recorded: the scripted controller
    reaches the single waypoint (one frame after the reset + one per step)."""
    from train.record import record

    stats = {}
    kw = {**CALM, "num_waypoints": 1, "leg_min": 8.0, "leg_max": 8.0}
    path, n = record(
        "scripted", tmp_path / "s.mp4", env_kwargs=kw, width=64, height=48, stats=stats
    )
    (ep,) = stats["episodes"]
    assert ep["success"] and ep["reason"] == "success"
    assert n == ep["length"] + 1 == video_frame_count(path)


# ------------------------------------------------------------------ the shipped policies
#: shipped model -> (env id, the lowest recorded success rate it may ship with):
#: the tasks' 90% where the policy meets it, a floor under its record where not.
SHIPPED = {
    "waypoint": ("boat_gym/Waypoint-v0", 0.9),
    "waypoint_v1": ("boat_gym/Waypoint-v1", 0.9),
    "path_follow": ("boat_gym/PathFollow-v0", 0.9),
    "path_follow_v1": ("boat_gym/PathFollow-v1", 0.9),
    "seakeeping": ("boat_gym/Seakeeping-v0", 0.9),
    "station_keeping_v1": ("boat_gym/StationKeeping-v1", 0.5),
    "station_keeping_v2": ("boat_gym/StationKeeping-v2", 0.7),
    "station_keeping_v3": ("boat_gym/StationKeeping-v3", 0.9),
    "seakeeping_v1": ("boat_gym/Seakeeping-v1", 0.9),
    "station_keeping": ("boat_gym/StationKeeping-v0", 0.3),
}


def _shipped(name: str = "waypoint"):
    p = DEFAULT_MODEL_DIR.parent / name / "eval.json"
    if not p.is_file():
        pytest.skip(f"no shipped model under models/{name}")
    return json.loads(p.read_text())


#: reward-shaping keywords a shipped policy may be trained with and scored without
#: (StationKeeping's costs and bonuses and the width of its position kernel;
#: Seakeeping's linear costs, zero in -v0; Waypoint's time, throttle-change,
#: sternway and braking costs): they change the reward alone
SHAPING_KEYS = {
    "distance_cost", "heading_error_cost", "inside_bonus", "hold_bonus", "position_scale",
    "speed_error_cost", "course_error_cost", "cross_track_weight", "completion_bonus",
    "time_cost", "throttle_change_cost", "sternway_cost",
    "braking_cost",
}  # fmt: skip
#: episodes replayed per shipped policy, and the test's significance level
SHIPPED_EPISODES = 30
SHIPPED_ALPHA = 0.01


def success_rate_consistent(
    successes: int, episodes: int, recorded_rate: float, alpha: float = SHIPPED_ALPHA
) -> tuple[bool, float]:
    """Exact two-sided binomial test of ``successes`` in ``episodes`` against
    the success probability ``recorded_rate``: (not rejected at ``alpha``, p-value)."""
    from scipy.stats import binomtest

    p = binomtest(int(successes), int(episodes), float(recorded_rate)).pvalue
    return bool(p >= alpha), float(p)


def test_success_rate_test_rejects_a_broken_policy():
    """The statistical test has power: 30 episodes tell 0.44 from 0.1 or 0.8,
    and 0.96 from 0.7, and accept the recorded rates themselves."""
    assert success_rate_consistent(13, 30, 0.44)[0]
    assert not success_rate_consistent(3, 30, 0.44)[0]
    assert not success_rate_consistent(24, 30, 0.44)[0]
    assert success_rate_consistent(29, 30, 0.96)[0]
    assert not success_rate_consistent(21, 30, 0.96)[0]
    # a recorded 1.00 over 100 episodes, tested at 1 - 0.5 / 101: one failure
    # in 30 passes, three do not
    assert success_rate_consistent(29, 30, 1.0 - 0.5 / 101)[0]
    assert not success_rate_consistent(27, 30, 1.0 - 0.5 / 101)[0]


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_shipped_model_files(name):
    rec = _shipped(name)
    model_dir = DEFAULT_MODEL_DIR.parent / name
    files = model_files(model_dir)
    assert files.vecnormalize is not None and files.config is not None
    size = sum(p.stat().st_size for p in model_dir.rglob("*") if p.is_file())
    assert size < 5e6
    env_id, floor = SHIPPED[name]
    assert rec["env_id"] == env_id and rec["episodes"] >= 100
    assert rec["success_rate"] >= floor
    cfg_id, hp = load_config(files.config)
    assert cfg_id == rec["env_id"]
    # evaluated on the task it was trained on; only reward shaping may differ
    # (e.g. StationKeeping-v1's policy: trained shaped, scored on the id's own reward)
    trained = yaml.safe_load(files.config.read_text())[cfg_id].get("env_kwargs", {})
    scored = rec["env_kwargs"]
    changed = {k for k in set(trained) | set(scored) if trained.get(k) != scored.get(k)}
    assert changed <= SHAPING_KEYS, changed


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_shipped_model_success_rate(name):
    """The shipped policy still succeeds as often as its evaluation recorded.

    Replays the first 30 recorded seeds (models/<name>/eval.json, written by
    ``train/evaluate.py``: seed + k for episode k) and compares the number of
    successes with the recorded success rate (over the recorded 100 episodes)
    by an exact two-sided binomial test at 99% confidence (alpha = 0.01).
    Episode outcomes are not compared one by one: a 60 s closed-loop episode
    amplifies the last-bit differences between CPUs (Taichi compiles for the
    host CPU), so only the rate is a cross-machine promise. ~10-20 s per
    policy on 2 CPU cores."""
    from train.evaluate import evaluate

    rec = _shipped(name)
    res = evaluate(DEFAULT_MODEL_DIR.parent / name, episodes=SHIPPED_EPISODES, seed=rec["seed"],
                   n_envs=SHIPPED_EPISODES)  # fmt: skip
    assert [e["seed"] for e in res["per_episode"]] == [
        e["seed"] for e in rec["per_episode"][:SHIPPED_EPISODES]
    ]
    # a recorded 100 / 100 (or 0 / 100) would make one differing episode a
    # rejection: test against the rate half an episode inside the range
    n = rec["episodes"]
    rate = min(max(rec["success_rate"], 0.5 / (n + 1)), 1.0 - 0.5 / (n + 1))
    ok, p = success_rate_consistent(res["successes"], SHIPPED_EPISODES, rate)
    assert ok, (
        f"{name}: {res['successes']}/{SHIPPED_EPISODES} successes against the recorded rate "
        f"{rec['success_rate']:.2f} (binomial p = {p:.4f} < {SHIPPED_ALPHA})"
    )


def test_record_shipped_model_out_of_the_box(tmp_path):
    _shipped()
    from train.record import record

    path, n = record(output=tmp_path / "w.mp4", steps=3, width=64, height=48)
    assert n == 4 and video_frame_count(path) == 4


def test_model_for_another_env_is_refused(tmp_path):
    """evaluate and record refuse a model whose config names another env id,
    before unpickling it."""
    from train.common import load_policy
    from train.evaluate import evaluate
    from train.record import record

    _shipped()
    model = DEFAULT_MODEL_DIR  # trained on Waypoint-v0
    msg = "trained on 'boat_gym/Waypoint-v0'.*'boat_gym/Seakeeping-v0'"
    with pytest.raises(ValueError, match=msg):
        evaluate(model, episodes=1, env_id="boat_gym/Seakeeping-v0")
    with pytest.raises(ValueError, match=msg):
        record(model, tmp_path / "x.mp4", env_id="boat_gym/Seakeeping-v0", steps=1)
    # refused before the (pickled) model is read: a garbage model.zip is never opened
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "model.zip").write_bytes(b"not a zip")
    (bad / "config.yaml").write_text((model / "config.yaml").read_text())
    with pytest.raises(ValueError, match=msg):
        load_policy(bad, env_id="boat_gym/Seakeeping-v0")
    assert load_policy(model, env_id="boat_gym/Waypoint-v0").env_id == "boat_gym/Waypoint-v0"


def test_evaluate_command_line_merges_env_kwargs(tmp_path):
    """``--env-kwargs KEY:VALUE`` is merged over the policy's env keywords and
    recorded in the JSON; a malformed pair is a usage error naming the option."""
    from train.evaluate import main

    out = tmp_path / "e.json"
    res = main(
        ["--policy", "baseline", "--env", "boat_gym/StationKeeping-v1", "--episodes", "1",
         "--env-kwargs", "sea_state:0", "wake:false", "inside_bonus:1.0", "--output", str(out)]
    )  # fmt: skip
    rec = json.loads(out.read_text())
    assert (
        rec["env_kwargs"]
        == res["env_kwargs"]
        == {"sea_state": 0, "wake": False, "inside_bonus": 1.0}
    )
    assert "inside" in rec["reward_terms_mean"]
    with pytest.raises(SystemExit):
        main(["--policy", "baseline", "--env-kwargs", "sea_state"])


def test_the_run_command_names_paths_inside_the_repository_relative_to_it():
    """A run's config header gives its command as run from the repository's
    root: absolute paths inside it are relative, others are kept, and every
    argument is shell-quoted."""
    from train.common import REPO_ROOT, command_line

    cmd = command_line(
        "train/ppo.py",
        ["--config", str(REPO_ROOT / "configs" / "ppo" / "waypoint.yaml"),
         f"--output={REPO_ROOT / 'runs' / 'a'}", "--resume", "/elsewhere/model.zip",
         "--env-kwargs", "name:a b"],
    )  # fmt: skip
    assert cmd == (
        "python train/ppo.py --config configs/ppo/waypoint.yaml --output=runs/a "
        "--resume /elsewhere/model.zip --env-kwargs 'name:a b'"
    )


def test_both_training_scripts_read_the_shared_arguments_alike():
    import argparse

    from train.common import REPO_ROOT, add_run_arguments, run_kwargs

    helps = dict(quick="q", resume="r", threads="t", eval_episodes="e", eval_n_envs="n")
    ap = argparse.ArgumentParser()
    add_run_arguments(ap, configs="configs/ppo", output="runs/<task>", **helps)
    ap.add_argument("--no-baseline", action="store_true")
    ap.add_argument("-v", "--verbose", type=int, default=1)
    argv = ["--env-kwargs", "sea_state:3", "--output", "runs/my run", "--no-baseline"]
    kw = run_kwargs(ap.parse_args(argv), "train/ppo.py", argv, "configs/ppo")
    assert kw["config"] == str(REPO_ROOT / "configs" / "ppo" / "waypoint.yaml")
    assert kw["env_kwargs"] == {"sea_state": 3} and kw["baseline"] is False
    assert (
        kw["command"]
        == "python train/ppo.py --env-kwargs sea_state:3 --output 'runs/my run' --no-baseline"
    )
    # a resumed run takes its config from the checkpoint, not the default task's
    kw = run_kwargs(
        ap.parse_args(["--resume", "runs/x/model.zip"]), "train/ppo.py", [], "configs/ppo"
    )
    assert kw["config"] is None
    import inspect

    from train.ppo import train

    assert set(kw) <= set(inspect.signature(train).parameters)


def test_overrides_read_numbers_in_exponent_notation():
    from train.common import parse_overrides

    got = parse_overrides(["learning_rate:1e-4", "n_timesteps:2E6", "clip_range:lin_0.2",
                           "ent_coef:0.01", "gamma:-1e-3", "name:e5"])  # fmt: skip
    assert got == {"learning_rate": 1e-4, "n_timesteps": 2e6, "clip_range": "lin_0.2",
                   "ent_coef": 0.01, "gamma": -1e-3, "name": "e5"}  # fmt: skip
    assert isinstance(got["learning_rate"], float)
