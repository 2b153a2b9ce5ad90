"""Typed, frozen configuration objects with units, and their YAML loading.

Every physical parameter is a field declared with :func:`param`, which records
its unit, its documentation and its allowed range. Construction validates
every field: a wrong type or an out-of-range value raises :class:`ValueError`
naming the field and the allowed range. :func:`from_dict` additionally rejects
unknown keys, naming them; :func:`load_yaml` reads YAML with a safe loader.
"""

from __future__ import annotations

import dataclasses
import math
import os
import warnings
from dataclasses import dataclass
from numbers import Real
from typing import Any, ClassVar, get_type_hints

import numpy as np

__all__ = [
    "GRAVITY",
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


def param(
    default: Any,
    unit: str = "",
    doc: str = "",
    lo: float | None = None,
    hi: float | None = None,
    choices: tuple | None = None,
    length: int | None = None,
    lo_open: bool = False,
    power_of_two: bool = False,
    hi_open: bool = False,
    item_length: int | None = None,
):
    """A config field with its unit, documentation and allowed range.

    Args:
        default: default value (a tuple for vector-valued fields).
        unit: SI unit ("m", "kg", "s", "N", "rad", "" for dimensionless).
        doc: one-line description.
        lo, hi: inclusive bounds for numbers (element-wise for tuples);
            ``hi = math.inf`` admits infinity itself.
        choices: allowed values for strings.
        length: required length for tuple fields.
        lo_open, hi_open: ``lo`` (``hi``) itself is excluded.
        power_of_two: integers must be powers of two.
        item_length: tuple fields of tuples (e.g. a palette of RGB triples),
            each of this many numbers in ``[lo, hi]``.
    """
    meta = {
        "unit": unit,
        "doc": doc,
        "lo": lo,
        "hi": hi,
        "choices": choices,
        "length": length,
        "lo_open": lo_open,
        "power_of_two": power_of_two,
        "hi_open": hi_open,
        "item_length": item_length,
    }
    if isinstance(default, (list, dict)):
        raise TypeError("use tuples (immutable) as defaults")
    return dataclasses.field(default=default, metadata=meta)


def _range_text(meta: dict) -> str:
    if meta.get("choices") is not None:
        return f"one of {list(meta['choices'])}"
    lo, hi = meta.get("lo"), meta.get("hi")
    unit = f" {meta['unit']}" if meta.get("unit") else ""
    lo_s = "-inf" if lo is None else f"{lo:g}"
    hi_s = "inf" if hi is None else f"{hi:g}"
    left = "(" if meta.get("lo_open") or lo is None else "["
    right = "]" if hi is not None and not meta.get("hi_open") else ")"
    text = f"in {left}{lo_s}, {hi_s}{right}{unit}"
    return f"a power of two {text}" if meta.get("power_of_two") else text


def _check_number(name: str, value: Any, kind: type, meta: dict) -> Any:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (Real, np.number)):
        noun = "an integer" if kind is int else "a number"
        raise ValueError(f"{name} must be {noun} {_range_text(meta)}, got {value!r}")
    if isinstance(value, (complex, np.complexfloating)):
        raise ValueError(f"{name} must be a real number {_range_text(meta)}, got {value!r}")
    lo, hi = meta.get("lo"), meta.get("hi")
    if kind is int:
        if not math.isfinite(value) or float(value) != int(value):
            raise ValueError(f"{name} must be an integer {_range_text(meta)}, got {value!r}")
        value = int(value)
    else:
        value = float(value)
        if not math.isfinite(value) and not (value == math.inf and hi == math.inf):
            raise ValueError(f"{name} must be finite and {_range_text(meta)}, got {value!r}")
    below = lo is not None and (value <= lo if meta.get("lo_open") else value < lo)
    above = hi is not None and (value >= hi if meta.get("hi_open") else value > hi)
    pow2 = meta.get("power_of_two") and value & (value - 1)
    if below or above or pow2:
        noun = "an integer " if kind is int and not meta.get("power_of_two") else ""
        raise ValueError(f"{name} must be {noun}{_range_text(meta)}, got {value!r}")
    return value


def check_number(
    name: str,
    value: Any,
    lo: float | None = None,
    hi: float | None = None,
    unit: str = "",
    integer: bool = False,
    lo_open: bool = False,
):
    """``value`` as a float (an int with ``integer``) in ``[lo, hi]``
    (``(lo, hi]`` with ``lo_open``): the check behind every config field.

    Raises:
        ValueError: naming ``name`` and the allowed range.
    """
    meta = {"lo": lo, "hi": hi, "unit": unit, "lo_open": lo_open}
    return _check_number(name, value, int if integer else float, meta)


