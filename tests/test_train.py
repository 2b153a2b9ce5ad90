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
        with pytest.raises(ValueError):
            parse_schedule(bad)


def test_policy_kwargs_parsed_without_eval():
    pk = parse_policy_kwargs("dict(net_arch=[64, 64], activation_fn=nn.Tanh, ortho_init=False)")
    assert pk == {"net_arch": [64, 64], "activation_fn": torch.nn.Tanh, "ortho_init": False}
    pk = parse_policy_kwargs("dict(net_arch=dict(pi=[32], vf=[32, 32]), log_std_init=-0.5)")
    assert pk == {"net_arch": {"pi": [32], "vf": [32, 32]}, "log_std_init": -0.5}
    assert parse_policy_kwargs({"net_arch": [8]}) == {"net_arch": [8]}
    assert parse_policy_kwargs(None) == {}
    for bad in (
        "__import__('os').system('true')",
        "dict(a=os.system)",
        "dict(a=open('x'))",
        "[1, 2]",
        "dict(net_arch=[64,",
    ):
        with pytest.raises(ValueError):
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


# ------------------------------------------------------------------ the pipeline
TINY = """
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
  env_kwargs: {sea_state: 0, wake: false}
"""


def test_train_save_load_resume_evaluate_record(tmp_path):
    """The whole pipeline at toy size (a few hundred steps): the CLI trains and
    saves, the saved config reloads, a checkpoint resumes, evaluation and
    recording read the folder."""
    from train.evaluate import evaluate
    from train.ppo import main
    from train.record import record

    cfg = write(tmp_path, TINY)
    out = tmp_path / "run"
    main(["--config", str(cfg), "--output", str(out), "--seed", "3", "--save-freq", "128",
          "--no-progress-bar", "-v", "0"])  # fmt: skip
    for name in ("model.zip", "vecnormalize.pkl", "config.yaml", "train_stats.json"):
        assert (out / name).is_file(), name
    assert (out / "checkpoints" / "ppo_128_steps.zip").is_file()
    assert (out / "checkpoints" / "ppo_vecnormalize_128_steps.pkl").is_file()
    assert any((out / "tb").rglob("events.out.tfevents*"))
    env_id, hp = load_config(out / "config.yaml")  # the resolved config is a valid config
    assert env_id == "boat_gym/Waypoint-v0" and hp["seed"] == 3 and hp["n_timesteps"] == 256
    stats = json.loads((out / "train_stats.json").read_text())
    assert stats["num_timesteps"] == 256 and stats["steps_per_s"] > 0

    policy = load_policy(out)
    assert policy.env_kwargs == {"sea_state": 0, "wake": False}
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
          "--no-progress-bar", "-v", "0"])  # fmt: skip
    assert json.loads((out2 / "train_stats.json").read_text())["num_timesteps"] == 384

    res = evaluate(out, episodes=3, n_envs=2, seed=5)
    assert res["episodes"] == 3 and len(res["per_episode"]) == 3
    assert [e["seed"] for e in res["per_episode"]] == [5, 6, 7]
    assert sum(res["termination_reasons"].values()) == 3
    assert set(res["reward_terms_mean"]) == {"progress", "arrival", "action", "time", "failure"}
    lo, hi = res["success_ci95"]
    assert 0.0 <= lo <= res["success_rate"] <= hi <= 1.0
    # episode returns are the sums of the reward terms
    total = sum(res["reward_terms_mean"].values())
    assert total == pytest.approx(res["return_mean"], rel=1e-6, abs=1e-6)

    path, n = record(out, tmp_path / "v.mp4", steps=4, width=64, height=48)
    assert n == 5 and video_frame_count(path) == 5


def test_evaluation_is_reproducible_and_batch_independent(tmp_path):
    """Episode k's outcome depends on its seed only, not on the batching."""
    from train.evaluate import evaluate
    from train.ppo import train

    out = train(write(tmp_path, TINY), output=tmp_path / "r", progress_bar=False, verbose=0,
                n_timesteps=128)  # fmt: skip
    a = evaluate(out, episodes=3, n_envs=3, seed=11)
    b = evaluate(out, episodes=3, n_envs=2, seed=11)
    for x, y in zip(a["per_episode"], b["per_episode"], strict=True):
        assert x["seed"] == y["seed"] and x["length"] == y["length"] and x["reason"] == y["reason"]
        assert x["return"] == pytest.approx(y["return"], rel=1e-3, abs=1e-3)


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
#: shipped model -> (env id, the lowest recorded success rate it may ship with).
#: Seakeeping and StationKeeping were trained on the physics before the exact
#: hydrostatic moments and the converged slamming (0.95 and 0.44 there); on the
#: current physics they score 0.77 and 0.26 until they are re-trained.
SHIPPED = {
    "waypoint": ("boat_gym/Waypoint-v0", 0.9),
    "seakeeping": ("boat_gym/Seakeeping-v0", 0.7),
    "station_keeping": ("boat_gym/StationKeeping-v0", 0.2),
}


def _shipped(name: str = "waypoint"):
    p = DEFAULT_MODEL_DIR.parent / name / "eval.json"
    if not p.is_file():
        pytest.skip(f"no shipped model under models/{name}")
    return json.loads(p.read_text())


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
    assert (
        yaml.safe_load(files.config.read_text())[cfg_id].get("env_kwargs", {}) == rec["env_kwargs"]
    )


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
    ok, p = success_rate_consistent(res["successes"], SHIPPED_EPISODES, rec["success_rate"])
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
