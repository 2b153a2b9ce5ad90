"""World.build: one description (SimConfig) -> hull, ocean, wake and world;
the water-model Protocols and their do-nothing versions."""

import math
import subprocess
import sys

import numpy as np
import pytest

from boat_gym import simulator
from boat_gym.config import BoatConfig, PhysicsConfig, SeaConfig
from boat_gym.simulator import SimConfig, boat_hull
from boat_gym.water.models import AmbientSea, WakeModel
from boat_gym.water.ocean import Ocean
from boat_gym.water.spectra import SeaSpectrum, sea_state_wind_speed
from boat_gym.water.wake import Wake, WakeConfig
from boat_gym.water.water import CalmSea, NoWake, Water
from boat_gym.world import World

G = 9.81
CALM = SeaConfig(sea_state=0, wake=False)


def test_default_build_is_the_sea_state_4_ocean_and_the_hull_window_wake():
    w = World.build(3)
    u = sea_state_wind_speed(4)
    amb, wake = w.water.ambient, w.water.wake
    assert isinstance(amb, Ocean) and amb.num_worlds == 3
    np.testing.assert_array_equal(amb.wind_speed, np.full(3, u))
    # patch: 4 Phillips peak wavelengths 2 pi sqrt(2) U^2 / g, at least 50 m
    patch = max(4.0 * 2.0 * math.pi * math.sqrt(2.0) * u * u / G, 50.0)
    assert amb.patch_size == pytest.approx(patch, rel=1e-12)
    np.testing.assert_array_equal(w.water.ambient_index_np, [0, 1, 2])
    assert isinstance(wake, Wake) and wake.num_worlds == 3
    # the hull window: the hull's reach plus one 40 m / 64 texel, each side
    window = 2.0 * (w.hull.reach + 40.0 / 64)
    assert wake.config.hull_window == pytest.approx(window, rel=1e-12)
    assert wake.config.capacity == SeaConfig().wake.capacity
    assert w.max_com_shift == pytest.approx(wake.max_com_shift(w.hull.reach), rel=1e-12)


def test_shared_water_puts_every_boat_on_one_ocean_and_one_wake_world():
    w = World.build(4, SimConfig(), shared_water=True)
    assert w.water.ambient.num_worlds == 1
    np.testing.assert_array_equal(w.water.ambient_index_np, np.zeros(4))
    assert w.water.wake.num_worlds == 1
    assert w.water.wake.config.capacity == 4 * SeaConfig().wake.capacity
    np.testing.assert_array_equal(w.world_of_boat, np.zeros(4))


def test_shared_ocean_is_one_ocean_on_its_own_clock_under_worlds_of_their_own():
    w = World.build(3, SimConfig(), shared_ocean=True)
    assert w.water.ambient.num_worlds == 1
    np.testing.assert_array_equal(w.water.ambient_index_np, np.zeros(3))
    assert w.water.wake.num_worlds == 3
    assert w.water.wake.config.capacity == SeaConfig().wake.capacity
    np.testing.assert_array_equal(w.world_of_boat, np.arange(3))
    for _ in range(3):
        w.step()
    w.reset_worlds([1])
    np.testing.assert_allclose(w.time, [0.3, 0.0, 0.3], atol=1e-12)
    # the ocean keeps its own clock through a world's restart
    np.testing.assert_allclose(w._ambient_times(0.0), [0.3], atol=1e-12)
    with pytest.raises(ValueError, match="shared_water and shared_ocean exclude each other"):
        World.build(2, SimConfig(), shared_water=True, shared_ocean=True)
    with pytest.raises(ValueError, match="shared_ocean must be a bool"):
        World.build(2, SimConfig(), shared_ocean="yes")


def test_calm_sea_without_wake_builds_the_do_nothing_models():
    w = World.build(2, SimConfig(sea=CALM))
    assert isinstance(w.water.ambient, CalmSea) and w.water.calm
    assert isinstance(w.water.wake, NoWake)
    assert w.max_com_shift is None


