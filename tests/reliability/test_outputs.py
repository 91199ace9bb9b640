"""Outputs that explain themselves (issue 15, items 11–12): every command's summary.json
(and run.json) carries a typed ``provenance`` block and a ``timing`` block; every array
file names its arrays' units and axes; a walk records the spring torque its table shows."""

from __future__ import annotations

import json
import platform
import re
import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from datetime import UTC, datetime, timedelta
from functools import partial
from pathlib import Path

import mujoco
import numpy as np
import pinocchio
import pyarrow.parquet as pq
import pytest

import rh2_sim
import rh2_sim.provenance as prov_mod
import rh2_sim.studies.domain as domain
import rh2_sim.studies.executor as executor
from rh2_sim.cli import main
from rh2_sim.npz_header import read_header
from rh2_sim.provenance import RUN_BLOCKS, git_commit, provenance
from rh2_sim.robot.actuators import load_actuators
from rh2_sim.simulation.recording import Recording

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
KEYS = {"rh2_sim_version", "git_commit", "argv", "python", "mujoco", "placo", "pinocchio",
        "numpy", "time_utc"}


def _check_provenance(block: dict, argv: list[str], started: datetime) -> None:
    assert set(block) == KEYS
    assert block["rh2_sim_version"] == rh2_sim.__version__
    assert block["git_commit"] is None or re.fullmatch(r"[0-9a-f]{40}", block["git_commit"])
    assert block["argv"] == ["rh2-sim", *argv]
    assert block["python"] == platform.python_version()
    assert block["mujoco"] == mujoco.__version__
    assert block["numpy"] == np.__version__
    assert block["pinocchio"] == pinocchio.__version__
    assert isinstance(block["placo"], str) and block["placo"]
    t = datetime.fromisoformat(block["time_utc"])
    assert t.utcoffset() == timedelta(0)
    assert started - timedelta(seconds=1) <= t <= datetime.now(UTC)


def _run(argv: list[str]) -> tuple[dict, datetime]:
    started = datetime.now(UTC)
    assert main(argv) in (0, 1)
    out = Path(argv[argv.index("--out") + 1])
    summary = json.loads((out / "summary.json").read_text())
    _check_provenance(summary["provenance"], argv, started)
    assert isinstance(summary["timing"]["wall_time_s"], float)
    assert summary["timing"]["wall_time_s"] > 0
    if (out / "run.json").exists():  # the run record: the same two blocks, nothing else
        assert json.loads((out / "run.json").read_text()) == {
            k: summary[k] for k in RUN_BLOCKS}
    return summary, started


def _check_npz(path: Path, labels: dict[str, list[str]] | None = None) -> dict:
    """Every member but ``header`` is described with a unit and one named axis per
    dimension; labelled axes have one label per entry."""
    head = read_header(path)
    assert head["format"] == "rh2-sim npz 1"
    with np.load(path, allow_pickle=False) as z:
        members = {k: z[k] for k in z.files if k != "header"}
    assert set(head["arrays"]) == set(members)
    for name, value in members.items():
        spec = head["arrays"][name]
        assert spec["unit"] and spec["description"]
        assert len(spec["axes"]) == value.ndim and spec["shape"] == list(value.shape)
        for axis, size in zip(spec["axes"], value.shape, strict=True):
            if axis in head["labels"]:
                assert len(head["labels"][axis]) == size, (name, axis)
    for axis, names in (labels or {}).items():
        assert head["labels"][axis] == list(names)
    return head


@pytest.fixture(scope="module")
def walk_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("walk") / "run"
    argv = ["walk", "--out", str(out)]
    summary, started = _run(argv)
    return out, summary, argv, started


def test_walk_summary_provenance_and_arrays(walk_run):
    out, summary, _, _ = walk_run
    assert set(summary["timing"]) == {"sim_time_s", "wall_time_s", "realtime_factor"}
    joints = list(summary["joints"])
    head = _check_npz(out / "joints.npz", {"joint": joints, "controller": ["ipid"]})
    assert head["arrays"]["spring_torque_nm"]["unit"] == "N·m"
    assert head["arrays"]["link_rad"]["axes"] == ["tick", "controller", "joint"]
    assert "load_nm" not in head["arrays"] and "spring_torque_nm" in head["omitted"]["load_nm"]
    bodies = _check_npz(out / "bodies.npz", {"xyz": ["x", "y", "z"]})
    assert bodies["arrays"]["body_position_m"]["unit"] == "m"
    plan = _check_npz(out / "plan.npz")
    assert plan["arrays"]["q_rad"]["unit"] == "rad"


