"""An env's configuration: its sections and how keywords and YAML resolve into them.

Every env keyword belongs to one of the sections
:class:`~boat_gym.config.SeaConfig` (sea state, wind, wake),
:class:`~boat_gym.config.BoatConfig` (hull, mass, engine),
:class:`~boat_gym.config.PhysicsConfig` (given as ``physics={...}``),
:class:`RandomizationConfig` (``randomization={...}``), :class:`EnvOptions`
(observation / action modes, rendering) or the task's own config. A YAML file
(``config="configs/env/waypoint.yaml"``) gives the same keys; keywords
override it (:func:`resolve_config`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from boat_gym.config import (
    CAMERA_MODES,
    COM_SHIFT,
    MASS_SCALE,
    PEAK_PERIOD,
    SEA_STATE,
    THRUST_SCALE,
    WAVE_HEIGHT,
    WIND_DIRECTION,
    WIND_SPEED,
    BoatConfig,
    ConfigTypeError,
    PhysicsConfig,
    SeaConfig,
    _Validated,
    from_dict,
    load_yaml,
    param,
    suggest,
)

__all__ = ["EnvOptions", "RandomizationConfig", "EnvSpec", "resolve_config"]


@dataclass(frozen=True)
class EnvOptions(_Validated):
    """Observation and action modes, rendering."""

    obs_type: str = param(
        "state",
        "",
        "observation: state vector, pixels, or both",
        choices=("state", "pixels", "dict"),
    )
    action_type: str = param(
        "continuous", "", "continuous Box(2) or Discrete(15)", choices=("continuous", "discrete")
    )
    residual: str = param(
        "none",
        "",
        "residual control: the action is a correction added to this baseline controller's "
        "action (boat_gym.baselines, default gains), the sum clipped to [-1, 1] and applied; "
        "the reward is of the applied controls (none: the action is applied as it is)",
        choices=("none", "los", "ilos", "dp", "autopilot"),
    )
    residual_cost: float = param(
        0.0,
        "",
        "with residual: cost per step per unit squared correction (|action|^2), the reward "
        "term 'correction', which holds a policy near its baseline",
        0.0,
        100.0,
    )
    render_width: int = param(640, "px", "rgb_array frame width", 16, 4096)
    render_height: int = param(480, "px", "rgb_array frame height", 16, 4096)
    pixel_width: int = param(96, "px", "pixel observation width", 16, 1024)
    pixel_height: int = param(96, "px", "pixel observation height", 16, 1024)
    camera: str = param("chase", "", "render camera", choices=CAMERA_MODES)
    #: the 4 m minimum: the default hull's bounding radius about its centre of
    #: mass (2.88 m, of its 5 m long mesh) + the look-at point's 0.5 m above
    #: the centre of mass + the camera's 0.05 m near plane is 3.43 m, so the
    #: eye is outside that hull at every pitch and yaw, in every mode
    camera_distance: float = param(
        14.0,
        "m",
        "camera distance from its look-at point 0.5 m above the boat (chase, side, orbit; top: "
        "height above it); at least 4 m, which keeps the eye outside the default hull",
        4.0,
        500.0,
    )
    camera_pitch: float = param(
        0.35,
        "rad",
        "camera elevation above the horizontal (chase, side, orbit; top looks straight down)",
        0.0,
        1.55,
    )
    camera_yaw: float = param(
        0.0,
        "rad",
        "camera azimuth, counter-clockwise seen from above: from astern (chase), from abeam to "
        "port (side), from west, world-fixed (orbit); top: image rotation, 0 = heading up",
        -7.0,
        7.0,
    )


@dataclass(frozen=True)
class RandomizationConfig(_Validated):
    """Ranges drawn uniformly at every reset (domain randomisation); equal
    bounds switch a parameter's randomisation off."""

    mass_scale: tuple = MASS_SCALE.param((1.0, 1.0), length=2)
    com_shift_x: tuple = COM_SHIFT.param((0.0, 0.0), "centre-of-mass shift forward", 2)
    com_shift_y: tuple = COM_SHIFT.param((0.0, 0.0), "centre-of-mass shift to port", 2)
    com_shift_z: tuple = COM_SHIFT.param((0.0, 0.0), "centre-of-mass shift upward", 2)
    thrust_scale: tuple = THRUST_SCALE.param((1.0, 1.0), length=2)
    current_speed: tuple = param(
        (0.0, 0.0), "m/s", "water current speed (random direction)", 0.0, 5.0, length=2
    )
    wind_speed: tuple | None = WIND_SPEED.param(
        None, "wind speed range (None: the sea config's)", 2
    )
    wind_direction: tuple | None = WIND_DIRECTION.param(
        None, "wind direction range (None: fixed)", 2
    )
    sea_state: tuple | None = SEA_STATE.param(None, "sea-state code range (None: fixed)", 2)
    sea_hs: tuple | None = WAVE_HEIGHT.param(
        None, "significant wave height range of the sea= spectrum (None: fixed)", 2
    )
    sea_tp: tuple | None = PEAK_PERIOD.param(
        None, "peak period range of the sea= spectrum (None: fixed)", 2
    )
    sea_direction: tuple | None = WIND_DIRECTION.param(
        None, "wave direction range of the sea= spectrum (None: fixed)", 2
    )


