"""Plots of a training run: the learning curve and top-down trajectories.

    python train/report.py runs/waypoint        # (re)draw the PNGs of a run folder
    cp -r models/waypoint /tmp/wp && python train/report.py /tmp/wp --trace   # a shipped folder: its evaluation's first 4 episodes traced again

``train/ppo.py`` calls :func:`write_report` at the end of a run; it reads
nothing but the files the run wrote beside its model:

* ``learning_curve.csv``: one row per training episode (``timesteps`` at
  its end, ``return``, ``length`` in control steps, ``success`` 0/1 and the
  termination ``reason``), drawn as ``learning_curve.png`` (success rate and
  mean return per bin of training steps, with the final evaluation of the
  policy and of the task's baseline as horizontal lines);
* ``trajectories.json``: the first evaluation episodes' tracks (world x
  east, y north, m) with the task's marks (waypoints, path, station or
  goals), the baseline's tracks over the same seeds beside them, drawn as
  ``trajectories.png``. ``--trace`` writes it first for a folder that has
  a trained model's ``model.zip`` and a single-boat ``eval.json``
  (``train/evaluate.py --output``) but no tracks, a copy of a shipped
  ``models/<name>`` folder: the first evaluation episodes of that
  ``eval.json`` (its env id, env keywords and seeds) are run again, the
  policy's and the task's baseline's (:func:`train.evaluate.trace_run`). A
  baseline controller's own ``eval.json`` (``train/evaluate.py --policy
  los ...``) has no model to run and is refused, as is a multi-boat model's
  (its tracks come from its training run, ``train/ppo.py``).

The command line writes the PNGs (and with ``--trace`` ``trajectories.json``)
into the folder it is given, so it refuses a folder under the repository's
``models/`` (the shipped, git-tracked policies) unless given ``--force``:
copy the folder first (``cp -r models/waypoint /tmp/wp``). A file it cannot
read (a ``learning_curve.csv`` without a column, a ``trajectories.json``
episode without tracks, a corrupt ``eval.json``) is refused naming the file
and what is wrong (a usage error, exit status 2).

Plotting needs matplotlib (the ``train`` extra); without it the PNGs are
skipped with a one-line notice and the CSV and JSON files are still written.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
from pathlib import Path

import numpy as np

__all__ = [
    "CURVE_FILE",
    "TRAJECTORY_FILE",
    "CURVE_COLUMNS",
    "have_matplotlib",
    "write_curve",
    "read_curve",
    "binned_curve",
    "plot_learning_curve",
    "plot_trajectories",
    "write_report",
    "main",
]

CURVE_FILE = "learning_curve.csv"
TRAJECTORY_FILE = "trajectories.json"
#: columns of ``learning_curve.csv``
CURVE_COLUMNS = ("timesteps", "return", "length", "success", "reason")


def have_matplotlib() -> bool:
    """Whether matplotlib can be imported (the ``train`` extra installs it)."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return False
    return True


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")  # files only, no display
    import matplotlib.pyplot as plt

    return plt


# ------------------------------------------------------------------ the curve
def write_curve(path: str | os.PathLike, rows: list[dict]) -> None:
    """``rows`` (dicts with :data:`CURVE_COLUMNS`) as CSV."""
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=CURVE_COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: r[k] for k in CURVE_COLUMNS})


