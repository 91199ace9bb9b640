"""Check that a change to the walk's per-tick code leaves every recorded number unchanged.

    python scripts/walk_bit_identity.py --save BEFORE.npz [--controller ipid] [--stabilizer]
    python scripts/walk_bit_identity.py --compare BEFORE.npz [--controller ipid] [--stabilizer]
        [--scenario gaits/walk_forward.toml]

Runs the default walk (``gaits/acyclic_step.toml``, or ``--scenario``; the given controller,
seed 0) and saves,
or compares with ``np.array_equal`` (NaN equal to NaN), every array of its joint, body and
sensor recordings (and the stabilizer's, when on) plus the final MuJoCo state. Run
``--save`` on the code before the change and ``--compare`` after: the exit status is 1 and
the differing arrays are listed when any bit moved.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import fields, replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
from compare_runs import differing_arrays  # noqa: E402  (scripts/ is not a package)


def walk_arrays(controller: str, stabilizer: bool,
                scenario_path: Path = ROOT / "gaits" / "acyclic_step.toml"
                ) -> dict[str, np.ndarray]:
    """Every recorded array of one walk (default: the default walk), by a ``group.name``
    key."""
    from rh2_sim.planning import load_scenario, plan_gait
    from rh2_sim.walk import WalkConfig, run_walk

    scenario = load_scenario(scenario_path)
    if stabilizer:
        scenario = replace(scenario, stabilizer=replace(scenario.stabilizer, enabled=True))
    plan = plan_gait(scenario)
    result = run_walk(WalkConfig(scenario=scenario, controller=controller), plan)
    out = {f"joints.{f.name}": getattr(result.joints, f.name) for f in fields(result.joints)}
    out.update({f"bodies.{k}": v for k, v in result.bodies.arrays().items()})
    out.update({f"sensors.{k}": v for k, v in result.sensors.arrays().items()})
    if result.stabilizer is not None:
        out.update({f"stabilizer.{f.name}": getattr(result.stabilizer, f.name)
                    for f in fields(result.stabilizer)})
    d = result.legs.plant.data
    out.update({"final.qpos": d.qpos.copy(), "final.qvel": d.qvel.copy(),
                "final.act": d.act.copy(), "final.ctrl": d.ctrl.copy()})
    return {k: np.asarray(v) for k, v in out.items()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = ap.add_mutually_exclusive_group(required=True)
    group.add_argument("--save", type=Path, metavar="NPZ")
    group.add_argument("--compare", type=Path, metavar="NPZ")
    ap.add_argument("--controller", default="ipid")
    ap.add_argument("--stabilizer", action="store_true", help="the balance stabilizer on")
    ap.add_argument("--scenario", type=Path, default=ROOT / "gaits" / "acyclic_step.toml",
                    help="the walk's scenario (default: gaits/acyclic_step.toml)")
    args = ap.parse_args()
    arrays = walk_arrays(args.controller, args.stabilizer, args.scenario)
    if args.save is not None:
        np.savez(args.save, **arrays)
        print(f"{len(arrays)} arrays -> {args.save}")
        return 0
    before = dict(np.load(args.compare))
    differ = differing_arrays(before, arrays)
    for k in differ:
        print(f"DIFFERS: {k}")
    print(f"{len(arrays)} arrays compared: "
          + ("bit-identical" if not differ else f"{len(differ)} differ"))
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
