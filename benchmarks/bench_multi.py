"""Throughput of the multi-boat envs; prints JSON.

    PYTHONPATH=. python benchmarks/bench_multi.py            # K = 2, 4, 6; crossing; default sea
    PYTHONPATH=. python benchmarks/bench_multi.py --quick

For each K: the PettingZoo env's steps/s (every agent steps once per env
step; scripted actions; reset when the episode ends), boat-steps/s (K x
steps/s), then the vector env's agent-steps/s with ``--worlds`` worlds of
each K. Medians over ``--repeats`` runs after a warm-up.

Kernel launches are counted after the timing, over ``--steps`` more control
steps of the PettingZoo env (the same loop, resets and all), and divided by
that count: ``kernel_launches_per_step`` is their total over
``launch_count_steps``, a mean that includes the launches of the steps in
which boats end (parking them) and of the resets;
``kernel_launches_per_world_step`` counts only the launches inside
``World.step`` (the same for every K: one World step for all boats).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))


#: what --quick changes: the defaults of these options (explicit values are kept)
QUICK = {"steps": 50, "repeats": 1, "worlds": 4}
DEFAULTS = {"steps": 200, "repeats": 3, "worlds": 16}


def parse_args(argv=None) -> argparse.Namespace:
    """The command line, with ``--quick``'s defaults filled in where no value was given."""
    from _common import COUNT, count_list  # noqa: E402

    p = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--task", default="crossing", choices=("crossing", "race"))
    p.add_argument("--sizes", type=count_list, default="2,4,6", help="boats per world (K)")
    p.add_argument(
        "--steps",
        type=COUNT,
        default=None,
        help=f"env steps per timed run, and the steps the kernel launches are "
        f"counted over (default {DEFAULTS['steps']}; --quick {QUICK['steps']})",
    )
    p.add_argument(
        "--repeats",
        type=COUNT,
        default=None,
        help=f"timed runs, median taken (default {DEFAULTS['repeats']}; "
        f"--quick {QUICK['repeats']})",
    )
    p.add_argument(
        "--worlds",
        type=COUNT,
        default=None,
        help=f"worlds of the vector env (default {DEFAULTS['worlds']}; --quick {QUICK['worlds']})",
    )
    p.add_argument("--quick", action="store_true",
                   help="smaller defaults for --steps, --repeats and --worlds; "
                        "a value given explicitly is kept")  # fmt: skip
    a = p.parse_args(argv)
    for key, default in DEFAULTS.items():
        if getattr(a, key) is None:
            setattr(a, key, QUICK[key] if a.quick else default)
    return a


def _rate(run, steps: int, repeats: int) -> float:
    run(max(2, steps // 5))
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        run(steps)
        rates.append(steps / (time.perf_counter() - t))
    return statistics.median(rates)


def count_launches(run, world, steps: int) -> dict:
    """Kernel launches of ``run(steps)`` (``steps`` control steps), in all and
    inside ``world.step``, each divided by ``steps``."""
    from _common import count_kernel_launches  # noqa: E402

    inside = {"n": 0, "calls": 0}
    world_step = world.step

    def counted_step():
        with count_kernel_launches() as c:  # nested: the outer count sees these too
            world_step()
        inside["n"] += c["n"]
        inside["calls"] += 1

    world.step = counted_step  # an instance attribute, removed afterwards
    try:
        with count_kernel_launches() as total:
            run(steps)
    finally:
        del world.step
    if inside["calls"] != steps:
        raise RuntimeError(f"{inside['calls']} World steps in {steps} control steps")
    return {
        "kernel_launches_per_step": round(total["n"] / steps, 3),
        "kernel_launches_per_world_step": round(inside["n"] / steps, 3),
        "launch_count_steps": steps,
    }


def main(argv=None) -> int:
    a = parse_args(argv)

    from boat_gym import multi
    from boat_gym.multi.evaluate import scripted_policy
    from boat_gym.multi.vector import MultiBoatVectorEnv

    out = {"task": a.task, "machine": platform.machine(), "cpus": os.cpu_count(), "results": []}
    for K in a.sizes:
        env = multi.parallel_env(a.task, num_boats=K)
        obs, _ = env.reset(seed=0)
        state = {"obs": obs}

        def run(n, env=env, state=state):
            for _ in range(n):
                if not env.agents:
                    state["obs"], _ = env.reset()
                o = state["obs"]
                ag = list(env.agents)
                act = scripted_policy(np.stack([o[x] for x in ag])).astype(np.float32)
                state["obs"], *_ = env.step(dict(zip(ag, act, strict=True)))

        rate = _rate(run, a.steps, a.repeats)
        launches = count_launches(run, env.world, a.steps)
        venv = MultiBoatVectorEnv(a.task, num_worlds=a.worlds, num_boats=K)
        vstate = {"obs": venv.reset(seed=0)[0]}

        def vrun(n, venv=venv, vstate=vstate):
            for _ in range(n):
                vstate["obs"], *_ = venv.step(scripted_policy(vstate["obs"]))

        vrate = _rate(vrun, max(10, a.steps // 4), a.repeats)
        out["results"].append(
            {
                "num_boats": K,
                "env_steps_per_s": round(rate, 1),
                "boat_steps_per_s": round(rate * K, 1),
                **launches,
                "vector_worlds": a.worlds,
                "vector_agent_steps_per_s": round(vrate * a.worlds * K, 1),
            }
        )
        env.close()
        venv.close()
    print(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
