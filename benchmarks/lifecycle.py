"""Env lifecycle: make/reset/step/(render)/close cycles of every id, observation
mode and render setting; leaks, recompilation and the closed-env contract.

    PYTHONPATH=. python benchmarks/lifecycle.py                    # 200 cycles
    PYTHONPATH=. python benchmarks/lifecycle.py --cycles 600 --ids boat_gym/Waypoint-v0

One cycle makes, resets, steps (and renders) one env of every combination of
id x ``obs_type`` (state, pixels, dict) x render (off, ``rgb_array``), on the
default sea (FFT ocean, sea state 3) with the wake, and closes each twice. It
prints JSON on stdout:

- ``rss_mb_first_10pct`` / ``rss_mb_last_10pct`` / ``rss_growth_pct``:
  resident memory after each cycle (after ``gc.collect``), mean over the
  first and over the last 10% of the cycles, and the growth between them
  (goal < 5%). The ``_trimmed`` variants are measured after glibc's
  ``malloc_trim`` (live memory, not the allocator's free lists).
  No warm-up is left out: the first 10% start right after the first cycle,
  which compiles the kernels.
- ``rss_kb_per_env``: least-squares slope of RSS over the second half of the
  cycles, per env made (a leak shows as a steady positive slope).
- ``taichi_allocations_first_cycle`` / ``_after_first_cycle``: Taichi
  ndarray allocations ``boat_gym.backend.ndarray`` made in the first cycle
  and in all later ones (Taichi 1.7 keeps a record of every allocation for
  good, so allocations after warm-up are a leak; dropped buffers are reused
  instead).
- ``compiled_kernels_after_first_cycle`` / ``_at_end``: Taichi's compiled
  kernel count (a difference is a recompilation).
- the closed-env contract: ``close()`` twice is safe, ``step`` and ``reset``
  after ``close()`` raise ``RuntimeError``, ``pickle`` and ``copy.deepcopy``
  raise ``TypeError`` naming what to do.

``--taichi-baseline N`` instead measures the cause the buffer reuse works
around: it allocates and drops N plain ``ti.ndarray`` s (64 floats) and
reports the RSS added per allocation in each quarter of the run (it stays
~50 bytes: the growth is linear, it does not level off).

Exit status 1 when a check fails. ``tests/test_reliability.py`` runs a short
version.
"""

from __future__ import annotations

import argparse
import copy
import gc
import json
import os
import pickle
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import COUNT, int_at_least  # noqa: E402  (benchmarks/ is the script's folder)

OBS_TYPES = ("state", "pixels", "dict")
#: small frames and pixel observations: the render path is exercised, not timed
SMALL = {"render_width": 64, "render_height": 48, "pixel_width": 32, "pixel_height": 32}
SEA = {"sea_state": 3, "wake": True}


