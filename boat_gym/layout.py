"""Named fields of the packed float rows that boat_gym's kernels read.

The physics, wake and render kernels take a few flat float arrays, one per
concern (the physics constants, a row of parameters per boat, a row of
outputs per boat, the render scene header), rather than many scalar
arguments or Taichi structs: in Taichi 1.7 every further kernel argument
costs launch time, and a ``ti.types.struct`` argument costs more than a
flat array (``benchmarks/bench_launch.py`` times both).

A :class:`Layout` declares such a row once: its fields in order, each with
its size (floats) and unit. The offsets follow from the order, so adding a
field is one line where the layout is declared. Kernels read fields as
compile-time constants (``cfg[CFG.DT]``, ``bp[b, BP.TP + 1]``); host code
fills rows by name (:meth:`Layout.pack`, :meth:`Layout.slice`), and
:meth:`Layout.pack` refuses a row with a field left out or unknown.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Field:
    """One field of a :class:`Layout`: ``size`` floats from ``offset``."""

    name: str
    offset: int
    size: int
    doc: str

    @property
    def columns(self) -> slice:
        """Its columns of a row: ``row[..., field.columns]``."""
        return slice(self.offset, self.offset + self.size)


class Layout:
    """A packed float row with named fields.

    Args:
        name: what the row is (used in error messages).
        fields: ``(name, size, doc)`` triples in row order; ``name`` is an
            upper-case identifier and becomes an attribute holding the
            field's offset; ``doc`` says what it is, with its unit.
        size: the row's length, at least the fields' total (a row may be
            padded); default the total.
    """

    def __init__(self, name: str, fields: Sequence[tuple[str, int, str]], size: int | None = None):
        self.name = name
        self.fields: dict[str, Field] = {}
        offset = 0
        for fname, fsize, doc in fields:
            if not fname.isidentifier() or not fname.isupper():
                raise ValueError(f"{name}: field name {fname!r} must be an upper-case identifier")
            if fname in self.fields:
                raise ValueError(f"{name}: field {fname!r} declared twice")
            if int(fsize) < 1:
                raise ValueError(f"{name}: field {fname!r} has size {fsize}; it must be >= 1")
            self.fields[fname] = Field(fname, offset, int(fsize), doc)
            setattr(self, fname, offset)
            offset += int(fsize)
        self.used = offset
        self.size = offset if size is None else int(size)
        if self.size < offset:
            raise ValueError(f"{name}: size {self.size} is below its fields' total {offset}")

    def __len__(self) -> int:
        return self.size

    def __repr__(self) -> str:
        return f"Layout({self.name!r}, {len(self.fields)} fields, size {self.size})"

    def field(self, name: str) -> Field:
        """The field called ``name``; a clear error for an unknown one."""
        try:
            return self.fields[name]
        except KeyError:
            raise KeyError(
                f"{self.name} has no field {name!r}; fields: {', '.join(self.fields)}"
            ) from None

    def slice(self, name: str) -> slice:
        """The columns of field ``name``: ``row[..., layout.slice("TP")]``."""
        return self.field(name).columns

    def pack(self, values: Mapping[str, object], out: np.ndarray | None = None) -> np.ndarray:
        """Fill a row (or the last axis of ``out``) from ``values``, a mapping of
        every field's name to a scalar or an array of the field's size
        (broadcast over leading axes). Padding is left zero. Raises
        ``KeyError`` naming a field that is missing or unknown, and
        ``ValueError`` for a value of the wrong size."""
        missing = [k for k in self.fields if k not in values]
        unknown = [k for k in values if k not in self.fields]
        if missing or unknown:
            parts = []
            if missing:
                parts.append(f"missing {', '.join(missing)}")
            if unknown:
                parts.append(f"unknown {', '.join(map(str, unknown))}")
            raise KeyError(f"{self.name} row: {'; '.join(parts)}")
        if out is None:
            out = np.zeros(self.size)
        elif out.shape[-1] != self.size:
            raise ValueError(
                f"{self.name} row: last axis has {out.shape[-1]} entries, not {self.size}"
            )
        for name, f in self.fields.items():
            v = np.asarray(values[name], dtype=float)
            if f.size > 1 and (v.ndim == 0 or v.shape[-1] != f.size):
                raise ValueError(f"{self.name}.{name}: {f.size} values, got shape {v.shape}")
            try:
                out[..., f.columns] = v if f.size > 1 else v[..., None]
            except ValueError:
                raise ValueError(
                    f"{self.name}.{name}: shape {v.shape} does not fit rows of shape {out.shape[:-1]}"
                ) from None
        return out

    def unpack(self, row: np.ndarray) -> dict[str, np.ndarray]:
        """The fields of ``row`` (last axis) by name: scalars for size-1
        fields, arrays of the field's size otherwise (views, not copies)."""
        row = np.asarray(row)
        return {
            name: row[..., f.offset] if f.size == 1 else row[..., f.columns]
            for name, f in self.fields.items()
        }

    def table(self) -> str:
        """The layout as a Markdown table (offset, size, field, meaning)."""
        lines = ["| offset | size | field | meaning |", "|---|---|---|---|"]
        lines += [f"| {f.offset} | {f.size} | `{f.name}` | {f.doc} |" for f in self.fields.values()]
        return "\n".join(lines)
