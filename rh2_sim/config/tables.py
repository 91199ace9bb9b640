"""Strict building of frozen dataclasses from TOML tables, and back.

A dataclass is a TOML table: its fields are the keys, a field that is itself a dataclass is
a sub-table, a ``tuple`` field is an array. :func:`from_dict` refuses what the dataclass
does not have (naming the valid keys, with a did-you-mean), a key that moved (saying where
to), a required key that is missing and a value of the wrong type (a
:class:`~rh2_sim.errors.ParameterError` naming ``section.key``); the values themselves are
checked by the dataclass (its ``__post_init__``).
"""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Collection, Mapping
from pathlib import Path, PurePath
from typing import Any

from rh2_sim.errors import ConfigError, ParameterError, did_you_mean

__all__ = ["check_keys", "check_value", "from_dict", "table_of", "to_dict"]


def _label(where: str) -> str:
    return f"[{where}]" if where else "the top level"


def _path(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


def check_keys(data: Mapping[str, Any], valid: Collection[str], where: str,
               moved: Mapping[str, str] | None = None, *, file: str = "") -> None:
    """Refuse a key of the table ``where`` (``"step"``; ``""``: the top level) that is not
    in ``valid``: one line naming it, the valid keys and the closest one (after ``file``,
    e.g. ``"gains file 'a.toml'"``, if given); a key of ``moved`` (full dotted path → its
    new place) says where it went instead."""
    moved = moved or {}
    prefix = f"{file}: " if file else ""
    for key in data:
        if key in valid:
            continue
        full = _path(where, key)
        if full in moved:
            raise ConfigError(f"{prefix}{full} moved to {moved[full]}; write it there")
        raise ConfigError(f"{prefix}unknown key {key!r} in {_label(where)}; valid keys: "
                          f"{', '.join(valid)}{did_you_mean(key, valid)}")


def table_of(data: Mapping[str, Any], key: str, where: str = "") -> dict[str, Any]:
    """``data[key]`` (empty if absent), refused in one line unless it is a table."""
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise ConfigError(f"[{_path(where, key)}] must be a table, got {value!r}")
    return value


_WORDS = {float: ("a real number", "real numbers"), int: ("an integer", "integers"),
          str: ("a string", "strings"), bool: ("true or false", "booleans"),
          Path: ("a file path (a string)", "file paths (strings)")}


def _describe(hint: Any, plural: bool = False) -> str:
    """What a value of type ``hint`` is, in words (for a message)."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_describe(a, plural) for a in args if a is not type(None))
    if origin is tuple and len(args) == 2 and args[1] is Ellipsis:
        return "lists" if plural else f"a list of {_describe(args[0], True)}"
    if origin is tuple:
        items = ", ".join(_describe(a).removeprefix("a ").removeprefix("an ") for a in args)
        kind = "pair" if len(args) == 2 else f"{len(args)}-item list"
        return f"[{items}] {kind}s" if plural else f"a [{items}] {kind}"
    if origin in (dict, Mapping) or hint in (dict, Mapping):
        return "tables" if plural else "a table"
    if hint in _WORDS:
        return _WORDS[hint][plural]
    return str(hint)


def _fits(hint: Any, value: Any) -> bool:
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        return any(_fits(a, value) for a in args)
    if hint is type(None):
        return value is None
    if origin is tuple:
        if not isinstance(value, list | tuple):
            return False
        if len(args) == 2 and args[1] is Ellipsis:
            return all(_fits(args[0], v) for v in value)
        return len(value) == len(args) and all(
            _fits(a, v) for a, v in zip(args, value, strict=True))
    if origin in (dict, Mapping) or hint in (dict, Mapping):
        return isinstance(value, Mapping)
    if hint is Any:
        return True
    if hint is float:
        return isinstance(value, int | float) and not isinstance(value, bool)
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if hint is Path:
        return isinstance(value, str | PurePath)
    return isinstance(value, hint)


def _tuples(value: Any) -> Any:
    """TOML arrays (lists, nested) as tuples, the type of every array field."""
    return tuple(_tuples(v) for v in value) if isinstance(value, list | tuple) else value


def check_value(cls: type, name: str, value: Any, where: str) -> Any:
    """``value`` for the field ``name`` of the dataclass ``cls`` (arrays as tuples), found
    at ``where`` in a file (``"reference.amplitude_rad"``); a
    :class:`~rh2_sim.errors.ParameterError` naming ``where`` if its type is wrong."""
    hint = typing.get_type_hints(cls)[name]
    if not _fits(hint, value):
        raise ParameterError(where, value, _describe(hint))
    return _tuples(value)


def from_dict(cls: type, data: Any, where: str = "", *, moved: Mapping[str, str] | None = None,
              complete: bool = False, **given: Any) -> Any:
    """The frozen dataclass ``cls`` from the TOML table ``data`` found at ``where``.

    Keys are the fields of ``cls`` except those in ``given`` (passed to ``cls`` as they
    are); a field that is a dataclass is read from a sub-table, recursively; arrays become
    tuples. ``moved`` (dotted path → new place) refuses old keys with where they went;
    ``complete``: every key must be given, defaults or not (a data file stating each value).
    Raises :class:`~rh2_sim.errors.ConfigError` for an unknown or missing key and a table
    that is not one, :class:`~rh2_sim.errors.ParameterError` (``section.key``, the value,
    what is allowed) for a value of the wrong type.
    """
    if not isinstance(data, dict):
        raise ConfigError(f"{_label(where)} must be a table, got {data!r}")
    hints = typing.get_type_hints(cls)
    fields = [f for f in dataclasses.fields(cls) if f.init and f.name not in given]
    check_keys(data, [f.name for f in fields], where, moved)
    kwargs = dict(given)
    for f in fields:
        key = _path(where, f.name)
        if f.name not in data:
            if complete or (f.default is dataclasses.MISSING
                            and f.default_factory is dataclasses.MISSING):
                raise ConfigError(f"{_label(where)}: missing key {f.name!r}")
            continue
        if dataclasses.is_dataclass(hints[f.name]):
            kwargs[f.name] = from_dict(hints[f.name], data[f.name], key, moved=moved)
        else:
            kwargs[f.name] = check_value(cls, f.name, data[f.name], key)
    return cls(**kwargs)


def to_dict(obj: Any) -> Any:
    """A dataclass (or value) as TOML-ready nested dicts: tuples as lists, paths as
    strings, ``None`` fields left out (TOML has no null); :func:`from_dict` reads it back."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_dict(getattr(obj, f.name)) for f in dataclasses.fields(obj)
                if getattr(obj, f.name) is not None}
    if isinstance(obj, Mapping):
        return {str(k): to_dict(v) for k, v in obj.items() if v is not None}
    if isinstance(obj, list | tuple):
        return [to_dict(v) for v in obj]
    if isinstance(obj, PurePath):
        return str(obj)
    return obj
