"""A batch of B boats and their water: one control step is a fixed set of kernels.

:class:`World` knows nothing of Gymnasium. It owns the simulator arrays
(``ti.ndarray``, leading boat dimension B), the hull, the physics constants
and the water (:class:`boat_gym.water.water.Water`), and gives named
accessors for what the environments read.

State layout ``state (B, 13)``: ``[px, py, pz, qw, qx, qy, qz, vx, vy, vz,
wx, wy, wz]`` - centre-of-mass position (world, m), unit quaternion body ->
world, linear velocity (world, m/s), angular velocity (world, rad/s).
Axes (ROS REP-103): world x east, y north, z up; body x forward, y port,
z up, origin at the centre of mass.

One :meth:`World.step` (a control step of ``dt * substeps`` seconds):

1. the ambient sea advances to the middle of the step (one update of its maps);
2. one fused kernel launch samples the surface under each boat once (its
   surface window, :mod:`boat_gym.hull.window`) and runs every substep of
   every boat (clipping, forces, integration; see :mod:`boat_gym.hull.forces`);
3. the wake (if any) emits from the last substep's submerged triangles and
   rebuilds its maps;
4. one copy of the state and of the force/diagnostic rows to the host.

The number of kernel launches per step does not depend on B.
"""

from __future__ import annotations

import numpy as np

from boat_gym import backend, hydrostatics
from boat_gym._taichi import ti
from boat_gym.config import (
    COM_SHIFT,
    CURRENT,
    MASS_SCALE,
    THRUST_SCALE,
    BoatConfig,
    PhysicsConfig,
    Quantity,
)
from boat_gym.configlang import (
    as_reals,
    check_count,
    check_flag,
    check_number,
    field_meta,
    is_int,
    is_real,
)
from boat_gym.hull import forces as F
from boat_gym.hull import window as SW
from boat_gym.hull.launch import Launcher
from boat_gym.hull.mesh import Hull, make_hull
from boat_gym.water.ocean import check_indices
from boat_gym.water.water import Water

__all__ = [
    "World",
    "FORCE_NAMES",
    "STATE_SIZE",
    "friction_coefficient",
    "check_count",
    "check_flag",
    "is_int",
    "check_indices",
]


def _boat_values(q: Quantity, value, shape: tuple) -> np.ndarray:
    """``value`` broadcast to ``shape`` (n boats first), every entry finite
    and in ``q``'s declared range (that of the randomisation and the reset
    options; a 1e-9 slack for values read back from the boat rows):
    ValueError naming ``q`` and the range."""
    one = "a number" if len(shape) == 1 else f"{shape[1]} numbers"
    try:
        values = np.broadcast_to(as_reals(value), shape)
    except (TypeError, ValueError):
        raise ValueError(
            f"{q.name} must be {one} or an array of shape {shape} (one row per boat), got {value!r}"
        ) from None
    bad = ~np.isfinite(values) | (values < q.lo - 1e-9) | (values > q.hi + 1e-9)
    if bad.any():
        q.check(float(values[bad].flat[0]))  # raises the standard message
    return values


def friction_coefficient(reynolds, reynolds_min: float = 1e4) -> np.ndarray:
    """ITTC-1957 C_f = 0.075 / (log10 Rn - 2)^2 at max(Rn, reynolds_min), from
    the kernel function the physics uses.

    Args:
        reynolds: Reynolds numbers, a number or an array (finite, >= 0).
        reynolds_min: the floor, in the range of
            :attr:`boat_gym.config.PhysicsConfig.reynolds_min` ([200, 1e7]:
            the line has a pole at Rn = 100).

    Raises:
        ValueError: naming ``reynolds`` or ``reynolds_min`` and the range.
    """
    lo, hi = _REYNOLDS_MIN_RANGE
    reynolds_min = check_number("reynolds_min", reynolds_min, lo, hi)
    try:
        values = np.atleast_1d(as_reals(reynolds, nested_bools=True))
    except TypeError:
        raise ValueError(
            f"reynolds must be a number or an array of numbers, got {reynolds!r}"
        ) from None
    bad = ~np.isfinite(values) | (values < 0.0)
    if bad.any():
        raise ValueError(f"reynolds must be finite and >= 0, got {float(values[bad].flat[0])!r}")
    backend.init()
    rn = np.ascontiguousarray(values, dtype=backend.real_np())
    out = np.zeros_like(rn)
    F.friction_coefficient_kernel(rn, float(reynolds_min), out)
    return out.astype(np.float64)


#: the range of PhysicsConfig.reynolds_min
_REYNOLDS_MIN_RANGE = tuple(field_meta(PhysicsConfig, "reynolds_min")[k] for k in ("lo", "hi"))

STATE_SIZE = 13
FORCE_NAMES = F.FORCE_NAMES
#: (name, columns of the output row) of each vector World.forces() returns
_FORCE_COLUMNS = tuple((name, F.OUT.slice(field)) for field, name in F.FORCE_FIELDS.items()) + (
    ("total", F.OUT.slice("FORCE")),
    ("torque", F.OUT.slice("TORQUE")),
)