def test_walk_writes_its_figures(walk_run):
    out = walk_run[0]
    for name in ("fig8_joints.png", "fig9_foot.png", "footsteps.png", "zmp_dcm_com.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name


SPRING_TOL = 0.025
"""|τ_fl − c(θ_m/N − θ_l)| allowed, as a fraction of the joint's peak |τ_fl|: the recorded
torque is one physics step older than the angles (MuJoCo's tendon lengths precede its
integration), so the angles are interpolated back one step; the error left is that of the
linear interpolation (< 1.7 % measured; 3.9 % without the step back)."""


def test_walk_spring_torque_is_recorded_and_is_what_the_table_shows(walk_run):
    out, summary, _, _ = walk_run
    rec = Recording.load(out / "joints.npz")
    names = read_header(out / "joints.npz")["labels"]["joint"]
    c = np.array([load_actuators()[n].params.stiffness_nm_per_rad for n in names])
    tau = rec.spring_torque_nm[:, 0]
    assert np.abs(tau).max(0).min() > 1.0  # every joint carries load [N·m]
    assert not rec.load_nm.any()  # and no external load: read back as zeros
    # τ_fl = c (θ_m/N − θ_l) from the recorded angles (motor_rad is θ_m/N), one physics
    # step (of the control cycle) back
    d = rec.motor_rad[:, 0] - rec.link_rad[:, 0]
    back = json.loads((out / "summary.json").read_text())["physics_step_s"] / float(
        rec.time_s[1] - rec.time_s[0])
    expected = c * (d[1:] - back * (d[1:] - d[:-1]))
    err = np.abs(tau[1:] - expected).max(0) / np.abs(tau).max(0)
    assert err.max() < SPRING_TOL, dict(zip(names, err.round(4), strict=True))
    # the table's column (summary "max_abs_spring_torque_nm") is this very array's peak
    lo, hi = summary["maneuver_window_s"]
    m = (rec.time_s >= lo - 1e-9) & (rec.time_s < hi - 1e-9)
    for j, name in enumerate(names):
        assert summary["joints"][name]["max_abs_spring_torque_nm"] == \
            float(np.abs(tau[m, j]).max())


def test_joint_summary_run_json_and_arrays(tmp_path, capsys):
    out = tmp_path / "run"
    summary, _ = _run(["joint", "--controller", "pid,pidff", "--duration", "0.05",
                       "--pre-roll", "0.02", "--out", str(out)])
    assert set(summary["timing"]) == {"wall_time_s"}
    head = _check_npz(out / "arrays.npz", {"controller": ["pid", "pidff"]})
    assert head["arrays"]["current_a"]["unit"] == "A"
    assert set(head["arrays"]) == set(Recording.__dataclass_fields__)


def test_plan_summary_provenance_and_arrays(tmp_path, capsys):
    scenario = tmp_path / "step.toml"
    text = (ROOT / "gaits" / "acyclic_step.toml").read_text(encoding="utf-8")
    urdf = ROOT / "tests" / "planning" / "biped_test.urdf"
    scenario.write_text(text.replace("../models/rh2/rh2.urdf", str(urdf)))
    out = tmp_path / "run"
    summary, _ = _run(["plan", str(scenario), "--out", str(out)])
    assert "planning_time_s" not in summary  # wall clock lives in `timing` alone
    head = _check_npz(out / "plan.npz")
    assert head["labels"]["joint"] == head["joint_names"]
    assert head["arrays"]["qd_rad_per_s"]["unit"] == "rad/s"


def test_montecarlo_summary_run_json_and_parquet_units(tmp_path, capsys):
    out = tmp_path / "run"
    summary, _ = _run(["montecarlo", "--samples", "2", "--batch-size", "2", "--duration",
                       "0.05", "--pre-roll", "0.02", "--workers", "1", "--controllers",
                       "pidff", "--out", str(out)])
    assert summary["timing"]["batches_run"] == 1 and summary["timing"]["batches_resumed"] == 0
    schema = pq.read_schema(out / "results.parquet")
    for field in schema:
        meta = field.metadata or {}
        assert meta.get(b"unit") and meta.get(b"description"), field.name
    assert schema.field("mean_abs_error_rad").metadata[b"unit"] == b"rad"
    assert schema.field("R_m").metadata[b"unit"] == "Ω".encode()


@contextmanager
def _threads(scheduler=None, workers=None):
    with ThreadPoolExecutor(1) as ex:
        yield ex


def test_domain_summary_and_run_json(tmp_path, monkeypatch, capsys):
    # the search logic on a synthetic domain, in threads: this checks the files, not physics
    monkeypatch.setattr(domain, "probe", lambda search, c, points: [0.5 <= f <= 2.0
                                                                      for _, f in points])
    monkeypatch.setattr(executor, "open_executor", _threads)
    out = tmp_path / "run"
    summary, _ = _run(["domain", "--controllers", "pidff", "--params", "J_l", "--rounds", "1",
                       "--points", "1", "--out", str(out)])
    assert set(summary["timing"]) == {"wall_time_s"}


def test_git_commit_is_this_checkout_head():
    expected = subprocess.run(["git", "-C", str(prov_mod.PACKAGE_DIR), "rev-parse", "HEAD"],
                              capture_output=True, text=True, check=False)
    head = expected.stdout.strip() if expected.returncode == 0 else None
    assert git_commit() == head


def test_git_commit_is_null_outside_a_checkout(tmp_path, monkeypatch, capsys):
    copy = tmp_path / "rh2_sim"
    shutil.copytree(prov_mod.PACKAGE_DIR, copy, ignore=shutil.ignore_patterns("__pycache__"))
    assert git_commit(copy) is None
    # inside someone else's repository, where the package's files are not tracked
    if shutil.which("git"):
        subprocess.run(["git", "init", "-q", str(tmp_path)], check=True)
        subprocess.run(["git", "-C", str(tmp_path), "-c", "user.name=t", "-c",
                        "user.email=t@t", "commit", "-q", "--allow-empty", "-m", "x"],
                       check=True)
        assert git_commit(copy) is None
    # a command run from such a copy records null
    monkeypatch.setattr(prov_mod, "PACKAGE_DIR", copy)
    summary, _ = _run(["joint", "--controller", "pid", "--duration", "0.02", "--pre-roll",
                       "0", "--out", str(tmp_path / "run")])
    assert summary["provenance"]["git_commit"] is None


def test_git_commit_is_null_without_git(monkeypatch):
    monkeypatch.setenv("PATH", "")
    assert git_commit() is None
    assert provenance(["x"])["git_commit"] is None


def test_tune_files_carry_provenance(tmp_path, monkeypatch, capsys):
    import rh2_sim.studies.identification as identification

    short = partial(identification.IdentificationExperiment, duration_s=2.0)
    monkeypatch.setattr(identification, "IdentificationExperiment", short)  # files, not fit
    started = datetime.now(UTC)
    out = tmp_path / "tune"
    argv = ["tune", "--identify-only", "--out", str(out)]
    assert main(argv) == 0
    model = out / "identified_model.toml"
    lines = [ln for ln in model.read_text().splitlines() if ln.startswith("# provenance: ")]
    assert len(lines) == 1
    _check_provenance(json.loads(lines[0].removeprefix("# provenance: ")), argv, started)
    run = json.loads((out / "run.json").read_text())
    assert set(run) == {"provenance", "timing"} and run["timing"]["wall_time_s"] > 0
    _check_provenance(run["provenance"], argv, started)
    from rh2_sim.studies.gains import load_identified_model

    assert load_identified_model(model).a1 > 0  # its reader is unchanged


def test_an_npz_header_refuses_arrays_it_cannot_describe(tmp_path):
    from rh2_sim.npz_header import ArraySpec, save_npz

    spec = {"a_m": ArraySpec("m", ("tick", "xyz"), "a position")}
    two_d = {"a_m": np.zeros((4, 3))}
    with pytest.raises(ValueError, match="without a unit"):
        save_npz(tmp_path / "x.npz", {**two_d, "b": np.zeros(4)}, spec, {})
    with pytest.raises(ValueError, match="dimensions"):
        save_npz(tmp_path / "x.npz", {"a_m": np.zeros(4)}, spec, {})
    with pytest.raises(ValueError, match="labels"):
        save_npz(tmp_path / "x.npz", two_d, spec, {"xyz": "xy"})
    assert not (tmp_path / "x.npz").exists()
    head = read_header(save_npz(tmp_path / "x.npz", two_d, spec, {"xyz": "xyz"}))
    assert head["arrays"]["a_m"] == {"unit": "m", "axes": ["tick", "xyz"], "shape": [4, 3],
                                     "dtype": "float64", "description": "a position"}
