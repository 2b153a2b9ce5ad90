"""Batched training: the M x K vector env, the SB3 adapter, SuperSuit, the
evaluation of the scripted baseline."""

import numpy as np
import pytest

pytest.importorskip("pettingzoo")  # the `multi` extra

from boat_gym import multi
from boat_gym.multi.evaluate import evaluate, scripted_policy
from boat_gym.multi.sb3 import make_multi_sb3_vec_env
from boat_gym.multi.vector import MultiBoatVectorEnv


def test_world_m_of_the_vector_env_is_the_parallel_env_seeded_seed_plus_m():
    venv = MultiBoatVectorEnv("crossing", num_worlds=3, num_boats=2, sea_state=3)
    obs, _ = venv.reset(seed=10)
    penv = multi.parallel_env("crossing", num_boats=2, sea_state=3)
    pobs, _ = penv.reset(seed=12)
    np.testing.assert_allclose(obs[4:6], np.stack([pobs["boat_0"], pobs["boat_1"]]), atol=1e-5)
    for _ in range(20):
        a = scripted_policy(obs)
        obs, *_ = venv.step(a)
        pobs, *_ = penv.step({"boat_0": a[4].astype(np.float32), "boat_1": a[5].astype(np.float32)})
    np.testing.assert_allclose(obs[4:6], np.stack([pobs["boat_0"], pobs["boat_1"]]), atol=1e-3)
    # the worlds are independent seas: world 0 differs
    assert np.abs(obs[0] - obs[4]).max() > 1e-3


def test_sb3_adapter_pads_agents_that_are_out_until_their_world_resets():
    env = make_multi_sb3_vec_env("race", 4, num_boats=2, seed=0, max_cycles=30, sea_state=0)
    obs = env.reset()
    assert obs.shape == (4, env.observation_space.shape[0])
    venv = env.venv
    lengths, padding_seen = [], False
    for t in range(65):
        act = np.tile([1.0, 0.0], (4, 1))
        if t == 3:  # put agent 1 (world 0) out by hand: padding from now on
            venv.core.alive[1] = False
            venv.core.park([1])
        obs, rew, done, infos = env.step(act)
        if 3 < t < 29:
            assert np.all(obs[1] == 0.0) and rew[1] == 0.0 and infos[1]["padding"]
            padding_seen = True
        for i, d in enumerate(infos):
            if "episode" in d:
                lengths.append((i, d["episode"]["l"]))
        if t == 29:  # every world is truncated after 30 steps
            assert done.all()
            assert all(d.get("TimeLimit.truncated") for d in infos)
            assert "episode" not in infos[1]  # padding is no episode
    assert padding_seen
    assert (0, 30) in lengths and (2, 30) in lengths and (3, 30) in lengths
    assert (1, 30) not in lengths


def test_ppo_learns_a_few_steps_on_the_adapter():
    import torch
    from stable_baselines3 import PPO

    env = make_multi_sb3_vec_env("crossing", 4, num_boats=2, seed=0, sea_state=0)
    model = PPO("MlpPolicy", env, n_steps=16, batch_size=32, n_epochs=1, seed=0, device="cpu")
    before = [p.detach().clone() for p in model.policy.parameters()]
    model.learn(64)
    assert model.num_timesteps == 64  # one rollout: 16 steps of the 4 agents
    after = list(model.policy.parameters())
    # the update ran on the adapter's batch: every parameter tensor moved
    # (two minibatches of 32), and none became NaN
    assert all(not torch.equal(x, y) for x, y in zip(before, after, strict=True))
    assert all(bool(torch.isfinite(y).all()) for y in after)
    assert model.logger.name_to_value["train/n_updates"] == 1


