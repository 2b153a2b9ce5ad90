"""Water models: the water interface, calm water, the FFT ocean and the wake.

Submodules are imported on demand so that ``import boat_gym.water`` stays cheap;
``from boat_gym.water.water import Water, CalmSea`` and
``from boat_gym.water.ocean import Ocean`` give the classes.
"""
