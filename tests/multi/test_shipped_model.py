"""The shipped shared crossing policy (models/multi_crossing) loads and
drives the env it was trained on, and its evaluation record is complete."""

import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pettingzoo")  # the `multi` extra
pytest.importorskip("stable_baselines3")  # the `train` extra

MODEL = Path(__file__).resolve().parents[2] / "models" / "multi_crossing"


def _shipped():
    if not (MODEL / "model.zip").is_file():
        pytest.skip("no shipped model under models/multi_crossing")


def test_shipped_multi_crossing_policy_loads_and_steps_the_env():
    _shipped()
    from boat_gym.multi.evaluate import load_sb3_policy, model_env_kwargs
    from boat_gym.multi.vector import MultiBoatVectorEnv
    from train.common import load_config, load_policy

    env_id, hp = load_config(MODEL / "config.yaml")
    assert env_id == "boat_gym/multi/crossing"
    kw = model_env_kwargs(str(MODEL))
    assert kw == hp["env_kwargs"]
    k = int(kw.pop("num_boats"))
    trained = load_policy(MODEL, env_id=env_id)  # refuses another env id
    venv = MultiBoatVectorEnv("crossing", num_worlds=2, num_boats=k, **kw)
    assert trained.model.observation_space.shape == (venv.obs_dim,)
    act = load_sb3_policy(str(MODEL))
    obs, _ = venv.reset(seed=0)
    x0 = venv.core.world.position()[:, :2].copy()
    for _ in range(20):
        a = act(obs)
        assert a.shape == (2 * k, 2) and np.all(np.abs(a) <= 1.0)
        np.testing.assert_allclose(trained.act(obs), a, atol=1e-5)
        obs, reward, *_ = venv.step(a)
        assert np.all(np.isfinite(obs)) and np.all(np.isfinite(reward))
    # 2 s under way: every boat has moved (they start at 2-3 m/s)
    moved = np.linalg.norm(venv.core.world.position()[:, :2] - x0, axis=1)
    assert np.all(moved > 2.0)
    venv.close()
    # an env of other observations is refused with the reason
    other = dict(kw, neighbor_cpa=not kw.get("neighbor_cpa", False))
    venv = MultiBoatVectorEnv("crossing", num_worlds=1, num_boats=k, **other)
    obs, _ = venv.reset(seed=0)
    with pytest.raises(ValueError, match="observation entries"):
        act(obs)
    venv.close()


def test_shipped_multi_crossing_evaluation_record():
    _shipped()
    rec = json.loads((MODEL / "eval.json").read_text())
    assert rec["task"] == "crossing" and rec["num_boats"] == 4 and rec["episodes"] == 100
    base = rec["baseline"]
    for r in (rec, base):
        for key in (
            "success_without_collision",
            "collisions_per_episode",
            "colregs_violations_per_encounter",
        ):
            lo, hi = r[key + "_ci95"]
            assert lo <= r[key] <= hi
    assert len(rec["per_episode"]) == 100
