"""Wave-particle wake benchmark: prints JSON (medians over several runs, ms).

    python benchmarks/bench_wake.py [--runs 15] [--quick]

Figures:
- ``step_ms``: one Wake.step (split scan + commit + map) with 10k / 100k live
  particles spread over the 512^2 / 100 m map, per filter;
- ``generator_ms``: the extra cost of emitting from a hull (box, 140 rows);
- ``map_ms``: the map rebuild alone, per filter, and the exact filter's
  error against the footprint map (= the analytic sum at texel centres);
- ``split_due``: finding the particles due, full scan vs. a step-indexed
  schedule (bucket per step, as in the thesis) at 100k live particles;
- ``rl``: 64 worlds x 1 boat with ``WakeConfig.rl()`` after a warm-up run of
  boxes moving at 5 m/s; ``rl_hull_window``: the same with the per-step maps
  cut to a 9 m hull window, as the envs do;
- ``phases``: per control step at N = 1, 16, 64, 256 worlds of one boat each
  (``WakeConfig.rl(hull_window=9.0)``, as the envs use, after 100 warm-up
  steps of boxes at 5 m/s): ``emission_split_ms`` (``Wake.step(...,
  maps=False)``: split / cull, generation, commit), ``maps_ms``
  (``Wake.rebuild_maps``) and ``step_ms`` (``Wake.step``: both in one launch),
  medians, with the per-boat figures and the live particles per world.
"""

import argparse
import json
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from boat_gym import backend  # noqa: E402
from boat_gym._taichi import ti  # noqa: E402  (banner to stderr)
from boat_gym.water.synthetic import (  # noqa: E402
    Source,
    boat_state,
    box_rows,
    empty_source,
    nd,
)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import COUNT  # noqa: E402  (benchmarks/ is the script's folder)


def median_ms(fn, runs):
    fn()
    ti.sync()
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        ti.sync()
        out.append((time.perf_counter() - t0) * 1e3)
    return float(np.median(out))


#: an 8 x 3 m box at 0.6 m draft moving at 5 m/s, 140 submerged patches
_BOX = box_rows(0.0, 0.0, 8.0, 3.0, 0.6, (5.0, 0.0, 0.0), nx=16, ny=6)


def filled_wake(n, filt, rng, cap=100_000):
    from boat_gym.water.wake import Wake, WakeConfig

    wk = Wake(1, config=WakeConfig(capacity=cap, filter=filt))
    xy = rng.uniform(-48, 48, size=(n, 2))
    th = rng.uniform(0, 2 * math.pi, n)
    rows = np.zeros((n, 8))
    rows[:, 0:2] = xy - np.stack([np.cos(th), np.sin(th)], 1)
    rows[:, 2] = np.cos(th)
    rows[:, 3] = np.sin(th)
    rows[:, 4] = 1.0
    rows[:, 5] = 0.0
    rows[:, 6] = rng.uniform(-0.05, 0.05, n)
    rows[:, 7] = 1e-3  # never splits within the benchmark
    wk.add_particles(0, rows)
    return wk


# -- the thesis's step-indexed split schedule, for comparison with the scan ----


@ti.kernel
def _schedule_push(
    bucket: ti.types.ndarray(dtype=ti.i32, ndim=2),
    count: ti.types.ndarray(dtype=ti.i32, ndim=1),
    tsplit: ti.types.ndarray(ndim=1),
    first: ti.i32,
    n: ti.i32,
    step: ti.i32,
    dt: float,
):
    """Insert slots first..first+n (new particles) into the bucket of their
    split step (a ring of K buckets; farther ones wait in the last)."""
    k = bucket.shape[0]
    for q in range(n):
        s = first + q
        ahead = ti.min(ti.max(ti.cast(ti.ceil(tsplit[s] / dt), ti.i32) - step, 1), k - 1)
        bk = (step + ahead) % k
        j = ti.atomic_add(count[bk], 1)
        if j < bucket.shape[1]:
            bucket[bk, j] = s


@ti.kernel
def _schedule_pop(
    bucket: ti.types.ndarray(dtype=ti.i32, ndim=2),
    count: ti.types.ndarray(dtype=ti.i32, ndim=1),
    tsplit: ti.types.ndarray(ndim=1),
    out: ti.types.ndarray(dtype=ti.i32, ndim=1),
    step: ti.i32,
    t: float,
):
    bk = step % bucket.shape[0]
    for j in range(ti.min(count[bk], bucket.shape[1])):
        s = bucket[bk, j]
        if tsplit[s] <= t:  # still valid (not overwritten)
            ti.atomic_add(out[0], 1)
    count[bk] = 0