def test_supersuit_black_death_and_vector_constructors():
    import supersuit as ss

    env = ss.black_death_v3(multi.parallel_env("crossing", num_boats=2, max_cycles=20, sea_state=0))
    v = ss.pettingzoo_env_to_vec_env_v1(env)
    v = ss.concat_vec_envs_v1(v, 2, num_cpus=0, base_class="stable_baselines3")
    obs = v.reset()
    assert obs.shape == (4, 38)
    for _ in range(25):
        obs, rew, done, _ = v.step(np.zeros((4, 2), np.float32))
    assert obs.shape == (4, 38) and np.all(np.isfinite(obs))


def test_scripted_baseline_finishes_a_solo_race_and_evaluation_counts():
    res = evaluate(
        scripted_policy, "race", num_boats=1, episodes=2, num_worlds=2, seed=0, sea_state=0
    )
    assert res["success_without_collision"] == 1.0
    assert res["collisions_per_episode"] == 0.0
    assert 50 < res["mean_episode_steps"] < 700
    # every world gives its share of the episodes, and the intervals hold the figures
    assert [e["world"] for e in res["per_episode"]] == [0, 1]
    assert res["success_without_collision_ci95"] == [1.0, 1.0]
    assert res["collisions_per_episode_ci95"] == [0.0, 0.0]
    # the baseline runs at full throttle all the way: the top bin, no change
    assert res["throttle_histogram"]["fraction"][-1] == 1.0
    assert res["throttle_change_per_step_mean"] == 0.0
    with pytest.raises(ValueError, match="episodes"):
        evaluate(scripted_policy, "race", episodes=0)


def test_evaluation_episodes_do_not_depend_on_the_number_of_worlds():
    """World episode k is seeded seed + k whichever world runs it: 3 episodes
    on 1, 2 or 3 worlds give the same episodes (their counts; the lengths
    within a step, for the last bits of the floats)."""
    runs = [
        evaluate(scripted_policy, "race", num_boats=2, episodes=3, num_worlds=w, seed=5,
                 sea_state=0)["per_episode"]
        for w in (1, 2, 3)
    ]  # fmt: skip
    assert [e["episode"] for e in runs[0]] == [0, 1, 2]
    assert [e["world"] for e in runs[0]] == [0, 0, 0]
    assert [e["world"] for e in runs[2]] == [0, 1, 2]
    for other in runs[1:]:
        for a, b in zip(runs[0], other, strict=True):
            assert a["ok"] == b["ok"] and a["collided"] == b["collided"]
            assert abs(a["steps"] - b["steps"]) <= 1
    # and the episodes differ from one another (the seeds reach the worlds)
    assert len({e["steps"] for e in runs[0]}) > 1


def test_bootstrap_interval_of_a_mean_and_of_a_ratio():
    from boat_gym.multi.evaluate import bootstrap_ci

    assert bootstrap_ci(np.full(20, 3.0)) == [3.0, 3.0]
    # a ratio of sums, not a mean of ratios: 1 / 4 in every episode
    assert bootstrap_ci(np.ones(30), np.full(30, 4.0)) == [0.25, 0.25]
    # 0/1 outcomes, half of them 1: the interval is about +-1.96 sqrt(0.25 / n)
    x = np.tile([0.0, 1.0], 200)
    lo, hi = bootstrap_ci(x)
    half = 1.96 * np.sqrt(0.25 / len(x))
    assert lo < 0.5 < hi
    assert abs((hi - lo) / 2 - half) < 0.2 * half
    with pytest.raises(ValueError, match="num and den"):
        bootstrap_ci(np.ones(3), np.ones(4))
    with pytest.raises(ValueError, match="level"):
        bootstrap_ci(np.ones(3), level=1.5)


