"""Bus-fault study: tracking and standing under frame loss, jitter and an encoder outage.

One command: ``python scripts/fault_study.py [--out DIR] [--workers N]``. Two parts:

- **single joint** (``feasible`` scenario, every controller, its tuned gains): mean |e| over
  the Table 1 window for sensor frame loss {0, 1, 5, 20} % × sensor jitter {0, 1, 2} ms;
- **walk** (the paper's step, every controller, ``models/rh2/gains.toml``): did the robot
  stay up, and the worst joint error over the maneuver, with frame loss {0, 5, 20} % on both
  bus directions, and with a 50 ms outage of the stance ankle's (right ankle pitch) encoder
  in the middle of single support.

Each controller runs alone with the scenario's seed, so every controller sees the same fault
draws. Writes ``summary.json`` and ``tables.md`` into a run directory (atomic) and prints
the tables.
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

from rh2_sim.control import CONTROLLER_NAMES
from rh2_sim.provenance import provenance
from rh2_sim.run_directory import atomic_run_dir, check_destination

FRAME_LOSS = (0.0, 0.01, 0.05, 0.20)
"""Sensor frame-loss probabilities of the single-joint grid [-]."""
JITTER_S = (0.0, 0.001, 0.002)
"""Largest extra sensor delay of the single-joint grid [s]."""
WALK_FRAME_LOSS = (0.0, 0.05, 0.20)
"""Frame-loss probabilities of the walk, both directions [-]."""
OUTAGE_JOINT = "right_ankle_pitch"
"""The stance ankle of the paper's step (the left leg swings)."""
OUTAGE_DURATION_S = 0.05


def joint_case(controller: str, loss: float, jitter_s: float) -> dict:
    from rh2_sim.params import BusFaults
    from rh2_sim.studies.benchmark import run_benchmark
    from rh2_sim.studies.scenario import load_scenario

    sc = load_scenario("feasible")
    sc = replace(sc, bus=replace(sc.bus, faults=BusFaults(sensor_frame_loss=loss,
                                                          sensor_jitter_s=jitter_s)))
    r = run_benchmark(sc, [controller])
    rec = r.recording
    return {"controller": controller, "sensor_frame_loss": loss, "sensor_jitter_s": jitter_s,
            "mean_abs_error_rad": r.metrics[controller].mean_abs_error_rad,
            "max_abs_error_rad": r.metrics[controller].max_abs_error_rad,
            "saturation_fraction": r.metrics[controller].saturation_fraction,
            "diverged": r.diverged[controller],
            "held_fraction": float((~rec.sample_valid).mean())}


def walk_case(controller: str, loss: float, outage: bool) -> dict:

    from rh2_sim.planning import load_scenario, plan_gait
    from rh2_sim.planning.scenario import FaultsSpec
    from rh2_sim.planning.scenario_loader import GAITS_DIR
    from rh2_sim.walk import WalkConfig, run_walk
    from rh2_sim.walk.metrics import summarize

    sc = load_scenario(GAITS_DIR / "acyclic_step.toml")
    tm = sc.timing
    mid = round(tm.lift_off_s + 0.5 * tm.single_support_s - 0.5 * OUTAGE_DURATION_S, 6)
    faults = FaultsSpec(sensor_frame_loss=loss, command_frame_loss=loss,
                        encoder_outages_s=((mid, OUTAGE_DURATION_S),) if outage else (),
                        encoder_outage_joints=(OUTAGE_JOINT,) if outage else ())
    sc = replace(sc, faults=faults)
    plan = plan_gait(sc)
    s = summarize(run_walk(WalkConfig(scenario=sc, controller=controller), plan))
    worst = max(s["joints"].items(), key=lambda kv: kv[1]["max_abs_error_deg"])
    return {"controller": controller, "frame_loss": loss, "outage": outage,
            "outage_window_s": list(faults.encoder_outages_s[0]) if outage else None,
            "fell": s["fell"], "fall": s["fall"]["message"], "diverged": s["diverged"],
            "max_abs_error_deg": worst[1]["max_abs_error_deg"], "worst_joint": worst[0],
            "outage_joint_max_abs_error_deg": s["joints"][OUTAGE_JOINT]["max_abs_error_deg"],
            "held_samples_outage_joint": s["faults"]["held_samples"][OUTAGE_JOINT]}


