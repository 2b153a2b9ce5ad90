"""Shared helpers of the benchmark scripts (timing medians, kernel-launch counts)."""

from __future__ import annotations

import contextlib
import statistics
import time


def median_time(fn, repeats: int = 5, inner: int = 10) -> float:
    """Median over ``repeats`` of the mean wall time of ``inner`` calls, s."""
    fn()
    samples = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(inner):
            fn()
        samples.append((time.perf_counter() - t) / inner)
    return statistics.median(samples)


@contextlib.contextmanager
def count_kernel_launches():
    """Count Taichi kernel launches inside the block: ``with ... as c: ...; c["n"]``."""
    from taichi.lang import kernel_impl

    counter = {"n": 0}
    original = kernel_impl.Kernel.__call__

    def counting(self, *args, **kwargs):
        counter["n"] += 1
        return original(self, *args, **kwargs)

    kernel_impl.Kernel.__call__ = counting
    try:
        from boat_gym.hull.launch import Launcher
    except ImportError:  # an older boat_gym
        Launcher = None
    fast0 = Launcher.launches if Launcher is not None else 0
    try:
        yield counter
    finally:
        kernel_impl.Kernel.__call__ = original
        # launches of boat_gym.hull.launch.Launcher bypass Kernel.__call__
        if Launcher is not None:
            counter["n"] += Launcher.launches - fast0
