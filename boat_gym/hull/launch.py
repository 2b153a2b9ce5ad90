"""A cheaper launch for a Taichi kernel called every step with the same arrays.

Calling a ``@ti.kernel`` costs about 4 microseconds of Python per ndarray
argument (Taichi looks up the compiled instance from the argument features,
then checks and sets each argument), so the physics step's two dozen
arguments cost more than the arithmetic of a small batch. :class:`Launcher`
does the look-up once per set of array arguments (keyed by their identity,
holding references to them so the identities stay valid) and afterwards
only fills the launch context: the same compiled kernel, launched the way
``Kernel.__call__`` launches it. ``ti.template()`` arguments (Python
scalars) select the compiled instance: their values are part of the key.
On the CPU the filled context is kept (arrays bound by their host
addresses), so a repeated launch sets only its scalar arguments: about 50
microseconds less per launch of the physics step's 19 arrays than filling
a context afresh.

It relies on the internals of Taichi 1.7 (``Kernel.ensure_compiled``, the
launch context's setters, ``Program.launch_kernel``); where they are missing,
or an argument is of a kind it does not handle (only ``ti.ndarray``,
C-contiguous numpy arrays, Python scalars and scalar templates), it calls
the kernel the ordinary way.
"""

from __future__ import annotations

import numpy as np

from boat_gym._taichi import ti

impl = ti.lang.impl  # (taichi is imported through boat_gym._taichi)

__all__ = ["Launcher"]

_MAX_CACHED = 8


class Launcher:
    """``Launcher(kernel)(*args)`` is ``kernel(*args)``, launched faster when
    the same array objects come again. ``Launcher.launches`` counts the
    launches that bypassed ``Kernel.__call__`` (for launch counts).

    On the CPU a plan also keeps its filled launch context: every array is
    bound by its host address (a ``ti.ndarray``'s data does not move), so a
    repeated launch sets only the scalar arguments. Elsewhere a fresh context
    is filled at every launch, as ``Kernel.__call__`` does."""

    launches = 0

    def __init__(self, kernel) -> None:
        self.kernel = kernel
        self._plans: dict[tuple, tuple] = {}
        self.fast = True  # False: always the ordinary call
        self._sig = None  # (array getter, template getter) from the annotations
        self._templates: frozenset[int] = frozenset()  # their positions, with _sig

    def __call__(self, *args) -> None:
        if not self.fast:
            self.kernel(*args)
            return
        prog = impl.get_runtime().prog
        if self._sig is None and not self._read_signature():
            self.kernel(*args)
            return
        arrays_of, templates_of = self._sig
        try:
            sig = (id(prog), len(args), *map(id, arrays_of(args)), *templates_of(args))
            plan = self._plans.get(sig)
        except (IndexError, TypeError):  # too few arguments, an unhashable template
            self.kernel(*args)
            return
        if plan is None:
            plan = self._plan(prog, args)
            if plan is None:
                self.kernel(*args)
                return
            if len(self._plans) >= _MAX_CACHED:
                self._plans.pop(next(iter(self._plans)))
            self._plans[sig] = plan
        t_kernel, compiled, arrays, floats, ints, ctx, _refs = plan
        if ctx is None:
            ctx = t_kernel.make_launch_context()
            for slot, kind, a in arrays:
                if kind == 0:
                    ctx.set_arg_ndarray(slot, a)
                else:
                    ctx.set_arg_external_array_with_shape(slot, *a)
        for slot, i in floats:
            ctx.set_arg_float(slot, float(args[i]))
        for slot, i in ints:
            ctx.set_arg_int(slot, int(args[i]))
        prog.launch_kernel(compiled, ctx)
        Launcher.launches += 1

    def _read_signature(self) -> bool:
        """Which positions hold arrays and which ``ti.template()`` values,
        from the kernel's annotations (False: they cannot be read; use the
        ordinary call)."""
        from operator import itemgetter

        from taichi.types import ndarray_type
        from taichi.types.annotations import template

        try:
            anns = [spec.annotation for spec in self.kernel._primal.arguments]
        except AttributeError:
            self.fast = False
            return False
        arr = [i for i, a in enumerate(anns) if isinstance(a, ndarray_type.NdarrayType)]
        tpl = [i for i, a in enumerate(anns) if isinstance(a, template)]

        def getter(pos):
            if not pos:
                return lambda args: ()
            if len(pos) == 1:
                return lambda args, g=itemgetter(pos[0]): (g(args),)
            return itemgetter(*pos)

        self._templates = frozenset(tpl)
        self._sig = (getter(arr), getter(tpl))
        return True

    def _plan(self, prog, args):
        """(compiled kernel, its compiled data, array setters, float and int
        argument slots, the filled launch context or None, the argument
        objects) or None (use the ordinary call)."""
        from taichi._lib import core as _ti_core
        from taichi.lang.util import cook_dtype
        from taichi.types import primitive_types
        from taichi.types.utils import is_signed

        try:
            prim = self.kernel._primal
            if len(args) != len(prim.arguments):
                return None
            on_cpu = impl.current_cfg().arch in (_ti_core.Arch.x64, _ti_core.Arch.arm64)
            reuse = on_cpu
            arrays, floats, ints = [], [], []
            skipped = 0  # template arguments take no launch-context slot
            for i, (a, spec) in enumerate(zip(args, prim.arguments, strict=True)):
                ann = spec.annotation
                slot = (i - skipped,)
                if i in self._templates:
                    if not isinstance(a, (bool, int, float)):
                        return None
                    skipped += 1
                    continue
                if isinstance(a, ti.Ndarray):
                    if a.grad is not None:
                        return None
                    if on_cpu and not a.element_shape:
                        # host memory: bound by address, like a numpy array
                        ptr = int(prog.get_ndarray_data_ptr_as_int(a.arr))
                        nbytes = a._get_nelement() * a._get_element_size()
                        arrays.append((slot, 1, (ptr, nbytes, list(a.shape), 0)))
                    else:
                        reuse = False
                        arrays.append((slot, 0, a.arr))
                elif isinstance(a, np.ndarray):
                    if not a.flags.c_contiguous or a.dtype == object:
                        return None
                    # element dims of a vector-typed annotation are not handled here
                    if (
                        getattr(ann, "dtype", None) is not None
                        and id(ann.dtype) not in primitive_types.type_ids
                    ):
                        return None
                    arrays.append((slot, 1, (int(a.ctypes.data), a.nbytes, list(a.shape), 0)))
                elif id(ann) in primitive_types.real_type_ids:
                    floats.append((slot, i))
                elif id(ann) in primitive_types.integer_type_ids and isinstance(
                    a, (int, np.integer)
                ):
                    if not is_signed(cook_dtype(ann)):
                        return None
                    ints.append((slot, i))
                else:
                    return None
            key = prim.ensure_compiled(*args)
            t_kernel = prim.compiled_kernels[key]
            compiled = prog.compile_kernel(prog.config(), prog.get_device_caps(), t_kernel)
            ctx = None
            if reuse:
                ctx = t_kernel.make_launch_context()
                for slot, _kind, a in arrays:
                    ctx.set_arg_external_array_with_shape(slot, *a)
        except (AttributeError, TypeError, KeyError):
            self.fast = False
            return None
        return t_kernel, compiled, arrays, floats, ints, ctx, tuple(args)