@dataclass(frozen=True)
class Quantity:
    """A physical quantity that several configs, reset options and functions
    take: its unit, meaning and allowed range are declared here once, and
    every field of it (:meth:`param`) and every argument check of it
    (:meth:`check`) uses this one declaration."""

    name: str
    unit: str
    doc: str
    lo: float | None = None
    hi: float | None = None
    integer: bool = False
    lo_open: bool = False

    def param(self, default: Any, doc: str | None = None, length: int | None = None):
        """A config field of this quantity (``length``: a tuple of that many,
        e.g. 2 for a randomisation range)."""
        return param(
            default,
            self.unit,
            doc or self.doc,
            self.lo,
            self.hi,
            length=length,
            lo_open=self.lo_open,
        )

    def check(self, value: Any, name: str | None = None):
        """``value`` checked against the declared range (ValueError naming it)."""
        return check_number(
            name or self.name, value, self.lo, self.hi, self.unit, self.integer, self.lo_open
        )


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


def _check_items(name: str, value, n: int, meta: dict) -> tuple:
    """One entry of a tuple-of-tuples field: ``n`` numbers in range."""
    if isinstance(value, np.ndarray) and value.ndim == 1:
        value = value.tolist()
    if not isinstance(value, (tuple, list)) or len(value) != n:
        raise ValueError(f"{name} must be {n} numbers {_range_text(meta)}, got {value!r}")
    return tuple(_check_number(f"{name}[{i}]", v, float, meta) for i, v in enumerate(value))


def _nested_cls(hint):
    """The config class of a nested-config field (a _Validated dataclass), or None."""
    if isinstance(hint, type) and dataclasses.is_dataclass(hint) and issubclass(hint, _Validated):
        return hint
    return None


def _nested_value(name: str, cls, default, value):
    """A nested config field's value: an instance of ``cls``, a mapping of its
    keys over the field's default, or a bool for its ``shorthand`` field."""
    if isinstance(value, cls):
        return value
    base = default if isinstance(default, cls) else cls()
    shorthand = getattr(cls, "shorthand", None)
    if shorthand and isinstance(value, (bool, np.bool_)):
        value = {shorthand: bool(value)}
    if not isinstance(value, dict):
        alt = f" or true / false ({shorthand})" if shorthand else ""
        raise ValueError(f"{name} must be a mapping of {cls.__name__} keys{alt}, got {value!r}")
    current = {f.name: getattr(base, f.name) for f in dataclasses.fields(cls)}
    try:
        return from_dict(cls, {**current, **value})
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None


def validate(obj) -> None:
    """Check (and normalise, e.g. int -> float) every field of a config dataclass."""
    hints = get_type_hints(type(obj))
    for f in dataclasses.fields(obj):
        meta = f.metadata
        name = f.name
        value = getattr(obj, name)
        hint = hints[name]
        hint_s = str(hint)
        if value is None and "None" in hint_s:
            continue
        nested = _nested_cls(hint)
        if nested is not None:
            value = _nested_value(name, nested, f.default, value)
        elif hint in (float, int) or hint_s in ("float | None", "int | None"):
            kind = int if (hint is int or hint_s.startswith("int")) else float
            value = _check_number(name, value, kind, meta)
        elif hint is bool:
            if not isinstance(value, (bool, np.bool_)):
                raise ValueError(f"{name} must be true or false, got {value!r}")
            value = bool(value)
        elif hint is str or hint_s == "str | None":
            if not isinstance(value, str):
                raise ValueError(f"{name} must be a string, got {value!r}")
            if meta.get("choices") is not None and value not in meta["choices"]:
                raise ValueError(f"{name} must be {_range_text(meta)}, got {value!r}")
        elif hint is tuple or hint_s.startswith("tuple"):
            if isinstance(value, np.ndarray) and value.ndim == 1:
                value = value.tolist()
            if not isinstance(value, (tuple, list)):
                raise ValueError(f"{name} must be a list of numbers, got {value!r}")
            n = meta.get("length")
            if n is not None and len(value) != n:
                raise ValueError(f"{name} must have {n} elements, got {len(value)}")
            m = meta.get("item_length")
            if m is not None:
                value = tuple(_check_items(f"{name}[{i}]", v, m, meta) for i, v in enumerate(value))
            else:
                value = tuple(
                    _check_number(f"{name}[{i}]", v, float, meta) for i, v in enumerate(value)
                )
        elif hint is dict or hint_s.startswith("dict"):
            if not isinstance(value, dict):
                raise ValueError(f"{name} must be a mapping, got {value!r}")
        object.__setattr__(obj, name, value)


