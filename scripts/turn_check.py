"""Issue 13's targets on a walk for several noise seeds (i-PID, stabilizer as the scenario
says, no disturbance; numbers in docs/walking.md "Turning (turn_left)").

Usage: ``PYTHONPATH=. python scripts/turn_check.py [GAIT] [--seeds 0 1 2]
[--heading-gain K] [--absorb-window-s W]`` (GAIT: a name in ``gaits/`` or a TOML path, default
``turn_left``; ``--heading-gain 0`` / ``--absorb-window-s 0`` switch off the heading
feedback / the landing consistency of ``rh2_sim/balance/heading.py``, for comparison).

The plan is computed once; each seed's walk is ``run_walk`` + ``summarize``, the same as
``rh2-sim walk GAIT --seed N``. Printed per seed: fell (and when), the largest joint and
ankle error [deg], the largest landing error [mm] and landing yaw error [deg], the
measured ZMP's single-support inside fraction, the largest stance slip [mm] and the final
heading [deg]; then whether every target holds.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from rh2_sim.planning import load_scenario, plan_gait
from rh2_sim.walk.config import WalkConfig
from rh2_sim.walk.metrics import summarize
from rh2_sim.walk.run import run_walk

JOINT_MAX_DEG, ANKLE_MAX_DEG = 0.5, 0.3  # issue 13's targets
LANDING_MAX_M, LANDING_MAX_DEG, ZMP_INSIDE_MIN = 0.01, 1.0, 0.95


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("gait", nargs="?", default="turn_left")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--heading-gain", type=float, default=None)
    parser.add_argument("--absorb-window-s", type=float, default=None)
    args = parser.parse_args()
    gait = Path(args.gait)  # a name in gaits/ (turn_left) or a path to a TOML file
    scenario = load_scenario(gait if gait.suffix == ".toml" else Path("gaits") / f"{gait}.toml")
    changes = {k: v for k, v in (("heading_gain", args.heading_gain),
                                 ("landing_absorb_window_s", args.absorb_window_s))
               if v is not None}
    if changes:
        scenario = replace(scenario, stabilizer=replace(scenario.stabilizer, **changes))
    plan = plan_gait(scenario)
    print(f"{args.gait} (stabilizer changes: {changes or 'none'})")
    print("seed | fell | joint max [deg] | ankles [deg] | landing max [mm] | yaw max [deg] "
          "| ZMP inside | slip L / R [mm] | final yaw [deg] | targets")
    for seed in args.seeds:
        s = summarize(run_walk(WalkConfig(scenario=scenario, controller="ipid",
                                          noise_seed=seed), plan))
        joints = {n: m["max_abs_error_deg"] for n, m in s["joints"].items()}
        worst = max(joints, key=joints.get)
        ankles = max(v for n, v in joints.items() if "ankle" in n)
        landed = [r for r in s["steps"] if r["landing_error_m"] is not None]
        landing = max(r["landing_error_m"] for r in landed)
        yaw = max(abs(r["landing_yaw_error_deg"]) for r in landed)
        inside = s["zmp"]["single_support_inside_fraction"]
        slip = s["fall"]["max_stance_slip_m"]
        met = (not s["fell"] and not s["diverged"] and joints[worst] < JOINT_MAX_DEG
               and ankles < ANKLE_MAX_DEG and len(landed) == len(s["steps"])
               and landing < LANDING_MAX_M and yaw < LANDING_MAX_DEG
               and inside >= ZMP_INSIDE_MIN)
        fell = f"t = {s['fall']['time_s']:.4f} s ({s['fall']['body']})" if s["fell"] else "no"
        print(f"{seed} | {fell} | {joints[worst]:.3f} ({worst}) | {ankles:.3f} | "
              f"{landing * 1e3:.2f} | {yaw:.2f} | {inside * 100:.2f} % | "
              f"{slip['left'] * 1e3:.2f} / {slip['right'] * 1e3:.2f} | "
              f"{s['base']['final_yaw_deg']:.2f} | {'met' if met else 'NOT met'}")


if __name__ == "__main__":
    main()
