"""Env lifecycle: make/reset/step/close cycles of every id in every
observation mode, with and without rendering, leak nothing and recompile
nothing; close() is safe twice; a closed env raises a clear error; envs
refuse pickling and deep copies with a clear error; simulator buffers are
reused, zeroed, from closed envs. (benchmarks/lifecycle.py runs 200 cycles
of every id, mode and render setting.)"""

import copy
import gc
import pickle

import gymnasium as gym
import numpy as np
import pytest

import boat_gym  # noqa: F401
from boat_gym import backend
from boat_gym.registration import ENV_IDS

# default sea (FFT ocean) and wake: every allocation path of an env
SEA = {"sea_state": 3, "wake": True}
SMALL = {"render_width": 64, "render_height": 48, "pixel_width": 32, "pixel_height": 32}


def _rss_mb() -> float:
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * 4096 / 2**20


def _cycle(env_id, obs_type, render, seed):
    env = gym.make(env_id, obs_type=obs_type, render_mode="rgb_array" if render else None,
                   **SEA, **SMALL)  # fmt: skip
    obs, info = env.reset(seed=seed)
    assert env.observation_space.contains(obs)
    obs, r, term, trunc, info = env.step(env.action_space.sample())
    assert env.observation_space.contains(obs) and np.isfinite(r)
    if render:
        frame = env.render()
        assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8
    env.close()
    env.close()  # twice is safe


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_lifecycle_every_mode(env_id):
    """One make/reset/step/(render)/close cycle per observation mode and render
    setting, then 6 more cycles: no kernel compiles after the first."""
    combos = [(o, r) for o in ("state", "pixels", "dict") for r in (False, True)]
    for k, (o, r) in enumerate(combos):
        _cycle(env_id, o, r, seed=k)
    compiled = backend.compiled_kernel_count()
    assert compiled > 0
    for k, (o, r) in enumerate(combos):
        _cycle(env_id, o, r, seed=100 + k)
    assert backend.compiled_kernel_count() == compiled


def test_cycles_do_not_leak():
    """After warm-up, make/close cycles allocate no Taichi buffer (dropped
    ones are reused: Taichi 1.7 keeps ~50 B for every allocation it ever
    made), compile no kernel and keep RSS within 20 MB over 30 cycles (one
    env's arrays are ~2 MB, so a leaked env would show)."""
    for k in range(3):
        _cycle("boat_gym/Waypoint-v0", "dict", True, seed=k)
        gc.collect()
    rss0, compiled = _rss_mb(), backend.compiled_kernel_count()
    allocated = backend.buffer_stats()["allocated"]
    for k in range(30):
        _cycle("boat_gym/Waypoint-v0", "dict", True, seed=k)
        gc.collect()
    stats = backend.buffer_stats()
    assert stats["allocated"] == allocated, stats  # "freed" growing: the pool at its cap
    assert backend.compiled_kernel_count() == compiled
    assert _rss_mb() - rss0 < 20.0


@pytest.mark.parametrize("dtype", ["f32", "f64", "i32", "i64"])
def test_reused_buffer_is_zeroed(dtype):
    """backend.ndarray hands out a dropped buffer of the same dtype and shape,
    zeroed in every byte; another shape gets a new one."""
    from boat_gym._taichi import ti

    dt = getattr(ti, dtype)
    shape = (3, 5, 7)
    # Taichi keeps the arguments of a kernel's compiling call alive: compile
    # fill(7) (a template in the value) / to_numpy / from_numpy for this dtype
    # and ndim on another array
    w = backend.ndarray(dt, (1, 1, 1))
    w.fill(7)
    w.from_numpy(w.to_numpy())
    a = backend.ndarray(dt, shape)
    assert isinstance(a, ti.lang._ndarray.Ndarray) and a.shape == shape and a.dtype == dt
    a.fill(7)
    assert np.all(a.to_numpy() == 7)
    a = None  # back to the pool
    before = backend.buffer_stats()
    b = backend.ndarray(dt, shape)
    after = backend.buffer_stats()
    assert after["reused"] == before["reused"] + 1 and after["allocated"] == before["allocated"], (
        before,
        after,
    )
    out = b.to_numpy()
    assert out.shape == shape and np.all(out == 0)
    c = backend.ndarray(dt, (3, 5, 8))
    assert backend.buffer_stats()["allocated"] == after["allocated"] + 1
    assert np.all(c.to_numpy() == 0)
    b.from_numpy(np.arange(105).reshape(shape).astype(out.dtype))
    assert b.to_numpy()[2, 4, 6] == 104


def test_idle_buffers_beyond_the_cap_are_freed(monkeypatch):
    a = backend.ndarray(backend.real(), (1000,))
    monkeypatch.setattr(backend, "IDLE_BUFFER_BYTES", 0)
    freed = backend.buffer_stats()["freed"]
    a = None  # noqa: F841 - dropped: too big for a pool of 0 bytes
    assert backend.buffer_stats()["freed"] == freed + 1
    monkeypatch.undo()
    b = backend.ndarray(backend.real(), (1000,))  # pooled again
    b = None  # noqa: F841
    assert backend.buffer_stats()["idle"] >= 1
    n = backend.buffer_stats()["idle"]
    assert backend.free_idle_buffers() == n and backend.buffer_stats()["idle"] == 0


