"""The validation report: each physical check with its expected value, the
measured value, the tolerance and a verdict.

Every check is a function ``check_*(quick: bool) -> list[Check]`` that builds
its own :class:`~boat_gym.world.World` (or ocean) through the public API and
measures what a user would see. ``quick=True`` runs a shorter version (fewer
time steps, fewer refinements) with the same tolerance; the test suite runs
the quick versions (``tests/test_validation.py``), ``benchmarks/validate.py``
the full ones and writes the table into ``docs/physics.md``.

Tolerances are relative (``rel``) or absolute (``abs``) as each row says.
Rows of kind ``"plausibility"`` compare the default motorboat's manoeuvring
with criteria written for ships (IMO MSC.137(76)); they are reported with
their verdict but describe a small, fast, lightly damped planing craft, not a
model error.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np

from boat_gym.config import GRAVITY, PhysicsConfig

__all__ = ["Check", "CHECKS", "run", "markdown_table", "torque_free_spin"]

RHO, G = PhysicsConfig().rho, GRAVITY
BOX = dict(length=4.0, beam=2.0, depth=1.0)
BOX_MASS = 2000.0


@dataclass
class Check:
    """One row of the report.

    name: short id; quantity: what is compared (with its unit);
    expected / measured: values (floats); tolerance: allowed deviation;
    mode: ``"rel"`` (|m - e| <= tol |e|), ``"abs"`` (|m - e| <= tol),
    ``"max"`` (m <= e, tolerance unused) or ``"min"`` (m >= e);
    kind: ``"check"`` (a model property) or ``"plausibility"``.
    """

    name: str
    quantity: str
    expected: float
    measured: float
    tolerance: float
    mode: str = "rel"
    kind: str = "check"
    note: str = ""

    @property
    def passed(self) -> bool:
        m, e, t = self.measured, self.expected, self.tolerance
        if not math.isfinite(m):
            return False
        if self.mode == "rel":
            return abs(m - e) <= t * abs(e)
        if self.mode == "abs":
            return abs(m - e) <= t
        if self.mode == "max":
            return m <= e
        if self.mode == "min":
            return m >= e
        raise ValueError(f"unknown mode {self.mode!r}")

    @property
    def verdict(self) -> str:
        return "pass" if self.passed else "FAIL"

    def tolerance_text(self) -> str:
        if self.mode == "rel":
            return f"{self.tolerance:.3g} rel"
        if self.mode == "abs":
            return f"{self.tolerance:.3g} abs"
        return "<= expected" if self.mode == "max" else ">= expected"

    def to_dict(self) -> dict:
        d = asdict(self)
        d["verdict"] = self.verdict
        return d


# ------------------------------------------------------------------ builders
def _world(hull="box", hull_params=None, mass=None, physics=None, water=None, **boat):
    from boat_gym.config import BoatConfig, PhysicsConfig
    from boat_gym.world import World

    if hull == "box" and hull_params is None:
        hull_params = dict(BOX)
        mass = BOX_MASS if mass is None else mass
    cfg = BoatConfig(hull=hull, hull_params=hull_params or {}, mass=mass, **boat)
    return World(1, cfg, physics or PhysicsConfig(), water=water)


def _still(**kw):
    from boat_gym.config import PhysicsConfig

    return PhysicsConfig(viscous=False, pressure_drag=False, slamming=False, **kw)


def _box_keel_to_com(w) -> float:
    """KG of the uniform-solid box, m: its centre of mass above the keel,
    ``depth / 2`` (closed form, not the code's mass properties: an error in
    those shows in the checks that use it)."""
    return BOX["depth"] / 2


def _box_gm(w, mass=BOX_MASS) -> tuple[float, float]:
    """Transverse GM and draft of the box hull of ``w`` (wall-sided, upright)."""
    L, B = BOX["length"], BOX["beam"]
    t = mass / (RHO * L * B)
    kb = t / 2
    bm = B**2 / (12 * t)
    return kb + bm - _box_keel_to_com(w), t


def _crossing_period(x: np.ndarray, dt: float) -> float:
    up = np.where((x[:-1] < 0) & (x[1:] >= 0))[0]
    if len(up) < 2:
        return float("nan")
    t = (up + (-x[up] / (x[up + 1] - x[up]))) * dt
    return float(np.mean(np.diff(t)))


def _euler(w) -> np.ndarray:
    from boat_gym.envs.base import euler_from_quat

    return euler_from_quat(w.orientation()[0])


# ------------------------------------------------------------------ hydrostatics
def check_hydrostatics(quick: bool) -> list[Check]:
    """Submerged volume and buoyancy of a box at drafts, heel and trim against
    L B (D/2 - z / R_zz) (the waterplane cuts the side walls only)."""
    from boat_gym.world import _quat_from_euler

    w = _world()
    L, B, D = BOX["length"], BOX["beam"], BOX["depth"]
    errs = []
    for z, heel, trim in [(0.0, 0, 0), (0.2, 0, 0), (0.1, 10, 0), (0.0, 0, 5), (-0.1, 12, -4)]:
        q = _quat_from_euler(math.radians(heel), math.radians(trim), 0.3)
        w.set_state([0], (1.0, -2.0, z), q)
        v = L * B * (D / 2 - z / w.rotation()[0][2, 2])
        errs.append(abs(w.submerged_volume()[0] / v - 1))
        errs.append(abs(w.forces()["buoyancy"][0][2] / (RHO * G * v) - 1))
    return [
        Check(
            "hydrostatics",
            "box volume and buoyancy at 5 poses, worst relative error",
            0.0,
            float(max(errs)),
            1e-4,
            "abs",
        )
    ]


def check_draft(quick: bool) -> list[Check]:
    """Equilibrium draft of the box: m / (rho L B)."""
    w = _world()
    z_eq, a_wp = w.equilibrium_height()
    # the CoM sits z_eq above the water; the keel is KG below the CoM
    measured = _box_keel_to_com(w) - z_eq
    L, B = BOX["length"], BOX["beam"]
    return [
        Check("draft", "box draft, m", BOX_MASS / (RHO * L * B), measured, 1e-3),
        Check("waterplane", "box waterplane area, m^2", L * B, a_wp, 1e-3),
    ]


def check_heave_period(quick: bool) -> list[Check]:
    """Undamped small heave of the box: 2 pi sqrt(m / (rho g A_wp)) (no added mass)."""
    w = _world(physics=_still())
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq - 0.02))
    steps = int((8.0 if quick else 16.0) / w.physics.control_dt)
    z = []
    for _ in range(steps):
        w.step()
        z.append(w.position()[0, 2] - z_eq)
    L, B = BOX["length"], BOX["beam"]
    expected = 2 * math.pi * math.sqrt(BOX_MASS / (RHO * G * L * B))
    return [
        Check(
            "heave_period",
            "box heave period, s",
            expected,
            _crossing_period(np.array(z), w.physics.control_dt),
            0.03,
        )
    ]


def check_roll_period(quick: bool) -> list[Check]:
    """Undamped small roll of the box: 2 pi sqrt(I_xx / (m g GM)) (no added
    inertia; I_xx = m (B^2 + D^2) / 12 and GM of the uniform solid, closed forms)."""
    from boat_gym.world import _quat_from_euler

    w = _world(physics=_still())
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq), _quat_from_euler(math.radians(3.0), 0.0, 0.0))
    steps = int((8.0 if quick else 16.0) / w.physics.control_dt)
    roll = []
    for _ in range(steps):
        w.step()
        roll.append(_euler(w)[0])
    gm, _ = _box_gm(w)
    ixx = BOX_MASS * (BOX["beam"] ** 2 + BOX["depth"] ** 2) / 12  # uniform solid, closed form
    expected = 2 * math.pi * math.sqrt(ixx / (BOX_MASS * G * gm))
    return [
        Check(
            "roll_period",
            "box roll period, s",
            expected,
            _crossing_period(np.array(roll), w.physics.control_dt),
            0.03,
        )
    ]


def _righting_arm(w, heel: float, draft: float) -> float:
    """GZ (m) of the box heeled by ``heel`` rad about the centre of its
    waterplane (which keeps the displacement of a wall-sided hull)."""
    from boat_gym.world import _quat_from_euler, quat_to_matrix

    q = _quat_from_euler(heel, 0.0, 0.0)

    Rm = quat_to_matrix(q)
    g_above_wl = _box_keel_to_com(w) - draft  # CoM above the waterplane centre, m
    pos = Rm @ np.array([0.0, 0.0, g_above_wl])
    w.set_state([0], pos, q)
    return -float(w.forces()["torque"][0][0]) / (w.hull.mass * G)


def check_gm_and_righting(quick: bool) -> list[Check]:
    """Transverse GM of the box from the righting moment at 1 degree, against
    KB + BM - KG; GZ at 10 degrees against the wall-sided formula
    sin(phi) (GM + BM tan^2(phi) / 2)."""
    w = _world(physics=_still())
    gm, draft = _box_gm(w)
    bm = BOX["beam"] ** 2 / (12 * draft)
    phi1 = math.radians(1.0)
    gm_measured = _righting_arm(w, phi1, draft) / math.sin(phi1)
    rows = [Check("gm", "box transverse GM from the righting moment, m", gm, gm_measured, 0.01)]
    gm_of = getattr(w, "metacentric_height", None)
    if gm_of is not None:
        rows.append(Check("gm_report", "box GM reported by World, m", gm, _gm_value(gm_of()), 0.02))
    phi = math.radians(10.0)
    gz = math.sin(phi) * (gm + 0.5 * bm * math.tan(phi) ** 2)
    rows.append(
        Check("righting", "box GZ at 10 deg heel, m", gz, _righting_arm(w, phi, draft), 0.01)
    )
    return rows


def _gm_value(value) -> float:
    """The transverse GM of boat 0 from whatever World.metacentric_height returns."""
    if isinstance(value, dict):
        value = value.get("transverse", next(iter(value.values())))
    arr = np.atleast_1d(np.asarray(value, dtype=np.float64))
    return float(arr.ravel()[0])


def check_built_in_hulls_gm(quick: bool) -> list[Check]:
    """Every built-in hull at its default loading is stable (GM > 0)."""
    rows = []
    for hull in ("box", "wigley", "motorboat"):
        w = _world(hull=hull, hull_params={} if hull != "box" else None, physics=_still())
        gm_of = getattr(w, "metacentric_height", None)
        if gm_of is not None:
            gm = _gm_value(gm_of())
        else:  # from the righting moment at 1 degree about the level equilibrium
            from boat_gym.world import _quat_from_euler

            z_eq, _ = w.equilibrium_height()
            phi = math.radians(1.0)
            w.set_state([0], (0.0, 0.0, z_eq), _quat_from_euler(phi, 0.0, 0.0))
            gm = -float(w.forces()["torque"][0][0]) / (w.hull.mass * G * math.sin(phi))
        rows.append(Check(f"gm_{hull}", f"{hull} transverse GM, m (> 0)", 0.0, gm, 0.0, "min"))
    return rows


def check_ittc(quick: bool) -> list[Check]:
    """ITTC-1957 C_f at Rn = 1e6 .. 1e9 against the line's reference values."""
    from boat_gym.world import friction_coefficient

    ref = {1e6: 0.0046875, 1e7: 0.0030, 1e8: 0.0020833, 1e9: 0.0015306}
    cf = friction_coefficient(np.array(list(ref)))
    err = float(np.max(np.abs(cf / np.array(list(ref.values())) - 1)))
    return [Check("ittc1957", "C_f at Rn 1e6..1e9, worst relative error", 0.0, err, 1e-4, "abs")]


