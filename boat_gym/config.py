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
from dataclasses import dataclass
from typing import Any, get_type_hints

__all__ = [
    "param",
    "validate",
    "from_dict",
    "suggest",
    "load_yaml",
    "describe",
    "PhysicsConfig",
    "BoatConfig",
    "SeaConfig",
]


def param(
    default: Any,
    unit: str = "",
    doc: str = "",
    lo: float | None = None,
    hi: float | None = None,
    choices: tuple | None = None,
    length: int | None = None,
):
    """A config field with its unit, documentation and allowed range.

    Args:
        default: default value (a tuple for vector-valued fields).
        unit: SI unit ("m", "kg", "s", "N", "rad", "" for dimensionless).
        doc: one-line description.
        lo, hi: inclusive bounds for numbers (element-wise for tuples).
        choices: allowed values for strings.
        length: required length for tuple fields.
    """
    meta = {"unit": unit, "doc": doc, "lo": lo, "hi": hi, "choices": choices, "length": length}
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
    return f"in [{lo_s}, {hi_s}]{unit}"


def _check_number(name: str, value: Any, kind: type, meta: dict) -> Any:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        noun = "an integer" if kind is int else "a number"
        raise ValueError(f"{name} must be {noun} {_range_text(meta)}, got {value!r}")
    if kind is int:
        if not math.isfinite(value) or float(value) != int(value):
            raise ValueError(f"{name} must be an integer {_range_text(meta)}, got {value!r}")
        value = int(value)
    else:
        value = float(value)
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite and {_range_text(meta)}, got {value!r}")
    lo, hi = meta.get("lo"), meta.get("hi")
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise ValueError(f"{name} must be {_range_text(meta)}, got {value!r}")
    return value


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
        if hint in (float, int) or hint_s in ("float | None", "int | None"):
            kind = int if (hint is int or hint_s.startswith("int")) else float
            value = _check_number(name, value, kind, meta)
        elif hint is bool:
            if not isinstance(value, bool):
                raise ValueError(f"{name} must be true or false, got {value!r}")
        elif hint is str or hint_s == "str | None":
            if not isinstance(value, str):
                raise ValueError(f"{name} must be a string, got {value!r}")
            if meta.get("choices") is not None and value not in meta["choices"]:
                raise ValueError(f"{name} must be {_range_text(meta)}, got {value!r}")
        elif hint is tuple or hint_s.startswith("tuple"):
            if not isinstance(value, (tuple, list)):
                raise ValueError(f"{name} must be a list of numbers, got {value!r}")
            n = meta.get("length")
            if n is not None and len(value) != n:
                raise ValueError(f"{name} must have {n} elements, got {len(value)}")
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
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(merged) - names)
    if unknown:
        raise ValueError(
            f"unknown {cls.__name__} key(s) {unknown}{suggest(unknown, names)}; "
            f"allowed keys: {sorted(names)}"
        )
    return cls(**merged)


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
    gravity: float = param(9.81, "m/s^2", "gravitational acceleration", 0.0, 20.0)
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
        2.0, "1/s", "throttle slew-rate limit (fraction of full range per s; 0 = none)", 0.0, 1e3
    )
    rudder_rate: float = param(
        4.0, "1/s", "rudder slew-rate limit (fraction of full range per s; 0 = none)", 0.0, 1e3
    )


@dataclass(frozen=True)
class SeaConfig(_Validated):
    """The sea: ambient waves (FFT ocean) and the wake.

    ``sea_state`` (WMO code 0-6) sets the wind speed whose fully developed
    Pierson-Moskowitz sea has the middle significant wave height of that
    code's band, unless ``wind_speed`` is given. ``sea_state = 0`` is calm
    water exactly.
    """

    sea_state: int = param(
        4, "", "WMO sea-state code (0 calm, 3 slight, 4 moderate .. 6 very rough)", 0, 6
    )
    wind_speed: float | None = param(
        None, "m/s", "wind speed at 10 m (overrides sea_state's)", 0.0, 40.0
    )
    wind_direction: float = param(
        0.0, "rad", "direction the wind blows towards, from +x (east) towards +y (north)", -7.0, 7.0
    )
    ocean_resolution: int = param(64, "", "FFT grid N (power of two)", 16, 1024)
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
    wake: bool = param(True, "", "wave-particle wake on")
    wake_resolution: int = param(64, "", "wake displacement map texels per side", 8, 4096)
    wake_size: float = param(40.0, "m", "wake displacement map width", 4.0, 1000.0)
    wake_capacity: int = param(
        8192,
        "",
        "wave particles per boat (a world's ring buffer holds this per boat in it)",
        16,
        2**24,
    )
    wake_damping_time: float = param(
        10.0, "s", "e-folding time of wave-particle amplitudes", 0.1, 1e9
    )
    wake_silhouette: int = param(16, "", "hull silhouette texels per side (power of two)", 8, 256)
    wake_min_amplitude: float = param(
        2e-4, "m", "wave particles below this amplitude are dropped", 0.0, 1.0
    )

    def __post_init__(self):
        super().__post_init__()
        if self.sea is not None:
            self.spectrum  # noqa: B018 - validates the mapping (ValueError naming the key)

    @property
    def spectrum(self):
        """The :class:`boat_gym.water.spectra.SeaSpectrum` of ``sea`` (None without one)."""
        if self.sea is None:
            return None
        from boat_gym.water.spectra import SeaSpectrum

        return SeaSpectrum.from_dict(self.sea)
