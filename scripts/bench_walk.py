"""Benchmark: real-time factor of the default walk's closed loop (target >= 5x, one core).

    python scripts/bench_walk.py [--repeat 5] [--physics-step 0.0002]

Plans once, then times ``run_walk`` (the closed loop alone: plant build excluded) and
plain ``mj_step`` over the same number of physics steps, and prints both.
"""

from __future__ import annotations

import argparse
import time

import mujoco
import numpy as np

from rh2_sim.planning import load_scenario, plan_gait
from rh2_sim.walk import WalkConfig, run_walk


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--physics-step", type=float, default=0.0002)
    parser.add_argument("scenario", nargs="?", default="gaits/acyclic_step.toml")
    args = parser.parse_args()
    scenario = load_scenario(args.scenario)
    plan = plan_gait(scenario)
    config = WalkConfig(scenario=scenario, physics_step_s=args.physics_step)
    rtf, plain = [], []
    for _ in range(args.repeat):
        result = run_walk(config, plan)
        rtf.append(result.realtime_factor)
        m, d = result.legs.model, result.legs.plant.data
        n = int(round(result.sim_time_s / m.opt.timestep))
        start = time.perf_counter()
        mujoco.mj_step(m, d, n)
        plain.append(result.sim_time_s / (time.perf_counter() - start))
    print(f"closed loop: real-time factor median {np.median(rtf):.2f} (min {min(rtf):.2f}, "
          f"max {max(rtf):.2f}) over {args.repeat} runs of {result.sim_time_s:.3f} s, "
          f"physics step {args.physics_step:g} s")
    print(f"plain mj_step, same steps: real-time factor median {np.median(plain):.2f}")


if __name__ == "__main__":
    main()
