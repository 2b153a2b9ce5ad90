"""``residual`` (EnvOptions): the action is a correction to a baseline
controller's action. With a zero correction the env drives as the baseline
drives the plain env, episode resets clear the baseline's memory, the reward
is of the applied controls, and bad combinations are refused by name."""

import gymnasium as gym
import numpy as np
import pytest

import boat_gym  # noqa: F401
from boat_gym.baselines import make_baseline

CALM = dict(sea_state=0, wake=False)


def _drive(env_id, n_steps, seed, **kw):
    """The LOS baseline driving the plain env, and a zero correction driving
    the residual env: their observations and rewards, step by step."""
    plain = gym.make(env_id, **kw)
    res = gym.make(env_id, residual="los", **kw)
    los = make_baseline("los", env_id)
    o_p, _ = plain.reset(seed=seed)
    o_r, _ = res.reset(seed=seed)
    rows = []
    for _ in range(n_steps):
        a = los.act(o_p)
        o_p, r_p, te_p, tr_p, _ = plain.step(a)
        o_r, r_r, te_r, tr_r, _ = res.step(np.zeros(2, np.float32))
        rows.append((o_p, o_r, r_p, r_r, te_p, te_r))
        if te_p or te_r:
            break
    plain.close()
    res.close()
    return rows


@pytest.mark.parametrize("env_id", ["boat_gym/Waypoint-v0", "boat_gym/PathFollow-v0"])
def test_zero_correction_drives_as_the_baseline(env_id):
    rows = _drive(env_id, 120, 3, **CALM)
    assert len(rows) >= 60
    for o_p, o_r, r_p, r_r, te_p, te_r in rows:
        np.testing.assert_allclose(o_r, o_p, rtol=1e-5, atol=1e-5)
        assert r_r == pytest.approx(r_p, rel=1e-5, abs=1e-6)  # the reward of the applied controls
        assert te_p == te_r


def test_the_correction_is_added_and_the_sum_clipped():
    env = gym.make("boat_gym/Waypoint-v0", residual="los", **CALM)
    env.reset(seed=1)
    core = env.unwrapped.core
    obs = np.array(core.task.observe(core.world), dtype=np.float64)
    los = make_baseline("los", "boat_gym/Waypoint-v0")
    base = los.act(obs)  # a fresh LOS: the same memory as the env's at its first step
    corr = np.array([[-0.5, 2.0]])
    applied = core.applied_actions(corr)
    np.testing.assert_allclose(applied, np.clip(base + corr, -1.0, 1.0), atol=1e-6)
    assert applied[0, 1] == 1.0 and applied[0, 0] == pytest.approx(base[0, 0] - 0.5, abs=1e-6)
    env.close()


def test_vector_env_resets_clear_the_baseline_memory():
    """Episodes of 25 steps (max_episode_steps): the residual vector env with
    zero corrections follows LOS driving the plain vector env through several
    autoresets, boat for boat (LOS keeps each boat's leg in memory)."""
    kw = dict(num_envs=3, vectorization_mode="vector_entry_point", max_episode_steps=25, **CALM)
    plain = gym.make_vec("boat_gym/Waypoint-v0", **kw)
    res = gym.make_vec("boat_gym/Waypoint-v0", residual="los", **kw)
    los = make_baseline("los", "boat_gym/Waypoint-v0")
    o_p, _ = plain.reset(seed=7)
    o_r, _ = res.reset(seed=7)
    starting = None
    ended = np.zeros(3, dtype=bool)
    resets = 0
    for _ in range(80):
        a = los.act(o_p, episode_start=starting)
        o_p, r_p, te, tr, _ = plain.step(a)
        o_r, r_r, te_r, tr_r, _ = res.step(np.zeros((3, 2), np.float32))
        np.testing.assert_allclose(o_r, o_p, rtol=1e-5, atol=1e-5)
        np.testing.assert_allclose(r_r, r_p, rtol=1e-5, atol=1e-6)
        assert (te == te_r).all() and (tr == tr_r).all()
        starting, ended = ended, te | tr
        resets += int(ended.sum())
    assert resets >= 6
    plain.close()
    res.close()


def test_bad_residual_settings_are_refused_by_name():
    with pytest.raises(ValueError, match="residual='dp' is a baseline of .*StationKeeping"):
        gym.make("boat_gym/Waypoint-v0", residual="dp")
    with pytest.raises(ValueError, match="action_type='continuous'"):
        gym.make("boat_gym/Waypoint-v0", residual="los", action_type="discrete")
    with pytest.raises(ValueError, match="residual must be one of"):
        gym.make("boat_gym/Waypoint-v0", residual="lso")


def test_a_baseline_is_evaluated_without_the_residual():
    """train/evaluate.py: a baseline controller acts alone, even with a
    residual model's env keywords (it is not added to itself)."""
    from train.evaluate import evaluate

    kw = dict(episodes=2, seed=5, n_envs=2, env_id="boat_gym/Waypoint-v0", policy="baseline")
    a = evaluate(None, env_kwargs=dict(CALM), **kw)
    b = evaluate(None, env_kwargs=dict(CALM, residual="los", residual_cost=0.5), **kw)
    assert b["env_kwargs"] == a["env_kwargs"] and "residual" not in b["env_kwargs"]
    assert [e["return"] for e in b["per_episode"]] == pytest.approx(
        [e["return"] for e in a["per_episode"]], rel=1e-6
    )


def test_residual_cost_charges_the_correction():
    """The term ``correction`` = -residual_cost |a|^2 (a the correction), added
    to the task's reward of the applied controls; 0 without a cost; refused
    without a residual baseline."""
    kw = dict(residual="los", **CALM)
    a = gym.make("boat_gym/Waypoint-v0", **kw)
    b = gym.make("boat_gym/Waypoint-v0", residual_cost=0.5, **kw)
    _, info_a = a.reset(seed=2)
    _, info_b = b.reset(seed=2)
    assert info_a["reward_correction"] == info_b["reward_correction"] == 0.0
    rng = np.random.default_rng(0)
    for _ in range(30):
        corr = rng.uniform(-0.6, 0.6, 2).astype(np.float32)
        _, r_a, _, _, info_a = a.step(corr)
        _, r_b, _, _, info_b = b.step(corr)
        cost = -0.5 * float(np.sum(corr.astype(np.float64) ** 2))
        assert info_b["reward_correction"] == pytest.approx(cost, rel=1e-6)
        assert info_a["reward_correction"] == 0.0
        assert r_b == pytest.approx(r_a + cost, rel=1e-6, abs=1e-9)
    a.close()
    b.close()
    with pytest.raises(ValueError, match="residual_cost .* needs a residual baseline"):
        gym.make("boat_gym/Waypoint-v0", residual_cost=0.5)
