"""boat_gym on a GPU: correctness against the CPU, then throughput; prints JSON.

    python benchmarks/gpu_check.py                 # arch=cuda against arch=cpu
    python benchmarks/gpu_check.py --arch vulkan   # another Taichi GPU backend
    python benchmarks/gpu_check.py --arch cpu      # the script against itself (a smoke run)

Taichi is initialised once per process, so each architecture runs in its own
subprocess and returns arrays through a temporary ``.npz`` file.

Correctness: the same seeded scenario on both architectures, compared within
float tolerance (not bitwise: the FFT, the reduction order and fused
multiply-adds differ):

* the ambient ocean's height at a grid of points at t = 3.7 s (Phillips, wind 8 m/s):
  max abs difference <= ``--tol-height`` m (default 2e-3);
* an 8-boat native vector env of Waypoint-v0 (wake on, default sea), 25
  control steps (5 s) of fixed actions: boat position max abs difference <=
  ``--tol-position`` m (default 0.02) and speed <= ``--tol-speed`` m/s
  (default 0.02) at the end; the closed loop amplifies round-off, so longer
  horizons are compared by statistics, not here.

Throughput: ``benchmarks/bench_speed.py --arch <arch>`` at N = 1, 256, 1024,
4096 (its JSON, HalfCheetah-v5 on the CPU in the same run when MuJoCo is
installed). Not part of the test suite or CI.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def scenario(arch: str, path: str) -> None:
    """Run the scenario on ``arch`` and save its arrays to ``path``."""
    import gymnasium as gym

    import boat_gym  # noqa: F401
    from boat_gym import backend
    from boat_gym.water.ocean import Ocean

    backend.init(arch=arch)
    ocean = Ocean(wind_speed=8.0, seed=3)
    ocean.advance(np.array([3.7]))
    xs = np.linspace(-30.0, 30.0, 41)
    pts = np.stack(np.meshgrid(xs, xs, indexing="ij"), axis=-1).reshape(1, -1, 2)
    height = np.asarray(ocean.height(pts), dtype=np.float64)

    n = 8
    venv = gym.make_vec("boat_gym/Waypoint-v0", num_envs=n, vectorization_mode="vector_entry_point")
    venv.reset(seed=11)
    actions = np.tile(np.array([0.8, 0.3], np.float32), (n, 1))
    actions[::2, 1] = -0.3
    for _ in range(25):
        venv.step(actions)
    world = venv.unwrapped.core.world
    np.savez(
        path,
        height=height,
        position=np.asarray(world.position(), dtype=np.float64),
        velocity=np.asarray(world.velocity(), dtype=np.float64),
    )
    venv.close()


def _run_scenario(arch: str, tmp: str) -> dict:
    path = os.path.join(tmp, f"{arch}.npz")
    cmd = [sys.executable, __file__, "--scenario", arch, "--out", path]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if proc.returncode != 0:
        raise RuntimeError(f"the {arch} scenario failed:\n{proc.stderr[-3000:]}")
    with np.load(path) as z:
        return {k: z[k] for k in z.files}


def _probe_arch(arch: str) -> tuple[str | None, str]:
    """(the arch Taichi starts on when ``arch`` is asked for, why not), in a
    child process (Taichi falls back to the CPU without a device)."""
    code = (
        "import sys; from boat_gym import backend; "
        f"print(backend.init(arch={arch!r}).resolved, file=sys.__stdout__)"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=os.path.dirname(HERE)
    )
    lines = proc.stdout.strip().splitlines()
    if proc.returncode != 0 or not lines:
        return None, (proc.stderr.strip().splitlines() or ["it failed to start"])[-1][:300]
    return lines[-1].strip(), ""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--arch", default="cuda")
    ap.add_argument("--tol-height", type=float, default=2e-3)
    ap.add_argument("--tol-position", type=float, default=0.02)
    ap.add_argument("--tol-speed", type=float, default=0.02)
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 256, 1024, 4096])
    ap.add_argument("--no-throughput", action="store_true")
    ap.add_argument("--scenario", help=argparse.SUPPRESS)
    ap.add_argument("--out", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.scenario:
        scenario(args.scenario, args.out)
        return

    out: dict = {"benchmark": "gpu_check", "arch": args.arch}
    resolved, why = _probe_arch(args.arch)
    cpu = ("x64", "arm64")
    if resolved is None or (resolved in cpu and args.arch not in (*cpu, "cpu")):
        # checked before the CPU reference run: no device, no minutes spent
        out["skipped"] = (
            f"arch {args.arch!r} is not available here ({why or 'resolved to ' + str(resolved)})"
        )
        print(json.dumps(out, indent=2))
        raise SystemExit(2)
    with tempfile.TemporaryDirectory() as tmp:
        ref = _run_scenario("cpu", tmp)
        got = _run_scenario(args.arch, tmp)
    dh = float(np.max(np.abs(got["height"] - ref["height"])))
    dp = float(np.max(np.abs(got["position"] - ref["position"])))
    dv = float(
        np.max(
            np.abs(
                np.linalg.norm(got["velocity"], axis=1) - np.linalg.norm(ref["velocity"], axis=1)
            )
        )
    )
    checks = {
        "ocean_height_max_abs_m": [dh, args.tol_height],
        "position_max_abs_m": [dp, args.tol_position],
        "speed_max_abs_m_s": [dv, args.tol_speed],
    }
    out["correctness"] = {
        k: {"measured": round(v, 7), "tolerance": tol, "pass": v <= tol}
        for k, (v, tol) in checks.items()
    }
    out["correct"] = all(c["pass"] for c in out["correctness"].values())
    if not args.no_throughput:
        cmd = [
            sys.executable,
            os.path.join(HERE, "bench_speed.py"),
            "--arch",
            args.arch,
            "--rounds",
            "3",
        ]
        cmd += ["--sizes", *map(str, args.sizes)]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
        if proc.returncode == 0:
            out["throughput"] = json.loads(proc.stdout)
        else:
            out["throughput_error"] = proc.stderr[-3000:]
    print(json.dumps(out, indent=2))
    sys.exit(0 if out["correct"] else 1)


if __name__ == "__main__":
    main()
