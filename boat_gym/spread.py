"""Short, heavy parallel loops (one iteration per boat or per world) on
Taichi's CPU backend.

Taichi 1.7 splits a parallel range-for on the CPU into blocks of at least
:data:`CPU_RANGE_BLOCK` (512) consecutive iterations, one
thread per block, whatever ``ti.loop_config(block_dim=...)`` says. A loop
over 256 boats is one block and runs on one thread. Such a loop is written
over ``(n, spread(n, serial))`` and does item ``b``'s work at ``rep == 0``
only::

    ti.loop_config(serialize=serial)
    for b, rep in ti.ndrange(n, spread(n, serial)):
        if rep != 0:
            continue  # the padding
        ...

The padding gives the loop about four blocks per CPU thread (a few
microseconds of empty iterations). Each item is still done by one thread in
one piece, so the results do not depend on the thread count. The loop is not
padded where ``serial`` is set or on a GPU, which runs one thread per
iteration anyway."""

from boat_gym import backend
from boat_gym._taichi import ti

__all__ = ["spread"]

#: Taichi 1.7's CPU backend hands a parallel range-for to its threads in
#: blocks of at least this many consecutive iterations (``ti.loop_config``'s
#: ``block_dim`` does not change it on the CPU)
CPU_RANGE_BLOCK = 512
#: blocks per CPU thread a padded loop aims at (load balance)
BLOCKS_PER_THREAD = 4


@ti.func
def spread(n: ti.i32, serial: ti.template()) -> ti.i32:
    """Iterations per item for a parallel loop over ``n`` heavy items: enough
    that the padded loop fills ``BLOCKS_PER_THREAD`` blocks per CPU thread, at
    most one block per item; 1 where ``serial`` or off the CPU."""
    pad = 1
    if ti.static(not serial and backend.active().on_cpu):
        want = ti.static(CPU_RANGE_BLOCK * BLOCKS_PER_THREAD * backend.cpu_threads())
        pad = ti.min(ti.max((want + n - 1) // ti.max(n, 1), 1), CPU_RANGE_BLOCK)
    return pad
