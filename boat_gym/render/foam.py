"""The renderer's foam history: a world-fixed foam window around each
followed boat, and the whitecap threshold of each sea.

Foam is render state, not physics: the hull never feels it. It grows where
the wake is strong and in the prop wash, decays with ``RenderConfig.foam_decay``
and stays where it formed while the boat moves on (the window's texels are
world-fixed, stored toroidally: a texel that enters the window starts
clean). Between two frames it advances by the world time elapsed, so a
trail needs frames at the control rate (a video, pixel observations, or
small frames rendered while driving).
"""

from __future__ import annotations

import weakref

import numpy as np

from boat_gym import backend
from boat_gym.render.kernels import NO_CELL, clear_foam_slot

__all__ = ["FoamStore", "monahan_whitecap_fraction"]


def monahan_whitecap_fraction(wind_speed: float) -> float:
    """Whitecap coverage (fraction of the sea surface) at wind speed U10 (m/s),
    Monahan and O'Muircheartaigh (1980): ``3.84e-6 U^3.41``, at most 1."""
    return min(3.84e-6 * max(float(wind_speed), 0.0) ** 3.41, 1.0)


class FoamStore:
    """Foam windows keyed by the followed boat, for one scene (one
    :class:`boat_gym.water.water.Water`; a different one clears the store).
    The windows live in one ``(S, F, F)`` array (a slot per followed boat),
    so that one kernel launch can advance and read the windows of a batch
    of boats."""

    def __init__(self) -> None:
        # boat -> [slot, last time s, origin m, cell m]
        self._windows: dict = {}
        self._owner = None
        self._jacobian_sd: dict = {}
        self._foam = None  # (S, F, F) foam in [0, 1]
        self._tags = None  # (S, F, F, 2) i32: the world cell of each texel

    def clear(self) -> None:
        """Forget all foam (the next frame of each boat starts a new history)."""
        self._windows.clear()

    def foam(self, boat_index: int = 0) -> tuple[np.ndarray, np.ndarray] | None:
        """A boat's foam window at its last frame: ``(foam (F, F) in [0, 1],
        origin (2,) m)``, texel ``[i, j]`` centred at ``origin + (i + 0.5,
        j + 0.5) * foam_map_cell`` (None before its first frame)."""
        st = self._windows.get(int(boat_index))
        if st is None:
            return None
        f = self._foam.to_numpy()[st[0]]
        shift = np.rint(st[2] / st[3]).astype(np.int64)
        return np.roll(f, (-shift[0], -shift[1]), axis=(0, 1)), st[2].copy()

    def _slots(self, size: int, count: int) -> None:
        """Room for ``count`` windows of ``size`` texels a side (a new size
        forgets all foam; growing keeps it)."""
        import taichi as ti

        if self._foam is not None and self._foam.shape[1] != size:
            self._foam = self._tags = None
            self._windows.clear()
        have = 0 if self._foam is None else self._foam.shape[0]
        if count <= have:
            return
        cap = max(count, 2 * have, 1)
        foam = backend.ndarray(backend.real(), (cap, size, size))
        tags = backend.ndarray(ti.i32, (cap, size, size, 2))
        if self._foam is None:
            foam.fill(0)
            tags.fill(NO_CELL)
        else:
            f = np.zeros((cap, size, size), dtype=backend.real_np())
            t = np.full((cap, size, size, 2), NO_CELL, dtype=np.int32)
            f[:have] = self._foam.to_numpy()
            t[:have] = self._tags.to_numpy()
            foam.from_numpy(f)
            tags.from_numpy(t)
        self._foam, self._tags = foam, tags

    def arrays(self) -> tuple:
        """``(foam (S, F, F), tags (S, F, F, 2))``: every window's store."""
        return self._foam, self._tags

    def reserve(self, cfg, count: int) -> None:
        """Make room for the windows of ``count`` followed boats at once (a
        batch of frames; otherwise the store grows as boats come)."""
        self._slots(int(cfg.foam_map_size), int(count))

    def window(self, cfg, water, boat_index: int, time: float | None, centre) -> tuple:
        """``(foam (S, F, F), tags (S, F, F, 2), slot, dt s, origin (2,) m)``
        of a frame of ``boat_index`` at world ``time`` (s): its window is
        ``foam[slot]``; dt is the growth time this frame credits
        (``cfg.foam_warmup`` for a first frame, an unknown time or a clock
        that went back, which also clears the window)."""
        if self._owner is None or self._owner() is not water:
            self.clear()
            self._owner = weakref.ref(water)
        f = int(cfg.foam_map_size)
        self._slots(f, len(self._windows) + 1)
        st = self._windows.get(boat_index)
        if st is None:
            slot = len(self._windows)
            clear_foam_slot(self._foam, self._tags, slot)
            st = self._windows[boat_index] = [slot, None, np.zeros(2), 1.0]
        last = st[1]
        if time is None or last is None or time < last:
            if last is not None:
                clear_foam_slot(self._foam, self._tags, st[0])
            dt = cfg.foam_warmup
        else:
            dt = min(time - last, cfg.foam_max_dt)
        st[1] = time
        cell = cfg.foam_map_cell
        origin = (np.floor(np.asarray(centre[:2], dtype=np.float64) / cell) - f // 2) * cell
        st[2], st[3] = origin, cell
        return self._foam, self._tags, st[0], float(dt), origin

    def whitecap_ramp(self, ambient, world: int, coverage: float = 1.0) -> tuple[float, float]:
        """Jacobians (no foam, full foam) of the whitecap ramp of one ambient
        world: the quantile of the Monahan fraction (times ``coverage``) in
        a normal fit of the map's Jacobian (mean 1, the map's standard
        deviation; cached per sea). No whitecaps below a fraction of 1e-4,
        for a sea without ``wind_speed`` or a calm one."""
        off = (-1e6, -2e6)
        wind = getattr(ambient, "wind_speed", None)
        if wind is None or float(getattr(ambient, "patch_size", 0.0)) <= 0.0:
            return off
        u = float(np.asarray(wind, dtype=np.float64).reshape(-1)[world])
        frac = coverage * monahan_whitecap_fraction(u)
        if frac < 1e-4:
            return off
        key = (id(ambient), world, u)
        sd = self._jacobian_sd.get(key)
        if sd is None:
            m = ambient.maps
            m = np.asarray(m[world] if isinstance(m, np.ndarray) else m.to_numpy()[world])
            cell = float(ambient.patch_size) / m.shape[0]

            def d(c, axis):
                return (np.roll(m[..., c], -1, axis) - np.roll(m[..., c], 1, axis)) / (2 * cell)

            jac = (1 + d(2, 0)) * (1 + d(3, 1)) - d(2, 1) * d(3, 0)
            sd = self._jacobian_sd[key] = float(np.std(jac))
        from scipy.special import ndtri

        start = 1.0 + sd * float(ndtri(min(frac, 0.5)))
        return start, start - 0.5 * sd
