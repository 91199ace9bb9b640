"""Winding temperature after 10, 50 and 200 steps of ``gaits/walk_forward.toml``, and the
joint that limits continuous walking (issue 17; docs/plant.md, "Winding temperature").

Usage: ``PYTHONPATH=. python scripts/thermal_walk.py [--ambient-c 25]``

1. Simulate ``walk_forward`` with the thermal model on (ambient = initial temperature) up
   to its fall, if it falls (the replay slips at ≈ 2.74 s today), recording the current
   and the winding and housing temperatures per tick.
2. Each joint's copper loss per tick, from the thermal state's energy balance
   P_k = C_w (T_w,k+1 − T_w,k)/Δt + (T_w,k − T_h,k)/R_th1 (MuJoCo heats at every physics
   step with the current of that step; the current recorded once per control tick is
   phase-locked to the driver's update and overstates the loss by up to 1.7×, so it is not
   used), as an effective mean square current i²_k = P_k / R(T_w,k).
   Take one full step that completed before the fall (lift-off of the first footstep to the
   lift-off of the second: single then double support) as the walk's cycle. A stride is
   that step and its mirror image (the right-swing step loads each joint as the left-swing
   step loads its mirror joint), so each joint's stride-mean square current is the mean of
   its own and its mirror's over the step. The mirror is checked against the second step's
   single support where it was simulated.
3. The equivalent duty cycle: the two-body network driven by the constant mean square
   current, P = I² R_m (1 + α (T_w − T_ref)) — linear in the temperatures, solved in closed
   form (matrix exponential). Proven against the full simulation (MuJoCo's thermal state)
   over the simulated step, and against the network driven by the tick-by-tick current of
   the stride repeated for 10 steps.
4. Extrapolate to 10, 50, 200 steps; the time and steps to each winding's limit; steady
   state (or thermal runaway when α I² R_m (R_th1 + R_th2) ≥ 1).
5. The method on a long periodic full simulation, which the falling walk cannot give: the
   joint benchmark (feasible, pidff, 5 Hz reference + 15 Hz load: a 0.2 s period) for
   ``--fixture-s`` seconds with the thermal model on; the duty cycle taken from five
   periods after 1 s predicts the winding at the end, against MuJoCo's thermal state.
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import scipy.linalg
import scipy.optimize

from rh2_sim.params.thermal import ThermalConditions
from rh2_sim.planning import load_scenario, plan_gait
from rh2_sim.robot import load_actuators
from rh2_sim.robot.registry import robot_entry
from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.metrics import summarize

SCENARIO = "gaits/walk_forward.toml"
STEPS = (10, 50, 200)


class HousingRecorder:
    """Housing temperatures per tick (the plant's thermal nodes), (n_tick, n_joint)."""

    def start(self, n_tick, stepper):
        self.nodes = stepper.plant.thermal
        self.values = np.empty((n_tick, stepper.shape[1]))

    def record(self, k, stepper):
        self.values[k] = self.nodes.housing_c[0]

    def result(self):
        return self.values


def simulated_walk(ambient_c: float, cache: Path | None) -> dict:
    """The walk's per-tick arrays and summary (from ``cache`` if it exists)."""
    if cache is not None and cache.is_file():
        with np.load(cache) as f:
            if float(f["ambient_c"]) == ambient_c:
                return dict(f)
    scenario = load_scenario(SCENARIO)
    config = WalkConfig(scenario=scenario, thermal=ThermalConditions(ambient_c))
    housing = HousingRecorder()
    result = run_walk(config, plan_gait(scenario), recorders=(housing,))
    run = {"time_s": result.time_s, "current_a": result.joints.current_a[:, 0, :],
           "winding_c": result.winding_temperature_c, "housing_c": housing.result(),
           "joint_names": np.array(result.legs.joint_names),
           "summary": np.array(json.dumps(summarize(result))), "robot": np.array(config.robot),
           "ambient_c": np.array(ambient_c)}
    if cache is not None:
        np.savez(cache, **run)
    return run


def effective_square_current(t_w, t_h, dt_s, motors) -> np.ndarray:
    """i²_k = P_k / R(T_w,k) per tick and joint [A²] from the thermal state's energy
    balance over each tick (the last tick repeats the one before)."""
    out = np.empty_like(t_w)
    for j, m in enumerate(motors):
        th = m.thermal
        p = (th.winding_capacity_j_per_k * np.diff(t_w[:, j]) / dt_s
             + (t_w[:-1, j] - t_h[:-1, j]) / th.winding_housing_k_per_w)
        out[:-1, j] = p / th.resistance_ohm(m.resistance_ohm, t_w[:-1, j])
        out[-1, j] = out[-2, j]
    return np.maximum(out, 0.0)


def mirror(name: str) -> str:
    side, joint = name.split("_", 1)
    return ("right_" if side == "left" else "left_") + joint


def network(th, r0: float, ms_current_a2: float, ambient_c: float):
    """(A, b) of x' = A x + b, x = (T_w, T_h), for the constant mean square current."""
    c_w, c_h = th.winding_capacity_j_per_k, th.housing_capacity_j_per_k
    r1, r2 = th.winding_housing_k_per_w, th.housing_ambient_k_per_w
    g = ms_current_a2 * r0  # copper loss per unit (1 + α (T − T_ref))
    a = np.array([[(g * th.temperature_coefficient_per_k - 1 / r1) / c_w, 1 / (r1 * c_w)],
                  [1 / (r1 * c_h), -(1 / r1 + 1 / r2) / c_h]])
    b = np.array([g * (1 - th.temperature_coefficient_per_k * th.reference_temperature_c) / c_w,
                  ambient_c / (r2 * c_h)])
    return a, b


def duty_cycle_temperature(th, r0, ms, ambient_c, x0, t_s):
    """(T_w, T_h) at ``t_s`` after the state ``x0`` under the equivalent duty cycle."""
    a, b = network(th, r0, ms, ambient_c)
    x_inf = -np.linalg.solve(a, b)
    return x_inf + scipy.linalg.expm(a * t_s) @ (np.asarray(x0) - x_inf), x_inf, a


def tiled_temperature(th, r0, i_a, dt_s, n_repeat, ambient_c, x0):
    """The network driven tick by tick by ``i_a`` (piecewise constant per tick) repeated
    ``n_repeat`` times, RK4 at the tick: (T_w, T_h) at the end."""
    x = np.array(x0, dtype=float)
    for _ in range(n_repeat):
        for i in i_a:
            a, b = network(th, r0, i * i, ambient_c)
            f = lambda y, a=a, b=b: a @ y + b  # noqa: E731
            k1 = f(x)
            k2 = f(x + 0.5 * dt_s * k1)
            k3 = f(x + 0.5 * dt_s * k2)
            k4 = f(x + dt_s * k3)
            x = x + dt_s / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ambient-c", type=float, default=25.0)
    ap.add_argument("--cache", type=Path, default=None, metavar="FILE.npz",
                    help="keep the simulated walk here and reuse it when it exists")
    ap.add_argument("--fixture-s", type=float, default=100.0,
                    help="length of the periodic fixture check [s] (0: skip it)")
    args = ap.parse_args()
    ta = args.ambient_c
    run = simulated_walk(ta, args.cache)
    t, cur, t_w, t_h = run["time_s"], run["current_a"], run["winding_c"], run["housing_c"]
    names = [str(n) for n in run["joint_names"]]
    summary = json.loads(str(run["summary"]))
    robot = str(run["robot"])
    dt = float(t[1] - t[0])
    acts = load_actuators(robot_entry(robot).actuators_path)
    sampled = cur
    cur = np.sqrt(effective_square_current(t_w, t_h, dt, [acts[n].params.motor for n in names]))
    fall_s = summary["fall"]["time_s"] if summary["fell"] else math.inf
    steps = summary["steps"]
    print(f"{SCENARIO}: {len(steps)} footsteps planned; "
          + (f"fell at t = {fall_s:.3f} s ({summary['fall']['message']})" if summary["fell"]
             else "walked to the end"))
    s0, s1 = steps[0], steps[1]
    start, stop = s0["lift_off_s"], s1["lift_off_s"]
    if stop > fall_s:
        raise SystemExit("no full step before the fall: nothing to extrapolate")
    period = stop - start
    cyc = (t >= start - 1e-9) & (t < stop - 1e-9)
    print(f"cycle: footstep 0 ({s0['foot']} swing) t = {start:.3f}–{stop:.3f} s "
          f"({period:.2f} s: single then double support), {cyc.sum()} ticks of {dt * 1e3:.1f} ms;"
          " stride = this step + its mirror")
    ms_step = np.mean(cur[cyc] ** 2, axis=0)
    ms = {n: 0.5 * (ms_step[j] + ms_step[names.index(mirror(n))]) for j, n in enumerate(names)}
    # mirror check: the second step's single support (simulated before the fall) against the
    # first step's single support mirrored
    ss0 = (t >= start - 1e-9) & (t < s0["touchdown_s"] - 1e-9)
    ss1 = (t >= s1["lift_off_s"] - 1e-9) & (t < min(s1["touchdown_s"], fall_s) - 1e-9)
    if ss1.sum() == ss0.sum():
        ms0, ms1 = np.mean(cur[ss0] ** 2, axis=0), np.mean(cur[ss1] ** 2, axis=0)
        rel = [abs(ms1[names.index(mirror(n))] - ms0[j]) / max(ms0[j], 1e-12)
               for j, n in enumerate(names) if "knee" in n or "hip_roll" in n]
        print("mirror check (2nd step's single support vs 1st mirrored), mean square current "
              f"of knees and hip rolls: max relative difference {100 * max(rel):.1f} %")
        print("  I_rms [A] 1st step's single support / 2nd's of the mirror joint: " + ", ".join(
            f"{n} {math.sqrt(ms0[j]):.2f}/{math.sqrt(ms1[names.index(mirror(n))]):.2f}"
            for j, n in enumerate(names)))
    ratio = np.mean(sampled[cyc] ** 2, axis=0) / ms_step
    print("tick-sampled current's mean square / the thermal state's (this step): "
          + ", ".join(f"{n} {r:.2f}" for n, r in zip(names, ratio, strict=True)))
    # proof 1: the full simulation over the step against the duty cycle from the same state
    k0, k1 = np.flatnonzero(cyc)[[0, -1]]
    k1 += 1
    print("\nproof on the simulated step (MuJoCo's thermal state vs the equivalent duty "
          "cycle of this step, from the state at its start):")
    print(f"{'joint':18s} {'I_rms [A]':>9s} {'rise sim [K]':>12s} {'rise duty [K]':>13s} "
          f"{'diff [K]':>9s}")
    worst_proof = 0.0
    for j, n in enumerate(names):
        m = acts[n].params.motor
        x, _, _ = duty_cycle_temperature(m.thermal, m.resistance_ohm, ms_step[j], ta,
                                         (t_w[k0, j], t_h[k0, j]), t[k1] - t[k0])
        sim_rise, duty_rise = t_w[k1, j] - t_w[k0, j], x[0] - t_w[k0, j]
        worst_proof = max(worst_proof, abs(sim_rise - duty_rise) / max(sim_rise, 1e-9))
        if n.startswith("right") or "knee" in n:
            print(f"{n:18s} {math.sqrt(ms_step[j]):9.2f} {sim_rise:12.4f} {duty_rise:13.4f} "
                  f"{sim_rise - duty_rise:9.4f}")
    print(f"worst relative difference of the rise: {100 * worst_proof:.2f} %")
    # proof 2: 10 steps (5 strides) of the tick-by-tick stride current against the duty cycle
    print("\nproof on 10 steps: the network driven tick by tick by the stride's current "
          "(step + mirror, repeated 5 times) vs the equivalent duty cycle, from ambient:")
    worst = 0.0
    for j, n in enumerate(names):
        m = acts[n].params.motor
        stride = np.concatenate([cur[cyc, j], cur[cyc, names.index(mirror(n))]])
        x_tile = tiled_temperature(m.thermal, m.resistance_ohm, stride, dt, 5, ta, (ta, ta))
        x_duty, _, _ = duty_cycle_temperature(m.thermal, m.resistance_ohm, ms[n], ta,
                                              (ta, ta), 10 * period)
        worst = max(worst, abs(x_tile[0] - x_duty[0]) / max(x_tile[0] - ta, 1e-9))
        if "knee" in n:
            print(f"  {n}: T_w tick-by-tick {x_tile[0]:.3f} °C, duty cycle {x_duty[0]:.3f} °C")
    print(f"  worst relative difference of the rise, all joints: {100 * worst:.2f} %")
    if args.fixture_s > 0:
        fixture_check(ta, args.fixture_s)
    extrapolate("A: the first step (complete)", ms, acts, names, ta, period)
    if ss1.sum() > 0:
        ds0 = (t >= s0["touchdown_s"] - 1e-9) & (t < stop - 1e-9)
        late = np.concatenate([cur[ss1], cur[ds0][:, [names.index(mirror(n)) for n in names]]])
        ms_late = np.mean(late ** 2, axis=0)  # a right-swing step, in its own joints
        ms_b = {n: 0.5 * (ms_late[j] + ms_late[names.index(mirror(n))])
                for j, n in enumerate(names)}
        extrapolate("B: the second step's single support (its last before the fall) + the "
                    "first step's double support, mirrored", ms_b, acts, names, ta, period)

def fixture_check(ambient_c: float, duration_s: float) -> None:
    """Step 5 of the module docstring (the benchmark's private simulator, for the housing
    recorder)."""
    from rh2_sim.simulation import WindingTemperatureRecorder
    from rh2_sim.studies.benchmark import _simulate, thermal_fixture_params
    from rh2_sim.studies.gains import build_controllers, load_gains, load_identified_model
    from rh2_sim.studies.scenario import load_scenario as load_joint_scenario

    cond = ThermalConditions(ambient_c)
    sc = replace(load_joint_scenario("feasible"), duration_s=duration_s, pre_roll_s=0.0)
    params = thermal_fixture_params(cond)
    controllers = build_controllers(["pidff"], load_gains(sc.gains), load_identified_model())
    windings, housing = WindingTemperatureRecorder(), HousingRecorder()
    rec, _, _ = _simulate(sc, controllers, None, params, None, False, cond, (windings, housing))
    t, t_w, t_h = rec.time_s, windings.result()[:, :, 0], housing.result()
    dt = float(t[1] - t[0])
    motor = params.actuator.motor
    i2 = effective_square_current(t_w, t_h, dt, [motor])[:, 0]
    w = (t >= 1.0 - 1e-9) & (t < 2.0 - 1e-9)  # five periods of 0.2 s
    k0 = int(np.flatnonzero(t >= 2.0 - 1e-9)[0])
    x, _, _ = duty_cycle_temperature(motor.thermal, motor.resistance_ohm, float(i2[w].mean()),
                                     ambient_c, (t_w[k0, 0], t_h[k0, 0]), t[-1] - t[k0])
    sim = t_w[-1, 0]
    print(f"\nmethod check on a periodic full simulation (joint benchmark, feasible, pidff, "
          f"{duration_s:g} s = {duration_s / 0.2:.0f} periods of 0.2 s): duty cycle of "
          f"t = 1–2 s, I_rms {math.sqrt(i2[w].mean()):.3f} A, from the state at 2 s: T_w at "
          f"{t[-1]:.1f} s {x[0]:.3f} °C vs the simulation {sim:.3f} °C (rise "
          f"{sim - t_w[k0, 0]:.3f} K, difference {100 * (x[0] - sim) / (sim - t_w[k0, 0]):.2f} "
          f"% of it); the tick-sampled current would give I_rms "
          f"{math.sqrt(np.mean(rec.current_a[w, 0, 0] ** 2)):.3f} A")


def extrapolate(label, ms, acts, names, ta, period) -> None:
    """The duty-cycle table for the stride-mean square currents ``ms`` (joint → A²)."""
    print(f"\nextrapolation {label} (ambient {ta:g} °C, start at ambient, {period:.2f} s per "
          "step):")
    print(f"{'joint':18s} {'I_rms [A]':>9s} {'P@25°C [W]':>10s} "
          + " ".join(f"{f'T_w {n} st [°C]':>15s}" for n in STEPS)
          + f" {'steady [°C]':>11s} {'limit [°C]':>10s} {'steps to limit':>14s}")
    limiting = []
    for n in names[:6]:
        jn = n.split("_", 1)[1]
        m = acts[n].params.motor
        th = m.thermal
        temps = [duty_cycle_temperature(th, m.resistance_ohm, ms[n], ta, (ta, ta),
                                        k * period)[0][0] for k in STEPS]
        _, x_inf, a = duty_cycle_temperature(th, m.resistance_ohm, ms[n], ta, (ta, ta), 0.0)
        runaway = np.linalg.eigvals(a).real.max() >= 0
        steady = math.inf if runaway else x_inf[0]
        lim = th.max_winding_temperature_c
        if steady > lim:
            def over(ts, th=th, m=m, n=n, lim=lim):
                return duty_cycle_temperature(th, m.resistance_ohm, ms[n], ta, (ta, ta),
                                              ts)[0][0] - lim
            hi = 1.0
            while over(hi) < 0:
                hi *= 2
            t_lim = scipy.optimize.brentq(over, 0.0, hi, xtol=1e-6)
            to_limit = f"{t_lim / period:.0f} ({t_lim:.0f} s)"
            limiting.append((t_lim, jn, lim))
        else:
            to_limit = "never"
        print(f"{jn:18s} {math.sqrt(ms[n]):9.2f} {ms[n] * m.resistance_ohm:10.1f} "
              + " ".join(f"{x:15.1f}" for x in temps)
              + f" {steady:11.1f} {lim:10.0f} {to_limit:>14s}")
    if limiting:
        t_lim, jn, lim = min(limiting)
        print(f"limiting joint: {jn}: its winding reaches {lim:g} °C after "
              f"{t_lim / period:.0f} steps ({t_lim:.0f} s of walking)")
    else:
        print("no winding reaches its limit: the walk's duty cycle is continuous")

if __name__ == "__main__":
    main()
