"""boat_gym.hull.launch.Launcher: the same results as the ordinary kernel call."""

import numpy as np
import pytest

from boat_gym import backend
from boat_gym._taichi import ti
from boat_gym.config import BoatConfig, PhysicsConfig, SeaConfig
from boat_gym.envs.sim import build_world
from boat_gym.hull.launch import Launcher


@pytest.fixture(scope="module")
def axpy():
    backend.init()

    @ti.kernel
    def axpy(x: ti.types.ndarray(ndim=1), y: ti.types.ndarray(ndim=1), a: float, k: ti.i32):
        for i in range(x.shape[0]):
            y[i] += a * x[i] + k

    return axpy


def test_launcher_sets_scalars_and_arrays_every_call(axpy):
    fast = Launcher(axpy)
    x = np.arange(4, dtype=np.float32)
    y = ti.ndarray(ti.f32, (4,))
    y.fill(0)
    fast(x, y, 2.0, 1)
    fast(x, y, 0.5, 3)
    np.testing.assert_allclose(y.to_numpy(), 2.5 * x + 4, rtol=0, atol=1e-6)
    assert fast.fast
    # new array objects: a new plan, the new arrays are used
    x2 = np.ones(4, dtype=np.float32)
    y2 = ti.ndarray(ti.f32, (4,))
    y2.fill(1)
    fast(x2, y2, 1.0, 0)
    np.testing.assert_allclose(y2.to_numpy(), 2.0, rtol=0, atol=1e-6)
    np.testing.assert_allclose(y.to_numpy(), 2.5 * x + 4, rtol=0, atol=1e-6)


def test_launcher_reads_the_arrays_current_contents(axpy):
    """A kept launch context binds the arrays, not their values: in-place
    changes between launches are seen, on numpy and ti.ndarray arguments."""
    fast = Launcher(axpy)
    x = np.ones(4, dtype=np.float32)
    xt = ti.ndarray(ti.f32, (4,))
    xt.fill(1)
    y = ti.ndarray(ti.f32, (4,))
    y.fill(0)
    for k in range(3):
        x[:] = k + 1
        fast(x, y, 1.0, 0)
    np.testing.assert_allclose(y.to_numpy(), 6.0, rtol=0, atol=0)
    yn = np.zeros(4, dtype=np.float32)
    for k in range(3):
        xt.fill(10.0 * (k + 1))
        fast(xt, yn, 0.5, k)
    np.testing.assert_allclose(yn, 30.0 + 3.0, rtol=0, atol=0)


@pytest.fixture(scope="module")
def templated():
    backend.init()

    @ti.kernel
    def templated(
        x: ti.types.ndarray(ndim=1),
        negate: ti.template(),
        a: float,
        offset: ti.template(),
        y: ti.types.ndarray(ndim=1),
        k: ti.i32,
    ):
        for i in range(x.shape[0]):
            v = a * x[i] + offset + k
            if ti.static(negate):
                v = -v
            y[i] = v

    return templated


def test_launcher_keys_templates_by_value_and_skips_their_slots(templated):
    """Template arguments pick the compiled instance (a new plan for a new
    value) and take no launch-context slot: the arguments after them land
    in the right slots."""
    fast = Launcher(templated)
    x = np.arange(4, dtype=np.float32)
    y = np.zeros(4, dtype=np.float32)
    for negate, offset, a, k in [(False, 1, 2.0, 3), (True, 1, 2.0, 3), (False, 5, 0.5, -1)]:
        fast(x, negate, a, offset, y, k)
        want = a * x + offset + k
        np.testing.assert_allclose(y, -want if negate else want, rtol=0, atol=1e-6)
    assert fast.fast and Launcher.launches > 0
    assert len(fast._plans) == 3


def test_launcher_falls_back_for_arguments_it_does_not_handle(axpy):
    fast = Launcher(axpy)
    x = np.arange(8, dtype=np.float32)[::2]  # not contiguous: the ordinary call raises
    y = ti.ndarray(ti.f32, (4,))
    with pytest.raises(ValueError, match="contiguous"):
        fast(x, y, 1.0, 0)


def _launchers(world):
    wake = world.water.wake
    out = [world._physics_step, wake._step_map, wake._step_particles]
    fft = getattr(world.water.ambient, "_transform", None)
    if hasattr(fft, "_evolve"):
        out.append(fft._evolve)
    return out


def test_env_steps_bit_for_bit_with_and_without_the_launchers():
    """Every per-step launch (physics, wake, ocean) through the Launcher
    gives the ordinary call's results bit for bit (same machine, same
    process), on the default sea with the wake."""
    import gymnasium as gym

    import boat_gym  # noqa: F401  (registers the ids)

    runs = []
    for fast in (True, False):
        env = gym.make("boat_gym/Waypoint-v0")
        env.reset(seed=4)
        for launcher in _launchers(env.unwrapped.world):
            launcher.fast = fast
        rng = np.random.default_rng(1)
        obs = []
        for _ in range(60):
            obs.append(env.step(rng.uniform(-1, 1, 2).astype(np.float32))[0])
        runs.append(np.array(obs))
        env.close()
    assert np.abs(np.diff(runs[0][:, :3], axis=0)).max() > 0  # the boat moved
    np.testing.assert_array_equal(runs[0], runs[1])


def test_world_steps_the_same_with_and_without_the_launcher():
    sea = SeaConfig(sea_state=4, wake=True)
    worlds = [build_world(2, sea, BoatConfig(), PhysicsConfig()) for _ in range(2)]
    worlds[1]._physics_step.fast = False
    tracks = []
    for w in worlds:
        z, q = w.equilibrium_pose()
        w.set_state([0, 1], np.c_[[0.0, 5.0], [0.0, 0.0], z], q)
        for _ in range(20):
            w.set_controls([1.0, 0.5], [0.3, -0.2])
            w.step()
        tracks.append(w.state_np.copy())
    assert worlds[0]._physics_step.fast
    np.testing.assert_allclose(tracks[0], tracks[1], rtol=0, atol=1e-5)
    assert np.linalg.norm(tracks[0][:, :2], axis=1).min() > 1.0  # they moved


def test_launch_counts_include_the_launcher():
    import os
    import sys

    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "benchmarks"))
    from _common import count_kernel_launches

    w = build_world(1, SeaConfig(sea_state=0, wake=False), BoatConfig(), PhysicsConfig())
    w.step()
    with count_kernel_launches() as c:
        w.step()
    assert c["n"] == 1  # calm water, no wake: the physics step alone