# ------------------------------------------------------------------ at rest
def _rest_world(hull: str, **kw):
    """A boat at its calm-water equilibrium pose (height, heel and trim), at rest."""
    w = _world(hull=hull, hull_params=None if hull == "box" else kw.pop("hull_params", {}), **kw)
    z_eq, q_eq = w.equilibrium_pose()
    w.set_state([0], (0.0, 0.0, float(z_eq[0])), q_eq[0])
    return w


def check_static_yaw_torque(quick: bool) -> list[Check]:
    """Hydrostatic yaw torque of each built-in hull floating level at rest in
    calm water (a pressure field symmetric about the vertical gives none):
    below 1e-4 m g L."""
    rows = []
    for hull in ("box", "wigley", "motorboat"):
        w = _rest_world(hull)
        scale = w.hull.mass * G * w.hull.length
        tz = abs(float(w.forces()["torque"][0][2]))
        rows.append(
            Check(
                f"yaw_torque_{hull}",
                f"{hull} static yaw torque / (m g L)",
                1e-4,
                tz / scale,
                0,
                "max",
            )
        )
    return rows


def check_energy_from_rest(quick: bool) -> list[Check]:
    """A box and the motorboat left at rest at their equilibrium pose in calm
    water, engine off, every force on: the yaw rate stays below 1e-4 rad/s
    and the mechanical energy does not grow (by more than 1e-6 m g L); the
    motorboat released level, off its trim, loses energy."""
    rows = []
    seconds = 30.0 if quick else 120.0
    for hull in ("box", "motorboat"):
        w = _rest_world(hull)
        w.evaluate()
        e0 = float(w.mechanical_energy()[0])
        emax, rmax = e0, 0.0
        for _ in range(int(seconds / w.physics.control_dt)):
            w.step()
            emax = max(emax, float(w.mechanical_energy()[0]))
            rmax = max(rmax, abs(float(w.angular_velocity()[0, 2])))
        scale = w.hull.mass * G * w.hull.length
        rows.append(
            Check(
                f"rest_yaw_{hull}",
                f"{hull} |yaw rate| over {seconds:.0f} s at rest, rad/s",
                1e-4,
                rmax,
                0,
                "max",
            )
        )
        rows.append(
            Check(
                f"rest_energy_{hull}",
                f"{hull} energy gained over {seconds:.0f} s at rest / (m g L)",
                1e-6,
                (emax - e0) / scale,
                0,
                "max",
            )
        )
    # released level, off its trim: the boat pitches into its pose and the drag
    # damps it; the energy at the end is below the start (semi-implicit Euler's
    # bounded energy error is O(dt) on the way)
    w = _world(hull="motorboat")
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq))
    w.evaluate()
    e0 = float(w.mechanical_energy()[0])
    tail = []
    n = int(seconds / w.physics.control_dt)
    for i in range(n):
        w.step()
        if i >= n - int(5.0 / w.physics.control_dt):
            tail.append(float(w.mechanical_energy()[0]))
    scale = w.hull.mass * G * w.hull.length
    rows.append(
        Check(
            "release_energy_motorboat",
            "motorboat released level (off trim): energy change over the last 5 s / (m g L) (<= 0)",
            0.0,
            (float(np.mean(tail)) - e0) / scale,
            0,
            "max",
        )
    )
    return rows


