"""Bad input to the low-level API (World, Hull, Wake, Ocean, SeaSpectrum,
SimConfig) is refused with an error naming the parameter and its range;
nothing is silently coerced, stored out of range or written out of bounds.
Valid input keeps working (and the rollouts stay bit-identical:
tests/test_rollout_digest.py)."""

import numpy as np
import pytest
import trimesh

from boat_gym.config import BoatConfig, PhysicsConfig
from boat_gym.hull.mesh import Hull, box, make_hull
from boat_gym.world import World, friction_coefficient

BOX = BoatConfig(hull="box", hull_params=dict(length=4.0, beam=2.0, depth=1.0), mass=2000.0)


@pytest.fixture(scope="module")
def world():
    return World(2, BOX)


@pytest.fixture(scope="module")
def box_hull():
    return make_hull("box", dict(length=4.0, beam=2.0, depth=1.0), 2000.0)


# ---------------------------------------------------------------- 1: set_state


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(position=(1e39, 0.0, 0.0)), "position"),  # float32 overflow: was stored as inf
        (dict(position=(0.0, 0.0, 2e9)), "position"),
        (dict(position=(0.0, 0.0, 0.0), velocity=(1e39, 0.0, 0.0)), "velocity"),
        (dict(position=(0.0, 0.0, 0.0), velocity=(0.0, 250.0, 0.0)), "max_speed"),
        (dict(position=(0.0, 0.0, 0.0), angular_velocity=(0.0, 0.0, 1e4)), "angular_velocity"),
        (dict(position=(0.0, 0.0, np.nan)), "position"),
        (dict(position=None), "position"),
        (dict(position=[(0.0, 0.0, 0.0)] * 3), "position"),  # 3 rows for 1 boat
        (dict(position=(0.0, 0.0, 0.0), orientation=(1e300, 1e300, 0.0, 0.0)), "orientation"),
    ],
)
def test_set_state_refuses_states_outside_the_blow_up_limits(world, kwargs, name):
    before = world.state_np.copy()
    with pytest.raises(ValueError, match=name):
        world.set_state([0], **kwargs)
    np.testing.assert_array_equal(world.state_np, before)


def test_set_state_names_the_world_limits(world):
    with pytest.raises(ValueError, match=r"max_speed = 200 m/s"):
        world.set_state([0], (0.0, 0.0, 0.0), velocity=(300.0, 0.0, 0.0))
    with pytest.raises(ValueError, match=r"1000 rad/s"):
        world.set_state([0], (0.0, 0.0, 0.0), angular_velocity=(0.0, 1001.0, 0.0))
    world.set_state([0], (0.0, 0.0, 0.0), velocity=(199.0, 0.0, 0.0))  # within: fine


# ---------------------------------------------------------------- 3: blow-up


def test_a_blown_up_boat_reports_zero_forces_and_the_other_boat_is_untouched():
    phys = PhysicsConfig(max_speed=1.0)
    w = World(2, BOX, phys)
    alone = World(2, BOX, phys)
    z, _ = w.equilibrium_height()
    for x in (w, alone):
        x.set_state([0, 1], [(0.0, 0.0, 5.0), (20.0, 0.0, z)])  # boat 0 falls past 1 m/s
    alone.set_state([0], (0.0, 0.0, z))
    for _ in range(10):
        w.step()
        alone.step()
    assert w.blown_up().tolist() == [True, False]
    for name, f in w.forces().items():
        assert np.all(np.isfinite(f)), name
        assert np.all(f[0] == 0.0), name
        np.testing.assert_array_equal(f[1], alone.forces()[name][1])
    for get in ("submerged_volume", "wetted_area", "waterline_length", "friction_coefficient"):
        assert getattr(w, get)()[0] == 0.0
    assert np.all(np.isfinite(w.mechanical_energy()))
    np.testing.assert_array_equal(w.state_np[1], alone.state_np[1])


# ---------------------------------------------------------------- 6: indices


