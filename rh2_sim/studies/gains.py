"""Tuned gains and the identified model as versioned TOML data files.

``rh2_sim/data/gains/<name>.toml`` holds one table per controller (fields of its gains
dataclass); ``rh2_sim/data/identified/nominal_second_order.toml`` the PID+FF model. The
benchmark reads both by default; ``rh2-sim tune`` writes its results into a run directory
and changes these files only with ``--install`` (then merging the tuned controllers' tables
into the existing file: :func:`merge_gains_text`).
"""

from __future__ import annotations

from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from rh2_sim.config import dump_toml, from_dict, load_toml, loads_toml, to_dict
from rh2_sim.control import JointController, SecondOrderModel, make_controller
from rh2_sim.errors import ConfigError
from rh2_sim.gains_file import check_gains_table, controller_tables

__all__ = [
    "DATA_DIR",
    "MODEL_FILE",
    "build_controllers",
    "gains_path",
    "load_gains",
    "load_identified_model",
    "merge_gains_text",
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
        return load_toml(path, what, binary_message=True)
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
    return {name: check_gains_table(name, table, where, name)
            for name, table in tables.items()}


def load_identified_model(path: str | Path = MODEL_FILE) -> SecondOrderModel:
    """The identified :class:`SecondOrderModel` (its ``[model]`` table, read strictly:
    :func:`rh2_sim.config.from_dict`)."""
    raw = _read(Path(path))
    if not isinstance(raw.get("model"), dict):
        raise ConfigError(f"{str(path)!r}: needs a [model] table with the fields of "
                          "SecondOrderModel")
    return from_dict(SecondOrderModel, raw["model"], "model")


def build_controllers(names, gains: Mapping[str, Mapping] | None = None,
                      model: SecondOrderModel | None = None) -> list[JointController]:
    """Controllers ``names`` with ``gains[name]`` (defaults where absent); those that take
    the identified joint model (PID+FF) get ``model``."""
    gains = gains or {}
    return [make_controller(n, gains.get(n), model=model) for n in names]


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
    Written by :func:`rh2_sim.config.dump_toml` (``schema = 1``).
    """
    if base_text is None:
        return dump_toml(to_dict(tuned), header)
    base = loads_toml(base_text, "gains file")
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
    return dump_toml(to_dict(tables), "\n".join(h for h in (_header(base_text), header) if h))
