"""Water models: the water interface, calm water, the FFT ocean and the wake.

``from boat_gym.water.water import Water, CalmSea``,
``from boat_gym.water.ocean import Ocean`` and
``from boat_gym.water.wake import Wake, WakeConfig`` give the classes.
"""

import boat_gym._taichi  # noqa: F401  (Taichi's banner to stderr)
