"""Typed, frozen configuration objects with units: the physics, the boat,
the wake and the sea, and the physical quantities several configs share.

They are written in the configuration language of :mod:`boat_gym.configlang`
(re-exported here): every field declared with :func:`param` or
:meth:`Quantity.param` (unit, range, meaning), validated on construction
(ValueError naming the field and the allowed range), loaded from mappings
and YAML with unknown keys rejected.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import ClassVar

from boat_gym.configlang import (
    ConfigTypeError,
    Quantity,
    _Validated,
    check_number,
    describe,
    from_dict,
    load_yaml,
    param,
    suggest,
    validate,
)

__all__ = [
    "GRAVITY",
    "ConfigTypeError",
    "param",
    "Quantity",
    "check_number",
    "validate",
    "from_dict",
    "suggest",
    "load_yaml",
    "describe",
    "SEA_STATE",
    "WIND_SPEED",
    "WIND_DIRECTION",
    "WAVE_HEIGHT",
    "PEAK_PERIOD",
    "MASS_SCALE",
    "THRUST_SCALE",
    "COM_SHIFT",
    "CURRENT",
    "PhysicsConfig",
    "BoatConfig",
    "WakeConfig",
    "SeaConfig",
]

#: standard gravity, m/s^2: the package's one gravity constant. It is the
#: default of ``PhysicsConfig.gravity``, and the simulator passes
#: ``physics.gravity`` down to the ocean, the sea spectra and the wake.
GRAVITY = 9.81
#: the render camera's modes (``EnvOptions.camera``, ``boat_gym.render.Camera``)
CAMERA_MODES = ("chase", "top", "side", "orbit")

#: WMO sea-state code (the table: :mod:`boat_gym.water.spectra`)
SEA_STATE = Quantity(
    "sea_state", "", "WMO sea-state code (0 calm, 3 slight, 4 moderate .. 6 very rough)", 0, 6,
    integer=True,
)  # fmt: skip
#: wind speed 10 m above the sea
WIND_SPEED = Quantity("wind_speed", "m/s", "wind speed at 10 m", 0.0, 40.0)
#: direction the wind (and the waves) travel towards
WIND_DIRECTION = Quantity(
    "wind_direction", "rad", "direction the wind blows towards, from +x (east) towards +y (north)",
    -7.0, 7.0,
)  # fmt: skip
#: factor on the hull's mass and inertia
MASS_SCALE = Quantity("mass_scale", "", "factor on the hull's mass and inertia", 0.2, 5.0)
#: factor on the engine's thrust_max
THRUST_SCALE = Quantity("thrust_scale", "", "factor on thrust_max", 0.0, 5.0)
#: one component of a centre-of-mass shift from the hull's loading, body frame
COM_SHIFT = Quantity("com_shift", "m", "centre-of-mass shift, body frame", -5.0, 5.0)
#: one component of the water current, world frame
CURRENT = Quantity("current", "m/s", "water current, world frame", -5.0, 5.0)
#: significant wave height of a sea spectrum (up to 40 m: the PM sea of a
#: 40 m/s wind, the strongest WIND_SPEED, is 36 m high)
WAVE_HEIGHT = Quantity("hs", "m", "significant wave height", 0.0, 40.0)
#: peak period of a sea spectrum
PEAK_PERIOD = Quantity("tp", "s", "peak period", 0.0, 60.0, lo_open=True)


@dataclass(frozen=True)
class PhysicsConfig(_Validated):
    """Hull-water force model and integrator (spec sections 2-4)."""

    dt: float = param(
        0.025,
        "s",
        "physics step (default: 0.1 s control steps of 4 steps, the fewest whose results stay "
        "within the validation report's tolerances; see docs/physics.md)",
        1e-4,
        0.05,
    )
    substeps: int = param(4, "", "physics steps per control step", 1, 50)
    rho: float = param(1000.0, "kg/m^3", "water density", 500.0, 1100.0)
    gravity: float = param(GRAVITY, "m/s^2", "gravitational acceleration", 0.0, 20.0, lo_open=True)
    nu: float = param(1.0533e-6, "m^2/s", "kinematic viscosity of water", 1e-7, 1e-4)
    buoyancy_full_vector: bool = param(
        True, "", "buoyancy as the full pressure vector (False: vertical only, as the thesis)"
    )
    buoyancy: bool = param(True, "", "hydrostatic pressure force on")
    viscous: bool = param(True, "", "ITTC-1957 skin friction on")
    pressure_drag: bool = param(True, "", "Kerner pressure / suction drag on")
    slamming: bool = param(True, "", "slamming force on")
    c_pd1: float = param(10.0, "N s/m^3", "pressure drag, linear coefficient", 0.0, 1e4)
    c_pd2: float = param(10.0, "N s^2/m^4", "pressure drag, quadratic coefficient", 0.0, 1e4)
    f_p: float = param(0.5, "", "pressure drag falloff exponent", 0.0, 5.0)
    c_sd1: float = param(10.0, "N s/m^3", "suction drag, linear coefficient", 0.0, 1e4)
    c_sd2: float = param(10.0, "N s^2/m^4", "suction drag, quadratic coefficient", 0.0, 1e4)
    f_s: float = param(0.5, "", "suction drag falloff exponent", 0.0, 5.0)
    crossflow_drag: float = param(
        0.0,
        "",
        "crossflow drag coefficient C_D of the hull in sway, on its lateral projected area "
        "(0: off, as the thesis; see docs/physics.md, Forces)",
        0.0,
        5.0,
    )
    transom_drag: float = param(
        0.0,
        "",
        "form drag coefficient C_T of the transom in sternway, on its submerged area "
        "(0: off, as the thesis; see docs/physics.md, Forces)",
        0.0,
        5.0,
    )
    slam_gamma_max: float = param(
        20.0,
        "m/s^2",
        "slamming: Gamma_max, the swept-volume acceleration at which the term saturates "
        "(reference code: 2.0, with its one-step form at dt = 0.02 s; see docs/physics.md)",
        1e-3,
        1e4,
    )
    slam_power: float = param(2.0, "", "slamming: exponent p", 0.1, 10.0)
    slam_time: float | None = param(
        0.1,
        "s",
        "slamming: impact time scale tau, in place of dt in F_stop and the time over which "
        "Gamma is smoothed (None: tau = dt, unsmoothed, as the thesis: not convergent in dt)",
        1e-3,
        10.0,
    )
    reynolds_min: float = param(
        1e4, "", "ITTC-1957 guard: C_f is evaluated at max(Rn, reynolds_min)", 200.0, 1e7
    )
    max_speed: float = param(
        200.0, "m/s", "a boat faster than this is reported as a physics blow-up", 1.0, 1e4
    )
    surface_window_cell: float | None = param(
        0.7,
        "m",
        "largest cell of the surface window sampled once per control step under each hull "
        "(None: sample the surface at every hull vertex at every step; see boat_gym.hull.window)",
        0.05,
        5.0,
    )

    @property
    def control_dt(self) -> float:
        """Control (environment) step, s."""
        return self.dt * self.substeps


@dataclass(frozen=True)
class BoatConfig(_Validated):
    """The boat: hull, mass properties and engine."""

    hull: str = param("motorboat", "", "hull name (box, wigley, motorboat) or .obj/.stl/.ply path")
    hull_params: dict = dataclasses.field(
        default_factory=dict,
        metadata={"unit": "m", "doc": "keyword arguments of the hull builder"},
    )
    mass: float | None = param(None, "kg", "boat mass (None: the hull's default)", 1.0, 1e7)
    kg: float | None = param(
        None,
        "m",
        "centre of gravity above the hull's lowest point, shell-plus-ballast loading "
        "(None: the hull's default: box and mesh files a uniform solid, wigley 0.5 draft, "
        "motorboat 0.4 depth)",
        1e-3,
        1e3,
    )
    com_offset: tuple = param(
        (0.0, 0.0, 0.0),
        "m",
        "centre-of-mass shift from the loading's centre of mass, mesh frame",
        -50,
        50,
        length=3,
    )
    physics_mesh: str = param(
        "coarse",
        "",
        "mesh the hull-water forces are computed on: coarse (a coarser mesh of the same "
        "surface where the hull has one, see boat_gym.hull.mesh.PHYSICS_RESOLUTION; mass "
        "properties and rendering keep the full mesh) or render (the full mesh)",
        choices=("coarse", "render"),
    )
    thrust_max: float = param(1500.0, "N", "engine thrust at full throttle", 0.0, 1e7)
    reverse_fraction: float = param(0.5, "", "reverse thrust as a fraction of thrust_max", 0.0, 1.0)
    rudder_max: float = param(0.35, "rad", "largest deflection of the thrust direction", 0.0, 1.3)
    throttle_rate: float = param(
        2.0,
        "1/s",
        "throttle slew-rate limit, command units per s (the full range -1..1 is 2 units: "
        "2 crosses it in 1 s; 0 = none)",
        0.0,
        1e3,
    )
    rudder_rate: float = param(
        4.0,
        "1/s",
        "rudder slew-rate limit, command units per s (the full range -1..1 is 2 units: "
        "4 crosses it in 0.5 s; 0 = none)",
        0.0,
        1e3,
    )


#: most texels of the wake filter radius r / cell
WAKE_MAX_HALO = 64


@dataclass(frozen=True)
class WakeConfig(_Validated):
    """Wave-particle wake parameters (spec section 5; :class:`boat_gym.water.wake.Wake`).

    The defaults are the thesis's sizes (:meth:`thesis`); :meth:`rl` gives the
    cheap settings the envs use. With ``split_capacity = None`` a world stages
    ``max(1024, capacity // 4)`` split children per step; a parent whose
    children do not fit splits the next step. With ``weak_splits = "keep"``
    a particle splits only through the generations whose children stay at or
    above ``min_amplitude``, and one whose children would all be weaker runs
    on as it is (its volume stays in the wake, carried by fewer, stronger
    particles). A ``hull_window`` makes every step rebuild only a window of
    that side (whole texels of the same grid) around each boat, which is all
    the hull reads: bit-identical texels, a cost that falls with the area; the
    full map is then built on request (:meth:`Wake.view`, the renderer's).
    """

    #: a bare ``wake=true / false`` sets this field
    shorthand: ClassVar[str] = "active"

    capacity: int = param(
        100_000,
        "",
        "wave particles per wake world (ring buffer; the oldest are overwritten); the envs "
        "give each boat this many",
        16,
        2**24,
    )
    radius: float = param(
        2.0, "m", "particle radius r (the crest is 2r wide)", 0.0, 50.0, lo_open=True
    )
    speed: float | None = param(
        None,
        "m/s",
        "particle speed c (None: the deep-water phase speed of wavelength 2r, sqrt(g r / pi))",
        0.0,
        100.0,
        lo_open=True,
    )
    min_amplitude: float = param(
        1e-4,
        "m",
        "wave particles (new, damped or split) below this amplitude are dropped",
        0.0,
        1.0,
    )
    weak_splits: str = param(
        "drop",
        "",
        "split children below min_amplitude: dropped (spec 5.2) or the parent runs on unsplit",
        choices=("keep", "drop"),
    )
    damping_time: float = param(
        math.inf,
        "s",
        "e-folding time of particle amplitudes (inf: none)",
        0.0,
        math.inf,
        lo_open=True,
    )
    silhouette_resolution: int = param(
        32, "", "hull silhouette texels per side", 8, 256, power_of_two=True
    )
    direct_depth_tolerance: float = param(
        0.05, "m", "an upward triangle this close to its texel's top is direct", 0.0, 10.0
    )
    map_resolution: int = param(512, "", "displacement map texels per side (per boat)", 8, 4096)
    map_size: float = param(
        100.0, "m", "displacement map width (per boat)", 0.0, 10000.0, lo_open=True
    )
    filter: str = param(
        "footprint",
        "",
        "per-particle exact splatting, or point splat + windowed convolution (thesis 4.3.3)",
        choices=("footprint", "exact"),
    )
    split_capacity: int | None = param(
        None,
        "",
        "split children staged per world per step (None: max(1024, capacity // 4))",
        1,
        2**24,
    )
    active: bool = param(True, "", "wave-particle wake on (False: zero maps, no particles)")
    hull_window: float | None = param(
        None,
        "m",
        "side of the window rebuilt every step around each boat, at most map_size (None: the "
        "whole map; the envs: the hull's reach)",
        0.0,
        10000.0,
        lo_open=True,
    )

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.hull_window is not None and self.hull_window > self.map_size:
            raise ValueError(
                f"hull_window must be None or in (0, map_size = {self.map_size:g}] m, "
                f"got {self.hull_window!r}"
            )
        if self.halo > WAKE_MAX_HALO:
            raise ValueError(
                f"radius / (map_size / map_resolution) must be <= {WAKE_MAX_HALO} texels, "
                f"got radius={self.radius} m over cells of {self.map_cell:.4g} m "
                f"({self.halo} texels): lower map_resolution or radius"
            )

    def deep_water_speed(self, gravity: float = GRAVITY) -> float:
        """``sqrt(g r / pi)``, m/s: the phase speed of deep-water waves of wavelength 2r."""
        return math.sqrt(gravity * self.radius / math.pi)

    @property
    def particle_speed(self) -> float:
        """c, m/s: ``speed`` or, if None, :meth:`deep_water_speed` at standard gravity."""
        if self.speed is not None:
            return float(self.speed)
        return self.deep_water_speed()

    @property
    def map_cell(self) -> float:
        """Texel size of the maps, m."""
        return self.map_size / self.map_resolution

    @property
    def step_resolution(self) -> int:
        """Texels per side of the maps rebuilt every step: ``map_resolution``,
        or the hull window's (at least ``hull_window`` m, at least 4, at most
        ``map_resolution``, of the same parity so that it lies on its grid)."""
        if self.hull_window is None:
            return int(self.map_resolution)
        par = self.map_resolution % 2
        m = 2 * int(math.ceil(0.5 * (self.hull_window / self.map_cell - par) - 1e-9)) + par
        return int(min(self.map_resolution, max(4 + par, m)))

    @property
    def halo(self) -> int:
        """Filter radius in texels, ceil(r / cell)."""
        return int(math.ceil(self.radius / self.map_cell - 1e-9))

    @property
    def split_slots(self) -> int:
        """Split children staged per world per step."""
        if self.split_capacity is not None:
            return int(self.split_capacity)
        return max(1024, self.capacity // 4)

    @classmethod
    def thesis(cls, **overrides) -> WakeConfig:
        """The thesis's sizes: 100,000 particles, 32^2 silhouette, 512^2 map over
        100 m, r = 2 m (with the physical speed c = 2.5 m/s)."""
        return cls(**overrides)

    @classmethod
    def rl(cls, **overrides) -> WakeConfig:
        """Cheap settings for RL envs with many worlds (the envs' ``wake``
        defaults): 8192 particles per world, 16^2 silhouette, 64^2 map over
        40 m (0.625 m texels), r = 2 m, 10 s damping, min amplitude 2e-4 m
        (the weakest that still keeps the edges of the V: at 5e-4 m they are
        dropped, see docs/physics.md)."""
        kw = dict(
            capacity=8192,
            silhouette_resolution=16,
            map_resolution=64,
            map_size=40.0,
            damping_time=10.0,
            min_amplitude=2e-4,
        )
        kw.update(overrides)
        return cls(**kw)


@dataclass(frozen=True)
class SeaConfig(_Validated):
    """The sea: ambient waves (FFT ocean) and the wake.

    ``sea_state`` (WMO code 0-6) gives the sea of the middle significant wave
    height of that code's band (the table of :mod:`boat_gym.water.spectra`),
    unless ``wind_speed`` is given. ``sea_state = 0`` is calm water exactly.
    """

    #: keys of earlier versions, still accepted (DeprecationWarning): old key -> (field, key)
    deprecated_keys: ClassVar[dict] = {
        "wake_resolution": ("wake", "map_resolution"),
        "wake_size": ("wake", "map_size"),
        "wake_capacity": ("wake", "capacity"),
        "wake_damping_time": ("wake", "damping_time"),
        "wake_silhouette": ("wake", "silhouette_resolution"),
        "wake_min_amplitude": ("wake", "min_amplitude"),
    }

    sea_state: int = SEA_STATE.param(4)
    wind_speed: float | None = WIND_SPEED.param(None, "wind speed at 10 m (overrides sea_state's)")
    wind_direction: float = WIND_DIRECTION.param(0.0)
    ocean_resolution: int = param(64, "", "FFT grid N", 16, 1024, power_of_two=True)
    ocean_patch: float | None = param(
        None, "m", "ocean patch size L (None: chosen from the wind speed)", 1.0, 10000.0
    )
    choppiness: float = param(1.0, "", "horizontal displacement factor lambda", 0.0, 2.0)
    sea: dict | None = dataclasses.field(
        default=None,
        metadata={
            "unit": "",
            "doc": "a sea spectrum instead of sea_state / wind_speed, e.g. {spectrum: jonswap, "
            "hs: 2.0, tp: 7.5, gamma: 3.3, direction: 0.5, spreading: 10} (m, s, rad; "
            "boat_gym.water.spectra.SeaSpectrum.from_dict); None: the Phillips sea of the wind",
        },
    )
    wake: WakeConfig = dataclasses.field(
        default=WakeConfig.rl(),
        metadata={
            "unit": "",
            "doc": "the wave-particle wake: a mapping of WakeConfig keys over WakeConfig.rl(), "
            "or true / false (on / off)",
        },
    )

    def __post_init__(self):
        super().__post_init__()
        if self.sea is not None:
            self.spectrum  # noqa: B018 - validates the mapping (ValueError naming the key)
            if self.wind_speed is not None:
                # wind_speed poses the Phillips sea of that wind, which would replace the spectrum
                raise ValueError(
                    f"sea (a spectrum) and wind_speed ({self.wind_speed} m/s) both pose the waves: "
                    "give one (a Phillips spectrum takes its own: sea={'spectrum': 'phillips', "
                    "'wind_speed': ...})"
                )

    @property
    def spectrum(self):
        """The :class:`boat_gym.water.spectra.SeaSpectrum` of ``sea`` (None without one)."""
        return self.sea_spectrum()

    def sea_spectrum(self, gravity: float = GRAVITY):
        """The :class:`boat_gym.water.spectra.SeaSpectrum` of ``sea`` under
        ``gravity`` (m/s^2), or None without one."""
        if self.sea is None:
            return None
        from boat_gym.water.spectra import SeaSpectrum

        return SeaSpectrum.from_dict(self.sea, gravity)
