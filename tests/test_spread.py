"""Short, heavy parallel loops are padded so that their items share the CPU
threads (boat_gym.spread), and padding changes no result."""

import json
import os
import subprocess
import sys

import numpy as np

from boat_gym import backend
from boat_gym._taichi import ti
from boat_gym.spread import BLOCKS_PER_THREAD, CPU_RANGE_BLOCK, spread

CODE = """
import hashlib, json
import numpy as np
import gymnasium as gym
import boat_gym
from boat_gym._taichi import ti
env = gym.make_vec("boat_gym/Waypoint-v0", num_envs=6, vectorization_mode="vector_entry_point")
obs, _ = env.reset(seed=5)
rng = np.random.default_rng(1)
h = hashlib.sha256(obs.tobytes())
for _ in range(25):
    obs, r, te, tr, _ = env.step(rng.uniform(-1, 1, (6, 2)).astype(np.float32))
    h.update(obs.tobytes())
    h.update(r.tobytes())
print(json.dumps({"threads": ti.lang.impl.current_cfg().cpu_max_num_threads,
                  "digest": h.hexdigest()}))
"""


def _pads(ns, serial):
    out = np.zeros(len(ns), dtype=np.int32)
    arr = np.asarray(ns, dtype=np.int32)

    @ti.kernel
    def k(n: ti.types.ndarray(ndim=1), out: ti.types.ndarray(ndim=1), serial: ti.template()):
        for i in range(n.shape[0]):
            out[i] = spread(n[i], serial)

    k(arr, out, serial)
    return out


def test_spread_fills_blocks_for_every_thread():
    info = backend.init()
    ns = [1, 2, 7, 16, 64, 256, 1000, 4096, 100_000]
    pads = _pads(ns, False)
    assert np.all(_pads(ns, True) == 1)
    if not info.on_cpu:
        assert np.all(pads == 1)
        return
    want = CPU_RANGE_BLOCK * BLOCKS_PER_THREAD * backend.cpu_threads()
    for n, p in zip(ns, pads, strict=True):
        assert 1 <= p <= CPU_RANGE_BLOCK, (n, p)
        # enough iterations for the blocks the threads need, or a block per item
        assert n * p >= want or p == CPU_RANGE_BLOCK, (n, p)
        # and no more than one padding step beyond that
        assert p == 1 or n * (p - 1) < want, (n, p)


def test_results_do_not_depend_on_the_thread_count():
    """Padding follows the thread count, each item still runs on one thread
    in one piece: a vector env with the wake gives the same bits on 1 and 2
    threads (the same machine)."""
    digests = {}
    for threads in (1, 2):
        env = dict(os.environ, BOAT_GYM_CPU_THREADS=str(threads))
        out = subprocess.run(
            [sys.executable, "-c", CODE], capture_output=True, text=True, timeout=600, env=env
        )
        assert out.returncode == 0, out.stderr[-3000:]
        row = json.loads(out.stdout.strip().splitlines()[-1])
        assert row["threads"] == threads
        digests[threads] = row["digest"]
    assert digests[1] == digests[2]
