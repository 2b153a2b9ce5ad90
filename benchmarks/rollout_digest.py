"""SHA-256 digests of seeded rollouts of the registered envs (a same-machine
check that a refactoring left the simulation bit-identical).

    PYTHONPATH=. python benchmarks/rollout_digest.py            # prints JSON
    PYTHONPATH=. python benchmarks/rollout_digest.py --write    # tests/data/rollout_digests.json

Each case makes an env with the given keywords, resets it with a seed (and
reset options), steps a fixed action sequence and hashes every observation,
reward and the world's state vector, bit for bit. Taichi compiles its kernels
for the host CPU, so the digests hold on one machine only: the file records
the machine they were taken on (``fingerprint``), and
``tests/test_rollout_digest.py`` compares only on that machine.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import pathlib
import platform
import sys

import numpy as np

PATH = pathlib.Path(__file__).resolve().parents[1] / "tests" / "data" / "rollout_digests.json"
STEPS = 12

#: (name, env id, make() keywords, reset options)
CASES = (
    ("waypoint_default", "boat_gym/Waypoint-v0", {}, None),
    ("path_follow_default", "boat_gym/PathFollow-v0", {}, None),
    ("station_keeping_default", "boat_gym/StationKeeping-v0", {}, None),
    ("seakeeping_default", "boat_gym/Seakeeping-v0", {}, None),
    (
        "waypoint_randomised_sea",
        "boat_gym/Waypoint-v0",
        {"randomization": {"sea_state": (2, 5), "wind_direction": (-1.0, 1.0)}},
        None,
    ),
    ("waypoint_wind_option", "boat_gym/Waypoint-v0", {}, {"wind_speed": 7.0}),
    ("waypoint_sea_state_option", "boat_gym/Waypoint-v0", {}, {"sea_state": 6}),
    (
        "waypoint_jonswap",
        "boat_gym/Waypoint-v0",
        {
            "sea": {"spectrum": "jonswap", "hs": 2.0, "tp": 7.5},
            "randomization": {"sea_hs": (1.0, 3.0)},
        },
        None,
    ),
)


def fingerprint() -> dict:
    """What makes float results machine-specific: CPU (its model name and a
    hash of its instruction-set flags, which the JIT compiles for: a
    virtual machine may name only the family), Python, numpy, taichi."""
    from boat_gym._taichi import ti

    cpu = platform.processor() or platform.machine()
    flags = ""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name") and cpu == (
                    platform.processor() or platform.machine()
                ):
                    cpu = line.split(":", 1)[1].strip()
                elif line.startswith(("flags", "Features")) and not flags:
                    flags = " ".join(sorted(line.split(":", 1)[1].split()))
    except OSError:
        pass
    return {
        "cpu": cpu,
        "cpu_flags_sha256": hashlib.sha256(flags.encode()).hexdigest()[:16] if flags else None,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "taichi": ".".join(str(v) for v in ti.__version__),
    }


def digest(env_id: str, kwargs: dict, options: dict | None, seed: int = 7) -> str:
    import gymnasium as gym

    import boat_gym  # noqa: F401

    env = gym.make(env_id, **kwargs)
    h = hashlib.sha256()
    obs, _ = env.reset(seed=seed, options=options)
    h.update(np.ascontiguousarray(obs).tobytes())
    rng = np.random.default_rng(seed)
    for _ in range(STEPS):
        a = rng.uniform(-1.0, 1.0, 2).astype(np.float32)
        obs, r, term, trunc, _ = env.step(a)
        h.update(np.ascontiguousarray(obs).tobytes())
        h.update(np.float64(r).tobytes())
        if term or trunc:
            break
    h.update(np.ascontiguousarray(env.unwrapped.world.state_np).tobytes())
    env.close()
    return h.hexdigest()


def all_digests() -> dict:
    return {name: digest(env_id, kw, opts) for name, env_id, kw, opts in CASES}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--write", action="store_true", help=f"write {PATH}")
    args = p.parse_args(argv)
    out = {"fingerprint": fingerprint(), "steps": STEPS, "digests": all_digests()}
    text = json.dumps(out, indent=2, sort_keys=True)
    print(text)
    if args.write:
        PATH.parent.mkdir(parents=True, exist_ok=True)
        PATH.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
