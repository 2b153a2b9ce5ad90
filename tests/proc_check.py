"""Subprocess vector envs under every start method (run by tests/test_processes.py
in a subprocess with a timeout, so that a hang fails instead of blocking).

    python tests/proc_check.py gymnasium|sb3 [steps]

Prints one JSON object: for each start method, the result of a reset and
``steps`` steps of two workers (``ok``, steps/s, the workers' CPU threads);
then, under ``fork_after_parent_started``, what a forked worker does once the
parent has reset an env (started Taichi): the error it raised and how long it took.
"""

from __future__ import annotations

import json
import multiprocessing as mp
import sys
import time

import numpy as np

ENV_ID = "boat_gym/Waypoint-v0"
KW = {"sea_state": 0, "wake": False}


def make_env():
    import gymnasium as gym

    import boat_gym  # noqa: F401

    return gym.make(ENV_ID, **KW)


def worker_threads() -> int:
    """What the backend gives a multiprocessing child (Taichi's setting)."""
    from boat_gym import backend
    from boat_gym._taichi import ti

    backend.init()
    return int(ti.lang.impl.current_cfg().cpu_max_num_threads)


def run_gymnasium(method: str, steps: int) -> dict:
    from gymnasium.vector import AsyncVectorEnv

    venv = AsyncVectorEnv([make_env, make_env], context=method)
    try:
        t0 = time.perf_counter()
        obs, _ = venv.reset(seed=0)
        t1 = time.perf_counter()
        for _ in range(steps):
            obs, r, term, trunc, info = venv.step(np.zeros((2, 2), np.float32))
        t2 = time.perf_counter()
        assert np.all(np.isfinite(obs)) and obs.shape == (2, 19)
        return {"ok": True, "reset_s": t1 - t0, "boat_steps_per_s": 2 * steps / (t2 - t1)}
    finally:
        venv.close()


def run_sb3(method: str, steps: int) -> dict:
    from stable_baselines3.common.vec_env import SubprocVecEnv

    venv = SubprocVecEnv([make_env, make_env], start_method=method)
    try:
        venv.seed(0)
        t0 = time.perf_counter()
        obs = venv.reset()
        t1 = time.perf_counter()
        for _ in range(steps):
            obs, r, done, infos = venv.step(np.zeros((2, 2), np.float32))
        t2 = time.perf_counter()
        assert np.all(np.isfinite(obs)) and obs.shape == (2, 19)
        return {"ok": True, "reset_s": t1 - t0, "boat_steps_per_s": 2 * steps / (t2 - t1)}
    finally:
        venv.close()


def main(argv: list[str]) -> dict:
    which = argv[0]
    steps = int(argv[1]) if len(argv) > 1 else 20
    run = {"gymnasium": run_gymnasium, "sb3": run_sb3}[which]
    out: dict = {"framework": which, "methods": {}}
    for method in mp.get_all_start_methods():
        out["methods"][method] = run(method, steps)
    with mp.get_context("spawn").Pool(1) as pool:
        out["spawn_child_taichi_threads"] = pool.apply(worker_threads)
    # the parent starts Taichi; forked workers must refuse at once
    parent = make_env()
    parent.reset(seed=0)
    parent.step(np.zeros(2, np.float32))
    t0 = time.perf_counter()
    try:
        run(method="fork", steps=1)
        out["fork_after_parent_started"] = {"raised": None}
    except Exception as exc:  # noqa: BLE001 - reported, checked by the test
        out["fork_after_parent_started"] = {
            "raised": type(exc).__name__,
            "message": str(exc),
            "seconds": time.perf_counter() - t0,
        }
    parent.close()
    return out


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1:])))