@dataclass(frozen=True)
class EnvSpec:
    """All the validated sections of one env's configuration."""

    sea: SeaConfig
    boat: BoatConfig
    physics: PhysicsConfig
    randomization: RandomizationConfig
    options: EnvOptions
    task: object

    def to_dict(self) -> dict:
        return {
            k: dataclasses.asdict(getattr(self, k))
            for k in ("sea", "boat", "physics", "randomization", "options", "task")
        }

    def sim_config(self):
        """The :class:`boat_gym.simulator.SimConfig` of this env's world: its
        sea, boat and physics, with the ocean patch and the wake's hull
        windows sized for the randomisation ranges' extremes."""
        from boat_gym.envs.sim import max_com_shift, max_wind_speed
        from boat_gym.simulator import SimConfig

        r = self.randomization
        return SimConfig(
            sea=self.sea,
            boat=self.boat,
            physics=self.physics,
            max_wind_speed=max_wind_speed(self.sea, r),
            max_peak_period=r.sea_tp[1] if r.sea_tp else None,
            max_com_shift=max_com_shift(r),
        )


_FLAT_SECTIONS = (("sea", SeaConfig), ("boat", BoatConfig), ("options", EnvOptions))


_NESTED = ("physics", "randomization", "wake")

#: the mapping-valued keys: None (a keyword ``physics=None``, a YAML
#: ``physics:`` with every key commented out) means what lies below, as ``{}``
_MAPPINGS = (*_NESTED, "hull_params")

#: randomisation ranges that redraw the ``sea=`` spectrum's parameters
_SPECTRUM_RANGES = ("sea_hs", "sea_tp", "sea_direction")


def _merge(base: dict, over: dict) -> dict:
    """``base`` updated by ``over``; the nested sections (physics,
    randomization, wake) are merged key by key, not replaced. A mapping-valued
    key (the nested sections, ``hull_params``) set to None in ``over`` keeps
    ``base``'s: None means the default below it, the same as leaving it out or
    ``{}``, never a reset of the registered id's keys."""
    out = dict(base)
    for k, v in over.items():
        if k in _MAPPINGS and v is None:
            continue
        if k in _NESTED and isinstance(v, dict) and isinstance(out.get(k), dict):
            v = {**out[k], **v}
        out[k] = v
    return out


def _section(data: dict, key: str) -> dict:
    """The mapping of section ``key`` popped from ``data`` ({} if absent)."""
    value = data.pop(key, None)
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise ConfigTypeError(
            f"{key} must be a mapping of {key} keys, got {type(value).__name__} {value!r}"
        )
    return value


def _build(section: str, cls, data: dict):
    """``from_dict(cls, data)``, its ValueError naming the ``section``."""
    try:
        return from_dict(cls, data)
    except ValueError as exc:
        raise type(exc)(f"{section}: {exc}") from None


