"""configs/env/*.yaml: complete, equal to the defaults, loadable through
gym.make; bad configs (files and keywords) raise ValueError naming the key
and its allowed range; YAML is read with a safe loader.

When a config class gains or changes a field, regenerate the files with
``python tests/test_configs.py --write`` (every key at its default, with its
unit, meaning and range as a comment).
"""

import dataclasses
import pathlib
import sys
import typing

import gymnasium as gym
import numpy as np
import pytest
import yaml
from test_tasks import CALM

import boat_gym  # noqa: F401
from boat_gym.config import BoatConfig, PhysicsConfig, SeaConfig, describe
from boat_gym.envs.base import EnvOptions, RandomizationConfig, resolve_config
from boat_gym.envs.path_follow import PathFollowConfig
from boat_gym.envs.seakeeping import DEFAULT_SEA_STATE, SeakeepingConfig
from boat_gym.envs.station_keeping import StationKeepingConfig
from boat_gym.envs.waypoint import WaypointConfig

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIGS = {
    "boat_gym/Waypoint-v0": ("waypoint", WaypointConfig),
    "boat_gym/PathFollow-v0": ("path_follow", PathFollowConfig),
    "boat_gym/StationKeeping-v0": ("station_keeping", StationKeepingConfig),
    "boat_gym/Seakeeping-v0": ("seakeeping", SeakeepingConfig),
}
IDS = tuple(CONFIGS)


def path_of(env_id) -> pathlib.Path:
    return ROOT / "configs" / "env" / f"{CONFIGS[env_id][0]}.yaml"


def default_spec(env_id, **kw):
    return resolve_config(CONFIGS[env_id][1], None, **kw)


def _yaml_value(v) -> str:
    if isinstance(v, tuple):
        v = list(v)
    return yaml.safe_dump(v, default_flow_style=True).replace("\n...", "").strip()


def _yaml_section(cls, indent: str = "", overrides: dict | None = None) -> list[str]:
    hints = typing.get_type_hints(cls)
    lines = []
    for name, default, unit, rng, doc in describe(cls):
        kind = hints[name]
        if default is dataclasses.MISSING:  # default_factory fields (hull_params)
            default = next(f for f in dataclasses.fields(cls) if f.name == name).default_factory()
        default = (overrides or {}).get(name, default)
        if dataclasses.is_dataclass(kind):  # a nested config (wake): its keys, indented
            values = {f.name: getattr(default, f.name) for f in dataclasses.fields(kind)}
            lines.append(f"{indent}{name}:  # {doc}")
            lines += _yaml_section(kind, indent + "  ", values)
            continue
        if kind is bool:
            rng = "true or false"
        elif kind is dict or str(kind) == "dict | None":
            rng = "a mapping" if kind is dict else "a mapping or null"
        elif kind is str and "one of" not in rng:
            rng = "a string"
        lines.append(f"{indent}{name}: {_yaml_value(default)}  # {unit or '-'}; {doc}; {rng}")
    return lines


def yaml_text(env_id: str) -> str:
    """The text of configs/env/<name>.yaml: every env key at its default."""
    name, task_cls = CONFIGS[env_id]
    sea = {"sea_state": DEFAULT_SEA_STATE} if env_id == "boat_gym/Seakeeping-v0" else {}
    lines = [
        f"# {env_id}: every env parameter at its default value.",
        f'# Load with gymnasium.make("{env_id}", config="configs/env/{name}.yaml");',
        "# keywords given to make() override these. Comments: unit; meaning; allowed range.",
        "# Regenerate with: python tests/test_configs.py --write",
        "",
        f"# --- task ({task_cls.__name__})",
        *_yaml_section(task_cls),
        "",
        "# --- sea (SeaConfig)",
        *_yaml_section(SeaConfig, overrides=sea),
        "",
        "# --- boat (BoatConfig)",
        *_yaml_section(BoatConfig),
        "",
        "# --- observation / action modes, rendering (EnvOptions)",
        *_yaml_section(EnvOptions),
        "",
        "# --- hull-water force model and integrator (PhysicsConfig)",
        "physics:",
        *_yaml_section(PhysicsConfig, indent="  "),
        "",
        "# --- domain randomisation, drawn uniformly at every reset (RandomizationConfig);",
        "# equal bounds switch a parameter off, null keeps the sea config's value",
        "randomization:",
        *_yaml_section(RandomizationConfig, indent="  "),
        "",
    ]
    return "\n".join(lines)


def write(tmp_path, text: str) -> str:
    p = tmp_path / "env.yaml"
    p.write_text(text)
    return str(p)


