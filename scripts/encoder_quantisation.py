"""Effect of encoder quantisation (issue 17 item 3) on the i-PID's derivative estimate, on
Table 1 (``rh2-sim joint --scenario feasible``) and on the paper's step (``rh2-sim walk``).

Usage: ``PYTHONPATH=. python scripts/encoder_quantisation.py [--skip-joint] [--skip-walk]``
(about 5 min on 2 cores). Prints Markdown tables (docs/plant.md, "Encoder quantisation").

- Derivative estimate: the i-PID's ultra-local estimator (ν = 1, the default 12 ms window at
  the 2.4 ms cycle) with its input term removed is a pure derivative estimator θ̂̇; it is fed
  the feasible scenario's reference θ = A sin(2π f t) (0.035 rad, 5 Hz) and a slow ramp
  (0.01 rad/s, a standing joint's drift), ideal or quantised, with or without the bus's
  noise σ; the error is against the estimator's output on the ideal, noise-free signal.
- Table 1 and the step: the same runs with the counts on the fixture's joint (the scenario's
  ``[encoder]``) or on every leg joint (the actuators' ``*_encoder_counts_per_rev``; here
  patched in memory, the model files stay as shipped).
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

import numpy as np

from rh2_sim.control.ipid import IpidGains
from rh2_sim.estimation import UltraLocalEstimator
from rh2_sim.params import BusParams, EncoderParams
from rh2_sim.params.encoder import quantise_rad

CYCLE_S = BusParams().cycle_s
SIGMA_RAD = BusParams().encoder_noise_rad
CASES = {  # label → (link counts, motor counts)
    "ideal (today)": (0, 0),
    "12-bit link": (2**12, 0),
    "14-bit link": (2**14, 0),
    "17-bit link": (2**17, 0),
    "19-bit link": (2**19, 0),
    "motor 500 lines x4": (0, 2000),
    "17-bit link + motor 2000": (2**17, 2000),
}


def derivative_estimates(signal: np.ndarray, window_s: float) -> np.ndarray:
    """The i-PID's F̂ with v = 0 (a derivative estimate) over the samples ``signal``."""
    g = IpidGains()
    est = UltraLocalEstimator(1, g.alpha, window_s, form=g.estimator)
    est.reset(CYCLE_S)
    zero = np.zeros(1)
    return np.array([est.update(np.array([y]), zero)[0] for y in signal])


def derivative_table() -> str:
    t = np.arange(int(10.0 / CYCLE_S)) * CYCLE_S
    signals = {"sine 0.035 rad, 5 Hz": 0.035 * np.sin(2 * np.pi * 5.0 * t),
               "ramp 0.01 rad/s": 0.3 + 0.01 * t}
    rng = np.random.default_rng(0)
    noise = SIGMA_RAD * rng.standard_normal(t.size)
    rows = ["| window T | signal | link encoder | Δ [rad] | RMS θ̂̇ error, no noise [rad/s] | "
            "max, no noise [rad/s] | RMS θ̂̇ error, with σ = 5e-5 [rad/s] |",
            "|---|---|---|---|---|---|---|"]
    # the single-joint i-PID's window, and the legs' (models/rh2/gains.toml)
    for window_s in (IpidGains().window_s, 0.036):
        for name, y in signals.items():
            exact = derivative_estimates(y, window_s)
            skip = 20  # the estimator's start-up (window pre-filled at rest)
            for counts in (0, 2**12, 2**14, 2**17, 2**19):
                step = 2 * math.pi / counts if counts else 0.0
                q = quantise_rad(y, step)
                e_q = derivative_estimates(q, window_s)[skip:] - exact[skip:]
                e_qn = derivative_estimates(q + noise, window_s)[skip:] - exact[skip:]
                label = f"{int(math.log2(counts))}-bit" if counts else "ideal"
                rows.append(f"| {1e3 * window_s:.0f} ms | {name} | {label} | {step:.3g} | "
                            f"{np.sqrt(np.mean(e_q**2)):.3g} | {np.abs(e_q).max():.3g} | "
                            f"{np.sqrt(np.mean(e_qn**2)):.3g} |")
    return "\n".join(rows)


def joint_table() -> str:
    from rh2_sim.studies.benchmark import run_benchmark
    from rh2_sim.studies.scenario import load_scenario

    base = load_scenario("feasible")
    rows = ["| encoders | controller | mean\\|e\\| [rad] | max\\|e\\| [rad] | RMS e [rad] | "
            "FFT mean u_m [-] | saturated [%] | wall [s] |", "|---|---|---|---|---|---|---|---|"]
    for label, (link, motor) in CASES.items():
        if label == "12-bit link":
            continue
        sc = replace(base, encoder=EncoderParams(link, motor))
        start = time.perf_counter()
        res = run_benchmark(sc)
        wall = time.perf_counter() - start
        for name in ("hlpid", "ipid", "ipid2", "adrc", "pidff", "pid"):
            m = res.metrics[name].as_dict()
            rows.append(f"| {label} | {name} | {m['mean_abs_error_rad']:.5f} | "
                        f"{m['max_abs_error_rad']:.5f} | {m['rms_error_rad']:.5f} | "
                        f"{m['control_fft_mean']:.5f} | "
                        f"{100 * m['saturation_fraction']:.1f} | {wall:.1f} |")
    return "\n".join(rows)


def walk_table() -> str:
    import rh2_sim.walk.legs as legs
    from rh2_sim.planning import Scenario, plan_gait
    from rh2_sim.walk import WalkConfig, run_walk
    from rh2_sim.walk.metrics import summarize

    original = legs.load_actuators
    sc = Scenario()
    plan = plan_gait(sc)
    rows = ["| encoders | ankles max\\|e\\| [deg] | knees max\\|e\\| [deg] | "
            "all max\\|e\\| [deg] | peak \\|τ_spring\\| [N·m] | fell | closed-loop wall [s] |",
            "|---|---|---|---|---|---|---|"]
    try:
        for label, (link, motor) in CASES.items():
            enc = EncoderParams(link, motor)

            def patched(path, enc=enc):
                acts = original(path)
                return {n: replace(a, params=replace(a.params, encoder=enc))
                        for n, a in acts.items()}

            legs.load_actuators = patched
            res = run_walk(WalkConfig(scenario=sc), plan)
            s = summarize(res)
            j = s["joints"]
            ank = max(v["max_abs_error_deg"] for k, v in j.items() if "ankle" in k)
            kne = max(v["max_abs_error_deg"] for k, v in j.items() if "knee" in k)
            allj = max(v["max_abs_error_deg"] for v in j.values())
            tau = max(v["max_abs_spring_torque_nm"] for v in j.values())
            rows.append(f"| {label} | {ank:.3f} | {kne:.3f} | {allj:.3f} | {tau:.1f} | "
                        f"{s['fell']} | {res.wall_time_s:.2f} |")
    finally:
        legs.load_actuators = original
    return "\n".join(rows)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--skip-joint", action="store_true")
    p.add_argument("--skip-walk", action="store_true")
    args = p.parse_args()
    print("### i-PID derivative estimate\n")
    print(derivative_table(), "\n", flush=True)
    if not args.skip_joint:
        print("### Table 1 (feasible)\n")
        print(joint_table(), "\n", flush=True)
    if not args.skip_walk:
        print("### The paper's step (acyclic_step, i-PID)\n")
        print(walk_table(), flush=True)


if __name__ == "__main__":
    main()
