"""Subprocess vector envs (Gymnasium's AsyncVectorEnv, SB3's SubprocVecEnv)
under every start method the platform offers, and the clear error a forked
worker raises when the parent's Taichi runtime has started. Each framework
runs in its own interpreter (tests/proc_check.py) under a timeout, so that a
hang fails the test instead of blocking the suite."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
TIMEOUT_S = 600  # worst case seen on 2 shared cores: ~3 min (kernel compiles in each worker)


def _run(framework: str) -> dict:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    env.pop("BOAT_GYM_CPU_THREADS", None)
    try:
        out = subprocess.run(
            [sys.executable, str(ROOT / "tests" / "proc_check.py"), framework, "10"],
            capture_output=True,
            text=True,
            timeout=TIMEOUT_S,
            env=env,
            cwd=ROOT,
        )
    except subprocess.TimeoutExpired as exc:
        pytest.fail(f"{framework} subprocess vector envs hung (no result in {TIMEOUT_S} s): {exc}")
    assert out.returncode == 0, out.stderr[-4000:]
    res = json.loads(out.stdout.strip().splitlines()[-1])
    res["stderr"] = out.stderr
    return res


@pytest.mark.parametrize("framework", ["gymnasium", "sb3"])
def test_subprocess_vector_envs_every_start_method(framework):
    import multiprocessing as mp

    res = _run(framework)
    assert set(res["methods"]) == set(mp.get_all_start_methods())
    for method, r in res["methods"].items():
        assert r["ok"], method
    # a multiprocessing worker runs Taichi on one thread (no oversubscription)
    assert res["spawn_child_taichi_threads"] == 1
    if "fork" in res["methods"]:
        f = res["fork_after_parent_started"]
        assert f["seconds"] < 60.0, f  # at once, not a hang
        if framework == "gymnasium":  # the worker's error is re-raised in the parent
            assert f["raised"] == "RuntimeError", f
            assert "spawn" in f["message"] and "forkserver" in f["message"]
        else:  # SB3's worker dies with the error on stderr; the parent's pipe breaks
            assert f["raised"] in ("BrokenPipeError", "EOFError", "ConnectionResetError"), f
            assert "start_method='spawn'" in res["stderr"]


def test_cpu_threads_variable(monkeypatch):
    from boat_gym import backend

    monkeypatch.setenv("BOAT_GYM_CPU_THREADS", "3")
    assert backend.cpu_threads() == 3
    monkeypatch.setenv("BOAT_GYM_CPU_THREADS", "0")
    with pytest.raises(ValueError, match="BOAT_GYM_CPU_THREADS must be an integer >= 1"):
        backend.cpu_threads()
    monkeypatch.delenv("BOAT_GYM_CPU_THREADS")
    assert backend.cpu_threads() == backend.cpu_cores()  # pytest's process is no mp child


def test_forked_child_raises_at_once():
    """os.fork of a process whose runtime started: the child's first use raises."""
    code = (
        "import os, sys, numpy as np, gymnasium as gym, boat_gym\n"
        "e = gym.make('boat_gym/Waypoint-v0', sea_state=0, wake=False)\n"
        "e.reset(seed=0)\n"
        "pid = os.fork()\n"
        "if pid == 0:\n"
        "    try:\n"
        "        e.step(np.zeros(2, np.float32))\n"
        "    except RuntimeError as exc:\n"
        "        os._exit(3 if 'spawn' in str(exc) else 4)\n"
        "    os._exit(5)\n"
        "_, status = os.waitpid(pid, 0)\n"
        "print(os.waitstatus_to_exitcode(status))\n"
    )
    if not hasattr(os, "fork"):
        pytest.skip("no fork on this platform")
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=300,
        env=dict(os.environ, PYTHONPATH=str(ROOT)),
    )
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.stdout.strip().splitlines()[-1] == "3"