@ti.kernel
def _scan_due(tev: ti.types.ndarray(ndim=2), out: ti.types.ndarray(dtype=ti.i32, ndim=1), t: float):
    """Pass 1 of the split scan: count the due slots per chunk of 2048."""
    nch = (tev.shape[1] + 2047) // 2048
    for w, ch in ti.ndrange(tev.shape[0], nch):
        cnt = 0
        for s in range(ch * 2048, ti.min(tev.shape[1], (ch + 1) * 2048)):
            if tev[w, s] <= t:
                cnt += 1
        out[ch % out.shape[0]] = cnt


def bench_split_due(runs, n=100_000, new_per_step=1000):
    rng = np.random.default_rng(1)
    ts = rng.uniform(0.1, 60.0, n)
    tev = nd(ts[None, :])
    tsp = nd(ts)
    k, width = 256, 8192
    bucket = ti.ndarray(ti.i32, (k, width))
    count = ti.ndarray(ti.i32, (k,))
    count.fill(0)
    out = ti.ndarray(ti.i32, (64,))
    dt = 0.1
    state = {"step": 0}

    def schedule_step():
        st = state["step"]
        first = (st * new_per_step) % (n - new_per_step)
        _schedule_push(bucket, count, tsp, first, new_per_step, st, dt)
        _schedule_pop(bucket, count, tsp, out, st, st * dt)
        state["step"] = st + 1

    def scan_step():
        _scan_due(tev, out, 0.05)  # nothing due: the scan's fixed cost

    return {
        "scan_ms": median_ms(scan_step, runs),
        "schedule_ms": median_ms(schedule_step, runs),
        "live": n,
        "schedule_new_per_step": new_per_step,
    }


#: runs per median: the default, and --quick's default
RUNS, QUICK_RUNS = 15, 5


def parse_args(argv=None) -> argparse.Namespace:
    """The command line; ``--runs`` filled in (``--quick``'s default where not given)."""
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--runs", type=COUNT, default=None,
                    help=f"runs per median (default {RUNS}; --quick {QUICK_RUNS})")  # fmt: skip
    ap.add_argument(
        "--quick",
        action="store_true",
        help=f"fewer runs by default ({QUICK_RUNS}; an explicit --runs is kept), no 100k exact "
        "map, 40 warm-up steps instead of 100 in rl, no 256-world phase",
    )
    args = ap.parse_args(argv)
    if args.runs is None:
        args.runs = QUICK_RUNS if args.quick else RUNS
    return args


