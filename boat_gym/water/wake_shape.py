"""The V of a boat's wake, measured from the height field the envs read.

:func:`wake_half_angle` builds a one-boat world exactly as the envs do
(``World.build`` from a :class:`SeaConfig`, calm water), tows the default boat straight along +x at a constant speed U,
samples :meth:`World.surface_height` (ambient + the wake's full map, the
``water_height`` path) on a grid behind it, finds the wake's edge at stations 4-19 m
behind the boat (on each side, the outermost point where the surface is above
2 % of that side's crest) and fits the half-angle of the edge line (median
over a few snapshots). With the particle speed c the envelope of the wake is
the Mach cone of half-angle ``asin(c / U)``; docs/physics.md (Wake) gives the
figures. ``benchmarks/wake_v.py`` prints them as JSON.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

__all__ = ["tow", "wake_half_angle", "edge_half_angle"]


def tow(speed: float, sea=None, steps: int = 60, boat=None, physics=None):
    """A world with one boat towed at ``speed`` (m/s) along +x for ``steps``
    control steps in calm water (speed, heading, y and attitude held each
    step; heave free). Returns the :class:`World`."""
    from boat_gym.config import BoatConfig, PhysicsConfig, SeaConfig
    from boat_gym.simulator import SimConfig
    from boat_gym.world import World

    sea = SeaConfig() if sea is None else sea
    sea = dataclasses.replace(sea, sea_state=0, wind_speed=None)
    w = World.build(
        1, SimConfig(sea=sea, boat=boat or BoatConfig(), physics=physics or PhysicsConfig())
    )
    z, _ = w.equilibrium_height()
    w.set_state([0], (0.0, 0.0, z), velocity=(speed, 0.0, 0.0))
    _hold(w, speed, steps)
    return w


def _hold(w, speed: float, steps: int) -> None:
    """Step ``w`` ``steps`` times holding boat 0 at ``speed`` along y = 0."""
    for _ in range(int(steps)):
        w.step()
        s = w.state_np[0]
        w.set_state([0], (s[0], 0.0, s[2]), velocity=(speed, 0.0, s[9]), evaluate=False)


def edge_half_angle(
    dz: np.ndarray,
    behind: np.ndarray,
    lateral: np.ndarray,
    fraction: float = 0.5,
) -> dict:
    """Half-angle (deg) of the edge of the V in a height field.

    Args:
        dz: ``(S, K)`` surface heights, m, at distances ``behind[s]`` (m)
            behind the boat and lateral offsets ``lateral[k]`` (m, both signs).
        fraction: on each side of each station the edge is the outermost
            ``|lateral|`` where ``dz`` exceeds ``fraction`` x that side's
            highest crest (the outer flank of the V's crest; 0.5: half height).

    Returns ``{"angle": deg, "edge": (S,) m (mean of both sides), "crest": (S,) m
    (mean crest height)}``; the angle is that of the least-squares line
    through the edges.
    """
    edge, crest = [], []
    for row in dz:
        e, c = [], []
        for side in (lateral > 0, lateral < 0):
            prof = row[side]
            top = float(prof.max())
            c.append(top)
            out = np.abs(lateral[side])[prof > fraction * top]
            e.append(float(out.max()) if top > 0.0 and out.size else 0.0)
        edge.append(0.5 * (e[0] + e[1]))
        crest.append(0.5 * (c[0] + c[1]))
    slope = np.polyfit(behind, np.asarray(edge), 1)[0]
    return {
        "angle": math.degrees(math.atan(slope)),
        "edge": np.asarray(edge),
        "crest": np.asarray(crest),
    }


def wake_half_angle(
    speed: float,
    sea=None,
    steps: int = 60,
    snapshots: int = 5,
    every: int = 7,
    near: float = 4.0,
    far: float = 19.0,
    fraction: float = 0.02,
    cell: float = 0.25,
) -> dict:
    """Tow the envs' boat at ``speed`` (m/s) with the wake settings of ``sea``
    (a :class:`SeaConfig`; default the envs') and measure the V.

    Args:
        steps: control steps towed before the first snapshot (the wake must
            reach ``far`` behind the boat).
        snapshots, every: height fields measured, ``every`` steps apart; the
            angle is their median (the pattern beats with the emission).
        near, far: stations every 1 m from ``near`` to ``far`` m behind the
            centre of mass (the 40 m map reaches 20 m behind).
        fraction: edge threshold, fraction of each side's crest (see
            :func:`edge_half_angle`; 0.02: where the wake starts).
        cell: lateral sampling spacing of the height field, m.

    Returns ``{"angle": deg (median), "angles": per snapshot, "expected":
    asin(c/U) deg, "ratio": angle / expected, "crest": mean crest height
    behind the boat, m, "edge", "behind", "lateral", "dz" (the last
    snapshot), "particles": live count, "speed", "particle_speed"}``.
    """
    if snapshots < 1 or every < 1:
        raise ValueError(f"snapshots and every must be >= 1, got {snapshots}, {every}")
    w = tow(speed, sea, steps)
    wake = w.water.wake
    c = wake.config.particle_speed
    half = 0.5 * wake.config.map_size - 1.0
    behind = np.arange(near, far + 1e-9, 1.0)
    lateral = np.arange(-half, half + 1e-9, cell)
    bb, ll = np.meshgrid(behind, lateral, indexing="ij")
    angles, crests = [], []
    for k in range(snapshots):
        if k:
            _hold(w, speed, every)
        x0 = float(w.position()[0, 0])
        pts = np.stack([x0 - bb, ll], -1).reshape(-1, 2)
        dz = w.surface_height(pts)[0].reshape(bb.shape)
        out = edge_half_angle(dz, behind, lateral, fraction)
        angles.append(out["angle"])
        crests.append(float(np.mean(out["crest"])))
    expected = math.degrees(math.asin(min(1.0, c / speed)))
    angle = float(np.median(angles))
    out.update(
        angle=angle,
        angles=np.asarray(angles),
        crest=float(np.median(crests)),
        behind=behind,
        lateral=lateral,
        dz=dz,
        expected=expected,
        ratio=angle / expected,
        speed=float(speed),
        particle_speed=c,
        particles=int(wake.num_particles[0]),
    )
    return out
