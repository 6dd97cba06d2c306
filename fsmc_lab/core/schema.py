"""Config keys declared once: type, default, unit and allowed values (standard library only).

Every controller and task module declares its config schema as a plain dataclass next to its builder,
each field made with :func:`param`::

    @dataclass
    class PlaneTaskConf(TaskConf):
        radius: float = param(0.05, "m", "> 0")

The dataclass is the structured config Hydra composes (``fsmc_lab.config.build`` stores it in the ConfigStore as
:func:`schema_name`, the name the option's YAML lists in its defaults); its defaults are the core's
(:func:`defaults`); and :func:`check` refuses a value outside what the field declares with one line
naming the key, the value and the allowed range. No Hydra or OmegaConf here: the core stays importable
on its own.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import re
import types
import typing
from dataclasses import dataclass

#: OmegaConf's marker of a mandatory value (a plain string, so no OmegaConf import is needed).
MISSING = "???"

_RANGE = re.compile(r"^\s*(?:(?P<op>>=|<=|>|<)\s*(?P<bound>\S+)|(?P<lo_br>[\[(])\s*(?P<lo>[^,]+),\s*"
                    r"(?P<hi>[^\])]+)(?P<hi_br>[\])]))\s*$")


@dataclass(frozen=True)
class Range:
    """An interval written as in the docs: ``> 0``, ``>= 0``, ``<= 0``, ``(0, 1)``, ``[0, 1)``, ``[1, 10]``."""

    text: str
    low: float = -math.inf
    high: float = math.inf
    low_open: bool = True
    high_open: bool = True

    @classmethod
    def parse(cls, text: str) -> Range:
        match = _RANGE.match(text)
        if not match:
            raise ValueError(f"bad range {text!r}")
        if match["op"]:
            bound = float(match["bound"])
            op = match["op"]
            if op.startswith(">"):
                return cls(text, low=bound, low_open=op == ">")
            return cls(text, high=bound, high_open=op == "<")
        return cls(f"in {text}", low=float(match["lo"]), high=float(match["hi"]),
                   low_open=match["lo_br"] == "(", high_open=match["hi_br"] == ")")

    def __contains__(self, value: float) -> bool:
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above and below

    def __str__(self) -> str:
        return self.text


@dataclass(frozen=True)
class Spec:
    """What a config key allows besides its type.

    unit : str
        Unit shown in messages and docs ("" = dimensionless).
    range : Range or None
        Allowed interval of every number in the value (lists: every element). Numbers are always finite.
    choices : tuple of str or None
        Allowed strings.
    length : int, str or tuple, optional
        Allowed list length: a number, ``"joints"`` or ``"task_dim"`` of the robot, or a tuple of these.
    per_axis : bool
        A per-axis list: a scalar given on the command line means the same value on every axis.
    rebuild : bool
        False when any value that passes the range check builds (validating a sweep then builds one job
        of the key's values, not one per value: e.g. a seed).
    order : str or None
        ``"<"`` (``"<="``): a list's numbers (each inner list's, for a list of lists) must increase strictly
        (must not decrease), e.g. a universe [lower, upper] or the cores of a fuzzy partition.
    """

    unit: str = ""
    range: Range | None = None
    choices: tuple[str, ...] | None = None
    length: int | str | tuple | None = None
    per_axis: bool = False
    rebuild: bool = True
    order: str | None = None

    def describe(self) -> str:
        """The allowed values in words, e.g. ``finite, > 0 (m)``."""
        text = f"one of {', '.join(self.choices)}" if self.choices else (str(self.range) if self.range else "finite")
        return text + (f" ({self.unit})" if self.unit else "")


def param(default: typing.Any = MISSING, unit: str = "", range: str | None = None, *,  # noqa: A002
          choices: typing.Iterable[str] | None = None, length: int | str | tuple | None = None,
          per_axis: bool = False, rebuild: bool = True, order: str | None = None) -> typing.Any:
    """A dataclass field carrying its :class:`Spec` (list and dict defaults are copied per instance)."""
    if order not in (None, "<", "<="):
        raise ValueError(f"order must be '<' or '<=', got {order!r}")
    spec = Spec(unit=unit, range=Range.parse(range) if range else None,
                choices=tuple(choices) if choices is not None else None, length=length, per_axis=per_axis,
                rebuild=rebuild, order=order)
    metadata = {"spec": spec}
    if isinstance(default, (list, dict)):
        return dataclasses.field(default_factory=lambda: _copy(default), metadata=metadata)
    if dataclasses.is_dataclass(default) and isinstance(default, type):
        return dataclasses.field(default_factory=default, metadata=metadata)
    return dataclasses.field(default=default, metadata=metadata)


def core_fields(schema: type, skip: typing.Iterable[str] = ()) -> type:
    """A dataclass with the schema's fields (names, types, defaults) but those in ``skip``: the base of the core
    class the schema configures, so that each key is declared once, in the schema, with its unit and range.
    Lists become tuples (a core object's settings are not edited in place); dicts are copied per instance."""
    specs = []
    for f in dataclasses.fields(schema):
        if f.name in skip:
            continue
        value = f.default if f.default is not dataclasses.MISSING else f.default_factory()
        if isinstance(value, dict):
            specs.append((f.name, f.type, dataclasses.field(default_factory=lambda v=value: _copy(v))))
        else:
            specs.append((f.name, f.type, dataclasses.field(default=_frozen(value))))
    return dataclasses.make_dataclass(f"{schema.__name__}Fields", specs)


def default_of(schema: type, name: str) -> typing.Any:
    """The default of one field of a schema (a fresh copy of a list or dict)."""
    (f,) = [f for f in dataclasses.fields(schema) if f.name == name]
    return f.default if f.default is not dataclasses.MISSING else f.default_factory()


def _frozen(value):
    return tuple(_frozen(v) for v in value) if isinstance(value, list) else value


def _copy(value):
    if isinstance(value, list):
        return [_copy(v) for v in value]
    if isinstance(value, dict):
        return {k: _copy(v) for k, v in value.items()}
    return value


def spec_of(field: dataclasses.Field) -> Spec:
    return field.metadata.get("spec", Spec())


def defaults(schema: type, skip: typing.Iterable[str] = ("name",)) -> dict:
    """The schema's defaults as plain values (nested schemas as dicts), without the keys in ``skip``."""
    out = {}
    for field in dataclasses.fields(schema):
        if field.name in skip:
            continue
        if field.default is not dataclasses.MISSING:
            value = field.default
        elif field.default_factory is not dataclasses.MISSING:
            value = field.default_factory()
        else:
            continue
        if dataclasses.is_dataclass(value):
            value = defaults(type(value), skip=())
        out[field.name] = value
    return out


def schema_name(schema: type) -> str:
    """``PlaneTaskConf`` → ``plane_schema``, ``SlidingModeConf`` → ``sliding_mode_schema``."""
    base = re.sub(r"(Task)?Conf$", "", schema.__name__)
    return re.sub(r"(?<!^)(?=[A-Z])", "_", base).lower() + "_schema"


def shape_of(hint) -> typing.Any:
    """What a type hint holds, for :func:`check`: ``"num"``, ``("list", inner)``, ``("dict", inner)``,
    a schema dataclass, or ``"any"`` (strings, booleans, untyped lists: no numeric check)."""
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(hint) if a is not type(None)]
        return shape_of(args[0]) if len(args) == 1 else "any"
    if origin is list:
        args = typing.get_args(hint)
        return ("list", shape_of(args[0]) if args else "any")
    if origin is dict:
        args = typing.get_args(hint)
        return ("dict", shape_of(args[1]) if args else "any")
    if hint in (float, int):
        return "num"
    if dataclasses.is_dataclass(hint):
        return hint
    return "any"