def read_curve(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """``learning_curve.csv`` as columns (numbers as arrays, reasons as strings).

    Raises:
        ValueError: a missing column or a value that is not a number (the
            file, the column and the line in the message).
    """
    path = Path(path)
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            header = list(reader.fieldnames or [])
    except (UnicodeDecodeError, csv.Error) as exc:
        raise ValueError(f"{path}: not a readable CSV file ({exc})") from exc
    missing = [c for c in CURVE_COLUMNS if c not in header]
    if missing:
        raise ValueError(
            f"{path}: missing column(s) {missing}; a learning curve has the columns "
            f"{list(CURVE_COLUMNS)} (found {header})"
        )
    out: dict[str, list] = {c: [] for c in CURVE_COLUMNS}
    kinds = {"timesteps": int, "return": float, "length": int, "success": int, "reason": str}
    for line, r in enumerate(rows, start=2):
        for c, kind in kinds.items():
            v = r.get(c)
            try:
                if v is None:
                    raise ValueError("missing")
                out[c].append(kind(v) if kind is not int else int(float(v)))
            except ValueError:
                what = "an integer" if kind is int else "a number" if kind is float else "text"
                raise ValueError(f"{path} line {line}: {c} must be {what}, got {v!r}") from None
    return {
        "timesteps": np.array(out["timesteps"], dtype=np.int64),
        "return": np.array(out["return"], dtype=np.float64),
        "length": np.array(out["length"], dtype=np.int64),
        "success": np.array(out["success"], dtype=np.int64),
        "reason": np.array(out["reason"], dtype=object),
    }


def binned_curve(curve: dict[str, np.ndarray], bins: int = 40) -> dict[str, np.ndarray]:
    """Episode means per bin of training steps: ``steps`` (bin centres),
    ``success``, ``return``, ``episodes`` (count); empty bins are dropped.

    ``bins``: at most this many equal bins between 0 and the last episode's
    end (fewer when there are fewer episodes)."""
    t = np.asarray(curve["timesteps"], dtype=np.float64)
    if len(t) == 0:
        empty = np.zeros(0)
        return {"steps": empty, "success": empty, "return": empty, "episodes": empty}
    bins = max(1, min(int(bins), len(t)))
    edges = np.linspace(0.0, float(t.max()), bins + 1)
    which = np.clip(np.searchsorted(edges, t, side="left") - 1, 0, bins - 1)
    count = np.bincount(which, minlength=bins)
    keep = count > 0
    succ = np.bincount(which, weights=curve["success"], minlength=bins)
    ret = np.bincount(which, weights=curve["return"], minlength=bins)
    centres = 0.5 * (edges[:-1] + edges[1:])
    return {
        "steps": centres[keep],
        "success": succ[keep] / count[keep],
        "return": ret[keep] / count[keep],
        "episodes": count[keep].astype(np.float64),
    }


def plot_learning_curve(
    curve: dict[str, np.ndarray],
    path: str | os.PathLike,
    title: str = "",
    evaluation: dict | None = None,
    baseline: dict | None = None,
    total_steps: int | None = None,
) -> Path:
    """Success rate and mean return over training steps, with the final
    evaluation (``success_rate``, ``success_ci95``, ``return_mean``) of the
    policy and of the baseline as horizontal lines; the x axis ends at
    ``total_steps`` (default: the last episode's end)."""
    plt = _pyplot()
    b = binned_curve(curve)
    fig, (ax_s, ax_r) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax_r.scatter(curve["timesteps"], curve["return"], s=3, alpha=0.2, color="tab:blue")
    ax_s.plot(b["steps"], b["success"], "o-", ms=3, color="tab:blue", label="training episodes")
    ax_r.plot(b["steps"], b["return"], "o-", ms=3, color="tab:blue", label="training episodes")
    base_name = f"baseline ({baseline.get('policy', '')})" if baseline else "baseline"
    for res, color, name in (
        (evaluation, "tab:green", "final PPO policy"),
        (baseline, "tab:red", base_name),
    ):
        if not res:
            continue
        label = f"{name}, {res['episodes']} evaluation episodes"
        ax_s.axhline(res["success_rate"], color=color, ls="--", label=label)
        lo, hi = res.get("success_ci95", (None, None))
        if lo is not None:
            ax_s.axhspan(lo, hi, color=color, alpha=0.1)
        if res.get("return_mean") is not None:
            ax_r.axhline(res["return_mean"], color=color, ls="--", label=label)
    if len(curve["timesteps"]) == 0:
        ax_s.text(0.5, 0.5, "no training episode ended", ha="center", va="center",
                  transform=ax_s.transAxes, color="0.4")  # fmt: skip
    end = total_steps or (int(curve["timesteps"].max()) if len(curve["timesteps"]) else 1)
    ax_r.set_xlim(0, end)
    ax_s.set_ylim(-0.02, 1.02)
    ax_s.set_ylabel("success rate")
    ax_r.set_ylabel("episode return")
    ax_r.set_xlabel("environment steps (all boats)")
    ax_s.legend(loc="best", fontsize=8)
    ax_s.grid(alpha=0.3)
    ax_r.grid(alpha=0.3)
    ax_s.set_title(title or "learning curve")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)


