"""The interactive wake: wave particles emitted by the hulls (spec section 5).

:class:`Wake` is a wake model in the sense of ``docs/CONTRACTS.md``: it owns
one ring buffer of wave particles per *wake world* (boats of one world share
their particles and see each other's wakes), emits particles from the
submerged-triangle buffer the hull writes, advances / splits / culls them, and
rebuilds one displacement map per boat, centred on the boat.

One :meth:`Wake.step` = one kernel launch (``wake_map.step_map_kernel``)
whatever the number of boats and worlds, with no host copy (the world times
are kept on the device and only uploaded when they do not continue by ``dt``,
e.g. after a reset). Its passes:

1. ``wake_generator.step_passes``: split / cull the particles due
   (:mod:`wake_particles`), generate this step's particles from the hulls
   (:mod:`wake_generator`), commit both into the rings;
2. ``wake_map.build_maps``: rebuild the maps (:mod:`wake_map`).

On the CPU, small batches run every pass on the calling thread (waking
Taichi's thread pool for each of the ~40 passes costs more than it saves):
the particle passes up to ``SERIAL_STEP_TEXELS`` silhouette texels in all,
the map passes up to ``SERIAL_MAP_TEXELS`` map texels in all. Larger
batches run them in parallel, the passes over boats and worlds padded
(:mod:`boat_gym.spread`) so that the items share the threads.

The current: each wake world has one uniform surface current
(:meth:`Wake.set_current`), and the wake lives in the frame of the moving
water: the particles drift with it and the hulls emit from their velocity
through the water (``docs/physics.md``, Wake).

Everything is deterministic: the same inputs give bit-identical particles and
maps however the threads are scheduled.

Particle speed: deep-water waves of wavelength lambda travel at
``sqrt(g lambda / (2 pi))``; a particle of radius r is a crest of width 2r,
so by default ``c = sqrt(g r / pi)`` (2.50 m/s for r = 2 m; the thesis's
reference code used 0.5 m/s, which makes wakes five times too narrow in
angle). With a constant c the envelope of the wake of a source at speed U is
the Mach cone of half-angle ``asin(c / U)``; the Kelvin half-angle 19.5 deg is
reached at U = 3 c (7.5 m/s = 14.6 kn for r = 2 m).
"""

import math

import numpy as np
import taichi as ti

from boat_gym import backend
from boat_gym.config import GRAVITY, WAKE_MAX_HALO, WakeConfig
from boat_gym.configlang import as_reals, check_count, check_flag, is_int
from boat_gym.hull.launch import Launcher
from boat_gym.water import surface
from boat_gym.water import wake_generator as wg
from boat_gym.water import wake_map as wm
from boat_gym.water import wake_particles as wp
from boat_gym.water.ocean import check_indices
from boat_gym.water.wake_particles import particle_displacement

__all__ = ["WakeConfig", "Wake", "particle_displacement", "GRAVITY"]

#: most texels of the filter radius r / cell
MAX_HALO = WAKE_MAX_HALO
#: filter radius (texels) above which the footprint filter scatters each
#: particle to its texels instead of gathering each texel's particles
SCATTER_HALO = 6
#: map texels (all boats) up to which the map passes run on one thread
SERIAL_MAP_TEXELS = 2048
#: silhouette texels (all boats) up to which the step kernel runs on one thread
#: (8 boats of the envs' 16^2 silhouettes: at 16 and more boats, with their
#: wakes grown, the parallel passes are faster; at 8 and fewer the thread
#: pool's wake-ups cost more than they save)
SERIAL_STEP_TEXELS = 2048


# ---------------------------------------------------------------------------


