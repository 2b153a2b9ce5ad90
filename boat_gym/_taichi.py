"""Import Taichi without its version banner on stdout (so that boat_gym's
command-line tools can print JSON on stdout); ``ENABLE_TAICHI_HEADER_PRINT``
set by the user wins. Importing Taichi does not initialise it:
:mod:`boat_gym.backend` does that.

(stdout must not be redirected while Taichi is imported: Taichi then takes it
for a notebook and wraps every kernel call with a print-buffer flush.)"""

import os

os.environ.setdefault("ENABLE_TAICHI_HEADER_PRINT", "False")

import taichi as ti  # noqa: E402

__all__ = ["ti"]