def main(argv=None):
    args = parse_args(argv)
    runs = args.runs
    info = backend.init()
    from boat_gym.water.wake import Wake, WakeConfig

    rng = np.random.default_rng(0)
    res = {
        "backend": info.resolved,
        "precision": info.precision,
        "cpu_threads": os.cpu_count(),
        "step_ms": {},
        "map_ms": {},
    }
    still = empty_source()
    hull = Source([_BOX], boat_state())
    for n in (10_000, 100_000):
        for filt in ("footprint", "exact"):
            if args.quick and filt == "exact" and n == 100_000:
                continue
            wk = filled_wake(n, filt, rng)
            clock = {"t": 0.0}

            def step(wk=wk, src=still, clock=clock):
                clock["t"] += 0.1
                wk.step(clock["t"], 0.1, src.state, src.sub, src.nsub)

            res["step_ms"][f"{filt}_{n // 1000}k"] = median_ms(step, runs)
            res["map_ms"][f"{filt}_{n // 1000}k"] = median_ms(
                lambda wk=wk: wk.rebuild_maps(still.state), runs
            )
    # exact filter vs footprint (analytic) on the same particles
    err = {}
    for n in (10_000,):
        wf = filled_wake(n, "footprint", np.random.default_rng(5))
        we = filled_wake(n, "exact", np.random.default_rng(5))
        wf.rebuild_maps(still.state)
        we.rebuild_maps(still.state)
        mf = wf.map_numpy()[0][0, ..., :3]
        me = we.map_numpy()[0][0, ..., :3]
        d = me - mf
        err = {
            "particles": n,
            "max_abs_m": float(np.abs(d).max()),
            "rms_m": float(np.sqrt((d**2).mean())),
            "rms_over_rms_signal": float(np.sqrt((d**2).mean() / (mf**2).mean())),
            "max_over_max_amplitude": float(np.abs(d).max() / 0.05),
        }
    res["exact_vs_footprint_error"] = err
    res["split_due"] = bench_split_due(runs)
    # generator alone: a tiny map and an empty ring, with / without a hull
    gcfg = WakeConfig(capacity=4096, map_resolution=8, map_size=8.0, radius=0.5)
    gen = {}
    for key, src in (("still", still), ("hull", hull)):
        wk = Wake(1, config=gcfg)
        clock = {"t": 0.0}

        def gstep(wk=wk, src=src, clock=clock):
            clock["t"] += 0.1
            wk.step(clock["t"], 0.1, src.state, src.sub, src.nsub)

        gen[key] = median_ms(gstep, runs)
    res["generator_ms"] = {
        "step_with_hull_tiny_map": gen["hull"],
        "step_without_hull_tiny_map": gen["still"],
        "generator": gen["hull"] - gen["still"],
        "hull_rows": int(hull.n[0]),
        "silhouette": gcfg.silhouette_resolution,
    }
    # RL setting: 64 worlds, one boat each, boxes at 5 m/s; the whole map every
    # step, and (as the envs do) only a 9 m hull window of it
    nw = 64
    for key, window in (("rl", None), ("rl_hull_window", 9.0)):
        cfg = WakeConfig.rl(hull_window=window)
        wk = Wake(nw, config=cfg)
        src = Source([_BOX] * nw, boat_state(n=nw))
        t = 0.0
        for _ in range(100 if not args.quick else 40):
            t += 0.1
            src.move((0.5, 0.0))
            wk.step(t, 0.1, src.state, src.sub, src.nsub)
        clock = {"t": t}

        def rl_step(wk=wk, src=src, clock=clock):
            clock["t"] += 0.1
            wk.step(clock["t"], 0.1, src.state, src.sub, src.nsub)

        res[key] = {
            "worlds": nw,
            "config": {
                "capacity": cfg.capacity,
                "map": f"{cfg.map_resolution}^2 over {cfg.map_size} m",
                "step_map": f"{cfg.step_resolution}^2",
                "silhouette": cfg.silhouette_resolution,
                "damping_time_s": cfg.damping_time,
                "min_amplitude_m": cfg.min_amplitude,
            },
            "live_per_world_mean": float(wk.num_particles.mean()),
            "step_ms": median_ms(rl_step, runs),
            "map_ms": median_ms(lambda wk=wk, src=src: wk.rebuild_maps(src.state), runs),
        }
    res["phases"] = bench_phases(runs, sizes=(1, 16, 64) if args.quick else (1, 16, 64, 256))
    print(json.dumps(res, indent=2))


def bench_phases(runs, sizes=(1, 16, 64, 256), warmup=100):
    """Per-phase medians of one control step (ms) at N one-boat worlds."""
    from boat_gym.water.wake import Wake, WakeConfig

    out = {}
    for nw in sizes:
        cfg = WakeConfig.rl(hull_window=9.0)
        wk = Wake(nw, config=cfg)
        src = Source([_BOX] * nw, boat_state(n=nw))
        clock = {"t": 0.0}

        def advance(maps=True, wk=wk, src=src, clock=clock):
            clock["t"] += 0.1
            wk.step(clock["t"], 0.1, src.state, src.sub, src.nsub, maps=maps)

        for _ in range(warmup):
            src.move((0.5, 0.0))
            advance()
        ti.sync()
        reps = max(5, runs if nw <= 64 else runs // 2)
        emit, maps, fused = [], [], []
        for _ in range(reps):
            src.move((0.5, 0.0))
            ti.sync()
            t0 = time.perf_counter()
            advance(maps=False)
            ti.sync()
            t1 = time.perf_counter()
            wk.rebuild_maps(src.state)
            ti.sync()
            t2 = time.perf_counter()
            emit.append((t1 - t0) * 1e3)
            maps.append((t2 - t1) * 1e3)
            src.move((0.5, 0.0))
            ti.sync()
            t2 = time.perf_counter()
            advance()
            ti.sync()
            fused.append((time.perf_counter() - t2) * 1e3)
        e, m, f = (float(np.median(v)) for v in (emit, maps, fused))
        out[f"N{nw}"] = {
            "worlds": nw,
            "live_per_world_mean": float(wk.num_particles.mean()),
            "emission_split_ms": e,
            "maps_ms": m,
            "step_ms": f,
            "step_per_boat_ms": f / nw,
            "serial_step": bool(wk._serial_step),
            "serial_maps": bool(wk._buffers["serial"]),
        }
    return out


if __name__ == "__main__":
    main()