@pytest.mark.parametrize("bad", [1.7, True, -1, 2, [0.5], [0, True], "0", [[0]]])
def test_boat_indices_must_be_ints_in_range(world, bad):
    with pytest.raises(ValueError, match=r"boats must be ints in \[0, 1\]"):
        world.set_state(bad, (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match=r"boats must be ints in \[0, 1\]"):
        world.set_boat_params(bad)
    with pytest.raises(ValueError, match=r"boats must be ints in \[0, 1\]"):
        world.boat_params(bad)
    with pytest.raises(ValueError, match=r"boats must be ints in \[0, 1\]"):
        world.update_boat_params(bad, mass_scale=1.0)


@pytest.mark.parametrize("bad", [0.5, True, -1, 2, [1.7]])
def test_world_indices_must_be_ints_in_range(world, bad):
    with pytest.raises(ValueError, match=r"worlds must be ints in \[0, 1\]"):
        world.reset_worlds(bad)


def test_valid_indices_still_work(world):
    world.set_state(np.int64(1), (0.0, 0.0, 0.0))
    world.set_state(np.array([0, 1], dtype=np.int32), (0.0, 0.0, 0.0))
    world.set_boat_params([], mass_scale=1.0)
    world.reset_worlds(np.array([], dtype=np.int64))
    world.reset_worlds([1])


@pytest.mark.parametrize("bad", [[0.5, 1.7], [0, -1], [True, False], [0], "ab"])
def test_world_of_boat_must_be_ints(bad):
    with pytest.raises(ValueError, match="world_of_boat"):
        World(2, BOX, world_of_boat=bad)


def test_build_world_checks_world_of_boat():
    from boat_gym.simulator import build_world

    with pytest.raises(ValueError, match=r"world_of_boat must have shape \(2,\)"):
        build_world(2, world_of_boat=[0])
    with pytest.raises(ValueError, match="world_of_boat must be ints"):
        build_world(2, world_of_boat=[0.5, 1.7])


# ---------------------------------------------------------------- 8, 9: hulls


def _open_box():
    m = box(4.0, 2.0, 1.0, divisions=1)
    m.update_faces(np.arange(len(m.faces)) != 0)
    return m


def test_from_mesh_refuses_an_open_mesh():
    with pytest.raises(ValueError, match="not watertight"):
        Hull.from_mesh(_open_box(), 2000.0)


def test_from_mesh_uses_an_inverted_mesh_turned_outward(box_hull):
    m = box(4.0, 2.0, 1.0)
    inverted = m.copy()
    inverted.invert()
    assert inverted.volume < 0
    hull = Hull.from_mesh(inverted, 2000.0)
    assert inverted.volume < 0  # the caller's mesh is left as it was
    assert hull.volume == pytest.approx(8.0, rel=1e-9)
    np.testing.assert_allclose(hull.inertia, box_hull.inertia, rtol=1e-9)


def test_from_mesh_refuses_an_inconsistent_winding():
    m = box(4.0, 2.0, 1.0, divisions=1)
    faces = m.faces.copy()
    faces[0] = faces[0][::-1]
    with pytest.raises(ValueError, match="watertight|oriented"):
        Hull.from_mesh(trimesh.Trimesh(m.vertices, faces, process=False), 2000.0)


def test_from_mesh_names_a_zero_volume():
    v = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0.3, 0.3, 0]])
    f = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])  # a closed, flat tetrahedron
    flat = trimesh.Trimesh(v, f, process=False)
    assert flat.is_watertight
    with pytest.raises(ValueError, match="encloses no volume"):
        Hull.from_mesh(flat, 2000.0)


def test_from_mesh_keeps_the_centre_of_mass_within_the_extents():
    m = box(4.0, 2.0, 1.0)
    with pytest.raises(ValueError, match="com_offset must keep the centre of mass within"):
        Hull.from_mesh(m, 2000.0, com_offset=(3.9, 0.0, 0.0))  # 1.9 m outside the 4 m box
    Hull.from_mesh(m, 2000.0, com_offset=(1.9, 0.0, 0.0))  # inside: fine


@pytest.mark.parametrize("mass", [True, "1000", None, np.nan, 0.5])
def test_from_mesh_mass_must_be_a_number(mass):
    with pytest.raises(ValueError, match="mass must be"):
        Hull.from_mesh(box(4.0, 2.0, 1.0), mass)


