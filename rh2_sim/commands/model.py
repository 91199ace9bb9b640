"""``rh2-sim model --check``: mass, CoM height, joint limits and actuator sizing of a robot
(``--robot rh2`` by default, or ``talos``)."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import pinocchio as pin

from rh2_sim.errors import ConfigError

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from rh2_sim.robot.robots import ROBOT_NAMES

    parser.add_argument("--check", action="store_true",
                        help="print the robot's mass, CoM, joints and actuator margins; "
                             "exit 1 if a margin is negative or a model file is stale")
    parser.add_argument("--robot", choices=ROBOT_NAMES, default="rh2",
                        help="which robot (default: rh2)")
    parser.add_argument("--actuators", type=Path, default=None,
                        help="actuator data file (default: models/<robot>/actuators.toml)")


_MAX_SHOWN_MARGIN = 9.99
"""Margins above +999 % are printed as ">999%" (a joint the poses barely load)."""


def _fmt_margin(x: float) -> str:
    if math.isinf(x):
        return "   -"
    return " >999%" if x > _MAX_SHOWN_MARGIN else f"{100 * x:+5.0f}%"


def run(args: argparse.Namespace) -> int:
    from rh2_sim.robot import load_actuators, size_actuators
    from rh2_sim.robot.robots import named_robot

    if not args.check:
        raise ConfigError("nothing to do; use: rh2-sim model --check")
    robot = named_robot(getattr(args, "robot", "rh2"))
    path = args.actuators or robot.actuators_path
    if not Path(path).is_file():
        raise ConfigError(f"actuator data file {path} does not exist")
    actuators = load_actuators(path)
    description = robot.description()
    model = robot.pinocchio_model()
    pose = robot.standing_pose()
    com = pin.centerOfMass(model, model.createData(), pose.pinocchio_q())
    print(f"{robot.label}: mass {description.total_mass_kg:.2f} kg, standing CoM height "
          f"{com[2]:.3f} m, trunk at {pose.base_position_m[2]:.3f} m")
    w = max(10, *(len(a.motor_name) + 1 for a in actuators.values()))
    print(f"{'joint':<18}{'lower':>8}{'upper':>8}{'stand':>8}  {'motor':<{w}}{'N':>5}"
          f"{'c':>8}{'speed':>7}{'static':>8}{'cont.':>7}{'peak':>7}{'m_cont':>8}{'m_peak':>8}")
    print(f"{'':<18}{'[rad]':>8}{'[rad]':>8}{'[rad]':>8}  {'':<{w}}{'[-]':>5}{'[Nm/r]':>8}"
          f"{'[r/s]':>7}{'[Nm]':>8}{'[Nm]':>7}{'[Nm]':>7}{'[%]':>8}{'[%]':>8}")
    sizing = size_actuators(actuators, model=model, standing=pose,
                            single_support=robot.single_support_pose)
    for joint, q, s in zip(description.joints, pose.joint_positions_rad, sizing, strict=True):
        a = actuators[joint.name]
        print(f"{joint.name:<18}{joint.lower_rad:8.2f}{joint.upper_rad:8.2f}{q:8.3f}  "
              f"{a.motor_name:<{w}}{a.params.gear.ratio:5.0f}{a.params.stiffness_nm_per_rad:8.0f}"
              f"{a.no_load_speed_rad_s:7.2f}{s.worst_static_nm:8.1f}{s.continuous_nm:7.1f}"
              f"{s.peak_nm:7.1f}{_fmt_margin(s.continuous_margin):>8}"
              f"{_fmt_margin(s.peak_margin):>8}")
    ok = all(s.continuous_margin > 0 and s.peak_margin > 0 for s in sizing)
    from rh2_sim.plant import add_joint_drive
    from rh2_sim.robot.generate import stale_files

    stale = stale_files(add_joint_drive, robot.name)
    for path in stale:
        print(f"{path} is stale or missing: run python scripts/generate_models.py")
    print("sizing: " + ("every joint within its continuous torque" if ok else "FAILS"))
    return 0 if ok and not stale else 1
