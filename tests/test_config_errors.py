"""Bad configuration input raises at construction (gymnasium.make), a
ValueError (a ConfigTypeError, also a TypeError, for a value of the wrong
kind) naming the key and its allowed range; valid input still works."""

import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
import trimesh

import boat_gym  # noqa: F401
from boat_gym.config import BoatConfig, ConfigTypeError, SeaConfig, from_dict, load_yaml
from boat_gym.envs.randomize import ResetOptions
from boat_gym.envs.spec import RandomizationConfig, resolve_config
from boat_gym.envs.waypoint import WaypointConfig
from boat_gym.hull.mesh import make_hull

W0 = "boat_gym/Waypoint-v0"
W1 = "boat_gym/Waypoint-v1"
JONSWAP = {"spectrum": "jonswap", "hs": 2.0, "tp": 7.5}
RANGES = [f.name for f in RandomizationConfig.__dataclass_fields__.values()]


def spec(**kwargs):
    return resolve_config(WaypointConfig, **kwargs)


# ------------------------------------------------------------- 1. reversed ranges
@pytest.mark.parametrize("key", RANGES)
def test_reversed_randomization_range_names_the_key(key):
    extra = {"sea": JONSWAP} if key.startswith("sea_") and key != "sea_state" else {}
    bad = (5, 2) if key == "sea_state" else (2, 0.5)
    with pytest.raises(ValueError, match=rf"randomization: {key} must be an increasing range "):
        gym.make(W0, randomization={key: bad}, **extra)
    with pytest.raises(ValueError, match=r"low <= high.*got \((5, 2|2, 0\.5)\)"):
        spec(randomization={key: bad}, **extra)


@pytest.mark.parametrize("key", RANGES)
def test_increasing_and_equal_ranges_are_accepted(key):
    extra = {"sea": JONSWAP} if key.startswith("sea_") and key != "sea_state" else {}
    for good in ((2, 3), (2, 2)) if key == "sea_state" else ((0.5, 2), (1.5, 1.5)):
        r = spec(randomization={key: good}, **extra).randomization
        assert getattr(r, key) == tuple(good)


def test_reversed_task_range_names_the_key():
    with pytest.raises(ValueError, match=r"initial_speed must be an increasing range.*\[0, 30\]"):
        gym.make(W0, initial_speed=(5, 1))
    assert spec(initial_speed=(1, 5)).task.initial_speed == (1.0, 5.0)
    assert spec(initial_speed=(3, 3)).task.initial_speed == (3.0, 3.0)


def test_reversed_multi_boat_range_names_the_key():
    from boat_gym.multi import parallel_env

    with pytest.raises(ValueError, match="initial_speed must be an increasing range"):
        parallel_env("crossing", initial_speed=(3, 2))


def test_a_vector_pair_is_not_a_range():
    # reset option current = (x, y), not (low, high)
    assert ResetOptions(current=(1.0, -1.0)).current == (1.0, -1.0)


# -------------------------------------------- 2. integer ranges, spectrum ranges
def test_integer_range_rejects_fractions():
    with pytest.raises(
        ValueError, match=r"sea_state\[0\] must be an integer in \[0, 6\], got 1\.5"
    ):
        gym.make(W0, randomization={"sea_state": (1.5, 3)})
    r = spec(randomization={"sea_state": (1.0, 3)}).randomization
    assert r.sea_state == (1, 3) and all(type(v) is int for v in r.sea_state)


@pytest.mark.parametrize("key", ["sea_hs", "sea_tp", "sea_direction"])
def test_spectrum_ranges_need_a_spectrum(key):
    with pytest.raises(ValueError, match=rf"randomization: {key} needs a sea= spectrum"):
        gym.make(W0, randomization={key: (1.0, 2.0)})
    assert getattr(spec(sea=JONSWAP, randomization={key: (1, 2)}).randomization, key) == (1, 2)


def test_reversed_peak_period_range():
    with pytest.raises(ValueError, match=r"randomization: sea_tp must be an increasing range"):
        gym.make(W0, sea=JONSWAP, randomization={"sea_tp": (8, 4)})


# ------------------------------------------------------------------ 3. gravity
def test_gravity_zero_is_rejected_at_make():
    with pytest.raises(ValueError, match=r"physics: gravity must be in \(0, 20\] m/s\^2, got 0"):
        gym.make(W0, physics={"gravity": 0})
    with pytest.raises(ValueError, match="gravity"):
        gym.make(W0, physics={"gravity": 0.0}, sea_state=0)
    assert spec(physics={"gravity": 1e-3}).physics.gravity == 1e-3
    assert spec(physics={"gravity": 20}).physics.gravity == 20.0


# ------------------------------------------------------- 4. sections, None rule
@pytest.mark.parametrize("bad", [[], 0, False, "", 3.0])
@pytest.mark.parametrize("key", ["physics", "randomization", "wake", "sea", "hull_params"])
def test_a_section_that_is_not_a_mapping(key, bad):
    if key == "wake" and bad is False:
        pytest.skip("wake=false is the wake's on / off shorthand")
    with pytest.raises(
        ConfigTypeError, match=rf"{key} must be a mapping.*got {type(bad).__name__}"
    ):
        gym.make(W0, **{key: bad})
    # a TypeError, and a ValueError as every other config error
    with pytest.raises(TypeError, match=key):
        spec(**{key: bad})
    with pytest.raises(ValueError, match=key):
        spec(**{key: bad})