# ------------------------------------------------------------------ trajectories
def _draw_markers(ax, markers: dict, colors: list) -> None:
    for k, (x, y) in enumerate(markers.get("goals") or []):  # one per boat, in its colour
        c = colors[k % len(colors)]
        ax.plot([x], [y], "*", color=c, ms=12, mec="k", label="goals" if k == 0 else None)
    wp = markers.get("waypoints")
    if wp is not None and len(wp):
        wp = np.asarray(wp, dtype=np.float64)
        ax.plot(wp[:, 0], wp[:, 1], "x", color="k", ms=8, mew=2, label="waypoints")
        for i, (x, y) in enumerate(wp[:, :2]):
            ax.annotate(str(i), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
    path = markers.get("path")
    if path is not None and len(path):
        path = np.asarray(path, dtype=np.float64)
        ax.plot(path[:, 0], path[:, 1], "-", color="0.5", lw=1.5, label="path")
    station = markers.get("station")
    if station is not None:
        x, y, r = (float(v) for v in station)
        from matplotlib.patches import Circle

        ax.add_patch(Circle((x, y), r, fill=False, color="k", ls=":", label="station"))
        ax.plot([x], [y], "+", color="k", ms=10)


def plot_trajectories(
    trajectories: dict, path: str | os.PathLike, title: str = "", max_panels: int = 6
) -> Path:
    """One top-down panel per evaluation episode of ``trajectories`` (the
    ``trajectories.json`` layout: ``{"policy": [...], "baseline": [...]}``,
    each episode ``{"seed", "success", "reason", "tracks": [[[x, y], ...],
    ...], "markers": {...}}``): the policy's tracks solid, the baseline's
    over the same seed dashed; circles mark the starts, squares the ends."""
    plt = _pyplot()
    eps = list(trajectories.get("policy") or [])[:max_panels]
    base = {e["seed"]: e for e in trajectories.get("baseline") or []}
    n = max(1, len(eps))
    cols = 2 if n == 4 else min(3, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 4.0 * rows), squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax in axes.ravel()[len(eps) :]:
        ax.axis("off")
    names = trajectories.get("names", {})
    for ax, ep in zip(axes.ravel(), eps, strict=False):
        _draw_markers(ax, ep.get("markers") or {}, colors)
        other = base.get(ep["seed"])
        single = len(ep["tracks"]) == 1  # one boat: policy blue, baseline red
        for k, tr in enumerate(ep["tracks"]):
            tr = np.asarray(tr, dtype=np.float64).reshape(-1, 2)
            c = colors[k % len(colors)]
            ax.plot(tr[:, 0], tr[:, 1], "-", color=c, lw=1.6,
                    label=names.get("policy", "policy") if k == 0 else None)  # fmt: skip
            ax.plot(tr[:1, 0], tr[:1, 1], "o", color=c, ms=5)
            ax.plot(tr[-1:, 0], tr[-1:, 1], "s", color=c, ms=4)
            if other is not None and k < len(other["tracks"]):
                tb = np.asarray(other["tracks"][k], dtype=np.float64).reshape(-1, 2)
                cb = "tab:red" if single else c
                ax.plot(tb[:, 0], tb[:, 1], "--", color=cb, lw=1.0, alpha=0.7,
                        label=names.get("baseline", "baseline") if k == 0 else None)  # fmt: skip
                ax.plot(tb[-1:, 0], tb[-1:, 1], "s", color=cb, ms=3, alpha=0.7)
        outcome = ep.get("outcome") or ("success" if ep.get("success") else ep.get("reason", ""))
        if other is not None:
            b_out = other.get("outcome") or (
                "success" if other.get("success") else other.get("reason", "")
            )
            outcome = f"{outcome}\nbaseline: {b_out}"
        ax.set_title(f"seed {ep['seed']}: {outcome}", fontsize=9)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x east (m)")
        ax.set_ylabel("y north (m)")
        ax.grid(alpha=0.3)
    if eps:
        axes.ravel()[0].legend(loc="best", fontsize=7)
    fig.suptitle(title or "evaluation episodes, top-down")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)


