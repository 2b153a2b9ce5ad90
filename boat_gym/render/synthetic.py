"""Synthetic water for renderer tests, benchmarks and README frames: a sum of
periodic sinusoids as the ambient sea and a V-shaped (Kelvin-angle) wake
stamped behind each boat. Neither is physics; both follow the map layouts of
``docs/CONTRACTS.md`` so the renderer sees exactly what the real ocean and
wake models hand it."""

from __future__ import annotations

import math

import numpy as np

from boat_gym import backend
from boat_gym.config import GRAVITY
from boat_gym.water import surface
from boat_gym.water.water import NoWake

__all__ = ["SinusoidSea", "VWake"]

#: (amplitude m, cycles per patch along x, along y, phase rad)
DEFAULT_WAVES = ((0.35, 3, 1, 1.3), (0.2, -2, 4, 4.0), (0.12, 7, -3, 2.2), (0.06, 11, 9, 0.5))


class SinusoidSea:
    """Ambient model: a periodic sum of travelling sinusoids (deep-water
    dispersion ``omega = sqrt(g k)``) with choppy displacement.

    Args:
        n: map resolution N.
        patch_size: L, m.
        waves: ``(amplitude m, cycles per patch x, cycles per patch y, phase rad)``.
        choppiness: horizontal displacement gain (0 = pure height field).
        num_worlds: ambient worlds (all hold the same sea).
    """

    def __init__(
        self, n=128, patch_size=64.0, waves=DEFAULT_WAVES, choppiness=0.8, num_worlds=1
    ) -> None:

        backend.init()
        self.n, self.patch_size, self.num_worlds = int(n), float(patch_size), int(num_worlds)
        self.waves = tuple(waves)
        self.choppiness = float(choppiness)
        self.maps = surface.ambient_zeros((self.num_worlds, self.n, self.n, 4))
        self.time = np.zeros(self.num_worlds)
        # waves in several directions: no one direction, reported as 0 rad
        self.wind_direction = np.zeros(self.num_worlds)
        self.advance(0.0)

    def host_maps(self, t: float) -> np.ndarray:
        """(N, N, 4) numpy map at time t (s)."""
        x = np.arange(self.n) * self.patch_size / self.n
        gx, gy = np.meshgrid(x, x, indexing="ij")
        out = np.zeros((self.n, self.n, 4))
        for amp, cx, cy, phase in self.waves:
            kx, ky = 2 * math.pi * cx / self.patch_size, 2 * math.pi * cy / self.patch_size
            k = math.hypot(kx, ky)
            om = math.sqrt(GRAVITY * k)
            ph = kx * gx + ky * gy - om * t + phase
            out[..., 0] += amp * np.cos(ph)
            out[..., 1] += amp * om * np.sin(ph)
            out[..., 2] -= self.choppiness * amp * kx / k * np.sin(ph)
            out[..., 3] -= self.choppiness * amp * ky / k * np.sin(ph)
        return out

    def advance(self, t) -> None:
        """Maps hold the sea at t (s; scalar or (num_worlds,), world 0's time is used)."""
        self.time = np.broadcast_to(np.asarray(t, dtype=np.float64), (self.num_worlds,)).copy()
        m = self.host_maps(float(self.time[0]))
        surface.write(self.maps, np.broadcast_to(m, (self.num_worlds,) + m.shape))

    def reset(self, worlds=None, **kwargs) -> None:
        self.advance(0.0)


