"""The renderer's foam history: a world-fixed foam window around each
followed boat, and the whitecap threshold of each sea.

Foam is render state, not physics: the hull never feels it. It grows where
the wake is strong and in the prop wash, decays with ``RenderConfig.foam_decay``
and stays where it formed while the boat moves on (the window's texels are
world-fixed, stored toroidally: a texel that enters the window starts
clean). Between two frames it advances by the world time elapsed, so a
trail needs frames at the control rate (a video, pixel observations, or
small frames rendered while driving).

Storage: a window's texels hold ``g = f / K``, with ``K`` the window's
accumulated decay (one float per window, kept here): a frame multiplies
``K`` by its decay and only the texels where foam can grow (inside a
visible boat's wake map or prop-wash reach) are touched by the kernel; every
other texel decays with ``K`` alone. ``K`` is folded back into the texels
(one small launch) before it gets small, and each texel's tag (the world cell
it holds) tells a reader whether it belongs to the current window.
"""

from __future__ import annotations

import weakref

import numpy as np

from boat_gym import backend
from boat_gym.render.kernels import NO_CELL, clear_foam_slot, scale_foam_slot

__all__ = ["FoamStore", "monahan_whitecap_fraction"]

#: a window's accumulated decay K is folded back into its texels below this
RENORM = 1e-3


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
        # boat -> [slot, last time s, origin m, cell m, decay K]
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
        f = self._foam.to_numpy()[st[0]].astype(np.float64) * st[4]
        tags = self._tags.to_numpy()[st[0]]
        n = f.shape[0]
        shift = np.rint(st[2] / st[3]).astype(np.int64)
        # the world cell of window texel (i, j) is shift + (i, j), stored at (shift + (i, j)) mod n
        ci = shift[0] + np.arange(n)
        cj = shift[1] + np.arange(n)
        f = np.roll(f, (-shift[0], -shift[1]), axis=(0, 1))
        tags = np.roll(tags, (-shift[0], -shift[1]), axis=(0, 1))
        ok = (tags[..., 0] == ci[:, None]) & (tags[..., 1] == cj[None, :])
        return np.where(ok, np.minimum(f, 1.0), 0.0), st[2].copy()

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

    def windows(self, cfg, water, boats, times, centres) -> tuple:
        """The foam windows of a batch of frames: boat ``boats[k]`` at world
        time ``times[k]`` (s or None), window centred on ``centres[k]``
        (x, y m). Returns ``(foam (S, F, F), tags (S, F, F, 2), slots (N,),
        dts (N,) s, origins (N, 2) m, keeps (N,), scales (N,))``: frame k's
        window is ``foam[slots[k]]`` (texel (i, j) centred at ``origins[k] +
        (i + 0.5, j + 0.5) * cell``); ``dts[k]`` the growth time it credits
        (``cfg.foam_warmup`` for a first frame, an unknown time or a clock
        that went back, which also clears the window), ``keeps[k] = exp(-dt
        / foam_decay)`` the decay over it and ``scales[k]`` the window's
        decay K after it (true foam = stored texel x K)."""
        if self._owner is None or self._owner() is not water:
            self.clear()
            self._owner = weakref.ref(water)
        f = int(cfg.foam_map_size)
        n = len(boats)
        new = sum(1 for b in boats if int(b) not in self._windows)
        self._slots(f, len(self._windows) + new)
        cell = float(cfg.foam_map_cell)
        c = np.asarray(centres, dtype=np.float64).reshape(n, -1)[:, :2]
        origins = (np.floor(c / cell) - f // 2) * cell
        slots = np.zeros(n, dtype=np.int64)
        dts = np.zeros(n)
        scales = np.ones(n)
        real = backend.real_np()
        for k, (b, t) in enumerate(zip(boats, times, strict=True)):
            b = int(b)
            st = self._windows.get(b)
            if st is None:
                slot = len(self._windows)
                clear_foam_slot(self._foam, self._tags, slot)
                st = self._windows[b] = [slot, None, np.zeros(2), 1.0, 1.0]
            last = st[1]
            if t is None or last is None or t < last:
                if last is not None:
                    clear_foam_slot(self._foam, self._tags, st[0])
                st[4] = 1.0
                dt = cfg.foam_warmup
            else:
                dt = min(t - last, cfg.foam_max_dt)
            st[1] = t
            st[2], st[3] = origins[k], cell
            slots[k] = st[0]
            dts[k] = dt
            # in the kernel's precision, once per frame rather than per texel
            keep = float(np.exp(-real(dt) / real(cfg.foam_decay)))
            if keep < 1e-30:  # all foam gone
                clear_foam_slot(self._foam, self._tags, st[0])
                st[4], keep = 1.0, 1.0
            scale = st[4] * keep
            if scale < RENORM:
                scale_foam_slot(self._foam, st[0], st[4])
                scale = keep
            st[4] = scale
            scales[k] = scale
        keeps = np.exp(-dts.astype(real) / real(cfg.foam_decay)).astype(np.float64)
        return self._foam, self._tags, slots, dts, origins, keeps, scales

    def window(self, cfg, water, boat_index: int, time: float | None, centre) -> tuple:
        """``(foam, tags, slot, dt s, origin (2,) m)`` of one frame: see
        :meth:`windows`."""
        foam, tags, slots, dts, origins, _, _ = self.windows(
            cfg, water, [boat_index], [time], [centre]
        )
        return foam, tags, int(slots[0]), float(dts[0]), origins[0]

    def whitecap_ramps(self, ambient, worlds, coverage: float = 1.0) -> np.ndarray:
        """:meth:`whitecap_ramp` of each of the ambient ``worlds`` (N,):
        ``(N, 2)``, numpy over the worlds."""
        worlds = np.asarray(worlds, dtype=np.int64).reshape(-1)
        off = np.array([-1e6, -2e6])
        wind = getattr(ambient, "wind_speed", None)
        if wind is None or float(getattr(ambient, "patch_size", 0.0)) <= 0.0:
            return np.tile(off, (len(worlds), 1))
        u = np.asarray(wind, dtype=np.float64).reshape(-1)
        uw, inv = np.unique(worlds, return_inverse=True)
        frac = np.array([coverage * monahan_whitecap_fraction(u[w]) for w in uw.tolist()])
        on = frac >= 1e-4
        ramp = np.tile(off, (len(uw), 1))  # one row per distinct world
        if on.any():
            from scipy.special import ndtri

            sd = np.array([self._sd(ambient, w, float(u[w])) for w in uw[on].tolist()])
            ramp[on, 0] = 1.0 + sd * ndtri(np.minimum(frac[on], 0.5))
            ramp[on, 1] = ramp[on, 0] - 0.5 * sd
        return ramp[inv]

    def _sd(self, ambient, world: int, u: float) -> float:
        """The standard deviation of ambient ``world``'s map Jacobian, cached
        per sea: the ambient model and world, the wind speed and the draw of
        its sea (``Ocean.draws``: a reset that re-draws the sea, randomised
        Hs or Tp included, recomputes it, so a seed renders the same whitecaps
        whatever ran before). One entry per (model, world)."""
        draws = getattr(ambient, "draws", None)
        draw = int(draws[world]) if draws is not None else 0
        key = (id(ambient), world)
        hit = self._jacobian_sd.get(key)
        # the weak reference: an id reused by a later model is not a hit
        sd = hit[3] if hit is not None and hit[0]() is ambient and hit[1:3] == (u, draw) else None
        if sd is None:
            m = ambient.maps
            m = np.asarray(m[world] if isinstance(m, np.ndarray) else m.to_numpy()[world])
            cell = float(ambient.patch_size) / m.shape[0]

            def d(c, axis):
                return (np.roll(m[..., c], -1, axis) - np.roll(m[..., c], 1, axis)) / (2 * cell)

            jac = (1 + d(2, 0)) * (1 + d(3, 1)) - d(2, 1) * d(3, 0)
            sd = float(np.std(jac))
            try:
                self._jacobian_sd[key] = (weakref.ref(ambient), u, draw, sd)
            except TypeError:  # a model without weak references is not cached
                pass
        return sd

    def whitecap_ramp(self, ambient, world: int, coverage: float = 1.0) -> tuple[float, float]:
        """Jacobians (no foam, full foam) of the whitecap ramp of one ambient
        world: the quantile of the Monahan fraction (times ``coverage``) in
        a normal fit of the map's Jacobian (mean 1, the map's standard
        deviation; cached per sea). No whitecaps (-1e6, -2e6) below a
        fraction of 1e-4, for a sea without ``wind_speed`` or a calm one."""
        start, end = self.whitecap_ramps(ambient, [world], coverage)[0]
        return float(start), float(end)
