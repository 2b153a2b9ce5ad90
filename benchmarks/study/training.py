"""Training curves: success over training steps for every task, seeds as a band, beside the shipped runs.

    python benchmarks/study/training.py [--quick] [--out DIR] [--models models]

The seeds' curves are ``models/curves/<task>/seed_<k>/learning_curve.csv``,
written by ``benchmarks/study/train_seeds.py`` (PPO on the task's tuned
config, one step budget, several seeds): drawn as the median over the seeds
of the success rate of their last ``WINDOW`` training episodes at each of
evenly spaced training steps, the seeds' range as a band, and each seed's final evaluation (seeded
episodes, deterministic actions; ``train_seeds.py --eval-episodes``) as a
dot at its last step.

Reads what each shipped policy folder ``models/<task>/`` holds: a
``learning_curve.csv`` (one row per training episode, written by
``train/ppo.py``) where there is one, drawn as the success rate per bin of
training steps; and always ``train_stats.json`` (the final training
success rate at the run's step count) and ``eval.json`` (the 100-episode
evaluation: success rate with its Wilson 95 % interval), beside the task's
scripted baseline (``models/baselines/eval_<task>.json``, or the
``baseline`` entry of the policy's ``eval.json``, where ``train/ppo.py``
evaluated both on the same seeds). Tasks with a
baseline but no trained policy are listed. ``--quick`` changes nothing
(the study only reads files).
"""

from __future__ import annotations

import ast
import csv
import json
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import _study as C  # noqa: E402

MODELS = C.ROOT / "models"


#: training episodes in the trailing mean a curve point stands for (SB3's
#: console statistics use the last 100)
WINDOW = 50


def _trailing(t: np.ndarray, s: np.ndarray, at: np.ndarray, window: int = WINDOW) -> np.ndarray:
    """Success rate of the last ``window`` training episodes ended by each step in ``at``.

    Episodes of a vector env end in bursts (all time-outs at the same step), so
    a rate over a fixed bin of steps would rest on one or two episodes in some
    bins; a trailing window over episodes does not. NaN before the first one.
    """
    order = np.argsort(t, kind="stable")
    csum = np.concatenate([[0.0], np.cumsum(s[order])])
    n = np.searchsorted(t[order], at, side="right")
    k = np.minimum(window, n)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, (csum[n] - csum[n - k]) / k, np.nan)


