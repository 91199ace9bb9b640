"""CLI: error paths are one line; a short run writes a complete run directory."""

import json

from rh2_sim.cli import main


def _err(capsys):
    return capsys.readouterr().err.strip()


def test_bad_controller(capsys):
    assert main(["joint", "--controller", "pid,ipd"]) == 2
    msg = _err(capsys)
    assert "ipd" in msg and "choose one of" in msg and len(msg.splitlines()) == 1


def test_bad_scenario_and_duration(capsys, tmp_path):
    assert main(["joint", "--scenario", "papr"]) == 2
    assert "did you mean 'paper'" in _err(capsys)
    assert main(["joint", "--duration", "-1"]) == 2
    assert "--duration" in _err(capsys)
    assert main(["tune", "--budget", "0"]) == 2
    assert "--budget" in _err(capsys)


def test_short_run_writes_run_directory(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["joint", "--controller", "pid,pidff", "--duration", "0.12", "--pre-roll",
                 "0.05", "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} == {"scenario.toml", "summary.json", "run.json",
                                              "arrays.npz", "fig5.png"}
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["controllers"]) == {"pid", "pidff"}
    assert not list(tmp_path.glob(".*partial"))
    assert main(["joint", "--out", str(out)]) == 2  # never overwrite a finished run


def test_joint_says_which_controllers_a_gains_file_leaves_on_defaults(tmp_path, capsys):
    gains = tmp_path / "only_hlpid.toml"
    gains.write_text("[hlpid]\nkp = 0.2\n")
    assert main(["joint", "--controller", "pid,hlpid", "--gains", str(gains), "--duration",
                 "0.05", "--pre-roll", "0", "--out", str(tmp_path / "run")]) == 0
    err = " ".join(capsys.readouterr().err.split())  # rich may wrap the long path
    assert "has no table for pid: package defaults" in err
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["gains"]["hlpid"]["kp"] == 0.2