def test_paired_difference_resamples_the_episodes_together():
    """The policy-less-baseline figures over shared world episodes: their
    interval is of the difference, narrower than either record's when the
    episodes' difficulty is shared."""
    from boat_gym.multi.evaluate import bootstrap_ci, paired_difference

    rng = np.random.default_rng(0)
    hard = rng.integers(0, 5, size=200)  # boats of 4 an episode's difficulty lets arrive
    ok_b = np.minimum(hard, 4)
    ok_p = np.minimum(ok_b + (rng.uniform(size=200) < 0.3), 4)  # one more in 30%

    def record(ok, collided):
        per = [{"episode": k, "ok": int(o), "collided": int(c)}
               for k, (o, c) in enumerate(zip(ok, collided, strict=True))]  # fmt: skip
        return {"seed": 7, "num_boats": 4, "per_episode": per}

    zero = np.zeros(200, int)
    d = paired_difference(record(ok_p, zero), record(ok_b, 2 * (hard == 0)))
    assert d["success_without_collision"] == pytest.approx((ok_p - ok_b).sum() / 800)
    lo, hi = d["success_without_collision_ci95"]
    assert 0.0 < lo < d["success_without_collision"] < hi
    lo_b, hi_b = bootstrap_ci(ok_b.astype(float), np.full(200, 4.0))
    assert hi - lo < 0.5 * (hi_b - lo_b)
    assert d["collisions_per_episode"] == pytest.approx(-np.mean(hard == 0))
    same = paired_difference(record(ok_b, zero), record(ok_b, zero))
    assert same["success_without_collision_ci95"] == [0.0, 0.0]
    other = record(ok_b, zero)
    other["seed"] = 8
    with pytest.raises(ValueError, match="same world episodes"):
        paired_difference(record(ok_b, zero), other)


def test_head_on_on_one_line_is_a_collision_for_the_scripted_baseline():
    venv = MultiBoatVectorEnv("crossing", num_worlds=1, num_boats=2, sea_state=0, wake=False)
    starts = np.array([[0.0, 0.0], [60.0, 0.0]])
    obs, _ = venv.reset(
        seed=0, options={"starts": starts, "goals": starts[::-1], "speeds": [3.0, 3.0]}
    )
    for _ in range(200):
        obs, _, term, _, info, _, reset = venv.step(scripted_policy(obs))
        if term.any():
            break
    assert list(info["termination_reason"]) == ["collision", "collision"]
    assert reset[0]  # both out: the world restarts


def test_avoiding_baseline_collides_less_and_arrives_more_than_the_blind_one():
    """``avoiding_policy`` against the goal-seeking baseline on the same 12
    seeded world episodes of 4 boats (the task's own scenarios; seeds 500
    on, not those it was tuned on). Over 100 episodes (seed 10000) they
    measured 0.14 against 1.26 collisions per episode and 0.875 against 0.37
    success; the bounds leave room for 12 episodes' scatter."""
    from boat_gym.multi.evaluate import avoiding_policy

    kw = dict(task="crossing", num_boats=4, episodes=12, num_worlds=12, seed=500)
    avoid = evaluate(avoiding_policy, **kw)
    blind = evaluate(scripted_policy, **kw)
    assert avoid["collisions_per_episode"] <= 0.5
    assert blind["collisions_per_episode"] >= 0.75
    assert avoid["success_without_collision"] >= 0.7
    assert avoid["success_without_collision"] >= blind["success_without_collision"] + 0.25


