"""Domain randomisation at reset: boat parameters, current and the sea."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from boat_gym.config import (
    COM_SHIFT,
    CURRENT,
    MASS_SCALE,
    SEA_STATE,
    THRUST_SCALE,
    WIND_DIRECTION,
    WIND_SPEED,
    _Validated,
    describe,
    from_dict,
    suggest,
)
from boat_gym.envs.sim import redraw_sea

__all__ = [
    "ResetOptions",
    "apply_randomization",
    "RESET_OPTIONS",
    "RESET_OPTIONS_DOC",
    "document_reset_options",
]

#: the reset options that re-draw a boat's sea
SEA_OPTIONS = ("sea_state", "wind_speed", "wind_direction", "sea")


def sea_randomized(r) -> list:
    """The randomisation keys of ``r`` that re-draw the sea at every reset."""
    keys = ("sea_state", "wind_speed", "wind_direction", "sea_hs", "sea_tp", "sea_direction")
    return [k for k in keys if getattr(r, k) is not None]


@dataclass(frozen=True)
class ResetOptions(_Validated):
    """The keys of ``reset(options=...)``, each optional (None: not given),
    validated like every config: this episode's values instead of the
    ``randomization`` draws."""

    mass_scale: float | None = MASS_SCALE.param(None)
    com_shift: tuple | None = COM_SHIFT.param(None, "(x, y, z) centre-of-mass shift, body frame", 3)
    thrust_scale: float | None = THRUST_SCALE.param(None)
    current: tuple | None = CURRENT.param(
        None, "(x, y) water current, world frame", 2, ordered=False
    )
    sea_state: int | None = SEA_STATE.param(None, "WMO sea-state code (a new sea)")
    wind_speed: float | None = WIND_SPEED.param(None, "wind speed at 10 m (a new sea)")
    wind_direction: float | None = WIND_DIRECTION.param(
        None, "direction the wind blows towards, from +x (a new sea)"
    )
    sea: dict | None = dataclasses.field(
        default=None,
        metadata={
            "unit": "m, s, rad",
            "doc": 'a sea spectrum, e.g. ``{"spectrum": "jonswap", "hs": 2.0, "tp": 7.5}`` '
            "(a new sea; see the ``sea`` argument)",
        },
    )

    def __post_init__(self):
        super().__post_init__()
        if self.sea is not None:
            from boat_gym.water.spectra import SeaSpectrum

            SeaSpectrum.from_dict(self.sea)  # ValueError naming the key
            if self.sea_state is not None or self.wind_speed is not None:
                raise ValueError("reset options: give sea or sea_state / wind_speed, not both")


#: keys accepted in ``reset(options=...)``
RESET_OPTIONS = tuple(f.name for f in dataclasses.fields(ResetOptions))


def _doc_table() -> str:
    rows = []
    for name, _default, unit, rng, doc in describe(ResetOptions):
        allowed = "" if rng.startswith("in (-inf") else f", {rng}"
        rows.append(f"    | {name} | {unit or '-'} | {doc}{allowed} |")
    return "\n".join(rows)


#: the "Reset Options" section of every task's class docstring
RESET_OPTIONS_DOC = f"""    ## Reset Options

    ``reset(seed=None, options=None)``: ``options`` (every key optional) set
    this episode's values instead of the ``randomization`` draws:

    | key | unit | meaning |
    |-----|------|---------|
{_doc_table()}

    A ``com_shift`` may be at most as long as the ``com_shift_x/y/z``
    randomisation ranges allow, and at least 1 m. The vector env's ``reset``
    also takes ``reset_mask`` ((N,) bool: reset only those sub-envs).