def test_none_means_the_ids_default():
    base = gym.make(W1).unwrapped.spec_cfg
    assert base.physics.crossflow_drag == 0.6
    assert base.randomization.current_speed == (0.3, 1.0)
    for kwargs in ({"physics": None}, {"physics": {}}, {"randomization": None}, {"wake": None}):
        s = gym.make(W1, **kwargs).unwrapped.spec_cfg
        assert s.physics == base.physics and s.randomization == base.randomization, kwargs
        assert s.sea.wake == base.sea.wake
    assert spec(hull_params=None).boat.hull_params == {}
    assert spec(wake=None).sea.wake == SeaConfig().wake


def test_yaml_section_with_every_key_commented_out(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("physics:\n  # dt: 0.02\nrandomization:\nwake:\n")
    s = gym.make(W1, config=str(path)).unwrapped.spec_cfg
    assert s.physics.crossflow_drag == 0.6 and s.randomization.current_speed == (0.3, 1.0)


# ------------------------------------------------------------------ 5. hull_params
@pytest.mark.parametrize(
    "hull, params, match",
    [
        ("box", {"length": "a"}, r"hull_params: length must be a number in \[0\.001, 1000\] m"),
        ("box", {"length": None}, r"hull_params: length must be a number in \[0\.001, 1000\] m"),
        ("box", {"length": math.nan}, r"hull_params: length must be finite"),
        ("motorboat", {"deadrise_deg": "x"}, r"hull_params: deadrise_deg must be a number in \[0, 35\]"),
        ("motorboat", {"deadrise_deg": 40}, r"hull_params: deadrise_deg must be in \[0, 35\]"),
        ("motorboat", {"bow_rise": 5.0}, r"hull_params: bow_rise .* must be in \[0, 0\.9\) m"),
        ("motorboat", {"parallel_fraction": 1.0}, r"hull_params: parallel_fraction must be in \[0, 1\)"),
        ("wigley", {"nx": 2.5}, r"hull_params: nx must be an integer in \[4, 256\]"),
        ("box", {"divisions": 3}, r"hull_params: divisions must be a power of two in \[1, 256\], got 3"),
        ("box", {"divisions": 5}, r"hull_params: divisions must be a power of two"),
        ("box", {"divisions": 0}, r"hull_params: divisions must be a power of two"),
    ],
)  # fmt: skip
def test_bad_hull_params_name_the_key(hull, params, match):
    with pytest.raises(ValueError, match=match):
        gym.make(W0, hull=hull, hull_params=params)


def test_box_divisions_powers_of_two():
    faces = [len(make_hull("box", {"divisions": n}).faces) for n in (1, 2, 4, 8)]
    assert faces == [12, 48, 192, 768]


@pytest.fixture
def mesh_file(tmp_path):
    path = tmp_path / "box.stl"
    trimesh.creation.box(extents=(4.0, 2.0, 1.0)).export(path)
    return str(path)


@pytest.mark.parametrize("scale", [0, math.nan, -1, "2", None, 1e4])
def test_bad_mesh_scale_names_scale(mesh_file, scale):
    with pytest.raises(ValueError, match=r"hull_params: scale must be .*\(0, 1000\]"):
        gym.make(W0, hull=mesh_file, hull_params={"scale": scale})


def test_mesh_scale_is_applied(mesh_file):
    small = make_hull(mesh_file, {"scale": 0.5}, mass=100.0)
    assert np.ptp(small.vertices[:, 0]) == pytest.approx(2.0)
    gym.make(W0, hull=mesh_file, hull_params={"scale": 2})


# --------------------------------------------------------------------- 6. YAML
def test_config_inside_a_config_file(tmp_path):
    path = tmp_path / "a.yaml"
    path.write_text("config: b.yaml\n")
    with pytest.raises(ValueError, match="sets 'config': a config file cannot name another") as e:
        gym.make(W0, config=str(path))
    assert "did you mean" not in str(e.value)
    with pytest.raises(ValueError, match="config mapping sets 'config'"):
        spec(config={"config": "b.yaml"})


def test_deprecated_key_conflicts_with_its_new_key():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        with pytest.raises(ValueError, match=r"'wake_size' \(deprecated\) and wake\['map_size'\]"):
            gym.make(W0, wake_size=30, wake={"map_size": 50})
        with pytest.raises(ValueError, match="wake_size"):
            from_dict(SeaConfig, {"wake_size": 30, "wake": {"map_size": 50}})
        assert spec(wake_size=30).sea.wake.map_size == 30.0
        assert spec(wake_size=30, wake={"capacity": 1024}).sea.wake.map_size == 30.0


def test_duplicate_yaml_keys_name_the_key_and_lines(tmp_path):
    path = tmp_path / "dup.yaml"
    path.write_text("sea_state: 2\nwake: false\nsea_state: 3\n")
    with pytest.raises(ValueError, match=r"'sea_state' is given twice, at line 1 and line 3"):
        gym.make(W0, config=str(path))
    path.write_text("physics:\n  dt: 0.02\n  dt: 0.01\n")
    with pytest.raises(ValueError, match=r"'dt' is given twice, at line 2 and line 3"):
        load_yaml(path)
    path.write_text("a: &x {b: 1}\nc:\n  <<: *x\n  d: 2\n")  # merge keys still work
    assert load_yaml(path) == {"a": {"b": 1}, "c": {"b": 1, "d": 2}}


def test_boat_config_none_hull_params_is_the_default():
    assert BoatConfig(hull_params=None).hull_params == {}
