"""The configuration language of boat_gym: typed, frozen config dataclasses
whose fields carry a unit, a meaning and an allowed range.

Every field is declared with :func:`param` (or :meth:`Quantity.param`, for a
quantity several configs share), which records its unit, its documentation
and its allowed range. Construction of a :class:`_Validated` dataclass
validates every field the same way: a wrong type or an out-of-range value
raises :class:`ValueError` naming the field and the allowed range; a field
typed with another config class is a nested config (a mapping of its keys
over the field's default). :func:`from_dict` additionally rejects unknown
keys, naming them and suggesting the closest; :func:`load_yaml` reads YAML
with a safe loader; :func:`describe` gives the rows of documentation tables
and of the generated YAML files. :mod:`boat_gym.config` re-exports all of it.

A value of the wrong kind where a mapping belongs (``physics=[]``) raises
:class:`ConfigTypeError`, a TypeError that is also a ValueError (so that
``except ValueError`` keeps catching every config error). A pair field
(``length=2``) is a ``(low, high)`` range unless declared ``ordered=False``:
``low <= high`` is checked with the elements.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import os
import warnings
from dataclasses import dataclass
from numbers import Real
from typing import Any, get_type_hints

import numpy as np

__all__ = [
    "ConfigTypeError",
    "param",
    "Quantity",
    "check_number",
    "is_real",
    "as_reals",
    "field_meta",
    "is_int",
    "check_count",
    "check_flag",
    "validate",
    "from_dict",
    "suggest",
    "load_yaml",
    "describe",
]


class ConfigTypeError(TypeError, ValueError):
    """A config value of the wrong kind (e.g. a list where a mapping belongs):
    a TypeError, and a ValueError like every other config error."""


def param(
    default: Any,
    unit: str = "",
    doc: str = "",
    lo: float | None = None,
    hi: float | None = None,
    choices: tuple | None = None,
    length: int | None = None,
    lo_open: bool = False,
    power_of_two: bool = False,
    hi_open: bool = False,
    item_length: int | None = None,
    integer: bool = False,
    ordered: bool | None = None,
):
    """A config field with its unit, documentation and allowed range.

    Args:
        default: default value (a tuple for vector-valued fields).
        unit: SI unit ("m", "kg", "s", "N", "rad", "" for dimensionless).
        doc: one-line description.
        lo, hi: inclusive bounds for numbers (element-wise for tuples);
            ``hi = math.inf`` admits infinity itself.
        choices: allowed values for strings.
        length: required length for tuple fields.
        lo_open, hi_open: ``lo`` (``hi``) itself is excluded.
        power_of_two: integers must be powers of two.
        item_length: tuple fields of tuples (e.g. a palette of RGB triples),
            each of this many numbers in ``[lo, hi]``.
        integer: the elements of a tuple field are integers.
        ordered: a tuple field is a ``(low, high)`` range, ``low <= high``
            (default: the pairs, ``length = 2``; ``False`` for a pair that is
            a vector, e.g. an ``(x, y)`` current).
    """
    meta = {
        "unit": unit,
        "doc": doc,
        "lo": lo,
        "hi": hi,
        "choices": choices,
        "length": length,
        "lo_open": lo_open,
        "power_of_two": power_of_two,
        "hi_open": hi_open,
        "item_length": item_length,
        "integer": integer,
        "ordered": length == 2 if ordered is None else ordered,
    }
    if isinstance(default, (list, dict)):
        raise TypeError("use tuples (immutable) as defaults")
    return dataclasses.field(default=default, metadata=meta)


def _range_text(meta: dict) -> str:
    if meta.get("choices") is not None:
        return f"one of {list(meta['choices'])}"
    lo, hi = meta.get("lo"), meta.get("hi")
    unit = f" {meta['unit']}" if meta.get("unit") else ""
    lo_s = "-inf" if lo is None else f"{lo:g}"
    hi_s = "inf" if hi is None else f"{hi:g}"
    left = "(" if meta.get("lo_open") or lo is None else "["
    right = "]" if hi is not None and not meta.get("hi_open") else ")"
    text = f"in {left}{lo_s}, {hi_s}{right}{unit}"
    return f"a power of two {text}" if meta.get("power_of_two") else text


def is_int(value) -> bool:
    """Whether ``value`` is a Python or NumPy int (not a bool, a float or a
    string): the integers boat_gym's counts and seeds take."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def check_count(name: str, value) -> int:
    """``value`` as an int >= 1 (a count: boats, envs, steps; see
    :func:`is_int`), ValueError naming ``name`` otherwise."""
    if not is_int(value) or value < 1:
        raise ValueError(f"{name} must be an int >= 1, got {value!r}")
    return int(value)


