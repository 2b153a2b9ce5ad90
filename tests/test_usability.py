"""What a new user hits first: play without a display, stepping before
reset, render() without a mode, typos in keys, the docs of reset and of the
evaluation command."""

import pydoc
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import boat_gym  # noqa: F401
from boat_gym.config import SeaConfig, from_dict
from boat_gym.envs.randomize import RESET_OPTIONS

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
CALM = {"sea_state": 0, "wake": False}


def test_play_without_a_display_says_so_and_exits_2(monkeypatch, capsys):
    pytest.importorskip("pygame")
    from boat_gym.play import main

    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    with pytest.raises(SystemExit) as exc:
        main([])
    assert exc.value.code == 2
    assert "no display" in capsys.readouterr().err


def test_vector_env_step_before_reset_raises():
    venv = gym.make_vec(
        "boat_gym/Waypoint-v0", num_envs=2, vectorization_mode="vector_entry_point", **CALM
    )
    u = venv.unwrapped
    with pytest.raises(gym.error.ResetNeeded, match="before reset"):
        venv.step(np.zeros((2, 2)))
    with pytest.raises(gym.error.ResetNeeded, match=r"sub-env\(s\) \[0, 1\] were never reset"):
        u.step_same_step(np.zeros((2, 2)))
    venv.reset(seed=0, options={"reset_mask": np.array([True, False])})
    with pytest.raises(gym.error.ResetNeeded, match=r"\[1\]"):
        venv.step(np.zeros((2, 2)))
    venv.reset(seed=0)
    venv.step(np.zeros((2, 2)))
    venv.close()


def test_render_without_a_render_mode_warns_as_gymnasium():
    from boat_gym.envs.waypoint import WaypointEnv

    env = WaypointEnv(**CALM)
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="without specifying any render mode"):
        assert env.render() is None
    env.close()
    venv = gym.make_vec(
        "boat_gym/Waypoint-v0", num_envs=1, vectorization_mode="vector_entry_point", **CALM
    )
    with pytest.warns(UserWarning, match='render_mode="rgb_array"'):
        assert venv.render() is None
    venv.close()


def test_unknown_keys_suggest_the_closest():
    with pytest.raises(ValueError, match="did you mean 'sea_state'"):
        from_dict(SeaConfig, {"sea_stat": 3})
    with pytest.raises(ValueError, match="did you mean 'wind_speed'"):
        gym.make("boat_gym/Waypoint-v0", wind_sped=3.0)
    with pytest.raises(ValueError) as exc:
        from_dict(SeaConfig, {"zzzz": 1})
    assert "did you mean" not in str(exc.value) and "allowed keys" in str(exc.value)


def test_number_messages_use_the_right_article():
    with pytest.raises(ValueError, match=r"sea_state must be an integer in \[0, 6\]"):
        from_dict(SeaConfig, {"sea_state": "rough"})
    with pytest.raises(ValueError, match=r"wake: map_size must be a number in \(0, 10000\] m"):
        from_dict(SeaConfig, {"wake": {"map_size": "big"}})


@pytest.mark.parametrize("env_id", boat_gym.registration.ENV_IDS)
def test_help_lists_the_reset_options(env_id):
    cls = gym.spec(env_id).entry_point
    mod, name = cls.split(":")
    env_cls = getattr(__import__(mod, fromlist=[name]), name)
    text = pydoc.render_doc(env_cls, renderer=pydoc.plaintext)
    assert "## Reset Options" in text
    for key in (*RESET_OPTIONS, "reset_mask"):
        assert f"| {key} |" in text or f"``{key}``" in text, key


def test_every_evaluate_argument_has_help():
    from train.evaluate import build_parser

    actions = [a for a in build_parser()._actions if a.dest != "help"]
    assert {a.dest for a in actions} >= {"policy", "model", "episodes", "seed", "env", "output"}
    for a in actions:
        assert a.help and len(a.help) > 10, a.dest


def test_older_task_versions_make_without_gymnasiums_out_of_date_notice():
    """Every boat_gym version is a task of its own: making Waypoint-v0 (the
    default task; -v1 is registered) gives no "out of date" notice, while
    an id of another package keeps Gymnasium's."""
    import warnings

    import gymnasium as gym

    from boat_gym.registration import register_envs

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        register_envs()  # its filter goes in front of the "always" above
        gym.make("boat_gym/Waypoint-v0").close()
        gym.make("CartPole-v0").close()
    notices = [str(w.message) for w in caught if "out of date" in str(w.message)]
    assert len(notices) == 1 and "CartPole-v0" in notices[0]