class Wake:
    """Wave-particle wakes of ``num_boats`` boats in one or more wake worlds.

    Args:
        num_boats: B, an int >= 1.
        boat_world: ``(B,)`` int, the wake world of each boat (default: boat
            b in world b). Worlds are ``0 .. max(boat_world)``; boats of one
            world share their particles.

    Every method taking a world index (``world``, ``worlds``) wants ints in
    ``[0, W - 1]`` (ValueError otherwise: an index out of range would read or
    write past the world's ring).
        config: :class:`WakeConfig` (default ``WakeConfig()``, the thesis
            sizes; see :meth:`WakeConfig.rl` for many worlds).

    Attributes:
        maps: ``ti.ndarray`` ``(B, M, M, 4)`` ``[dz, dx, dy, 0]`` in m, M =
            ``config.step_resolution`` (the hull window's, if set).
        meta: ``ti.ndarray`` ``(B, 4)`` ``[origin_x, origin_y, cell, active]``.
        num_worlds: W.
        config: the config.
    """

    def __init__(self, num_boats: int, boat_world=None, config: "WakeConfig | None" = None):
        backend.init()
        self.config = cfg = config if config is not None else WakeConfig()
        if not isinstance(cfg, WakeConfig):
            raise TypeError(f"config must be a WakeConfig, got {type(cfg).__name__}")
        self.num_boats = nb = check_count("num_boats", num_boats)
        bw = np.arange(nb) if boat_world is None else np.asarray(boat_world)
        if bw.shape != (nb,) or not np.issubdtype(bw.dtype, np.integer) or np.any(bw < 0):
            raise ValueError(f"boat_world must be ({nb},) non-negative ints, got {boat_world!r}")
        self.boat_world = bw.astype(np.int32)
        self.num_worlds = nw = int(bw.max()) + 1
        rank = np.zeros(nb, dtype=np.int32)
        for w in range(nw):
            idx = np.flatnonzero(bw == w)
            rank[idx] = np.arange(idx.size)
        per_world = int(np.bincount(bw, minlength=nw).max())

        real = backend.real()
        s = cfg.silhouette_resolution
        self._levels = int(round(math.log2(s)))
        m = cfg.step_resolution
        halo = cfg.halo
        cap = cfg.capacity
        nch = (cap + wp.CHUNK - 1) // wp.CHUNK
        emax = 2 * s * s
        emit0 = cfg.split_slots
        self._exact = cfg.filter == "exact"
        # footprint filter: gathered per texel from texel bins, or scattered
        # per particle when r spans many texels (few particles per texel)
        self._scatter = cfg.filter == "footprint" and cfg.halo > SCATTER_HALO

        self.maps = backend.ndarray(real, (nb, m, m, 4))
        self.meta = backend.ndarray(real, (nb, 4))
        self._P = backend.ndarray(real, (nw, cap, wp.NP))
        self._tev = backend.ndarray(real, (nw, cap + (cap + wp.BLOCK - 1) // wp.BLOCK))
        self._stage = backend.ndarray(real, (nw, emit0 + per_world * emax, wp.NP))
        self._pyr = backend.ndarray(real, (nb, 2, s, s, wg.NC))
        self._bfl = backend.ndarray(real, (nb, wg.NF))
        self._bint = backend.ndarray(ti.i32, (nb, 4))
        # per-world integers (head, live, ..., the boat of a one-boat world: -1
        # for a world of several boats): a numpy array on the CPU, which the
        # kernels update in place, so reading the live counts costs no copy
        counts = np.bincount(self.boat_world, minlength=nw)
        wint = np.zeros((nw, wp.W_CHUNK0 + 2 * nch + 2 * nch * wp.CHUNK), dtype=np.int32)
        wint[:, wp.WINT.BOAT] = -1
        single = np.flatnonzero(counts[self.boat_world] == 1)
        wint[self.boat_world[single], wp.WINT.BOAT] = single
        if surface.host_arrays():
            self._wint = wint
        else:
            self._wint = backend.ndarray(ti.i32, wint.shape)
            self._wint.from_numpy(wint)
        # per world: its time (s) and its surface current (m/s), [t, Ux, Uy]
        self._wtime = backend.ndarray(ti.f64, (nw, 3))
        self._par = backend.ndarray(real, (wg.NPAR,))
        self._X = backend.ndarray(real, (nw, 3, cap))
        # when / where / within which reach each world's X was compacted
        # (wake_map.build_maps); NaN: never, or its particles changed since
        self._xinfo = backend.ndarray(ti.f64, (nw, 4))
        self._lut = backend.ndarray(real, ((2 * halo + 1) ** 2, 4))
        self._buffers = self._filter_buffers(m)
        # the step kernel's passes on one thread for small batches (CPU)
        self._serial_step = backend.active().on_cpu and nb * s * s <= SERIAL_STEP_TEXELS
        # the per-step launches, with their argument handling done once
        self._step_map = Launcher(wm.step_map_kernel)
        self._step_particles = Launcher(wg.step_kernel)
        self._mask = backend.ndarray(ti.i32, (nw,))

        bint = np.zeros((nb, 4), dtype=np.int32)
        bint[:, wp.BINT.WORLD] = self.boat_world
        bint[:, wp.BINT.RANK] = rank
        self._bint.from_numpy(bint)
        self._current = np.zeros((nw, 2))  # host copy of wtime[:, 1:3]
        self._wtime.from_numpy(np.zeros((nw, 3)))
        par = wg.PAR.pack(
            {
                "R": cfg.radius,
                "C": cfg.particle_speed,
                "AMIN": cfg.min_amplitude,
                "INVTAU": 0.0 if math.isinf(cfg.damping_time) else 1.0 / cfg.damping_time,
                "DEPTHTOL": cfg.direct_depth_tolerance,
                "SPLITCAP": emit0,
                "EMIT0": emit0,
                "EMAX": emax,
                "CELL": cfg.map_cell,
                "ACTIVE": 1.0 if cfg.active else 0.0,
                "KEEPWEAK": 1.0 if cfg.weak_splits == "keep" else 0.0,
                # the scattered footprint filter's (boat, band) threads: as many
                # as the CPU has cores (more would only repeat the scan), 16 on a GPU
                "THREADS": backend.cpu_threads() if backend.active().on_cpu else 16,
                "BINSPLIT": wm.bin_split(cfg.radius / cfg.map_cell),
                "REACH": 0.0,
            }
        )
        self._par_np = par
        self._par.from_numpy(par.astype(backend.real_np()))
        self._lut.from_numpy(wm.build_lut(cfg.radius, cfg.map_cell, halo).astype(backend.real_np()))
        for arr in (self._P, self._tev, self._stage, self._pyr, self._bfl, self.maps, self.meta):
            arr.fill(0)
        self._t_host = np.zeros(nw)
        self._active = bool(cfg.active)
        self._views = {}  # map_size maps for the renderer, by texels per side
        self.reset()

    def _filter_buffers(self, m: int, cell: float | None = None) -> dict:
        """The map kernel's scratch buffers for M = m maps of ``cell`` m
        texels (None: the config's): the exact filter's accumulation and
        tile buffers, the footprint filter's particle bins (starts, bin of
        each particle, cursors) and sorted particles; and, for another cell
        than the config's, the map kernel's parameters and, for the exact
        filter, its window for that cell."""
        cfg = self.config
        own = cell is None
        halo = cfg.halo if own else int(math.ceil(cfg.radius / cell - 1e-9))
        scatter = self._scatter if own else cfg.filter == "footprint" and halo > SCATTER_HALO
        nb = self.num_boats
        pad = m + 2 * halo if self._exact else 1
        mt = (m + wm.TILE - 1) // wm.TILE if self._exact else 1
        gather = not (self._exact or scatter)
        split = wm.bin_split(cfg.radius / (cfg.map_cell if own else cell))
        rows = max(wm.bin_rows(m, halo, split), cfg.capacity) if gather else 1
        srt = cfg.capacity if gather else 1
        buf = {
            "acc": backend.ndarray(ti.i64, (nb, pad, pad, 1)),
            "tiles": backend.ndarray(ti.i32, (nb, mt, mt)),
            "bins": backend.ndarray(ti.i32, (nb, rows, 3)),
            "sorted": backend.ndarray(backend.real(), (nb, 3, srt)),
            "serial": self._serial_maps(m),
            "scatter": scatter,
            "split": split,
            "lut": self._lut,
            "par": self._par,
            "cell": None,
        }
        if not own:
            real = backend.real()
            # the exact filter's window (a placeholder row for the footprint
            # filter, which never reads it)
            lut = wm.build_lut(cfg.radius, cell, halo) if self._exact else np.zeros((1, 4))
            buf["lut"] = backend.ndarray(real, lut.shape)
            buf["lut"].from_numpy(lut.astype(backend.real_np()))
            buf["par"] = backend.ndarray(real, (wg.NPAR,))
            buf["cell"] = float(cell)
            self._upload_par(buf)
        return buf

    def _upload_par(self, buf: dict) -> None:
        """The map kernel's parameters of a view of another cell than the config's."""
        par = self._par_np.copy()
        par[wg.PAR.CELL] = buf["cell"]
        par[wg.PAR.BINSPLIT] = buf["split"]
        buf["par"].from_numpy(par.astype(backend.real_np()))

    def _upload_pars(self) -> None:
        """Every map kernel's parameters after a change to ``_par_np``: the
        config's, and those of the views of other cells."""
        self._par.from_numpy(self._par_np.astype(backend.real_np()))
        for v in self._views.values():
            if v["buf"]["cell"] is not None:
                self._upload_par(v["buf"])

    def _serial_maps(self, m: int) -> bool:
        """Run the map passes on the calling thread: on the CPU, for batches
        small enough that waking the thread pool costs more than it saves."""
        if not backend.active().on_cpu:
            return False
        return self.num_boats * m * m <= SERIAL_MAP_TEXELS

    # -- the contract ----------------------------------------------------------

    @property
    def num_particles(self) -> np.ndarray:
        """``(W,)`` int: live particles per world (one small device read)."""
        w = self._wint
        if isinstance(w, np.ndarray):  # the CPU: the kernels' own array, one column read
            return w[:, wp.WINT.LIVE].astype(np.int64)
        return w.to_numpy()[:, wp.WINT.LIVE].astype(np.int64)

    @property
    def active(self) -> bool:
        return self._active

    def step(self, t, dt: float, state, sub, nsub, maps: bool = True) -> None:
        """Emit, split / cull, and rebuild the maps; once per control step
        (one kernel launch).

        Args:
            t: world time after the step, s: float or ``(W,)``.
            dt: the control step, s (> 0).
            state: ``ti.ndarray`` ``(B, 13)`` boat states.
            sub: ``ti.ndarray`` ``(B, 2T, 12)`` submerged triangles.
            nsub: ``ti.ndarray`` ``(B,)`` int32 rows used in ``sub``.
            maps: False: advance the particles only (the maps keep their
                last values until :meth:`rebuild_maps`).
        """
        t = np.asarray(t, dtype=np.float64)
        if t.shape != (self.num_worlds,):
            t = np.broadcast_to(t, (self.num_worlds,))
        dt = float(dt)
        if not dt > 0.0:
            raise ValueError(f"dt must be > 0 s, got {dt}")
        expected = self._t_host + dt
        # the device keeps the times: upload only when t does not continue by dt
        advance = 1 if (np.abs(t - expected) <= 1e-9 * np.maximum(1.0, np.abs(t))).all() else 0
        if not advance:
            self._upload_time(t)
        self._t_host = expected if advance else t.copy()
        if not self._active:
            return
        particles = (
            state, sub, nsub, self._P, self._tev, self._stage, self._pyr, self._bfl,
            self._bint, self._wint, self._wtime, self._par,
        )  # fmt: skip
        if not maps:
            self._step_particles(*particles, dt, advance, self._levels, self._serial_step)
            return
        buf = self._buffers
        self._step_map(
            *particles,
            self._X,
            buf["acc"],
            buf["tiles"],
            buf["bins"],
            buf["sorted"],
            buf["lut"],
            self.maps,
            self.meta,
            self._xinfo,
            dt,
            advance,
            self._levels,
            self._exact,
            buf["scatter"],
            self._serial_step,
            buf["serial"],
        )

    def _forget_compaction(self) -> None:
        """Mark every world's compacted particle list (``_X``) stale: the next
        map build compacts it again (a rebuild, a reset, a clock set, particles
        added, the wake switched on or off)."""
        self._xinfo.fill(math.nan)

    def rebuild_maps(self, state) -> None:
        """Rebuild every boat's map around ``state`` at the current world times
        (its particle list too)."""
        self._forget_compaction()
        self._build(state, self._buffers, self.maps, self.meta)

    def _build(self, state, buf, maps, meta) -> None:
        """One map-kernel launch into ``maps`` / ``meta`` (M = their size)."""
        wm.map_kernel(
            state,
            self._P,
            self._X,
            self._wint,
            self._wtime,
            self._bint,
            buf["acc"],
            buf["tiles"],
            buf["bins"],
            buf["sorted"],
            buf["lut"],
            maps,
            meta,
            buf["par"],
            self._xinfo,
            self._exact,
            buf["scatter"],
            buf["serial"],
        )

    def view(self, state, resolution: int | None = None, *, keep: bool = True):
        """``(maps, meta)`` of the ``map_size`` map around every boat at the
        current world times (for the renderer). Without ``hull_window`` and
        at the config's resolution these are :attr:`maps` / :attr:`meta`
        themselves; otherwise they are rebuilt now from the particles (one
        launch) into separate buffers.

        Args:
            state: ``(B, 13)`` boat states (``ti.ndarray`` or numpy; only
                x, y are read): the maps are centred on the boats.
            resolution: texels per side, 4 to ``map_resolution`` (default
                ``map_resolution``): a coarser map over the same ``map_size``
                m, cheaper, for small renders such as pixel observations.
                With the footprint filter each texel is the same exact sum
                of the particles at its centre; the exact filter's point
                splat error grows as cell^2.
            keep: True (a renderer's every-frame view): from now on every
                step also compacts the particles within this view's reach,
                so that the view reuses the step's list. False (a one-off
                query such as :meth:`World.surface_height` at a reset): the
                steps keep compacting only what their hull windows need.
                The maps are the same either way.
        """
        cfg = self.config
        m = cfg.map_resolution if resolution is None else resolution
        if isinstance(m, bool) or not isinstance(m, (int, np.integer)):
            raise TypeError(f"resolution must be an int, got {type(resolution).__name__}")
        m = int(m)
        if not 4 <= m <= cfg.map_resolution:
            raise ValueError(
                f"resolution must be in [4, {cfg.map_resolution}] texels (the wake's "
                f"map_resolution), got {resolution}"
            )
        if m == cfg.map_resolution and (
            cfg.hull_window is None or cfg.step_resolution == cfg.map_resolution
        ):
            return self.maps, self.meta
        if keep:
            # from now on every step compacts the particles within this view's
            # reach too, so that the view reuses the step's list
            reach = wm.map_reach(m, cfg.map_size / m, cfg.radius)
            if reach > self._par_np[wg.PAR.REACH]:
                self._par_np[wg.PAR.REACH] = reach
                self._upload_pars()
        v = self._views.get(m)
        if v is None:
            cell = None if m == cfg.map_resolution else cfg.map_size / m
            v = self._views[m] = {
                "maps": backend.ndarray(backend.real(), (self.num_boats, m, m, 4)),
                "meta": backend.ndarray(backend.real(), (self.num_boats, 4)),
                "buf": self._filter_buffers(m, cell),
            }
        if isinstance(state, np.ndarray):
            state = np.ascontiguousarray(state, dtype=backend.real_np())
        self._build(state, v["buf"], v["maps"], v["meta"])
        return v["maps"], v["meta"]

    def max_com_shift(self, reach: float) -> float | None:
        """With hull-window maps: how far (m) the centre of mass may be shifted
        with every hull point within ``reach`` m of it still inside the
        window; None when the per-step maps are not hull windows. ValueError
        when the window does not cover such a hull."""
        cfg = self.config
        if cfg.hull_window is None:
            return None
        # the window is centred on the texel of the CoM: (M / 2 - 1) texels are
        # covered (bilinear stencil included) on every side
        half = (cfg.step_resolution / 2 - 1) * cfg.map_cell
        if half < reach:
            raise ValueError(
                f"the wake's hull_window ({cfg.hull_window:.3g} m) does not cover the "
                f"hull: it must be at least {2 * (reach + cfg.map_cell):.3g} m"
            )
        return half - reach

    def reset(self, worlds=None) -> None:
        """Free the particles of ``worlds`` (default all) and restart their time
        at 0; the maps of their boats read zero, and their layout rows of
        ``meta`` are cleared, until the next step: a reset world steps as a
        new one."""
        mask = np.zeros(self.num_worlds, dtype=np.int32)
        if worlds is None:
            mask[:] = 1
        else:
            mask[check_indices("worlds", worlds, self.num_worlds)] = 1
        self._mask.from_numpy(mask)
        self._forget_compaction()
        wp.reset_kernel(
            self._P, self._tev, self._wint, self._wtime, self._mask, self._bint, self.maps,
            self.meta,
        )  # fmt: skip
        self._t_host = np.where(mask != 0, 0.0, self._t_host)

    def set_active(self, active: bool) -> None:
        """Switch the wake on or off (off: zero maps and the maps' ``ACTIVE``
        flag); ``active`` a bool."""
        active = check_flag("active", active)
        self._active = active
        self._forget_compaction()
        self._par_np[wg.PAR.ACTIVE] = 1.0 if active else 0.0
        self._upload_pars()
        if not active:
            self.maps.fill(0)
            meta = self.meta.to_numpy()
            meta[:, surface.WAKE_META.ACTIVE] = 0.0
            self.meta.from_numpy(meta)

    # -- numpy helpers (tests, renderer, tools) --------------------------------

    def _world(self, world) -> int:
        """One world index, an int in [0, W - 1] (ValueError naming ``world``)."""
        if not is_int(world) or not 0 <= world < self.num_worlds:
            raise ValueError(f"world must be an int in [0, {self.num_worlds - 1}], got {world!r}")
        return int(world)

    def _per_world(self, name: str, value, tail: tuple, what: str, unit: str) -> np.ndarray:
        """``value`` broadcast to ``(W, *tail)`` finite floats (a copy);
        ValueError naming ``name``, ``what`` it must be and its ``unit``."""
        try:
            v = np.broadcast_to(as_reals(value, nested_bools=True), (self.num_worlds, *tail))
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be {what} ({unit}), got {value!r}") from None
        if not np.all(np.isfinite(v)):
            raise ValueError(f"{name} must be finite ({unit}), got {v.tolist()}")
        return v.copy()

    def _upload_time(self, t: np.ndarray) -> None:
        """Write the world times ``t`` ``(W,)`` (s) with the host's currents."""
        self._wtime.from_numpy(np.concatenate([np.asarray(t, float)[:, None], self._current], 1))

    def time(self) -> np.ndarray:
        """``(W,)`` world times the particles were last advanced to, s."""
        return self._wtime.to_numpy()[:, 0]

    @property
    def current(self) -> np.ndarray:
        """``(W, 2)`` each world's uniform surface current (x, y), m/s (a copy):
        the water carries its particles, and the hull sweeps water at its
        velocity less it (see :meth:`set_current`)."""
        return self._current.copy()

    def set_current(self, current) -> None:
        """Set each world's uniform surface current (x, y), m/s: ``(2,)`` for
        every world or ``(W, 2)``, finite numbers.

        The wake then lives in the frame of the moving water (a Galilean
        change of frame, exact for a uniform current): the particles drift
        with the current as they spread (position ``O + U t + (l0 + c (t -
        t_b)) d``), and each boat emits from the volume its hull sweeps
        through the water (its triangles' velocities less ``U``), so a boat
        drifting with the current makes no wake and one held still in it makes
        the wake of a boat moving through still water. The particles present
        keep their positions at the present time and drift with the new
        current from then on. :class:`~boat_gym.world.World` sets it from its
        boats' ``current`` (the mean over a world's boats).
        """
        w = self.num_worlds
        u = self._per_world("current", current, (2,), f"(2,) or ({w}, 2) numbers", "m/s")
        changed = np.flatnonzero(np.any(u != self._current, axis=1))
        if changed.size == 0:
            return
        rows = np.concatenate([changed[:, None].astype(np.float64), u[changed]], 1)
        new = backend.ndarray(ti.f64, rows.shape)
        new.from_numpy(rows)
        wp.current_kernel(self._P, self._wtime, new)
        self._current = np.array(u, dtype=np.float64)
        self._forget_compaction()

    def particles(self, world: int = 0) -> dict:
        """The live particles of one world as numpy arrays (slot order).

        Keys: ``slot`` (N,), ``origin`` (N, 2) m, ``birth`` (N, 2) m,
        ``birth_time`` (N,) s, ``amplitude`` (N,) m at birth, ``direction``
        (N, 2), ``dispersion`` (N,) rad, ``split_time`` (N,) s,
        ``death_time`` (N,) s, ``position`` (N, 2) m and ``amplitude_now``
        (N,) m at the world's time, ``radius`` m, ``speed`` m/s, ``time`` s,
        ``current`` (2,) m/s. Origins and birth points are world points at
        the world's time: with a current they drift with the water (the
        birth point is where the water the particle was born in is now).
        """
        w = self._world(world)
        P = self._P.to_numpy()[w].astype(np.float64)
        t = float(self._wtime.to_numpy()[w, 0])
        u = self._current[w]
        slot = np.flatnonzero(P[:, wp.PROW.A] != 0.0)
        P = P[slot]
        cfg = self.config
        c = cfg.particle_speed
        o = P[:, [wp.PROW.OX, wp.PROW.OY]] + u * t
        d = P[:, [wp.PROW.DX, wp.PROW.DY]]
        l0 = P[:, wp.PROW.L0]
        tb = P[:, wp.PROW.TB]
        iso = P[:, wp.PROW.PHI] >= wp.ISOTROPIC
        pos = np.where(iso[:, None], o, o + (l0 + c * (t - tb))[:, None] * d)
        inv_tau = float(self._par_np[wg.PAR.INVTAU])
        return {
            "slot": slot,
            "origin": o,
            "birth": o + l0[:, None] * d,
            "birth_time": tb,
            "amplitude": P[:, wp.PROW.A],
            "direction": d,
            "dispersion": P[:, wp.PROW.PHI],
            "split_time": P[:, wp.PROW.TS],
            "death_time": P[:, wp.PROW.TD],
            "position": pos,
            "amplitude_now": P[:, wp.PROW.A] * np.exp(-(t - tb) * inv_tau),
            "radius": cfg.radius,
            "speed": c,
            "time": t,
            "current": u.copy(),
        }

    def displacement(self, points, world: int = 0) -> np.ndarray:
        """Analytic wake ``(K, 3)`` ``[dz, dx, dy]`` (m) of one world's particles
        at world ``points`` ``(K, 2)`` (sum of eqs. 3.5 / 3.6; slow, for tests)."""
        w = self._world(world)
        p = self.particles(w)
        return wp.displacement_numpy(points, p["position"], p["amplitude_now"], p["radius"])

    def map_numpy(self) -> tuple[np.ndarray, np.ndarray]:
        """``(maps (B, M, M, 4), meta (B, 4))`` as float64 numpy arrays."""
        return self.maps.to_numpy().astype(np.float64), self.meta.to_numpy().astype(np.float64)

    def add_particles(self, world: int, rows) -> None:
        """Append particles to a world's ring (tests and tools).

        Args:
            world: an int in [0, W - 1].
            rows: ``(N, 8)`` (or one row ``(8,)``) finite
                ``[Ox, Oy, dx, dy, l0, t_b, a, phi]`` (m, s, rad): origin
                (world, at the world's present time, as :meth:`particles`
                gives it), unit direction, birth distance from the origin,
                birth time, amplitude at birth, dispersion (2 pi: circular).

        Raises:
            ValueError: a bad ``world`` or ``rows`` (named).
        """
        w = self._world(world)
        try:
            rows = as_reals(rows, nested_bools=True)
        except TypeError:
            raise ValueError(f"rows must be an (N, 8) array of numbers, got {rows!r}") from None
        if rows.ndim == 1 and rows.shape == (8,):
            rows = rows[None]
        if rows.ndim != 2 or rows.shape[1] != 8:
            raise ValueError(
                f"rows must have shape (N, 8) ([Ox, Oy, dx, dy, l0, t_b, a, phi]), got {rows.shape}"
            )
        if not np.all(np.isfinite(rows)):
            raise ValueError("rows must be finite")
        # the ring stores origins in the water's frame (wake_particles)
        rows = rows.copy()
        rows[:, 0:2] -= self._current[w] * float(self._wtime.to_numpy()[w, 0])
        src = backend.ndarray(backend.real(), rows.shape)
        src.from_numpy(rows.astype(backend.real_np()))
        par = self._par_np
        self._forget_compaction()
        wp.load_kernel(
            self._P,
            self._tev,
            self._wint,
            src,
            w,
            float(par[wg.PAR.R]),
            float(par[wg.PAR.C]),
            float(par[wg.PAR.AMIN]),
            float(par[wg.PAR.INVTAU]),
        )

    def set_time(self, t) -> None:
        """Set the world times (s, a finite number or ``(W,)``) without stepping."""
        what = f"a number or an array of shape ({self.num_worlds},)"
        t = self._per_world("t", t, (), what, "s")
        self._forget_compaction()
        self._upload_time(t)
        self._t_host = t
