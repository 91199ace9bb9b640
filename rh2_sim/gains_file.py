"""Strict reading of controller-gains TOML files, shared by every gains file of the package.

Two formats use it: the single-joint tuned gains (``rh2_sim/data/gains/<name>.toml``, read
by :func:`rh2_sim.studies.gains.load_gains`) and the per-joint leg gains of the walk
(``models/<robot>/gains.toml``, :func:`rh2_sim.walk.gains.load_leg_gains`). Both hold one
table per controller name; everything a reader does not know is refused with one line
(:class:`~rh2_sim.errors.ConfigError`) naming the file, the key and what is allowed, so a
misspelt table (``[ipdi]``) can never silently leave a controller on its package defaults.
The files themselves are read by :func:`rh2_sim.config.load_toml` (UTF-8, TOML and the
``schema`` rule).
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Mapping
from dataclasses import fields
from typing import Any

from rh2_sim.config import check_keys
from rh2_sim.control import CONTROLLER_NAMES, GAINS_CLASSES
from rh2_sim.errors import ConfigError, did_you_mean

__all__ = ["check_gains_table", "controller_tables"]


def controller_tables(raw: Mapping[str, Any], where: str, *,
                      other_tables: Collection[str] = (),
                      scalars: Mapping[str, Callable[[Any], None]] | None = None,
                      ) -> dict[str, dict[str, Any]]:
    """Controller name → its table, from the top level ``raw`` of a gains file ``where``.

    Every top-level key must be a controller name holding a table, one of
    ``other_tables`` (a table, returned untouched in ``raw``) or one of ``scalars`` (its
    validator is called with the value). Refuses an unknown name (with a did-you-mean), a
    controller that is not a table and a file without any controller table (an empty file
    would otherwise leave every controller on its package defaults).
    """
    scalars = scalars or {}
    out: dict[str, dict[str, Any]] = {}
    known = (*CONTROLLER_NAMES, *other_tables, *scalars)
    for key, value in raw.items():
        if key in scalars:
            scalars[key](value)
            continue
        if key not in CONTROLLER_NAMES and key not in other_tables:
            raise ConfigError(f"{where}: unknown controller table [{key}]"
                              f"{did_you_mean(key, known)}; allowed: "
                              f"{', '.join(CONTROLLER_NAMES)}"
                              + "".join(f", {k}" for k in (*other_tables, *scalars)))
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: {key} = {value!r} is invalid; allowed: a table "
                              f"[{key}]")
        if key in CONTROLLER_NAMES:
            out[key] = value
    if not out:
        raise ConfigError(f"{where}: no controller table; allowed: "
                          + ", ".join(f"[{n}]" for n in CONTROLLER_NAMES))
    return out


def check_gains_table(controller: str, table: Any, file: str, name: str) -> dict[str, Any]:
    """``table`` (the table ``name`` of the gains file ``file``, e.g. ``"ipid.default"``) as
    a gains dict of ``controller``: a table whose keys are fields of the controller's gains
    dataclass (:func:`rh2_sim.config.check_keys`), with values that dataclass accepts
    (checked here, so the message names the field before any simulation)."""
    if not isinstance(table, Mapping):
        raise ConfigError(f"{file}: {name} = {table!r} is invalid; allowed: a table of "
                          f"{controller}'s gains")
    check_keys(table, [f.name for f in fields(GAINS_CLASSES[controller])], name, file=file)
    try:
        GAINS_CLASSES[controller](**table)
    except TypeError as exc:
        raise ConfigError(f"{file}: {name}: bad gains for {controller!r}: {exc}") from exc
    except ConfigError as exc:  # the dataclass names the field: add where it is
        raise ConfigError(f"{file}: {name}: {exc}") from exc
    return dict(table)