def test_patch_holds_four_wavelengths_of_the_longest_reset_peak_period():
    """The patch is the widest of: the sea-state wind's Phillips patch, 4
    wavelengths g Tp^2 / (2 pi) of the spectrum, 4 of the longest reset Tp."""
    sea = SeaConfig(sea={"spectrum": "jonswap", "hs": 1.0, "tp": 5.0}, wake=False)
    u = sea_state_wind_speed(4)
    phillips = 4.0 * 2.0 * math.pi * math.sqrt(2.0) * u * u / G  # 301 m
    own = World.build(1, SimConfig(sea=sea)).water.ambient.patch_size
    assert own == pytest.approx(max(phillips, 4.0 * G * 5.0**2 / (2 * math.pi)), rel=1e-9)
    longer = World.build(1, SimConfig(sea=sea, max_peak_period=9.0)).water.ambient.patch_size
    assert longer == pytest.approx(4.0 * G * 9.0**2 / (2 * math.pi), rel=1e-9)


def test_com_shift_allowance_widens_the_wake_window():
    hull = boat_hull(BoatConfig())
    w = World.build(1, SimConfig(max_com_shift=2.0), hull=hull)
    assert w.hull is hull  # handed in, not rebuilt
    expect = min(40.0, 2.0 * (hull.reach + 2.0 + 40.0 / 64))
    assert w.water.wake.config.hull_window == pytest.approx(expect, rel=1e-12)
    assert w.max_com_shift >= 2.0


def test_build_makes_the_hull_once(monkeypatch):
    calls = []
    real = simulator.make_hull

    def counting(*args, **kwargs):
        calls.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(simulator, "make_hull", counting)
    World.build(2, SimConfig())
    assert len(calls) == 1
    World.build(2, SimConfig(), hull=real("motorboat"))
    assert len(calls) == 1


def test_build_equals_assembling_the_parts_by_hand_bit_for_bit():
    """World.build is exactly: hull, Ocean(seeds 0..W-1), Wake(WakeConfig.rl
    with the hull window), Water, World - the same steps to the last bit (one
    process, one machine)."""
    sea, boat, phys = SeaConfig(sea_state=3), BoatConfig(), PhysicsConfig()
    built = World.build(2, SimConfig(sea=sea, boat=boat, physics=phys))
    hull = boat_hull(boat)
    u = sea_state_wind_speed(3)
    ocean = Ocean(
        num_worlds=2,
        resolution=sea.ocean_resolution,
        patch_size=simulator.ocean_patch_size(sea, u),
        wind_speed=u,
        wind_direction=sea.wind_direction,
        choppiness=sea.choppiness,
        seed=[0, 1],
        spectrum=SeaSpectrum.from_sea_state(3),  # the table's sea of WMO 3
    )
    cfg = WakeConfig.rl(
        speed=math.sqrt(G * 2.0 / math.pi),  # the deep-water speed of r = 2 m under g
        hull_window=simulator.wake_hull_window(sea, hull),
    )
    wob = np.arange(2)
    water = Water(2, ambient=ocean, wake=Wake(2, boat_world=wob, config=cfg), ambient_index=wob)
    by_hand = World(2, boat, phys, water=water, world_of_boat=wob, hull=hull)
    for w in (built, by_hand):
        z, _ = w.equilibrium_height()
        w.set_state([0, 1], [(0.0, 0.0, z), (5.0, 3.0, z)])
        for k in range(15):
            w.set_controls([1.0, 0.6], [0.3 * (k % 3 - 1), -0.2])
            w.step()
    assert np.abs(built.velocity()).max() > 0.5  # under way
    assert built.state_np.tobytes() == by_hand.state_np.tobytes()
    assert np.array_equal(built.water.wake.num_particles, by_hand.water.wake.num_particles)


