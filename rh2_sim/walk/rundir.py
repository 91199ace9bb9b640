"""The run directory of a walk, written atomically (:mod:`rh2_sim.rundir`)."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from rh2_sim.planning import scenario_to_toml
from rh2_sim.rundir import atomic_run_dir
from rh2_sim.walk.figures import plot_fig8, plot_fig9
from rh2_sim.walk.metrics import foot_reference_m
from rh2_sim.walk.run import WalkResult

__all__ = ["write_run", "write_run_dir"]


def write_run(result: WalkResult, summary: Mapping, out: Path, prefix: str = "") -> None:
    """Write ``summary``, arrays and figures of one run into the existing ``out``.

    Everything in ``summary.json`` is a function of the inputs and the seed except its
    ``timing`` block (wall clock), which the issue's schema keeps there: two runs with the
    same inputs give the same file but for ``timing`` (tests/reliability/test_determinism).
    """
    result.joints.save(out / f"{prefix}joints.npz")
    np.savez_compressed(
        out / f"{prefix}bodies.npz", body_names=np.array(result.bodies.body_names),
        left_sole_reference_m=foot_reference_m(result, "left"),
        right_sole_reference_m=foot_reference_m(result, "right"),
        com_reference_m=result.plan.com_m[result.plan_index], **result.bodies.arrays())
    (out / f"{prefix}summary.json").write_text(json.dumps(dict(summary), indent=2) + "\n",
                                               encoding="utf-8")
    plot_fig8(result, out / f"{prefix}fig8_joints.png")
    plot_fig9(result, out / f"{prefix}fig9_foot.png")


def write_run_dir(out: Path, results: Mapping[str, tuple[WalkResult, Mapping]],
                  comparison: Mapping | None = None) -> Path:
    """Write every run (one → files at top level; several → ``<controller>_`` prefixes)
    into ``out`` atomically (:func:`rh2_sim.rundir.atomic_run_dir`: a temporary sibling of
    this run is filled, then renamed)."""
    out = Path(out)
    with atomic_run_dir(out) as tmp:
        first = next(iter(results.values()))[0]
        (tmp / "scenario.toml").write_text(scenario_to_toml(first.config.scenario),
                                           encoding="utf-8")
        first.plan.save(tmp / "plan.npz")
        single = len(results) == 1
        for name, (result, summary) in results.items():
            write_run(result, summary, tmp, "" if single else f"{name}_")
        if comparison is not None:
            (tmp / "comparison.json").write_text(json.dumps(comparison, indent=2) + "\n",
                                                 encoding="utf-8")
    return out