# ------------------------------------------------------------------ rigid body
def torque_free_spin(dt: float = 0.025, seconds: float = 10.0) -> dict:
    """A 4 x 2 x 2 m box (symmetric about its x axis, I_xx = m (B^2 + D^2) /
    12, I_yy = I_zz = m (L^2 + D^2) / 12) spun at (2, 0.2, 0) rad/s in the
    air (gravity 1e-9 m/s^2) for ``seconds`` at the physics step ``dt``
    (0.1 s control steps). Returns ``rate`` (the precession rate of its
    body-frame angular velocity, fitted, rad/s) beside Euler's
    ``expected_rate`` = (I_xx - I_yy) / I_yy * omega_x, ``drift`` (the
    relative change of its world-frame angular momentum), ``energy_gain``
    (the largest relative gain of its rotational energy), the closed-form
    ``inertia`` and the hull's own (``hull_inertia``), kg m^2."""
    from boat_gym.config import BoatConfig, PhysicsConfig
    from boat_gym.world import World

    length, beam, depth = 4.0, 2.0, 2.0
    w = World(1, BoatConfig(hull="box", hull_params=dict(length=length, beam=beam, depth=depth),
                            mass=BOX_MASS))  # fmt: skip
    w.set_physics(PhysicsConfig(gravity=1e-9, dt=dt, substeps=int(round(0.1 / dt))))
    ixx = BOX_MASS * (beam**2 + depth**2) / 12
    iyy = BOX_MASS * (length**2 + depth**2) / 12
    inertia = np.diag([ixx, iyy, iyy])
    omega_x = 2.0
    w.set_state([0], (0.0, 0.0, 1000.0), angular_velocity=(omega_x, 0.2, 0.0))

    def body():
        R = w.rotation()[0]
        return R.T @ w.angular_velocity()[0], R

    wb, R = body()
    l0 = R @ inertia @ wb
    k0 = 0.5 * wb @ inertia @ wb
    kmax, angles, times = k0, [], []
    for k in range(int(round(seconds / w.physics.control_dt))):
        w.step()
        wb, R = body()
        angles.append(math.atan2(wb[2], wb[1]))
        times.append((k + 1) * w.physics.control_dt)
        kmax = max(kmax, 0.5 * wb @ inertia @ wb)
    return {
        "rate": float(np.polyfit(times, np.unwrap(angles), 1)[0]),
        "expected_rate": (ixx - iyy) / iyy * omega_x,
        "drift": float(np.linalg.norm(R @ inertia @ wb - l0) / np.linalg.norm(l0)),
        "energy_gain": float((kmax - k0) / k0),
        "inertia": inertia,
        "hull_inertia": np.array(w.hull.inertia),
    }


