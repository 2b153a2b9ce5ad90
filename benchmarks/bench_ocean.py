"""Benchmark of the FFT ocean's update: prints JSON.

For N = 64, 128, 256, 512 and each FFT backend: median ms of one
``Ocean.advance`` (evolution, h, dh/dt, two displacements, the hand-off into
``maps``; with and without the normal map), next to the same transforms alone
(two complex N x N inverse FFTs per world) in numpy.fft, scipy.fft and the
Taichi Stockham kernel, measured in the same process. Ratios are against
numpy.fft alone; the target's ratio (``ratio_default_update_to_numpy_fft``)
times the default update and numpy.fft alternately, so both see the same load. The host backends' update is also split into its parts (evolve = host
phasors + evolution kernel; hand-off = the kernel copying the FFT output
into ``maps``, 0 where scipy transforms the CPU's host maps in place; normals
kernel).

Usage::

    python benchmarks/bench_ocean.py [--sizes 64 128 256 512] [--worlds 1]
        [--reps 30] [--arch cpu]

Timings on a shared 2-core VM vary from run to run; medians over ``--reps``
repetitions (after warm-up) are reported, each repetition timing one call.
numpy.fft allocates temporaries on every call; where glibc returns those
pages to the OS, every call page-faults them back (several ms at 256^2 on a
VM). ``--mallopt`` raises glibc's mmap / trim thresholds first (as
``MALLOC_MMAP_THRESHOLD_`` / ``MALLOC_TRIM_THRESHOLD_`` would) to show the
numbers without that cost.
"""

import argparse
import ctypes
import json
import os
import platform
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import COUNT, power_of_two  # noqa: E402  (benchmarks/ is the script's folder)


def _median_ms(fn, reps: int, warmup: int = 3) -> float:
    for _ in range(warmup):
        fn()
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return round(float(np.median(ts)) * 1e3, 4)


