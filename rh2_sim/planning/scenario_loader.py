"""Load a :class:`~rh2_sim.planning.scenario.Scenario` from TOML, and write one back."""

from __future__ import annotations

import dataclasses
import json
import tomllib
from pathlib import Path
from typing import Any

from rh2_sim.errors import ConfigError, did_you_mean
from rh2_sim.planning.scenario import (
    ClosedLoopSpec,
    ComSpec,
    FaultsSpec,
    RobotSpec,
    Scenario,
    StepSpec,
    TimingSpec,
)
from rh2_sim.planning.urdf_check import validate_robot_urdf
from rh2_sim.resources import GAITS_DIR, resolve_path
from rh2_sim.user_inputs import check_path_text, read_utf8_text

__all__ = ["load_scenario", "scenario_from_dict", "scenario_to_toml", "resolve_scenario_path",
           "GAITS_DIR"]


_SECTIONS: dict[str, type] = {
    "step": StepSpec,
    "timing": TimingSpec,
    "com": ComSpec,
    "robot": RobotSpec,
    "closed_loop": ClosedLoopSpec,
    "faults": FaultsSpec,
}
_TOP_LEVEL_VALUES = ("name", "description")


def _check_keys(where: str, given: dict, valid: list[str]) -> None:
    for key in given:
        if key not in valid:
            raise ConfigError(
                f"unknown key {key!r} in {where}; valid keys: {', '.join(valid)}"
                + did_you_mean(key, valid)
            )


def _build(section: str, cls: type, values: object, base_dir: Path | None) -> object:
    if not isinstance(values, dict):
        raise ConfigError(f"[{section}] must be a table, got {values!r}")
    valid = [f.name for f in dataclasses.fields(cls)]
    _check_keys(f"[{section}]", values, valid)
    values = dict(values)
    if section == "robot" and "urdf_path" in values:
        check_path_text("robot.urdf_path", values["urdf_path"])
        values["urdf_path"] = resolve_path(str(values["urdf_path"]), base_dir,
                                           "robot.urdf_path")
    return cls(**values)


def scenario_from_dict(data: dict, base_dir: Path | None = None) -> Scenario:
    """Build a scenario from nested dicts. ``robot.urdf_path``: ``package:<path>`` is a
    shipped file (:mod:`rh2_sim.resources`), a relative path is taken from ``base_dir`` (the
    scenario file's directory; ``None``: the working directory)."""
    valid = list(_TOP_LEVEL_VALUES) + list(_SECTIONS)
    _check_keys("the scenario's top level", data, valid)
    kwargs: dict[str, Any] = {}
    for key in _TOP_LEVEL_VALUES:
        if key in data:
            if not isinstance(data[key], str):
                raise ConfigError(f"{key} must be a string, got {data[key]!r}")
            kwargs[key] = data[key]
    for section, cls in _SECTIONS.items():
        if section in data:
            kwargs[section] = _build(section, cls, data[section], base_dir)
    return Scenario(**kwargs)


def resolve_scenario_path(path: str | Path) -> Path:
    """``path`` if it is a file, else the shipped ``gaits/<path>.toml`` (a bare name such as
    ``high_step_left``, or the default ``gaits/acyclic_step.toml`` run from another
    directory); raise :class:`ConfigError` naming the shipped scenarios otherwise."""
    path = Path(path)
    if path.is_file():
        return path
    shipped = sorted(p.stem for p in GAITS_DIR.glob("*.toml"))
    stem = path.name.removesuffix(".toml")
    if stem in shipped and (path.parent in (Path("."), Path("gaits"))):
        return GAITS_DIR / f"{stem}.toml"
    raise ConfigError(f"no scenario file {str(path)!r}; give a TOML file or one of the "
                      f"shipped scenarios: {', '.join(shipped)}" + did_you_mean(stem, shipped))


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario TOML file.

    Raises :class:`~rh2_sim.errors.ConfigError` for a missing, non-UTF-8 or malformed file,
    unknown keys (naming the valid ones) and a ``robot.urdf_path`` that is not a URDF with
    the scenario's joints and frames (:mod:`rh2_sim.planning.urdf_check`),
    :class:`~rh2_sim.errors.ParameterError` for bad values.
    """
    path = Path(path)
    text = read_utf8_text(path, "scenario file")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"scenario file {str(path)!r} is not valid TOML: {exc}") from exc
    data.setdefault("name", path.stem)
    scenario = scenario_from_dict(data, base_dir=path.parent.resolve())
    validate_robot_urdf(scenario.robot)  # before any planning
    return scenario


def _toml_value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    # JSON string escapes are TOML basic-string escapes; TOML also forbids a raw DEL
    return json.dumps(str(value), ensure_ascii=False).replace("\x7f", "\\u007f")


def scenario_to_toml(scenario: Scenario) -> str:
    """The fully resolved scenario as TOML text (loads back to an equal scenario)."""
    data = scenario.to_dict()
    lines = [f"{key} = {_toml_value(data[key])}" for key in _TOP_LEVEL_VALUES]
    for section in _SECTIONS:
        lines += ["", f"[{section}]"]
        lines += [f"{k} = {_toml_value(v)}" for k, v in data[section].items()]
    return "\n".join(lines) + "\n"