def test_from_mesh_takes_a_trimesh():
    with pytest.raises(TypeError, match="mesh must be a trimesh.Trimesh"):
        Hull.from_mesh("box", 2000.0)


@pytest.mark.parametrize(
    "change, name",
    [
        (lambda h: dict(vertices=h.vertices[:, :2]), "vertices"),
        (lambda h: dict(vertices=np.where(h.vertices > 1, np.nan, h.vertices)), "vertices"),
        (lambda h: dict(faces=h.faces.astype(np.float64)), "faces"),
        (lambda h: dict(faces=h.faces + len(h.vertices)), "faces"),
        (lambda h: dict(inertia=h.inertia + np.triu(np.ones((3, 3)), 1) * 100.0), "inertia"),
        (lambda h: dict(inertia=-h.inertia), "inertia"),
        (lambda h: dict(mass=0.0), "mass"),
        (lambda h: dict(volume=-1.0), "volume"),
        (lambda h: dict(thrust_point=np.array([np.inf, 0.0, 0.0])), "thrust_point"),
        (lambda h: dict(physics_vertices=h.vertices), "physics_faces"),
    ],
)
def test_a_hull_given_to_world_is_checked(box_hull, change, name):
    import dataclasses

    bad = dataclasses.replace(box_hull, **change(box_hull))
    with pytest.raises(ValueError, match=f"Hull.{name}"):
        World(1, bad)
    with pytest.raises(ValueError, match=f"Hull.{name}"):
        World(1, hull=bad)


# ---------------------------------------------------------------- 4: classes


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(physics={"dt": 0.01}), "physics must be a PhysicsConfig"),
        (dict(boat="box"), "boat must be a BoatConfig or a Hull"),
        (dict(hull="box"), "hull must be a Hull"),
        (dict(water="calm"), "water must be a Water"),
    ],
)
def test_world_parts_of_the_wrong_class_are_type_errors(kwargs, name):
    with pytest.raises(TypeError, match=name):
        World(1, **kwargs)


def test_set_physics_checks_before_storing():
    w = World(1, BOX)
    before = w.physics
    for bad in (None, {"dt": 0.01}):
        with pytest.raises(TypeError, match="physics must be a PhysicsConfig"):
            w.set_physics(bad)
        assert w.physics is before
    w.step()  # the world still works


# ---------------------------------------------------------------- 5: set_physics


def test_set_physics_refuses_a_density_in_which_the_boat_sinks():
    heavy = BoatConfig(hull="box", hull_params=dict(length=4.0, beam=2.0, depth=1.0), mass=7800.0)
    w = World(1, heavy)  # floats in 1000 kg/m^3: at most 8000 kg
    before = w.physics
    with pytest.raises(ValueError, match=r"rho = 900 kg/m\^3.*7800 kg"):
        w.set_physics(before.replace(rho=900.0))
    assert w.physics is before
    w.set_boat_params(mass_scale=0.5)
    w.set_physics(before.replace(rho=900.0))  # 3900 kg floats
    with pytest.raises(ValueError, match="mass_scale"):
        w.set_boat_params(mass_scale=1.0)  # the floating limit follows rho


def test_equilibrium_height_follows_the_density():
    w = World(1, BOX)
    z1, _ = w.equilibrium_height()
    w.set_physics(w.physics.replace(rho=500.0))
    z2, _ = w.equilibrium_height()
    assert z2 < z1 - 0.2  # twice the draft: 0.25 -> 0.5 m
    fresh = World(1, BOX, PhysicsConfig(rho=500.0))
    assert z2 == fresh.equilibrium_height()[0]


# ---------------------------------------------------------------- 13: read-only


def test_the_accessors_are_read_only(world):
    world.step()
    arrays = [
        world.state_np,
        world.position(),
        world.orientation(),
        world.velocity(),
        world.angular_velocity(),
        world.submerged_volume(),
        world.wetted_area(),
        world.waterline_length(),
        world.friction_coefficient(),
        *world.forces().values(),
    ]
    for a in arrays:
        with pytest.raises(ValueError, match="read-only"):
            a[...] = 0.0