def test_sim_config_rejects_bad_sections_and_bounds():
    with pytest.raises(TypeError, match="sea must be a SeaConfig"):
        SimConfig(sea={"sea_state": 2})
    with pytest.raises(TypeError, match="physics must be a PhysicsConfig"):
        SimConfig(physics=None)
    with pytest.raises(ValueError, match="max_com_shift"):
        SimConfig(max_com_shift=-1.0)
    with pytest.raises(ValueError, match="max_wind_speed"):
        SimConfig(max_wind_speed=float("nan"))
    with pytest.raises(TypeError, match="sim must be a SimConfig"):
        World.build(1, CALM)


def test_sim_config_round_trips_through_a_mapping():
    """from_dict builds SimConfig's sections from mappings (a YAML file's), each
    mapping's keys over the section's default, as SeaConfig's wake; the
    constructor itself takes only configs (above)."""
    from boat_gym.configlang import from_dict

    sim = SimConfig(sea=SeaConfig(sea_state=2), max_com_shift=0.5)
    assert from_dict(SimConfig, sim.to_dict()) == sim
    assert from_dict(SimConfig, {"sea": {"sea_state": 2}}).sea == SeaConfig(sea_state=2)
    with pytest.raises(ValueError, match=r"sea: unknown SeaConfig key\(s\) \['sea_stat'\]"):
        from_dict(SimConfig, {"sea": {"sea_stat": 2}})


def test_env_spec_sizes_the_world_for_its_randomisation():
    from boat_gym.envs.spec import resolve_config
    from boat_gym.envs.waypoint import WaypointConfig

    spec = resolve_config(
        WaypointConfig,
        sea={"spectrum": "jonswap", "hs": 2.0, "tp": 7.5},
        randomization={"com_shift_x": (-3.0, 3.0), "sea_tp": (4.0, 8.0)},
    )
    sim = spec.sim_config()
    assert (sim.sea, sim.boat, sim.physics) == (spec.sea, spec.boat, spec.physics)
    assert sim.max_com_shift == pytest.approx(3.0)
    assert sim.max_peak_period == 8.0
    # a sea-state range sizes the ocean for its roughest code's wind
    spec = resolve_config(WaypointConfig, sea_state=2, randomization={"sea_state": (1, 5)})
    assert spec.sim_config().max_wind_speed == pytest.approx(sea_state_wind_speed(5))
    # with a spectrum a sea-state or wind range would replace it at every reset
    for key, rng in (("sea_state", (1, 5)), ("wind_speed", (5.0, 10.0))):
        with pytest.raises(ValueError, match=f"randomization: {key} draws a new sea of its own"):
            resolve_config(
                WaypointConfig, sea={"spectrum": "jonswap", "hs": 2.0, "tp": 7.5},
                randomization={key: rng},
            )  # fmt: skip
    with pytest.raises(ValueError, match=r"sea \(a spectrum\) and wind_speed \(12.0 m/s\)"):
        resolve_config(
            WaypointConfig, wind_speed=12.0, sea={"spectrum": "jonswap", "hs": 1.0, "tp": 6.0}
        )


# ---------------------------------------------------------------- the Protocols
def test_every_water_model_satisfies_its_protocol():
    from boat_gym.render.synthetic import SinusoidSea, VWake

    for amb in (CalmSea(), Ocean(resolution=16, wind_speed=5.0, seed=0), SinusoidSea(n=8)):
        assert isinstance(amb, AmbientSea), type(amb).__name__
        assert np.shape(amb.wind_direction) == (amb.num_worlds,)
    for wake in (NoWake(2), Wake(2, config=WakeConfig.rl(capacity=64)), VWake(2, m=8)):
        assert isinstance(wake, WakeModel), type(wake).__name__
    assert not isinstance(object(), AmbientSea) and not isinstance(object(), WakeModel)


def test_water_refuses_models_without_the_protocol():
    class NoTime:
        maps = CalmSea().maps
        patch_size, num_worlds, wind_direction = 0.0, 1, np.zeros(1)

        def advance(self, t):
            pass

        def reset(self, worlds=None, **kwargs):
            pass

    with pytest.raises(TypeError, match="ambient must be an AmbientSea"):
        Water(1, ambient=NoTime())
    with pytest.raises(TypeError, match="wake must be a WakeModel"):
        Water(1, wake=object())


