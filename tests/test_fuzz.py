"""Fuzzing of the env's inputs with hypothesis (benchmarks/fuzz.py has the
strategies and checks; it runs 10,000 examples per property): configs,
YAML files, reset options and actions give a valid run or a ValueError /
TypeError naming the offending key or argument - never a Taichi error, a
crash, a hang or a silent NaN state."""

import numpy as np
import pytest

from benchmarks import fuzz


@pytest.fixture(scope="module")
def sea_env():
    env = fuzz.make_env(sea_state=3, wake=True)
    env.reset(seed=0)
    yield env
    env.close()


@pytest.mark.parametrize(("name", "examples"), [("config", 150), ("yaml", 80)])
def test_fuzz_configs(name, examples):
    counts = fuzz.run_property(name, examples)
    assert sum(counts.values()) >= examples * 0.9
    assert set(counts) <= {"made", "ValueError", "TypeError"}, counts


def test_fuzz_reset_options(sea_env):
    counts = fuzz.run_property("reset_options", 100, sea_env)
    assert counts.get("reset", 0) > 0 and counts.get("ValueError", 0) > 0, counts


def test_fuzz_actions(sea_env):
    counts = fuzz.run_property("actions", 150, sea_env)
    assert counts.get("stepped", 0) > 0 and counts.get("ValueError", 0) > 0, counts


def test_fuzz_valid_configs_run():
    counts = fuzz.run_property("run", 6)
    assert counts == {"ran": sum(counts.values())}


def test_actions_outside_the_box_are_clipped():
    """[5, -7] acts exactly as [1, -1] (same seed, same state)."""
    a, b = fuzz.make_env(sea_state=2, wake=True), fuzz.make_env(sea_state=2, wake=True)
    a.reset(seed=4)
    b.reset(seed=4)
    for _ in range(3):
        oa, ra, *_ = a.step(np.array([5.0, -7.0]))
        ob, rb, *_ = b.step(np.array([1.0, -1.0], np.float32))
    np.testing.assert_array_equal(oa, ob)
    assert ra == rb
    with pytest.raises(ValueError, match=r"action must be finite .* in \[-1, 1\]"):
        a.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match=r"action must be finite"):
        a.step([0.0, np.inf])
    a.close()
    b.close()
