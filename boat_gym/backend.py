"""The one place that initialises Taichi.

boat_gym never initialises Taichi at import time. Every simulator object calls
:func:`init` lazily; the first call fixes the architecture and the float
precision for the whole process (Taichi has one runtime per process).

Choosing the architecture, in order of precedence:

1. the ``arch`` argument of the first :func:`init` call (``"cpu"``, ``"gpu"``,
   ``"cuda"``, ``"vulkan"``, ``"metal"``);
2. the environment variable ``BOAT_GYM_ARCH``;
3. ``"cpu"``.

Precision: ``"f32"`` (default; every simulator array and every float computed
in a kernel is 32-bit) or ``"f64"`` (argument ``precision`` or the environment
variable ``BOAT_GYM_PRECISION``). f32 gives about 7 significant digits: enough
for the physics tests in ``tests/`` (relative tolerances of 1e-4 and looser)
and the speed a GPU wants; f64 is there for analysis runs on the CPU.

A second call with the same (or no) arguments is a no-op that returns the
active arch; a second call that asks for a different arch or precision raises
:class:`RuntimeError` instead of silently re-initialising (which would free
every array that exists).

Processes. Taichi's runtime does not survive ``fork``: a child forked from a
process whose runtime has started hangs at its first kernel launch, and
re-initialising in the child hangs as well. boat_gym therefore records which
process started the runtime; in a forked child :func:`init` and
:func:`active` (which every simulator object calls) and every env reset and
step raise :class:`RuntimeError` at once, naming the fix (start the workers with
``"spawn"`` or ``"forkserver"``, or make no env in the parent before
forking). Making an env does not start the runtime (the first ``reset``
does), so Gymnasium's ``AsyncVectorEnv`` and SB3's ``SubprocVecEnv`` work
with ``fork`` too as long as the parent has not reset or stepped an env.

CPU threads: Taichi's kernels, the ocean's FFTs and the wake's host maps use
:func:`cpu_threads` threads. The variable ``BOAT_GYM_CPU_THREADS`` sets it;
otherwise it is the cores this process may run on, except in a
``multiprocessing`` child (a subprocess vector env's worker), where it is 1,
so that N worker processes on C cores do not run N x C threads.

Device buffers: every simulator array comes from :func:`ndarray`, which
reuses the buffer of a dropped array of the same dtype and shape (zeroed)
before it asks Taichi for a new one. Taichi 1.7's CPU device keeps a record
of every allocation it ever made (``CpuDevice::allocations_`` only grows,
about 50 bytes per ``ti.ndarray``), so an env made and closed again and again
would grow the process by ~3 KB per env without the reuse.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

__all__ = [
    "init",
    "is_initialized",
    "active",
    "real",
    "BackendInfo",
    "cpu_threads",
    "cpu_cores",
    "ndarray",
    "buffer_stats",
    "free_idle_buffers",
]

_ARCHES = ("cpu", "gpu", "cuda", "vulkan", "metal", "opengl")
_PRECISIONS = ("f32", "f64")


@dataclass(frozen=True)
class BackendInfo:
    """What :func:`init` set up.

    arch: the architecture asked for (``"cpu"``, ``"gpu"``, ...).
    resolved: the architecture Taichi actually runs on (``"x64"``, ``"cuda"``...).
    precision: ``"f32"`` or ``"f64"``.
    """

    arch: str
    resolved: str
    precision: str

    @property
    def on_cpu(self) -> bool:
        """True when Taichi runs on the host CPU (x64 or arm64)."""
        return self.resolved in CPU_ARCHES


#: Taichi's host-CPU architectures
CPU_ARCHES = ("x64", "arm64")

_active: BackendInfo | None = None
_active_pid: int | None = None  # the process that started the runtime

#: what a forked child of a process with a running Taichi runtime is told
FORK_MESSAGE = (
    "boat_gym: this process was forked from a process whose Taichi runtime had already "
    "started (pid {parent}); Taichi cannot run in a forked copy of its runtime (the kernels "
    "would hang). Start worker processes with the 'spawn' or 'forkserver' method "
    "(gymnasium.make_vec(..., vectorization_mode='async', vector_kwargs={{'context': "
    "'spawn'}}) or SubprocVecEnv(env_fns, start_method='spawn')), or do not reset or step "
    "a boat_gym env in the parent before the workers are forked."
)


def _check_process() -> None:
    if _active is not None and _active_pid != os.getpid():
        raise RuntimeError(FORK_MESSAGE.format(parent=_active_pid))


def _normalise(value: str | None, allowed: tuple[str, ...], name: str) -> str | None:
    if value is None:
        return None
    value = str(value).strip().lower()
    if value not in allowed:
        raise ValueError(f"{name} must be one of {allowed}, got {value!r}")
    return value


def init(arch: str | None = None, precision: str | None = None, **ti_kwargs) -> BackendInfo:
    """Initialise Taichi once for this process and return what is active.

    Args:
        arch: ``"cpu"`` (default), ``"gpu"`` (best available GPU), ``"cuda"``,
            ``"vulkan"``, ``"metal"`` or ``"opengl"``; ``None`` reads
            ``BOAT_GYM_ARCH``.
        precision: ``"f32"`` (default) or ``"f64"``; ``None`` reads
            ``BOAT_GYM_PRECISION``.
        **ti_kwargs: passed to ``ti.init`` on the first call only (for
            example ``debug=True``, ``cpu_max_num_threads=2``).

    Raises:
        ValueError: unknown arch or precision.
        RuntimeError: Taichi is already initialised with another arch or
            precision.
    """
    global _active, _active_pid
    _check_process()
    arch = _normalise(arch, _ARCHES, "arch")
    precision = _normalise(precision, _PRECISIONS, "precision")
    if _active is not None:
        if (arch is not None and arch != _active.arch) or (
            precision is not None and precision != _active.precision
        ):
            raise RuntimeError(
                f"boat_gym's Taichi backend is already initialised with arch={_active.arch!r}, "
                f"precision={_active.precision!r}; it cannot be re-initialised with "
                f"arch={arch or _active.arch!r}, precision={precision or _active.precision!r} "
                "in the same process"
            )
        return _active

    arch = arch or _normalise(os.environ.get("BOAT_GYM_ARCH") or "cpu", _ARCHES, "BOAT_GYM_ARCH")
    precision = precision or _normalise(
        os.environ.get("BOAT_GYM_PRECISION") or "f32", _PRECISIONS, "BOAT_GYM_PRECISION"
    )

    import contextlib
    import sys

    from boat_gym._taichi import ti

    ti_arch = {
        "cpu": ti.cpu,
        "gpu": ti.gpu,
        "cuda": ti.cuda,
        "vulkan": ti.vulkan,
        "metal": ti.metal,
        "opengl": ti.opengl,
    }[arch]
    fp = ti.f32 if precision == "f32" else ti.f64
    kwargs = {"log_level": ti.WARN, "offline_cache": True}
    if arch == "cpu":
        kwargs["cpu_max_num_threads"] = cpu_threads()
    kwargs.update(ti_kwargs)
    with contextlib.redirect_stdout(sys.stderr):  # Taichi's "Starting on arch" line
        ti.init(arch=ti_arch, default_fp=fp, default_ip=ti.i32, **kwargs)
    resolved = str(ti.lang.impl.current_cfg().arch).split(".")[-1]
    if arch != "cpu" and resolved in CPU_ARCHES:
        # ti.init silently falls back to the CPU when the GPU is missing.
        ti.reset()
        raise RuntimeError(f"arch={arch!r} was asked for but no such device is available")
    _active = BackendInfo(arch=arch, resolved=resolved, precision=precision)
    _active_pid = os.getpid()
    return _active


def is_initialized() -> bool:
    """True once :func:`init` has run in this process."""
    return _active is not None


def active() -> BackendInfo:
    """The active backend, initialising the default one if needed."""
    _check_process()
    return _active if _active is not None else init()


def cpu_cores() -> int:
    """CPU cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def cpu_threads() -> int:
    """Threads this process's CPU work may use: ``BOAT_GYM_CPU_THREADS`` if
    set (an integer >= 1), else 1 in a ``multiprocessing`` child, else
    :func:`cpu_cores`."""
    value = os.environ.get("BOAT_GYM_CPU_THREADS")
    if value not in (None, ""):
        try:
            n = int(value)
        except ValueError:
            n = 0
        if n < 1:
            raise ValueError(f"BOAT_GYM_CPU_THREADS must be an integer >= 1, got {value!r}")
        return n
    import multiprocessing

    if multiprocessing.parent_process() is not None:
        return 1
    return cpu_cores()


