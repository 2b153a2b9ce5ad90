"""The composite water surface (ambient sea + wake) that a world hands its hulls.

:class:`Water` owns no physics of its own: it holds an *ambient* model
(:class:`CalmSea`, or :class:`boat_gym.water.ocean.Ocean`) and optionally a
*wake* model, and exposes their maps in the layout that
:mod:`boat_gym.water.surface` documents. Any object with the attributes of
:class:`CalmSea` (``maps``, ``patch_size``, ``num_worlds``, ``advance``) is an
ambient model; any object with ``maps``, ``meta`` is a wake model.
"""

from __future__ import annotations

import numpy as np

from boat_gym import backend
from boat_gym.water import surface

__all__ = ["CalmSea", "NoWake", "Water"]


class CalmSea:
    """Flat, still water at z = 0 (sea state 0).

    Attributes:
        maps: ``(1, 1, 1, 4)`` zero ambient map.
        patch_size: 0.0 (m); a non-positive patch tells the samplers the sea is calm.
        num_worlds: 1.
    """

    def __init__(self) -> None:
        backend.init()
        self.maps = surface.ambient_zeros((1, 1, 1, 4))
        self.patch_size = 0.0
        self.num_worlds = 1
        self.time = np.zeros(1)

    def advance(self, t) -> None:
        """Calm water does not change; ``t`` (s) is recorded only."""
        self.time = np.broadcast_to(np.asarray(t, dtype=np.float64), (self.num_worlds,)).copy()

    def reset(self, worlds=None, **kwargs) -> None:
        """Nothing to reset."""


class NoWake:
    """No wake: every boat's wake map is switched off."""

    def __init__(self, num_boats: int) -> None:
        backend.init()
        self.maps = surface.zeros((num_boats, 2, 2, 4))
        self.meta = surface.zeros((num_boats, 4))
        self.num_particles = np.zeros(1, dtype=np.int64)


class Water:
    """Ambient sea plus wake, as seen by ``num_boats`` boats.

    Args:
        num_boats: B, boats that read this water.
        ambient: an ambient model (default :class:`CalmSea`).
        wake: a wake model (default :class:`NoWake`).
        ambient_index: ``(B,)`` int, the ambient world each boat floats on
            (default: boat b on world ``b`` when the ambient model has B worlds,
            else world 0 for every boat).
    """

    def __init__(self, num_boats: int, ambient=None, wake=None, ambient_index=None) -> None:
        import taichi as ti

        backend.init()
        self.num_boats = int(num_boats)
        self.ambient = ambient if ambient is not None else CalmSea()
        n = int(self.ambient.maps.shape[1])
        if n & (n - 1) != 0 or self.ambient.maps.shape[1] != self.ambient.maps.shape[2]:
            raise ValueError(
                f"ambient maps must be N x N with N a power of two, got {self.ambient.maps.shape}"
            )
        self.wake = wake if wake is not None else NoWake(self.num_boats)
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
