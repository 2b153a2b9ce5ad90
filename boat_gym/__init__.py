"""boat_gym: Gymnasium environments for driving a boat on a physically simulated sea.

Importing boat_gym registers the environment ids and does nothing else: Taichi
is initialised lazily (see :mod:`boat_gym.backend`) when the first simulator
object is made.

Axes (ROS REP-103, as MuJoCo): world x east, y north, z up; body x forward,
y to port (left), z up. SI units throughout.
"""

from boat_gym.registration import register_envs

__version__ = "0.1.0"

register_envs()

__all__ = ["__version__"]