def real():
    """The Taichi float type of simulator arrays (``ti.f32`` or ``ti.f64``)."""
    import taichi as ti

    return ti.f32 if active().precision == "f32" else ti.f64


def real_np():
    """The numpy float type matching :func:`real`."""
    import numpy as np

    return np.float32 if active().precision == "f32" else np.float64


def compiled_kernel_count() -> int:
    """Kernel instances Taichi has compiled in this process (all kernels,
    every template specialisation): constant once every code path has run,
    so a growing count is a recompilation."""
    if _active is None:
        return 0
    from boat_gym._taichi import ti

    return sum(len(k.compiled_kernels) for k in ti.lang.impl.get_runtime().kernels)


# --- device buffers ------------------------------------------------------

#: bytes of idle buffers kept for reuse; a dropped buffer beyond it is freed
IDLE_BUFFER_BYTES = 256 * 2**20
#: arches whose ``fill_uint`` zeroes a whole buffer of any dtype (Taichi's LLVM backends)
_POOL_ARCHES = CPU_ARCHES + ("cuda",)

_idle: dict[tuple, list] = {}  # (dtype name, shape) -> idle C++ Ndarray handles
_key_nbytes: dict[tuple, int] = {}  # (dtype name, shape) -> bytes of one buffer
_stats = {"allocated": 0, "reused": 0, "freed": 0, "idle_bytes": 0}
_pooled_cls = None