class VWake(NoWake):
    """Wake model: a V of crests at the Kelvin half-angle (19.47 deg) behind
    each boat plus a turbulent centre stripe, on a map centred on the boat,
    drawn by :meth:`stamp` (stepping and resetting it do nothing).

    Args:
        num_boats: B.
        m: map resolution M.
        size: map width, m.
        amplitude: crest height, m (0 gives an all-zero but active map).
    """

    def __init__(self, num_boats: int, m: int = 128, size: float = 40.0, amplitude=0.3) -> None:

        backend.init()
        self.num_boats, self.m, self.size = int(num_boats), int(m), float(size)
        self.amplitude = float(amplitude)
        self.maps = backend.ndarray(backend.real(), (self.num_boats, self.m, self.m, 4))
        self.meta = backend.ndarray(backend.real(), (self.num_boats, 4))
        self.num_particles = np.zeros(1, dtype=np.int64)
        self.maps.fill(0)
        self.meta.fill(0)

    def stamp(self, state) -> None:
        """Centre every boat's map on it and draw the V behind its heading."""
        state = np.asarray(state, dtype=np.float64)
        cell = self.size / self.m
        maps = np.zeros((self.num_boats, self.m, self.m, 4))
        meta = np.zeros((self.num_boats, 4))
        c = (np.arange(self.m) + 0.5) * cell
        tan_k = math.tan(math.radians(19.47))
        for b in range(self.num_boats):
            px, py = state[b, 0], state[b, 1]
            w, qx, qy, qz = state[b, 3:7]
            psi = math.atan2(2 * (qx * qy + w * qz), 1 - 2 * (qy * qy + qz * qz))
            ox, oy = px - self.size / 2, py - self.size / 2
            meta[b] = [ox, oy, cell, 1.0]
            gx, gy = np.meshgrid(ox + c - px, oy + c - py, indexing="ij")
            xi = gx * math.cos(psi) + gy * math.sin(psi)  # along the heading
            eta = -gx * math.sin(psi) + gy * math.cos(psi)
            back = np.clip(-xi - 1.5, 0.0, None)  # starts 1.5 m behind the CoM
            decay = np.exp(-back / 12.0) * (back > 0)
            arm = np.exp(-(((np.abs(eta) - back * tan_k) / 0.6) ** 2))
            stripe = 0.6 * np.exp(-((eta / 0.7) ** 2)) * np.exp(-back / 6.0) * (back > 0)
            maps[b, ..., 0] = self.amplitude * (arm * decay + stripe)
        self.maps.from_numpy(maps.astype(backend.real_np()))
        self.meta.from_numpy(meta.astype(backend.real_np()))

    def step(self, *args, **kwargs) -> None:
        """No dynamics."""

    def reset(self, worlds=None) -> None:
        self.maps.fill(0)


def reference_scenes() -> dict:
    """Named synthetic scenes that exercise the renderer's look and its
    artifacts (the golden images and artifact scans): ``{name: (water,
    state (B, 13), camera)}``.

    - ``calm``: flat water, looking towards the sun (its reflection in view);
    - ``rough``: long, steep waves on a coarse map (cells of 4.7 m, far
      larger than a pixel near the camera) seen from low;
    - ``wake``: a Kelvin V on a coarse wake map whose arms reach its border;
    - ``top``: the same V from straight above, on a choppy sea.
    """
    from boat_gym.render.camera import Camera
    from boat_gym.water.water import Water

    def boat(yaw=0.0, z=0.05):
        s = np.zeros((1, 13))
        s[0, 2] = z
        s[0, 3], s[0, 6] = math.cos(yaw / 2), math.sin(yaw / 2)
        return s

    rough_sea = SinusoidSea(
        n=64,
        patch_size=300.0,
        waves=((1.2, 3, 1, 0.3), (0.6, -2, 5, 2.0), (0.3, 7, 4, 4.1)),
        choppiness=1.0,
    )
    chop = SinusoidSea(n=64, patch_size=64.0, choppiness=0.8)
    out = {}
    s = boat(yaw=0.4)
    out["calm"] = (
        Water(1),
        s,
        Camera(yaw=math.radians(35.0), relative=False, pitch=0.3, distance=14.0),
    )
    s = boat(yaw=0.2)
    out["rough"] = (Water(1, ambient=rough_sea), s, Camera(yaw=2.1, pitch=0.2, distance=16.0))
    for name, sea, cam in (
        ("wake", None, Camera(yaw=0.3, pitch=0.45, distance=20.0)),
        ("top", chop, Camera(mode="top", distance=30.0)),
    ):
        s = boat(yaw=0.0)
        wake = VWake(1, m=64, size=40.0, amplitude=0.25)
        wake.stamp(s)
        out[name] = (Water(1, ambient=sea, wake=wake), s, cam)
    return out
