"""Benchmark: real-time factor of a walk's closed loop (target >= 5x, one core) and its
cost against bare MuJoCo on the same model (wall and CPU time).

    python scripts/bench_walk.py [--repeat 5] [--physics-step 0.0002] [scenario]

Plans once, then times ``run_walk``'s closed loop alone (plant build, planning and the
stabilizer's linearisation excluded) and bare ``mj_step`` over the same ticks from the
same initial state (``scripts/bench.py``'s ``_timed_walk`` and ``_bare``), and prints
both. The CPU-time ratio is the one to compare on a shared machine.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench import _bare, _timed_walk  # noqa: E402  (scripts/ is not a package)

from rh2_sim.planning import load_scenario, plan_gait  # noqa: E402
from rh2_sim.walk import WalkConfig  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--physics-step", type=float, default=0.0002)
    parser.add_argument("scenario", nargs="?", default="gaits/acyclic_step.toml")
    args = parser.parse_args()
    scenario = load_scenario(args.scenario)
    plan = plan_gait(scenario)
    config = WalkConfig(scenario=scenario, physics_step_s=args.physics_step)
    rtf, plain, ratio_wall, ratio_cpu = [], [], [], []
    for _ in range(args.repeat):
        result, wall, cpu = _timed_walk(config, plan)
        bare_wall, bare_cpu = _bare(result, plan)
        rtf.append(result.sim_time_s / wall)
        plain.append(result.sim_time_s / bare_wall)
        ratio_wall.append(wall / bare_wall)
        ratio_cpu.append(cpu / bare_cpu)
    print(f"closed loop: real-time factor median {np.median(rtf):.2f} (min {min(rtf):.2f}, "
          f"max {max(rtf):.2f}) over {args.repeat} runs of {result.sim_time_s:.3f} s, "
          f"physics step {args.physics_step:g} s")
    print(f"plain mj_step, same steps: real-time factor median {np.median(plain):.2f}")
    print(f"closed loop / bare MuJoCo: wall {np.median(ratio_wall):.2f}x, CPU "
          f"{np.median(ratio_cpu):.2f}x (medians; CPU per repeat: "
          + ", ".join(f"{r:.2f}" for r in ratio_cpu) + ")")


if __name__ == "__main__":
    main()