def check_rigid_body(quick: bool) -> list[Check]:
    """Torque-free rotation (Euler's equations) at the default physics step
    (:func:`torque_free_spin`): the body-frame angular velocity of the
    symmetric box precesses about x at lambda = (I_xx - I_yy) / I_yy *
    omega_x (-1.2 rad/s); the world-frame angular momentum is conserved and
    the rotational energy never grows (the implicit gyroscopic step loses a
    little of both, O(dt))."""
    seconds = 5.0 if quick else 10.0
    spin = torque_free_spin(seconds=seconds)
    return [
        Check(
            "precession",
            "torque-free symmetric box: precession rate of the body-frame angular velocity, rad/s",
            spin["expected_rate"],
            spin["rate"],
            0.01,
        ),
        Check(
            "angular_momentum",
            f"torque-free box: world-frame angular momentum change over {seconds:.0f} s, relative",
            0.02,
            spin["drift"],
            0,
            "max",
        ),
        Check(
            "rotational_energy",
            f"torque-free box: rotational energy gained over {seconds:.0f} s, relative",
            1e-6,
            spin["energy_gain"],
            0,
            "max",
        ),
    ]


# ------------------------------------------------------------------ running
def _run_straight(physics, seconds: float, throttle: float = 1.0):
    """The default motorboat in calm water at full throttle: (speed history
    m/s, the world)."""
    w = _world(hull="motorboat", physics=physics)
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq))
    speeds = []
    for _ in range(int(round(seconds / w.physics.control_dt))):
        w.set_controls(throttle, 0.0)
        w.step()
        speeds.append(float(np.linalg.norm(w.velocity()[0, :2])))
    return np.array(speeds), w


