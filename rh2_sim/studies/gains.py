"""Tuned gains and the identified model as versioned TOML data files.

``rh2_sim/data/gains/<name>.toml`` holds one table per controller (fields of its gains
dataclass); ``rh2_sim/data/identified/nominal_second_order.toml`` the PID+FF model. The
benchmark reads both by default; ``rh2-sim tune`` writes its results into a run directory
and changes these files only with ``--install`` (then merging the tuned controllers' tables
into the existing file: :func:`merge_gains_text`).
"""

from __future__ import annotations

import json
import tomllib
from collections.abc import Mapping
from dataclasses import asdict
from importlib import resources
from pathlib import Path
from typing import Any

from rh2_sim.control import JointController, SecondOrderModel, make_controller
from rh2_sim.errors import ConfigError
from rh2_sim.gains_file import check_gains_table, controller_tables, read_toml_file

__all__ = [
    "DATA_DIR",
    "MODEL_FILE",
    "build_controllers",
    "gains_path",
    "load_gains",
    "load_identified_model",
    "merge_gains_text",
    "toml_text",
]

DATA_DIR = Path(str(resources.files("rh2_sim.data")))
"""The package's data directory (scenarios, gains, identified model)."""
MODEL_FILE = DATA_DIR / "identified" / "nominal_second_order.toml"
"""Second-order model of the nominal joint identified by ``rh2-sim tune``."""


def gains_path(name_or_path: str | Path) -> Path:
    """``rh2_sim/data/gains/<name>.toml`` for a bare name, else (a name ending in ``.toml``
    or holding a ``/``) the path itself."""
    text = str(name_or_path)
    if text.endswith(".toml") or "/" in text or isinstance(name_or_path, Path):
        return Path(text)
    return DATA_DIR / "gains" / f"{text}.toml"


def _read(path: Path, what: str = "data file") -> dict:
    try:
        return read_toml_file(path, what)
    except ConfigError as exc:
        if path.exists():
            raise
        raise ConfigError(f"{exc} (run `rh2-sim tune`)") from exc


def load_gains(name_or_path: str | Path) -> dict[str, dict[str, Any]]:
    """Controller name → gains dict from a gains file ("" → {} : controller defaults).

    The ``[meta]`` table (how the file was made) is skipped; every other table must be a
    controller name and its keys fields of that controller's gains dataclass. A binary or
    empty file, a misspelt table or a non-table value is refused
    (:mod:`rh2_sim.gains_file`).
    """
    if str(name_or_path) == "":
        return {}
    path = gains_path(name_or_path)
    where = f"gains file {str(path)!r}"
    tables = controller_tables(_read(path, "gains file"), where, other_tables=("meta",))
    return {name: check_gains_table(name, table, f"{where}: [{name}]")
            for name, table in tables.items()}


def load_identified_model(path: str | Path = MODEL_FILE) -> SecondOrderModel:
    """The identified :class:`SecondOrderModel` (its ``[model]`` table)."""
    raw = _read(Path(path))
    try:
        return SecondOrderModel(**raw["model"])
    except (KeyError, TypeError) as exc:
        raise ConfigError(f"{str(path)!r}: needs a [model] table with the fields of "
                          f"SecondOrderModel ({exc})") from exc


def build_controllers(names, gains: Mapping[str, Mapping] | None = None,
                      model: SecondOrderModel | None = None) -> list[JointController]:
    """Controllers ``names`` with ``gains[name]`` (defaults where absent); those that take
    the identified joint model (PID+FF) get ``model``."""
    gains = gains or {}
    return [make_controller(n, gains.get(n), model=model) for n in names]


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, float) and v == float("inf"):
        return "inf"
    return repr(v)


def toml_text(tables: Mapping[str, Any], header: str = "") -> str:
    """Flat tables of scalars (dicts or dataclasses) as TOML, ``header`` as leading comment
    lines."""
    lines = [f"# {h}" if h else "#" for h in header.splitlines()]
    for name, table in tables.items():
        table = asdict(table) if hasattr(table, "__dataclass_fields__") else table
        lines.append(f"\n[{name}]")
        lines += [f"{k} = {_value(v)}" for k, v in table.items()]
    return "\n".join(lines).lstrip("\n") + "\n"


def _header(text: str) -> str:
    """The leading comment lines of a TOML text, without their ``# ``."""
    out = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        out.append(line[1:].removeprefix(" "))
    return "\n".join(out)


def merge_gains_text(base_text: str | None, tuned: dict[str, dict[str, Any]],
                     header: str) -> str:
    """A gains file: ``base_text`` (an existing gains file, or None) with the controller
    tables of ``tuned`` (a gains file's tables: ``[meta]`` then one per controller)
    replaced or added, every other controller's table kept as it was.

    ``[meta]``: the base's keys of the tuned controllers (``<name>_…``) are replaced by the
    new ones; a shared setting of ``tuned`` (scenario, seed, budget, …) that differs from
    the base's is recorded per tuned controller (``<name>_<key>``), so the meta of the
    untouched controllers stays true. ``header`` is added under the base's comment lines.
    """
    if base_text is None:
        return toml_text(tuned, header)
    base = tomllib.loads(base_text)
    names = [n for n in tuned if n != "meta"]
    mine = tuple(f"{n}_" for n in names)
    new_meta = tuned.get("meta", {})
    meta = {k: v for k, v in base.get("meta", {}).items() if not k.startswith(mine)}
    for key, value in new_meta.items():
        if key.startswith(mine):
            meta[key] = value
        elif meta.get(key, value) != value:
            meta.update({f"{n}_{key}": value for n in names})
        else:
            meta.setdefault(key, value)
    tables: dict[str, dict[str, Any]] = {"meta": meta}
    tables.update({k: tuned.get(k, v) for k, v in base.items() if k != "meta"})
    tables.update({n: tuned[n] for n in names})
    return toml_text(tables, "\n".join(h for h in (_header(base_text), header) if h))