def _give_back(arr, key: tuple, nbytes: int, prog) -> None:
    """Keep a dropped array's buffer for reuse (called by its ``__del__``).
    Over :data:`IDLE_BUFFER_BYTES`, the idle buffers of the shapes used
    longest ago are freed to make room (``_idle`` keeps its keys in the
    order of their last use), so a process that built envs of many sizes
    keeps pooling the ones it builds now."""
    from taichi.lang import impl

    if impl.get_runtime().prog is not prog:  # the runtime was reset: the buffer is gone
        return
    while nbytes <= IDLE_BUFFER_BYTES < _stats["idle_bytes"] + nbytes:
        stale = next((k for k in _idle if k != key and _idle[k]), None)
        if stale is None:
            break
        lst = _idle[stale]
        old = lst.pop(0)
        if not lst:
            del _idle[stale]
        prog.delete_ndarray(old)
        _stats["freed"] += 1
        _stats["idle_bytes"] -= _key_nbytes[stale]
    if _stats["idle_bytes"] + nbytes > IDLE_BUFFER_BYTES:
        prog.delete_ndarray(arr)
        _stats["freed"] += 1
        return
    lst = _idle.pop(key, [])  # re-inserted last: the most recently used shape
    lst.append(arr)
    _idle[key] = lst
    _stats["idle_bytes"] += nbytes


def _pooled_class():
    global _pooled_cls
    if _pooled_cls is None:
        from taichi.lang._ndarray import Ndarray, ScalarNdarray

        class PooledNdarray(ScalarNdarray):
            """A ``ti.ndarray`` (scalar elements) whose buffer goes back to
            boat_gym's pool, not to Taichi, when the array is dropped."""

            def __init__(self, dtype, arr, key, nbytes, prog):
                Ndarray.__init__(self)
                self.dtype = dtype
                self.element_type = dtype
                self.arr = arr
                self.shape = tuple(arr.shape)
                self._pool_entry = (key, nbytes, prog)

            def __del__(self):
                try:
                    key, nbytes, prog = self._pool_entry
                    _give_back(self.arr, key, nbytes, prog)
                except Exception:  # interpreter shutdown: modules half torn down
                    pass

        _pooled_cls = PooledNdarray
    return _pooled_cls


def ndarray(dtype, shape):
    """A zero-filled ``ti.ndarray`` of scalar ``dtype`` and ``shape`` (an int
    or a tuple of ints), on a reused buffer when a dropped array of the same
    dtype and shape left one (see the module doc). It is a ``ti.ndarray`` in
    every respect (kernels, ``fill``, ``to_numpy``, ``from_numpy``). On
    Taichi's Vulkan, Metal and OpenGL backends it is a plain ``ti.ndarray``."""
    import numpy as np
    from taichi.lang import impl
    from taichi.lang.enums import Layout
    from taichi.lang.util import cook_dtype, to_numpy_type

    from boat_gym._taichi import ti

    info = active()
    dt = cook_dtype(dtype)
    shape = (int(shape),) if np.ndim(shape) == 0 else tuple(int(s) for s in shape)
    if info.resolved not in _POOL_ARCHES:
        _stats["allocated"] += 1
        return ti.ndarray(dt, shape)
    prog = impl.get_runtime().prog
    key = (str(dt), shape)
    nbytes = int(np.prod(shape)) * np.dtype(to_numpy_type(dt)).itemsize
    _key_nbytes[key] = nbytes
    try:
        arr = _idle.get(key, []).pop()
    except IndexError:
        arr = None
    if arr is None:
        arr = prog.create_ndarray(dt, list(shape), layout=Layout.NULL, zero_fill=True)
        _stats["allocated"] += 1
    else:
        _stats["idle_bytes"] -= nbytes
        _stats["reused"] += 1
        prog.fill_uint(arr, 0)  # zeroes every byte, whatever the dtype
    return _pooled_class()(dt, arr, key, nbytes, prog)


def buffer_stats() -> dict:
    """Counts of :func:`ndarray`'s buffers in this process: ``allocated``
    (new Taichi allocations), ``reused``, ``freed`` (dropped beyond
    :data:`IDLE_BUFFER_BYTES`), ``idle`` buffers and ``idle_bytes`` held."""
    return {**_stats, "idle": sum(len(v) for v in _idle.values())}


def free_idle_buffers() -> int:
    """Hand every idle buffer back to Taichi; returns how many."""
    from taichi.lang import impl

    prog = impl.get_runtime().prog
    n = 0
    for key in list(_idle):
        lst = _idle.pop(key, [])
        for arr in lst:
            if prog is not None:
                prog.delete_ndarray(arr)
            n += 1
    _stats["idle_bytes"] = 0
    _stats["freed"] += n
    return n