def check_top_speed_dt(quick: bool) -> list[Check]:
    """Top speed of the default motorboat at full throttle in calm water for
    physics steps dt = 0.04 .. 0.005 s (same 0.2 s control step): the spread
    within 2% of the mean; and in steady running the slamming force is under
    5% of the drag."""
    from boat_gym.config import PhysicsConfig

    dts = (0.04, 0.02, 0.01) if quick else (0.04, 0.02, 0.01, 0.005)
    seconds = 40.0 if quick else 60.0
    tops, shares = [], []
    for dt in dts:
        phys = PhysicsConfig(dt=dt, substeps=int(round(0.2 / dt)))
        v, w = _run_straight(phys, seconds)
        n = int(10.0 / w.physics.control_dt)
        tops.append(float(np.mean(v[-n:])))
        f = w.forces()
        u = w.velocity()[0] / max(np.linalg.norm(w.velocity()[0]), 1e-9)
        drag = -float(np.dot(f["viscous"][0] + f["pressure"][0], u))
        shares.append(abs(float(np.dot(f["slamming"][0], u))) / max(drag, 1e-9))
    tops = np.array(tops)
    spread = float((tops.max() - tops.min()) / tops.mean())
    dt_text = "/".join(f"{d:g}" for d in dts)
    return [
        Check(
            "top_speed_dt",
            f"motorboat top speed spread over dt = {dt_text} s (speeds "
            + ", ".join(f"{t:.2f}" for t in tops)
            + " m/s), relative",
            0.02,
            spread,
            0,
            "max",
        ),
        Check(
            "slamming_share",
            "steady running: slamming force / drag, worst dt",
            0.05,
            float(max(shares)),
            0,
            "max",
        ),
    ]


def check_slamming_spike(quick: bool) -> list[Check]:
    """A box dropped from 1 m above its floating height: the peak upward
    slamming force at dt = 0.02, 0.01 (and 0.005) s agrees within 10%."""
    from boat_gym.config import PhysicsConfig

    dts = (0.02, 0.01) if quick else (0.02, 0.01, 0.005)
    peaks = []
    for dt in dts:
        w = _world(physics=PhysicsConfig(dt=dt, substeps=1))
        z_eq, _ = w.equilibrium_height()
        w.set_state([0], (0.0, 0.0, z_eq + 1.0))
        peak = 0.0
        for _ in range(int(round(1.5 / dt))):
            w.step()
            peak = max(peak, float(w.forces()["slamming"][0][2]))
        peaks.append(peak)
    peaks = np.array(peaks)
    spread = float((peaks.max() - peaks.min()) / max(peaks.mean(), 1e-9))
    weight = BOX_MASS * G
    return [
        Check(
            "slam_spike_dt",
            "1 m drop: peak slamming force spread over dt (peaks "
            + ", ".join(f"{p / weight:.2f}" for p in peaks)
            + " m g), relative",
            0.10,
            spread,
            0,
            "max",
        ),
        Check(
            "slam_spike",
            "1 m drop: peak slamming force / (m g) (> 0.5)",
            0.5,
            float(peaks.min() / weight),
            0,
            "min",
        ),
    ]


# ------------------------------------------------------------------ waves
def check_dispersion(quick: bool) -> list[Check]:
    """A single deep-water mode moves at sqrt(g / k)."""
    from boat_gym.water.ocean import Ocean

    n, patch, nx, ny, amp = 64, 100.0, 3, -2, 0.8
    h0 = np.zeros((n, n), complex)
    h0[nx % n, ny % n] = amp / 2
    sea = Ocean.from_spectrum(h0, patch_size=patch, choppiness=0.0)
    kv = 2 * np.pi * np.array([nx, ny]) / patch
    k = float(np.linalg.norm(kv))
    g = sea.grid_points()
    x, y = g[..., 0], g[..., 1]

    def phase(t):
        sea.advance(t)
        h = sea.height_map(0).astype(np.float64)
        return np.angle(np.sum(h * np.exp(-1j * (kv[0] * x + kv[1] * y))))

    dphi = (phase(6.0) - phase(5.0) + np.pi) % (2 * np.pi) - np.pi
    return [Check("dispersion", "phase speed of one mode, m/s", math.sqrt(G / k), -dphi / k, 0.01)]


