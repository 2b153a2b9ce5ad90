"""The wake coupled to whole boats: its envelope, boats feeling each other's
wakes, and the switch."""

import math

import numpy as np
import pytest

from boat_gym.config import BoatConfig, PhysicsConfig
from boat_gym.water.wake import Wake, WakeConfig
from boat_gym.water.water import Water
from boat_gym.world import World


def _world(num_boats, wake_cfg=None, world_of_boat=None):
    wob = np.zeros(num_boats, dtype=np.int64) if world_of_boat is None else world_of_boat
    wake = None
    if wake_cfg is not None:
        wake = Wake(num_boats, boat_world=wob, config=wake_cfg)
    water = Water(num_boats, wake=wake)
    return World(num_boats, BoatConfig(), PhysicsConfig(), water=water, world_of_boat=wob)


def test_boat_wake_envelope_half_angle():
    """A motorboat at U > c leaves particles inside the cone of half-angle asin(c/U)."""
    cfg = WakeConfig(capacity=100_000, map_resolution=64, map_size=40.0, min_amplitude=1e-6)
    c = cfg.particle_speed
    w = _world(1, cfg)
    z, _ = w.equilibrium_height()
    U = 2.6 * c  # 6.5 m/s
    w.set_state([0], (0.0, 0.0, z), velocity=(U, 0.0, 0.0))
    # hold the speed: tow the boat at constant U (reset the velocity each step)
    for _ in range(80):
        w.step()
        s = w.state_np[0].copy()
        w.set_state([0], (s[0], 0.0, s[2]), velocity=(U, 0.0, s[9]))
    xs = w.position()[0, 0]
    p = w.water.wake.particles(0)
    behind = xs - p["position"][:, 0]
    strong = np.abs(p["amplitude"]) > 1e-3 * np.abs(p["amplitude"]).max()
    # the edge of the wake: widest particle in two stations behind the boat;
    # its slope is the envelope (the hull's beam only offsets the edge)
    edge = []
    for d in (15.0, 35.0):
        sel = strong & (np.abs(behind - d) < 2.0)
        assert sel.sum() > 10
        edge.append(np.abs(p["position"][sel, 1]).max())
    angle = math.atan((edge[1] - edge[0]) / 20.0)
    assert angle == pytest.approx(math.asin(c / U), rel=0.15)


@pytest.mark.parametrize("speed", [6.5, 9.16])
def test_envs_wake_leaves_a_v_in_the_height_field(speed):
    """Under the envs' default wake settings (build_world from SeaConfig()),
    the V's edge in water_height's field (the outermost point above 2 % of
    the crest, 4-19 m behind the boat) has the half-angle asin(c/U) of the
    particles' Mach cone within 15 % (measured 1.01 and 0.98 of it)."""
    from boat_gym.water.wake_shape import wake_half_angle

    r = wake_half_angle(speed)
    assert r["expected"] == pytest.approx(math.degrees(math.asin(r["particle_speed"] / speed)))
    assert r["angle"] == pytest.approx(r["expected"], rel=0.15)


def test_coarse_min_amplitude_loses_the_v():
    """The measurement can fail: with a 2e-3 m minimum amplitude the split
    children at the V's edges are dropped and the edge does not widen (at
    1e-3 m enough of them survive for an edge, depending on the hull's
    physics mesh and step)."""
    from boat_gym.config import SeaConfig
    from boat_gym.water.wake_shape import wake_half_angle

    r = wake_half_angle(6.5, SeaConfig(wake={"min_amplitude": 2e-3}))
    assert r["angle"] < 0.5 * r["expected"]


def _crossing(wake_on: bool):
    """Boat 0 runs east along y = 0; boat 1 runs north across its track."""
    cfg = WakeConfig.rl(capacity=20_000) if wake_on else None
    w = _world(2, cfg)
    z, _ = w.equilibrium_height()
    q_north = (math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4))
    w.set_state([0, 1], [(0.0, 0.0, z), (40.0, -30.0, z)], [(1, 0, 0, 0), q_north])
    heave, roll = [], []
    for k in range(140):
        w.set_controls([1.0, 0.0 if k < 40 else 0.8], [0.0, 0.0])
        w.step()
        y1 = w.position()[1, 1]
        if -8.0 < y1 < 8.0:  # boat 1 is crossing boat 0's track
            heave.append(w.velocity()[1, 2])
            roll.append(w.angular_velocity()[1, 1])  # heading north: roll is about world y
    return np.std(heave), np.std(roll), len(heave)


def test_crossing_a_wake_gives_more_heave_and_roll_than_calm_water():
    h_calm, r_calm, n_calm = _crossing(False)
    h_wake, r_wake, n_wake = _crossing(True)
    assert n_calm > 5 and n_wake > 5
    assert h_wake > 1.5 * h_calm
    assert r_wake > 1.5 * r_calm


