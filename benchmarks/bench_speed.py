"""The speed targets of boat_gym against MuJoCo's HalfCheetah-v5, timed in the same run; prints JSON.

    python benchmarks/bench_speed.py                  # N = 1, 16, 64, 256, 1024
    python benchmarks/bench_speed.py --quick          # N up to 256, fewer rounds
    python benchmarks/bench_speed.py --arch cuda      # the boat_gym side on a GPU

Default env settings: ``boat_gym/Waypoint-v0`` on its default sea (WMO 4) with
the wake on, a fixed action. Three things are timed in alternating rounds, so
that each sees the same machine load:

* HalfCheetah-v5 (``gymnasium.make("HalfCheetah-v5")``, random actions, no
  render): steps/s;
* the single env (``gymnasium.make``): steps/s;
* the native vector env (``gymnasium.make_vec(..., vectorization_mode=
  "vector_entry_point")``) at each N: boat-steps/s (N x env steps/s).

Before the rounds, the single env and each vector env run ``--warmup`` steps
(default 150: 15 s, by which the wakes at the fixed action hold their
steady number of particles, with the envs' 10 s damping; an episode's first
steps, with young wakes, run faster). Each figure is the median over the
rounds; each ratio is the median of the
per-round ratios (boat_gym in round r over HalfCheetah in round r). The
targets: single env >= 0.05x HalfCheetah-v5, vector env at N = 256 >= 1x.

The ``phases`` rows split one control step into its parts (ms: ``step_ms``
the median wall time of a step; the phases the mean time per step of each
part, and ``rest_ms`` the mean step less them): the hull-water physics
kernel, the wake (emission and maps), the ambient ocean update, and the rest
(the task's observations, rewards and Python), measured by timing wrappers
around the World's calls.

Without MuJoCo (``pip install mujoco``; not a boat_gym dependency) the ratios
are null and the boat_gym figures are still given.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import platform
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import COUNT  # noqa: E402  (benchmarks/ is the script's folder)

ENV_ID = "boat_gym/Waypoint-v0"


def _rate(fn, n: int) -> float:
    t = time.perf_counter()
    fn(n)
    return n / (time.perf_counter() - t)


def _cheetah():
    import gymnasium as gym

    try:
        env = gym.make("HalfCheetah-v5")
    except Exception as exc:  # no mujoco
        return None, f"{type(exc).__name__}: {exc}"
    env.reset(seed=0)
    env.action_space.seed(0)
    actions = [env.action_space.sample() for _ in range(256)]

    def run(n: int) -> None:
        for i in range(n):
            _, _, term, trunc, _ = env.step(actions[i % 256])
            if term or trunc:
                env.reset()

    run(200)
    return run, None


def _single(warmup: int = 30):
    import gymnasium as gym

    env = gym.make(ENV_ID)
    env.reset(seed=0)
    action = np.array([0.7, 0.2], np.float32)

    def run(n: int) -> None:
        for _ in range(n):
            _, _, term, trunc, _ = env.step(action)
            if term or trunc:
                env.reset()

    run(max(warmup, 30))  # compile and grow the wake
    return env, run


def _vector(n: int, warmup: int = 5):
    import gymnasium as gym

    venv = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="vector_entry_point")
    venv.reset(seed=0)
    actions = np.tile(np.array([0.7, 0.2], np.float32), (n, 1))

    def run(k: int) -> None:
        for _ in range(k):
            venv.step(actions)

    run(max(warmup, 5))  # compile and grow the wakes
    return venv, run


def _world_of(env):
    """The World behind a single env or a native vector env."""
    return env.unwrapped.core.world


@contextlib.contextmanager
def _phase_timers(world):
    """Wall time per call of the World's physics kernel, wake step and ambient update."""
    times = {"physics": [], "wake": [], "ocean": []}
    patched = []

    def wrap(obj, name, key):
        orig = getattr(obj, name)

        def timed(*a, **k):
            t = time.perf_counter()
            r = orig(*a, **k)
            times[key].append(time.perf_counter() - t)
            return r

        setattr(obj, name, timed)
        patched.append((obj, name))

    wrap(world, "_run", "physics")
    wrap(world.water.wake, "step", "wake")
    wrap(world.water.ambient, "advance", "ocean")
    try:
        yield times
    finally:
        for obj, name in patched:
            with contextlib.suppress(AttributeError):
                delattr(obj, name)


