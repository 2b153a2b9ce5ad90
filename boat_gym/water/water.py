"""The composite water surface (ambient sea + wake) that a world hands its hulls.

:class:`Water` owns no physics of its own: it holds an *ambient* model
(an :class:`~boat_gym.water.models.AmbientSea`: :class:`CalmSea`, or
:class:`boat_gym.water.ocean.Ocean`) and a *wake* model (a
:class:`~boat_gym.water.models.WakeModel`: :class:`NoWake`, or
:class:`boat_gym.water.wake.Wake`), and exposes their maps in the layout that
:mod:`boat_gym.water.surface` documents.
"""

from __future__ import annotations

import numpy as np

from boat_gym import backend
from boat_gym.water import surface
from boat_gym.water.models import AmbientSea, WakeModel

__all__ = ["CalmSea", "NoWake", "Water"]


class CalmSea:
    """Flat, still water at z = 0 (sea state 0).

    Attributes:
        maps: ``(1, 1, 1, 4)`` zero ambient map.
        patch_size: 0.0 (m); a non-positive patch tells the samplers the sea is calm.
        num_worlds: 1.
        time: ``(1,)`` s, the last time given to :meth:`advance`.
        wind_direction: ``(1,)`` 0 rad (no waves).
    """

    def __init__(self) -> None:
        backend.init()
        self.maps = surface.ambient_zeros((1, 1, 1, 4))
        self.patch_size = 0.0
        self.num_worlds = 1
        self.time = np.zeros(1)
        self.wind_direction = np.zeros(1)

    def advance(self, t) -> None:
        """Calm water does not change; ``t`` (s) is recorded only."""
        self.time = np.broadcast_to(np.asarray(t, dtype=np.float64), (self.num_worlds,)).copy()

    def reset(self, worlds=None, **kwargs) -> None:
        """Nothing to reset."""


class NoWake:
    """No wake: every boat's wake map is switched off, and stepping, resetting
    and viewing it do nothing."""

    def __init__(self, num_boats: int) -> None:
        backend.init()
        self.maps = surface.zeros((num_boats, 2, 2, 4))
        self.meta = surface.zeros((num_boats, 4))
        self.num_particles = np.zeros(1, dtype=np.int64)

    def step(self, t, dt: float, state, sub, nsub) -> None:
        """Nothing to emit or advance."""

    def reset(self, worlds=None) -> None:
        """Nothing to clear."""

    def view(self, state, resolution: int | None = None, *, keep: bool = True) -> tuple:
        """The (switched-off) maps themselves, whatever ``resolution``."""
        return self.maps, self.meta

    def max_com_shift(self, reach: float) -> float | None:
        """No per-step window: no limit."""
        return None


class Water:
    """Ambient sea plus wake, as seen by ``num_boats`` boats.

    Args:
        num_boats: B, boats that read this water.
        ambient: an :class:`~boat_gym.water.models.AmbientSea` (default :class:`CalmSea`).
        wake: a :class:`~boat_gym.water.models.WakeModel` (default :class:`NoWake`).
        ambient_index: ``(B,)`` int, the ambient world each boat floats on
            (default: boat b on world ``b`` when the ambient model has B worlds,
            else world 0 for every boat).
    """

    def __init__(self, num_boats: int, ambient=None, wake=None, ambient_index=None) -> None:
        import taichi as ti

        backend.init()
        self.num_boats = int(num_boats)
        self.ambient = ambient if ambient is not None else CalmSea()
        if not isinstance(self.ambient, AmbientSea):
            raise TypeError(
                "ambient must be an AmbientSea (maps, patch_size, num_worlds, time, "
                f"wind_direction, advance, reset), got {type(self.ambient).__name__}"
            )
        n = int(self.ambient.maps.shape[1])
        if n & (n - 1) != 0 or self.ambient.maps.shape[1] != self.ambient.maps.shape[2]:
            raise ValueError(
                f"ambient maps must be N x N with N a power of two, got {self.ambient.maps.shape}"
            )
        self.wake = wake if wake is not None else NoWake(self.num_boats)
        if not isinstance(self.wake, WakeModel):
            raise TypeError(
                "wake must be a WakeModel (maps, meta, num_particles, step, reset, view, "
                f"max_com_shift), got {type(self.wake).__name__}"
            )
        if ambient_index is None:
            nw = self.ambient.num_worlds
            ambient_index = (
                np.arange(self.num_boats)
                if nw == self.num_boats
                else np.zeros(self.num_boats, dtype=np.int64)
            )
        ambient_index = np.asarray(ambient_index, dtype=np.int32)
        if (
            ambient_index.shape != (self.num_boats,)
            or np.any(ambient_index < 0)
            or np.any(ambient_index >= self.ambient.num_worlds)
        ):
            raise ValueError(
                f"ambient_index must have shape ({self.num_boats},) with values in "
                f"[0, {self.ambient.num_worlds - 1}]"
            )
        self.ambient_index_np = ambient_index
        self.ambient_index = backend.ndarray(ti.i32, (self.num_boats,))
        self.ambient_index.from_numpy(ambient_index)
        self._query_cache: dict[int, tuple] = {}

    @property
    def calm(self) -> bool:
        """True when the ambient sea is flat (patch size <= 0)."""
        return self.ambient.patch_size <= 0.0

    def surface(self, points, tau: float = 0.0, wake_maps=None) -> np.ndarray:
        """Height and vertical velocity of the total surface.

        Args:
            points: world (x, y) in m, ``(K, 2)`` (the same points for every
                boat) or ``(B, K, 2)``.
            tau: time after the maps' reference time, s.
            wake_maps: ``(maps, meta)`` to read the wake from instead of the
                wake model's own (e.g. ``Wake.view``: the full map around
                each boat when the per-step maps are hull windows).

        Returns:
            ``(B, K, 2)`` array of (height z in m, dh/dt in m/s); the wake
            contributes to the height only.
        """

        p = surface.as_points(points, self.num_boats)
        k = p.shape[1]
        if k not in self._query_cache:
            if len(self._query_cache) > 8:
                self._query_cache.clear()
            real = backend.real()
            self._query_cache[k] = (
                backend.ndarray(real, (self.num_boats, k, 2)),
                backend.ndarray(real, (self.num_boats, k, 2)),
            )
        pts, out = self._query_cache[k]
        pts.from_numpy(np.ascontiguousarray(p, dtype=backend.real_np()))
        surface.sample_surface_kernel(
            self.ambient.maps,
            float(self.ambient.patch_size),
            self.ambient_index,
            *(wake_maps if wake_maps is not None else (self.wake.maps, self.wake.meta)),
            pts,
            float(tau),
            out,
        )
        return out.to_numpy().astype(np.float64)

    def height(self, points, tau: float = 0.0, wake_maps=None) -> np.ndarray:
        """Surface height z (m) at world (x, y) points: ``(B, K)``."""
        return self.surface(points, tau, wake_maps)[..., 0]
