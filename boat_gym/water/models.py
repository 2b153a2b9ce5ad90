"""The two interfaces a world's water is made of: an ambient sea and a wake.

:class:`AmbientSea` and :class:`WakeModel` are structural
(:class:`typing.Protocol`): any object with these members is one, whatever
its class. The do-nothing versions are :class:`boat_gym.water.water.CalmSea`
(flat, still water) and :class:`boat_gym.water.water.NoWake`; the physical
ones are :class:`boat_gym.water.ocean.Ocean` and
:class:`boat_gym.water.wake.Wake`. The map layouts are those of
:mod:`boat_gym.water.surface` and ``docs/CONTRACTS.md``.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np

__all__ = ["AmbientSea", "WakeModel"]


@runtime_checkable
class AmbientSea(Protocol):
    """W periodic seas that the hulls sample.

    Attributes:
        maps: ``(W, N, N, 4)`` ``[h, dh/dt, Dx, Dy]`` (m, m/s, m, m) at ``time``
            (N a power of two).
        patch_size: L, m; ``<= 0`` tells the samplers the sea is calm.
        num_worlds: W.
        time: ``(W,)`` float64, s: the time each world's maps hold.
        wind_direction: ``(W,)`` rad, where each world's waves travel towards
            (from +x towards +y; 0 for calm water).
    """

    maps: Any
    patch_size: float
    num_worlds: int
    time: np.ndarray
    wind_direction: np.ndarray

    def advance(self, t) -> None:
        """Bring ``maps`` to time ``t`` (s): a float, or one per world."""

    def reset(self, worlds=None, **kwargs) -> None:
        """Re-draw the seas of ``worlds`` (default all); keyword arguments as
        the model defines them (``seed``, ``wind_speed``, ``spectrum``, ...)."""


@runtime_checkable
class WakeModel(Protocol):
    """The wakes of B boats in W wake worlds.

    Attributes:
        maps: ``(B, M, M, 4)`` ``[dz, dx, dy, 0]`` (m), the per-step maps the hulls read.
        meta: ``(B, 4)`` ``[origin_x, origin_y, cell, active]``.
        num_particles: ``(W,)`` int, live wave particles per world.
    """

    maps: Any
    meta: Any
    num_particles: np.ndarray

    def step(self, t, dt: float, state, sub, nsub) -> None:
        """Once per control step, after the physics: emit from the step's
        submerged triangles, advance, rebuild ``maps`` (``docs/CONTRACTS.md``)."""

    def reset(self, worlds=None) -> None:
        """Clear the wakes of ``worlds`` (default all) and restart their time."""

    def view(self, state, resolution: int | None = None, *, keep: bool = True) -> tuple:
        """``(maps, meta)`` of the full wake map around every boat (for
        renders and surface queries away from the hulls); ``resolution``:
        texels per side of a coarser map over the same area (a model with
        nothing finer to give may return its own); ``keep=False``: a
        one-off query (the maps the same), which the model need not
        prepare its later steps for."""

    def max_com_shift(self, reach: float) -> float | None:
        """The longest centre-of-mass shift (m) a hull whose points lie within
        ``reach`` m of its centre of mass may take with the hull still inside
        the per-step maps; None: no limit. ValueError when the per-step maps
        cannot cover such a hull at all."""