def _phases(env, run, steps: int) -> dict:
    world = _world_of(env)
    step_times = []
    with _phase_timers(world) as times:
        for _ in range(steps):
            t = time.perf_counter()
            run(1)
            step_times.append(time.perf_counter() - t)
    row = {"step_ms": round(1e3 * statistics.median(step_times), 3)}
    accounted = 0.0
    for key, ts in times.items():
        # a phase may run zero or several times a step: its time per step
        per_step = sum(ts) / steps if ts else 0.0
        accounted += per_step
        row[f"{key}_ms"] = round(1e3 * per_step, 3)
    # the rest against the mean step (the phases are means too)
    row["rest_ms"] = round(1e3 * max(statistics.fmean(step_times) - accounted, 0.0), 3)
    return row


def run() -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="N up to 256, 3 rounds")
    ap.add_argument("--sizes", type=COUNT, nargs="+", default=None)
    ap.add_argument("--rounds", type=COUNT, default=None)
    ap.add_argument("--arch", default="cpu")
    ap.add_argument(
        "--warmup",
        type=int,
        default=150,
        help="steps before the rounds (at least 30 for the single env, 5 for the vector envs)",
    )
    args = ap.parse_args()
    rounds = args.rounds or (3 if args.quick else 5)
    sizes = args.sizes or ([1, 16, 64, 256] if args.quick else [1, 16, 64, 256, 1024])

    import boat_gym  # noqa: F401
    from boat_gym import backend

    info = backend.init(arch=args.arch)
    cheetah, cheetah_err = _cheetah()
    single_env, single = _single(args.warmup)
    vectors = {n: _vector(n, args.warmup) for n in sizes}

    rates = {"halfcheetah": [], "single": [], **{n: [] for n in sizes}}
    for _ in range(rounds):
        if cheetah is not None:
            rates["halfcheetah"].append(_rate(cheetah, 2000))
        rates["single"].append(_rate(single, 150))
        for n, (_, fn) in vectors.items():
            k = max(3, 1500 // n)
            rates[n].append(n * _rate(fn, k))

    def ratio(key):
        if not rates["halfcheetah"]:
            return None
        return round(
            statistics.median(r / c for r, c in zip(rates[key], rates["halfcheetah"], strict=True)),
            4,
        )

    out = {
        "benchmark": "speed_vs_halfcheetah",
        "env": ENV_ID + " (default sea WMO 4, wake on)",
        "arch": info.resolved,
        "precision": info.precision,
        "cpu_count": os.cpu_count(),
        "python": platform.python_version(),
        "rounds": rounds,
        # the steps run before the rounds (at least 30 single-env, 5 vector-env ones)
        "warmup_steps": {"single_env": max(args.warmup, 30), "vector_env": max(args.warmup, 5)},
        "halfcheetah_steps_per_s": round(statistics.median(rates["halfcheetah"]), 1)
        if rates["halfcheetah"]
        else None,
        "halfcheetah_error": cheetah_err,
        "single_env": {
            "steps_per_s": round(statistics.median(rates["single"]), 1),
            "min": round(min(rates["single"]), 1),
            "max": round(max(rates["single"]), 1),
            "ratio_to_halfcheetah": ratio("single"),
            "target_ratio": 0.05,
            "phases": _phases(single_env, single, 60),
        },
        "vector_env": [],
    }
    for n in sizes:
        env, fn = vectors[n]
        out["vector_env"].append(
            {
                "num_envs": n,
                "boat_steps_per_s": round(statistics.median(rates[n]), 1),
                "min": round(min(rates[n]), 1),
                "max": round(max(rates[n]), 1),
                "ratio_to_halfcheetah": ratio(n),
                "target_ratio": 1.0 if n == 256 else None,
                "phases": _phases(env, fn, max(3, 300 // n)),
            }
        )
    single_env.close()
    for env, _ in vectors.values():
        env.close()
    return out


def main() -> None:
    """JSON alone on stdout (Taichi's banners go to stderr)."""
    import boat_gym._taichi  # noqa: F401

    with contextlib.redirect_stdout(sys.stderr):
        out = run()
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
