"""``rh2-sim tune``: a tuned result goes to a run directory and never silently replaces the
package's data; ``--install`` merges one controller's table into the existing gains file.

The package's data files are copies in the test's directory (``DATA_DIR``/``MODEL_FILE``
monkeypatched), the identification is replaced by the installed model (the experiment
itself is tested in tests/control), and the tuning (0.1 s objective window, a 0.05 s
budget) and its check (a 0.15 s scenario) are short, so one test runs in about a second.
"""

from __future__ import annotations

import math
import shutil
import stat
import tomllib
from pathlib import Path

import pytest

from rh2_sim.cli import main
from rh2_sim.errors import ConfigError
from rh2_sim.studies import autotune, identification
from rh2_sim.studies import gains as gains_files
from rh2_sim.studies.autotune import TuneSettings
from rh2_sim.studies.gains import load_gains, merge_gains_text

TINY = """name = "feasible"
gains = "feasible"
[reference]
amplitude_rad = 0.035
frequency_hz = 5.0
[load]
amplitude_nm = 25.0
frequency_hz = 15.0
[run]
duration_s = 0.1
pre_roll_s = 0.05
seed = 0
"""
"""The feasible scenario (same name, same gains file) with a 0.15 s check window."""
FAST = ["--budget", "0.05"]


@pytest.fixture
def pkg(tmp_path, monkeypatch):
    """Copies of the package's gains files and identified model; tune runs in tmp_path."""
    data = tmp_path / "pkg"
    shutil.copytree(gains_files.DATA_DIR / "gains", data / "gains")
    (data / "identified").mkdir()
    model_file = data / "identified" / "nominal_second_order.toml"
    shutil.copy(gains_files.MODEL_FILE, model_file)
    for p in (*(data / "gains").iterdir(), model_file):
        p.chmod(0o644)
    installed = gains_files.load_identified_model(gains_files.MODEL_FILE)
    monkeypatch.setattr(gains_files, "DATA_DIR", data)
    monkeypatch.setattr(gains_files, "MODEL_FILE", model_file)
    calls = []

    def identify(exp, bus):
        calls.append(bus)
        return installed, {"saturation_fraction": 0.0}
    monkeypatch.setattr(identification, "identify_nominal", identify)
    monkeypatch.setattr(autotune, "TuneSettings", lambda **kw: TuneSettings(
        pre_roll_s=0.0, duration_s=0.1, **kw))  # a 0.1 s objective window
    (tmp_path / "tiny.toml").write_text(TINY)
    monkeypatch.chdir(tmp_path)
    return data, calls


def _snapshot(data: Path) -> dict[str, tuple[bytes, int]]:
    return {str(p.relative_to(data)): (p.read_bytes(), stat.S_IMODE(p.stat().st_mode))
            for p in sorted(data.rglob("*")) if p.is_file()}


def _tune(*argv: str) -> int:
    return main(["tune", "--scenario", "tiny.toml", *FAST, *argv])


def test_tuning_one_controller_writes_a_run_directory_and_leaves_the_package(pkg, capsys):
    data, _ = pkg
    before = _snapshot(data)
    shipped = load_gains(data / "gains" / "feasible.toml")
    assert _tune("--controller", "ipid") == 0
    assert _snapshot(data) == before  # neither the gains nor the model, nor their modes
    (run,) = Path("runs").iterdir()
    assert run.name.startswith("tune-feasible-")
    assert {p.name for p in run.iterdir()} == {"gains.toml", "identified_model.toml",
                                              "run.json"}
    tuned = load_gains(run / "gains.toml")
    # every other controller keeps the shipped table, so `joint --gains` runs them as before
    assert set(tuned) == set(shipped)
    assert {n: g for n, g in tuned.items() if n != "ipid"} == \
        {n: g for n, g in shipped.items() if n != "ipid"}
    out = capsys.readouterr().out
    assert f"--gains {run / 'gains.toml'}" in out


def test_install_merges_one_controller_into_the_existing_file(pkg, tmp_path):
    data, _ = pkg
    path = data / "gains" / "feasible.toml"
    shipped, shipped_meta = load_gains(path), tomllib.loads(path.read_text())["meta"]
    model_before = (data / "identified" / "nominal_second_order.toml").read_bytes()
    assert _tune("--controller", "ipid", "--install", "--out", str(tmp_path / "run")) == 0
    installed = load_gains(path)
    run = load_gains(tmp_path / "run" / "gains.toml")
    assert installed == run
    for name in ("pid", "hlpid", "pidff", "ipid2", "adrc"):
        assert installed[name] == shipped[name]
    meta = tomllib.loads(path.read_text())["meta"]
    kept = {k: v for k, v in shipped_meta.items() if not k.startswith("ipid_")}
    assert {k: meta[k] for k in kept} == kept  # the untouched controllers' record
    assert meta["ipid_budget_s"] == 0.05 and meta["ipid_evaluations"] >= 1
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
    # ipid does not use the model: the package's model file is left alone
    assert (data / "identified" / "nominal_second_order.toml").read_bytes() == model_before


def test_existing_output_directory_is_refused_before_any_work(pkg, tmp_path, capsys):
    data, calls = pkg
    before = _snapshot(data)
    (tmp_path / "mine").mkdir()
    assert _tune("--controller", "adrc", "--out", str(tmp_path / "mine")) == 2
    err = capsys.readouterr().err.strip()
    assert "already holds a finished run" in err and len(err.splitlines()) == 1
    assert calls == [] and _snapshot(data) == before


def test_broken_gains_file_of_the_scenario_is_refused_before_any_work(pkg, capsys):
    data, calls = pkg
    (data / "gains" / "feasible.toml").write_text("[ipdi]\nkp = 1.0\n")
    assert _tune("--controller", "adrc") == 2
    assert "did you mean 'ipid'?" in capsys.readouterr().err
    assert calls == [] and not Path("runs").exists()


@pytest.mark.parametrize("budget", [math.inf, math.nan, -1.0, 0.0])
def test_budget_must_be_finite_and_positive(budget):
    with pytest.raises(ConfigError, match="budget_s = .* is invalid; allowed: a finite"):
        TuneSettings(budget_s=budget)


def test_merge_records_differing_settings_per_tuned_controller():
    base = merge_gains_text(None, {"meta": {"budget_s": 90.0, "hlpid_objective_rad": 0.03,
                                            "ipid_objective_rad": 0.04},
                                   "hlpid": {"kp": 0.1}, "ipid": {"alpha": 300.0}}, "old")
    new = {"meta": {"budget_s": 5.0, "ipid_objective_rad": 0.02}, "ipid": {"alpha": 400.0}}
    text = merge_gains_text(base, new, "new")
    raw = tomllib.loads(text)
    assert raw["meta"] == {"budget_s": 90.0, "hlpid_objective_rad": 0.03,
                           "ipid_objective_rad": 0.02, "ipid_budget_s": 5.0}
    assert raw["hlpid"] == {"kp": 0.1} and raw["ipid"] == {"alpha": 400.0}
    assert text.splitlines()[:2] == ["# old", "# new"]
    # merging again with the base's settings drops the per-controller record
    again = tomllib.loads(merge_gains_text(text, {"meta": {"budget_s": 90.0}, "ipid": {}},
                                           ""))
    assert "ipid_budget_s" not in again["meta"] and "ipid_objective_rad" not in again["meta"]