# ---------------------------------------------------------------- 10: controls


@pytest.mark.parametrize(
    "throttle, rudder, name",
    [
        (True, 0.0, "throttle"),
        (0.0, False, "rudder"),
        (None, 0.0, "throttle must be a number"),
        ("1", 0.0, "throttle"),
        ([1.0, 1.0, 1.0], 0.0, "throttle"),
        ([0.5, True], 0.0, "throttle"),
        (0.0, np.zeros((2, 1)), "rudder"),
        (np.nan, 0.0, "finite"),
    ],
)
def test_set_controls_refuses_non_numbers_and_wrong_shapes(world, throttle, rudder, name):
    with pytest.raises(ValueError, match=name):
        world.set_controls(throttle, rudder)


def test_set_controls_clips_as_the_envs_do():
    far, edge = World(2, BOX), World(2, BOX)
    far.set_controls(5.0, np.array([-5.0, 0.5]))
    edge.set_controls(1.0, np.array([-1.0, 0.5]))
    np.testing.assert_array_equal(far.controls_applied(), edge.controls_applied())


@pytest.mark.parametrize(
    "kwargs", [dict(mass_scale=True), dict(thrust_scale="1"), dict(com_shift=(True, 0, 0))]
)
def test_boat_params_must_be_numbers(world, kwargs):
    name = next(iter(kwargs))
    with pytest.raises(ValueError, match=name):
        world.set_boat_params(**kwargs)


# ---------------------------------------------------------------- 14: parts agree


def test_world_of_boat_must_match_the_wake():
    from boat_gym.water.wake import Wake
    from boat_gym.water.water import Water

    water = Water(2, wake=Wake(2))  # worlds 0 and 1
    with pytest.raises(ValueError, match="world_of_boat .* the wake's boat_world"):
        World(2, BOX, water=water, world_of_boat=[0, 0])
    World(2, BOX, water=water, world_of_boat=[0, 1])


def test_boats_of_one_ambient_world_share_a_clock():
    from boat_gym.water.ocean import Ocean
    from boat_gym.water.water import Water

    water = Water(2, ambient=Ocean(16, 50.0, num_worlds=2, seed=0), ambient_index=[0, 0])
    with pytest.raises(ValueError, match="ambient world 0"):
        World(2, BOX, water=water, world_of_boat=[0, 1])


def test_a_hull_that_is_not_the_boats_is_refused(box_hull):
    wigley = BoatConfig(hull="wigley", mass=50.0)
    with pytest.raises(ValueError, match="is not the hull of boat"):
        World(1, wigley, hull=box_hull)
    w = World(1, hull=box_hull)  # the hull alone describes the boat
    assert w.boat.hull == "box" and w.boat.mass == box_hull.mass
    assert World(1, BOX, hull=box_hull).hull is box_hull


# ---------------------------------------------------------------- 15: friction


@pytest.mark.parametrize(
    "reynolds, kwargs, name",
    [
        ([100.0, np.nan, -1.0], {}, "reynolds"),
        ([-1.0], {}, "reynolds"),
        ([1e5], dict(reynolds_min=0.0), "reynolds_min"),
        ([1e5], dict(reynolds_min=np.nan), "reynolds_min"),
        ("1e5", {}, "reynolds"),
    ],
)
def test_friction_coefficient_checks_its_inputs(reynolds, kwargs, name):
    with pytest.raises(ValueError, match=name):
        friction_coefficient(reynolds, **kwargs)


# ---------------------------------------------------------------- 16: messages


def test_the_com_shift_limit_names_the_world_level_knob():
    from boat_gym.config import SeaConfig
    from boat_gym.simulator import SimConfig

    w = World.build(1, SimConfig(sea=SeaConfig(sea_state=0)))
    with pytest.raises(ValueError, match="SimConfig.max_com_shift"):
        w.set_boat_params(com_shift=(4.9, 0.0, 0.0))


# ---------------------------------------------------------------- 12: SimConfig bounds