def _episodes(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """A ``learning_curve.csv``: each training episode's end step and success (0/1)."""
    rows = list(csv.DictReader(open(path, encoding="utf-8")))
    return (np.array([float(r["timesteps"]) for r in rows]),
            np.array([float(r["success"]) for r in rows]))  # fmt: skip


def _curve(path: Path, bins: int = 40):
    t, s = _episodes(path)
    if not len(t):
        return None
    at = np.linspace(t.min(), t.max(), bins)
    rate = _trailing(t, s, at)
    return {"timesteps": at.tolist(), "success_rate": rate.tolist(), "episodes": len(t),
            "window_episodes": WINDOW}  # fmt: skip


def _seed_curves(folder: Path, bins: int = 40):
    """The seeds of one task: their curves at common steps, the median and range."""
    seeds = sorted(p for p in folder.glob("seed_*") if (p / "learning_curve.csv").exists())
    runs = []
    for p in seeds:
        t, s = _episodes(p / "learning_curve.csv")
        st = json.load(open(p / "train_stats.json", encoding="utf-8"))
        ev = p / "eval.json"
        e = json.load(open(ev, encoding="utf-8")) if ev.exists() else {}
        runs.append({
            "seed": int(p.name.split("_")[1]),
            "t": t,
            "s": s,
            "num_timesteps": int(st["num_timesteps"]),
            "env_id": st["env_id"],
            "eval_success_rate": e.get("success_rate"),
            "eval_episodes": e.get("episodes"),
        })  # fmt: skip
    if not runs:
        return None
    top = max(r["num_timesteps"] for r in runs)
    first = min((r["t"].min() for r in runs if len(r["t"])), default=0.0)
    at = np.linspace(first, top, bins)
    grid = np.array([_trailing(r["t"], r["s"], at) for r in runs])
    ok = np.isfinite(grid).all(axis=0)
    g = grid[:, ok]
    return {
        "env_id": runs[0]["env_id"],
        "seeds": [r["seed"] for r in runs],
        "timesteps": at[ok].tolist(),
        "window_episodes": WINDOW,
        "median": np.median(g, axis=0).tolist(),
        "low": g.min(axis=0).tolist(),
        "high": g.max(axis=0).tolist(),
        "final_eval_success_rate": [r["eval_success_rate"] for r in runs],
        "final_eval_episodes": [r["eval_episodes"] for r in runs],
        "num_timesteps": [r["num_timesteps"] for r in runs],
        "episodes": [int(len(r["t"])) for r in runs],
    }


def read(models: Path) -> dict:
    tasks, missing = {}, []
    seeds = {}
    curves = models / "curves"
    if curves.is_dir():
        for folder in sorted(p for p in curves.iterdir() if p.is_dir()):
            c = _seed_curves(folder)
            if c is not None:
                seeds[folder.name] = c
    baselines = {}
    for p in sorted((models / "baselines").glob("eval_*.json")):
        d = json.load(open(p, encoding="utf-8"))
        baselines[p.stem[len("eval_"):]] = {"success_rate": d["success_rate"],
                                            "policy": d.get("policy")}  # fmt: skip
    skip = ("baselines", "curves")
    for folder in sorted(p for p in models.iterdir() if p.is_dir() and p.name not in skip):
        stats, ev = folder / "train_stats.json", folder / "eval.json"
        if not stats.exists():
            continue
        st = json.load(open(stats, encoding="utf-8"))
        row = {
            "env_id": st["env_id"],
            "num_timesteps": st["num_timesteps"],
            "final_train_success_rate": st["final_train_success_rate"],
            "steps_per_s": st["steps_per_s"],
            "learn_wall_time_s": st["learn_wall_time_s"],
        }
        if ev.exists():
            e = json.load(open(ev, encoding="utf-8"))
            ci = e["success_ci95"]
            ci = ast.literal_eval(ci) if isinstance(ci, str) else ci
            row.update(eval_success_rate=e["success_rate"], eval_ci95=list(ci),
                       eval_episodes=e["episodes"])  # fmt: skip
        curve = folder / "learning_curve.csv"
        if curve.exists():
            row["curve"] = _curve(curve)
        else:
            missing.append(folder.name)
        if folder.name in baselines:
            row["baseline_success_rate"] = baselines[folder.name]["success_rate"]
        elif ev.exists() and isinstance(e.get("baseline"), dict):
            row["baseline_success_rate"] = e["baseline"]["success_rate"]
        tasks[folder.name] = row
    untrained = sorted(set(baselines) - set(tasks) - set(seeds))
    return {"tasks": tasks, "seed_curves": seeds, "without_learning_curve": missing,
            "without_policy": untrained, "baselines": baselines}  # fmt: skip


def _axes(ax, left: float, right: float, title: str) -> None:
    """Log steps (the seeds' short runs beside the shipped long ones), legend above the data."""
    from matplotlib.ticker import NullFormatter

    ax.set_xscale("log")
    ax.set(xlim=(0.7 * max(left, 1.0), 1.4 * max(right, 1.0)), ylim=(-0.02, 1.02),
           xlabel="training steps (log)", ylabel="success rate", title=title)  # fmt: skip
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.grid(alpha=0.3)


def plot(data: dict, out) -> list:
    plt = C.pyplot()
    tasks = data["tasks"]
    seeds = data.get("seed_curves", {})
    names = sorted(set(tasks) | set(seeds))
    cols = min(3, max(1, len(names)))
    rows = -(-max(1, len(names)) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.8 * cols, 3.9 * rows), squeeze=False)
    for ax in axes.flat[len(names) :]:
        ax.axis("off")
    for ax, name in zip(axes.flat, names, strict=False):
        sc = seeds.get(name)
        right = 0
        if sc:
            x = np.array(sc["timesteps"])
            ax.fill_between(x, sc["low"], sc["high"], color="C2", alpha=0.25,
                            label=f"seeds' range ({len(sc['seeds'])} seeds)")  # fmt: skip
            w = sc["window_episodes"]
            ax.plot(x, sc["median"], "-", color="C2",
                    label=f"seeds' median (last {w} training episodes)")  # fmt: skip
            ev = [(n, e) for n, e in zip(sc["num_timesteps"], sc["final_eval_success_rate"],
                                         strict=True) if e is not None]  # fmt: skip
            if ev:
                k = sorted({e for e in sc.get("final_eval_episodes", []) if e})
                ax.plot(*zip(*ev, strict=True), ".", color="C2", ms=9,
                        label="seeds' final evaluation"
                        + (f", {k[0]} episodes" if len(k) == 1 else ""))  # fmt: skip
            right = max(sc["num_timesteps"])
        t = tasks.get(name)
        # the first step any curve of the panel has
        shipped = (t or {}).get("curve") or {}
        starts = (sc or {}).get("timesteps", [])[:1] + shipped.get("timesteps", [])[:1]
        if t is None:
            base = data["baselines"].get(name)
            if base is not None:
                ax.axhline(base["success_rate"], color="k", ls="--", lw=1, label="baseline")
            _axes(ax, min(starts, default=right / 10), right, sc["env_id"])
            continue
        if t.get("curve"):
            c = t["curve"]
            w = c.get("window_episodes", WINDOW)
            ax.plot(c["timesteps"], c["success_rate"], "-", color="C0",
                    label=f"shipped run (last {w} training episodes)")  # fmt: skip
        elif not sc:
            ax.text(0.5, 0.55, "no learning curve recorded\n(final figures only)",
                    transform=ax.transAxes, ha="center", color="0.4")  # fmt: skip
        n = t["num_timesteps"]
        ax.plot([n], [t["final_train_success_rate"]], "o", color="C0",
                label="final training success")  # fmt: skip
        if "eval_success_rate" in t:
            lo, hi = t["eval_ci95"]
            s = t["eval_success_rate"]
            ax.errorbar([n], [s], yerr=[[s - lo], [hi - s]], fmt="D", color="C1", capsize=4,
                        label="evaluation, 100 episodes (95 % CI)")  # fmt: skip
        if "baseline_success_rate" in t:
            ax.axhline(t["baseline_success_rate"], color="k", ls="--", lw=1, label="baseline")
        _axes(ax, min(starts, default=n / 10), max(n, right), t["env_id"])
    handles = {}  # one legend for every panel: the same marks mean the same things
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(lab, h)
    fig.legend(handles.values(), handles.keys(), loc="lower center", ncol=4, fontsize=8,
               frameon=False)  # fmt: skip
    fig.tight_layout(rect=(0, 0.09, 1, 1))
    p = os.path.join(out, "training.png")
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return [p]


def main(argv=None) -> dict:
    ap = C.parser(__doc__)
    ap.add_argument("--models", default=str(MODELS),
                    help="the models folder read (its curves/ and each task's run; "
                         f"default {MODELS.relative_to(C.ROOT)})")  # fmt: skip
    models = Path(ap.parse_args(argv).models)
    if not models.is_dir():
        ap.error(f"--models: {models} is not a folder")
    return C.main("training", __doc__, lambda quick: read(models), plot, argv, ap)


if __name__ == "__main__":
    main()