# ---------------------------------------------------------------- the shipped files
@pytest.mark.parametrize("env_id", IDS)
def test_yaml_lists_every_key_at_its_default(env_id):
    data = yaml.safe_load(path_of(env_id).read_text())
    task_cls = CONFIGS[env_id][1]
    flat = {
        f.name
        for cls in (task_cls, SeaConfig, BoatConfig, EnvOptions)
        for f in dataclasses.fields(cls)
    }
    assert set(data) == flat | {"physics", "randomization"}
    assert set(data["physics"]) == {f.name for f in dataclasses.fields(PhysicsConfig)}
    assert set(data["randomization"]) == {f.name for f in dataclasses.fields(RandomizationConfig)}
    assert resolve_config(task_cls, str(path_of(env_id))) == default_spec(env_id)


@pytest.mark.parametrize("env_id", IDS)
def test_yaml_matches_the_generator(env_id):
    assert yaml.safe_load(path_of(env_id).read_text()) == yaml.safe_load(yaml_text(env_id))


@pytest.mark.parametrize("env_id", IDS)
def test_yaml_comments_give_units(env_id):
    for line in path_of(env_id).read_text().splitlines():
        if line.strip() and not line.lstrip().startswith("#") and not line.rstrip().endswith(":"):
            assert "  # " in line, f"no unit comment: {line!r}"


@pytest.mark.parametrize("env_id", IDS)
def test_yaml_loads_through_gym_make(env_id):
    cfg = str(path_of(env_id))
    a = gym.make(env_id, config=cfg, **CALM)
    b = gym.make(env_id, **CALM)
    assert a.unwrapped.spec_cfg == b.unwrapped.spec_cfg
    oa, _ = a.reset(seed=4)
    ob, _ = b.reset(seed=4)
    np.testing.assert_array_equal(oa, ob)
    for _ in range(5):
        act = np.array([0.5, 0.2], np.float32)
        np.testing.assert_array_equal(a.step(act)[0], b.step(act)[0])


def test_seakeeping_default_sea_state():
    cfg = str(path_of("boat_gym/Seakeeping-v0"))
    assert default_spec("boat_gym/Seakeeping-v0").sea.sea_state == DEFAULT_SEA_STATE == 5
    assert resolve_config(SeakeepingConfig, cfg).sea.sea_state == 5
    # keywords and the file beat the env's default
    env = gym.make("boat_gym/Seakeeping-v0", config=cfg, sea_state=0, wake=False)
    assert env.unwrapped.spec_cfg.sea.sea_state == 0


def test_keywords_override_the_file(tmp_path):
    cfg = write(tmp_path, "path_length: 80.0\nphysics:\n  substeps: 4\n  dt: 0.025\n")
    env = gym.make("boat_gym/PathFollow-v0", config=cfg, physics=dict(substeps=2), **CALM)
    spec = env.unwrapped.spec_cfg
    assert spec.task.path_length == 80.0
    assert spec.physics.substeps == 2 and spec.physics.dt == 0.025  # merged mappings
    assert env.unwrapped.metadata["render_fps"] == 20
    obs, _ = env.reset(seed=0)
    assert obs[20] == pytest.approx(80.0)


# ---------------------------------------------------------------- bad configs
BAD = [
    # (env id, key/value as YAML, keywords, message parts)
    ("boat_gym/PathFollow-v0", "no_such_key: 1", dict(no_such_key=1), ["unknown env key", "no_such_key"]),
    ("boat_gym/PathFollow-v0", "path_length: 5.0", dict(path_length=5.0), ["path_length", "[10, 5000] m"]),
    ("boat_gym/PathFollow-v0", "path_length: long", dict(path_length="long"), ["path_length", "[10, 5000] m"]),
    ("boat_gym/PathFollow-v0", "lookahead: [5.0, 10.0]", dict(lookahead=(5.0, 10.0)), ["lookahead", "3 elements"]),
    ("boat_gym/StationKeeping-v0", "station_radius: 0.0", dict(station_radius=0.0),
     ["station_radius", "[0.1, 100] m"]),
    ("boat_gym/StationKeeping-v0", "current_speed: [0.2, 9.0]", dict(current_speed=(0.2, 9.0)),
     ["current_speed[1]", "[0, 5] m/s"]),
    ("boat_gym/StationKeeping-v0", "hold_time: true", dict(hold_time=True), ["hold_time", "[0, 10000] s"]),
    ("boat_gym/Seakeeping-v0", "sea_angles: [0.0, 270.0]", dict(sea_angles=(0.0, 270.0)),
     ["sea_angles[1]", "[0, 180] deg"]),
    ("boat_gym/Seakeeping-v0", "sea_state: 9", dict(sea_state=9), ["sea_state", "[0, 6]"]),
    ("boat_gym/Seakeeping-v0", "speed: fast", dict(speed="fast"), ["speed", "list of numbers"]),
    ("boat_gym/Waypoint-v0", "action_type: joystick", dict(action_type="joystick"),
     ["action_type", "continuous", "discrete"]),
    ("boat_gym/Waypoint-v0", "physics:\n  dt: 1.0", dict(physics=dict(dt=1.0)), ["dt", "[0.0001, 0.05] s"]),
    ("boat_gym/Waypoint-v0", "physics:\n  no_such: 1", dict(physics=dict(no_such=1)),
     ["unknown PhysicsConfig key", "no_such"]),
    ("boat_gym/Waypoint-v0", "physics: 3", dict(physics=3), ["physics must be a mapping"]),
    ("boat_gym/PathFollow-v0", "randomization:\n  mass_scale: [0.1, 1.2]",
     dict(randomization=dict(mass_scale=(0.1, 1.2))), ["mass_scale[0]", "[0.2, 5]"]),
    ("boat_gym/PathFollow-v0", "randomization:\n  mass_scale: 1.1", dict(randomization=dict(mass_scale=1.1)),
     ["mass_scale", "list of numbers"]),
]  # fmt: skip