def test_wake_switch_gives_exactly_the_ambient_surface():
    import gymnasium as gym

    import boat_gym  # noqa: F401

    pts = np.stack(np.meshgrid(np.linspace(-15, 15, 7), np.linspace(-15, 15, 7)), -1).reshape(-1, 2)
    heights = {}
    for wake in (True, False):
        env = gym.make("boat_gym/Waypoint-v0", sea_state=0, wake=wake)
        env.reset(seed=0)
        for _ in range(30):
            _, _, _, _, info = env.step(np.array([1.0, 0.0], np.float32))
        heights[wake] = env.unwrapped.water_height(info["position"][:2] + pts)
        if wake:
            assert info["num_wave_particles"] > 0
        else:
            assert info["num_wave_particles"] == 0
    assert np.abs(heights[True]).max() > 1e-3  # the wake is there
    assert np.all(heights[False] == 0.0)  # calm water and no wake: exactly flat


def test_hull_window_wake_gives_the_same_motion():
    """Two boats crossing each other's wakes move the same whether every step
    rebuilds the whole 40 m maps or only the hull windows: the texels are
    identical; only the last bits of the bilinear weights differ (they are
    measured from each map's own origin), so 10 s of motion agree to 1e-3."""
    runs = []
    for window in (None, 9.0):
        w = _world(2, WakeConfig.rl(capacity=20_000, hull_window=window))
        z, _ = w.equilibrium_height()
        q_north = (math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4))
        w.set_state([0, 1], [(0.0, 0.0, z), (30.0, -20.0, z)], [(1, 0, 0, 0), q_north])
        for k in range(100):
            w.set_controls([1.0, 0.0 if k < 30 else 0.8], [0.0, 0.0])
            w.step()
        runs.append(w.state_np.copy())
    assert np.abs(runs[0][:, 7:10]).max() > 1.0  # they are under way
    np.testing.assert_allclose(runs[1], runs[0], rtol=0.0, atol=1e-3)


def test_com_shift_beyond_the_hull_window_is_refused():
    import gymnasium as gym

    import boat_gym  # noqa: F401

    env = gym.make("boat_gym/Waypoint-v0", sea_state=0)
    limit = env.unwrapped.core.world.max_com_shift
    assert limit >= 1.0
    env.reset(seed=0, options={"com_shift": (0.5, 0.3, 0.0)})
    with pytest.raises(ValueError, match="com_shift"):
        env.reset(seed=0, options={"com_shift": (limit + 0.5, 0.0, 0.0)})
    # a wider randomisation range widens the window
    env2 = gym.make("boat_gym/Waypoint-v0", sea_state=0, randomization={"com_shift_x": (-3.0, 3.0)})
    assert env2.unwrapped.core.world.max_com_shift >= 3.0
    env2.reset(seed=0, options={"com_shift": (2.9, 0.0, 0.0)})


def _towed_wake(current, through_water, dt=0.025, duration=4.0):
    """A motorboat towed at ``through_water`` (x, y) m/s through calm water
    moving at ``current`` m/s, heading +x, for ``duration`` s at physics step
    ``dt`` (4 substeps a control step): the wake's heights (m) at 400 points
    fixed to the boat (a 20 m square around it)."""
    cfg = WakeConfig(capacity=100_000, min_amplitude=1e-6, damping_time=10.0)
    wake = Wake(1, config=cfg)
    w = World(1, BoatConfig(), PhysicsConfig(dt=dt), water=Water(1, wake=wake))
    w.set_boat_params(current=current)
    z, _ = w.equilibrium_height()
    vel = np.array([through_water[0] + current[0], through_water[1] + current[1], 0.0])
    w.set_state([0], (0.0, 0.0, z), velocity=vel)
    for _ in range(int(round(duration / (4 * dt)))):
        w.step()
        s = w.state_np[0].copy()
        w.set_state([0], (s[0], s[1], s[2]), orientation=s[3:7], velocity=(vel[0], vel[1], s[9]))
    g = np.linspace(-10.0, 10.0, 20)
    pts = np.stack(np.meshgrid(g, g, indexing="ij"), -1).reshape(-1, 2) + w.position()[0, :2]
    return wake.displacement(pts)[:, 0]


def _rel(a, b) -> float:
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


