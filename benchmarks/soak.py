"""Soak test: many random-action boat-steps across every task and sea, checked.

    PYTHONPATH=. python benchmarks/soak.py                    # 1,000,000 boat-steps
    PYTHONPATH=. python benchmarks/soak.py --steps 20000 --rounds 2

Every round runs each configuration - the four tasks x wake on / off x
(calm water; a sea whose state is drawn from 0-6 at every reset) - in the
native vector env and in a single env, with random actions, random reset
options (mass, centre of mass, thrust, current, wind direction) on top of the
config's randomisation, and next-step autoreset. It checks and reports as
JSON on stdout:

- ``nonfinite``: observations, rewards and numeric info entries that were
  NaN or inf (must be 0);
- ``terminations``: every termination by reason (and per configuration);
  each ``physics_error``
  listed with its env, sea state, seed, step and the boat's last state;
- ``rss_mb``: resident memory after each round; ``rss_growth`` from the end
  of the first round to the end of the last (must stay under 5%);
- ``compiled_kernels``: Taichi's compiled kernel count after each round
  (constant after the first round: no recompilation);
- throughput.

The env lifecycle (make/close cycles, leaks, the closed-env contract) is
``benchmarks/lifecycle.py``.

Exit status 1 when a check fails. ``tests/test_soak.py`` runs a short version.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import COUNT, SEED, float_in  # noqa: E402  (benchmarks/ is the script's folder)

TASKS = (
    "boat_gym/Waypoint-v0",
    "boat_gym/PathFollow-v0",
    "boat_gym/StationKeeping-v0",
    "boat_gym/Seakeeping-v0",
)
#: env randomisation in every soak config (domain randomisation at each reset)
RANDOMIZATION = {
    "mass_scale": (0.7, 1.4),
    "com_shift_x": (-0.3, 0.3),
    "com_shift_y": (-0.2, 0.2),
    "thrust_scale": (0.5, 1.5),
    "current_speed": (0.0, 1.0),
    "wind_direction": (-3.1, 3.1),
}


def configs() -> list[dict]:
    """Every (task, wake, sea) combination of one round."""
    out = []
    for env_id in TASKS:
        for wake in (False, True):
            out.append({"env_id": env_id, "wake": wake, "sea": "calm",
                        "kwargs": {"sea_state": 0, "wake": wake}})  # fmt: skip
            out.append({"env_id": env_id, "wake": wake, "sea": "sea_state 0-6",
                        "kwargs": {"sea_state": 3, "wake": wake,
                                   "randomization": {"sea_state": (0, 6)}}})  # fmt: skip
    return out


def rss_mb() -> float:
    with open("/proc/self/statm") as fh:
        return int(fh.read().split()[1]) * 4096 / 2**20


def _nonfinite(x) -> int:
    """NaN/inf entries in an observation, reward or (nested) info."""
    if isinstance(x, dict):
        return sum(_nonfinite(v) for v in x.values())
    if isinstance(x, (tuple, list)):
        return sum(_nonfinite(v) for v in x)
    a = np.asarray(x)
    if a.dtype.kind in "fc":
        return int(np.size(a) - np.count_nonzero(np.isfinite(a)))
    return 0


def random_options(rng: np.random.Generator) -> dict:
    """Random reset options within their documented ranges (a random subset)."""
    opts = {
        "mass_scale": float(rng.uniform(0.5, 2.0)),
        "com_shift": tuple(float(v) for v in rng.uniform(-0.5, 0.5, 3)),
        "thrust_scale": float(rng.uniform(0.0, 2.0)),
        "current": tuple(float(v) for v in rng.uniform(-1.0, 1.0, 2)),
        "wind_direction": float(rng.uniform(-3.1, 3.1)),
    }
    keys = [k for k in opts if rng.random() < 0.5]
    return {k: opts[k] for k in keys}


class Tally:
    def __init__(self) -> None:
        self.nonfinite = {"obs": 0, "reward": 0, "info": 0}
        self.terminations: dict[str, int] = {}
        self.by_config: dict[str, dict[str, int]] = {}
        self.physics_errors: list[dict] = []
        self.boat_steps = {"vector": 0, "single": 0}
        self.episodes = 0

    def check(self, obs, reward, info) -> None:
        self.nonfinite["obs"] += _nonfinite(obs)
        self.nonfinite["reward"] += _nonfinite(reward)
        self.nonfinite["info"] += _nonfinite(info)

    def ended(self, reason: str, cfg: dict, where: str, step: int, info: dict, b=None) -> None:
        self.terminations[reason] = self.terminations.get(reason, 0) + 1
        key = f"{cfg['env_id']} | {cfg['sea']} | wake {'on' if cfg['wake'] else 'off'}"
        per = self.by_config.setdefault(key, {})
        per[reason] = per.get(reason, 0) + 1
        self.episodes += 1
        if reason == "physics_error":

            def pick(k):
                v = np.asarray(info[k])
                return (v[b] if b is not None else v).tolist()

            self.physics_errors.append({
                "env_id": cfg["env_id"], "sea": cfg["sea"], "wake": cfg["wake"], "where": where,
                "step": step, "boat": b,
                **{k: pick(k) for k in ("position", "velocity", "orientation",
                                        "angular_velocity", "submerged_volume")},
            })  # fmt: skip


def run_vector(cfg: dict, steps: int, num_envs: int, seed: int, tally: Tally) -> None:
    import gymnasium as gym

    venv = gym.make_vec(cfg["env_id"], num_envs=num_envs, vectorization_mode="vector_entry_point",
                        **{**cfg["kwargs"], "randomization": {**RANDOMIZATION,
                           **cfg["kwargs"].get("randomization", {})}})  # fmt: skip
    rng = np.random.default_rng(seed)
    venv.action_space.seed(seed)
    try:
        obs, info = venv.reset(seed=seed, options=random_options(rng))
        tally.check(obs, 0.0, info)
        n = max(1, -(-steps // num_envs))  # rounded up: at least ``steps`` boat-steps
        for t in range(n):
            obs, reward, term, trunc, info = venv.step(venv.action_space.sample())
            tally.check(obs, reward, info)
            tally.boat_steps["vector"] += num_envs
            for b in np.flatnonzero(term | trunc):
                reason = str(info["termination_reason"][b]) if term[b] else "time_limit"
                tally.ended(reason, cfg, f"vector seed {seed}", t, info, int(b))
            if rng.random() < 0.02:  # a random partial reset with random options
                mask = rng.random(num_envs) < 0.3
                opts = random_options(rng)
                if mask.any():  # an all-False mask is refused
                    obs, info = venv.reset(options={"reset_mask": mask, **opts})
                    tally.check(obs, 0.0, info)
    finally:
        venv.close()


def run_single(cfg: dict, steps: int, seed: int, tally: Tally) -> None:
    import gymnasium as gym

    env = gym.make(cfg["env_id"], **{**cfg["kwargs"], "randomization": {
        **RANDOMIZATION, **cfg["kwargs"].get("randomization", {})}})  # fmt: skip
    rng = np.random.default_rng(seed)
    env.action_space.seed(seed)
    try:
        obs, info = env.reset(seed=seed, options=random_options(rng))
        tally.check(obs, 0.0, info)
        for t in range(steps):
            obs, reward, term, trunc, info = env.step(env.action_space.sample())
            tally.check(obs, reward, info)
            tally.boat_steps["single"] += 1
            if term or trunc:
                tally.ended(info["termination_reason"] if term else "time_limit", cfg,
                            f"single seed {seed}", t, info)  # fmt: skip
                obs, info = env.reset(options=random_options(rng))
                tally.check(obs, 0.0, info)
    finally:
        env.close()


def soak(
    steps: int = 1_000_000,
    rounds: int = 10,
    num_envs: int = 16,
    single_fraction: float = 0.1,
    seed: int = 0,
) -> dict:
    """Run the soak (see the module doc) and return the report.

    Raises:
        ValueError: ``steps``, ``rounds`` or ``num_envs`` below 1, or
            ``single_fraction`` outside [0, 1] (before anything runs).
    """
    for name, value in (("steps", steps), ("rounds", rounds), ("num_envs", num_envs)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    if not 0.0 <= single_fraction <= 1.0:
        raise ValueError(f"single_fraction must be in [0, 1], got {single_fraction!r}")
    import boat_gym  # noqa: F401
    from boat_gym import backend

    cfgs = configs()
    per_cfg = steps / (rounds * len(cfgs))
    vec_steps = int(round(per_cfg * (1.0 - single_fraction)))
    single_steps = int(round(per_cfg * single_fraction))
    tally = Tally()
    rss, compiled, round_s = [], [], []
    t0 = time.perf_counter()
    for r in range(rounds):
        t = time.perf_counter()
        for k, cfg in enumerate(cfgs):
            s = seed + 1000 * r + k
            run_vector(cfg, vec_steps, num_envs, s, tally)
            run_single(cfg, single_steps, s, tally)
        gc.collect()
        rss.append(round(rss_mb(), 1))
        compiled.append(backend.compiled_kernel_count())
        round_s.append(round(time.perf_counter() - t, 1))
        print(f"round {r + 1}/{rounds}: {round_s[-1]} s, RSS {rss[-1]} MB, "
              f"{compiled[-1]} kernels", file=sys.stderr)  # fmt: skip
    wall = time.perf_counter() - t0
    total = tally.boat_steps["vector"] + tally.boat_steps["single"]
    growth = (rss[-1] - rss[0]) / rss[0] if rss else 0.0
    report = {
        "boat_steps": total,
        "boat_steps_by_env": tally.boat_steps,
        "rounds": rounds,
        "configs_per_round": len(cfgs),
        "num_envs": num_envs,
        "episodes_ended": tally.episodes,
        "nonfinite": tally.nonfinite,
        "terminations": dict(sorted(tally.terminations.items())),
        "terminations_by_config": tally.by_config,
        "physics_errors": tally.physics_errors,
        "rss_mb": rss,
        "rss_growth": round(growth, 4),
        "compiled_kernels": compiled,
        "recompiled_after_first_round": int(compiled[-1] - compiled[0]) if compiled else 0,
        "round_s": round_s,
        "wall_s": round(wall, 1),
        "boat_steps_per_s": round(total / wall, 1),
        "backend": {"arch": backend.active().resolved, "cpu_threads": backend.cpu_threads()},
    }
    report["ok"] = (
        sum(tally.nonfinite.values()) == 0
        and not tally.physics_errors
        and growth < 0.05
        and report["recompiled_after_first_round"] == 0
    )
    return report


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=COUNT, default=1_000_000, help="boat-steps in all")
    ap.add_argument("--rounds", type=COUNT, default=10, help="passes over every configuration")
    ap.add_argument("--num-envs", type=COUNT, default=16, help="boats in the vector env")
    ap.add_argument("--single-fraction", type=float_in(0.0, 1.0, closed_low=True), default=0.1,
                    help="share of the boat-steps run in single envs")  # fmt: skip
    ap.add_argument("--seed", type=SEED, default=0)
    args = ap.parse_args(argv)
    rep = soak(args.steps, args.rounds, args.num_envs, args.single_fraction, args.seed)
    print(json.dumps(rep, indent=1))
    return 0 if rep["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
