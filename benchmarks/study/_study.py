"""Shared pieces of the parameter-study scripts: the command line, the
output files (a JSON of the figures and the PNGs under ``--out``), worlds in
regular waves, and the attitude of a boat.

Every study script has ``run(quick) -> dict`` (the figures), ``plot(data,
out) -> [png paths]`` and ``main(argv)``; ``--quick`` runs a tiny version
(the test suite's), ``--out`` the folder (default ``docs/img/results``).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from boat_gym.convergence import regular_wave  # noqa: F401  (the studies call C.regular_wave)

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_OUT = ROOT / "docs" / "img" / "results"
#: where a --quick run goes without --out (never over the full run's shipped results)
QUICK_OUT = ROOT / "runs" / "results_quick"


def _arches() -> tuple[str, ...]:
    from boat_gym import backend

    return backend._ARCHES  # what backend.init accepts


def parser(doc: str) -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=doc.strip().splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a tiny version (seconds)")
    ap.add_argument(
        "--out",
        default=None,
        help=f"folder of the PNG and JSON files (default: {DEFAULT_OUT.relative_to(ROOT)}; "
        f"with --quick {QUICK_OUT.relative_to(ROOT)})",
    )
    ap.add_argument("--arch", default="cpu", type=str.lower, choices=_arches(),
                    help="Taichi arch")  # fmt: skip
    return ap


def check_out(ap: argparse.ArgumentParser, out) -> None:
    """A usage error unless ``out`` is a folder or can be made one."""
    path = Path(out)
    blocked = next((p for p in (path, *path.parents) if p.exists() and not p.is_dir()), None)
    if blocked is not None:
        ap.error(f"--out: {blocked} exists and is not a folder")


def _clean(obj):
    """JSON-safe copy: numpy scalars and arrays to Python, non-finite floats kept as null."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    return obj


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def main(name: str, doc: str, run, plot, argv=None, ap=None) -> dict:
    """Parse the command line (with ``ap``, the study's own parser made by
    :func:`parser`, where it has more options), run the study, write
    ``<out>/<name>.json`` and its PNGs."""
    ap = ap or parser(doc)
    args = ap.parse_args(argv)
    out = Path(args.out or (QUICK_OUT if args.quick else DEFAULT_OUT))
    check_out(ap, out)
    from boat_gym import backend

    info = backend.init(arch=args.arch)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    data = run(args.quick)
    data = {
        "study": name,
        "quick": bool(args.quick),
        "arch": info.resolved,
        "precision": info.precision,
        "wall_time_s": round(time.perf_counter() - t0, 2),
        "command": f"python benchmarks/study/{name}.py" + (" --quick" if args.quick else ""),
        **data,
    }
    data["figures"] = [os.path.basename(p) for p in plot(data, out)]
    with open(out / f"{name}.json", "w", encoding="utf-8") as f:
        json.dump(_clean(data), f, indent=1)
    print(json.dumps({k: v for k, v in _clean(data).items() if not isinstance(v, (list, dict))}))
    written = [out / f"{name}.json", *(out / n for n in data["figures"])]
    print("wrote " + ", ".join(str(p) for p in written), file=sys.stderr)
    return data


# ------------------------------------------------------------------ worlds


def wave_world(hull, physics, ambient=None, num_boats: int = 1):
    """A World of ``hull`` (a Hull) in ``ambient`` (None: calm), its boats at
    their calm-water equilibrium height over the local surface, level."""
    from boat_gym.water.water import Water
    from boat_gym.world import World

    water = Water(num_boats, ambient=ambient) if ambient is not None else None
    w = World(num_boats, hull, physics, water=water)
    z_eq, _ = w.equilibrium_height()
    h = w.surface_height([[0.0, 0.0]])[:, 0] if ambient is not None else np.zeros(num_boats)
    pos = np.zeros((num_boats, 3))
    pos[:, 2] = z_eq + h
    w.set_state(np.arange(num_boats), pos)
    return w


def euler(w) -> np.ndarray:
    """``(B, 3)`` roll, pitch, yaw (rad) of every boat."""
    from boat_gym.envs.geometry import euler_from_quat

    return euler_from_quat(w.orientation())


def harmonic_amplitude(x: np.ndarray, t: np.ndarray, omega: float) -> float:
    """Amplitude of the component of ``x(t)`` at angular frequency ``omega``
    (least squares on 1, cos, sin)."""
    A = np.stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)], 1)
    c, *_ = np.linalg.lstsq(A, np.asarray(x, dtype=np.float64), rcond=None)
    return float(math.hypot(c[1], c[2]))


def timed_steps(w, steps: int) -> float:
    """Median wall time of ``World.step`` over ``steps`` steps, ms."""
    ts = []
    for _ in range(steps):
        t = time.perf_counter()
        w.step()
        ts.append(time.perf_counter() - t)
    return 1e3 * float(np.median(ts))