def trim_heap() -> None:
    """Hand glibc's free heap pages back to the system; a no-op elsewhere."""
    try:
        import ctypes

        ctypes.CDLL("libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):  # pragma: no cover - not glibc
        pass


def rss_mb() -> float:
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * 4096 / 2**20


def _make(env_id: str, obs_type: str, render: bool):
    import gymnasium as gym

    return gym.make(env_id, obs_type=obs_type, render_mode="rgb_array" if render else None,
                    **SEA, **SMALL)  # fmt: skip


def one_cycle(combos, seed: int) -> None:
    for env_id, obs_type, render in combos:
        env = _make(env_id, obs_type, render)
        env.reset(seed=seed)
        env.step(env.action_space.sample())
        if render:
            env.render()
        env.close()
        env.close()


def closed_contract(env_id: str) -> dict:
    """Which parts of the closed-env, pickle and deep-copy contract hold."""
    env = _make(env_id, "state", False)
    env.reset(seed=0)
    out = {}
    for name, fn in (("pickle", pickle.dumps), ("deepcopy", copy.deepcopy)):
        try:
            fn(env)
            out[f"{name}_raises_clearly"] = False
        except TypeError as e:
            out[f"{name}_raises_clearly"] = "cannot be pickled or copied" in str(e)
    action = env.action_space.sample()
    env.close()
    env.close()
    out["close_twice_safe"] = True
    for name, fn in (("step", lambda: env.step(action)), ("reset", lambda: env.reset(seed=0))):
        try:
            fn()
            out[f"{name}_after_close_raises"] = False
        except RuntimeError as e:
            out[f"{name}_after_close_raises"] = "closed" in str(e)
    return out


def lifecycle(cycles: int = 200, ids=None, obs_types=OBS_TYPES, renders=(False, True)) -> dict:
    """Run the benchmark (see the module doc) and return the report."""
    import boat_gym  # noqa: F401
    from boat_gym import backend
    from boat_gym.registration import ENV_IDS

    ids = tuple(ids or ENV_IDS)
    combos = [(i, o, r) for i in ids for o in obs_types for r in renders]
    t0 = time.perf_counter()
    rss, rss_trimmed, compiled, allocated = [], [], [], [backend.buffer_stats()["allocated"]]
    for c in range(cycles):
        one_cycle(combos, seed=c)
        gc.collect()
        rss.append(rss_mb())
        trim_heap()
        rss_trimmed.append(rss_mb())
        compiled.append(backend.compiled_kernel_count())
        allocated.append(backend.buffer_stats()["allocated"])
    wall = time.perf_counter() - t0
    contract = closed_contract(ids[0])
    k = max(1, cycles // 10)

    def growth(x):
        first, last = float(np.mean(x[:k])), float(np.mean(x[-k:]))
        return round(first, 2), round(last, 2), round(100.0 * (last - first) / first, 3)

    first, last, pct = growth(rss)
    first_t, last_t, pct_t = growth(rss_trimmed)
    half = cycles // 2
    slope = (
        float(np.polyfit(np.arange(cycles - half), rss_trimmed[half:], 1)[0])
        if cycles - half >= 2
        else 0.0
    )
    report = {
        "cycles": cycles,
        "ids": list(ids),
        "obs_types": list(obs_types),
        "render": [bool(r) for r in renders],
        "envs_per_cycle": len(combos),
        "envs_made": cycles * len(combos),
        "rss_mb_first_10pct": first,
        "rss_mb_last_10pct": last,
        "rss_growth_pct": pct,
        "rss_mb_trimmed_first_10pct": first_t,
        "rss_mb_trimmed_last_10pct": last_t,
        "rss_growth_trimmed_pct": pct_t,
        "rss_kb_per_env": round(slope * 1024 / len(combos), 3),
        "warm_up_excluded": False,
        "taichi_allocations_first_cycle": int(allocated[1] - allocated[0]),
        "taichi_allocations_after_first_cycle": int(allocated[-1] - allocated[1]),
        "buffers": backend.buffer_stats(),
        "compiled_kernels_after_first_cycle": int(compiled[0]),
        "compiled_kernels_at_end": int(compiled[-1]),
        "recompiles": int(compiled[-1] - compiled[0]),
        **contract,
        "wall_s": round(wall, 1),
        "backend": {"arch": backend.active().resolved, "cpu_threads": backend.cpu_threads()},
    }
    report["ok"] = bool(
        pct < 5.0 and report["recompiles"] == 0 and report["taichi_allocations_after_first_cycle"] == 0
        and all(contract.values())
    )  # fmt: skip
    return report


def taichi_baseline(n: int = 40_000) -> dict:
    """RSS added per plain ``ti.ndarray`` allocation (made and dropped), per
    quarter of ``n`` allocations."""
    from boat_gym import backend
    from boat_gym._taichi import ti

    backend.init()
    for _ in range(1000):  # warm-up
        ti.ndarray(ti.f32, (64,))
    q = max(1, n // 4)
    points = []
    for _ in range(5):
        gc.collect()
        trim_heap()
        points.append(rss_mb())
        for _ in range(q):
            ti.ndarray(ti.f32, (64,))
    per = [round(float(d) * 2**20 / q, 1) for d in np.diff(points)]
    return {
        "allocations": 4 * q,
        "rss_mb": [round(p, 2) for p in points],
        "bytes_per_allocation_by_quarter": per,
        "backend": {
            "arch": backend.active().resolved,
            "taichi": ".".join(map(str, ti.__version__)),
        },
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=" ".join(__doc__.split("\n\n")[0].split()))
    from boat_gym.registration import ENV_IDS

    ap.add_argument("--cycles", type=COUNT, default=200, help="cycles over every combination")
    ap.add_argument("--ids", nargs="+", default=None, choices=ENV_IDS, metavar="ID",
                    help=f"env ids (default: every id: {', '.join(ENV_IDS)})")  # fmt: skip
    ap.add_argument("--obs-types", nargs="+", default=list(OBS_TYPES), choices=OBS_TYPES)
    ap.add_argument("--render", choices=("both", "on", "off"), default="both")
    ap.add_argument("--taichi-baseline", type=int_at_least(0), default=0, metavar="N",
                    help="measure RSS per plain ti.ndarray allocation over N of them instead")  # fmt: skip
    args = ap.parse_args(argv)
    if args.taichi_baseline:
        print(json.dumps(taichi_baseline(args.taichi_baseline), indent=1))
        return 0
    renders = {"both": (False, True), "on": (True,), "off": (False,)}[args.render]
    rep = lifecycle(args.cycles, args.ids, tuple(args.obs_types), renders)
    print(json.dumps(rep, indent=1))
    return 0 if rep["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
