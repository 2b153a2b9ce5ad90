"""Ray RLlib training (``pip install 'boat_gym[ray]'``; skipped without Ray).

Short PPO runs (local Ray, 2 CPUs, sampling in the driver) on Waypoint-v0
and on the 2-boat crossing task: the EnvRunner steps its boats in one
batched World, the trained policy's mean return over fixed seeds beats the
random policy's by a margin, and the checkpoint restores (same actions) and
evaluates.
"""

from __future__ import annotations

import numpy as np
import pytest

ray = pytest.importorskip("ray")
pytest.importorskip("ray.rllib")

import boat_gym  # noqa: E402,F401
import boat_gym.rllib as br  # noqa: E402
from train import rllib_ppo  # noqa: E402
from train.common import TrainedPolicy  # noqa: E402
from train.rllib_evaluate import load_rllib_policy  # noqa: E402

#: an easy, fast setting for the learning tests: calm sea, no wake, short episodes
FAST = {"sea_state": 0, "wake": False}


@pytest.fixture(scope="module")
def local_ray():
    import torch

    torch.set_num_threads(1)
    rllib_ppo.init_ray(num_cpus=2)
    br.register()
    yield
    ray.shutdown()


def _hp(**kw) -> dict:
    base = dict(
        n_timesteps=1e5, num_envs_per_env_runner=16, train_batch_size=1024, minibatch_size=256,
        num_epochs=8, lr=1e-3, fcnet_hiddens=[32, 32],
    )  # fmt: skip
    base.update(kw)
    return rllib_ppo.validate(base)


class _Random(TrainedPolicy):
    """Uniform random actions in [-1, 1]^2 (seeded)."""

    def __init__(self, env_id, seed=0):
        super().__init__(None, None, env_id, {})
        self.rng = np.random.default_rng(seed)

    def act(self, obs, deterministic=True):
        return self.rng.uniform(-1.0, 1.0, (len(obs), 2)).astype(np.float32)


def _train(env_id, hp, iters, tmp_path):
    algo = rllib_ppo.build_config(env_id, hp).build_algo()
    try:
        for _ in range(iters):
            algo.train()
        world = br.vector_world(algo.env_runner.env)
        ckpt = tmp_path / "run" / "checkpoint"
        algo.save_to_path(str(ckpt.resolve()))
        from train.common import save_config

        save_config(tmp_path / "run" / "config.yaml", env_id, hp)
        module = algo.get_module(
            "default_policy" if not env_id.startswith("boat_gym/multi/") else br.SHARED_MODULE
        )
        return world, module, tmp_path / "run"
    finally:
        algo.stop()


def _same_actions(module, policy, obs):
    """The restored policy acts as the trained module does (deterministic: the mean)."""
    import torch

    x = policy.normalize(obs)
    with torch.no_grad():
        logits = module.forward_inference({"obs": torch.from_numpy(x)})["action_dist_inputs"]
    expect = np.clip(logits.numpy()[:, :2], -1, 1)
    np.testing.assert_allclose(policy.act(obs), expect, rtol=1e-5, atol=1e-6)


# ---------------------------------------------------------------- adapters (no training)
def test_vector_env_creator_is_native():
    env = br.make_vector_env("boat_gym/Waypoint-v0", {"num_envs": 3, **FAST})
    try:
        from boat_gym.envs.vector import BoatVectorEnv

        assert isinstance(env.unwrapped, BoatVectorEnv)
        env.reset(seed=0)
        assert br.vector_world(env).num_boats == 3
        assert env.unwrapped.max_episode_steps == 600  # the registered time limit
    finally:
        env.close()
    with pytest.raises(ValueError, match="env_id"):
        br.make_vector_env("CartPole-v1")


def test_multi_agent_env_api():
    env = br.BoatMultiAgentEnv("crossing", num_worlds=2, num_boats=2, max_cycles=5, **FAST)
    try:
        obs, infos = env.reset(seed=3)
        assert (
            sorted(obs)
            == sorted(env.possible_agents)
            == sorted(["w0_boat_0", "w0_boat_1", "w1_boat_0", "w1_boat_1"])
        )
        assert br.vector_world(env).num_boats == 4  # 2 worlds x 2 boats in one World
        assert all(o.shape == env.observation_spaces[a].shape for a, o in obs.items())
        for _t in range(5):
            act = {a: np.zeros(2, np.float32) for a in env.agents}
            obs, rew, term, trunc, info = env.step(act)
            assert set(rew) == set(act)
        assert trunc["__all__"] or term["__all__"]  # max_cycles 5 ends every boat's episode
        assert env.agents == []
        with pytest.raises(ValueError, match="not in the episode"):
            env.step({"w0_boat_0": np.zeros(2)})
    finally:
        env.close()
    with pytest.raises(ValueError, match="num_worlds"):
        br.BoatMultiAgentEnv("crossing", num_worlds=0, num_boats=2)
    one = br.BoatMultiAgentEnv("crossing", num_worlds=1, num_boats=3)
    assert one.possible_agents == ["boat_0", "boat_1", "boat_2"]  # the PettingZoo names
    one.close()


