"""Hulls riding the FFT ocean through the water interface."""

import math

import numpy as np
import pytest

from boat_gym.config import BoatConfig, PhysicsConfig
from boat_gym.water.ocean import Ocean
from boat_gym.water.water import Water
from boat_gym.world import World

N, L_WAVE, AMP = 64, 100.0, 0.5  # grid, wavelength (m), amplitude (m)
OMEGA = math.sqrt(9.81 * 2 * math.pi / L_WAVE)
PERIOD = 2 * math.pi / OMEGA  # ~8 s


def regular_wave() -> Ocean:
    """A single deep-water mode travelling along +x: z = AMP cos(k x - w t)."""
    h0 = np.zeros((N, N), complex)
    h0[1, 0] = AMP / 2
    return Ocean.from_spectrum(h0, patch_size=L_WAVE, choppiness=0.0)


def box_on_wave(full_vector=True):
    water = Water(1, ambient=regular_wave())
    mass = 1000.0 * 2.0 * 2.0 * 0.25  # 2 x 2 m box, 0.25 m draft
    w = World(
        1,
        BoatConfig(hull="box", hull_params=dict(length=2.0, beam=2.0, depth=1.0), mass=mass),
        PhysicsConfig(buoyancy_full_vector=full_vector),
        water=water,
    )
    z_eq, _ = w.equilibrium_height()
    h = w.surface_height([[0.0, 0.0]])[0, 0]
    w.set_state([0], (0.0, 0.0, z_eq + h))
    return w


def test_the_surface_is_the_regular_wave():
    w = box_on_wave()
    x = np.linspace(0, L_WAVE, 9)
    h = w.surface_height(np.stack([x, np.zeros_like(x)], 1))[0]
    np.testing.assert_allclose(h, AMP * np.cos(2 * np.pi * x / L_WAVE), atol=2e-3 * AMP)


def test_small_box_follows_a_long_wave():
    w = box_on_wave()
    z, fx = [], []
    steps = int(5 * PERIOD / w.physics.control_dt)
    for _ in range(steps):
        w.step()
        z.append(w.position()[0, 2])
        fx.append(w.forces()["buoyancy"][0, 0])
    last = np.array(z[-int(2 * PERIOD / w.physics.control_dt) :])  # the last two periods
    heave = 0.5 * (last.max() - last.min())
    assert heave == pytest.approx(AMP, rel=0.10)
    # the full pressure vector pushes the hull horizontally: for a body small
    # against the wave the Froude-Krylov surge force is rho V a w^2 e^(k z)
    volume = w.hull.mass / 1000.0
    k = 2 * math.pi / L_WAVE
    fk = 1000.0 * volume * AMP * OMEGA**2 * math.exp(-k * 0.125)
    assert np.max(np.abs(fx)) == pytest.approx(fk, rel=0.10)


def test_vertical_only_buoyancy_has_no_wave_push():
    w = box_on_wave(full_vector=False)
    fx = []
    for _ in range(40):
        w.step()
        fx.append(w.forces()["buoyancy"][0, :2])
    assert np.all(np.array(fx) == 0.0)


def test_boat_pitches_and_rolls_in_a_sea():
    sea = Ocean(resolution=64, wind_speed=9.0, wind_direction=0.6, seed=3)
    w = World(1, water=Water(1, ambient=sea))
    z_eq, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z_eq + w.surface_height([[0.0, 0.0]])[0, 0]))
    rates = []
    for _ in range(100):
        w.step()
        rates.append(w.angular_velocity()[0])
    rates = np.array(rates)
    # waves from 0.6 rad off the bow: both roll and pitch are excited
    assert np.std(rates[:, 0]) > 0.02 and np.std(rates[:, 1]) > 0.02
    assert np.all(np.isfinite(w.state_np))


@pytest.mark.parametrize("sea_state", [3, 4, 5, 6])
def test_hs_where_the_hulls_sample_the_sea(sea_state):
    """4 std(h) of the envs' surface (World.surface_height: the bilinear
    sampler the hull reads) within 5 % of the Pierson-Moskowitz Hs, at random
    points and at the grid points, at the default ocean settings (N = 64,
    choppiness 1): the interpolation gain puts them at ~0.97 and ~1.03; 16
    worlds at 3 times hold the realisations' ~4 % scatter to ~1 %."""
    from boat_gym.config import SeaConfig
    from boat_gym.envs.sim import build_world
    from boat_gym.water.spectra import sea_state_hs

    b = 16
    sea = SeaConfig(sea_state=sea_state, wake=False)
    w = build_world(b, sea, BoatConfig(), PhysicsConfig(), seeds=list(range(100, 100 + b)))
    amb = w.water.ambient
    n, patch = amb.resolution, amb.patch_size
    rng = np.random.default_rng(0)
    rand, nodes = [], []
    for t in (0.0, 7.3, 19.1):
        w.time[:] = t
        rand.append(w.surface_height(rng.uniform(0.0, patch, size=(b, 1000, 2))))
        nodes.append(w.surface_height(rng.integers(0, n, size=(b, 1000, 2)) * (patch / n)))
    hs = sea_state_hs(sea_state)
    assert 4.0 * np.std(rand) == pytest.approx(hs, rel=0.05)
    assert 4.0 * np.std(nodes) == pytest.approx(hs, rel=0.05)