# ------------------------------------------------------------------ a run folder
def _read_json(path: Path) -> dict | None:
    """The JSON object in ``path``, None when there is no such file.

    Raises:
        ValueError: the file is not JSON or not a JSON object (named).
    """
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: not valid JSON ({exc})") from exc
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected a JSON object, got {type(data).__name__}")
    return data


def _check_evaluation(res: dict | None, where: str) -> None:
    """ValueError naming ``where`` unless ``res`` (drawn beside the learning
    curve) has a number ``success_rate`` and ``episodes``."""
    if not res:
        return
    if not isinstance(res, dict):
        raise ValueError(f"{where}: expected an evaluation (a JSON object), got {res!r}")
    for key in ("success_rate", "episodes"):
        v = res.get(key)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(
                f"{where}: {key!r} must be a number, got {v!r} (an evaluation as "
                "train/evaluate.py --output writes it)"
            )
    ci = res.get("success_ci95")
    if ci is not None and not (
        isinstance(ci, (list, tuple))
        and len(ci) == 2
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in ci)
    ):
        raise ValueError(f"{where}: 'success_ci95' must be [low, high], got {ci!r}")


def _check_trajectories(traj: dict, path: Path) -> None:
    """ValueError naming ``path`` unless ``traj`` has the ``trajectories.json``
    layout :func:`plot_trajectories` draws: ``"policy"`` (and ``"baseline"``)
    lists of episodes, each a mapping with a ``"seed"`` and ``"tracks"``, a
    list of tracks of ``[x, y]`` points."""
    for which in ("policy", "baseline"):
        eps = traj.get(which)
        if eps is None:
            continue
        if not isinstance(eps, list):
            raise ValueError(f"{path}: {which!r} must be a list of episodes, got {eps!r:.60}")
        for i, ep in enumerate(eps):
            where = f"{path}: {which}[{i}]"
            if not isinstance(ep, dict):
                raise ValueError(f"{where} must be an episode (a JSON object), got {ep!r:.60}")
            missing = [k for k in ("seed", "tracks") if k not in ep]
            if missing:
                raise ValueError(
                    f"{where} has no {' and no '.join(repr(k) for k in missing)} (an episode "
                    "holds its seed and its tracks, lists of [x, y] points)"
                )
            if not isinstance(ep["tracks"], list):
                raise ValueError(f"{where}: 'tracks' must be a list of tracks")
            for k, tr in enumerate(ep["tracks"]):
                try:
                    a = np.asarray(tr, dtype=np.float64)
                except (ValueError, TypeError):
                    a = None
                if a is None or not (a.size == 0 or (a.ndim == 2 and a.shape[1] == 2)):
                    raise ValueError(f"{where}: tracks[{k}] must be a list of [x, y] points")
            if ep.get("markers") is not None and not isinstance(ep["markers"], dict):
                raise ValueError(f"{where}: 'markers' must be a mapping")


#: the repository's shipped, git-tracked model folders
MODELS_DIR = Path(__file__).resolve().parents[1] / "models"


def in_models_dir(folder: str | os.PathLike, models_dir: Path | None = None) -> bool:
    """Whether ``folder`` is (inside) ``models_dir`` (default :data:`MODELS_DIR`,
    the repository's ``models/``)."""
    try:
        return Path(folder).resolve().is_relative_to(Path(models_dir or MODELS_DIR).resolve())
    except OSError:
        return False