@functools.cache
def fields_of(schema: type) -> tuple[tuple[str, Spec, typing.Any], ...]:
    """(name, spec, shape) of every field of ``schema`` (cached: validation of big sweeps calls it often)."""
    hints = typing.get_type_hints(schema)
    return tuple((f.name, spec_of(f), shape_of(hints[f.name])) for f in dataclasses.fields(schema))


def format_value(value) -> str:
    """Numbers as typed on a command line (``-1``, ``0.05``, ``nan``), lists as ``[a, b]``."""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        if math.isfinite(value) and value.is_integer() and abs(value) < 1e15:
            return str(int(value))
        return repr(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(format_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {format_value(v)}" for k, v in value.items()) + "}"
    return str(value)


def is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _numbers(value, shape):
    """The numbers of ``value`` laid out as ``shape``; raises TypeError when the layout differs."""
    if shape == "num":
        if not is_number(value):
            raise TypeError
        yield value
    elif isinstance(shape, tuple):
        kind, inner = shape
        if kind == "list" and isinstance(value, (list, tuple)):
            items = value
        elif kind == "dict" and isinstance(value, dict):
            items = value.values()
        else:
            raise TypeError
        for item in items:
            if item is not None:
                yield from _numbers(item, inner)


def check(key: str, value, spec: Spec, *, shape="any", lengths: dict | None = None) -> str | None:
    """The one-line complaint about ``key=value`` (None when allowed).

    shape : what the key holds (:func:`shape_of`): every number in it must be finite and in ``spec.range``.
    lengths : ``{"joints": n, "task_dim": m}`` of the robot, for ``spec.length``.
    """
    if value is None:
        return None
    if spec.choices is not None:
        return None if value in spec.choices else \
            f"{key}={format_value(value)}: must be one of {', '.join(spec.choices)}"
    unit = f" ({spec.unit})" if spec.unit else ""
    if spec.length is not None and isinstance(value, (list, tuple)):
        allowed = spec.length if isinstance(spec.length, tuple) else (spec.length,)
        sizes = sorted({(lengths or {}).get(n) if isinstance(n, str) else n for n in allowed} - {None})
        if sizes and len(value) not in sizes:
            return f"{key}={format_value(value)}: needs {' or '.join(map(str, sizes))} values{unit}"
    if shape == "any" or isinstance(shape, type):
        return None
    rng = spec.range
    if shape == "num" and type(value) in (float, int):  # the common case, without the generic walk
        if math.isfinite(value) and (rng is None or value in rng):
            return None
        leaves = [value]
    else:
        try:
            leaves = list(_numbers(value, shape))
        except TypeError:
            what = {"num": "a number", ("list", "num"): "a list of numbers"}.get(shape, "numbers laid out as "
                                                                                  "the default")
            return f"{key}={format_value(value)}: must be {what}{unit}"
    for leaf in leaves:
        finite = math.isfinite(leaf)
        if not finite or (rng is not None and leaf not in rng):
            rule = "finite" if rng is None else (str(rng) if finite else f"finite and {rng}")
            many = "every value " if shape != "num" else ""
            return f"{key}={format_value(value)}: {many}must be {rule}{unit}"
    if spec.order and isinstance(value, (list, tuple)):
        rows = value if value and isinstance(value[0], (list, tuple)) else [value]
        strict = spec.order == "<"
        for row in rows:
            if any(not (a < b if strict else a <= b) for a, b in zip(row, row[1:], strict=False)):
                what = "each list" if rows is value else "the values"
                return (f"{key}={format_value(value)}: {what} must {'increase' if strict else 'not decrease'}"
                        f"{unit}")
    return None


__all__ = ["MISSING", "Range", "Spec", "check", "defaults", "fields_of", "format_value", "param", "schema_name",
           "shape_of", "spec_of"]