def _run(job):
    kind, args = job
    return (joint_case if kind == "joint" else walk_case)(*args)


def joint_tables(rows: list[dict]) -> str:
    out = []
    for c in CONTROLLER_NAMES:
        out += [f"**{c}** — mean |e| [mrad] (feasible, Table 1 window)", "",
                "| sensor frame loss | " + " | ".join(f"jitter {1e3 * j:g} ms"
                                                    for j in JITTER_S) + " |",
                "|---|" + "---|" * len(JITTER_S)]
        for loss in FRAME_LOSS:
            cells = []
            for j in JITTER_S:
                r = next(r for r in rows if r["controller"] == c
                         and r["sensor_frame_loss"] == loss and r["sensor_jitter_s"] == j)
                cells.append(f"{1e3 * r['mean_abs_error_rad']:.2f}"
                             + (" (diverged)" if r["diverged"] else ""))
            out.append(f"| {100 * loss:g} % | " + " | ".join(cells) + " |")
        out.append("")
    return "\n".join(out)


def walk_table(rows: list[dict]) -> str:
    cols = [(loss, False) for loss in WALK_FRAME_LOSS] + [(0.0, True)]
    head = [f"frame loss {100 * loss:g} %" if not o else
            f"50 ms {OUTAGE_JOINT} outage" for loss, o in cols]
    out = ["| controller | " + " | ".join(head) + " |", "|---|" + "---|" * len(cols)]
    for c in CONTROLLER_NAMES:
        cells = []
        for loss, o in cols:
            r = next(r for r in rows if r["controller"] == c and r["frame_loss"] == loss
                     and r["outage"] == o)
            if r["fell"]:
                cells.append("FELL " + r["fall"].removeprefix("fell "))
            else:
                cells.append(f"standing; max \\|e\\| {r['max_abs_error_deg']:.2f}° "
                             f"({r['worst_joint']}), ankle "
                             f"{r['outage_joint_max_abs_error_deg']:.3f}°")
        out.append(f"| {c} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path,
                    default=Path("runs") / f"fault-study-{time.strftime('%Y%m%d-%H%M%S')}")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    out = check_destination(args.out)
    jobs = [("joint", (c, loss, j)) for c in CONTROLLER_NAMES for loss in FRAME_LOSS
            for j in JITTER_S]
    jobs += [("walk", (c, loss, False)) for c in CONTROLLER_NAMES for loss in WALK_FRAME_LOSS]
    jobs += [("walk", (c, 0.0, True)) for c in CONTROLLER_NAMES]
    prov = provenance()
    start = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as ex:
        results = list(ex.map(_run, jobs))
    wall = time.perf_counter() - start
    joint_rows = [r for (kind, _), r in zip(jobs, results, strict=True) if kind == "joint"]
    walk_rows = [r for (kind, _), r in zip(jobs, results, strict=True) if kind == "walk"]
    tables = (f"## Single joint\n\n{joint_tables(joint_rows)}\n## Walk\n\n"
              f"{walk_table(walk_rows)}")
    run_blocks = {"provenance": prov, "timing": {"wall_time_s": wall}}  # docs/outputs.md
    with atomic_run_dir(out) as tmp:
        (tmp / "summary.json").write_text(json.dumps(
            {"joint": joint_rows, "walk": walk_rows, **run_blocks}, indent=2) + "\n", "utf-8")
        (tmp / "tables.md").write_text(tables, "utf-8")
        (tmp / "run.json").write_text(json.dumps(run_blocks, indent=2) + "\n", "utf-8")
    print(tables)
    print(f"{len(jobs)} runs in {wall:.0f} s -> {out}")


if __name__ == "__main__":
    main()
