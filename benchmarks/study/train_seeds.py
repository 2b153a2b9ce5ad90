"""Training curves over seeds: PPO on every task's tuned config, several seeds, one step budget.

    python benchmarks/study/train_seeds.py [--timesteps 2e5] [--seeds 0 1 2] [--jobs 2]
                                           [--tasks waypoint path_follow ...] [--runs runs/curves]

For each task with a config in ``configs/ppo/`` and each seed it runs
``train/ppo.py --config configs/ppo/<task>.yaml --seed <k> --n-timesteps
<min(T, the config's)> --output <runs>/<task>/seed_<k>`` (``--jobs`` runs
at once, each on one torch thread), evaluates the final policy over
``--eval-episodes`` seeded episodes (multi-boat tasks: world episodes) and
copies each run's ``learning_curve.csv``, ``train_stats.json`` and
``eval.json`` to ``models/curves/<task>/seed_<k>/``.
``benchmarks/study/training.py`` draws those as the seeds' median success
rate over training steps with their range as a band.

The learning-rate schedule of a run spans its own budget, so a curve shows a
run of that length, not the first steps of the shipped policy's longer run.

``--quick``: one task (Waypoint-v0), two seeds, 2,048 steps each, in this
process, into ``--out`` (default ``runs/results_quick``, never the full
run's ``docs/img/results``); nothing under ``models/`` is touched.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, os.path.dirname(__file__))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import _study as C  # noqa: E402
from _common import COUNT, SEED, float_in  # noqa: E402  (benchmarks/)

CONFIGS = C.ROOT / "configs" / "ppo"
CURVES = C.ROOT / "models" / "curves"
#: the files of a run that are kept
KEPT = ("learning_curve.csv", "train_stats.json", "eval.json")


def tasks() -> list[str]:
    """The tasks with a tuned PPO config (``configs/ppo/<task>.yaml``)."""
    return sorted(p.stem for p in CONFIGS.glob("*.yaml"))


def _config_steps(task: str) -> float:
    import yaml

    cfg = yaml.safe_load((CONFIGS / f"{task}.yaml").read_text(encoding="utf-8"))
    (hp,) = cfg.values()
    return float(hp["n_timesteps"])


def _command(task, seed, steps, out, eval_episodes) -> list[str]:
    return [
        sys.executable, str(C.ROOT / "train" / "ppo.py"),
        "--config", str(CONFIGS / f"{task}.yaml"), "--seed", str(seed),
        "--n-timesteps", str(int(steps)), "--output", str(out),
        "--eval-episodes", str(eval_episodes), "--eval-n-envs", "50",
        "--no-baseline", "--no-plots", "--no-progress-bar", "--threads", "1",
        "--save-freq", str(10**9),
    ]  # fmt: skip


def _keep(run: Path, dest: Path) -> dict:
    dest.mkdir(parents=True, exist_ok=True)
    for name in KEPT:
        if (run / name).exists():
            data = (run / name).read_text(encoding="utf-8")
            if name == "eval.json":  # the figures, not every episode
                d = json.loads(data)
                d.pop("per_episode", None)
                d.pop("episodes_detail", None)
                # the run's model is not kept: no path that exists only here
                d["model"] = None
                d["model_kept"] = False
                data = json.dumps(d, indent=1) + "\n"
            (dest / name).write_text(data, encoding="utf-8")
    stats = json.loads((run / "train_stats.json").read_text(encoding="utf-8"))
    ev = run / "eval.json"
    e = json.loads(ev.read_text(encoding="utf-8")) if ev.exists() else {}
    return {
        "num_timesteps": stats["num_timesteps"],
        "learn_wall_time_s": stats["learn_wall_time_s"],
        "eval_success_rate": e.get("success_rate", e.get("success_without_collision")),
    }


def run_all(task_list, seeds, budget, jobs, runs: Path, dest: Path, eval_episodes: int) -> dict:
    todo = [(t, s, min(budget, _config_steps(t))) for t in task_list for s in seeds]
    env = dict(os.environ, PYTHONPATH=str(C.ROOT), OMP_NUM_THREADS="1")

    def one(job):
        t, s, steps = job
        out = runs / t / f"seed_{s}"
        if out.exists():
            shutil.rmtree(out)
        out.mkdir(parents=True)
        t0 = time.perf_counter()
        with open(out.parent / f"seed_{s}.log", "w", encoding="utf-8") as log:
            rc = subprocess.call(_command(t, s, steps, out, eval_episodes), env=env,
                                 stdout=log, stderr=subprocess.STDOUT, cwd=C.ROOT)  # fmt: skip
        if rc != 0:
            raise RuntimeError(f"{t} seed {s}: train/ppo.py exited {rc}; see {out.parent}")
        row = _keep(out, dest / t / f"seed_{s}")
        row.update(task=t, seed=s, wall_s=round(time.perf_counter() - t0, 1))
        print(json.dumps(row), flush=True)
        return row

    with ThreadPoolExecutor(max_workers=max(1, int(jobs))) as pool:
        rows = list(pool.map(one, todo))
    return {"runs": rows, "budget": budget, "seeds": list(seeds)}


def run_quick(out: Path) -> dict:
    """Two 2,048-step Waypoint-v0 runs in this process (the test suite's)."""
    sys.path.insert(0, str(C.ROOT))
    from train.ppo import train

    rows = []
    for s in (0, 1):
        run = out / "train_seeds_runs" / "waypoint" / f"seed_{s}"
        train(config=str(CONFIGS / "waypoint.yaml"), output=run, seed=s, n_timesteps=2048,
              hyperparams={"n_envs": 8, "n_steps": 128, "batch_size": 256},
              eval_episodes=4, eval_n_envs=4, baseline=False, plots=False,
              progress_bar=False, verbose=0, save_freq=10**9)  # fmt: skip
        row = _keep(run, out / "train_seeds_curves" / "waypoint" / f"seed_{s}")
        row.update(task="waypoint", seed=s)
        rows.append(row)
    return {"runs": rows, "budget": 2048, "seeds": [0, 1]}


def _distinct(ap, name: str, values) -> None:
    repeated = sorted({v for v in values if list(values).count(v) > 1})
    if repeated:
        ap.error(f"argument {name}: {repeated} given more than once (each run has one folder)")


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="a tiny version (seconds): Waypoint-v0, seeds 0 and 1, 2,048 steps, in "
                         "this process; --timesteps, --seeds, --tasks, --jobs, --eval-episodes, "
                         "--runs and --dest do not apply")  # fmt: skip
    ap.add_argument(
        "--out",
        default=None,
        help="folder of the JSON (quick: runs too; default: docs/img/results; with --quick "
        "runs/results_quick)",
    )
    ap.add_argument("--timesteps", type=float_in(1.0, closed_low=True), default=2e5,
                    help="steps per run, >= 1 (at most the config's n_timesteps)")  # fmt: skip
    ap.add_argument("--seeds", type=SEED, nargs="+", default=[0, 1, 2], help="seeds (>= 0)")
    ap.add_argument("--tasks", nargs="+", default=None, choices=tasks(), metavar="TASK",
                    help=f"tasks with a config in configs/ppo (default: all: "
                         f"{', '.join(tasks())})")  # fmt: skip
    ap.add_argument("--jobs", type=COUNT, default=2, help="runs at once")
    ap.add_argument("--eval-episodes", type=COUNT, default=100)
    ap.add_argument("--runs", default=str(C.ROOT / "runs" / "curves"), help="the runs' folders")
    ap.add_argument("--dest", default=str(CURVES), help="where the kept files go")
    args = ap.parse_args(argv)
    _distinct(ap, "--seeds", args.seeds)
    _distinct(ap, "--tasks", args.tasks or [])
    out = Path(args.out or (C.QUICK_OUT if args.quick else C.DEFAULT_OUT))
    C.check_out(ap, out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    if args.quick:
        data = run_quick(out)
    else:
        data = run_all(args.tasks or tasks(), args.seeds, args.timesteps, args.jobs,
                       Path(args.runs), Path(args.dest), args.eval_episodes)  # fmt: skip
    data = {
        "study": "train_seeds",
        "quick": bool(args.quick),
        "wall_time_s": round(time.perf_counter() - t0, 1),
        "command": "python benchmarks/study/train_seeds.py" + (" --quick" if args.quick else ""),
        **data,
    }
    with open(out / "train_seeds.json", "w", encoding="utf-8") as f:
        json.dump(C._clean(data), f, indent=1)
    print(json.dumps({k: v for k, v in data.items() if not isinstance(v, (list, dict))}))
    return data


if __name__ == "__main__":
    main()