def check_traceable(run: str | os.PathLike) -> None:
    """ValueError naming the file unless :func:`train.evaluate.trace_run`
    can trace the folder ``run``: an ``eval.json`` of a trained model on a
    single-boat task, and the model's ``model.zip`` beside it. A baseline
    controller's evaluation (``train/evaluate.py --policy los ...``) has no
    model to run again; a multi-boat model's tracks come from its training run."""
    from train.common import is_multi

    run = Path(run)
    path = run / "eval.json"
    ev = _read_json(path)
    if ev is None:
        raise ValueError(
            f"{run} has no eval.json to trace (write one with train/evaluate.py --model {run} "
            f"--output {path})"
        )
    env_id = ev.get("env_id")
    config_id = _config_env_id(run)
    multi = (
        is_multi(env_id)
        or is_multi(config_id)
        or (not env_id and any(k in ev for k in ("task", "num_boats", "boat_episodes")))
    )
    if multi:
        task = env_id or config_id or f"the {ev.get('task', 'multi-boat')} task"
        raise ValueError(
            f"{path} is the evaluation of a multi-boat model ({task}); --trace re-runs "
            "single-boat evaluations only (a multi-boat run's trajectories.json is written by "
            "its training run, train/ppo.py): evaluate it with python -m boat_gym.multi.evaluate "
            f"--model {run}, or picture its boats with benchmarks/make_multi_frames.py --model "
            f"{run}; without --trace this script draws its learning curve"
        )
    if not env_id:
        raise ValueError(
            f"{path} names no env_id: not an evaluation of train/evaluate.py --output, "
            "which --trace runs again"
        )
    policy = ev.get("policy", "model")
    if policy != "model":
        raise ValueError(
            f"{path} is the evaluation of the baseline controller {policy!r}, not of a trained "
            "model: --trace runs a trained model's evaluation episodes again (with the task's "
            "baseline beside them) and cannot trace a baseline's evaluation without a model; "
            "put the eval.json of a model (train/evaluate.py --model <folder> --output "
            "<folder>/eval.json) beside its model.zip"
        )
    if not (run / "model.zip").is_file():
        raise ValueError(
            f"{path} is the evaluation of a trained model, but {run / 'model.zip'} does not "
            "exist: --trace runs the model again (copy the whole model folder)"
        )


def _config_env_id(run: Path) -> str | None:
    """The env id of ``run/config.yaml``, None without one (or a malformed one)."""
    path = run / "config.yaml"
    if not path.is_file():
        return None
    try:
        from train.common import read_env_entry

        return read_env_entry(path)[0]
    except ValueError:
        return None


#: the recorded baseline evaluations (``train/evaluate.py --policy baseline ...
#: --output models/baselines/eval_<task>.json``)
BASELINES_DIR = Path(__file__).resolve().parents[1] / "models" / "baselines"


def recorded_baseline(
    evaluation: dict | None, run: Path, baselines_dir: Path = BASELINES_DIR
) -> dict | None:
    """The baseline evaluation to draw beside ``evaluation``: its own
    ``"baseline"`` entry (what a training run writes), else the run folder's
    ``eval_baseline.json``, else a recorded one in ``baselines_dir`` of the
    same env id, seed and number of episodes (a shipped model folder's
    ``eval.json`` comes from ``train/evaluate.py`` and names none). A recorded
    one scored with env keywords that make another task (another reward, sea
    or physics; keywords that restate the id's defaults do not) keeps its
    success rate and drops its return (a return on another reward is not
    comparable)."""
    if not evaluation:
        return None
    if evaluation.get("baseline"):
        return evaluation["baseline"]
    own = _read_json(run / "eval_baseline.json")
    if own:
        return own
    if not baselines_dir.is_dir():
        return None
    for path in sorted(baselines_dir.glob("*.json")):
        rec = _read_json(path) or {}
        if (rec.get("env_id"), rec.get("seed"), rec.get("episodes")) != (
            evaluation.get("env_id"),
            evaluation.get("seed"),
            evaluation.get("episodes"),
        ) or rec.get("policy") != "baseline":
            continue
        from boat_gym.baselines import TASK_BASELINES

        rec = dict(rec)
        rec["policy"] = TASK_BASELINES.get(rec["env_id"], "baseline")
        if not _same_task(rec["env_id"], rec.get("env_kwargs"), evaluation.get("env_kwargs")):
            rec["return_mean"] = None
        return rec
    return None


def _same_task(env_id: str, kwargs_a: dict | None, kwargs_b: dict | None) -> bool:
    """Whether two sets of env keywords give ``env_id`` the same task, sea and
    physics (e.g. keywords that restate the id's defaults): both resolved as
    ``gymnasium.make`` resolves them (the id's registered keywords under
    them), without building an env; False where either does not resolve."""
    a, b = dict(kwargs_a or {}), dict(kwargs_b or {})
    if a == b:
        return True
    import gymnasium as gym

    import boat_gym  # noqa: F401  (registers the ids)
    from boat_gym.baselines.core import task_class
    from boat_gym.envs.spec import resolve_config

    try:
        cls = task_class(env_id).config_cls
        registered = dict(gym.spec(env_id).kwargs)
        return resolve_config(cls, **{**registered, **a}) == resolve_config(
            cls, **{**registered, **b}
        )
    except (ValueError, TypeError, gym.error.Error):  # an id or keyword that no longer resolves
        return False