def test_wake_in_a_current_is_the_still_water_wake_converging_in_dt():
    """The wake lives in the frame of the moving water (particles carried by
    the current, emission from the velocity through the water): a boat
    towed at 4 m/s through water moving at (1.0, -0.6) m/s leaves around
    itself the wake of a boat towed at 4 m/s through still water, up to
    the hull's first-order hold of the wake map over a control step, so the
    difference halves with the step (measured 12.3% and 6.4% relative L2 at
    dt 0.025 and 0.0125 s). Carried by nothing, the wake would be that of a
    boat at 5 m/s over the ground (76% off)."""
    still = _towed_wake((0.0, 0.0), (4.0, 0.0))
    assert np.abs(still).max() > 0.01  # a wake of centimetres
    coarse = _rel(_towed_wake((1.0, -0.6), (4.0, 0.0)), still)
    fine = _rel(
        _towed_wake((1.0, -0.6), (4.0, 0.0), dt=0.0125), _towed_wake((0.0, 0.0), (4.0, 0.0), 0.0125)
    )
    assert coarse <= 0.2
    assert fine <= 0.65 * coarse
    assert _rel(_towed_wake((0.0, 0.0), (5.0, -0.6)), still) >= 0.5


def test_boat_drifting_with_the_current_makes_no_wake_and_one_held_makes_one():
    """Drifting with a 1.5 m/s current a boat sweeps no water and leaves
    only the ripples of its heave (measured 2.7 mm against 4.8 cm); held
    still over the ground in it, it makes the wake of a boat towed at
    1.5 m/s through still water (measured 4.9% relative L2)."""
    towed = _towed_wake((0.0, 0.0), (-1.5, 0.0))
    assert np.abs(towed).max() > 0.02
    assert np.abs(_towed_wake((1.5, 0.0), (0.0, 0.0))).max() <= 0.1 * np.abs(towed).max()
    assert _rel(_towed_wake((1.5, 0.0), (-1.5, 0.0)), towed) <= 0.1


def test_changing_the_current_keeps_the_particles_where_they_are():
    """Wake.set_current moves no particle at the time it is set; from then on
    the particles drift with the new current."""
    cfg = WakeConfig(damping_time=math.inf)
    wake = Wake(2, config=cfg)
    wake.set_current([[0.5, -0.2], [0.0, 0.0]])
    wake.add_particles(0, [1.0, 2.0, 1.0, 0.0, 0.0, 0.0, 0.1, 2.0 * math.pi])
    wake.add_particles(1, [1.0, 2.0, 1.0, 0.0, 0.0, 0.0, 0.1, 2.0 * math.pi])
    wake.set_time(4.0)
    assert wake.particles(0)["position"][0] == pytest.approx([3.0, 1.2], abs=1e-5)
    assert wake.particles(1)["position"][0] == pytest.approx([1.0, 2.0], abs=1e-6)
    wake.set_current((0.0, 1.0))
    assert wake.particles(0)["position"][0] == pytest.approx([3.0, 1.2], abs=1e-5)
    wake.set_time(6.0)
    assert wake.particles(0)["position"][0] == pytest.approx([3.0, 3.2], abs=1e-5)
    assert wake.particles(1)["position"][0] == pytest.approx([1.0, 4.0], abs=1e-5)
    assert wake.current.tolist() == [[0.0, 1.0], [0.0, 1.0]]
    with pytest.raises(ValueError, match="current"):
        wake.set_current((math.nan, 0.0))
    with pytest.raises(ValueError, match="current"):
        wake.set_current("east")


def test_world_gives_the_wake_its_boats_mean_current():
    """World.set_boat_params hands each wake world the mean current of its
    boats."""
    cfg = WakeConfig()
    w = _world(3, cfg, world_of_boat=np.array([0, 0, 1]))
    w.set_boat_params(current=[[1.0, 0.0], [0.0, 1.0], [0.3, -0.2]])
    assert w.water.wake.current == pytest.approx(np.array([[0.5, 0.5], [0.3, -0.2]]))
    w.update_boat_params([2], current=(0.0, 0.0))
    assert w.water.wake.current == pytest.approx(np.array([[0.5, 0.5], [0.0, 0.0]]))


def test_equilibrium_probe_leaves_the_wake_and_its_current_alone():
    """World.equilibrium_height's calm-water probe (all boats at default
    parameters for a moment) neither changes the wake's current nor moves a
    particle."""
    w = _world(1, WakeConfig(damping_time=math.inf))
    w.set_boat_params(current=(0.8, -0.3))
    z, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z), velocity=(3.0, 0.0, 0.0))
    for _ in range(5):
        w.step()
    before = w.water.wake.particles(0)["position"].copy()
    w.set_physics(w.physics.replace(rho=1010.0))  # a new draft: the probe runs again
    w.equilibrium_height()
    assert w.water.wake.current.tolist() == [[0.8, -0.3]]
    assert np.array_equal(w.water.wake.particles(0)["position"], before)
