"""Throughput of the multi-boat envs; prints JSON.

    PYTHONPATH=. python benchmarks/bench_multi.py            # K = 2, 4, 6; crossing; default sea
    PYTHONPATH=. python benchmarks/bench_multi.py --quick

For each K: the PettingZoo env's steps/s (every agent steps once per env
step; scripted actions; reset when the episode ends), boat-steps/s (K x
steps/s) and Taichi kernel launches per env step (the same for every K:
one World step for all boats); then the vector env's agent-steps/s with
``--worlds`` worlds of each K. Medians over ``--repeats`` runs after a
warm-up.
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


def _rate(run, steps: int, repeats: int) -> float:
    run(max(2, steps // 5))
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        run(steps)
        rates.append(steps / (time.perf_counter() - t))
    return statistics.median(rates)


def main(argv=None) -> int:
    from _common import COUNT, count_kernel_launches, count_list  # noqa: E402

    from boat_gym import multi
    from boat_gym.multi.evaluate import scripted_policy
    from boat_gym.multi.vector import MultiBoatVectorEnv

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--task", default="crossing", choices=("crossing", "race"))
    p.add_argument("--sizes", type=count_list, default="2,4,6")
    p.add_argument("--steps", type=COUNT, default=200)
    p.add_argument("--repeats", type=COUNT, default=3)
    p.add_argument("--worlds", type=COUNT, default=16)
    p.add_argument("--quick", action="store_true")
    a = p.parse_args(argv)
    if a.quick:
        a.steps, a.repeats, a.worlds = 50, 1, 4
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
        if not env.agents:
            state["obs"], _ = env.reset()
        with count_kernel_launches() as c:
            run(1)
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
                "kernel_launches_per_step": c["n"],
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
