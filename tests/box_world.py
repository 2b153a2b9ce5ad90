"""The 4 x 2 x 1 m test box of the force-term tests (tests/test_crossflow.py,
tests/test_transom.py): a World with every force but buoyancy and the term
under test off, and a helper that sets its state and returns its forces."""

import math

from boat_gym.config import BoatConfig, PhysicsConfig
from boat_gym.world import World

RHO, G = 1000.0, 9.81
L, B, D = 4.0, 2.0, 1.0
MASS = 2000.0
T = MASS / (RHO * L * B)  # draft, m
#: every force but buoyancy off
ONLY_BUOYANCY = dict(viscous=False, pressure_drag=False, slamming=False)


def box_world(divisions=4, **physics):
    """The box with ``ONLY_BUOYANCY`` updated by ``physics`` (the term under test)."""
    return World(
        1,
        BoatConfig(
            hull="box", hull_params=dict(length=L, beam=B, depth=D, divisions=divisions), mass=MASS
        ),
        PhysicsConfig(**{**ONLY_BUOYANCY, **physics}),
    )


def at(w, velocity=(0.0, 0.0, 0.0), omega=(0.0, 0.0, 0.0), heading=0.0):
    """Forces on the box afloat level at ``heading`` (rad) with these world
    velocities; its centre of mass at its centre, the waterline D/2 - T above
    its bottom."""
    q = (math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2))
    w.set_state([0], (0.0, 0.0, D / 2 - T), q, velocity=[velocity], angular_velocity=[omega])
    return w.forces()
