"""``rh2-sim model --check``: mass, CoM height, joint limits and actuator sizing of a robot
(``--robot rh2`` by default, or ``talos``).

The sizing holds the walk's own initial stance (the first sample of the robot's default
gait's plan) and the RMS and peak joint torques of every shipped gait of the robot (inverse
dynamics of its plan) against each actuator's continuous and peak ratings."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import pinocchio as pin

from rh2_sim.errors import ConfigError

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from rh2_sim.robot.registry import ROBOT_NAMES

    parser.add_argument("--check", action="store_true",
                        help="print the robot's mass, CoM, joints and actuator sizing at the "
                             "walk's stance and per shipped gait; warn where a load is above "
                             "a continuous rating; exit 1 if a torque is above a peak rating "
                             "or a model file is stale")
    parser.add_argument("--robot", choices=ROBOT_NAMES, default="rh2",
                        help="which robot (default: rh2)")
    parser.add_argument("--gaits", default="all", metavar="NAMES",
                        help="the shipped gaits to size, comma-separated names of gaits/*.toml "
                             "that name the robot; planning a 10-step walk takes tens of "
                             "seconds (default: all)")
    parser.add_argument("--actuators", type=Path, default=None,
                        help="actuator data file (default: models/<robot>/actuators.toml)")


_MAX_SHOWN_MARGIN = 9.99
"""Margins above +999 % are printed as ">999%" (a joint the loads barely load)."""


def _fmt_margin(x: float) -> str:
    if math.isinf(x):
        return "   -"
    return " >999%" if x > _MAX_SHOWN_MARGIN else f"{100 * x:+5.0f}%"


def _print_joint_table(robot, description, actuators, stance, sizing) -> None:
    w = max(10, *(len(a.motor_name) + 1 for a in actuators.values()))
    print(f"{'joint':<18}{'lower':>8}{'upper':>8}{'stance':>8}  {'motor':<{w + 1}}{'N':>5}"
          f"{'c':>8}{'speed':>7}{'stance':>8}{'cont.':>7}{'peak':>7}{'m_cont':>8}{'m_peak':>8}")
    print(f"{'':<18}{'[rad]':>8}{'[rad]':>8}{'[rad]':>8}  {'':<{w}}{'[-]':>5}{'[Nm/r]':>8}"
          f"{'[r/s]':>7}{'[Nm]':>8}{'[Nm]':>7}{'[Nm]':>7}{'[%]':>8}{'[%]':>8}")
    for joint, q, s in zip(description.joints, stance.joint_positions_rad, sizing, strict=True):
        a = actuators[joint.name]
        print(f"{joint.name:<18}{joint.lower_rad:8.2f}{joint.upper_rad:8.2f}{q:8.3f}  "
              f"{a.motor_name:<{w}}{a.params.gear.ratio:5.0f}{a.params.stiffness_nm_per_rad:8.0f}"
              f"{a.no_load_speed_rad_s:7.2f}{s.stance_nm:8.1f}{s.continuous_nm:7.1f}"
              f"{s.peak_nm:7.1f}{_fmt_margin(s.continuous_margin):>8}"
              f"{_fmt_margin(s.peak_margin):>8}")


def _print_gait_table(gaits, sizing) -> None:
    labels = [f"{g.gait} ({g.duration_s:.2f} s)" for g in gaits]
    col = max(20, *(len(label) + 2 for label in labels))
    half = col // 2
    print("joint torque per gait, inverse dynamics of the plan (RMS over the whole plan, "
          "peak |τ|):")
    print(f"{'':<18}" + "".join(f"{label:>{col}}" for label in labels)
          + f"{'cont.':>7}{'peak':>7}")
    print(f"{'joint':<18}" + f"{'RMS [Nm]':>{half}}{'peak [Nm]':>{col - half}}" * len(gaits)
          + f"{'[Nm]':>7}{'[Nm]':>7}")
    for s in sizing:
        cells = "".join(f"{rms:{half}.1f}{peak:{col - half}.1f}"
                        for rms, peak in zip(s.gait_rms_nm, s.gait_peak_nm, strict=True))
        print(f"{s.joint:<18}{cells}{s.continuous_nm:7.1f}{s.peak_nm:7.1f}")


def _findings(gaits, sizing) -> tuple[list[str], list[str]]:
    """(warnings: loads above a continuous rating, failures: torques above a peak rating)."""
    warnings, failures = [], []
    for s in sizing:
        if s.continuous_margin < 0:
            warnings.append(f"WARNING {s.joint}: holding the walk's stance takes "
                            f"{s.stance_nm:.1f} N·m, above its continuous {s.continuous_nm:.1f}"
                            f" N·m ({_fmt_margin(s.continuous_margin).strip()}): it cannot "
                            "stand in this crouch indefinitely")
        for k, g in enumerate(gaits):
            rms, peak = s.gait_rms_nm[k], s.gait_peak_nm[k]
            if s.rms_margin(k) < 0:
                warnings.append(f"WARNING {s.joint}: RMS {rms:.1f} N·m over {g.gait} "
                                f"({g.duration_s:.2f} s) is above its continuous "
                                f"{s.continuous_nm:.1f} N·m: reported, not an error (the "
                                "continuous rating is a thermal limit over minutes of load); "
                                "walking on "
                                "at this RMS for longer would exceed it")
            if peak > s.peak_nm:
                failures.append(f"FAILS {s.joint}: peak {peak:.1f} N·m in {g.gait} is above "
                                f"its peak rating {s.peak_nm:.1f} N·m")
        if s.stance_nm > s.peak_nm:
            failures.append(f"FAILS {s.joint}: the walk's stance takes {s.stance_nm:.1f} N·m, "
                            f"above its peak rating {s.peak_nm:.1f} N·m")
    return warnings, failures


def run(args: argparse.Namespace) -> int:
    from rh2_sim.planning.robot_gaits import planned_gait_torques, shipped_gaits, walk_stance
    from rh2_sim.robot import load_actuators, size_actuators
    from rh2_sim.robot.registry import robot_entry

    if not args.check:
        raise ConfigError("nothing to do; use: rh2-sim model --check")
    robot = robot_entry(getattr(args, "robot", "rh2"))
    path = args.actuators or robot.actuators_path
    if not Path(path).is_file():
        raise ConfigError(f"actuator data file {path} does not exist")
    actuators = load_actuators(path)
    description = robot.description()
    model = robot.pinocchio_model()
    stance = walk_stance(robot.name)
    com = pin.centerOfMass(model, model.createData(), stance.pinocchio_q())
    knee = np.degrees(stance.joint_positions_rad[list(description.joint_names).index(
        "left_knee")])
    print(f"{robot.label}: mass {description.total_mass_kg:.2f} kg; walk stance "
          f"({robot.walk_gait}, knees {knee:.1f}°): CoM height {com[2]:.3f} m, trunk at "
          f"{stance.base_position_m[2]:.3f} m")
    names = None if args.gaits == "all" else [n.strip() for n in args.gaits.split(",")]
    gaits = tuple(planned_gait_torques(p) for p in shipped_gaits(robot.name, names))
    sizing = size_actuators(actuators, stance, model=model, gaits=gaits)
    _print_joint_table(robot, description, actuators, stance, sizing)
    if gaits:
        _print_gait_table(gaits, sizing)
    warnings, failures = _findings(gaits, sizing)
    for line in warnings + failures:
        print(line)
    from rh2_sim.plant import add_joint_drive
    from rh2_sim.robot.generate import stale_files

    stale = stale_files(add_joint_drive, robot.name)
    for path in stale:
        print(f"{path} is stale or missing: run python scripts/generate_models.py")
    if failures:
        print("sizing: FAILS (a torque above a peak rating)")
    elif warnings:
        over = sorted({line.split()[1].rstrip(":") for line in warnings})
        print("sizing: every joint within its peak torque; above its continuous torque: "
              + ", ".join(over))
    else:
        print("sizing: every joint within its continuous torque")
    return 0 if not failures and not stale else 1
