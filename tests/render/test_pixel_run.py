"""The per-pixel pass's run length (``kernels.pixel_run``)."""

import math

import pytest

from boat_gym.render.kernels import PIXEL_ITEMS, PIXEL_RUN, pixel_run


@pytest.mark.parametrize(
    "width, rows",
    [(640, 480), (320, 240), (96, 96), (96, 96 * 16), (480, 360), (2560, 1440), (64, 48), (1, 1)],
)
def test_pixel_run_is_the_longest_even_run_that_leaves_enough_items(width, rows):
    run = pixel_run(width, rows)
    assert run % 2 == 0 and 16 <= run <= PIXEL_RUN
    items = rows * math.ceil(width / run)
    if 16 < run < PIXEL_RUN:
        assert items >= PIXEL_ITEMS
        # two pixels longer would leave too few items or exceed the width's need
        longer = rows * math.ceil(width / (run + 2))
        assert longer < PIXEL_ITEMS or math.ceil(width / (run + 2)) == math.ceil(width / run)
    if run == PIXEL_RUN:
        assert items >= PIXEL_ITEMS


def test_pixel_run_of_the_default_frame_is_half_a_row():
    assert pixel_run(640, 480) == 320
    assert pixel_run(320, 240) == 80
