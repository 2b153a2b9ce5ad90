"""The multi-boat envs and their evaluation command refuse bad input by
name: missing actions, another task's reset options, scenario values out of
range, bad seeds, stepping out of an episode, invalid actions (naming the
agent, also in the AEC form) and bad command-line flags."""

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("pettingzoo")  # the `multi` extra

from boat_gym import multi
from boat_gym.multi import evaluate as ev
from boat_gym.multi.vector import MultiBoatVectorEnv

CALM = dict(sea_state=0, wake=False)
STARTS = np.array([[0.0, 0.0], [0.0, 30.0]])
GOALS = STARTS + [60.0, 0.0]
ACT = np.array([1.0, 0.0], np.float32)


@pytest.fixture(scope="module")
def crossing():
    e = multi.parallel_env("crossing", num_boats=2, **CALM)
    yield e
    e.close()


@pytest.fixture(scope="module")
def race():
    e = multi.parallel_env("race", num_boats=2, max_cycles=3, **CALM)
    yield e
    e.close()


@pytest.fixture(scope="module")
def vec():
    e = MultiBoatVectorEnv("race", num_worlds=2, num_boats=1, **CALM)
    yield e
    e.close()


# ------------------------------------------------------------- 1 missing actions
def test_step_refuses_missing_live_agents(crossing):
    crossing.reset(seed=0)
    t0 = crossing.world.time.copy()
    with pytest.raises(ValueError, match=r"actions missing for live agent\(s\) \['boat_1'\]"):
        crossing.step({"boat_0": ACT})
    with pytest.raises(ValueError, match=r"missing for live agent\(s\) \['boat_0', 'boat_1'\]"):
        crossing.step({})
    np.testing.assert_array_equal(crossing.world.time, t0)  # nothing simulated
    crossing.step({"boat_0": ACT, "boat_1": ACT})


# ------------------------------------------------------- 2 another task's options
def test_reset_refuses_the_other_tasks_scenario_options(crossing, race, vec):
    with pytest.raises(ValueError, match=r"\['buoys'\] not read by the crossing task.*race task"):
        crossing.reset(seed=0, options={"buoys": [[0.0, 0.0]]})
    with pytest.raises(ValueError, match=r"\['starts', 'goals'\] not read by the race task"):
        race.reset(seed=0, options={"starts": STARTS, "goals": GOALS})
    with pytest.raises(ValueError, match=r"'speeds' is the crossing task's"):
        vec.reset(seed=0, options={"speeds": [1.0]})


# ---------------------------------------------------------- 3 scenario values
@pytest.mark.parametrize(
    "opts, match",
    [
        ({"speeds": [1e6, 0.0]}, r"reset option speeds\[0\] must be in \[0, 30\] m/s"),
        ({"speeds": [0.0, -1e6]}, r"reset option speeds\[1\] must be in \[0, 30\] m/s"),
        ({"starts": STARTS + [1e5, 0.0]}, r"reset option starts\[0\] must lie within area_radius"),
        ({"goals": GOALS + [0.0, 1e9]}, r"reset option goals\[0\] must lie within area_radius"),
        ({"starts": np.zeros((2, 2))}, r"boats 0 and 1 start 0 m apart.*min_separation \(10 m\)"),
        ({"starts": [[0, 0], [0, 5]]}, r"start 5 m apart, closer than min_separation"),
    ],
)
def test_crossing_scenario_values_are_checked(crossing, opts, match):
    with pytest.raises(ValueError, match=match):
        crossing.reset(seed=0, options={"starts": STARTS, "goals": GOALS, **opts})
    crossing.reset(seed=0, options={"starts": STARTS, "goals": GOALS, "speeds": [30.0, 0.0]})


@pytest.mark.parametrize(
    "buoys, match",
    [
        (np.full((4, 2), 1e9), r"reset option buoys\[0\] must lie within area_radius \(250 m\)"),
        ("abc", r"reset option buoys must be finite numbers of shape \(4, 2\).*got 'abc'"),
        ([["a", "b"]] * 4, r"reset option buoys must be finite numbers of shape \(4, 2\)"),
    ],
)
def test_race_buoys_are_checked(race, buoys, match):
    with pytest.raises(ValueError, match=match):
        race.reset(seed=0, options={"buoys": buoys})


# ------------------------------------------------------------------- 4 seeds
@pytest.mark.parametrize("seed", [1.5, True, "a", -1, np.float64(1.0), [1]])
def test_parallel_env_refuses_bad_seeds(race, seed):
    with pytest.raises(ValueError, match=r"seed must be None or an int >= 0, got"):
        race.reset(seed=seed)


def test_parallel_env_takes_numpy_int_seeds(race):
    a, _ = race.reset(seed=np.int64(3))
    b, _ = race.reset(seed=3)
    np.testing.assert_array_equal(a["boat_0"], b["boat_0"])


@pytest.mark.parametrize(
    "seed, match",
    [
        (1.5, r"seed must be None, an int >= 0 or a list of 2 ints"),
        (True, r"seed must be None, an int >= 0 or a list of 2 ints"),
        ("a", r"seed must be None, an int >= 0 or a list of 2 ints"),
        (-1, r"seed must be None, an int >= 0 or a list of 2 ints"),
        ([1], r"a list of 2 ints >= 0 or None \(one per world\), got 1 entries"),
        ([1, "a"], r"seed\[1\] must be None or an int >= 0, got 'a'"),
        ([1.5, 2], r"seed\[0\] must be None or an int >= 0, got 1.5"),
    ],
)
def test_vector_env_refuses_bad_seeds(vec, seed, match):
    with pytest.raises(ValueError, match=match):
        vec.reset(seed=seed)