def _load(config) -> dict:
    """The keys of a YAML file or mapping given as ``config``."""
    data = dict(config) if isinstance(config, dict) else load_yaml(config)
    if "config" in data:
        where = "a config mapping" if isinstance(config, dict) else f"config file {config!r}"
        raise ValueError(
            f"{where} sets 'config': a config file cannot name another config file (there "
            "are no includes); give its keys in this file, or pass config= to gymnasium.make"
        )
    return data


def resolve_config(task_config_cls, config=None, env_defaults=None, **kwargs) -> EnvSpec:
    """Merge a YAML file (or mapping) and keyword overrides into an :class:`EnvSpec`.

    Flat keys go to the section that declares them; ``physics`` and
    ``randomization`` take mappings. Unknown keys raise ValueError naming them.
    Defaults sit below the file and the keywords, in this order: the task's
    own defaults of env keys (the config class's ``env_defaults``), then the
    registered id's (``env_defaults``, e.g. ``Waypoint-v1``'s rough sea and
    crossflow drag). The nested sections merge key by key at every level, so
    ``physics={"dt": 0.02}`` keeps an id's other physics keys, and a
    mapping-valued key set to None (``physics=None``, ``randomization=None``,
    ``wake=None``, ``hull_params=None``, or a YAML section whose keys are all
    commented out) means the defaults below it, exactly as ``{}`` or leaving
    it out. A section that is not a mapping raises
    :class:`~boat_gym.config.ConfigTypeError` (a TypeError and a ValueError);
    ``config`` itself may not appear in a config file.
    """
    data: dict = dict(getattr(task_config_cls, "env_defaults", {}))
    if env_defaults is not None:
        if not isinstance(env_defaults, dict):
            raise ValueError(f"env_defaults must be a mapping of env keys, got {env_defaults!r}")
        data = _merge(data, env_defaults)
    if config is not None:
        data = _merge(data, _load(config))
    data = _merge(data, kwargs)
    sections: dict[str, dict] = {"sea": {}, "boat": {}, "options": {}, "task": {}}
    task_fields = {f.name for f in dataclasses.fields(task_config_cls)}
    owners = {f.name: name for name, cls in _FLAT_SECTIONS for f in dataclasses.fields(cls)}
    owners.update({k: n for n, cls in _FLAT_SECTIONS for k in getattr(cls, "deprecated_keys", {})})
    physics = _section(data, "physics")
    rand = _section(data, "randomization")
    unknown = []
    for key, value in data.items():
        if key in task_fields:
            sections["task"][key] = value
        elif key in owners:
            sections[owners[key]][key] = value
        else:
            unknown.append(key)
    if unknown:
        allowed = sorted(set(owners) | task_fields | {"physics", "randomization", "config"})
        raise ValueError(
            f"unknown env key(s) {sorted(unknown)}{suggest(sorted(unknown), allowed)}; "
            f"allowed keys: {allowed}"
        )
    sea = from_dict(SeaConfig, sections["sea"])
    randomization = _build("randomization", RandomizationConfig, rand)
    if sea.sea is not None:
        for key in ("sea_state", "wind_speed"):
            if getattr(randomization, key) is not None:
                raise ValueError(
                    f"randomization: {key} draws a new sea of its own at every reset, replacing "
                    "the sea= spectrum; randomise the spectrum's sea_hs / sea_tp / sea_direction "
                    f"instead (or drop sea= to randomise {key})"
                )
    if sea.sea is None:
        for key in _SPECTRUM_RANGES:
            if getattr(randomization, key) is not None:
                raise ValueError(
                    f"randomization: {key} needs a sea= spectrum (e.g. sea={{'spectrum': "
                    f"'jonswap', 'hs': 2.0, 'tp': 7.5}}): it redraws that spectrum's "
                    f"{key[4:]}; without one, randomise sea_state or wind_speed"
                )
    return EnvSpec(
        sea=sea,
        boat=from_dict(BoatConfig, sections["boat"]),
        physics=_build("physics", PhysicsConfig, physics),
        randomization=randomization,
        options=from_dict(EnvOptions, sections["options"]),
        task=from_dict(task_config_cls, sections["task"]),
    )