@pytest.mark.parametrize("env_id, text, kwargs, parts", BAD, ids=[b[1].split(":")[0] for b in BAD])
def test_bad_config_raises_naming_key_and_range(tmp_path, env_id, text, kwargs, parts):
    for how in ("file", "keywords"):
        with pytest.raises(ValueError) as err:
            if how == "file":  # (the file's keys only: keywords would override them)
                gym.make(env_id, config=write(tmp_path, text + "\n"))
            else:
                gym.make(env_id, **{**CALM, **kwargs})
        for part in parts:
            assert part in str(err.value), (how, str(err.value))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(wavelength=(200.0, 60.0)), "wavelength must be an increasing range"),
        (dict(initial_distance=(5.0, 1.0)), "initial_distance must be an increasing range"),
        (dict(sea_angles=()), "sea_angles must list at least one angle"),
    ],
)
def test_inconsistent_task_configs(kwargs, match):
    env_id = {"wavelength": "boat_gym/PathFollow-v0", "initial_distance": "boat_gym/StationKeeping-v0",
              "sea_angles": "boat_gym/Seakeeping-v0"}[next(iter(kwargs))]  # fmt: skip
    with pytest.raises(ValueError, match=match):
        gym.make(env_id, **{**CALM, **kwargs})


def test_yaml_is_read_with_a_safe_loader(tmp_path):
    marker = tmp_path / "pwned"
    text = f'path_length: !!python/object/apply:os.system ["touch {marker}"]\n'
    with pytest.raises(ValueError, match="safe loader accepts.*python/object/apply"):
        gym.make("boat_gym/PathFollow-v0", config=write(tmp_path, text), **CALM)
    assert not marker.exists()
    with pytest.raises(ValueError, match="safe loader accepts"):
        gym.make(
            "boat_gym/PathFollow-v0",
            config=write(tmp_path, "x: !!python/object:os.Foo {}\n"),
            **CALM,
        )


def test_config_file_that_is_missing_or_not_a_mapping(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        gym.make("boat_gym/StationKeeping-v0", config=str(tmp_path / "nope.yaml"))
    with pytest.raises(ValueError, match="must hold a mapping"):
        gym.make("boat_gym/StationKeeping-v0", config=write(tmp_path, "- 1\n- 2\n"))
    with pytest.raises(ValueError, match="does not exist"):
        gym.make("boat_gym/Seakeeping-v0", config=str(tmp_path / "nope.yaml"))


def test_vector_env_takes_the_config_file():
    cfg = str(path_of("boat_gym/Seakeeping-v0"))
    venv = gym.make_vec("boat_gym/Seakeeping-v0", num_envs=2, vectorization_mode="vector_entry_point",
                        config=cfg, **CALM)  # fmt: skip
    assert venv.unwrapped.spec_cfg == default_spec("boat_gym/Seakeeping-v0", **CALM)
    venv.close()


if __name__ == "__main__":
    if "--write" not in sys.argv:
        sys.exit("usage: python tests/test_configs.py --write  (regenerates configs/env/*.yaml)")
    for env_id in IDS:
        path_of(env_id).write_text(yaml_text(env_id))
        print(f"wrote {path_of(env_id)}")
