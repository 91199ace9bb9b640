"""The run directory of a walk, written atomically (:mod:`rh2_sim.run_directory`)."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from rh2_sim.npz_header import save_npz
from rh2_sim.planning import scenario_to_toml
from rh2_sim.provenance import provenance as take_provenance
from rh2_sim.run_directory import atomic_run_dir
from rh2_sim.walk.balance_figures import plot_balance, plot_footsteps
from rh2_sim.walk.bodies import BODY_ARRAYS
from rh2_sim.walk.figures import plot_fig8, plot_fig9
from rh2_sim.walk.metrics import foot_reference_m
from rh2_sim.walk.run import WalkResult
from rh2_sim.walk.sensors import SENSOR_ARRAYS, SENSOR_FRAMES, SIDES
from rh2_sim.walk.zmp import MEASURED_ZMP_ARRAY, measured_zmp_m

__all__ = ["NO_WALK_LOAD", "write_run", "write_run_dir"]

NO_WALK_LOAD = ("a walk applies no external torque to its links (always 0): the legs are "
                "loaded through MuJoCo's contacts, and the torque each joint transmits is "
                "spring_torque_nm")
"""Why a walk's ``joints.npz`` has no ``load_nm`` (its header's ``omitted``)."""


def write_run(result: WalkResult, summary: Mapping, out: Path, prefix: str = "",
              provenance: Mapping | None = None) -> None:
    """Write ``summary`` (with the ``provenance`` block, taken now if not given), arrays and
    figures of one run into the existing ``out``.

    Everything in ``summary.json`` is a function of the inputs and the seed except its
    run blocks ``provenance`` and ``timing`` (:data:`rh2_sim.provenance.RUN_BLOCKS`;
    tests/reliability/test_determinism).
    """
    result.joints.save(out / f"{prefix}joints.npz", controllers=[result.config.controller],
                       joints=result.legs.joint_names, omit={"load_nm": NO_WALK_LOAD})
    bodies = result.bodies
    save_npz(out / f"{prefix}bodies.npz",
             {"body_names": np.array(bodies.body_names),
              "left_sole_reference_m": foot_reference_m(result, "left"),
              "right_sole_reference_m": foot_reference_m(result, "right"),
              "com_reference_m": result.plan.com_m[result.plan_index], **bodies.arrays()},
             BODY_ARRAYS, {"body": bodies.body_names, "xyz": "xyz", "wxyz": "wxyz"})
    save_npz(out / f"{prefix}sensors.npz",
             {**result.sensors.arrays(), "zmp_m": measured_zmp_m(result)},
             {**SENSOR_ARRAYS, "zmp_m": MEASURED_ZMP_ARRAY},
             {"foot": list(SIDES), "xyz": "xyz", "wxyz": "wxyz", "xy": "xy",
              "frame": list(SENSOR_FRAMES)})
    summary = {**summary, "provenance": dict(provenance or take_provenance())}
    (out / f"{prefix}summary.json").write_text(json.dumps(summary, indent=2) + "\n",
                                               encoding="utf-8")
    plot_fig8(result, out / f"{prefix}fig8_joints.png")
    plot_fig9(result, out / f"{prefix}fig9_foot.png")
    plot_footsteps(result, out / f"{prefix}footsteps.png")
    plot_balance(result, out / f"{prefix}zmp_dcm_com.png")


def write_run_dir(out: Path, results: Mapping[str, tuple[WalkResult, Mapping]],
                  comparison: Mapping | None = None, provenance: Mapping | None = None) -> Path:
    """Write every run (one → files at top level; several → ``<controller>_`` prefixes)
    into ``out`` atomically (:func:`rh2_sim.run_directory.atomic_run_dir`: a temporary sibling of
    this run is filled, then renamed). ``provenance`` (default: taken now) goes into every
    summary and the comparison."""
    out = Path(out)
    provenance = dict(provenance or take_provenance())
    with atomic_run_dir(out) as tmp:
        first = next(iter(results.values()))[0]
        (tmp / "scenario.toml").write_text(scenario_to_toml(first.config.scenario),
                                           encoding="utf-8")
        first.plan.save(tmp / "plan.npz")
        single = len(results) == 1
        for name, (result, summary) in results.items():
            write_run(result, summary, tmp, "" if single else f"{name}_", provenance)
        if comparison is not None:
            comparison = {**comparison, "provenance": provenance}
            (tmp / "comparison.json").write_text(json.dumps(comparison, indent=2) + "\n",
                                                 encoding="utf-8")
    return out
