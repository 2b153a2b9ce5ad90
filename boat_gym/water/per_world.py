"""Per-world arguments of batched water models: broadcasting and random streams.

A model of W independent worlds takes a scalar for all of them or one value
per world (:func:`per_world`, :func:`per_world_spectra`), and draws each
world from its own numpy Generator (:func:`world_rngs`); the model's own
stream for later unseeded draws is :func:`own_stream`.
"""

from __future__ import annotations

import numpy as np

from boat_gym.water.spectrum import check_real

__all__ = ["per_world", "per_world_spectra", "own_stream", "world_rngs"]


def per_world(name, value, num: int, lo=None, hi=None) -> np.ndarray:
    """Broadcast a scalar or a length-``num`` sequence to ``(num,)`` float64,
    each checked to lie in ``[lo, hi]``; ``name`` may instead be a
    :class:`boat_gym.config.Quantity`, whose declared range (and unit) is used."""
    if isinstance(name, str):
        label = name

        def check(v):
            return check_real(name, v, lo, hi)
    else:
        label, check = name.name, name.check
    if np.ndim(value) == 0:
        return np.full(num, check(value))
    vals = list(np.asarray(value, dtype=object).reshape(-1))
    if len(vals) != num:
        raise ValueError(f"{label} must be a scalar or have {num} entries (one per world)")
    return np.array([check(v) for v in vals], dtype=np.float64)


def per_world_spectra(spectrum, num: int) -> list:
    """``spectrum`` (None, a SeaSpectrum, or a sequence of ``num`` of them and
    Nones) as a list of ``num`` entries."""
    from boat_gym.water.spectra import SeaSpectrum

    if spectrum is None or isinstance(spectrum, SeaSpectrum):
        return [spectrum] * num
    items = list(spectrum)
    if len(items) != num:
        raise ValueError(
            f"spectrum must be one SeaSpectrum or {num} (one per world), got {len(items)}"
        )
    for sp in items:
        if sp is not None and not isinstance(sp, SeaSpectrum):
            raise ValueError(
                f"spectrum entries must be SeaSpectrum or None, got {type(sp).__name__}"
            )
    return items


def own_stream(seed) -> np.random.Generator:
    """The ocean's own stream for ``reset(seed=None)``: reproducible from an int
    seed (distinct from the per-world streams), the caller's Generator itself,
    or fresh OS entropy."""
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) and seed >= 0:
        return np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(0xB0A7,)))
    return np.random.default_rng()


def world_rngs(seed, count: int, fallback: np.random.Generator) -> list:
    """One numpy Generator per world being drawn.

    ``seed``: None (draw from ``fallback``), an int / SeedSequence (used as is
    for one world, spawned into ``count`` independent streams for several), a
    Generator (shared: worlds draw from it in order), or a sequence of
    ``count`` of these.
    """
    if seed is None:
        return [fallback] * count
    if isinstance(seed, np.random.Generator):
        return [seed] * count
    if isinstance(seed, (int, np.integer, np.random.SeedSequence)) and not isinstance(seed, bool):
        if isinstance(seed, (int, np.integer)) and seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {seed}")
        if count == 1:
            return [np.random.default_rng(seed)]
        ss = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(int(seed))
        return [np.random.default_rng(s) for s in ss.spawn(count)]
    try:
        seeds = list(seed)
    except TypeError:
        raise ValueError(
            "seed must be None, a non-negative int, a numpy Generator or SeedSequence, "
            f"or a sequence of {count} of these, got {seed!r}"
        ) from None
    if len(seeds) != count:
        raise ValueError(f"seed must have {count} entries (one per world), got {len(seeds)}")
    return [world_rngs(s, 1, fallback)[0] for s in seeds]
