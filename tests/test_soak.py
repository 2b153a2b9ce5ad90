"""A short soak (benchmarks/soak.py): 20,000 random-action boat-steps over
every task, calm and randomised (0-6) seas, wake on and off, in the vector
env and single envs, with random reset options."""

from benchmarks.soak import soak


def test_soak_20k_steps():
    rep = soak(steps=20_000, rounds=2, num_envs=16, single_fraction=0.1, seed=1)
    assert rep["boat_steps"] >= 20_000  # the vector share is rounded up to whole steps
    assert rep["boat_steps_by_env"]["single"] >= 1_500
    assert rep["nonfinite"] == {"obs": 0, "reward": 0, "info": 0}
    assert rep["physics_errors"] == [], rep["physics_errors"][:3]
    assert "physics_error" not in rep["terminations"]
    assert rep["recompiled_after_first_round"] == 0, rep["compiled_kernels"]
    assert rep["rss_growth"] < 0.05, rep["rss_mb"]
    assert rep["ok"]


def test_nonfinite_counter_finds_nan_in_nested_info():
    import numpy as np

    from benchmarks.soak import _nonfinite

    info = {"a": np.array([1.0, np.nan]), "f": {"b": np.array([[np.inf, 0.0]])},
            "r": np.array(["success"], dtype=object), "n": 3}  # fmt: skip
    assert _nonfinite(info) == 2
    assert _nonfinite((np.zeros(3), float("nan"))) == 1
    assert _nonfinite(np.zeros(4, np.float32)) == 0


def test_soak_refuses_no_steps_before_running():
    """steps, rounds and boats must be >= 1: soak(steps=0) had still run a
    round (one vector step of every configuration)."""
    import pytest

    for kwargs, match in (
        ({"steps": 0}, "steps must be an integer >= 1, got 0"),
        ({"steps": -5}, "steps must be an integer >= 1"),
        ({"rounds": 0}, "rounds must be an integer >= 1"),
        ({"num_envs": 0}, "num_envs must be an integer >= 1"),
        ({"single_fraction": 1.5}, r"single_fraction must be in \[0, 1\]"),
    ):
        with pytest.raises(ValueError, match=match):
            soak(**kwargs)


def test_soak_command_line_refuses_zero_steps():
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parent.parent / "benchmarks" / "soak.py"
    proc = subprocess.run([sys.executable, str(script), "--steps", "0"],
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert proc.returncode == 2 and proc.stdout == "", proc.stderr
    assert "argument --steps: must be an integer >= 1, got 0" in proc.stderr
    assert "round 1/" not in proc.stderr and "Traceback" not in proc.stderr
