"""The DCM error under issue 13's model errors, with the stabilizer and without (replay).

One command::

    python scripts/dcm_model_errors.py [--gait gaits/walk_forward.toml]
        [--cases all,replay,stabilizer,...] [--set KEY=VALUE ...]
        [--start-s 0.6] [--stop-s 2.7]

Each case is one walk of the gait (i-PID, the scenario's seed, the plan computed once and
reused: the planner keeps the nominal model) under a ``[plant]`` variant, stopped at
``--stop-s`` (``run_walk(config, plan, stop_s=)``: the same ticks as the whole walk up to
there), with the stabilizer on or off. The DCM error of every case is the stabilizer's
estimate computed afterwards from the walk's recorded encoders, IMU and ankle F/T
(:func:`rh2_sim.balance.offline.estimated_errors`: for a stabilized walk exactly what the
stabilizer used, for a replay what it would have measured), over ``--start-s`` …
``--stop-s`` (simulation time; the plan starts after the 0.6 s settle). The table gives its
RMS (of the 2-D norm), max, per-axis mean and standard deviation and the ratio to the
replay of the same plant variant, plus the walk's fall-detector verdict and its largest
trunk tilt in the window (read afterwards from the recording, not used by anything).

Plant variants (issue 13's model errors and each one alone):
``errors`` payload 5 kg at (0.03, 0, 0.1) m + floor μ 0.6 + stiffness × 0.7;
``payload``, ``friction``, ``stiffness``: that one alone; ``nominal``: none.
Cases are ``<variant>-off`` (replay) and ``<variant>-on`` (stabilizer); the names
``replay`` and ``stabilizer`` are ``errors-off`` and ``errors-on`` (issue 13's two headline
rows), ``all`` every case. ``--set KEY=VALUE`` overrides a ``[stabilizer]`` key for the
``-on`` cases (repeatable; validated like the scenario file).

Prints one progress line per walk and the table. Bad options are refused in one line
(exit 2) before any simulation.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import tomllib
from dataclasses import replace

import numpy as np

VARIANTS: dict[str, dict] = {
    "errors": {"payload_kg": 5.0, "payload_offset_m": (0.03, 0.0, 0.1),
               "floor_friction": 0.6, "stiffness_scale": 0.7},
    "payload": {"payload_kg": 5.0, "payload_offset_m": (0.03, 0.0, 0.1)},
    "friction": {"floor_friction": 0.6},
    "stiffness": {"stiffness_scale": 0.7},
    "nominal": {},
}
"""``[plant]`` variants by name: issue 13's model errors together and one at a time."""
ALIASES = {"replay": ("errors-off",), "stabilizer": ("errors-on",),
           "all": tuple(f"{v}-{s}" for v in VARIANTS for s in ("off", "on"))}


# --- pure parts ---------------------------------------------------------------------

def dcm_statistics(time_s: np.ndarray, dcm_error_m: np.ndarray, start_s: float,
                   stop_s: float) -> dict[str, float]:
    """RMS and max of |e_ξ| (2-D norm) and per-axis mean and standard deviation [m] of the
    DCM error ``dcm_error_m`` (n, 2) over the ticks with ``start_s ≤ t ≤ stop_s``."""
    inside = (time_s >= start_s - 1e-9) & (time_s <= stop_s + 1e-9)
    e = np.asarray(dcm_error_m, dtype=float)[inside]
    if e.shape[0] == 0:
        raise ValueError(f"no tick in {start_s} … {stop_s} s")
    norm = np.hypot(e[:, 0], e[:, 1])
    mean, std = e.mean(axis=0), e.std(axis=0)
    return {"rms_m": float(np.sqrt(np.mean(norm ** 2))), "max_m": float(norm.max()),
            "mean_x_m": float(mean[0]), "mean_y_m": float(mean[1]),
            "std_x_m": float(std[0]), "std_y_m": float(std[1]), "n_ticks": int(e.shape[0])}


def parse_cases(text: str) -> tuple[str, ...]:
    """``--cases``: comma-separated case names or aliases, in order, without repeats."""
    allowed = ALIASES["all"]
    out: list[str] = []
    for name in (p.strip() for p in text.split(",")):
        names = ALIASES.get(name, (name,))
        for n in names:
            if n not in allowed:
                raise argparse.ArgumentTypeError(
                    f"--cases: {name!r} is not one of {', '.join((*ALIASES, *allowed))}")
            if n not in out:
                out.append(n)
    return tuple(out)


def parse_setting(text: str) -> tuple[str, object]:
    """``--set KEY=VALUE``: the value as TOML (a number, true/false, "a string")."""
    key, sep, value = text.partition("=")
    if not sep or not key.strip():
        raise argparse.ArgumentTypeError(f"--set: {text!r} is not KEY=VALUE")
    try:
        parsed = tomllib.loads(f"v = {value.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        raise argparse.ArgumentTypeError(
            f"--set: the value of {key.strip()!r}, {value.strip()!r}, is not a TOML value"
        ) from None
    return key.strip(), parsed