def _quat_from_euler(roll, pitch, yaw) -> np.ndarray:
    """(w, x, y, z) of R = Rz(yaw) Ry(pitch) Rx(roll); angles in rad, arrays broadcast."""
    cr, sr = np.cos(np.asarray(roll) / 2), np.sin(np.asarray(roll) / 2)
    cp, sp = np.cos(np.asarray(pitch) / 2), np.sin(np.asarray(pitch) / 2)
    cy, sy = np.cos(np.asarray(yaw) / 2), np.sin(np.asarray(yaw) / 2)
    return np.stack(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ],
        axis=-1,
    )


# quat_to_matrix: entry k of the flattened R is
# _QBASE[k] + _QSCALE[k] (prod[_QA[k]] + _QSIGN[k] prod[_QB[k]]), prod[4 i + j] = q_i q_j
# (q = w, x, y, z), e.g. R00 = 1 - 2 (y y + z z), R01 = 2 (x y - w z)
_QA = np.array([10, 6, 7, 6, 5, 11, 7, 11, 5])  # yy xy xz xy xx yz xz yz xx
_QB = np.array([15, 3, 2, 3, 15, 1, 2, 1, 10])  # zz wz wy wz zz wx wy wx yy
_QSIGN = np.array([1.0, -1.0, 1.0, 1.0, 1.0, -1.0, -1.0, 1.0, 1.0])
_QSCALE = np.array([-2.0, 2.0, 2.0, 2.0, -2.0, 2.0, 2.0, 2.0, -2.0])
_QBASE = np.array([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0])


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3) of unit quaternions (..., 4) (w, x, y, z)."""
    q = np.asarray(q, dtype=np.float64)
    lead = q.shape[:-1]
    q = q.reshape(-1, 4)
    prod = (q[:, :, None] * q[:, None, :]).reshape(-1, 16)
    r = _QBASE + _QSCALE * (prod[:, _QA] + _QSIGN * prod[:, _QB])
    return r.reshape(lead + (3, 3))


def _state_rows(name: str, value, n: int, width: int) -> np.ndarray:
    """``value`` (numbers: one row or ``(n, width)``) broadcast to ``(n, width)``
    float64, ValueError naming ``name`` otherwise."""
    try:
        return np.broadcast_to(as_reals(value), (n, width))
    except (TypeError, ValueError):
        raise ValueError(
            f"{name} must be {width} numbers or an array of shape ({n}, {width}) "
            f"(one row per boat), got {value!r}"
        ) from None


def _read_only(arr: np.ndarray) -> np.ndarray:
    """A read-only view of ``arr``."""
    view = arr.view()
    view.flags.writeable = False
    return view


def _check_class(name: str, value, cls) -> None:
    """TypeError naming ``name`` and ``cls`` unless ``value`` is a ``cls``."""
    if not isinstance(value, cls):
        raise TypeError(f"{name} must be a {cls.__name__}, got {type(value).__name__} {value!r}")


def check_worlds(world_of_boat, num_boats: int) -> np.ndarray:
    """``world_of_boat`` checked: ``(num_boats,)`` ints >= 0 (ValueError naming it)."""
    wob = check_indices("world_of_boat", world_of_boat, None)
    if np.ndim(world_of_boat) != 1 or wob.shape != (num_boats,):
        raise ValueError(
            f"world_of_boat must have shape ({num_boats},) (one world per boat), "
            f"got {world_of_boat!r}"
        )
    return wob


def _check_water_worlds(water: Water, wob: np.ndarray) -> None:
    """The parts of ``water`` agree with the worlds ``wob`` of the boats: a
    wake's ``boat_world`` is ``wob``; boats on one ambient world (of several)
    are in one world, whose clock it follows."""
    wake_worlds = getattr(water.wake, "boat_world", None)
    if wake_worlds is not None and not np.array_equal(np.asarray(wake_worlds), wob):
        raise ValueError(
            f"world_of_boat {wob.tolist()} and the wake's boat_world "
            f"{np.asarray(wake_worlds).tolist()} disagree: the wake's worlds are the "
            "world's (build the Wake with boat_world=world_of_boat)"
        )
    amb = np.asarray(water.ambient_index_np)
    if water.ambient.num_worlds > 1:
        for a in np.unique(amb):
            on = np.unique(wob[amb == a])
            if on.size > 1:
                raise ValueError(
                    f"boats {np.flatnonzero(amb == a).tolist()} float on ambient world {a} "
                    f"but are in worlds {on.tolist()} (world_of_boat): an ambient world "
                    "follows one world's clock; give them one world, or one shared ambient sea"
                )


class World:
    """B boats (one hull shape) on one water surface.

    Args:
        num_boats: B.
        boat: :class:`BoatConfig` (hull, mass, engine) or a ready :class:`Hull`.
        physics: :class:`PhysicsConfig`.
        water: a :class:`Water` for B boats (default: calm water).
        world_of_boat: ``(B,)`` int, the world (clock, wake particles) each
            boat belongs to; default: one world per boat. A :class:`Wake`
            of ``water`` must have the same worlds (its ``boat_world``), and
            boats on one ambient world of several must share a world (a clock).
        hull: the :class:`Hull` of ``boat`` (a :class:`BoatConfig`) when it
            is built already; default: built from ``boat``. It must be that
            boat's hull: its name and (where the config gives one) its mass
            are the config's, else ValueError. Without ``boat`` the hull
            alone describes the boat (as ``boat=hull``).

    Raises:
        TypeError: ``boat``, ``physics``, ``water`` or ``hull`` of the wrong
            class (named, with the class expected).
        ValueError: a bad ``world_of_boat``, water whose parts disagree
            with it, a hull with malformed arrays or inertia that is not
            symmetric positive definite (:meth:`Hull.check`), or a boat that
            sinks (its mass more than the water its hull displaces).

    :meth:`build` assembles a world, its sea and its wake from one
    :class:`boat_gym.simulator.SimConfig`.
    """

    def __init__(
        self,
        num_boats: int = 1,
        boat: BoatConfig | Hull | None = None,
        physics: PhysicsConfig | None = None,
        water: Water | None = None,
        world_of_boat=None,
        hull: Hull | None = None,
    ) -> None:
        backend.init()
        self.num_boats = B = check_count("num_boats", num_boats)
        physics = PhysicsConfig() if physics is None else physics
        _check_class("physics", physics, PhysicsConfig)
        self.physics = physics
        if boat is not None and not isinstance(boat, (BoatConfig, Hull)):
            raise TypeError(
                f"boat must be a BoatConfig or a Hull, got {type(boat).__name__} {boat!r}"
            )
        if hull is not None:
            _check_class("hull", hull, Hull)
            if isinstance(boat, Hull):
                raise TypeError("give the Hull once: as boat or as hull, not both")
            if boat is None:
                boat = hull
        if water is not None:
            _check_class("water", water, Water)
        if isinstance(boat, Hull):
            boat.check()
            self.boat = BoatConfig(hull=boat.name, mass=boat.mass)
            self.hull = boat
        elif hull is not None:
            hull.check()
            if hull.name != boat.hull or (
                boat.mass is not None and not np.isclose(hull.mass, boat.mass, rtol=1e-12)
            ):
                raise ValueError(
                    f"hull ({hull.name!r}, {hull.mass:g} kg) is not the hull of boat "
                    f"(hull {boat.hull!r}, mass {boat.mass!r} kg): give the boat's own hull "
                    "(boat_gym.simulator.boat_hull(boat)), or the Hull alone as boat"
                )
            self.boat = boat
            self.hull = hull
        else:
            self.boat = boat or BoatConfig()
            self.hull = make_hull(
                self.boat.hull,
                self.boat.hull_params,
                self.boat.mass,
                self.boat.com_offset,
                kg="default" if self.boat.kg is None else self.boat.kg,
                physics_mesh=self.boat.physics_mesh,
            )
        self.water = water if water is not None else Water(B)
        if self.water.num_boats != B:
            raise ValueError(f"water is for {self.water.num_boats} boats, the world has {B}")
        wob = np.arange(B) if world_of_boat is None else check_worlds(world_of_boat, B)
        _check_water_worlds(self.water, wob)
        # hull-window wake maps bound the centre-of-mass shift (set_boat_params)
        self.max_com_shift = self.water.wake.max_com_shift(self.hull.reach)
        self.world_of_boat = wob
        self.num_worlds = int(wob.max()) + 1
        self.time = np.zeros(self.num_worlds)  # s, per world
        self.shared_clock = 0.0  # s, the clock of a shared ambient sea

        real = backend.real()
        # the forces act on the physics mesh (maybe coarser than the render mesh)
        pv, pf = self.hull.physics_mesh
        T, V = len(pf), len(pv)
        self.verts = backend.ndarray(real, (V, 3))
        self.verts.from_numpy(pv.astype(backend.real_np()))
        self.faces = backend.ndarray(ti.i32, (T, 3))
        self.faces.from_numpy(pf.astype(np.int32))
        self._reach = max(self.hull.reach, float(np.linalg.norm(pv, axis=1).max()))  # m
        self.state = backend.ndarray(real, (B, STATE_SIZE))
        self.bp = backend.ndarray(real, (B, F.BP.size))
        self.cfg = backend.ndarray(real, (F.CFG.size,))
        self.scratch = backend.ndarray(real, (B, V, 4))
        self.tribuf = backend.ndarray(real, (B, 2, T, 4))
        self.sub = backend.ndarray(real, (B, 2 * T, F.SUB_W))
        self.nsub = backend.ndarray(ti.i32, (B,))
        self.out = backend.ndarray(real, (B, F.OUT.size))
        # the surface under each hull, sampled once per control step (hull.window)
        self.win = backend.ndarray(real, (B, SW.WINDOW_NODES, SW.WINDOW_NODES, 2))
        self.winmeta = backend.ndarray(real, (B, SW.WINMETA.size))
        self._physics_step = Launcher(F.physics_step)
        self._serial_physics = False
        npr = backend.real_np()
        self._host = np.zeros((B, STATE_SIZE + F.OUT.size), dtype=npr)  # filled by the kernel
        self._controls = np.zeros((B, 2), dtype=npr)  # read by the kernel
        for arr in (
            self.state,
            self.scratch,
            self.tribuf,
            self.sub,
            self.out,
            self.win,
            self.winmeta,
        ):
            arr.fill(0)
        self._parity = 0
        self._all = backend.ndarray(ti.i32, (B,))
        self._all.fill(1)
        self._some = backend.ndarray(ti.i32, (B,))
        self._calm = Water(B)  # flat water for hydrostatic queries
        self._controls_np = np.zeros((B, 2))
        self._write_cfg()
        self.hull.check_floats(self.physics.rho)
        self._floating_mass = self.physics.rho * self.hull.physics_volume  # kg
        self.bp_np = np.zeros((B, F.BP.size))
        self.set_boat_params()
        q0 = np.array([1.0, 0, 0, 0])
        s0 = np.zeros((B, STATE_SIZE))
        s0[:, 3:7] = q0
        self.state.from_numpy(s0.astype(backend.real_np()))
        self._state_np = s0
        self._out_np = np.zeros((B, F.OUT.size))
        self._rotation_of = None  # the host state :meth:`rotation` was computed from
        self._rotation = None
        self._draft_cache: dict[tuple, tuple[float, float]] = {}

    def _boats(self, boats) -> np.ndarray:
        """Boat indices (default all), checked: ints in [0, B - 1]."""
        if boats is None:
            return np.arange(self.num_boats)
        return check_indices("boats", boats, self.num_boats)

    @classmethod
    def build(cls, num_boats: int = 1, sim=None, **layout) -> World:
        """A world of ``num_boats`` boats with its hull, sea and wake, as the
        :class:`boat_gym.simulator.SimConfig` ``sim`` describes them (default:
        sea state 4 with a wake); ``layout``: ``shared_water``, ``shared_ocean``,
        ``world_of_boat``, ``seeds``, ``hull`` of
        :func:`boat_gym.simulator.build_world`."""
        from boat_gym.simulator import build_world

        return build_world(num_boats, sim, **layout)

    # ------------------------------------------------------------------ set-up
    def _write_cfg(self) -> None:
        c = F.constants_row(self.physics, self.hull.area, self._reach)
        self.cfg.from_numpy(c.astype(backend.real_np()))

    @property
    def serial_physics(self) -> bool:
        """Run the physics step's loop over the boats on the calling thread
        (default False: in parallel). For a single boat on the CPU it is
        faster (waking Taichi's thread pool costs more than the boat's step:
        the single env sets it: 12-17% of its step). The same physics, but
        compiled as another loop: float results differ in the last bits from
        the parallel loop's, so runs compare bit for bit only at the same
        setting."""
        return self._serial_physics

    @serial_physics.setter
    def serial_physics(self, value: bool) -> None:
        self._serial_physics = check_flag("serial_physics", value)

    def set_physics(self, physics: PhysicsConfig) -> None:
        """Replace the physics constants (dt, coefficients, switches).

        Everything derived from them follows: the largest floating mass
        (``rho`` times the hull's volume) and the cached
        :meth:`equilibrium_height` (kept per physics). Checked before
        anything changes.

        Raises:
            TypeError: ``physics`` is not a :class:`PhysicsConfig`.
            ValueError: a boat (its ``mass_scale`` applied) would sink in
                water of the new ``rho``: the message names rho and the mass.
        """
        _check_class("physics", physics, PhysicsConfig)
        if physics.rho != self.physics.rho:
            heaviest = float(self.bp_np[:, F.BP.MASS].max()) / self.hull.mass
            name = "mass" if heaviest == 1.0 else "mass_scale"
            try:
                self.hull.check_floats(physics.rho, heaviest, name)
            except ValueError as exc:
                raise ValueError(f"physics: rho = {physics.rho:g} kg/m^3: {exc}") from None
        self.physics = physics
        self._floating_mass = physics.rho * self.hull.physics_volume  # kg
        self._write_cfg()

    def set_boat_params(
        self,
        boats=None,
        mass_scale=1.0,
        com_shift=(0.0, 0.0, 0.0),
        thrust_scale=1.0,
        current=(0.0, 0.0),
    ) -> None:
        """Per-boat parameters, for domain randomisation.

        Args:
            boats: indices (default all).
            mass_scale: factor on the hull's mass and inertia (scalar or per boat).
            com_shift: shift of the centre of mass, body axes, m ((3,) or (n, 3)).
            thrust_scale: factor on the engine's thrust_max.
            current: water current (vx, vy), world, m/s ((2,) or (n, 2)).

        Every value must be a number (not a bool), finite and in the range
        the randomisation and the reset options declare
        (:data:`boat_gym.config.MASS_SCALE`, ``COM_SHIFT`` (each component),
        ``THRUST_SCALE``, ``CURRENT`` (each component)); ``boats`` ints in
        [0, B - 1]; ValueError naming the parameter and the range.
        """
        self._write_boat_params(boats, mass_scale, com_shift, thrust_scale, current)
        self._wake_current()

    def _write_boat_params(self, boats, mass_scale, com_shift, thrust_scale, current) -> None:
        """:meth:`set_boat_params` without telling the wake (for the calm-water
        probes of :meth:`equilibrium_height`, which restore the rows)."""
        idx = self._boats(boats)
        n = len(idx)
        h, bc = self.hull, self.boat
        ms = _boat_values(MASS_SCALE, mass_scale, (n,))
        if np.any(h.mass * ms > self._floating_mass):
            h.check_floats(self.physics.rho, float(ms.max()), "mass_scale")
        dc = _boat_values(COM_SHIFT, com_shift, (n, 3))
        ts = _boat_values(THRUST_SCALE, thrust_scale, (n,))
        cu = _boat_values(CURRENT, current, (n, 2))
        limit = self.max_com_shift
        if limit is not None and np.any(np.linalg.norm(dc, axis=1) > limit + 1e-9):
            raise ValueError(
                f"com_shift must be at most {limit:.3g} m long in this world: its wake "
                "maps are hull windows sized for the largest centre-of-mass shift it was "
                "built for (SimConfig.max_com_shift for World.build / build_world, the "
                "envs' randomization.com_shift_x/y/z ranges, or the wake's "
                "WakeConfig.hull_window: widen it to allow more)"
            )
        inertia = np.empty((n, 3, 3))
        for k in range(n):
            m = h.mass * ms[k]
            d = dc[k]
            inertia[k] = h.inertia * ms[k] + m * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
        rows = F.BP.pack(
            {
                "MASS": h.mass * ms,
                "I": inertia.reshape(n, 9),
                "IINV": np.linalg.inv(inertia).reshape(n, 9),
                "TP": np.broadcast_to(h.thrust_point, (n, 3)),
                "TMAX": bc.thrust_max * ts,
                "REV": np.full(n, bc.reverse_fraction),
                "RUD": np.full(n, bc.rudder_max),
                "CUR": cu,
                "DCOM": dc,
            },
            out=np.zeros((n, F.BP.size)),
        )
        self.bp_np[idx] = rows
        self.bp.from_numpy(self.bp_np.astype(backend.real_np()))

    def _wake_current(self) -> None:
        """Give the wake its worlds' currents: the mean of each world's boats'
        ``current`` (the boats of one sea normally share it); its particles
        drift with it and each hull emits from its velocity through the water
        (:meth:`boat_gym.water.wake.Wake.set_current`; the wake's worlds are
        the world's, checked at construction)."""
        setter = getattr(self.water.wake, "set_current", None)
        if setter is None:
            return
        cur = self.bp_np[:, F.BP.slice("CUR")]
        wob, nw = self.world_of_boat, self.num_worlds
        count = np.maximum(np.bincount(wob, minlength=nw), 1)  # a world without boats: 0
        mean = np.stack([np.bincount(wob, cur[:, k], minlength=nw) for k in range(2)], 1)
        setter(mean / count[:, None])

    def boat_mass(self) -> np.ndarray:
        """``(B,)`` mass of each boat, kg (its ``mass_scale`` applied)."""
        return self.bp_np[:, F.BP.MASS].copy()

    def boat_params(self, boats=None) -> dict[str, np.ndarray]:
        """The per-boat parameters of :meth:`set_boat_params`, by name: ``mass``
        (kg), ``mass_scale``, ``com_shift`` (m, body axes, ``(n, 3)``),
        ``thrust_scale`` and ``current`` (m/s, world, ``(n, 2)``), for
        ``boats`` (default all; ints in [0, B - 1]); copies."""
        idx = self._boats(boats)
        bp = self.bp_np[idx]
        tmax = self.boat.thrust_max
        return {
            "mass": bp[:, F.BP.MASS].copy(),
            "mass_scale": bp[:, F.BP.MASS] / self.hull.mass,
            "com_shift": bp[:, F.BP.slice("DCOM")].copy(),
            "thrust_scale": bp[:, F.BP.TMAX] / tmax if tmax > 0 else np.ones(len(idx)),
            "current": bp[:, F.BP.slice("CUR")].copy(),
        }

    def update_boat_params(self, boats=None, **changes) -> None:
        """:meth:`set_boat_params` for ``boats`` with only the named
        parameters changed (``mass_scale``, ``com_shift``, ``thrust_scale``,
        ``current``); the others keep their present values."""
        allowed = ("mass_scale", "com_shift", "thrust_scale", "current")
        unknown = sorted(set(changes) - set(allowed))
        if unknown:
            raise TypeError(f"update_boat_params got {unknown}; allowed: {list(allowed)}")
        idx = self._boats(boats)
        now = self.boat_params(idx)
        self.set_boat_params(idx, **{k: changes.get(k, now[k]) for k in allowed})

    # ------------------------------------------------------------------ state
    def set_state(
        self, boats, position, orientation=None, velocity=None, angular_velocity=None, evaluate=True
    ):
        """Place boats (indices ``boats``) and clear their force history.

        Args:
            boats: ints in [0, B - 1].
            position: ``(n, 3)`` centre of mass, world, m.
            orientation: ``(n, 4)`` unit quaternions (w, x, y, z) (default level, heading +x).
            velocity: ``(n, 3)`` world, m/s. angular_velocity: ``(n, 3)`` world, rad/s.

        Each may be one row for all the boats. Every value must be finite in
        the simulator's precision and inside the blow-up guard's limits (a
        state the physics would report as blown up at once): each position
        component within 1e9 m, each velocity component below
        ``PhysicsConfig.max_speed``, each angular velocity component below
        1000 rad/s.

        Raises:
            ValueError: naming the argument and the limit.
        """
        idx = self._boats(boats)
        n = len(idx)
        s = np.zeros((n, STATE_SIZE))
        s[:, 0:3] = _state_rows("position", position, n, 3)
        q = np.array([1.0, 0, 0, 0]) if orientation is None else orientation
        q = _state_rows("orientation", q, n, 4)
        if not np.all(np.isfinite(q)):
            raise ValueError(f"orientation quaternions must be finite, got {orientation!r}")
        with np.errstate(over="ignore"):
            norm = np.linalg.norm(q, axis=1, keepdims=True)
        if np.any(norm < 1e-9) or not np.all(np.isfinite(norm)):
            raise ValueError(
                f"orientation quaternions must be non-zero (and finite), got {orientation!r}"
            )
        s[:, 3:7] = q / norm
        if velocity is not None:
            s[:, 7:10] = _state_rows("velocity", velocity, n, 3)
        if angular_velocity is not None:
            s[:, 10:13] = _state_rows("angular_velocity", angular_velocity, n, 3)
        real = backend.real_np()
        with np.errstate(over="ignore", invalid="ignore"):
            cast = s.astype(real)
        # the blow-up guard's limits (dynamics.is_finite_state), compared in
        # the simulator's precision (a float32 overflow reads inf: refused)
        for name, cols, limit, text in (
            ("position", slice(0, 3), 1e9, "1e9 m (the blow-up guard's limit)"),
            (
                "velocity",
                slice(7, 10),
                self.physics.max_speed,
                f"max_speed = {self.physics.max_speed:g} m/s (PhysicsConfig.max_speed, "
                "the blow-up guard's limit)",
            ),
            (
                "angular_velocity",
                slice(10, 13),
                1e3,
                "1000 rad/s (the blow-up guard's limit)",
            ),
        ):
            part = cast[:, cols]
            if not np.all(np.abs(part) < real(limit)):
                bad = float(s[:, cols][~(np.abs(part) < real(limit))].flat[0])
                raise ValueError(
                    f"{name} must be finite with each component below {text} in size, got {bad!r}"
                )
        full = np.zeros((self.num_boats, STATE_SIZE))
        full[idx] = s
        mask = np.zeros(self.num_boats, dtype=np.int32)
        mask[idx] = 1
        F.reset_rows(mask, full.astype(real), self.state, self.tribuf, self.out)
        self._controls_np[idx] = 0.0
        self._controls[:] = self._controls_np
        if evaluate:
            self._evaluate(mask)

    def reset_worlds(self, worlds) -> None:
        """Restart the clocks (and wakes) of some worlds (ints in [0, W - 1])."""
        worlds = check_indices("worlds", worlds, self.num_worlds)
        self.time[worlds] = 0.0
        self.water.wake.reset(worlds)

    def _ambient_times(self, offset: float) -> np.ndarray:
        amb = self.water.ambient
        if amb.num_worlds == 1 and self.num_worlds > 1:
            return np.array([self.shared_clock + offset])
        t = np.zeros(amb.num_worlds)
        # ambient world of each boat follows that boat's world clock
        t[self.water.ambient_index_np] = self.time[self.world_of_boat] + offset
        return t

    def advance_ambient(self, offset: float = 0.0, within: float = 0.0) -> None:
        """Bring the ambient maps to the worlds' clocks plus ``offset`` (s);
        nothing to do when they already hold a time within ``within`` s of
        that (an ocean re-drawn at reset refreshes its maps itself)."""
        amb = self.water.ambient
        t = self._ambient_times(offset)
        held = amb.time
        if np.shape(held) != t.shape or not np.all(np.abs(np.asarray(held) - t) <= within):
            amb.advance(t)

    def ambient_for_render(self) -> None:
        """Bring the ambient maps to the worlds' clocks for a frame, unless
        they already hold a time within half a control step of them: the
        maps of the step just taken (its mid-step time), which the renderer
        draws at the clock by their dh/dt (``Renderer``'s
        ``AMBIENT_EXTRAPOLATION``), the surface the hull read at the step's
        end; this saves an ocean update per rendered step."""
        self.advance_ambient(0.0, within=0.5 * self.physics.control_dt + 1e-9)

    def _run(self, substeps, integrate_on, tau0, parity0, mask=None, water=None) -> None:
        w = water or self.water
        self._physics_step(
            self.state, self.bp, self._controls, self.cfg, self.verts, self.faces,
            w.ambient.maps, float(w.ambient.patch_size), w.ambient_index, w.wake.maps, w.wake.meta,
            self.win, self.winmeta, self.scratch, self.tribuf, self.sub, self.out, self.nsub, self._host,
            self._all if mask is None else mask, substeps, parity0, tau0, integrate_on,
            self._serial_physics,
        )  # fmt: skip
        host = self._host.astype(np.float64)
        self._state_np = host[:, :STATE_SIZE]
        self._out_np = host[:, STATE_SIZE:]

    def evaluate(self) -> None:
        """Recompute forces and diagnostics at the current state without moving
        the boats. The slamming history then holds the current state, and the
        slamming force (an impact force, from the change since the last step)
        is reported as zero."""
        self._evaluate()

    def _evaluate(self, mask: np.ndarray | None = None, calm: bool = False) -> None:
        """Forces at the current state of the boats in ``mask`` (default all),
        without moving them; their slamming history is set to the current
        state (the previous-step buffer), other boats are untouched."""
        if not calm:
            self.advance_ambient(0.0)
        m = None
        if mask is not None and not np.all(mask):
            self._some.from_numpy(np.asarray(mask, dtype=np.int32))
            m = self._some
        # write the evaluation into the slot the next step reads as its history
        self._run(1, 0, 0.0, (self._parity + 1) % 2, mask=m, water=self._calm if calm else None)

    # ------------------------------------------------------------------ step
    def set_controls(self, throttle, rudder) -> None:
        """Engine commands in [-1, 1] per boat (throttle: forward +, reverse -;
        rudder: + turns the bow to port), each a number or a ``(B,)`` array.
        As the envs' actions: a value outside [-1, 1] is clipped to it, a
        non-finite one refused. Slew-rate limits of the boat config apply.

        Raises:
            ValueError: ``throttle`` or ``rudder`` not a real number (a bool,
                None, a string) or an array of another shape, or not finite
                (named, with the shape expected).
        """
        B = self.num_boats
        cmd = np.empty((B, 2))
        for k, (name, value) in enumerate((("throttle", throttle), ("rudder", rudder))):
            if not is_real(value):
                try:
                    a = as_reals(value)
                    shape_ok = a.ndim <= 1 and a.size in (1, B)
                except TypeError:
                    shape_ok = False
                if not shape_ok:
                    raise ValueError(
                        f"{name} must be a number in [-1, 1] or an array of shape ({B},) "
                        f"(one per boat), got {value!r}"
                    )
            cmd[:, k] = value  # broadcasts a scalar or a (B,) array
        if not np.isfinite(cmd).all():
            raise ValueError(
                f"throttle and rudder must be finite, got throttle {throttle!r}, rudder {rudder!r}"
            )
        # np.clip, without its wrapper's overhead on small arrays
        np.minimum(np.maximum(cmd, -1.0, out=cmd), 1.0, out=cmd)
        dt = self.physics.control_dt
        for k, rate in enumerate((self.boat.throttle_rate, self.boat.rudder_rate)):
            if rate > 0:
                prev = self._controls_np[:, k]
                step = np.minimum(np.maximum(cmd[:, k] - prev, -rate * dt), rate * dt)
                cmd[:, k] = prev + step
        self._controls_np = cmd
        self._controls[:] = cmd

    def step(self) -> None:
        """Advance every boat by one control step (``physics.control_dt`` s)."""
        p = self.physics
        T = p.control_dt
        self.advance_ambient(T / 2)
        self._run(p.substeps, 1, -T / 2, self._parity)
        self._parity = (self._parity + p.substeps) % 2
        self.time += T
        self.shared_clock += T
        # the wake copies the times it keeps
        self.water.wake.step(self.time, T, self.state, self.sub, self.nsub)

    # ------------------------------------------------------------------ hydrostatics
    def equilibrium_height(self, mass_scale: float = 1.0) -> tuple[float, float]:
        """Height of the centre of mass above calm water at which the level boat
        floats, and the waterplane area there: ``(z_eq in m, A_wp in m^2)``.
        Found by bisection on the buoyancy of boat 0 in flat water (restores
        nothing: call before placing the boats); cached per ``mass_scale``
        and physics (:meth:`set_physics` may change ``rho``)."""
        key = (round(float(mass_scale), 6), self.physics)
        if key in self._draft_cache:
            return self._draft_cache[key]
        saved_phys = self.physics
        self.set_physics(saved_phys.replace(viscous=False, pressure_drag=False, slamming=False))
        saved_bp = self.bp_np.copy()
        self._write_boat_params(None, mass_scale, (0.0, 0.0, 0.0), 1.0, (0.0, 0.0))
        weight = self.hull.mass * mass_scale * self.physics.gravity
        zmin = float(self.hull.vertices[:, 2].min())
        zmax = float(self.hull.vertices[:, 2].max())
        lo, hi = -zmax, -zmin  # CoM heights: fully submerged .. just touching
        all_boats = np.arange(self.num_boats)

        def lift(z: float) -> float:
            self.set_state(all_boats, (0.0, 0.0, z), evaluate=False)
            self._evaluate(calm=True)
            return float(self._out_np[0, F.OUT.BUOY + 2])

        for _ in range(40):
            mid = 0.5 * (lo + hi)
            if lift(mid) > weight:
                lo = mid
            else:
                hi = mid
        z_eq = 0.5 * (lo + hi)
        dz = 1e-3 * (zmax - zmin)
        a_wp = (lift(z_eq - dz) - lift(z_eq + dz)) / (
            2 * dz * self.physics.rho * self.physics.gravity
        )
        self.set_physics(saved_phys)
        self.bp_np = saved_bp
        self.bp.from_numpy(saved_bp.astype(backend.real_np()))
        self._draft_cache[key] = (z_eq, a_wp)
        return z_eq, a_wp

    def equilibrium_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Calm-water equilibrium of each boat (its own mass and centre of
        mass), heading +x: ``(z (B,) m, orientation (B, 4))`` - the height of
        the centre of mass and the quaternion of its heel and trim. Restores
        the state (:func:`boat_gym.hydrostatics.equilibrium_pose`)."""
        pose = hydrostatics.equilibrium_pose(self)
        return pose[:, 0].copy(), hydrostatics.pose_quaternion(pose[:, 1], pose[:, 2])

    def metacentric_height(self) -> np.ndarray:
        """``(B, 2)`` transverse and longitudinal metacentric heights GM_T,
        GM_L (m) of each boat at its calm-water equilibrium: the roll and
        pitch stiffness with heave free over m g (``KB + BM - KG`` for a
        wall-sided hull). Positive: the boat rights itself. Restores the
        state (:func:`boat_gym.hydrostatics.metacentric_heights`)."""
        return hydrostatics.metacentric_heights(self)

    # ------------------------------------------------------------------ accessors
    # The accessors return read-only views of the host copies (copy to
    # modify): writing into them would change what the world reports (its
    # energy, its forces) without changing the simulation.
    @property
    def state_np(self) -> np.ndarray:
        """``(B, 13)`` host copy of the state after the last step (read-only)."""
        return _read_only(self._state_np)

    def position(self) -> np.ndarray:
        """``(B, 3)`` centre of mass, world, m (read-only)."""
        return _read_only(self._state_np[:, 0:3])

    def orientation(self) -> np.ndarray:
        """``(B, 4)`` unit quaternion (w, x, y, z), body -> world (read-only)."""
        return _read_only(self._state_np[:, 3:7])

    def velocity(self) -> np.ndarray:
        """``(B, 3)`` linear velocity of the centre of mass, world, m/s (read-only)."""
        return _read_only(self._state_np[:, 7:10])

    def angular_velocity(self) -> np.ndarray:
        """``(B, 3)`` angular velocity, world frame, rad/s (read-only)."""
        return _read_only(self._state_np[:, 10:13])

    def rotation(self) -> np.ndarray:
        """``(B, 3, 3)`` body -> world rotation matrices, computed once per
        state and shared by the callers: read-only (copy to modify)."""
        src = self._state_np
        if self._rotation_of is not src:
            self._rotation = quat_to_matrix(src[:, 3:7])
            self._rotation.flags.writeable = False
            self._rotation_of = src
        return self._rotation

    def forces(self) -> dict[str, np.ndarray]:
        """World-frame forces on each boat averaged over the last control step,
        N, ``(B, 3)`` each: buoyancy, viscous, pressure, slamming, thrust, gravity,
        crossflow (zero unless ``PhysicsConfig.crossflow_drag`` > 0), transom
        (zero unless ``PhysicsConfig.transom_drag`` > 0), plus
        ``total`` and ``torque`` (N m, about the centre of mass); read-only.
        A blown-up boat (:meth:`blown_up`) reads zero here and in the other
        diagnostics until it is reset."""
        o = self._out_np
        return {name: _read_only(o[:, cols]) for name, cols in _FORCE_COLUMNS}

    def submerged_volume(self) -> np.ndarray:
        """``(B,)`` submerged volume at the last substep, m^3 (read-only)."""
        return _read_only(self._out_np[:, F.OUT.VOLUME])

    def wetted_area(self) -> np.ndarray:
        """``(B,)`` wetted hull area, m^2 (read-only)."""
        return _read_only(self._out_np[:, F.OUT.WETTED])

    def waterline_length(self) -> np.ndarray:
        """``(B,)`` length of the submerged part along the hull's x axis, m (read-only)."""
        return _read_only(self._out_np[:, F.OUT.LWL])

    def friction_coefficient(self) -> np.ndarray:
        """``(B,)`` ITTC-1957 C_f used in the last substep (read-only)."""
        return _read_only(self._out_np[:, F.OUT.CF])

    def propeller_submerged(self) -> np.ndarray:
        """``(B,)`` bool: the thrust point was under water in the last substep."""
        return self._out_np[:, F.OUT.PROP] > 0.5

    def blown_up(self) -> np.ndarray:
        """``(B,)`` bool: the physics produced a non-finite or runaway state;
        the boat is frozen at its last finite state until it is reset, its
        forces and diagnostics reading zero."""
        return self._out_np[:, F.OUT.STATUS] > 0.5

    def controls_applied(self) -> np.ndarray:
        """``(B, 2)`` throttle and rudder after the slew-rate limits."""
        return self._controls_np.copy()

    def mechanical_energy(self) -> np.ndarray:
        """``(B,)`` kinetic + gravitational + hydrostatic energy, J, in calm
        water at z = 0: ``1/2 m v^2 + 1/2 w.Iw + m g z - rho g int_sub z dV``."""
        s = self._state_np
        m = self.bp_np[:, F.BP.MASS]
        R = self.rotation()
        inertia = self.bp_np[:, F.BP.slice("I")].reshape(-1, 3, 3)
        w_body = np.einsum("bji,bj->bi", R, s[:, 10:13])
        ke = 0.5 * m * np.sum(s[:, 7:10] ** 2, axis=1) + 0.5 * np.einsum(
            "bi,bij,bj->b", w_body, inertia, w_body
        )
        g = self.physics.gravity
        return ke + m * g * s[:, 2] - self.physics.rho * g * self._out_np[:, F.OUT.HPOT]

    def triangle_forces(self) -> np.ndarray:
        """``(B, 2T, 6)`` viscous and pressure-drag force (N, world) on each
        submerged triangle of the last substep (rows past the count are zero)."""
        out = backend.ndarray(backend.real(), (self.num_boats, self.sub.shape[1], 6))
        out.fill(0)
        cf = np.ascontiguousarray(self._out_np[:, F.OUT.CF], dtype=backend.real_np())
        F.triangle_forces_kernel(self.sub, self.nsub, self.state, self.bp, self.cfg, cf, out)
        return out.to_numpy().astype(np.float64)

    def submerged_triangles(self, boat: int = 0) -> np.ndarray:
        """``(n, 12)`` submerged triangles of one boat at the last substep (see
        :mod:`boat_gym.hull.forces`)."""
        n = int(self._out_np[boat, F.OUT.NSUB])
        return self.sub.to_numpy()[boat, :n].astype(np.float64)

    def surface_height(self, points) -> np.ndarray:
        """Total surface height z (m) at world (x, y) points, ``(B, K)``
        (the wake from its full map around each boat, see ``Wake.view``;
        a one-off map: the steps go on compacting only the particles their
        hull windows need)."""
        self.advance_ambient(0.0)
        wake_maps = self.water.wake.view(self.state, keep=False)
        return self.water.height(points, wake_maps=wake_maps)
