"""Domain randomisation at reset: boat parameters, current and the sea."""

from __future__ import annotations

import numpy as np

from boat_gym.envs.sim import redraw_sea

__all__ = ["apply_randomization", "RESET_OPTIONS", "RESET_OPTIONS_DOC", "document_reset_options"]

#: keys accepted in ``reset(options=...)``
RESET_OPTIONS = (
    "mass_scale",
    "com_shift",
    "thrust_scale",
    "current",
    "sea_state",
    "wind_speed",
    "wind_direction",
    "sea",
)


#: the "Reset Options" section of every task's class docstring
RESET_OPTIONS_DOC = """    ## Reset Options

    ``reset(seed=None, options=None)``: ``options`` (every key optional) set
    this episode's values instead of the ``randomization`` draws:

    | key | unit | meaning |
    |-----|------|---------|
    | mass_scale | - | factor on the hull's mass and inertia, 0.2-5 |
    | com_shift | m | (x, y, z) centre-of-mass shift, body frame, each within 5 |
    | thrust_scale | - | factor on ``thrust_max``, 0-5 |
    | current | m/s | (x, y) water current, world frame, each within 5 |
    | sea_state | - | WMO code 0-6 (a new sea) |
    | wind_speed | m/s | wind speed, 0-40 (a new sea) |
    | wind_direction | rad | direction the wind blows towards, from +x (a new sea) |
    | sea | m, s, rad | a sea spectrum, e.g. ``{"spectrum": "jonswap", "hs": 2.0, "tp": 7.5}`` (a new sea; see the ``sea`` argument) |

    The vector env's ``reset`` also takes ``reset_mask`` ((N,) bool: reset
    only those sub-envs).
"""


def document_reset_options(cls):
    """Class decorator: put :data:`RESET_OPTIONS_DOC` where the class docstring
    says ``{RESET_OPTIONS}``."""
    cls.__doc__ = cls.__doc__.replace("    {RESET_OPTIONS}\n", RESET_OPTIONS_DOC)
    return cls


def _draw(rng, bounds) -> float:
    lo, hi = bounds
    return float(lo) if lo == hi else float(rng.uniform(lo, hi))


def _check_options(options: dict) -> dict:
    unknown = sorted(set(options) - set(RESET_OPTIONS))
    if unknown:
        raise ValueError(f"unknown reset option(s) {unknown}; allowed: {list(RESET_OPTIONS)}")
    out = {k: v for k, v in options.items() if v is not None}  # None: not given
    checks = {
        "mass_scale": (0.2, 5.0),
        "thrust_scale": (0.0, 5.0),
        "sea_state": (0, 6),
        "wind_speed": (0.0, 40.0),
        "wind_direction": (-7.0, 7.0),
    }
    for key, (lo, hi) in checks.items():
        if key in out and out[key] is not None:
            v = out[key]
            if (
                isinstance(v, bool)
                or not isinstance(v, (int, float, np.number))
                or not lo <= v <= hi
            ):
                raise ValueError(f"reset option {key} must be in [{lo}, {hi}], got {v!r}")
    if out.get("sea") is not None:
        from boat_gym.water.spectra import SeaSpectrum

        SeaSpectrum.from_dict(out["sea"])  # ValueError naming the key
        if "sea_state" in out or "wind_speed" in out:
            raise ValueError("reset options: give sea or sea_state / wind_speed, not both")
    for key, n, bound in (("com_shift", 3, 5.0), ("current", 2, 5.0)):
        if key in out and out[key] is not None:
            try:
                v = np.asarray(out[key], dtype=np.float64)
            except (TypeError, ValueError):
                v = np.full(n + 1, np.nan)  # not numbers: reported below
            if v.shape != (n,) or not np.all(np.isfinite(v)) or np.any(np.abs(v) > bound):
                raise ValueError(
                    f"reset option {key} must be {n} numbers in [-{bound}, {bound}], got {out[key]!r}"
                )
    return out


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
        sea_opts = {
            k: options[k]
            for k in ("sea_state", "wind_speed", "wind_direction", "sea")
            if k in options
        }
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
