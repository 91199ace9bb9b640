"""Load a :class:`~rh2_sim.planning.scenario.Scenario` from TOML, and write one back.

Reading and writing go through the configuration layer (:mod:`rh2_sim.config`): unknown
keys and tables are refused with the valid keys and a did-you-mean, values of the wrong
type name ``section.key``, an optional ``schema = 1`` is the format's version. The bus
settings are the ``[bus]`` table (:class:`~rh2_sim.params.BusParams`, as in a joint
scenario); the keys that used to hold them are refused saying where they moved
(:data:`MOVED_KEYS`).
"""

from __future__ import annotations

from pathlib import Path

from rh2_sim.config import check_keys, check_schema, dump_toml, from_dict, load_toml, table_of
from rh2_sim.errors import ConfigError, ParameterError, did_you_mean
from rh2_sim.params import BusFaults, BusParams
from rh2_sim.params.disturbances import Push
from rh2_sim.planning.scenario import FootstepSpec, RobotSpec, Scenario, TimingSpec, WalkSpec
from rh2_sim.planning.urdf_check import validate_robot_urdf
from rh2_sim.resources import GAITS_DIR, resolve_path
from rh2_sim.user_inputs import check_path_text

__all__ = ["load_scenario", "scenario_from_dict", "scenario_to_toml", "resolve_scenario_path",
           "GAITS_DIR", "MOVED_KEYS"]

MOVED_KEYS = {
    "closed_loop.sensor_delay_s": "[bus] sensor_delay_s",
    "closed_loop.actuator_delay_s": "[bus] actuator_delay_s",
    "timing.control_dt_s": "[bus] cycle_s",
    "bus.faults": "the top-level [faults] table (outage joints by name, plan time)",
}
"""Keys of older walk scenarios → where they are now (refused, naming the new place)."""

_TABLES = ("step", "walk", "footsteps", "timing", "com", "robot", "closed_loop", "bus",
           "faults", "plant", "sensors", "disturbances", "stabilizer")
GAIT_SECTIONS = ("step", "walk", "footsteps")
"""A scenario has exactly one of these (none: the default ``[step]``)."""


def _gait_sections(data: dict) -> tuple[WalkSpec | None, tuple[FootstepSpec, ...]]:
    """``[walk]`` and ``[[footsteps]]`` of ``data``, refusing more than one gait section."""
    given = [k for k in GAIT_SECTIONS if k in data]
    if len(given) > 1:
        raise ConfigError(f"the scenario has {' and '.join(f'[{k}]' for k in given)}; give "
                          "exactly one of [step], [walk], [[footsteps]]")
    walk = from_dict(WalkSpec, table_of(data, "walk"), "walk") if "walk" in data else None
    rows = data.get("footsteps", [])
    if not isinstance(rows, list) or ("footsteps" in data and not rows):
        raise ConfigError(f"footsteps must be a non-empty array of tables ([[footsteps]]), "
                          f"got {rows!r}")
    steps = []
    for k, row in enumerate(rows):
        where = f"footsteps[{k}]"
        try:
            steps.append(from_dict(FootstepSpec, row, where))
        except ParameterError as exc:  # name the footstep: footsteps[k].key
            raise ParameterError(exc.field.replace("footsteps.", f"{where}.", 1), exc.value,
                                 exc.allowed) from None
    return walk, tuple(steps)


def scenario_from_dict(data: dict, base_dir: Path | None = None) -> Scenario:
    """Build a scenario from nested dicts (a parsed scenario file). ``robot.urdf_path``:
    ``package:<path>`` is a shipped file (:mod:`rh2_sim.resources`), a relative path is
    taken from ``base_dir`` (the scenario file's directory; ``None``: the working
    directory)."""
    data = check_schema(data, "scenario")
    check_keys(data, ("name", "description", *_TABLES), "", MOVED_KEYS)
    bus = from_dict(BusParams, table_of(data, "bus"), "bus", moved=MOVED_KEYS,
                    faults=BusFaults())
    timing = from_dict(TimingSpec, table_of(data, "timing"), "timing", moved=MOVED_KEYS,
                       control_dt_s=TimingSpec.control_dt_s)  # Scenario sets bus.cycle_s
    robot = dict(table_of(data, "robot"))
    if "urdf_path" in robot:
        check_path_text("robot.urdf_path", robot["urdf_path"])
        robot["urdf_path"] = resolve_path(str(robot["urdf_path"]), base_dir, "robot.urdf_path")
    walk, footsteps = _gait_sections(data)
    rest = {k: v for k, v in data.items()
            if k not in ("bus", "timing", "robot", "walk", "footsteps", "disturbances")}
    return from_dict(Scenario, rest, "", moved=MOVED_KEYS, bus=bus, timing=timing,
                     robot=from_dict(RobotSpec, robot, "robot"), walk=walk,
                     footsteps=footsteps,
                     disturbances=_disturbances(data.get("disturbances", [])))


def _disturbances(tables: object) -> tuple[Push, ...]:
    """The ``[[disturbances]]`` array of tables, each a :class:`Push`."""
    if not isinstance(tables, list) or not all(isinstance(t, dict) for t in tables):
        raise ConfigError("disturbances must be an array of tables ([[disturbances]]), "
                          f"got {tables!r}")
    return tuple(from_dict(Push, t, "disturbances") for t in tables)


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
    unknown or moved keys (naming the valid ones or the new place) and a
    ``robot.urdf_path`` that is not a URDF with the scenario's joints and frames
    (:mod:`rh2_sim.planning.urdf_check`), :class:`~rh2_sim.errors.ParameterError` for bad
    values.
    """
    path = Path(path)
    data = load_toml(path, "scenario file")
    data.setdefault("name", path.stem)
    scenario = scenario_from_dict(data, base_dir=path.parent.resolve())
    validate_robot_urdf(scenario.robot)  # before any planning
    if scenario.kind != "step":
        from rh2_sim.planning.footstep_limits import check_footsteps

        check_footsteps(scenario)  # reach, crossing, hip yaw: before any planning
    return scenario


def scenario_to_toml(scenario: Scenario) -> str:
    """The fully resolved scenario as TOML text (loads back to an equal scenario)."""
    return dump_toml(scenario.to_dict())