def write_report(
    run: str | os.PathLike, title: str | None = None, trace: bool = False
) -> list[Path]:
    """Draw ``learning_curve.png`` and ``trajectories.png`` from the files of
    the run folder ``run`` (those present); returns the PNGs written. Without
    matplotlib, prints a one-line notice and returns ``[]``. ``trace``:
    write ``trajectories.json`` first by running the first episodes of the
    folder's ``eval.json`` again (:func:`train.evaluate.trace_run`; see
    :func:`check_traceable` for what it refuses).

    Raises:
        ValueError: a file of ``run`` that cannot be read or drawn (named).
    """
    run = Path(run)
    if not have_matplotlib():
        print("plots skipped: matplotlib is not installed (pip install 'boat_gym[train]')")
        return []
    # every file is read and checked before anything is written
    if trace:
        check_traceable(run)
    evaluation = _read_json(run / "eval.json")
    baseline = recorded_baseline(evaluation, run)
    _check_evaluation(evaluation, str(run / "eval.json"))
    _check_evaluation(baseline, f"the baseline evaluation beside {run / 'eval.json'}")
    stats = _read_json(run / "train_stats.json") or {}
    curve = read_curve(run / CURVE_FILE) if (run / CURVE_FILE).is_file() else None
    if trace:
        from train.evaluate import trace_run

        trace_run(run)
    traj = _read_json(run / TRAJECTORY_FILE)
    if traj:
        _check_trajectories(traj, run / TRAJECTORY_FILE)
    title = title or (evaluation or {}).get("env_id") or run.name
    written = []
    if curve is not None:
        written.append(
            plot_learning_curve(
                curve,
                run / "learning_curve.png",
                title,
                evaluation,
                baseline,
                stats.get("num_timesteps"),
            )  # fmt: skip
        )
    if traj and traj.get("policy"):
        written.append(plot_trajectories(traj, run / "trajectories.png", title))
    return written


def main(argv: list[str] | None = None) -> list[Path]:
    from train.common import usage_error, user_errors

    ap = argparse.ArgumentParser(
        prog="report.py",
        description="Draw the PNGs of a train/ppo.py run folder (or of a model folder with "
        "--trace) into that folder.",
    )
    ap.add_argument("run", help="run folder (holds learning_curve.csv, trajectories.json)")
    ap.add_argument(
        "--trace",
        action="store_true",
        help="first write trajectories.json by running the first episodes of the folder's "
        "eval.json again, the policy's and the baseline's (for a model folder without tracks, "
        "e.g. a copy of models/waypoint: cp -r models/waypoint /tmp/wp; needs the folder's "
        "model.zip, so a baseline's own eval.json is refused; single-boat tasks only)",
    )
    ap.add_argument(
        "--force",
        action="store_true",
        help="write into a folder under the repository's models/ (the shipped, git-tracked "
        "policies), which is refused otherwise: copy the folder first instead",
    )
    args = ap.parse_args(argv)
    run = Path(args.run)
    if not run.is_dir():
        usage_error(ap, f"run folder {run} does not exist")
    if in_models_dir(run) and not args.force:
        usage_error(
            ap,
            f"{run} is under the repository's models/ (shipped, git-tracked files): this "
            "script writes its PNGs (and with --trace trajectories.json) into the folder; "
            f"copy it first (cp -r {run} /tmp/{run.resolve().name}) or pass --force",
        )
    try:
        paths = write_report(run, trace=args.trace)
    except user_errors() as e:
        usage_error(ap, e)
    if not paths and have_matplotlib():
        usage_error(
            ap,
            f"{run} holds nothing to draw: no {CURVE_FILE} and no {TRAJECTORY_FILE} with "
            "evaluation episodes (a train/ppo.py run folder has them; --trace writes "
            f"{TRAJECTORY_FILE} for a folder with a model and its eval.json)",
        )
    for p in paths:
        print(f"wrote {p}")
    return paths


if __name__ == "__main__":
    if __package__ in (None, ""):
        sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    main()