def check_hs(quick: bool) -> list[Check]:
    """4 std of the surface height where hulls sample it (random points,
    through the same interpolation and choppy inversion) at the envs' default
    ocean settings, against the sea-state code's Hs."""
    from boat_gym.config import SeaConfig
    from boat_gym.water.ocean import Ocean
    from boat_gym.water.spectra import sea_state_hs

    sea_cfg = SeaConfig()
    worlds = 16 if quick else 64
    rows = []
    for code in (3, 4, 5, 6):
        sea = Ocean.from_sea_state(
            code,
            num_worlds=worlds,
            resolution=sea_cfg.ocean_resolution,
            patch_size=sea_cfg.ocean_patch,
            wind_direction=sea_cfg.wind_direction,
            choppiness=sea_cfg.choppiness,
            seed=list(range(100 + 10 * code, 100 + 10 * code + worlds)),
        )
        rng = np.random.default_rng(code)
        var = []
        for t in (0.0, 37.0) if quick else (0.0, 23.0, 61.0, 97.0):
            sea.advance(np.full(worlds, t))
            pts = rng.uniform(0, sea.patch_size, (2048, 2))
            h = sea.height(pts).astype(np.float64)
            var.append(np.var(h, axis=1))
        hs = 4 * math.sqrt(float(np.mean(var)))
        rows.append(
            Check(
                f"hs_ss{code}",
                f"Hs at random points, sea state {code}, m",
                sea_state_hs(code),
                hs,
                0.05,
            )
        )
    return rows


def check_wake_angle(quick: bool) -> list[Check]:
    """The V a boat running straight in calm water leaves in the surface the
    envs read, at the envs' default wake settings: its edge half-angle
    against the Mach cone asin(c / U) of the particle speed c, at two speeds."""
    from boat_gym.water.wake_shape import wake_half_angle

    rows = []
    for speed in (6.5, 9.16):
        r = wake_half_angle(speed, snapshots=3 if quick else 5)
        rows.append(
            Check(
                f"wake_angle_{speed:g}",
                f"wake edge half-angle at {speed:g} m/s, deg",
                r["expected"],
                r["angle"],
                0.15,
            )
        )
    return rows


# ------------------------------------------------------------------ manoeuvring
def _turning_circle(seconds_approach: float, physics=None):
    """Full rudder to port from steady full-ahead running: (advance, tactical
    diameter, steady turning diameter, boat length) in m, and the steady
    drift angle (between the bow and the track) in degrees."""
    w = _world(hull="motorboat", physics=physics or PhysicsConfig())
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq))
    for _ in range(int(seconds_approach / w.physics.control_dt)):
        w.set_controls(1.0, 0.0)
        w.step()
    p0 = w.position()[0, :2].copy()
    psi0 = _euler(w)[2]
    heading = np.array([math.cos(psi0), math.sin(psi0)])
    left = np.array([-heading[1], heading[0]])
    psi_prev, turned = psi0, 0.0
    advance = tactical = float("nan")
    track = []  # (speed m/s, |yaw rate| rad/s, |drift| rad)
    for _ in range(int(120.0 / w.physics.control_dt)):
        w.set_controls(1.0, 1.0)
        w.step()
        psi = _euler(w)[2]
        turned += (psi - psi_prev + math.pi) % (2 * math.pi) - math.pi
        psi_prev = psi
        d = w.position()[0, :2] - p0
        u = w.velocity()[0, :2]
        drift = (math.atan2(u[1], u[0]) - psi + math.pi) % (2 * math.pi) - math.pi
        track.append((float(np.linalg.norm(u)), abs(float(w.angular_velocity()[0, 2])), abs(drift)))
        if math.isnan(advance) and turned >= math.pi / 2:
            advance = float(np.dot(d, heading))
        if math.isnan(tactical) and turned >= math.pi:
            tactical = float(np.dot(d, left))
        if turned >= 4 * math.pi:
            break
    # steady turning diameter 2 U / r over the last half of the turn
    last = np.array(track[len(track) // 2 :])
    diameter = float(2.0 * np.mean(last[:, 0]) / max(np.mean(last[:, 1]), 1e-9))
    return advance, tactical, diameter, w.hull.length, math.degrees(float(np.mean(last[:, 2])))


def _zigzag(angle_deg: float, physics=None):
    """10/10 zig-zag from steady full-ahead running: (first, second overshoot
    in degrees, L / V in s)."""
    w = _world(hull="motorboat", physics=physics or PhysicsConfig())
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq))
    for _ in range(int(40.0 / w.physics.control_dt)):
        w.set_controls(1.0, 0.0)
        w.step()
    speed = float(np.linalg.norm(w.velocity()[0, :2]))
    rud = math.radians(angle_deg) / w.boat.rudder_max
    psi0 = _euler(w)[2]
    psi_prev, dpsi = psi0, 0.0
    sign = 1.0
    overshoots, peak, switched = [], 0.0, False
    for _ in range(int(120.0 / w.physics.control_dt)):
        w.set_controls(1.0, sign * rud)
        w.step()
        psi = _euler(w)[2]
        dpsi += (psi - psi_prev + math.pi) % (2 * math.pi) - math.pi
        psi_prev = psi
        deg = math.degrees(dpsi)
        if switched:
            # after a switch the heading keeps going the old way: its extreme is the overshoot
            peak = max(peak, -sign * deg)
        if sign * deg >= angle_deg:
            if switched:
                overshoots.append(peak - angle_deg)
            sign = -sign
            switched, peak = True, -sign * deg
            if len(overshoots) >= 2:
                break
    while len(overshoots) < 2:
        overshoots.append(float("nan"))
    return overshoots[0], overshoots[1], w.hull.length / max(speed, 1e-6)


