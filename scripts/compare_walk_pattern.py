"""Our CoM QP against placo's ``WalkPatternGenerator`` on the same footsteps.

    PYTHONPATH=$PWD python scripts/compare_walk_pattern.py [gaits/walk_forward.toml ...]

For each gait: the footsteps and phase durations of the scenario (the moving span, from
the first weight shift to the end of the final double support) are given to both
planners, with the same sole size, CoM height, ZMP margin and planning step. Measured on
the control clock (every ``timing.control_dt_s``) over the moving span:

- ZMP margin: the smallest distance of the cart-table ZMP inside the *scenario's* support
  polygon of the sample's phase (negative: outside) [mm], on the control clock (what the
  joints receive) and at the planning knots only (where placo's generator constrains it,
  each knot in the support it ends);
- peak |CoM jerk| (horizontal norm) [m/s³];
- CoM planning time (the QP only, best of ``--repeats`` in this process) [s];
- the largest distance between the two CoM paths [mm].

placo's frames and footsteps. ``HumanoidRobot`` looks its frames up by fixed names —
``left_foot``, ``right_foot`` and ``trunk`` (``HumanoidRobot::init_config``; a URDF
without one fails with "Frame with name left_foot not found in model"); RH-2's and Talos's
URDFs carry them (``urdf_check.py`` asks for them); a URDF without them gets fixed frames
of those names on its sole frames here (:func:`placo_urdf_text`). "Asked for a frame that
doesn't exist" is another error: ``Support::footstep_frame`` finds no footstep of the
flying side in the support after a single support, which happens when the footstep list
given to ``FootstepsPlanner.make_supports`` starts with the stance foot. The list must
start with the initial foothold of the foot that lifts *first*, then the other initial
foothold, then every footstep in order (what ``FootstepsPlanner.plan`` returns). The
generator plans from its ``HumanoidParameters`` (one single-support duration, ratios for
the double supports); each support's ``time_ratio`` is set here so its duration is the
scenario's phase, and its knots are ``timing.planning_dt_s`` apart as ours.
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from pathlib import Path

import numpy as np
import placo

from rh2_sim.planning import HumanoidModel, load_scenario
from rh2_sim.planning.contact_schedule import ContactSchedule
from rh2_sim.planning.planner import _control_times_s, schedule_and_com
from rh2_sim.planning.walk_gait import scenario_gait

REPO = Path(__file__).resolve().parents[1]
PLACO_FRAMES = {"left": "left_foot", "right": "right_foot"}


def placo_urdf_text(urdf_path: Path, sole_frames: dict) -> str:
    """The URDF with a fixed ``left_foot``/``right_foot`` link on each sole frame."""
    text = urdf_path.read_text(encoding="utf-8")
    extra = "".join(
        f'  <link name="{PLACO_FRAMES[foot]}" />\n'
        f'  <joint name="{PLACO_FRAMES[foot]}_fixed" type="fixed">\n'
        f'    <parent link="{frame}" />\n    <child link="{PLACO_FRAMES[foot]}" />\n'
        '    <origin xyz="0 0 0" rpy="0 0 0" />\n  </joint>\n'
        for foot, frame in sole_frames.items() if f'<link name="{PLACO_FRAMES[foot]}"' not in text)
    return re.sub(r"</robot>\s*$", extra + "</robot>\n", text)


def _footstep(foot: str, xy, yaw: float, length: float, width: float) -> placo.Footstep:
    step = placo.Footstep(width, length)
    step.side = getattr(placo.HumanoidRobot_Side, foot)
    frame = np.eye(4)
    frame[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
    frame[:2, 3] = xy
    step.frame = frame
    return step


def plan_placo(scenario, gait, com_start_xy, dt: float | None = None):
    """placo's trajectory for ``gait``'s footsteps and phase durations: (trajectory,
    wall and CPU seconds spent in ``plan``, [(time [s], phase)] of its ZMP constraints);
    ``dt`` its LIPM step [s], default ``timing.planning_dt_s``."""
    spec = scenario.robot
    text = placo_urdf_text(Path(spec.urdf_path), {"left": spec.left_sole_frame,
                                                  "right": spec.right_sole_frame})
    robot = placo.HumanoidRobot(str(Path(spec.urdf_path).parent), 0, text)
    dt = dt or scenario.timing.planning_dt_s
    moving = [p for p in gait.phases[1:-1] if p.duration_s > 0.0]
    single = [p.duration_s for p in moving if p.kind == "single_support"]
    params = placo.HumanoidParameters()
    params.dt = dt
    middle = [p.duration_s for p in moving[1:-1] if p.kind == "double_support"]
    params.single_support_duration = single[0]
    params.single_support_timesteps = int(round(single[0] / dt))
    params.double_support_ratio = (middle or single)[0] / single[0]
    params.startend_double_support_ratio = moving[-1].duration_s / single[0]
    params.foot_length, params.foot_width = spec.sole_length_m, spec.sole_width_m
    params.zmp_margin = scenario.com.zmp_margin_m
    params.walk_com_height = scenario.com.height_m
    params.walk_foot_height = max(s.lift_height_m for s in gait.footsteps)
    steps = placo.Footsteps()
    holds = {h.foot: h for h in gait.initial_footholds}
    first = gait.footsteps[0].foot
    for foot in (first, "right" if first == "left" else "left"):  # the initial stance
        h = holds[foot]
        steps.append(_footstep(foot, h.position_m[:2], h.yaw_rad, spec.sole_length_m,
                               spec.sole_width_m))
    for s in gait.footsteps:
        steps.append(_footstep(s.foot, s.position_m[:2], s.yaw_rad, spec.sole_length_m,
                               spec.sole_width_m))
    t0 = gait.moving_span_s[0]
    supports = placo.FootstepsPlanner.make_supports(steps, t0, True, True, True)
    if len(supports) != len(moving):
        raise RuntimeError(f"placo made {len(supports)} supports for {len(moving)} phases")
    wpg = placo.WalkPatternGenerator(robot, params)
    knots = []  # the ends of placo's LIPM steps, each with the phase it constrains
    for support, phase in zip(supports, moving, strict=True):
        kind = "double_support" if len(support.footsteps) == 2 else "single_support"
        if kind != phase.kind:
            raise RuntimeError(f"placo's support {kind} where the gait has {phase.kind}")
        support.time_ratio = phase.duration_s / wpg.support_default_duration(support)
        n = wpg.support_default_timesteps(support)
        knots += [(phase.start_s + phase.duration_s * (i + 1) / n, phase) for i in range(n)]
    com0 = np.array([com_start_xy[0], com_start_xy[1], scenario.com.height_m])
    start, cpu = time.perf_counter(), time.process_time()
    trajectory = wpg.plan(supports, com0, t0)
    return trajectory, time.perf_counter() - start, time.process_time() - cpu, knots


def compare(path: Path, repeats: int, placo_dt_s: float | None = None) -> dict:
    scenario = load_scenario(path)
    robot = HumanoidModel(scenario.robot)
    gait = scenario_gait(scenario, robot.neutral_soles_m())
    ours_s, ours_cpu = [], []
    for _ in range(repeats):
        start, cpu = time.perf_counter(), time.process_time()
        schedule, com_plan, _ = schedule_and_com(scenario, robot, gait)
        ours_s.append(time.perf_counter() - start)
        ours_cpu.append(time.process_time() - cpu)
    t0, t1 = gait.moving_span_s
    t_all = _control_times_s(gait.duration_s, scenario.timing.control_dt_s)
    t = t_all[(t_all >= t0) & (t_all <= t1 - 1e-9)]
    placo_s, placo_cpu = [], []
    for _ in range(repeats):
        trajectory, seconds, cpu, placo_knots = plan_placo(scenario, gait, com_plan.start_xy_m,
                                                           placo_dt_s)
        placo_s.append(seconds)
        placo_cpu.append(cpu)
    omega = np.sqrt(float(np.linalg.norm(robot.model.gravity.linear)) / scenario.com.height_m)
    schedule = ContactSchedule(gait, scenario.robot.sole_length_m, scenario.robot.sole_width_m)
    polygons, phase = schedule.polygons(), schedule.phase_index(t)

    def margin_mm(zmp, phases=phase):
        return 1e3 * min(polygons[k].margin_m(p) for k, p in zip(phases, zmp, strict=True))

    # the planning knots (ours every planning_dt_s; placo's the ends of its LIPM steps), each
    # in the support it belongs to (the phase just before a boundary)
    dt = scenario.timing.planning_dt_s
    knots = t0 + dt * np.arange(1, int(round((t1 - t0) / dt)) + 1)
    knot_phase = schedule.phase_index(knots - 1e-6)
    index = {id(p): k for k, p in enumerate(gait.phases)}
    placo_knot_phase = np.array([index[id(p)] for _, p in placo_knots])
    placo_knot_zmp = np.array([trajectory.get_p_world_ZMP(tk - 1e-6, omega)
                               for tk, _ in placo_knots])

    ours_pos, _, _ = com_plan.evaluate(t)
    ours_zmp = com_plan.zmp_m(t)
    ours_jerk = com_plan.jerk_m_per_s3
    placo_pos = np.array([trajectory.get_p_world_CoM(tk) for tk in t])
    placo_zmp = np.array([trajectory.get_p_world_ZMP(tk, omega) for tk in t])
    placo_jerk = np.array([trajectory.get_j_world_CoM(tk)[:2] for tk in t])
    return {
        "gait": scenario.name,
        "steps": len(gait.footsteps),
        "samples": int(t.size),
        "ours": {"margin_mm": margin_mm(ours_zmp),
                 "knot_margin_mm": margin_mm(com_plan.zmp_m(knots - 1e-6), knot_phase),
                 "peak_jerk": float(np.linalg.norm(ours_jerk, axis=1).max()),
                 "time_s": min(ours_s), "cpu_s": min(ours_cpu)},
        "placo": {"margin_mm": margin_mm(placo_zmp),
                  "knot_margin_mm": margin_mm(placo_knot_zmp, placo_knot_phase),
                  "peak_jerk": float(np.linalg.norm(placo_jerk, axis=1).max()),
                  "time_s": min(placo_s), "cpu_s": min(placo_cpu)},
        "com_gap_mm": 1e3 * float(np.linalg.norm(ours_pos[:, :2] - placo_pos[:, :2],
                                                 axis=1).max()),
        "required_margin_mm": 1e3 * scenario.com.zmp_margin_m,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("gaits", nargs="*", type=Path,
                        default=[REPO / "gaits" / "walk_forward.toml"])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--placo-dt", type=float, default=None,
                        help="placo's LIPM step [s] (default: the scenario's planning_dt_s)")
    args = parser.parse_args(argv)
    print("| gait | planner | ZMP margin, control clock [mm] | at the planning knots [mm] | "
          "peak CoM jerk [m/s³] | CoM planning wall / CPU [s] | CoM gap [mm] |")
    print("|---|---|---|---|---|---|---|")
    for path in args.gaits:
        r = compare(path, args.repeats, args.placo_dt)
        placo_label = "placo WPG" + (f" ({1e3 * args.placo_dt:g} ms)" if args.placo_dt else "")
        for who, label in (("ours", "rh2-sim QP"), ("placo", placo_label)):
            m = r[who]
            print(f"| {r['gait']} ({r['steps']} steps) | {label} | {m['margin_mm']:.1f} | "
                  f"{m['knot_margin_mm']:.1f} | {m['peak_jerk']:.1f} | {m['time_s']:.2f} / "
                  f"{m['cpu_s']:.2f} | "
                  f"{r['com_gap_mm']:.1f} |", flush=True)
    print(f"required margin: {r['required_margin_mm']:g} mm", file=sys.stderr)
    with open("/proc/loadavg", encoding="ascii") as f:
        print(f"machine load (1/5/15 min): {' '.join(f.read().split()[:3])}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