@pytest.mark.parametrize(
    "key, match",
    [("max_wind_speed", r"max_wind_speed must be in \[0, 40\]"), ("max_peak_period", r"\[0, 60\]")],
)
def test_sim_config_bounds_the_reset_maxima_by_the_options_ranges(key, match):
    from boat_gym.simulator import SimConfig

    with pytest.raises(ValueError, match=match):
        SimConfig(**{key: 1e9})
    SimConfig(**{key: 30.0})


# ---------------------------------------------------------------- 7, 17: wake


@pytest.fixture(scope="module")
def wake():
    from boat_gym.water.wake import Wake

    return Wake(1)


ROW = [0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.05, 1e-3]


@pytest.mark.parametrize("world", [5, 1, -1, 0.0, True, "0"])
def test_wake_world_indices_must_be_in_range(wake, world):
    with pytest.raises(ValueError, match=r"world must be an int in \[0, 0\]"):
        wake.add_particles(world, [ROW])
    with pytest.raises(ValueError, match=r"world must be an int in \[0, 0\]"):
        wake.particles(world)
    with pytest.raises(ValueError, match=r"world must be an int in \[0, 0\]"):
        wake.displacement([[0.0, 0.0]], world)


@pytest.mark.parametrize(
    "rows, match",
    [
        ([[np.nan, *ROW[1:]]], "rows must be finite"),
        ([ROW[:7]], r"rows must have shape \(N, 8\)"),
        (ROW * 2, r"rows must have shape \(N, 8\)"),  # 16 numbers: had become 2 rows
        ([["a"] * 8], "rows must be an"),
    ],
)
def test_wake_particle_rows_are_checked(wake, rows, match):
    before = wake.num_particles.copy()
    with pytest.raises(ValueError, match=match):
        wake.add_particles(0, rows)
    np.testing.assert_array_equal(wake.num_particles, before)


def test_wake_clock_and_switch_are_checked(wake):
    with pytest.raises(ValueError, match="t must be finite"):
        wake.set_time(np.nan)
    with pytest.raises(ValueError, match="t must be a number"):
        wake.set_time("1")
    with pytest.raises(ValueError, match="active must be a bool"):
        wake.set_active(2)
    with pytest.raises(ValueError, match=r"worlds must be ints in \[0, 0\]"):
        wake.reset([0.5])
    wake.set_time(1.0)
    assert wake.time()[0] == 1.0


@pytest.mark.parametrize("num", [2.7, True, 0])
def test_wake_boat_count_is_an_int(num):
    from boat_gym.water.wake import Wake

    with pytest.raises(ValueError, match="num_boats must be an int >= 1"):
        Wake(num)


# ---------------------------------------------------------------- 17: ocean, spectra


def test_ocean_flags_and_times_are_checked():
    from boat_gym.water.ocean import Ocean

    with pytest.raises(ValueError, match="normals must be a bool"):
        Ocean(16, 50.0, normals="no")
    sea = Ocean(16, 50.0, seed=0)
    with pytest.raises(ValueError, match="t must be a number"):
        sea.advance(True)
    assert sea.time[0] == 0.0
    sea.advance(np.int64(2))
    assert sea.time[0] == 2.0


def test_sea_spectrum_fields_are_checked():
    from boat_gym.water.spectra import SeaSpectrum

    with pytest.raises(ValueError, match="SeaSpectrum kind must be one of"):
        SeaSpectrum("foo")
    with pytest.raises(ValueError, match=r"missing \['gamma'\]"):
        SeaSpectrum("jonswap", {"hs": 1.0, "tp": 5.0})
    earth = SeaSpectrum.jonswap(1.0, 6.0)
    moon = SeaSpectrum.pierson_moskowitz(1.0, 10.0, gravity=1.62)
    with pytest.raises(ValueError, match="share one gravity"):
        SeaSpectrum.sum(earth, moon)
    with pytest.raises(ValueError, match="share one gravity"):
        earth + moon
    assert (earth + SeaSpectrum.pierson_moskowitz(1.0, 10.0)).hs == pytest.approx(2**0.5)