def test_residual_avoid_adds_the_avoiding_baseline_to_the_actions():
    """``residual="avoid"``: zero actions drive the boats as the avoiding
    baseline drives the plain env; other actions are added to it, clipped."""
    from boat_gym.multi.evaluate import avoiding_policy

    kw = dict(num_worlds=2, num_boats=4, sea_state=0, wake=False)
    res = MultiBoatVectorEnv("crossing", residual="avoid", **kw)
    plain = MultiBoatVectorEnv("crossing", **kw)
    o_res, _ = res.reset(seed=3)
    o_plain, _ = plain.reset(seed=3)
    for _ in range(60):
        o_res, *_ = res.step(np.zeros((8, 2)))
        o_plain, *_ = plain.step(avoiding_policy(o_plain))
    np.testing.assert_allclose(o_res, o_plain, atol=1e-5)
    base = avoiding_policy(o_res)
    # the action term costs the correction (nothing for zero), not the sum applied
    info = res.step(np.zeros((8, 2)))[4]
    assert np.all(info["reward_action"] == 0.0)
    base = avoiding_policy(res.core.observations())
    extra = np.tile([[-0.3, 0.8]], (8, 1))
    world, sent = res.core.world, []
    set_controls = world.set_controls
    world.set_controls = lambda t, r: (sent.append(np.stack([t, r], 1)), set_controls(t, r))
    live = res.core.alive.copy()
    res.step(extra)
    assert live.any()
    np.testing.assert_allclose(sent[0][live], np.clip(base + extra, -1.0, 1.0)[live], atol=1e-6)
    live = res.core.alive.copy()
    info = res.step(extra)[4]
    cost = res.core.spec.task.action_cost * 0.73  # 0.3^2 + 0.8^2
    np.testing.assert_allclose(info["reward_action"][live], -cost)
    with pytest.raises(ValueError, match="residual"):
        MultiBoatVectorEnv("crossing", residual="los", **kw)


def test_avoiding_baseline_refuses_other_observations():
    from boat_gym.multi.evaluate import avoiding_policy

    with pytest.raises(ValueError, match="num_neighbors"):
        avoiding_policy(np.zeros((2, 17 + 7 * 3)), num_neighbors=2)
    with pytest.raises(ValueError, match="crossing"):
        avoiding_policy(np.zeros((2, 20 + 7 * 3)))  # a race observation
    # bound to an env's layout: 9 entries a neighbour with neighbor_cpa
    from boat_gym.multi.evaluate import avoiding_policy_for

    venv = MultiBoatVectorEnv(
        "crossing", num_worlds=1, num_boats=3, num_neighbors=2, neighbor_cpa=True, sea_state=0
    )
    obs, _ = venv.reset(seed=0)
    act = avoiding_policy_for({"num_neighbors": 2, "neighbor_cpa": True})(obs)
    assert act.shape == (3, 2) and np.all(np.abs(act) <= 1.0)
    with pytest.raises(ValueError, match="fields=7"):
        avoiding_policy_for({"num_neighbors": 2})(obs)


def test_ppo_config_loads_and_builds_the_shared_policy_env():
    from pathlib import Path

    from stable_baselines3 import PPO

    from train.common import load_config, ppo_kwargs

    path = Path(__file__).resolve().parents[2] / "configs" / "ppo" / "multi_crossing.yaml"
    env_id, hp = load_config(path)
    assert env_id == "boat_gym/multi/crossing"
    kw = dict(hp["env_kwargs"])
    k = kw.pop("num_boats")
    assert hp["n_envs"] % k == 0
    env = make_multi_sb3_vec_env(env_id, 2 * k, num_boats=k, seed=0, sea_state=0, **kw)
    assert env.num_envs == 2 * k
    args = ppo_kwargs(hp)
    model = PPO(env=env, **{**args, "n_steps": 8, "batch_size": 16})
    assert model.n_envs == 2 * k


def test_a_scripted_baseline_is_evaluated_without_the_residual_keyword():
    from boat_gym.multi.evaluate import scripted_env_kwargs

    kw = {"residual": "avoid", "neighbor_cpa": True, "action_cost": 0.5}
    assert scripted_env_kwargs(kw) == {"neighbor_cpa": True, "action_cost": 0.5}
    assert kw["residual"] == "avoid"  # the caller's mapping is left as it was
    assert scripted_env_kwargs({}) == {}


def test_the_evaluation_records_a_command_the_shell_reruns():
    import shlex

    from boat_gym.multi.evaluate import command_of

    argv = ["--model", "runs/my crossing", "--episodes", "5", "--env-kwargs", "action_cost:0.5"]
    cmd = command_of(argv)
    assert cmd.startswith("python -m boat_gym.multi.evaluate ")
    assert shlex.split(cmd)[3:] == argv
