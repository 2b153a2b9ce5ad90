"""Every benchmark in one run, beside MuJoCo HalfCheetah-v5 and CartPole timed in the same run; prints a table, writes JSON and plots.

    python benchmarks/run_all.py                 # the full suite (about 10 minutes on 2 cores)
    python benchmarks/run_all.py --sizes 1 16 64 256 1024   # vector-env N
    python benchmarks/run_all.py --quick         # about a minute
    python benchmarks/run_all.py --arch cuda     # the boat_gym side on a GPU
    python benchmarks/run_all.py --only env render

Sections (``--only`` picks some):

- ``reference``: ``HalfCheetah-v5`` (MuJoCo; skipped with a note without
  ``mujoco``) and ``CartPole-v1`` steps/s, random actions, no render;
- ``env``: the single env (``gymnasium.make("boat_gym/Waypoint-v0")``,
  default sea WMO 4, wake on) and the native vector env over N, boat-steps/s,
  in rounds alternating with HalfCheetah (``bench_speed.py``'s helpers);
- ``world``: ``World.step`` boat-steps/s over the physics-mesh triangle count
  (the motorboat authored at several resolutions) and over substeps, 64
  boats on the default sea, no wake;
- ``render``: ``Renderer`` frames/s at 96 x 96, 640 x 480 and the source
  thesis's 2560 x 1440, with the ambient sea (the default FFT ocean, advanced
  every frame, plus the wake) and without it (calm water, the wake only);
- ``ocean``: ``Ocean.advance`` ms beside two complex N x N inverse FFTs in
  ``numpy.fft`` over N;
- ``wake``: ``Wake.step`` ms over live particles (``bench_wake.filled_wake``);
- ``ppo``: PPO (Stable-Baselines3, the Waypoint task's SB3 vector env)
  training steps/s.

Output: a table on stdout, ``--out``/``run_all.json`` and
``run_all_*.png`` (default ``docs/img/results``). Timings on a shared machine
vary from run to run; every figure is a median.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

SECTIONS = ("reference", "env", "world", "render", "ocean", "wake", "ppo")
ENV_ID = "boat_gym/Waypoint-v0"


def _rate(fn, n: int) -> float:
    t = time.perf_counter()
    fn(n)
    return n / (time.perf_counter() - t)


def _median_ms(fn, reps: int, warmup: int = 2) -> float:
    for _ in range(warmup):
        fn()
    ts = []
    for _ in range(reps):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return 1e3 * statistics.median(ts)


# ------------------------------------------------------------------ reference + env
def _cartpole():
    import gymnasium as gym

    env = gym.make("CartPole-v1")
    env.reset(seed=0)
    env.action_space.seed(0)

    def run(n: int) -> None:
        for _ in range(n):
            _, _, term, trunc, _ = env.step(env.action_space.sample())
            if term or trunc:
                env.reset()

    run(100)
    return run


def bench_reference_and_env(quick: bool, sections, sizes=None) -> dict:
    import bench_speed as BS

    rounds = 2 if quick else 3
    sizes = sizes or ([1, 16, 64] if quick else [1, 16, 64, 256])
    cheetah, err = BS._cheetah()
    cart = _cartpole()
    do_env = "env" in sections
    single = BS._single() if do_env else None
    vectors = {n: BS._vector(n) for n in sizes} if do_env else {}
    rates = {"halfcheetah": [], "cartpole": [], "single": [], **{n: [] for n in vectors}}
    for _ in range(rounds):
        if cheetah is not None:
            rates["halfcheetah"].append(_rate(cheetah, 500 if quick else 2000))
        rates["cartpole"].append(_rate(cart, 2000 if quick else 10000))
        if single is not None:
            rates["single"].append(_rate(single[1], 50 if quick else 150))
        for n, (_, fn) in vectors.items():
            rates[n].append(n * _rate(fn, max(2, (300 if quick else 1500) // n)))
    med = {k: statistics.median(v) for k, v in rates.items() if v}
    out = {
        "reference": {
            "halfcheetah_v5_steps_per_s": med.get("halfcheetah"),
            "halfcheetah_note": err,
            "cartpole_v1_steps_per_s": med["cartpole"],
        }
    }
    if do_env:

        def ratio(k):
            if not rates["halfcheetah"]:
                return None
            return statistics.median(
                r / c for r, c in zip(rates[k], rates["halfcheetah"], strict=True)
            )

        out["env"] = {
            "env": ENV_ID + " (default sea WMO 4, wake on)",
            "single_steps_per_s": med["single"],
            "single_ratio_to_halfcheetah": ratio("single"),
            "vector": [
                {"num_envs": n, "boat_steps_per_s": med[n], "ratio_to_halfcheetah": ratio(n)}
                for n in vectors
            ],
        }
        single[0].close()
        for env, _ in vectors.values():
            env.close()
    return out


# ------------------------------------------------------------------ world
def bench_world(quick: bool) -> dict:
    from boat_gym import convergence as CV
    from boat_gym.config import PhysicsConfig, SeaConfig
    from boat_gym.hull.mesh import make_hull
    from boat_gym.simulator import SimConfig
    from boat_gym.world import World

    B = 16 if quick else 64
    reps = 10 if quick else 40

    def rate(hull, physics) -> float:
        sim = SimConfig(sea=SeaConfig(wake=False), physics=physics)
        w = World.build(B, sim, hull=hull)
        z, _ = w.equilibrium_height()
        w.set_state(np.arange(B), np.tile([0.0, 0.0, z], (B, 1)))
        w.set_controls(np.full(B, 0.7), np.full(B, 0.2))
        return B / (1e-3 * _median_ms(w.step, reps))

    render = make_hull("motorboat", physics_mesh="render")
    res = [(6, 1, 1), (10, 2, 2)] if quick else list(CV.MOTORBOAT_RESOLUTIONS)
    hulls = [CV.authored_hull(render, *r) for r in res]
    if not quick:
        hulls.append(CV.refine_hull(render, 1))
    tri = [
        {"triangles": h.num_triangles, "boat_steps_per_s": rate(h, PhysicsConfig())} for h in hulls
    ]
    base = make_hull("motorboat")
    subs = []
    for n in [2, 4] if quick else [2, 4, 8, 16]:
        subs.append(
            {
                "substeps": n,
                "boat_steps_per_s": rate(base, PhysicsConfig(dt=0.1 / n, substeps=n)),
            }
        )
    return {"boats": B, "control_dt": 0.1, "triangles": tri, "substeps": subs}


# ------------------------------------------------------------------ render
def bench_render(quick: bool) -> dict:
    from boat_gym.config import SeaConfig
    from boat_gym.render import Camera, Renderer
    from boat_gym.simulator import SimConfig
    from boat_gym.world import World

    sizes = [(96, 96), (640, 480)] + ([] if quick else [(2560, 1440)])
    reps = 3 if quick else 7
    worlds = {}
    for label, code in (("ambient", 4), ("calm", 0)):
        w = World.build(1, SimConfig(sea=SeaConfig(sea_state=code)))
        z, _ = w.equilibrium_height()
        w.set_state([0], (0.0, 0.0, z))
        for _ in range(20):
            w.set_controls(0.8, 0.1)
            w.step()
        worlds[label] = w
    rows = []
    for width, height in sizes:
        r = Renderer(width, height)
        clock = [float(worlds["ambient"].time[0])]

        def frame(label, r=r, clock=clock):
            w = worlds[label]
            if label == "ambient":  # the ocean advanced for the frame, as a live view does
                clock[0] += 0.1
                w.water.ambient.advance(np.array([clock[0]]))
            r.render(w.water, w.state_np, Camera())

        for label in worlds:  # compile, warm up
            frame(label)
        times = {label: [] for label in worlds}
        for _ in range(reps):  # alternately, so that both see the same load
            for label in worlds:
                t = time.perf_counter()
                frame(label)
                times[label].append(time.perf_counter() - t)
        for label, ts in times.items():
            ms = 1e3 * statistics.median(ts)
            rows.append({"sea": label, "width": width, "height": height, "ms": ms,
                         "fps": 1e3 / ms})  # fmt: skip
    return {
        "frames": rows,
        "note": "ambient: WMO 4 FFT ocean advanced every frame, and the wake; calm: the wake "
        "only; frames of the two timed alternately",
    }


# ------------------------------------------------------------------ ocean
def bench_ocean(quick: bool) -> dict:
    from boat_gym.water.ocean import Ocean

    sizes = [64, 128, 256] if quick else [64, 128, 256, 512]
    reps = 5 if quick else 20
    rows = []
    rng = np.random.default_rng(0)
    for n in sizes:
        sea = Ocean.from_sea_state(4, resolution=n, num_worlds=1, seed=[0])
        t = [0.0]

        def adv(sea=sea, t=t):
            t[0] += 0.1
            sea.advance(np.array([t[0]]))

        a = (rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))).astype(np.complex64)

        def fft(a=a):
            np.fft.ifft2(a)
            np.fft.ifft2(a)

        rows.append({"N": n, "ocean_advance_ms": _median_ms(adv, reps),
                     "numpy_fft_2x_ms": _median_ms(fft, reps)})  # fmt: skip
    return {"rows": rows}


# ------------------------------------------------------------------ wake
def bench_wake(quick: bool) -> dict:
    import bench_wake as BW

    from boat_gym.water.synthetic import empty_source

    counts = [1000, 10_000] if quick else [1000, 10_000, 30_000, 100_000]
    still = empty_source()
    rows = []
    rng = np.random.default_rng(0)
    for n in counts:
        wk = BW.filled_wake(n, "footprint", rng)
        clock = [0.0]

        def step(wk=wk, clock=clock):
            clock[0] += 0.1
            wk.step(clock[0], 0.1, still.state, still.sub, still.nsub)

        rows.append({"particles": n, "step_ms": _median_ms(step, 3 if quick else 10)})
    return {"rows": rows, "map": "512^2 over 100 m, footprint filter"}


# ------------------------------------------------------------------ ppo
def bench_ppo(quick: bool) -> dict:
    try:
        from stable_baselines3 import PPO
    except ImportError as exc:
        return {"note": f"skipped: {exc}"}
    import torch

    from boat_gym.envs.sb3 import make_sb3_vec_env

    torch.set_num_threads(1)
    n_envs = 8 if quick else 16
    steps = 1024 if quick else 8192
    env = make_sb3_vec_env(ENV_ID, n_envs, seed=0)
    model = PPO("MlpPolicy", env, n_steps=128, batch_size=256, n_epochs=2 if quick else 10,
                verbose=0, seed=0, device="cpu")  # fmt: skip
    model.learn(n_envs * 128)  # warm-up (compile, allocate)
    t = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    rate = steps / (time.perf_counter() - t)
    env.close()
    return {"num_envs": n_envs, "timesteps": steps, "n_epochs": 2 if quick else 10,
            "steps_per_s": rate}  # fmt: skip


# ------------------------------------------------------------------ output
def table(res: dict) -> str:
    lines = ["| benchmark | setting | figure |", "|---|---|---|"]

    def add(a, b, c):
        lines.append(f"| {a} | {b} | {c} |")

    ref = res.get("reference", {})
    if ref:
        hc = ref["halfcheetah_v5_steps_per_s"]
        add("HalfCheetah-v5", "MuJoCo, random actions", f"{hc:,.0f} steps/s" if hc else
            f"skipped ({ref['halfcheetah_note']})")  # fmt: skip
        add("CartPole-v1", "random actions", f"{ref['cartpole_v1_steps_per_s']:,.0f} steps/s")
    if "env" in res:
        e = res["env"]
        add("env", "single Waypoint-v0", f"{e['single_steps_per_s']:,.0f} steps/s")
        for v in e["vector"]:
            r = v["ratio_to_halfcheetah"]
            add("env", f"vector N = {v['num_envs']}", f"{v['boat_steps_per_s']:,.0f} boat-steps/s"
                + (f" ({r:.2f} x HalfCheetah)" if r else ""))  # fmt: skip
    if "world" in res:
        for r in res["world"]["triangles"]:
            add("World.step", f"{r['triangles']} triangles, B = {res['world']['boats']}",
                f"{r['boat_steps_per_s']:,.0f} boat-steps/s")  # fmt: skip
        for r in res["world"]["substeps"]:
            add("World.step", f"{r['substeps']} substeps, B = {res['world']['boats']}",
                f"{r['boat_steps_per_s']:,.0f} boat-steps/s")  # fmt: skip
    if "render" in res:
        for r in res["render"]["frames"]:
            add("render", f"{r['width']} x {r['height']}, {r['sea']}", f"{r['fps']:.1f} frames/s")
    if "ocean" in res:
        for r in res["ocean"]["rows"]:
            add("ocean", f"N = {r['N']}", f"{r['ocean_advance_ms']:.2f} ms "
                f"(numpy.fft 2 x ifft2: {r['numpy_fft_2x_ms']:.2f} ms)")  # fmt: skip
    if "wake" in res:
        for r in res["wake"]["rows"]:
            add("wake", f"{r['particles']:,} particles", f"{r['step_ms']:.2f} ms per step")
    if "ppo" in res and "steps_per_s" in res["ppo"]:
        p = res["ppo"]
        add("PPO", f"SB3, {p['num_envs']} envs", f"{p['steps_per_s']:,.0f} steps/s")
    return "\n".join(lines)


def plots(res: dict, out: Path) -> list:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing (pip install boat_gym[docs]): no plots", file=sys.stderr)
        return []
    paths = []
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    ref = res.get("reference", {})
    if "env" in res:
        ax = axes[0]
        v = res["env"]["vector"]
        ax.plot([x["num_envs"] for x in v], [x["boat_steps_per_s"] for x in v], "o-",
                label="boat_gym vector env")  # fmt: skip
        ax.plot([1], [res["env"]["single_steps_per_s"]], "s", label="boat_gym single env")
        if ref.get("halfcheetah_v5_steps_per_s"):
            ax.axhline(ref["halfcheetah_v5_steps_per_s"], color="C3", ls="--",
                       label="HalfCheetah-v5 (1 env)")  # fmt: skip
        ax.axhline(ref["cartpole_v1_steps_per_s"], color="k", ls=":", label="CartPole-v1 (1 env)")
        ax.set(xscale="log", yscale="log", xlabel="N envs", ylabel="(boat-)steps/s",
               title="Environment throughput")  # fmt: skip
        ax.legend(fontsize=8)
    if "world" in res:
        ax = axes[1]
        t = res["world"]["triangles"]
        ax.plot([x["triangles"] for x in t], [x["boat_steps_per_s"] for x in t], "o-",
                label="over triangles (4 substeps)")  # fmt: skip
        ax.set(xscale="log", yscale="log", xlabel="physics-mesh triangles",
               ylabel="boat-steps/s", title=f"World.step, B = {res['world']['boats']}")  # fmt: skip
        ax2 = ax.twiny()
        s = res["world"]["substeps"]
        ax2.plot([x["substeps"] for x in s], [x["boat_steps_per_s"] for x in s], "s--", color="C1",
                 label="over substeps (184 triangles)")  # fmt: skip
        ax2.set_xscale("log")
        ax2.set_xticks([x["substeps"] for x in s])
        ax2.set_xticklabels([str(x["substeps"]) for x in s])
        ax2.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax2.set_xlabel("substeps per 0.1 s step", color="C1")
        ax.legend(fontsize=8, loc="lower left")
        ax2.legend(fontsize=8, loc="upper right")
    if "render" in res:
        ax = axes[2]
        fr = res["render"]["frames"]
        for sea in ("ambient", "calm"):
            rows = [r for r in fr if r["sea"] == sea]
            ax.plot([r["width"] * r["height"] for r in rows], [r["fps"] for r in rows], "o-",
                    label="with ambient sea" if sea == "ambient" else "calm water")  # fmt: skip
        ax.set(xscale="log", yscale="log", xlabel="pixels per frame", ylabel="frames/s",
               title="Renderer (96^2, 640x480, 2560x1440)")  # fmt: skip
        ax.legend(fontsize=8)
    for a in axes:
        a.grid(alpha=0.3, which="both")
    fig.suptitle(f"boat_gym benchmarks ({res['machine']['arch']})")
    fig.tight_layout()
    p = out / "run_all_speed.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    paths.append(p)
    if "ocean" in res or "wake" in res:
        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        if "ocean" in res:
            o = res["ocean"]["rows"]
            axes[0].plot([r["N"] for r in o], [r["ocean_advance_ms"] for r in o], "o-",
                         label="Ocean.advance")  # fmt: skip
            axes[0].plot([r["N"] for r in o], [r["numpy_fft_2x_ms"] for r in o], "s--",
                         label="numpy.fft: 2 complex ifft2")  # fmt: skip
            axes[0].set(xscale="log", yscale="log", xlabel="ocean grid N", ylabel="ms",
                        title="Ocean update")  # fmt: skip
            axes[0].legend(fontsize=8)
        if "wake" in res:
            wr = res["wake"]["rows"]
            axes[1].plot([r["particles"] for r in wr], [r["step_ms"] for r in wr], "o-")
            axes[1].set(xscale="log", yscale="log", xlabel="live wave particles",
                        ylabel="Wake.step ms", title="Wake step (512^2 map)")  # fmt: skip
        for a in axes:
            a.grid(alpha=0.3, which="both")
        fig.tight_layout()
        p = out / "run_all_water.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        paths.append(p)
    return [str(p) for p in paths]


def run(args) -> dict:
    from boat_gym import backend

    info = backend.init(arch=args.arch)
    import boat_gym  # noqa: F401  (registers the envs)

    sections = args.only or SECTIONS
    res = {
        "benchmark": "run_all",
        "quick": bool(args.quick),
        "machine": {
            "arch": info.resolved,
            "precision": info.precision,
            "cpu_count": os.cpu_count(),
            "processor": platform.processor() or platform.machine(),
            "python": platform.python_version(),
            "load_average_1min_at_start": round(os.getloadavg()[0], 2),
        },
        "command": "python benchmarks/run_all.py"
        + (" --quick" if args.quick else "")
        + (f" --arch {args.arch}" if args.arch != "cpu" else ""),
        "wall_time_s": {},
    }
    steps = [
        ("reference", lambda: bench_reference_and_env(args.quick, sections, args.sizes)),
        ("world", lambda: {"world": bench_world(args.quick)}),
        ("render", lambda: {"render": bench_render(args.quick)}),
        ("ocean", lambda: {"ocean": bench_ocean(args.quick)}),
        ("wake", lambda: {"wake": bench_wake(args.quick)}),
        ("ppo", lambda: {"ppo": bench_ppo(args.quick)}),
    ]
    for name, fn in steps:
        if name == "reference" and not ({"reference", "env"} & set(sections)):
            continue
        if name != "reference" and name not in sections:
            continue
        t = time.perf_counter()
        print(f"run_all: {name} ...", file=sys.stderr, flush=True)
        res.update(fn())
        res["wall_time_s"][name] = round(time.perf_counter() - t, 1)
    res["machine"]["load_average_1min_at_end"] = round(os.getloadavg()[0], 2)
    return res


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="about a minute")
    from _common import COUNT

    from boat_gym.backend import _ARCHES  # what backend.init accepts

    ap.add_argument("--arch", default="cpu", type=str.lower, choices=_ARCHES,
                    help="Taichi arch of the boat_gym side")  # fmt: skip
    ap.add_argument("--only", nargs="+", choices=SECTIONS, default=None)
    ap.add_argument(
        "--sizes",
        type=COUNT,
        nargs="+",
        default=None,
        help="vector-env N (default 1 16 64 256; --quick 1 16 64)",
    )
    ap.add_argument(
        "--out",
        default=None,
        help="folder of run_all.json and its PNGs (default: docs/img/results; with --quick "
        "runs/results_quick, never over the full run's shipped results)",
    )
    ap.add_argument(
        "--merge",
        action="store_true",
        help="with --only: replace just those sections of an existing run_all.json",
    )
    args = ap.parse_args(argv)
    import boat_gym._taichi  # noqa: F401  (banner to stderr)

    if args.out is None:
        args.out = str(HERE.parent / ("runs/results_quick" if args.quick else "docs/img/results"))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with contextlib.redirect_stdout(sys.stderr):
        res = run(args)
        old = out / "run_all.json"
        if args.merge and args.only and old.exists():
            prev = json.loads(old.read_text(encoding="utf-8"))
            keep = {k: v for k, v in prev.items() if k in SECTIONS}
            new = {k: v for k, v in res.items() if k in SECTIONS}
            merged_times = {**prev.get("wall_time_s", {}), **res["wall_time_s"]}
            res = {**prev, **keep, **new, "wall_time_s": merged_times}
            res.setdefault("merged", []).append(
                {"sections": list(args.only), "command": " ".join(sys.argv)}
            )
        res["figures"] = [os.path.basename(p) for p in plots(res, out)]
    with open(out / "run_all.json", "w", encoding="utf-8") as f:
        json.dump(res, f, indent=1)
    print(table(res))
    written = [out / "run_all.json", *(out / n for n in res.get("figures", []))]
    print("wrote " + ", ".join(str(p) for p in written), file=sys.stderr)
    return res


if __name__ == "__main__":
    main()