def test_vector_env_takes_numpy_and_per_world_seeds(vec):
    a, _ = vec.reset(seed=np.int64(4))
    b, _ = vec.reset(seed=[4, np.int64(5)])
    np.testing.assert_array_equal(a, b)
    vec.reset(seed=[None, 5])


# ------------------------------------------------- 5 stepping out of an episode
def test_step_before_reset_and_after_the_episode():
    e = multi.parallel_env("race", num_boats=2, max_cycles=2, **CALM)
    with pytest.raises(gym.error.ResetNeeded, match="before reset"):
        e.step({})
    np.testing.assert_array_equal(e.world.time, 0.0)  # nothing simulated
    e.reset(seed=0)
    for _ in range(2):
        e.step({a: ACT for a in e.agents})
    assert e.agents == []
    t = e.world.time.copy()
    with pytest.raises(gym.error.ResetNeeded, match=r"the episode is over.*\['boat_0'\]"):
        e.step({"boat_0": ACT})
    # SuperSuit's black_death_v3 steps once more with no actions: nothing happens
    assert e.step({}) == ({}, {}, {}, {}, {})
    np.testing.assert_array_equal(e.world.time, t)
    e.close()


# --------------------------------------------------- 6 actions name the agent
def test_invalid_action_names_the_agent(crossing):
    crossing.reset(seed=0)
    with pytest.raises(ValueError, match=r"agent 'boat_1': action must be finite"):
        crossing.step({"boat_0": ACT, "boat_1": [np.nan, 0.0]})
    with pytest.raises(ValueError, match=r"agent 'boat_0': action must have shape \(2,\)"):
        crossing.step({"boat_0": [1.0], "boat_1": ACT})


def test_aec_form_checks_an_action_at_its_agents_step():
    e = multi.env("race", num_boats=2, max_cycles=5, **CALM)
    e.reset(seed=0)
    assert e.agent_selection == "boat_0"
    with pytest.raises(ValueError, match=r"agent 'boat_0': action must be finite"):
        e.step(np.array([np.nan, 0.0], np.float32))
    assert e.agent_selection == "boat_0"  # still boat 0's turn
    e.step(ACT)
    e.step(ACT)
    assert e.agent_selection == "boat_0"  # one parallel step done
    e.close()


# ------------------------------------------------------- 7, 8 the command line
@pytest.fixture
def no_simulation(monkeypatch):
    """main's evaluation stubbed out: the calls it would make."""
    calls = []

    def stub(policy, task, k, episodes, num_worlds, seed, **kw):
        calls.append((task, k))
        raise SystemExit(99)

    monkeypatch.setattr(ev, "evaluate", stub)
    monkeypatch.setattr(ev, "load_sb3_policy", lambda path: ev.scripted_policy)
    return calls


def _run(argv, capsys) -> tuple[int, str]:
    with pytest.raises(SystemExit) as exc:
        ev.main(argv)
    return exc.value.code, capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--episodes", "0"], "--episodes must be an int >= 1, got 0"),
        (["--num-worlds", "0"], "--num-worlds must be an int >= 1, got 0"),
        (["--seed", "-1"], "--seed must be an int >= 0, got -1"),
        (["--num-boats", "7"], "--num-boats must be in [2, 6] for the crossing task, got 7"),
        (["--task", "race", "--num-boats", "9"], "must be in [1, 8] for the race task"),
        (["--model", "/nonexistent"], "--model must be an SB3 run folder holding model.zip"),
        (["--output", "/nonexistent/dir/x.json"], "the folder /nonexistent/dir does not exist"),
    ],
)
def test_bad_flags_are_usage_errors_before_any_simulation(argv, match, capsys, no_simulation):
    code, err = _run(argv, capsys)
    assert code == 2 and match in err
    assert no_simulation == []


def _run_folder(path, env_id: str):
    path.mkdir()
    (path / "model.zip").write_bytes(b"")
    (path / "config.yaml").write_text(f"{env_id}:\n  env_kwargs:\n    num_boats: 3\n")
    return str(path)


def test_model_task_comes_from_the_runs_config(tmp_path, capsys, no_simulation):
    run = _run_folder(tmp_path / "run", "boat_gym/multi/race")
    assert ev.model_task(run) == "race"
    code, err = _run(["--model", run, "--task", "crossing"], capsys)
    assert code == 2 and "--task crossing contradicts the --model run" in err
    assert "trained on the race task" in err and no_simulation == []
    # without --task the run's task, with its number of boats
    assert _run(["--model", run], capsys)[0] == 99
    assert _run(["--model", run, "--task", "race"], capsys)[0] == 99
    assert no_simulation == [("race", 3), ("race", 3)]
    other = _run_folder(tmp_path / "single", "boat_gym/Waypoint-v0")
    code, err = _run(["--model", other], capsys)
    assert code == 2 and "not a multi-boat task" in err


def test_evaluate_refuses_zero_worlds_and_a_negative_seed():
    with pytest.raises(ValueError, match=r"num_worlds must be an int >= 1, got 0"):
        ev.evaluate(ev.scripted_policy, "race", num_boats=1, episodes=1, num_worlds=0)
    with pytest.raises(ValueError, match=r"seed must be an int >= 0, got -1"):
        ev.evaluate(ev.scripted_policy, "race", num_boats=1, episodes=1, seed=-1)


def test_vector_env_step_before_reset_raises_reset_needed():
    venv = MultiBoatVectorEnv("crossing", num_worlds=2, num_boats=2, sea_state=0, wake=False)
    with pytest.raises(gym.error.ResetNeeded, match="before reset"):
        venv.step(np.zeros((4, 2)))
    venv.reset(seed=0)
    venv.step(np.zeros((4, 2)))
    venv.close()