def from_dict(cls, data: dict | None = None, **overrides):
    """Build ``cls`` from a mapping plus keyword overrides, rejecting unknown keys."""
    merged = dict(data or {})
    merged.update(overrides)
    _map_deprecated(cls, merged)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(merged) - names)
    if unknown:
        raise ValueError(
            f"unknown {cls.__name__} key(s) {unknown}{suggest(unknown, names)}; "
            f"allowed keys: {sorted(names)}"
        )
    return cls(**merged)


def _map_deprecated(cls, merged: dict) -> None:
    """Move the deprecated keys of ``cls`` (its ``deprecated_keys``: old key ->
    (nested field, key)) into their nested mappings, with a DeprecationWarning."""
    for old, (field, key) in getattr(cls, "deprecated_keys", {}).items():
        if old not in merged:
            continue
        warnings.warn(
            f"{cls.__name__} key {old!r} is deprecated: give {field}={{{key!r}: ...}} "
            f"(a mapping of the {field} config's keys)",
            DeprecationWarning,
            stacklevel=3,
        )
        value = merged.pop(old)
        nested = merged.get(field, {})
        if isinstance(nested, (bool, np.bool_)):
            nested = {getattr(get_type_hints(cls)[field], "shorthand", None): bool(nested)}
        elif not isinstance(nested, dict):
            nested = dataclasses.asdict(nested)
        merged[field] = {**nested, key: value}


def suggest(unknown, allowed) -> str:
    """``"; did you mean 'x'?"`` naming the allowed key closest to each unknown
    key (difflib), or ``""`` when none is close."""
    import difflib

    allowed = sorted(str(a) for a in allowed)
    pairs = []
    for key in unknown:
        close = difflib.get_close_matches(str(key), allowed, n=1, cutoff=0.6)
        if close:
            pairs.append(f"{close[0]!r} for {str(key)!r}" if len(unknown) > 1 else repr(close[0]))
    return f"; did you mean {', '.join(pairs)}?" if pairs else ""


def load_yaml(path: str | os.PathLike) -> dict:
    """Read a YAML mapping with a safe loader."""
    import yaml

    try:
        path = os.fspath(path)
    except TypeError:
        raise TypeError(f"config must be a YAML file path or a mapping, got {path!r}") from None
    if not os.path.isfile(path):
        raise ValueError(f"config file {path!r} does not exist")
    try:
        with open(path, encoding="utf-8") as fh:
            data = yaml.safe_load(fh)
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise ValueError(
            f"config file {path!r} is not UTF-8 YAML that the safe loader accepts: {exc}"
        ) from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ValueError(f"config file {path!r} must hold a mapping, got {type(data).__name__}")
    return data


def describe(cls) -> list[tuple[str, Any, str, str, str]]:
    """(name, default, unit, range, doc) rows for documentation tables."""
    rows = []
    for f in dataclasses.fields(cls):
        m = f.metadata
        rows.append((f.name, f.default, m.get("unit", ""), _range_text(m), m.get("doc", "")))
    return rows


class _Validated:
    def __post_init__(self):
        validate(self)

    def replace(self, **changes):
        """A copy with some fields changed (validated)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class PhysicsConfig(_Validated):
    """Hull-water force model and integrator (spec sections 2-4)."""

    dt: float = param(0.02, "s", "physics step", 1e-4, 0.05)
    substeps: int = param(5, "", "physics steps per control step", 1, 50)
    rho: float = param(1000.0, "kg/m^3", "water density", 500.0, 1100.0)
    gravity: float = param(GRAVITY, "m/s^2", "gravitational acceleration", 0.0, 20.0)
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
    thrust_max: float = param(1500.0, "N", "engine thrust at full throttle", 0.0, 1e7)
    reverse_fraction: float = param(0.5, "", "reverse thrust as a fraction of thrust_max", 0.0, 1.0)
    rudder_max: float = param(0.35, "rad", "largest deflection of the thrust direction", 0.0, 1.3)
    throttle_rate: float = param(
        2.0, "1/s", "throttle slew-rate limit (fraction of full range per s; 0 = none)", 0.0, 1e3
    )
    rudder_rate: float = param(
        4.0, "1/s", "rudder slew-rate limit (fraction of full range per s; 0 = none)", 0.0, 1e3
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