def _paired_ms(fa, fb, reps: int, warmup: int = 3) -> tuple[float, float]:
    """Median ms of ``fa`` and of ``fb``, timed alternately (a, b, a, b, ...) so
    that both see the same machine load."""
    for _ in range(warmup):
        fa()
        fb()
    ta, tb = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        fa()
        t1 = time.perf_counter()
        fb()
        tb.append(time.perf_counter() - t1)
        ta.append(t1 - t0)
    return round(float(np.median(ta)) * 1e3, 4), round(float(np.median(tb)) * 1e3, 4)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=power_of_two(16, 1024), nargs="+", default=[64, 128, 256, 512])
    ap.add_argument("--worlds", type=COUNT, default=1)
    ap.add_argument("--reps", type=COUNT, default=30)
    ap.add_argument("--arch", default=None)
    ap.add_argument("--mallopt", action="store_true")
    args = ap.parse_args()
    if args.mallopt:
        libc = ctypes.CDLL("libc.so.6")
        libc.mallopt(-3, 1 << 28)  # M_MMAP_THRESHOLD
        libc.mallopt(-1, 1 << 29)  # M_TRIM_THRESHOLD

    from boat_gym import backend
    from boat_gym._taichi import ti  # banner to stderr

    info = backend.init(arch=args.arch)
    from boat_gym.water import fft as tfft
    from boat_gym.water import ocean as oc
    from boat_gym.water import ocean_fft
    from boat_gym.water import ocean_kernels as ok

    try:
        import scipy.fft as sfft
    except ImportError:  # pragma: no cover
        sfft = None
    backends = ["numpy", "taichi"] + (["scipy"] if sfft is not None else [])
    real = backend.real_np()
    cplx = np.complex64 if real == np.float32 else np.complex128
    w = args.worlds
    out = {
        "what": "ms per Ocean.advance (median), and the same transforms alone",
        "arch": info.resolved,
        "precision": info.precision,
        "cpu": platform.processor() or platform.machine(),
        "worlds": w,
        "reps": args.reps,
        "mallopt": args.mallopt,
        "default_backend": ocean_fft.resolve_backend("auto"),
        "sizes": {},
    }
    for n in args.sizes:
        reps = args.reps if n < 512 else max(5, args.reps // 2)
        rng = np.random.default_rng(0)
        spec = (rng.standard_normal((w, 2, n, n)) + 1j * rng.standard_normal((w, 2, n, n))).astype(
            cplx
        )
        res = np.empty_like(spec)
        row = {}
        row["numpy_fft_alone_ms"] = _median_ms(
            lambda spec=spec, res=res: np.fft.ifft2(spec, norm="forward", out=res), reps
        )
        if sfft is not None:
            row["scipy_fft_alone_ms"] = _median_ms(
                lambda spec=spec: sfft.ifft2(spec, norm="forward"), reps
            )
        lg = n.bit_length() - 1
        a = ti.ndarray(backend.real(), (w * n * n * 4,))
        b = ti.ndarray(backend.real(), (w * n * n * 4,))
        tw = ti.ndarray(backend.real(), (2 * n,))
        tw.from_numpy(tfft.twiddle_table(n, real).reshape(-1))
        row["taichi_fft_alone_ms"] = _median_ms(
            lambda a=a, b=b, tw=tw, lg=lg: (tfft.fft2_kernel(a, b, tw, lg, 2, 1), ti.sync()), reps
        )
        for be in backends:
            for normals in (False, True):
                sea = oc.Ocean(
                    resolution=n,
                    patch_size=200.0,
                    wind_speed=8.0,
                    num_worlds=w,
                    seed=1,
                    fft_backend=be,
                    normals=normals,
                )
                t = [0.0]

                def step(sea=sea, t=t):
                    t[0] += 0.1
                    sea.advance(t[0])
                    ti.sync()

                key = f"update_{be}{'_normals' if normals else ''}_ms"
                row[key] = _median_ms(step, reps)
                if be != "taichi" and not normals:
                    tr = sea._transform
                    resf = tr.res_c.view(real).reshape(-1)
                    ev_args = (2 * np.pi / sea.patch_size, sea.gravity, sea.choppiness, sea._lg)
                    row[f"{be}_evolve_ms"] = _median_ms(
                        lambda sea=sea, tr=tr, ev_args=ev_args: (
                            tr.evolve(sea._h0, sea._times, ev_args),
                            ti.sync(),
                        ),
                        reps,
                    )
                    if tr.in_place:
                        # the FFT transforms the maps in place: nothing to hand off
                        row[f"{be}_handoff_kernel_ms"] = 0.0
                    else:
                        row[f"{be}_handoff_kernel_ms"] = _median_ms(
                            lambda sea=sea, tr=tr, resf=resf: (
                                ok.unpack(resf, sea.maps, sea._lg, tr.planar, tr.serial),
                                ti.sync(),
                            ),
                            reps,
                        )
                if normals and be == backends[0]:
                    row["normals_kernel_ms"] = _median_ms(
                        lambda sea=sea: (
                            ok.normals_kernel(sea.maps, sea.grid_spacing, sea.normal_maps, sea._lg),
                            ti.sync(),
                        ),
                        reps,
                    )
        base = row["numpy_fft_alone_ms"]
        default = out["default_backend"]
        # the target's ratio: the default update and numpy.fft alone, timed alternately
        sea = oc.Ocean(resolution=n, patch_size=200.0, wind_speed=8.0, num_worlds=w, seed=1)
        t = [0.0]

        def step(sea=sea, t=t):
            t[0] += 0.1
            sea.advance(t[0])
            ti.sync()

        row["paired_numpy_fft_alone_ms"], row["paired_default_update_ms"] = _paired_ms(
            lambda spec=spec, res=res: np.fft.ifft2(spec, norm="forward", out=res), step, 3 * reps
        )
        row["ratio_default_update_to_numpy_fft"] = round(
            row["paired_default_update_ms"] / row["paired_numpy_fft_alone_ms"], 3
        )
        row["ratio_default_update_normals_to_numpy_fft"] = round(
            row[f"update_{default}_normals_ms"] / base, 3
        )
        row["ratio_numpy_update_to_numpy_fft"] = round(row["update_numpy_ms"] / base, 3)
        row["ratio_taichi_update_to_numpy_fft"] = round(row["update_taichi_ms"] / base, 3)
        row["ratio_taichi_fft_to_numpy_fft"] = round(row["taichi_fft_alone_ms"] / base, 3)
        if sfft is not None:
            row["ratio_scipy_update_to_scipy_fft"] = round(
                row["update_scipy_ms"] / row["scipy_fft_alone_ms"], 3
            )
        out["sizes"][str(n)] = row
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