def table(rows: list[dict]) -> str:
    """The markdown table of the cases' statistics [mm], ratio to the same variant's
    replay (``-off``) where it was run."""
    replay = {r["variant"]: r["stats"]["rms_m"] for r in rows if not r["stabilizer"]}
    lines = ["| case | fell (detector) | max trunk tilt [deg] | DCM error RMS [mm] | max [mm] "
             "| mean x / y [mm] | std x / y [mm] | / replay (RMS) |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        s = r["stats"]
        base = replay.get(r["variant"])
        ratio = f"{s['rms_m'] / base:.2f}" if base else "—"
        lines.append(
            f"| {r['case']} | {r['fall']} | {r['max_tilt_deg']:.2f} | {s['rms_m'] * 1e3:.2f} "
            f"| {s['max_m'] * 1e3:.2f} | {s['mean_x_m'] * 1e3:.2f} / {s['mean_y_m'] * 1e3:.2f} "
            f"| {s['std_x_m'] * 1e3:.2f} / {s['std_y_m'] * 1e3:.2f} | {ratio} |")
    return "\n".join(lines)


# --- the walks ----------------------------------------------------------------------

def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog="dcm_model_errors.py",
        description="The stabilizer's estimated DCM error of a walk under issue 13's model "
                    "errors (and each alone), stabilizer on vs off (replay).")
    p.add_argument("--gait", default="gaits/walk_forward.toml", help="walk scenario")
    p.add_argument("--cases", type=parse_cases, default=parse_cases("replay,stabilizer"),
                   help="comma-separated: replay, stabilizer, all, or <variant>-on|off with "
                        f"variant in {', '.join(VARIANTS)} (default replay,stabilizer)")
    p.add_argument("--set", dest="settings", type=parse_setting, action="append", default=[],
                   metavar="KEY=VALUE", help="a [stabilizer] key for the -on cases")
    p.add_argument("--start-s", type=float, default=0.6, help="window start [s] (0.6)")
    p.add_argument("--stop-s", type=float, default=2.7,
                   help="window end and the walks' stop [s] (2.7)")
    args = p.parse_args(argv)
    for name in ("start_s", "stop_s"):
        v = getattr(args, name)
        if not (math.isfinite(v) and v >= 0):
            p.error(f"--{name.replace('_', '-')}: {v} is not a finite time >= 0 s")
    if not args.stop_s > args.start_s:
        p.error(f"--stop-s: {args.stop_s} must be after --start-s ({args.start_s})")
    return args


def _scenarios(args: argparse.Namespace):
    """(nominal scenario with the --set stabilizer keys, per-case scenario); raises the
    project's errors for a bad gait or key."""
    from rh2_sim.config import from_dict
    from rh2_sim.params.disturbances import PlantErrors
    from rh2_sim.params.stabilizer import StabilizerParams
    from rh2_sim.planning.scenario_loader import load_scenario

    scenario = load_scenario(args.gait)
    settings = dict(args.settings)
    from_dict(StabilizerParams, settings, "stabilizer")  # unknown keys, wrong types
    stab = replace(scenario.stabilizer, **settings)
    out = {}
    for case in args.cases:
        variant, _, mode = case.rpartition("-")
        plant = replace(scenario.plant, **{k: v for k, v in VARIANTS[variant].items()})
        PlantErrors(**{f: getattr(plant, f) for f in PlantErrors.__dataclass_fields__})
        out[case] = (variant, mode == "on",
                     replace(scenario, plant=plant,
                             stabilizer=stab if mode == "on" else scenario.stabilizer))
    return scenario, out


def run_case(scenario, plan, on: bool, stop_s: float):
    """One walk of ``scenario`` on ``plan``, stopped at ``stop_s``: (result, DCM error)."""
    from rh2_sim.balance.offline import estimated_errors
    from rh2_sim.walk import WalkConfig, run_walk

    result = run_walk(WalkConfig(scenario=scenario, stabilizer=on), plan, stop_s=stop_s)
    return result, estimated_errors(result)[1]


def fall_text(result) -> str:
    """The fall detector's verdict of ``result`` (its first flag), for the table."""
    from rh2_sim.walk import detect_fall
    from rh2_sim.walk.phases import stance_masks

    fall = detect_fall(result.time_s, result.bodies,
                       stance_masks(result.plan.gait, result.plan.phase[result.plan_index]))
    if result.diverged:
        return "diverged"
    return f"flagged at {fall.time_s:.4f} s" if fall.fell else "no"


def main(argv: list[str] | None = None) -> int:
    from rh2_sim.errors import Rh2SimError
    from rh2_sim.planning import plan_gait

    args = parse_args(argv)
    try:
        scenario, cases = _scenarios(args)
        t0 = time.perf_counter()
        plan = plan_gait(scenario)
    except Rh2SimError as exc:
        print(f"dcm_model_errors.py: error: {exc}", file=sys.stderr)
        return 2
    print(f"planned {args.gait} in {time.perf_counter() - t0:.1f} s; window "
          f"{args.start_s}–{args.stop_s} s", flush=True)
    rows = []
    for case, (variant, on, sc) in cases.items():
        t0 = time.perf_counter()
        result, dcm = run_case(sc, plan, on, args.stop_s)
        inside = (result.time_s >= args.start_s - 1e-9) & (result.time_s <= args.stop_s + 1e-9)
        rows.append({"case": case, "variant": variant, "stabilizer": on,
                     "stats": dcm_statistics(result.time_s, dcm, args.start_s, args.stop_s),
                     "fall": fall_text(result),
                     "max_tilt_deg": float(np.degrees(result.bodies.trunk_tilt_rad[inside].max()))})
        print(f"{case}: RMS {rows[-1]['stats']['rms_m'] * 1e3:.2f} mm "
              f"[{time.perf_counter() - t0:.1f} s]", flush=True)
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
