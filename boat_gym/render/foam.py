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

__all__ = ["FoamStore", "monahan_whitecap_fraction"]

#: the tag of a texel that holds no foam cell yet
NO_CELL = -(2**31)


def monahan_whitecap_fraction(wind_speed: float) -> float:
    """Whitecap coverage (fraction of the sea surface) at wind speed U10 (m/s),
    Monahan and O'Muircheartaigh (1980): ``3.84e-6 U^3.41``, at most 1."""
    return min(3.84e-6 * max(float(wind_speed), 0.0) ** 3.41, 1.0)


class FoamStore:
    """Foam windows keyed by the followed boat, for one scene (one
    :class:`boat_gym.water.water.Water`; a different one clears the store)."""

    def __init__(self) -> None:
        # boat -> [foam (F, F), tags (F, F, 2) i32, last time s, origin m, cell m]
        self._windows: dict = {}
        self._owner = None
        self._jacobian_sd: dict = {}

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
        f = st[0].to_numpy()
        shift = np.rint(st[3] / st[4]).astype(np.int64)
        return np.roll(f, (-shift[0], -shift[1]), axis=(0, 1)), st[3].copy()

    def window(self, cfg, water, boat_index: int, time: float | None, centre) -> tuple:
        """``(foam, tags, dt s, origin (2,) m)`` of a frame of ``boat_index`` at
        world ``time`` (s): dt is the growth time this frame credits
        (``cfg.foam_warmup`` for a first frame, an unknown time or a clock
        that went back, which also clears the window)."""
        import taichi as ti

        if self._owner is None or self._owner() is not water:
            self.clear()
            self._owner = weakref.ref(water)
        f = int(cfg.foam_map_size)
        st = self._windows.get(boat_index)
        if st is None or st[0].shape[0] != f:
            foam = backend.ndarray(backend.real(), (f, f))
            foam.fill(0)
            tags = backend.ndarray(ti.i32, (f, f, 2))
            tags.fill(NO_CELL)
            st = self._windows[boat_index] = [foam, tags, None, np.zeros(2), 1.0]
        last = st[2]
        if time is None or last is None or time < last:
            if last is not None:
                st[0].fill(0)
                st[1].fill(NO_CELL)
            dt = cfg.foam_warmup
        else:
            dt = min(time - last, cfg.foam_max_dt)
        st[2] = time
        cell = cfg.foam_map_cell
        origin = (np.floor(np.asarray(centre[:2], dtype=np.float64) / cell) - f // 2) * cell
        st[3], st[4] = origin, cell
        return st[0], st[1], float(dt), origin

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