def test_a_full_pool_frees_the_shape_used_longest_ago(monkeypatch):
    """Over the cap, a dropped buffer makes room by freeing the idle buffers
    of the shapes used longest ago, and is pooled itself (a process that
    built envs of many sizes keeps reusing the buffers of the ones it builds
    now)."""
    backend.free_idle_buffers()
    r = backend.real()
    old = backend.ndarray(r, (1000,))
    old = None  # noqa: F841 - idle, 4 or 8 kB
    held = backend.buffer_stats()["idle_bytes"]
    monkeypatch.setattr(backend, "IDLE_BUFFER_BYTES", held + 16)  # no room for a second
    new = backend.ndarray(r, (1001,))
    freed = backend.buffer_stats()["freed"]
    new = None  # noqa: F841 - dropped: the (1000,) buffer is freed to make room
    s = backend.buffer_stats()
    assert s["freed"] == freed + 1 and s["idle"] == 1
    again = backend.ndarray(r, (1001,))  # noqa: F841
    assert backend.buffer_stats()["allocated"] == s["allocated"]  # reused


def test_env_on_reused_buffers_is_bit_identical():
    """An env made on the buffers of a closed one runs exactly as the first
    did with the same seed (same machine; no state leaks through a buffer)."""

    def run():
        env = gym.make("boat_gym/Waypoint-v0", obs_type="dict", render_mode="rgb_array",
                       **SEA, **SMALL)  # fmt: skip
        env.action_space.seed(5)
        obs, _ = env.reset(seed=5)
        rows = [np.concatenate([np.ravel(v) for v in obs.values()]).astype(np.float64)]
        for _ in range(15):
            obs, r, *_ = env.step(env.action_space.sample())
            rows.append(np.concatenate([np.ravel(v) for v in obs.values()] + [[r]]))
        frame = env.render()
        env.close()
        return rows, frame

    rows_a, frame_a = run()
    gc.collect()
    reused = backend.buffer_stats()["reused"]
    rows_b, frame_b = run()
    assert backend.buffer_stats()["reused"] > reused + 40
    for a, b in zip(rows_a, rows_b, strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(frame_a, frame_b)


@pytest.mark.parametrize("vector", [False, True])
def test_closed_env_raises(vector):
    if vector:
        env = gym.make_vec("boat_gym/Waypoint-v0", num_envs=2,
                           vectorization_mode="vector_entry_point", sea_state=0, wake=False)  # fmt: skip
        action = np.zeros((2, 2), np.float32)
    else:
        env = gym.make("boat_gym/Waypoint-v0", sea_state=0, wake=False)
        action = np.zeros(2, np.float32)
    env.reset(seed=0)
    env.step(action)
    env.close()
    env.close()
    with pytest.raises(RuntimeError, match="closed"):
        env.step(action)
    with pytest.raises(RuntimeError, match="closed"):
        env.reset(seed=0)


def test_close_before_reset_is_safe():
    """An env closed before its first reset (twice) allocates nothing and is
    closed for good: reset and step raise the clear error, not a Taichi one."""
    allocated = backend.buffer_stats()["allocated"]
    env = gym.make("boat_gym/StationKeeping-v0")
    env.close()
    env.close()
    assert backend.buffer_stats()["allocated"] == allocated
    with pytest.raises(RuntimeError, match="env is closed; make a new one"):
        env.reset(seed=0)
    with pytest.raises(RuntimeError, match="env is closed; make a new one"):
        env.step(np.zeros(2, np.float32))


@pytest.mark.parametrize("vector", [False, True])
@pytest.mark.parametrize("reset", [False, True])
def test_pickle_and_deepcopy_raise_clearly(vector, reset):
    if vector:
        env = gym.make_vec("boat_gym/Waypoint-v0", num_envs=2,
                           vectorization_mode="vector_entry_point", sea_state=0, wake=False)  # fmt: skip
    else:
        env = gym.make("boat_gym/Waypoint-v0", sea_state=0, wake=False)
    if reset:
        env.reset(seed=0)
    with pytest.raises(TypeError, match="cannot be pickled or copied.*gymnasium.make"):
        pickle.dumps(env)
    with pytest.raises(TypeError, match="cannot be pickled or copied"):
        copy.deepcopy(env)
    env.close()


def test_make_does_not_start_taichi():
    """Making an env leaves the runtime unstarted (a fork-safe parent for
    subprocess vector envs); the first reset starts it."""
    import subprocess
    import sys
    from pathlib import Path

    code = (
        "import gymnasium as gym, boat_gym, boat_gym.backend as b\n"
        "e = gym.make('boat_gym/Waypoint-v0')\n"
        "v = gym.make_vec('boat_gym/Waypoint-v0', num_envs=2, vectorization_mode='vector_entry_point')\n"
        "assert not b.is_initialized()\n"
        "e.reset(seed=0)\n"
        "assert b.is_initialized()\n"
        "print('ok')\n"
    )
    root = Path(__file__).resolve().parent.parent
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=300, cwd=root, env={**__import__("os").environ, "PYTHONPATH": str(root)})  # fmt: skip
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-3000:]
