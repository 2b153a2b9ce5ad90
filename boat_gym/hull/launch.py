"""A cheaper launch for a Taichi kernel called every step with the same arrays.

Calling a ``@ti.kernel`` costs about 4 microseconds of Python per ndarray
argument (Taichi looks up the compiled instance from the argument features,
then checks and sets each argument), so the physics step's two dozen
arguments cost more than the arithmetic of a small batch. :class:`Launcher`
does the look-up once per set of argument objects (keyed by their identity,
holding references to them so the identities stay valid) and afterwards
only fills a fresh launch context: the same compiled kernel, launched the
way ``Kernel.__call__`` launches it.

It relies on the internals of Taichi 1.7 (``Kernel.ensure_compiled``, the
launch context's setters, ``Program.launch_kernel``); where they are missing,
or an argument is of a kind it does not handle (only ``ti.ndarray``,
C-contiguous numpy arrays and Python scalars), it calls the kernel the
ordinary way.
"""

from __future__ import annotations

import numpy as np

from boat_gym._taichi import ti

__all__ = ["Launcher"]

_MAX_CACHED = 8


class Launcher:
    """``Launcher(kernel)(*args)`` is ``kernel(*args)``, launched faster when
    the same array objects come again. ``Launcher.launches`` counts the
    launches that bypassed ``Kernel.__call__`` (for launch counts)."""

    launches = 0

    def __init__(self, kernel) -> None:
        self.kernel = kernel
        self._plans: dict[tuple, tuple] = {}
        self.fast = True  # False: always the ordinary call

    def __call__(self, *args) -> None:
        if not self.fast:
            self.kernel(*args)
            return
        from taichi.lang import impl

        prog = impl.get_runtime().prog
        sig = (id(prog),) + tuple(
            type(a) if isinstance(a, (bool, int, float)) else id(a) for a in args
        )
        plan = self._plans.get(sig)
        if plan is None:
            plan = self._plan(prog, args)
            if plan is None:
                self.kernel(*args)
                return
            if len(self._plans) >= _MAX_CACHED:
                self._plans.pop(next(iter(self._plans)))
            self._plans[sig] = plan
        t_kernel, compiled, arrays, floats, ints, _refs = plan
        ctx = t_kernel.make_launch_context()
        for i, kind, a in arrays:
            if kind == 0:
                ctx.set_arg_ndarray((i,), a)
            else:
                ctx.set_arg_external_array_with_shape((i,), *a)
        for i in floats:
            ctx.set_arg_float((i,), float(args[i]))
        for i in ints:
            ctx.set_arg_int((i,), int(args[i]))
        prog.launch_kernel(compiled, ctx)
        Launcher.launches += 1

    def _plan(self, prog, args):
        """(compiled kernel, its compiled data, array setters, float and int
        argument slots, the argument objects) or None (use the ordinary call)."""
        from taichi.lang.util import cook_dtype
        from taichi.types import primitive_types
        from taichi.types.utils import is_signed

        try:
            prim = self.kernel._primal
            if len(args) != len(prim.arguments):
                return None
            arrays, floats, ints = [], [], []
            for i, (a, spec) in enumerate(zip(args, prim.arguments, strict=True)):
                ann = spec.annotation
                if isinstance(a, ti.Ndarray):
                    if a.grad is not None:
                        return None
                    arrays.append((i, 0, a.arr))
                elif isinstance(a, np.ndarray):
                    if not a.flags.c_contiguous or a.dtype == object:
                        return None
                    # element dims of a vector-typed annotation are not handled here
                    if (
                        getattr(ann, "dtype", None) is not None
                        and id(ann.dtype) not in primitive_types.type_ids
                    ):
                        return None
                    arrays.append((i, 1, (int(a.ctypes.data), a.nbytes, list(a.shape), 0)))
                elif id(ann) in primitive_types.real_type_ids:
                    floats.append(i)
                elif id(ann) in primitive_types.integer_type_ids and isinstance(
                    a, (int, np.integer)
                ):
                    if not is_signed(cook_dtype(ann)):
                        return None
                    ints.append(i)
                else:
                    return None
            key = prim.ensure_compiled(*args)
            t_kernel = prim.compiled_kernels[key]
            compiled = prog.compile_kernel(prog.config(), prog.get_device_caps(), t_kernel)
        except (AttributeError, TypeError, KeyError):
            self.fast = False
            return None
        return t_kernel, compiled, arrays, floats, ints, tuple(args)
