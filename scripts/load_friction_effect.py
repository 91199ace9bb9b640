"""Effect of the load-dependent Harmonic Drive friction (Eq. 3's μ |τ_fl|) on Table 1 and
on the paper's step.

Table 1: ``rh2-sim joint --scenario feasible``'s benchmark (every controller, 10 s window)
on Table 2's joint with ``FrictionParams.load_coefficient = μ``. The step: ``rh2-sim walk``
(acyclic step, i-PID) with the scenario's ``[plant] load_friction_coefficient = μ`` (added
to every joint's). μ = 0 is today's model; the default μ = 0.05 is the documented realistic
value (docs/plant.md "Load-dependent friction").

    python scripts/load_friction_effect.py              # μ = 0 and 0.05
    python scripts/load_friction_effect.py --mu 0 0.1 --no-walk

Results: docs/reproduction.md "Actuator physics: effects on Table 1 and the step".
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

from backlash_sweep import row, walk_with_plant

from rh2_sim.params import JointFixtureParams
from rh2_sim.studies.benchmark import run_benchmark
from rh2_sim.studies.scenario import load_scenario

REALISTIC_MU = 0.05


def table1(mu: float) -> tuple[dict[str, tuple[float, float, float]], float]:
    """Controller → (mean|e|, max|e|, RMS e) [rad] of the feasible benchmark at μ, and its
    wall time [s]."""
    base = JointFixtureParams()
    params = replace(base, actuator=replace(
        base.actuator, friction=replace(base.actuator.friction, load_coefficient=mu)))
    result = run_benchmark(load_scenario("feasible"), params=params)
    return ({n: (m.mean_abs_error_rad, m.max_abs_error_rad, m.rms_error_rad)
             for n, m in result.metrics.items()}, result.wall_time_s)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mu", type=float, nargs="+", default=[0.0, REALISTIC_MU],
                    help="coefficients μ [-] (default: %(default)s)")
    ap.add_argument("--no-walk", action="store_true", help="Table 1 only")
    ap.add_argument("--no-table1", action="store_true", help="the step only")
    args = ap.parse_args(argv)
    for mu in args.mu:
        if not (math.isfinite(mu) and 0 <= mu <= 1):
            print(f"--mu: {mu!r} is invalid; allowed: numbers in [0, 1]", file=sys.stderr)
            return 2
    if not args.no_table1:
        print("| μ | controller | mean\\|e\\| [rad] | max\\|e\\| [rad] | RMS e [rad] |")
        print("|---|---|---|---|---|")
        for mu in args.mu:
            metrics, wall_s = table1(mu)
            for name, (mean, mx, rms) in metrics.items():
                print(f"| {mu:g} | {name} | {mean:.5f} | {mx:.5f} | {rms:.5f} |", flush=True)
            print(f"(μ = {mu:g}: wall time {wall_s:.1f} s)", flush=True)
    if not args.no_walk:
        print("| μ | ankle max\\|e\\| [deg] | knee max\\|e\\| [deg] | worst joint [deg] | fell "
              "| timing |")
        print("|---|---|---|---|---|---|")
        with tempfile.TemporaryDirectory() as tmp:
            for mu in args.mu:
                summary = walk_with_plant({"load_friction_coefficient": mu}, Path(tmp),
                                          f"mu{mu:g}")
                r = row(summary)
                print(f"| {mu:g} | {r['ankle_max_deg']:.3f} | {r['knee_max_deg']:.3f} | "
                      f"{r['all_max_deg']:.3f} ({r['worst_joint']}) | "
                      f"{'yes' if r['fell'] else 'no'} | {summary['timing']} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
