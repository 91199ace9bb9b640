"""``rh2-sim plan`` writes a complete run directory."""

from __future__ import annotations

import json
from pathlib import Path

from rh2_sim.cli import main
from rh2_sim.planning import GaitPlan

HERE = Path(__file__).resolve().parent


def test_plan_command_writes_run_directory(tmp_path, capsys):
    scenario = tmp_path / "step.toml"
    text = (HERE.parents[1] / "gaits" / "acyclic_step.toml").read_text(encoding="utf-8")
    scenario.write_text(text.replace("package:models/rh2/rh2.urdf", str(HERE / "biped_test.urdf")))
    out = tmp_path / "run"
    assert main(["plan", str(scenario), "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["zmp_margin_achieved_m"] >= summary["zmp_margin_required_m"]
    assert summary["ik_max_position_error_m"] < 1e-9
    assert GaitPlan.load(out / "plan.npz").n_samples == summary["n_samples"]
    assert (out / "plan.png").stat().st_size > 10_000
    assert "stride_m = 0.2" in (out / "scenario.toml").read_text()
    assert "ZMP margin" in capsys.readouterr().out


def test_plan_command_reports_bad_scenario(tmp_path, capsys):
    scenario = tmp_path / "bad.toml"
    scenario.write_text("[step]\nlift_hieght_m = 0.04\n")
    assert main(["plan", str(scenario), "--out", str(tmp_path / "run")]) == 2
    assert "did you mean 'lift_height_m'?" in capsys.readouterr().err


def test_plan_command_reports_a_walks_whole_body_margin(tmp_path, capsys):
    """A walk's QP holds the whole-body ZMP's margin (its cart-table ZMP moves to
    compensate the swing leg): the command prints that margin, not the cart-table one."""
    scenario = tmp_path / "walk.toml"
    scenario.write_text(f'[walk]\nsteps = 1\nstep_length_m = 0.10\n[robot]\nurdf_path = '
                        f'"{HERE / "biped_test.urdf"}"\n', encoding="utf-8")
    out = tmp_path / "run"
    assert main(["plan", str(scenario), "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["com_whole_body_zmp_passes"] >= 1
    printed = capsys.readouterr().out
    assert f"whole-body ZMP margin {1e3 * summary['zmp_margin_multibody_m']:.1f} mm" in printed
