"""``rh2-sim plan``: plan a step (LIPM/ZMP CoM, swing foot, whole-body IK) into a run dir."""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from rh2_sim.commands.options import add_scenario

__all__ = ["add_arguments", "run"]

DEFAULT_SCENARIO = Path("gaits/acyclic_step.toml")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_scenario(parser, DEFAULT_SCENARIO, "scenario TOML file or shipped scenario name",
                 positional=True)
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
        help="run directory to write (default: runs/plan-<scenario>-<timestamp>)",
    )


def run(args: argparse.Namespace) -> int:
    from rh2_sim.commands.options import scenario_arg
    from rh2_sim.planning import load_scenario, plan_gait, plot_plan, scenario_to_toml
    from rh2_sim.planning.scenario_loader import resolve_scenario_path
    from rh2_sim.provenance import provenance
    from rh2_sim.run_directory import atomic_run_dir, check_destination, default_run_dir

    scenario = load_scenario(resolve_scenario_path(Path(scenario_arg(args))))
    out = check_destination(args.out or default_run_dir("plan", scenario.name))
    prov = provenance(getattr(args, "argv", None))
    start = time.perf_counter()
    plan = plan_gait(scenario)
    elapsed_s = time.perf_counter() - start
    summary = dict(plan.metadata)
    summary.update(
        n_samples=plan.n_samples,
        max_abs_qd_rad_per_s=dict(
            zip(plan.joint_names, map(float, abs(plan.qd_rad_per_s).max(0)), strict=True)
        ),
        provenance=prov,
        timing={"wall_time_s": elapsed_s},
    )
    with atomic_run_dir(out) as tmp:
        (tmp / "scenario.toml").write_text(scenario_to_toml(scenario), encoding="utf-8")
        plan.save(tmp / "plan.npz")
        plot_plan(plan, tmp / "plan.png")
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2) + "\n",
                                          encoding="utf-8")
    whole_body = summary.get("com_whole_body_zmp_passes", 0) > 0  # a walk: the body's ZMP
    margin = summary["zmp_margin_multibody_m" if whole_body else "zmp_margin_achieved_m"]
    print(
        f"planned {scenario.name}: {plan.n_samples} samples, "
        f"{'whole-body ' if whole_body else ''}ZMP margin {1e3 * margin:.1f} mm (required "
        f"{1e3 * summary['zmp_margin_required_m']:.1f} mm), IK error "
        f"{summary['ik_max_position_error_m']:.1e} m -> {out}"
    )
    return 0