def _manoeuvring_rows(quick: bool, physics, suffix: str, label: str) -> list[Check]:
    adv, tac, dia, length, drift = _turning_circle(20.0 if quick else 40.0, physics)
    o1, o2, lv = _zigzag(10.0, physics)
    note_d = f"steady turning diameter {dia:.1f} m = {dia / length:.2f} L"
    return [
        Check(
            "advance" + suffix,
            label + "turning circle advance / L",
            4.5,
            adv / length,
            0,
            "max",
            "plausibility",
            note_d,
        ),
        Check(
            "tactical_diameter" + suffix,
            label + "tactical diameter / L",
            5.0,
            tac / length,
            0,
            "max",
            "plausibility",
            note_d,
        ),
        Check(
            "turn_drift" + suffix,
            label + "steady full-rudder turn: drift angle between bow and track, deg "
            "(ships turn at 10-20; near 90 the hull slides sideways, pivoting)",
            45.0,
            drift,
            0,
            "max",
            "plausibility",
        ),
        Check(
            "zigzag_1" + suffix,
            label + f"10/10 zig-zag first overshoot, deg (L/V = {lv:.2f} s)",
            10.0,
            o1,
            0,
            "max",
            "plausibility",
        ),
        Check(
            "zigzag_2" + suffix,
            label + "10/10 zig-zag second overshoot, deg",
            25.0,
            o2,
            0,
            "max",
            "plausibility",
        ),
    ]


def check_manoeuvring(quick: bool) -> list[Check]:
    """The default motorboat's turning circle at full rudder and its 10/10
    zig-zag, beside the IMO MSC.137(76) ship criteria (advance <= 4.5 L,
    tactical diameter <= 5 L; first overshoot <= 10 deg and second <= 25 deg
    for L / V < 10 s), and the steady turn's drift angle. Plausibility rows,
    on the default physics and again on the -v1 ids' marine physics (the
    crossflow drag; the transom's drag plays no part ahead)."""
    from boat_gym.registration import MARINE_PHYSICS

    cd = MARINE_PHYSICS["crossflow_drag"]
    return _manoeuvring_rows(quick, PhysicsConfig(), "", "") + _manoeuvring_rows(
        quick,
        PhysicsConfig(**MARINE_PHYSICS),
        "_crossflow",
        f"marine physics (-v1 ids; crossflow drag C_D = {cd:g}): ",
    )


def check_crossflow(quick: bool) -> list[Check]:
    """The crossflow drag on the box against the crossflow principle: the sway
    force -1/2 rho C_D (L T) v |v| of a uniform sideways flow (exact on any
    mesh), and the yaw moment -rho C_D T r |r| (L/2)^4 / 4 of a pure yaw
    rotation (the centroid rule over the side faces' triangles, on a finer
    box mesh)."""
    cd = 0.8
    phys = _still(crossflow_drag=cd)
    length, beam, depth = BOX["length"], BOX["beam"], BOX["depth"]
    draft = BOX_MASS / (RHO * length * beam)
    errs = []
    for v in (0.5, 2.0, -3.0):
        w = _world(physics=phys)
        w.set_state([0], (0.0, 0.0, depth / 2 - draft), velocity=[(0.0, v, 0.0)])
        exact = -0.5 * RHO * cd * length * draft * v * abs(v)
        errs.append(abs(float(w.forces()["crossflow"][0][1]) / exact - 1.0))
    r = 0.8
    w = _world(hull_params=dict(BOX, divisions=16), physics=phys)
    w.set_state([0], (0.0, 0.0, depth / 2 - draft), angular_velocity=[(0.0, 0.0, r)])
    yaw_exact = -RHO * cd * draft * r * r * (length / 2) ** 4 / 4
    yaw = float(w.forces()["torque"][0][2])
    return [
        Check(
            "crossflow_sway",
            "box sway force at 0.5, 2, -3 m/s against 1/2 rho C_D L T v|v|, worst relative error",
            0.0,
            max(errs),
            1e-4,
            "abs",
        ),
        Check(
            "crossflow_yaw",
            f"box yaw moment at r = {r} rad/s, N m (rho C_D T r^2 (L/2)^4 / 4)",
            yaw_exact,
            yaw,
            0.01,
        ),
    ]


