"""Import Taichi with its start-up banner on stderr, not stdout (so that
boat_gym's command-line tools can print JSON on stdout). Importing Taichi
does not initialise it: :mod:`boat_gym.backend` does that."""

import contextlib
import sys

with contextlib.redirect_stdout(sys.stderr):
    import taichi as ti  # noqa: F401

__all__ = ["ti"]
