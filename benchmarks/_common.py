"""Shared helpers of the benchmark scripts (timing medians, kernel-launch counts)."""

from __future__ import annotations

import argparse
import contextlib
import math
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


# ------------------------------------------------------------------ argument types
# argparse ``type=`` functions: a bad value is a usage error (exit 2) naming
# the option and the allowed range, not a traceback or a silent default
def int_at_least(low: int):
    """An argparse type: an integer >= ``low``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected an integer >= {low}, got {text!r}"
            ) from None
        if value < low:
            raise argparse.ArgumentTypeError(f"must be an integer >= {low}, got {value}")
        return value

    parse.__name__ = f"integer >= {low}"
    return parse


def float_in(low: float, high: float = math.inf, closed_low: bool = False):
    """An argparse type: a finite number in (``low``, ``high``] (``[low, high]`` with ``closed_low``)."""
    lo = "[" if closed_low else "("

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        ok = (
            math.isfinite(value) and (value >= low if closed_low else value > low) and value <= high
        )
        if not ok:
            raise argparse.ArgumentTypeError(f"must be in {lo}{low:g}, {high:g}], got {text}")
        return value

    parse.__name__ = f"number in {lo}{low:g}, {high:g}]"
    return parse


def power_of_two(low: int, high: int):
    """An argparse type: a power of two in [``low``, ``high``]."""

    def parse(text: str) -> int:
        value = int_at_least(low)(text)
        if value > high or value & (value - 1):
            raise argparse.ArgumentTypeError(
                f"must be a power of two in [{low}, {high}], got {value}"
            )
        return value

    parse.__name__ = f"power of two in [{low}, {high}]"
    return parse


#: the largest image side, px (``boat_gym.render.renderer.MAX_IMAGE_SIDE``,
#: not imported: these types parse before Taichi is loaded)
MAX_IMAGE_SIDE = 8192
#: a count of steps, rounds, repeats, boats: an integer >= 1
COUNT = int_at_least(1)
#: a seed: an integer >= 0
SEED = int_at_least(0)


def image_side(text: str) -> int:
    """An argparse type: an image side in [1, 8192] px."""
    value = COUNT(text)
    if value > MAX_IMAGE_SIDE:
        raise argparse.ArgumentTypeError(
            f"must be an integer in [1, {MAX_IMAGE_SIDE}] px, got {value}"
        )
    return value


def count_list(text: str) -> list[int]:
    """An argparse type: comma-separated counts (integers >= 1), e.g. ``2,4,6``."""
    parts = [part.strip() for part in text.split(",") if part.strip()]
    if not parts:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers >= 1, got {text!r}")
    return [COUNT(part) for part in parts]


def float_list(low: float, high: float = math.inf):
    """An argparse type: comma-separated numbers, each in (``low``, ``high``], e.g. ``0.04,0.01``."""
    each = float_in(low, high)

    def parse(text: str) -> list[float]:
        parts = [part.strip() for part in text.split(",") if part.strip()]
        if not parts:
            raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}")
        return [each(part) for part in parts]

    parse.__name__ = f"comma-separated numbers in ({low:g}, {high:g}]"
    return parse