def check_transom(quick: bool) -> list[Check]:
    """The transom's form drag on the box's flat stern against the stagnation
    pressure 1/2 rho C_T (B T) u^2 in sternway (exact on any mesh), and, as a
    plausibility row, the default motorboat's steady speed at full astern
    on the -v1 ids' marine physics as a share of its top speed ahead (small
    craft back at a third of their speed ahead or less)."""
    from boat_gym.registration import MARINE_PHYSICS

    ct = 1.1
    phys = _still(transom_drag=ct)
    length, beam, depth = BOX["length"], BOX["beam"], BOX["depth"]
    draft = BOX_MASS / (RHO * length * beam)
    errs = []
    for u in (0.5, 2.0, 3.0):
        w = _world(physics=phys)
        w.set_state([0], (0.0, 0.0, depth / 2 - draft), velocity=[(-u, 0.0, 0.0)])
        exact = 0.5 * RHO * ct * beam * draft * u * u
        errs.append(abs(float(w.forces()["transom"][0][0]) / exact - 1.0))
    v1 = PhysicsConfig(**MARINE_PHYSICS)
    seconds = 40.0
    ahead, _ = _run_straight(v1, seconds, 1.0)
    astern, _ = _run_straight(v1, seconds, -1.0)
    n = int(5.0 / v1.control_dt)
    top, back = float(np.mean(ahead[-n:])), float(np.mean(astern[-n:]))
    return [
        Check(
            "transom_sternway",
            "box transom force backing at 0.5, 2, 3 m/s against 1/2 rho C_T B T u^2, "
            "worst relative error",
            0.0,
            max(errs),
            1e-4,
            "abs",
        ),
        Check(
            "sternway_speed",
            f"marine physics (-v1 ids; C_T = {v1.transom_drag:g}): motorboat speed at full astern "
            f"{back:.2f} m/s / top speed ahead {top:.2f} m/s",
            0.35,
            back / top,
            0,
            "max",
            "plausibility",
        ),
    ]


CHECKS: dict[str, Callable[[bool], list[Check]]] = {
    "hydrostatics": check_hydrostatics,
    "draft": check_draft,
    "heave_period": check_heave_period,
    "roll_period": check_roll_period,
    "gm_righting": check_gm_and_righting,
    "hull_gm": check_built_in_hulls_gm,
    "ittc1957": check_ittc,
    "static_yaw": check_static_yaw_torque,
    "energy_from_rest": check_energy_from_rest,
    "rigid_body": check_rigid_body,
    "top_speed_dt": check_top_speed_dt,
    "slamming_spike": check_slamming_spike,
    "dispersion": check_dispersion,
    "hs": check_hs,
    "wake_angle": check_wake_angle,
    "crossflow": check_crossflow,
    "transom": check_transom,
    "manoeuvring": check_manoeuvring,
}


def run(names=None, quick: bool = False, log=None) -> list[Check]:
    """Run the named checks (default: all) and return their rows."""
    rows = []
    for name in names or CHECKS:
        if name not in CHECKS:
            raise ValueError(f"unknown check {name!r}; allowed: {sorted(CHECKS)}")
        t0 = time.perf_counter()
        out = CHECKS[name](quick)
        if log is not None:
            log(f"{name}: {time.perf_counter() - t0:.1f} s, " + ", ".join(r.verdict for r in out))
        rows.extend(out)
    return rows


def _fmt(x: float) -> str:
    if not math.isfinite(x):
        return str(x)
    if x == 0:
        return "0"
    if abs(x) >= 1e4 or abs(x) < 1e-3:
        return f"{x:.3e}"
    return f"{x:.4g}"


def markdown_table(rows: list[Check]) -> str:
    """The report as a Markdown table."""
    lines = [
        "| check | quantity | expected | measured | tolerance | verdict |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        verdict = r.verdict if r.kind == "check" else f"{r.verdict} (plausibility)"
        q = r.quantity + (f"; {r.note}" if r.note else "")
        lines.append(
            f"| {r.name} | {q} | {_fmt(r.expected)} | {_fmt(r.measured)} | "
            f"{r.tolerance_text()} | {verdict} |"
        )
    return "\n".join(lines)
