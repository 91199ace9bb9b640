"""Backlash sweep on the paper's step: which width breaks the sub-degree ankle?

Runs ``rh2-sim walk`` (the acyclic step, i-PID) once per backlash width b, with the
scenario's ``[plant] backlash_rad = b`` (added to every joint's actuators.toml width, 0
today), and prints the joints' maximum tracking errors in the maneuver window. A walk
takes ≈ 30–60 s on a two-core machine; the default sweep is 12 walks.

    python scripts/backlash_sweep.py                   # the default widths
    python scripts/backlash_sweep.py --widths 0 1e-3   # [rad]
    python scripts/backlash_sweep.py --json sweep.json
    python scripts/backlash_sweep.py --table1 --widths 0 1e-3   # Table 1 instead of the step

Results: docs/reproduction.md "Actuator physics: effects on Table 1 and the step".
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
STEP = ROOT / "gaits" / "acyclic_step.toml"
DEFAULT_WIDTHS_RAD = (0.0, 1e-4, 3e-4, 5e-4, 7e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2, 3e-2, 5e-2)
"""0; Harmonic Drive class (< 1 arcmin ≈ 3e-4 rad); worn or belt/spur stages (1e-3–1e-2)."""
ANKLES = ("left_ankle_pitch", "left_ankle_roll", "right_ankle_pitch", "right_ankle_roll")
SUB_DEGREE_DEG = 1.0


def walk_with_plant(plant: dict[str, float], workdir: Path, label: str) -> dict:
    """``rh2-sim walk`` on the acyclic step with ``[plant]`` = ``plant``; its summary.json
    (with ``"exit_code"``). The step's file must not already have a ``[plant]`` table."""
    text = STEP.read_text("utf-8")
    if "\n[plant]" in text:
        raise SystemExit(f"{STEP} already has a [plant] table")
    scenario = workdir / f"{label}.toml"
    body = "".join(f"{k} = {v!r}\n" for k, v in plant.items())
    scenario.write_text(f"{text}\n[plant]\n{body}", "utf-8")
    out = workdir / label
    env = {**os.environ,  # this checkout's package, not an installed one
           "PYTHONPATH": os.pathsep.join(filter(None, (str(ROOT), os.environ.get("PYTHONPATH"))))}
    proc = subprocess.run([sys.executable, "-m", "rh2_sim", "walk", "--scenario", str(scenario),
                           "--out", str(out), "--no-progress"],
                          capture_output=True, text=True, cwd=ROOT, env=env)
    if proc.returncode not in (0, 3) or not (out / "summary.json").exists():
        raise SystemExit(f"walk {label} failed ({proc.returncode}): {proc.stderr.strip()}")
    summary = json.loads((out / "summary.json").read_text("utf-8"))
    summary["exit_code"] = proc.returncode
    return summary


def row(summary: dict) -> dict:
    """The sweep's numbers of one walk: max |e| of the ankles, the knees and all joints
    [deg], the joint that has the largest, and whether the robot fell."""
    joints = summary["joints"]
    err = {n: j["max_abs_error_deg"] for n, j in joints.items()}
    worst = max(err, key=err.get)
    return {"fell": bool(summary["fell"]), "diverged": bool(summary["diverged"]),
            "fall": summary["fall"]["message"], "fall_time_s": summary["fall"]["time_s"],
            "ankle_max_deg": max(err[n] for n in ANKLES),
            "knee_max_deg": max(err["left_knee"], err["right_knee"]),
            "all_max_deg": err[worst], "worst_joint": worst,
            "ankle_rms_deg": max(joints[n]["rms_error_deg"] for n in ANKLES)}


def table1(width_rad: float) -> dict[str, tuple[float, float, float]]:
    """Controller → (mean|e|, max|e|, RMS e) [rad] of ``rh2-sim joint --scenario feasible``'s
    benchmark on Table 2's joint with backlash ``width_rad``."""
    from dataclasses import replace

    from rh2_sim.params import JointFixtureParams
    from rh2_sim.studies.benchmark import run_benchmark
    from rh2_sim.studies.scenario import load_scenario

    base = JointFixtureParams()
    params = replace(base, actuator=replace(base.actuator, backlash_rad=width_rad))
    result = run_benchmark(load_scenario("feasible"), params=params)
    return {n: (m.mean_abs_error_rad, m.max_abs_error_rad, m.rms_error_rad)
            for n, m in result.metrics.items()}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--widths", type=float, nargs="+", default=list(DEFAULT_WIDTHS_RAD),
                    metavar="RAD", help="backlash widths b [rad] (default: %(default)s)")
    ap.add_argument("--json", type=Path, default=None, help="also write the rows here")
    ap.add_argument("--table1", action="store_true",
                    help="Table 1 (feasible scenario, every controller) instead of the step")
    ap.add_argument("--keep", type=Path, default=None, metavar="DIR",
                    help="keep the walks' scenarios and run directories in DIR (a new "
                         "folder; default: a temporary one, removed)")
    args = ap.parse_args(argv)
    for b in args.widths:
        if not (math.isfinite(b) and b >= 0):
            print(f"--widths: {b!r} is invalid; allowed: finite numbers >= 0 [rad]",
                  file=sys.stderr)
            return 2
    if args.keep is not None and args.keep.exists():
        print(f"--keep: {args.keep} exists; allowed: a new folder", file=sys.stderr)
        return 2
    if args.table1:
        print("| b [rad] | controller | mean\\|e\\| [rad] | max\\|e\\| [rad] | RMS e [rad] |")
        print("|---|---|---|---|---|")
        for b in args.widths:
            for name, (mean, mx, rms) in table1(b).items():
                print(f"| {b:g} | {name} | {mean:.5f} | {mx:.5f} | {rms:.5f} |", flush=True)
        return 0
    rows = []
    print("| b [rad] | b [deg] | ankle max\\|e\\| [deg] | ankle RMS [deg] | knee max\\|e\\| "
          "[deg] | worst joint max\\|e\\| [deg] | fell |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        workdir = Path(tmp) if args.keep is None else args.keep
        workdir.mkdir(parents=True, exist_ok=True)
        for b in args.widths:
            r = {"backlash_rad": b, **row(walk_with_plant({"backlash_rad": b}, workdir,
                                                          f"b{b:g}"))}
            rows.append(r)
            fell = f"yes ({r['fall']})" if r["fell"] else "no"
            print(f"| {b:g} | {math.degrees(b):.3f} | {r['ankle_max_deg']:.3f} | "
                  f"{r['ankle_rms_deg']:.3f} | {r['knee_max_deg']:.3f} | "
                  f"{r['all_max_deg']:.3f} ({r['worst_joint']}) | "
                  f"{fell} |", flush=True)
    broken = [r["backlash_rad"] for r in rows
              if r["fell"] or r["ankle_max_deg"] >= SUB_DEGREE_DEG]
    print(f"smallest width with an ankle error >= {SUB_DEGREE_DEG:g} deg (or a fall): "
          + (f"{min(broken):g} rad" if broken else "none in the sweep"))
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2), "utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