def check_flag(name: str, value) -> bool:
    """``value`` as a bool (a Python or NumPy bool, not an int or a string),
    ValueError naming ``name`` otherwise."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be a bool, got {value!r}")
    return bool(value)


def is_real(value) -> bool:
    """Whether ``value`` is a real number, Python or NumPy (not a bool, a
    complex or a string): what :func:`check_number` takes, for a caller
    with its own range and message."""
    return isinstance(value, (Real, np.number)) and not isinstance(
        value, (bool, np.bool_, complex, np.complexfloating)
    )


def _has_bool(value) -> bool:
    """Whether ``value`` is a bool or a list / tuple holding one (numpy reads
    ``[True, 0.5]`` as numbers)."""
    if isinstance(value, (bool, np.bool_)):
        return True
    if isinstance(value, (list, tuple)):
        return any(_has_bool(v) for v in value)
    return False


def as_reals(value, nested_bools: bool = False) -> np.ndarray:
    """``value`` (a number, or a sequence or array of numbers) as a float64
    array (no copy of a float64 array). TypeError, for the caller to word
    as its own ValueError, where ``value`` is not numbers: a string, None, a
    bool, a ragged sequence, or (unless ``nested_bools``) a list holding a
    bool."""
    try:
        given = np.asarray(value)
    except (TypeError, ValueError):
        raise TypeError(f"not numbers: {value!r}") from None
    if given.dtype.kind not in "iuf" or (not nested_bools and _has_bool(value)):
        raise TypeError(f"not numbers: {value!r}")
    return given.astype(np.float64, copy=False)


def field_meta(cls, name: str) -> dict:
    """The ``param`` metadata (unit, doc, range ``lo`` / ``hi``, ...) of the
    field ``name`` of the config dataclass ``cls``."""
    return dict(next(f for f in dataclasses.fields(cls) if f.name == name).metadata)


def _check_number(name: str, value: Any, kind: type, meta: dict) -> Any:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (Real, np.number)):
        noun = "an integer" if kind is int else "a number"
        raise ValueError(f"{name} must be {noun} {_range_text(meta)}, got {value!r}")
    if isinstance(value, (complex, np.complexfloating)):
        raise ValueError(f"{name} must be a real number {_range_text(meta)}, got {value!r}")
    lo, hi = meta.get("lo"), meta.get("hi")
    if kind is int:
        if not math.isfinite(value) or float(value) != int(value):
            raise ValueError(f"{name} must be an integer {_range_text(meta)}, got {value!r}")
        value = int(value)
    else:
        value = float(value)
        if not math.isfinite(value) and not (value == math.inf and hi == math.inf):
            raise ValueError(f"{name} must be finite and {_range_text(meta)}, got {value!r}")
    below = lo is not None and (value <= lo if meta.get("lo_open") else value < lo)
    above = hi is not None and (value >= hi if meta.get("hi_open") else value > hi)
    pow2 = meta.get("power_of_two") and value & (value - 1)
    if below or above or pow2:
        noun = "an integer " if kind is int and not meta.get("power_of_two") else ""
        raise ValueError(f"{name} must be {noun}{_range_text(meta)}, got {value!r}")
    return value


def check_number(
    name: str,
    value: Any,
    lo: float | None = None,
    hi: float | None = None,
    unit: str = "",
    integer: bool = False,
    lo_open: bool = False,
    hi_open: bool = False,
    power_of_two: bool = False,
):
    """``value`` as a float (an int with ``integer``) in ``[lo, hi]``
    (``(lo, hi]`` with ``lo_open``, ``[lo, hi)`` with ``hi_open``; a power of
    two with ``power_of_two``): the check behind every config field.

    Raises:
        ValueError: naming ``name`` and the allowed range.
    """
    meta = {
        "lo": lo,
        "hi": hi,
        "unit": unit,
        "lo_open": lo_open,
        "hi_open": hi_open,
        "power_of_two": power_of_two,
    }
    return _check_number(name, value, int if integer else float, meta)


@dataclass(frozen=True)
class Quantity:
    """A physical quantity that several configs, reset options and functions
    take: its unit, meaning and allowed range are declared here once, and
    every field of it (:meth:`param`) and every argument check of it
    (:meth:`check`) uses this one declaration."""

    name: str
    unit: str
    doc: str
    lo: float | None = None
    hi: float | None = None
    integer: bool = False
    lo_open: bool = False

    def param(
        self,
        default: Any,
        doc: str | None = None,
        length: int | None = None,
        ordered: bool | None = None,
    ):
        """A config field of this quantity (``length``: a tuple of that many,
        e.g. 2 for a randomisation range; ``ordered``: see :func:`param`)."""
        return param(
            default,
            self.unit,
            doc or self.doc,
            self.lo,
            self.hi,
            length=length,
            lo_open=self.lo_open,
            integer=self.integer,
            ordered=ordered,
        )

    def check(self, value: Any, name: str | None = None):
        """``value`` checked against the declared range (ValueError naming it)."""
        return check_number(
            name or self.name, value, self.lo, self.hi, self.unit, self.integer, self.lo_open
        )


def _check_items(name: str, value, n: int, meta: dict) -> tuple:
    """One entry of a tuple-of-tuples field: ``n`` numbers in range."""
    if isinstance(value, np.ndarray) and value.ndim == 1:
        value = value.tolist()
    if not isinstance(value, (tuple, list)) or len(value) != n:
        raise ValueError(f"{name} must be {n} numbers {_range_text(meta)}, got {value!r}")
    return tuple(_check_number(f"{name}[{i}]", v, float, meta) for i, v in enumerate(value))


def _nested_cls(hint):
    """The config class of a nested-config field (a _Validated dataclass), or None."""
    if isinstance(hint, type) and dataclasses.is_dataclass(hint) and issubclass(hint, _Validated):
        return hint
    return None


def _nested_value(name: str, cls, default, value):
    """A nested config field's value: an instance of ``cls``, a mapping of its
    keys over the field's default (None: the default, as ``{}``), or a bool
    for its ``shorthand`` field."""
    if isinstance(value, cls):
        return value
    base = default if isinstance(default, cls) else cls()
    shorthand = getattr(cls, "shorthand", None)
    if value is None:
        value = {}
    if shorthand and isinstance(value, (bool, np.bool_)):
        value = {shorthand: bool(value)}
    if not isinstance(value, dict):
        alt = f" or true / false ({shorthand})" if shorthand else ""
        raise ConfigTypeError(
            f"{name} must be a mapping of {cls.__name__} keys{alt}, "
            f"got {type(value).__name__} {value!r}"
        )
    current = {f.name: getattr(base, f.name) for f in dataclasses.fields(cls)}
    try:
        return from_dict(cls, {**current, **value})
    except ValueError as exc:
        raise type(exc)(f"{name}: {exc}") from None


def validate(obj) -> None:
    """Check (and normalise, e.g. int -> float) every field of a config dataclass."""
    hints = get_type_hints(type(obj))
    for f in dataclasses.fields(obj):
        meta = f.metadata
        name = f.name
        value = getattr(obj, name)
        hint = hints[name]
        hint_s = str(hint)
        if value is None and "None" in hint_s:
            continue
        nested = _nested_cls(hint)
        if nested is not None:
            value = _nested_value(name, nested, f.default, value)
        elif hint in (float, int) or hint_s in ("float | None", "int | None"):
            kind = int if (hint is int or hint_s.startswith("int")) else float
            value = _check_number(name, value, kind, meta)
        elif hint is bool:
            if not isinstance(value, (bool, np.bool_)):
                raise ValueError(f"{name} must be true or false, got {value!r}")
            value = bool(value)
        elif hint is str or hint_s == "str | None":
            if not isinstance(value, str):
                raise ValueError(f"{name} must be a string, got {value!r}")
            if meta.get("choices") is not None and value not in meta["choices"]:
                raise ValueError(f"{name} must be {_range_text(meta)}, got {value!r}")
        elif hint is tuple or hint_s.startswith("tuple"):
            if isinstance(value, np.ndarray) and value.ndim == 1:
                value = value.tolist()
            if not isinstance(value, (tuple, list)):
                raise ValueError(f"{name} must be a list of numbers, got {value!r}")
            n = meta.get("length")
            if n is not None and len(value) != n:
                raise ValueError(f"{name} must have {n} elements, got {len(value)}")
            m = meta.get("item_length")
            if m is not None:
                value = tuple(_check_items(f"{name}[{i}]", v, m, meta) for i, v in enumerate(value))
            else:
                given = tuple(value)
                kind = int if meta.get("integer") else float
                value = tuple(
                    _check_number(f"{name}[{i}]", v, kind, meta) for i, v in enumerate(value)
                )
                if meta.get("ordered") and value[0] > value[1]:
                    noun = "integers" if kind is int else "each"
                    raise ValueError(
                        f"{name} must be an increasing range (low, high) with low <= high, "
                        f"{noun} {_range_text(meta)}, got {given!r}"
                    )
        elif hint is dict or hint_s.startswith("dict"):
            if value is None and f.default_factory is not dataclasses.MISSING:
                value = f.default_factory()  # None: the default, as for the sections
            if not isinstance(value, dict):
                raise ConfigTypeError(
                    f"{name} must be a mapping, got {type(value).__name__} {value!r}"
                )
        object.__setattr__(obj, name, value)


def from_dict(cls, data: dict | None = None, **overrides):
    """Build ``cls`` from a mapping plus keyword overrides, rejecting unknown keys."""
    merged = dict(data or {})
    merged.update(overrides)
    _map_deprecated(cls, merged)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(merged) - names)
    if unknown:
        raise ValueError(
            f"unknown {cls.__name__} key(s) {unknown}{suggest(unknown, names)}; "
            f"allowed keys: {sorted(names)}"
        )
    hints = get_type_hints(cls)
    for f in dataclasses.fields(cls):
        # a nested config given as a mapping (a section of a YAML file): its
        # keys over the field's default, as validate() reads one (so also for
        # a config, e.g. SimConfig, whose constructor takes only instances)
        kind = _nested_cls(hints.get(f.name))
        if kind is not None and isinstance(merged.get(f.name), dict):
            merged[f.name] = _nested_value(f.name, kind, f.default, merged[f.name])
    return cls(**merged)


def _map_deprecated(cls, merged: dict) -> None:
    """Move the deprecated keys of ``cls`` (its ``deprecated_keys``: old key ->
    (nested field, key)) into their nested mappings, with a DeprecationWarning."""
    for old, (field, key) in getattr(cls, "deprecated_keys", {}).items():
        if old not in merged:
            continue
        warnings.warn(
            f"{cls.__name__} key {old!r} is deprecated: give {field}={{{key!r}: ...}} "
            f"(a mapping of the {field} config's keys)",
            DeprecationWarning,
            stacklevel=3,
        )
        value = merged.pop(old)
        nested = merged.get(field)
        if nested is None:
            nested = {}
        elif isinstance(nested, dict) and key in nested:
            raise ValueError(
                f"{cls.__name__} keys {old!r} (deprecated) and {field}[{key!r}] both given: "
                f"give only {field}={{{key!r}: ...}}"
            )
        elif isinstance(nested, (bool, np.bool_)):
            nested = {getattr(get_type_hints(cls)[field], "shorthand", None): bool(nested)}
        elif not isinstance(nested, dict):
            nested = dataclasses.asdict(nested)
        merged[field] = {**nested, key: value}


def suggest(unknown, allowed) -> str:
    """``"; did you mean 'x'?"`` naming the allowed key closest to each unknown
    key (difflib), or ``""`` when none is close."""
    import difflib

    allowed = sorted(str(a) for a in allowed)
    pairs = []
    for key in unknown:
        close = difflib.get_close_matches(str(key), allowed, n=1, cutoff=0.6)
        if close:
            pairs.append(f"{close[0]!r} for {str(key)!r}" if len(unknown) > 1 else repr(close[0]))
    return f"; did you mean {', '.join(pairs)}?" if pairs else ""


@functools.cache
def _unique_key_loader():
    """A safe YAML loader that rejects a key given twice in one mapping
    (:class:`DuplicateKeyError` naming it and both lines; PyYAML itself keeps
    the last)."""
    import yaml

    class UniqueKeyLoader(yaml.SafeLoader):
        def construct_mapping(self, node, deep=False):
            if isinstance(node, yaml.MappingNode):
                seen: dict = {}
                for key_node, _ in node.value:
                    if key_node.tag == "tag:yaml.org,2002:merge":
                        continue
                    key = self.construct_object(key_node, deep=True)
                    line = key_node.start_mark.line + 1
                    try:
                        first = seen.get(key)
                    except TypeError:  # an unhashable key: PyYAML's own error follows
                        break
                    if first is not None:
                        raise DuplicateKeyError(
                            f"key {key!r} is given twice, at line {first} and line {line} "
                            "(give each key once)"
                        )
                    seen[key] = line
            return super().construct_mapping(node, deep)

    return UniqueKeyLoader


class DuplicateKeyError(ValueError):
    """A YAML mapping that gives a key twice."""


def load_yaml(path: str | os.PathLike) -> dict:
    """Read a YAML mapping with a safe loader that rejects duplicate keys."""
    import yaml

    try:
        path = os.fspath(path)
    except TypeError:
        raise TypeError(f"config must be a YAML file path or a mapping, got {path!r}") from None
    if not os.path.isfile(path):
        raise ValueError(f"config file {path!r} does not exist")
    try:
        with open(path, encoding="utf-8") as fh:
            data = yaml.load(fh, Loader=_unique_key_loader())  # noqa: S506 - a SafeLoader
    except DuplicateKeyError as exc:
        raise ValueError(f"config file {path!r}: {exc}") from None
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise ValueError(
            f"config file {path!r} is not UTF-8 YAML that the safe loader accepts: {exc}"
        ) from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ValueError(f"config file {path!r} must hold a mapping, got {type(data).__name__}")
    return data


def describe(cls) -> list[tuple[str, Any, str, str, str]]:
    """(name, default, unit, range, doc) rows for documentation tables."""
    rows = []
    for f in dataclasses.fields(cls):
        m = f.metadata
        rows.append((f.name, f.default, m.get("unit", ""), _range_text(m), m.get("doc", "")))
    return rows


class _Validated:
    def __post_init__(self):
        validate(self)

    def replace(self, **changes):
        """A copy with some fields changed (validated)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)
