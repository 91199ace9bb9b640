"""Is a scenario's URDF one the planner can use? Checked before any planning.

The planner hands the file to placo and Pinocchio, whose errors on a wrong file (a text,
binary, HTML or TOML file, a robot without legs) are tracebacks. This reads it first: a
UTF-8 XML file whose root element is ``<robot>``, with the movable joints the scenario
plans and the frames it (and placo's ``HumanoidRobot``: ``left_foot``, ``right_foot``)
needs. Frames are link and joint names, as Pinocchio makes them.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping
from pathlib import Path

from rh2_sim.errors import ConfigError, ParameterError, did_you_mean
from rh2_sim.user_inputs import decode_utf8

__all__ = ["URDF_RULE", "PLACO_FRAMES", "validate_urdf_file", "validate_robot_urdf"]

URDF_RULE = "a URDF file (UTF-8 XML whose root element is <robot>)"
"""What a ``urdf_path`` may point at."""

PLACO_FRAMES = ("left_foot", "right_foot")
"""Frames placo's ``HumanoidRobot`` requires in every robot."""

_MOVABLE = ("revolute", "continuous", "prismatic")


def _listed(names: list[str], limit: int = 6) -> str:
    shown = ", ".join(names[:limit])
    return shown + (f", ... ({len(names)} in all)" if len(names) > limit else "")


def validate_urdf_file(path: str | Path, field: str = "robot.urdf_path",
                       joints: Iterable[str] = (), frames: Mapping[str, str] | None = None,
                       ) -> None:
    """Raise :class:`ConfigError` naming ``field`` unless ``path`` is a URDF file
    (:data:`URDF_RULE`) with the movable joints ``joints`` and the frames ``frames`` (the
    field that names each frame -> the frame's name)."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{field}: no URDF file at {str(path)!r}")
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ConfigError(f"{field}: cannot read {str(path)!r}: {exc.strerror}") from exc

    def bad(problem: str) -> ParameterError:
        return ParameterError(field, str(path), f"{URDF_RULE}; {problem}")

    if not data.strip():
        raise bad("this file is empty")
    decode_utf8(data, f"{field} = {str(path)!r}", URDF_RULE)
    try:
        root = ET.fromstring(data)
    except ET.ParseError as exc:
        raise bad(f"this file is not XML ({exc})") from exc
    if root.tag != "robot":
        raise bad(f"its root element is <{root.tag}>")
    types = {j.get("name", ""): j.get("type", "") for j in root.findall("joint")}
    movable = [name for name, kind in types.items() if kind in _MOVABLE]
    names = {e.get("name", "") for e in root.findall("link")} | set(types)
    missing = [j for j in joints if j not in movable]
    if missing:
        first = missing[0]
        hint = (f" ({first!r} is a {types[first] or 'typeless'} joint)" if first in types
                else did_you_mean(first, movable) if len(missing) == 1 else "")
        raise bad(f"it lacks movable joints of robot.joint_names: {_listed(missing)}{hint}; "
                  f"its movable joints: {_listed(movable) or 'none'}")
    for frame_field, frame in (frames or {}).items():
        if frame not in names:
            raise ConfigError(f"{frame_field}: no frame {frame!r} (link or joint) in the URDF "
                              f"{str(path)!r}" + did_you_mean(frame, sorted(names)))


def validate_robot_urdf(robot) -> None:
    """:func:`validate_urdf_file` for a :class:`~rh2_sim.planning.scenario.RobotSpec`: its
    joints, its trunk and sole frames and placo's :data:`PLACO_FRAMES`."""
    frames = {"robot.trunk_frame": robot.trunk_frame,
              "robot.left_sole_frame": robot.left_sole_frame,
              "robot.right_sole_frame": robot.right_sole_frame,
              **{f"robot.urdf_path (placo's HumanoidRobot needs {f!r})": f
                 for f in PLACO_FRAMES}}
    validate_urdf_file(robot.urdf_path, "robot.urdf_path", robot.joint_names, frames)
