"""All four actuator options of issue 17 at once, at the documented realistic values
(``bench.py``'s ``REALISTIC_*``: thermal on at 25 °C, load-dependent friction μ = 0.05,
17-bit link + 2000-count motor encoders, backlash 3e-4 rad), against all off: Table 1 and
the step.

Usage: ``PYTHONPATH=. python scripts/actuator_physics_all.py [--no-table1] [--no-walk]``

- Table 1: ``rh2-sim joint --scenario feasible``'s benchmark (every controller, 10 s
  window) on Table 2's joint. Of the four, a joint scenario reaches the encoders
  (``[encoder]``) and the CLI the thermal model (``--thermal on``); the load friction and
  the backlash are :class:`~rh2_sim.params.JointFixtureParams` fields set here
  (``FrictionParams.load_coefficient``, ``ActuatorParams.backlash_rad``).
- The step: ``rh2-sim walk --scenario gaits/acyclic_step_real_actuators.toml --thermal on``
  (acyclic step, i-PID; the scenario's ``[plant]`` ``load_friction_coefficient``,
  ``backlash_rad``, ``link_encoder_counts_per_rev``, ``motor_encoder_counts_per_rev``).

Results: docs/reproduction.md "Actuator physics options (issue 17)".
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from bench import (
    REALISTIC_AMBIENT_C,
    REALISTIC_BACKLASH_RAD,
    REALISTIC_LINK_COUNTS,
    REALISTIC_LOAD_FRICTION,
    REALISTIC_MOTOR_COUNTS,
    realistic_config,
)

from rh2_sim.params import EncoderParams, JointFixtureParams
from rh2_sim.params.thermal import ThermalConditions
from rh2_sim.studies.benchmark import run_benchmark
from rh2_sim.studies.scenario import load_scenario


def table1(realistic: bool) -> dict:
    """Controller → metrics of the feasible benchmark, all four options on or all off."""
    scenario = load_scenario("feasible")
    if not realistic:
        result = run_benchmark(scenario)
    else:
        base = JointFixtureParams()
        act = replace(base.actuator, backlash_rad=REALISTIC_BACKLASH_RAD,
                      friction=replace(base.actuator.friction,
                                       load_coefficient=REALISTIC_LOAD_FRICTION))
        scenario = replace(scenario, encoder=EncoderParams(REALISTIC_LINK_COUNTS,
                                                           REALISTIC_MOTOR_COUNTS))
        result = run_benchmark(scenario, params=replace(base, actuator=act),
                               thermal=ThermalConditions(REALISTIC_AMBIENT_C))
    temp = result.winding_temperature_c
    peak = (None if temp is None else
            {n: round(float(temp[:, k].max()), 1) for k, n in enumerate(result.names)})
    return {"metrics": result.metrics, "wall_s": result.wall_time_s, "peak_c": peak,
            "saturation": {n: m.as_dict().get("saturation_fraction")
                           for n, m in result.metrics.items()}}


def step() -> dict:
    """The step with all four on: tracking, fall, peak winding temperatures."""
    from bench import _plan

    from rh2_sim.walk import run_walk
    from rh2_sim.walk.metrics import summarize

    scenario, plan = _plan()
    return summarize(run_walk(realistic_config(scenario), plan))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--no-table1", action="store_true")
    ap.add_argument("--no-walk", action="store_true")
    args = ap.parse_args()
    if not args.no_table1:
        off, on = table1(False), table1(True)
        print("| controller | mean\\|e\\| off [rad] | all four | max\\|e\\| off | all four "
              "| RMS off | all four | saturated off | all four |")
        print("|---|---|---|---|---|---|---|---|---|")
        for name, m in off["metrics"].items():
            n = on["metrics"][name]
            print(f"| {name} | {m.mean_abs_error_rad:.5f} | {n.mean_abs_error_rad:.5f} | "
                  f"{m.max_abs_error_rad:.5f} | {n.max_abs_error_rad:.5f} | "
                  f"{m.rms_error_rad:.5f} | {n.rms_error_rad:.5f} | "
                  f"{100 * m.saturation_fraction:.1f} % | {100 * n.saturation_fraction:.1f} % |",
                  flush=True)
        print(f"wall time: off {off['wall_s']:.1f} s, all four {on['wall_s']:.1f} s; peak "
              f"windings (all four): {on['peak_c']}", flush=True)
    if not args.no_walk:
        s = step()
        j = s["joints"]
        ank = max(v["max_abs_error_deg"] for k, v in j.items() if "ankle" in k)
        kne = max(v["max_abs_error_deg"] for k, v in j.items() if "knee" in k)
        tau = max(v["max_abs_spring_torque_nm"] for v in j.values())
        hot = sorted(((v["peak_winding_temperature_c"], k) for k, v in j.items()),
                     reverse=True)[:3]
        print(f"the step, all four: ankles max|e| {ank:.3f}°, knees {kne:.3f}°, peak "
              f"|τ_spring| {tau:.1f} N·m, fell: {s['fell']} ({s['fall']['message']}); "
              "hottest windings: " + ", ".join(f"{k} {c:.2f} °C" for c, k in hot))


if __name__ == "__main__":
    main()
