"""Property-based fuzzing of the env's inputs (hypothesis).

    PYTHONPATH=. python benchmarks/fuzz.py                 # 10,000 examples per property
    PYTHONPATH=. python benchmarks/fuzz.py --examples 500

Properties (``tests/test_fuzz.py`` runs each with a few hundred examples):

- ``config``: env keywords drawn from every config key (in range, out of
  range, wrong types, NaN/inf, unknown keys, nested ``physics`` /
  ``randomization`` mappings) make an env or raise ValueError/TypeError whose
  message names an offending key;
- ``yaml``: config files with odd content (scalars, lists, tabs, binary,
  unknown or mistyped keys) load or raise ValueError/TypeError naming the file
  or a key;
- ``reset_options``: random ``reset(options=...)`` reset the env (every
  observation entry finite) or raise ValueError naming the option and its range;
- ``actions``: random actions (NaN, inf, huge, wrong shape, wrong dtype,
  lists, strings, None) step the env (clipped to the Box, finite result) or
  raise ValueError/TypeError naming the action and its range;
- ``run``: in-range configs actually run a few steps with finite results.

Prints JSON: per property the examples run and how they ended.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import sys
import tempfile
from numbers import Real

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import COUNT  # noqa: E402  (benchmarks/ is the script's folder)

ENV_ID = "boat_gym/Waypoint-v0"
ACCEPTED = (ValueError, TypeError)


def _accepted_name(exc: BaseException) -> str:
    """The accepted class an error counts as (TypeError first: a config
    ``ConfigTypeError`` is both)."""
    return "TypeError" if isinstance(exc, TypeError) else "ValueError"


# ---------------------------------------------------------------- strategies
def _junk() -> st.SearchStrategy:
    """Values of every type, including the awkward ones."""
    floats = st.floats(allow_nan=True, allow_infinity=True)
    return st.one_of(
        st.none(),
        st.booleans(),
        st.integers(-(10**12), 10**12),
        floats,
        st.sampled_from([1e30, -1e30, 1e-300, float("nan"), float("inf"), -0.0]),
        st.text(max_size=6),
        st.lists(st.one_of(floats, st.integers(-5, 5)), max_size=4),
        st.tuples(floats, floats),
        st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
        st.binary(max_size=4),
    )


def _field_value(f: dataclasses.Field) -> st.SearchStrategy:
    """In-range values of one config field (mostly), or junk."""
    m = f.metadata or {}
    lo, hi, choices, length = m.get("lo"), m.get("hi"), m.get("choices"), m.get("length")
    good: list[st.SearchStrategy] = []
    if choices:
        good.append(st.sampled_from(list(choices)))
    elif lo is not None and hi is not None:
        num = (
            st.integers(int(math.ceil(lo)), int(math.floor(hi)))
            if isinstance(f.default, int) and not isinstance(f.default, bool)
            else st.floats(float(lo), float(hi))
        )
        if length:
            num = st.tuples(*[num] * length).map(lambda t: tuple(sorted(t)))
        good.append(num)
        edge = [lo - 1, hi + 1, lo - 1e-9 * max(1, abs(lo)), hi * 10 + 1]
        good.append(st.sampled_from(edge if not length else [(hi + 1, hi + 2), (lo, lo, lo)]))
    elif isinstance(f.default, bool):
        good.append(st.booleans())
    return st.one_of(*good, _junk()) if good else _junk()


def _section_keys(task_cls):
    from boat_gym.config import BoatConfig, SeaConfig
    from boat_gym.envs.base import EnvOptions

    fields = {}
    for cls in (SeaConfig, BoatConfig, EnvOptions, task_cls.config_cls):
        for f in dataclasses.fields(cls):
            fields[f.name] = f
    return fields


def _nested(cls) -> st.SearchStrategy:
    fields = {f.name: f for f in dataclasses.fields(cls)}
    return st.one_of(
        st.fixed_dictionaries({}, optional={k: _field_value(f) for k, f in fields.items()}),
        st.dictionaries(st.sampled_from([*fields, "bogus_key"]), _junk(), max_size=2),
        _junk(),
    )


def config_kwargs(task_cls) -> st.SearchStrategy:
    from boat_gym.config import PhysicsConfig
    from boat_gym.envs.base import RandomizationConfig

    fields = _section_keys(task_cls)
    opt = {k: _field_value(f) for k, f in fields.items() if k != "hull"}
    opt["hull"] = st.one_of(
        st.sampled_from(["box", "wigley", "motorboat", "nope", "/x.obj", ""]), _junk()
    )
    opt["physics"] = _nested(PhysicsConfig)
    opt["randomization"] = _nested(RandomizationConfig)
    unknown = st.dictionaries(
        st.sampled_from(["seastate", "Mass", "obs", "dt", "foo"]), _junk(), max_size=1
    )
    return st.tuples(
        st.fixed_dictionaries({}, optional=opt).map(
            lambda d: dict(list(d.items())[:4])  # a few keys at a time: errors stay attributable
        ),
        unknown,
        st.sampled_from([None, "rgb_array", "human", 3]),
    ).map(lambda t: ({**t[0], **t[1]}, t[2]))


def yaml_text() -> st.SearchStrategy:
    snippets = st.sampled_from([
        "", "~", "3", "[1, 2]", "- a\n- b", "sea_state: 3", "sea_state: 9", "sea_state: three",
        "wake: maybe", "mass: -5", "physics: 3", "physics: {dt: 0}", "physics: {bogus: 1}",
        "randomization: [1]", "foo: 1", "\tsea_state: 2", "sea_state: .nan", "wind_speed: .inf",
        "hull: /nonexistent.obj", "a: {b: {c: [", "!!python/object:os.system {}", "%YAML 9",
        "obs_type: pixels\npixel_width: 99999", "\x00\x01", "key: &a [*a]",
    ])  # fmt: skip
    return st.lists(st.one_of(snippets, st.text(max_size=12)), min_size=1, max_size=3).map(
        "\n".join
    )


def reset_options() -> st.SearchStrategy:
    from boat_gym.envs.randomize import RESET_OPTIONS

    good = {
        "mass_scale": st.floats(0.2, 5.0),
        "com_shift": st.tuples(*[st.floats(-0.5, 0.5)] * 3),
        "thrust_scale": st.floats(0.0, 5.0),
        "current": st.tuples(*[st.floats(-2.0, 2.0)] * 2),
        "sea_state": st.integers(0, 6),
        "wind_speed": st.floats(0.0, 40.0),
        "wind_direction": st.floats(-7.0, 7.0),
        "sea": st.fixed_dictionaries(
            {
                "spectrum": st.sampled_from(["jonswap", "pm"]),
                "hs": st.floats(0.1, 4.0),
                "tp": st.floats(3.0, 14.0),
            },
            optional={"direction": st.floats(-3.0, 3.0), "spreading": st.floats(1.0, 40.0)},
        ),
    }
    opt = {k: st.one_of(good[k], good[k], good[k], _junk()) for k in RESET_OPTIONS}
    return st.one_of(
        st.none(),
        st.tuples(
            st.fixed_dictionaries({}, optional=opt),
            st.dictionaries(st.sampled_from(["mass", "seed", "reset_mask"]), _junk(), max_size=1),
        ).map(lambda t: {**t[0], **t[1]}),
    )


def _float32(t) -> np.ndarray:
    with np.errstate(over="ignore"):
        return np.array(t, np.float32)


def actions() -> st.SearchStrategy:
    floats = st.floats(allow_nan=True, allow_infinity=True)
    return st.one_of(
        st.tuples(floats, floats).map(_float32),
        st.tuples(floats, floats).map(list),
        st.tuples(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6)).map(np.array),
        st.lists(floats, max_size=5).map(np.array),
        st.integers(-3, 3).map(lambda n: np.ones((max(n, 0), 2))),
        st.sampled_from(
            [
                None,
                "go",
                [0.5, "x"],
                [[0.1, 0.2]],
                np.zeros((2, 1)),
                np.array([1, -1], np.int64),
                np.array([True, False]),
                np.array([1 + 1j, 0]),
                np.array([0.1, 0.2], np.float16),
                np.array(["a", "b"]),
                {"throttle": 1},
                (0.3, 0.4),
                0.5,
                np.array([0.3, np.nan]),
                np.array([np.inf, 0.0]),
                [1e300, -1e300],
                np.array([0.2, 0.1], dtype=object),
            ]
        ),  # fmt: skip
    )


# ---------------------------------------------------------------- checks
def _names_something(msg: str, names) -> bool:
    return any(str(n) in msg or repr(n) in msg for n in names)


def _flat_keys(kwargs: dict) -> list[str]:
    keys = list(kwargs)
    for k in ("physics", "randomization"):
        if isinstance(kwargs.get(k), dict):
            keys += [str(x) for x in kwargs[k]]
    return keys + ["render_mode"]


def check_config(kwargs: dict, render_mode) -> str:
    """An env is made, or a clear error names a key."""
    from boat_gym.envs.waypoint import WaypointEnv

    try:
        env = WaypointEnv(render_mode=render_mode, **kwargs)
    except ACCEPTED as exc:
        assert _names_something(str(exc), _flat_keys(kwargs)), (kwargs, repr(exc))
        return _accepted_name(exc)
    env.close()
    return "made"


def check_yaml(text: str) -> str:
    from boat_gym.envs.waypoint import WaypointEnv

    fd, path = tempfile.mkstemp(suffix=".yaml")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", errors="surrogateescape") as fh:
            fh.write(text)
        try:
            env = WaypointEnv(config=path)
        except ACCEPTED as exc:
            msg = str(exc)
            assert len(msg) > 10, (text, repr(exc))
            return _accepted_name(exc)
        env.close()
        return "made"
    finally:
        os.unlink(path)


def check_reset(env, options) -> str:
    try:
        obs, info = env.reset(seed=0, options=options)
    except ACCEPTED as exc:
        names = list(options or {}) + ["option"]
        assert _names_something(str(exc), names), (options, repr(exc))
        return _accepted_name(exc)
    assert np.all(np.isfinite(obs)), (options, obs)
    assert np.all(np.isfinite(info["position"])) and np.all(np.isfinite(info["velocity"]))
    return "reset"


def _valid_action(action) -> bool:
    if np.iscomplexobj(action):
        return False
    try:
        kind = np.asarray(action).dtype.kind
    except (TypeError, ValueError):
        return False
    if kind in "SUV" or (
        kind == "O" and not all(isinstance(x, Real) for x in np.asarray(action).flat)
    ):
        return False  # strings ("1") and other non-numbers are refused, not converted
    try:
        a = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError):
        return False
    return a.shape in ((2,), (1, 2)) and bool(np.all(np.isfinite(a)))


def check_action(env, action) -> str:
    try:
        obs, reward, term, trunc, info = env.step(action)
    except ACCEPTED as exc:
        assert "action" in str(exc) and "[-1, 1]" in str(exc), (action, repr(exc))
        # a finite real [throttle, rudder] must not have been refused
        assert not _valid_action(action), (action, repr(exc))
        return _accepted_name(exc)
    assert _valid_action(action), action  # an invalid action must have raised
    a = np.asarray(action, dtype=np.float64).reshape(2)
    assert np.all(np.isfinite(a)), action  # a non-finite action must have raised
    assert np.all(np.isfinite(obs)) and math.isfinite(reward), (action, obs, reward)
    if term or trunc:
        env.reset(seed=1)
    return "stepped"


def check_run(kwargs: dict) -> str:
    """A valid config runs: reset and 3 steps with finite results."""
    from boat_gym.envs.waypoint import WaypointEnv

    env = WaypointEnv(**kwargs)
    try:
        obs, info = env.reset(seed=0)
        for _ in range(3):
            obs, r, term, trunc, info = env.step(np.array([1.0, 0.5], np.float32))
            assert np.all(np.isfinite(obs)) and math.isfinite(r), (kwargs, obs)
            assert info["termination_reason"] != "physics_error", kwargs
    finally:
        env.close()
    return "ran"


def full_displacement(hull: str, rho: float = 1000.0) -> float:
    """kg of water the built-in ``hull`` displaces fully submerged: the
    heaviest boat it floats (a heavier one is refused at make)."""
    from boat_gym.config import BoatConfig
    from boat_gym.simulator import boat_hull

    return rho * boat_hull(BoatConfig(hull=hull)).physics_volume


def run_kwargs() -> st.SearchStrategy:
    """In-range env configs cheap enough to run (sea, wind, hull, wake, and
    a mass of 30-90% of the hull's full displacement)."""
    hulls = ("box", "wigley", "motorboat")
    floats_at = {h: full_displacement(h) for h in hulls}
    base = st.fixed_dictionaries({
        "sea_state": st.integers(0, 6),
        "wind_direction": st.floats(-3.0, 3.0),
        "hull": st.sampled_from(hulls),
        "wake": st.booleans(),
    }, optional={
        "physics": st.fixed_dictionaries({}, optional={"substeps": st.integers(1, 8)}),
    })  # fmt: skip

    def with_mass(kw: dict, share: float | None) -> dict:
        return kw if share is None else {**kw, "mass": share * floats_at[kw["hull"]]}

    return st.builds(with_mass, base, st.none() | st.floats(0.3, 0.9))


# ---------------------------------------------------------------- runner
def make_env(**kwargs):
    import gymnasium as gym

    import boat_gym  # noqa: F401

    return gym.make(ENV_ID, **kwargs).unwrapped


def run_property(name: str, examples: int, env=None) -> dict:
    """Run one property with ``examples`` examples; returns the outcome counts."""
    from boat_gym.envs.waypoint import WaypointTask

    counts: dict[str, int] = {}

    def note(outcome: str) -> None:
        counts[outcome] = counts.get(outcome, 0) + 1

    cfg = settings(max_examples=examples, deadline=None, database=None,
                   suppress_health_check=list(HealthCheck))  # fmt: skip
    if name == "config":
        prop = given(config_kwargs(WaypointTask))(lambda kr: note(check_config(*kr)))
    elif name == "yaml":
        prop = given(yaml_text())(lambda t: note(check_yaml(t)))
    elif name == "reset_options":
        prop = given(reset_options())(lambda o: note(check_reset(env, o)))
    elif name == "actions":
        prop = given(actions())(lambda a: note(check_action(env, a)))
    elif name == "run":
        prop = given(run_kwargs())(lambda k: note(check_run(k)))
    else:
        raise ValueError(f"unknown property {name!r}")
    cfg(prop)()
    return counts


PROPERTIES = ("config", "yaml", "reset_options", "actions", "run")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--examples", type=COUNT, default=10_000, help="examples per property")
    ap.add_argument("--run-examples", type=COUNT, default=200, help="examples of 'run' (slow)")
    ap.add_argument("--only", nargs="*", default=list(PROPERTIES), choices=PROPERTIES)
    args = ap.parse_args(argv)
    env = make_env(sea_state=3, wake=True)
    env.reset(seed=0)
    out = {}
    for name in args.only:
        n = args.run_examples if name == "run" else args.examples
        out[name] = run_property(name, n, env)
        print(name, out[name], file=sys.stderr)
    env.close()
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