def test_policy_mapping_and_config_validation():
    assert br.policy_mapping("shared")("w3_boat_1") == br.SHARED_MODULE
    assert br.policy_mapping("per_boat")("w3_boat_1") == "boat_1"
    assert br.policy_mapping("per_boat")("boat_0") == "boat_0"
    with pytest.raises(ValueError, match="policies"):
        br.policy_mapping("each")
    with pytest.raises(ValueError, match="unknown key"):
        rllib_ppo.validate({"n_timesteps": 10, "n_envs": 4})
    with pytest.raises(ValueError, match="minibatch_size"):
        rllib_ppo.validate({"n_timesteps": 10, "train_batch_size": 64, "minibatch_size": 128})
    with pytest.raises(ValueError, match="lr"):
        rllib_ppo.validate({"n_timesteps": 10, "lr": -1})
    assert rllib_ppo._lr("lin_3e-4", 1000) == [[0, 3e-4], [1000, 0.0]]


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"save_freq": 0}, "--save-freq must be an integer >= 1, got 0"),
        ({"threads": 0}, "--threads must be an integer >= 1, got 0"),
        ({"eval_n_envs": 0}, "--eval-n-envs must be an integer >= 1, got 0"),
        ({"n_timesteps": 0}, "--n-timesteps must be a number >= 1, got 0"),
        ({"eval_episodes": -1}, "--eval-episodes must be an integer >= 0, got -1"),
    ],
)
def test_train_refuses_bad_arguments_before_writing_anything(kwargs, match, tmp_path):
    out = tmp_path / "run"
    with pytest.raises(ValueError, match=match):
        rllib_ppo.train(config="configs/rllib/waypoint.yaml", output=out, **kwargs)
    assert not out.exists()


def test_configs_load():
    from pathlib import Path

    files = sorted(Path(rllib_ppo.REPO_ROOT, "configs", "rllib").glob("*.yaml"))
    ids = {rllib_ppo.load_rllib_config(f)[0] for f in files}
    assert ids >= set(boat_gym.registration.ENV_IDS) | {"boat_gym/multi/crossing"}


# ---------------------------------------------------------------- training
def test_ppo_waypoint_learns_restores_and_evaluates(local_ray, tmp_path):
    from train.evaluate import evaluate

    env_kwargs = {**FAST, "max_episode_steps": 100}
    hp = _hp(env_kwargs=env_kwargs)
    world, module, run = _train("boat_gym/Waypoint-v0", hp, 14, tmp_path)
    # the EnvRunner's env: one World of the 16 boats (the native vector env)
    assert world.num_boats == 16
    policy = load_rllib_policy(run)
    obs = np.random.default_rng(0).normal(size=(8, module.observation_space.shape[0])) * 3
    obs = obs.astype(np.float32)
    _same_actions(module, policy.model, obs)
    kw = dict(
        episodes=16, seed=500, n_envs=16, env_id="boat_gym/Waypoint-v0", env_kwargs=env_kwargs
    )
    trained = evaluate(policy, **kw)
    rand = evaluate(_Random("boat_gym/Waypoint-v0"), **kw)
    # random: about 3; trained policies measured 13-27 after 10-15 iterations
    # (metres of progress towards the waypoint)
    assert trained["return_mean"] > rand["return_mean"] + 5.0, (
        trained["return_mean"],
        rand["return_mean"],
    )
    assert trained["episodes"] == 16 and len(trained["per_episode"]) == 16


def _multi_return(act, seeds, num_boats=2, max_cycles=100):
    """Mean per-boat return of world episodes of the crossing task, one per seed."""
    from boat_gym.multi.vector import MultiBoatVectorEnv

    env = MultiBoatVectorEnv("crossing", len(seeds), num_boats, max_cycles, **FAST)
    try:
        obs, _ = env.reset(seed=list(seeds))
        total = np.zeros(env.num_agents)
        done = np.zeros(env.M, dtype=bool)
        for _ in range(max_cycles):
            alive = env.alive
            obs, rew, term, trunc, info, final, world_reset = env.step(act(obs))
            total += np.where(alive & ~np.repeat(done, num_boats), rew, 0.0)
            done |= world_reset
            if done.all():
                break
        return float(total.mean())
    finally:
        env.close()


def test_ppo_two_boat_crossing_learns_restores_and_evaluates(local_ray, tmp_path):
    env_kwargs = {**FAST, "num_worlds": 8, "num_boats": 2, "max_cycles": 100}
    hp = _hp(env_kwargs=env_kwargs)
    world, module, run = _train("boat_gym/multi/crossing", hp, 10, tmp_path)
    assert world.num_boats == 16  # 8 worlds x 2 boats in the EnvRunner's one World
    policy = load_rllib_policy(run)
    obs = np.random.default_rng(0).normal(size=(4, module.observation_space.shape[0]))
    _same_actions(module, policy.model, obs.astype(np.float32))
    seeds = range(700, 716)  # 16 world episodes
    rng = np.random.default_rng(0)
    trained = _multi_return(lambda o: policy.act(o), seeds)
    rand = _multi_return(lambda o: rng.uniform(-1, 1, (len(o), 2)), seeds)
    # random: about 20 (the boats start under way towards their goals);
    # trained policies measured 28-33 after 6-14 iterations
    assert trained > rand + 4.0, (trained, rand)