def test_do_nothing_models_do_nothing():
    calm, none = CalmSea(), NoWake(2)
    calm.advance(3.5)
    calm.reset()
    np.testing.assert_array_equal(calm.time, [3.5])
    assert calm.patch_size == 0.0 and np.all(calm.wind_direction == 0.0)
    assert np.all(calm.maps == 0.0)
    w = World.build(2, SimConfig(sea=CALM))
    none = w.water.wake
    w.set_state([0, 1], [(0.0, 0.0, 0.0), (3.0, 0.0, 0.0)])
    w.step()
    none.reset([0])
    maps, meta = none.view(w.state)
    assert maps is none.maps and meta is none.meta
    assert np.all(none.maps.to_numpy() == 0.0) and np.all(none.meta.to_numpy() == 0.0)
    assert none.max_com_shift(10.0) is None
    np.testing.assert_array_equal(none.num_particles, [0])
    np.testing.assert_array_equal(w.surface_height([[1.0, 1.0]]), np.zeros((2, 1)))


def test_wake_com_shift_limit_is_the_window_half_width_less_the_reach():
    """64 texels over 40 m (0.625 m), a 9 m window: 16 texels rebuilt, (16/2 - 1)
    texels = 4.375 m covered each side of the centre-of-mass texel."""
    wake = Wake(1, config=WakeConfig.rl(capacity=64, hull_window=9.0))
    assert wake.config.step_resolution == 16
    assert wake.max_com_shift(3.0) == pytest.approx(4.375 - 3.0, abs=1e-12)
    with pytest.raises(ValueError, match="hull_window"):
        wake.max_com_shift(4.5)
    assert Wake(1, config=WakeConfig.rl(capacity=64)).max_com_shift(3.0) is None


# ---------------------------------------------------------------- layout
def test_the_moved_env_names_stay_importable_from_envs_base():
    from boat_gym.envs import actions, base, core, env, geometry, spec, task, vector, waypoint

    assert base.BoatEnv is env.BoatEnv and base.BoatCore is core.BoatCore
    assert base.Task is task.Task and base.resolve_config is spec.resolve_config
    assert base.EnvSpec is spec.EnvSpec and base.validate_actions is actions.validate_actions
    assert base.euler_from_quat is geometry.euler_from_quat
    assert vector.WaypointVectorEnv is waypoint.WaypointVectorEnv


def test_train_record_does_not_import_train_ppo():
    code = "import sys, train.record; sys.exit('train.ppo' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], cwd=".", timeout=120).returncode == 0


def test_boat_params_by_name_and_partial_update():
    """World's named per-boat parameters read back what was set, and an
    update of one of them keeps the others (no layout constants needed)."""
    world = World.build(3, SimConfig(sea=SeaConfig(sea_state=0, wake=False)))
    world.set_boat_params(
        [1], mass_scale=1.2, com_shift=(0.1, -0.05, 0.0), thrust_scale=0.8, current=(0.3, 0.0)
    )
    p = world.boat_params([1])
    assert p["mass"][0] == pytest.approx(1.2 * world.hull.mass)
    np.testing.assert_array_equal(world.boat_mass()[[1]], p["mass"])
    assert p["mass_scale"][0] == pytest.approx(1.2)
    np.testing.assert_allclose(p["com_shift"][0], [0.1, -0.05, 0.0])
    assert p["thrust_scale"][0] == pytest.approx(0.8)
    np.testing.assert_allclose(p["current"][0], [0.3, 0.0])
    world.update_boat_params([1], current=(0.0, -0.5))
    q = world.boat_params([1])
    np.testing.assert_allclose(q["current"][0], [0.0, -0.5])
    for key in ("mass", "mass_scale", "com_shift", "thrust_scale"):
        np.testing.assert_array_equal(q[key], p[key])
    # the other boats keep the defaults
    np.testing.assert_allclose(world.boat_params([0, 2])["mass_scale"], 1.0)
    with pytest.raises(TypeError, match="allowed"):
        world.update_boat_params([0], mass=3.0)
