"""A named robot's shipped gaits, its walk's initial stance and its gaits' joint torques.

Ties the planner to the robot layer for the actuator sizing (``rh2-sim model --check``) and
the generated model's ``stand`` keyframe: the stance is the walk's own (the first sample of
the plan of the robot's default gait, :func:`~rh2_sim.planning.initial_stance.
initial_configuration`), the torques are the inverse dynamics of each shipped gait's plan.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin

from rh2_sim.errors import ConfigError, did_you_mean
from rh2_sim.planning.initial_stance import initial_configuration
from rh2_sim.planning.planner import plan_gait
from rh2_sim.planning.robot import HumanoidModel
from rh2_sim.planning.scenario import Scenario
from rh2_sim.planning.scenario_loader import GAITS_DIR, load_scenario

__all__ = ["shipped_gaits", "walk_scenario", "walk_stance", "planned_gait_torques"]


def shipped_gaits(robot: str, names: Sequence[str] | None = None) -> tuple[Path, ...]:
    """The shipped ``gaits/*.toml`` files that name ``robot`` (``[robot] name``), by name;
    ``names``: only those (each must be one of them; :class:`ConfigError` otherwise)."""
    from rh2_sim.robot.registry import robot_entry

    robot_entry(robot)  # validates the name
    own = tuple(p for p in sorted(GAITS_DIR.glob("*.toml"))
                if load_scenario(p).robot.name == robot)
    if names is None:
        return own
    stems = [p.stem for p in own]
    for name in names:
        if name not in stems:
            raise ConfigError(f"--gaits: {name!r} is not a shipped gait of {robot}"
                              f"{did_you_mean(name, stems)}; choose from: {', '.join(stems)}")
    return tuple(p for p in own if p.stem in names)


def walk_scenario(robot: str, urdf_path: Path | None = None) -> Scenario:
    """``robot``'s default walk gait (``gaits/<walk_gait>.toml``); ``urdf_path`` replaces its
    URDF (the generator plans on the URDF it is about to write)."""
    from rh2_sim.robot.registry import robot_entry

    scenario = load_scenario(GAITS_DIR / f"{robot_entry(robot).walk_gait}.toml")
    if urdf_path is not None:
        scenario = dataclasses.replace(
            scenario, robot=dataclasses.replace(scenario.robot, urdf_path=Path(urdf_path)))
    return scenario


def walk_stance(robot: str, urdf_path: Path | None = None):
    """The :class:`~rh2_sim.robot.stance.Pose` ``robot``'s walk starts, settles and
    pre-rolls in: the first sample of its default gait's plan (trunk position [m],
    orientation, joints in the robot's order [rad]); ``urdf_path`` as in
    :func:`walk_scenario`."""
    from rh2_sim.robot.registry import robot_entry
    from rh2_sim.robot.stance import Pose

    scenario = walk_scenario(robot, urdf_path)
    humanoid = HumanoidModel(scenario.robot)
    q = initial_configuration(scenario, humanoid)
    joints = q[humanoid.q_index]
    by_name = dict(zip(scenario.robot.joint_names, joints, strict=True))
    x, y, z, qx, qy, qz, qw = q[:7]
    names = robot_entry(robot).joint_names
    return Pose(np.array([x, y, z]), np.array([qw, qx, qy, qz]),
                np.array([by_name[n] for n in names]), names)


def planned_gait_torques(path: Path):
    """:class:`~rh2_sim.robot.sizing.GaitTorques` of the gait file ``path``: its plan
    (:func:`~rh2_sim.planning.plan_gait`) by inverse dynamics on its URDF, contacts from the
    plan's gait. Kept per process for the same scenario and URDF bytes (a walk's plan takes
    seconds; the result is immutable)."""
    scenario = load_scenario(path)
    urdf = Path(scenario.robot.urdf_path)
    return _gait_torques(Path(path).resolve(), Path(path).read_bytes(), urdf.read_bytes())


@functools.lru_cache(maxsize=32)
def _gait_torques(path: Path, scenario_bytes: bytes, urdf_bytes: bytes):
    from rh2_sim.robot.sizing import gait_torques

    del scenario_bytes, urdf_bytes  # the cache key: the files as they are now
    scenario = load_scenario(path)
    plan = plan_gait(scenario)
    model = pin.buildModelFromUrdf(str(scenario.robot.urdf_path), pin.JointModelFreeFlyer())
    return gait_torques(scenario.name, plan, model,
                        (scenario.robot.left_sole_frame, scenario.robot.right_sole_frame))
