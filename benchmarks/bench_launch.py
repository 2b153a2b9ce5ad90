"""Launch cost of Taichi kernel argument styles, and of the physics step's launch.

    PYTHONPATH=. python benchmarks/bench_launch.py [--repeats 2000] [--rounds 5]

Why boat_gym's kernels take packed float rows (:mod:`boat_gym.layout`) and
not Taichi structs or argpacks: this times, on the CPU arch, a kernel whose
body does almost nothing, called with

- ``ndarrays_8``: 8 plain ``ti.ndarray`` arguments;
- ``argpack_8``: the same 8 ndarrays in one ``ti.types.argpack``;
- ``flat_row_12``: 12 float parameters as one packed float ``ti.ndarray``
  (what boat_gym does), on top of one ndarray;
- ``struct_12``: the same 12 floats as a ``ti.types.struct`` argument;
- ``scalars_12``: the same 12 floats as 12 scalar arguments;

and the physics step of a one-boat world through ``Kernel.__call__`` and
through boat_gym's cached :class:`boat_gym.hull.launch.Launcher`. Prints
JSON: median microseconds per launch over ``rounds`` rounds of ``repeats``
calls, styles timed alternately in each round.
"""

import argparse
import json
import statistics
import sys
import time

import numpy as np


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument(
        "--repeats", type=int, default=2000, help="launches per style and round (default 2000)"
    )
    ap.add_argument("--rounds", type=int, default=5, help="alternating rounds (default 5)")
    args = ap.parse_args(argv)
    if args.repeats < 1 or args.rounds < 1:
        ap.error("--repeats and --rounds must be >= 1")

    from boat_gym import backend
    from boat_gym._taichi import ti  # Taichi without its banner on stdout

    backend.init("cpu")
    f32 = ti.f32
    nd = ti.types.ndarray(dtype=f32, ndim=1)
    arrs = [ti.ndarray(f32, (4,)) for _ in range(8)]
    pack_t = ti.types.argpack(**{f"a{i}": nd for i in range(8)})
    pack = pack_t(**{f"a{i}": a for i, a in enumerate(arrs)})
    struct_t = ti.types.struct(**{f"p{i}": f32 for i in range(12)})
    svals = struct_t(**{f"p{i}": float(i) for i in range(12)})
    row = ti.ndarray(f32, (12,))
    row.from_numpy(np.arange(12, dtype=np.float32))

    @ti.kernel
    def k_nd8(
        a0: nd, a1: nd, a2: nd, a3: nd, a4: nd, a5: nd, a6: nd, a7: nd
    ):  # fmt: skip
        a0[0] = a1[0] + a2[0] + a3[0] + a4[0] + a5[0] + a6[0] + a7[0]

    @ti.kernel
    def k_pack8(p: pack_t):
        p.a0[0] = p.a1[0] + p.a2[0] + p.a3[0] + p.a4[0] + p.a5[0] + p.a6[0] + p.a7[0]

    @ti.kernel
    def k_row(a: nd, r: nd):
        a[0] = r[0] + r[11]

    @ti.kernel
    def k_struct(a: nd, s: struct_t):
        a[0] = s.p0 + s.p11

    @ti.kernel
    def k_scalars(
        a: nd, p0: f32, p1: f32, p2: f32, p3: f32, p4: f32, p5: f32,
        p6: f32, p7: f32, p8: f32, p9: f32, p10: f32, p11: f32,
    ):  # fmt: skip
        a[0] = p0 + p11

    scal = [float(i) for i in range(12)]
    styles = {
        "ndarrays_8": lambda: k_nd8(*arrs),
        "argpack_8": lambda: k_pack8(pack),
        "flat_row_12": lambda: k_row(arrs[0], row),
        "struct_12": lambda: k_struct(arrs[0], svals),
        "scalars_12": lambda: k_scalars(arrs[0], *scal),
    }

    from boat_gym.hull import forces as F
    from boat_gym.hull.launch import Launcher
    from boat_gym.world import World

    world = World.build(1)
    w = world.water
    # World._run's arguments: one substep, forces only
    step_args = (
        world.state, world.bp, world._controls, world.cfg, world.verts, world.faces,
        w.ambient.maps, float(w.ambient.patch_size), w.ambient_index, w.wake.maps, w.wake.meta,
        world.win, world.winmeta, world.scratch, world.tribuf, world.sub, world.out, world.nsub,
        world._host, world._all, 1, 0, 0.0, 0, world.serial_physics,
    )  # fmt: skip
    launcher = Launcher(F.physics_step)
    styles["physics_step_kernel_call"] = lambda: F.physics_step(*step_args)
    styles["physics_step_launcher"] = lambda: launcher(*step_args)

    for fn in styles.values():  # compile
        fn()
    times: dict[str, list[float]] = {k: [] for k in styles}
    for _ in range(args.rounds):
        for name, fn in styles.items():
            ti.sync()
            t0 = time.perf_counter()
            for _ in range(args.repeats):
                fn()
            ti.sync()
            times[name].append((time.perf_counter() - t0) / args.repeats * 1e6)
    out = {
        "unit": "us per launch (median over rounds)",
        "repeats": args.repeats,
        "rounds": args.rounds,
        "taichi": ".".join(map(str, ti.__version__)),
        "launch_us": {k: round(statistics.median(v), 2) for k, v in times.items()},
        "layouts": {
            "physics constants": F.CFG.size,
            "per-boat parameters": F.BP.size,
            "per-boat outputs": F.OUT.size,
        },
    }
    json.dump(out, sys.stdout, indent=2)
    print()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
