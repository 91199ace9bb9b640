"""Winding temperature after 10, 50 and 200 steps of ``gaits/walk_forward.toml``, and the
joint that limits continuous walking (issue 17; docs/plant.md, "Winding temperature").

Usage: ``PYTHONPATH=. python scripts/thermal_walk.py [--ambient-c 25] [--cache FILE.npz]
[--cycle 2-5] [--fixture-s 100]``

1. Simulate the whole of ``walk_forward`` (10 footsteps) with the thermal model on
   (ambient = initial temperature), recording the current and the winding and housing
   temperatures per tick (with the thermal model off the replay is flagged by a 5 mm stance
   slip at t = 8.27 s, footstep 7; with it on it is not, max slip 2.2 mm).
2. Each joint's copper loss per tick, from the thermal state's energy balance
   P_k = C_w (T_w,k+1 − T_w,k)/Δt + (T_w,k − T_h,k)/R_th1 (MuJoCo heats at every physics
   step with the current of that step; the current recorded once per control tick is
   phase-locked to the driver's update and overstates the loss by up to 1.6×, so it is not
   used), as an effective mean square current i²_k = P_k / R(T_w,k).
   The walk's cycle is its steady steps ``--cycle FIRST-LAST`` (default footsteps 2–5,
   0-based: two whole strides after the start, before footstep 7), each joint's mean
   square current over them; each stride's and the left/right symmetry are printed.
3. The equivalent duty cycle: the two-body network driven by the constant mean square
   current, P = I² R_m (1 + α (T_w − T_ref)) — linear in the temperatures, solved in closed
   form (matrix exponential). Proven against the full simulation (MuJoCo's thermal state)
   over the cycle itself, over the simulated walk's whole strides from the cycle's start to
   the last footstep's lift-off (steps outside the cycle included), and over the whole
   10-footstep walk from ambient (start and stop included); and against the network driven
   by the cycle's tick-by-tick current repeated for 10 steps.
4. Extrapolate to 10, 50, 200 steps (left/right averaged: a stride loads each joint as its
   mirror); the time and steps to each winding's limit; steady state (or thermal runaway
   when α I² R_m (R_th1 + R_th2) ≥ 1).
5. The method on a long periodic full simulation: the joint benchmark (feasible, pidff,
   5 Hz reference + 15 Hz load: a 0.2 s period) for ``--fixture-s`` seconds with the
   thermal model on; the duty cycle taken from five periods after 1 s predicts the winding
   at the end, against MuJoCo's thermal state.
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
CYCLE = (2, 5)
"""Default duty cycle: footsteps 2–5 (0-based; two strides, t = 3.1–6.7 s), the walk's
steady steps after the start and before footstep 7, where the replay with the thermal model
off is flagged by a 5 mm stance slip at t = 8.27 s."""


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
    ap.add_argument("--cycle", default=f"{CYCLE[0]}-{CYCLE[1]}", metavar="FIRST-LAST",
                    help="footsteps (0-based, an even number of them: whole strides) whose "
                         "mean copper loss is the duty cycle")
    args = ap.parse_args()
    first, last = (int(x) for x in args.cycle.split("-"))
    if first < 0 or last < first or (last - first + 1) % 2:
        raise SystemExit(f"--cycle {args.cycle!r}: FIRST-LAST with an even number of "
                         "footsteps (whole strides)")
    ta = args.ambient_c
    run = simulated_walk(ta, args.cache)
    t, cur, t_w, t_h = run["time_s"], run["current_a"], run["winding_c"], run["housing_c"]
    names = [str(n) for n in run["joint_names"]]
    summary = json.loads(str(run["summary"]))
    robot = str(run["robot"])
    dt = float(t[1] - t[0])
    acts = load_actuators(robot_entry(robot).actuators_path)
    motors = [acts[n].params.motor for n in names]
    sampled = cur
    cur = np.sqrt(effective_square_current(t_w, t_h, dt, motors))
    fall_s = summary["fall"]["time_s"] if summary["fell"] else math.inf
    steps = summary["steps"]
    print(f"{SCENARIO}: {len(steps)} footsteps planned, simulated to t = {t[-1]:.2f} s; "
          + (f"fell at t = {fall_s:.3f} s ({summary['fall']['message']})" if summary["fell"]
             else "did not fall (max stance slip "
             + ", ".join(f"{k} {1e3 * v:.2f} mm" for k, v in
                         summary["fall"]["max_stance_slip_m"].items()) + ")"))
    if last + 1 >= len(steps):
        raise SystemExit(f"--cycle {args.cycle}: the walk has footsteps 0–{len(steps) - 1} "
                         "and the cycle must end at a later lift-off")
    lift = [s_["lift_off_s"] for s_ in steps]
    start, stop = lift[first], lift[last + 1]
    if stop > fall_s:
        raise SystemExit("the cycle ends after the fall: nothing to extrapolate")
    n_cycle = last - first + 1
    period = (stop - start) / n_cycle
    cyc = (t >= start - 1e-9) & (t < stop - 1e-9)
    print(f"cycle: footsteps {first}–{last} ({n_cycle // 2} strides, "
          f"{'/'.join(steps[k]['foot'] for k in range(first, last + 1))} swing), "
          f"t = {start:.3f}–{stop:.3f} s, {period:.2f} s per step, {cyc.sum()} ticks of "
          f"{dt * 1e3:.1f} ms")
    ms = dict(zip(names, np.mean(cur[cyc] ** 2, axis=0), strict=True))
    # steadiness: each stride of the cycle against the cycle's mean
    strides = [(lift[k], lift[k + 2]) for k in range(first, last + 1, 2)]
    for a, b in strides:
        w = (t >= a - 1e-9) & (t < b - 1e-9)
        ms_w = np.mean(cur[w] ** 2, axis=0)
        rel = [abs(ms_w[j] / ms[n] - 1) for j, n in enumerate(names) if ms[n] > 0.5]
        print(f"  stride t = {a:.2f}–{b:.2f} s: mean square current within "
              f"{100 * max(rel):.1f} % of the cycle's (joints above 0.7 A RMS)")
    sym = [abs(ms[n] / ms[mirror(n)] - 1) for n in names if ms[n] > 0.5]
    print(f"  left/right symmetry of the cycle: mirror joints within {100 * max(sym):.1f} %")
    ratio = np.mean(sampled[cyc] ** 2, axis=0) / np.array([ms[n] for n in names])
    print("tick-sampled current's mean square / the thermal state's (the cycle): "
          + ", ".join(f"{n} {r:.2f}" for n, r in zip(names, ratio, strict=True)))
    # proof 1: the full simulation over the cycle against the duty cycle from the same state
    k0, k1 = np.flatnonzero(cyc)[[0, -1]]
    k1 += 1
    proof("proof on the cycle (MuJoCo's thermal state vs the equivalent duty cycle of the "
          "cycle, from the state at its start):", ms, motors, names, ta, t, t_w, t_h, k0, k1)
    # proof 2: the simulated walk beyond the cycle: whole strides from the cycle's start
    # up to the last footstep's lift-off (that step and the final double support are the
    # stop; an odd number of steps would weigh one side's swing twice)
    end_step = first + 2 * ((len(steps) - 1 - first) // 2)
    k_end = int(np.searchsorted(t, lift[end_step] - 1e-9))
    if end_step > last + 1:
        proof(f"proof on the simulated walk from footstep {first}'s lift-off to footstep "
              f"{end_step}'s (t = {t[k0]:.2f}–{t[k_end]:.2f} s, {end_step - first} steps; "
              f"footsteps {last + 1}–{end_step - 1} are not in the cycle), MuJoCo vs the "
              "duty cycle:", ms, motors, names, ta, t, t_w, t_h, k0, k_end)
    k_all = int(np.searchsorted(t, lift[-1] + period - 1e-9))
    if k_all < t.size:
        proof(f"the whole simulated walk ({len(steps)} footsteps from ambient at t = 0 to "
              f"t = {t[k_all]:.2f} s, with its start and stop: lighter than walking on), "
              "MuJoCo vs the duty cycle:", ms, motors, names, ta, t, t_w, t_h, 0, k_all)
    # proof 3: 10 steps of the tick-by-tick cycle current against the duty cycle
    print("\nproof on 10 steps: the network driven tick by tick by the cycle's current "
          "(repeated to 10 steps) vs the equivalent duty cycle, from ambient:")
    worst = 0.0
    n10 = round(10 * period / dt)
    for j, n in enumerate(names):
        m = motors[j]
        x_tile = tiled_temperature(m.thermal, m.resistance_ohm, np.resize(cur[cyc, j], n10),
                                   dt, 1, ta, (ta, ta))
        x_duty, _, _ = duty_cycle_temperature(m.thermal, m.resistance_ohm, ms[n], ta,
                                              (ta, ta), n10 * dt)
        worst = max(worst, abs(x_tile[0] - x_duty[0]) / max(x_tile[0] - ta, 1e-9))
        if "knee" in n:
            print(f"  {n}: T_w tick-by-tick {x_tile[0]:.3f} °C, duty cycle {x_duty[0]:.3f} °C")
    print(f"  worst relative difference of the rise, all joints: {100 * worst:.2f} %")
    if args.fixture_s > 0:
        fixture_check(ta, args.fixture_s)
    stride_ms = {n: 0.5 * (ms[n] + ms[mirror(n)]) for n in names}
    extrapolate(f"of footsteps {first}–{last}, left/right averaged", stride_ms, acts, names,
                ta, period)


def proof(title, ms, motors, names, ta, t, t_w, t_h, k0, k1) -> None:
    """MuJoCo's winding rise from tick ``k0`` to ``k1`` against the duty cycle's from the
    same state (every joint; the worst relative difference)."""
    print("\n" + title)
    print(f"{'joint':18s} {'I_rms [A]':>9s} {'rise sim [K]':>12s} {'rise duty [K]':>13s} "
          f"{'diff [K]':>9s}")
    worst = 0.0
    for j, n in enumerate(names):
        m = motors[j]
        x, _, _ = duty_cycle_temperature(m.thermal, m.resistance_ohm, ms[n], ta,
                                         (t_w[k0, j], t_h[k0, j]), t[k1] - t[k0])
        sim_rise, duty_rise = t_w[k1, j] - t_w[k0, j], x[0] - t_w[k0, j]
        if sim_rise > 0.1:  # the relative figure of a joint that barely heats is noise
            worst = max(worst, abs(sim_rise - duty_rise) / sim_rise)
        print(f"{n:18s} {math.sqrt(ms[n]):9.2f} {sim_rise:12.4f} {duty_rise:13.4f} "
              f"{sim_rise - duty_rise:9.4f}")
    print(f"worst relative difference of the rise (joints rising > 0.1 K): {100 * worst:.2f} %")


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