"""


def document_reset_options(cls):
    """Class decorator: put :data:`RESET_OPTIONS_DOC` where the class docstring
    says ``{RESET_OPTIONS}``."""
    cls.__doc__ = cls.__doc__.replace("    {RESET_OPTIONS}\n", RESET_OPTIONS_DOC)
    return cls


def _draw(rng, bounds) -> float:
    lo, hi = bounds
    return float(lo) if lo == hi else float(rng.uniform(lo, hi))


def _check_options(options) -> dict:
    """The given (not None) reset options, validated from :class:`ResetOptions`'
    field metadata (ValueError naming the option and its range)."""
    if not isinstance(options, dict):
        raise ValueError(
            f"reset options must be a mapping of {list(RESET_OPTIONS)}, got {options!r}"
        )
    unknown = sorted(set(options) - set(RESET_OPTIONS), key=str)
    if unknown:
        raise ValueError(
            f"unknown reset option(s) {unknown}{suggest(unknown, RESET_OPTIONS)}; "
            f"allowed: {list(RESET_OPTIONS)}"
        )
    try:
        checked = from_dict(ResetOptions, options)
    except ValueError as exc:
        raise ValueError(f"reset option {exc}") from None
    return {k: v for k, v in dataclasses.asdict(checked).items() if v is not None}


def apply_randomization(
    world, idx, rngs, spec, options: dict | None = None, redraw: bool = True
) -> None:
    """Draw (or take from ``options``) each boat's parameters and redraw its sea.

    ``options`` keys (all optional): ``mass_scale``, ``com_shift`` ((3,) m, body
    axes; at most ``sim.max_com_shift`` long, >= 1 m), ``thrust_scale``, ``current`` ((2,) m/s, world), ``sea_state``,
    ``wind_speed`` (m/s), ``wind_direction`` (rad), ``sea`` (a spectrum
    mapping, see ``SeaConfig.sea``). ``redraw=False`` keeps the
    sea (a sea shared by several boats is not redrawn when one of them resets).
    """
    options = _check_options(options or {})
    if not redraw:
        given = [k for k in SEA_OPTIONS if k in options]
        if given:
            raise ValueError(
                f"reset option {given[0]!r} re-draws a sub-env's sea, but with "
                "shared_water=True every sub-env floats on one ocean that is never re-drawn"
            )
    r = spec.randomization
    idx = np.atleast_1d(idx)
    params: dict[str, list] = {"mass_scale": [], "com_shift": [], "thrust_scale": [], "current": []}
    seas: list[dict] = []
    for rng in rngs:
        ms = options.get("mass_scale", _draw(rng, r.mass_scale))
        com = options.get("com_shift")
        if com is None:
            com = (_draw(rng, r.com_shift_x), _draw(rng, r.com_shift_y), _draw(rng, r.com_shift_z))
        ts = options.get("thrust_scale", _draw(rng, r.thrust_scale))
        cur = options.get("current")
        if cur is None:
            speed = _draw(rng, r.current_speed)
            ang = float(rng.uniform(-np.pi, np.pi)) if speed > 0 else 0.0
            cur = (speed * np.cos(ang), speed * np.sin(ang))
        for key, value in (
            ("mass_scale", ms),
            ("com_shift", com),
            ("thrust_scale", ts),
            ("current", cur),
        ):
            params[key].append(value)
        sea_opts = {k: options[k] for k in SEA_OPTIONS if k in options}
        if spec.sea.sea is not None and "sea" not in sea_opts:
            for k in ("hs", "tp", "direction"):
                bounds = getattr(r, f"sea_{k}")
                if bounds is not None:
                    sea_opts[f"sea_{k}"] = _draw(rng, bounds)
        if "sea_state" not in sea_opts and r.sea_state is not None:
            sea_opts["sea_state"] = int(rng.integers(int(r.sea_state[0]), int(r.sea_state[1]) + 1))
        if "wind_speed" not in sea_opts and r.wind_speed is not None:
            sea_opts["wind_speed"] = _draw(rng, r.wind_speed)
        if "wind_direction" not in sea_opts and r.wind_direction is not None:
            sea_opts["wind_direction"] = _draw(rng, r.wind_direction)
        seas.append(sea_opts)
    if len(idx) != len(seas):
        raise ValueError(
            f"apply_randomization needs one generator per boat, got {len(seas)} for {len(idx)}"
        )
    world.set_boat_params(idx, **{k: np.asarray(v, dtype=np.float64) for k, v in params.items()})
    if redraw:
        redraw_sea(world, world.water.ambient_index_np[idx], rngs, spec.sea, seas)
