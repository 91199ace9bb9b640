"""The package ships the models and scenarios: complete, equal to the top-level copies, and
found without the source tree; resolved scenarios name them by ``package:`` references."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from rh2_sim.errors import ConfigError
from rh2_sim.planning import load_scenario, scenario_to_toml
from rh2_sim.resources import GAITS_DIR, RESOURCES_DIR, package_ref, resolve_path
from rh2_sim.resources.sync import sync_tree
from rh2_sim.robot.paths import URDF_PATH
from rh2_sim.robot.registry import robot_entry

REPO = Path(__file__).resolve().parents[1]
SHIPPED = ("models", "gaits")


def _files(root: Path) -> set[Path]:
    return {p.relative_to(root) for p in root.rglob("*")
            if p.is_file() and "__pycache__" not in p.parts and not p.name.startswith(".")}


@pytest.mark.parametrize("name", SHIPPED)
def test_package_copy_equals_the_top_level(name):
    top, shipped = REPO / name, RESOURCES_DIR / name
    assert RESOURCES_DIR == (REPO / "rh2_sim" / "resources").resolve()
    fix = "run: python scripts/sync_package_data.py"
    assert _files(top), f"no files under {top}"
    assert _files(shipped) == _files(top), fix
    for rel in sorted(_files(top)):
        assert (shipped / rel).read_bytes() == (top / rel).read_bytes(), f"{rel}: {fix}"


def test_pyproject_ships_every_package_file():
    patterns = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"]["rh2_sim"]
    package = REPO / "rh2_sim"
    matched = {p for pattern in patterns for p in package.glob(pattern) if p.is_file()}
    for name in SHIPPED:
        missing = {RESOURCES_DIR / name / r for r in _files(RESOURCES_DIR / name)} - matched
        assert not missing, f"not in [tool.setuptools.package-data]: {sorted(missing)}"


_LOOKUPS = """
import json, sys
from pathlib import Path
import rh2_sim
from rh2_sim.planning import load_scenario, scenario_to_toml
from rh2_sim.planning.scenario_loader import resolve_scenario_path
from rh2_sim.robot.registry import robot_entry
from rh2_sim.resources import GAITS_DIR
out = {"package": str(Path(rh2_sim.__file__).parent), "gaits": sorted(
    p.name for p in GAITS_DIR.glob("*.toml"))}
for name in ("rh2", "talos"):
    r = robot_entry(name)
    out[name] = [str(p) for p in (r.urdf_path, r.mjcf_path, r.actuators_path, r.gains_path)]
s = load_scenario(resolve_scenario_path("gaits/talos_step.toml"))
out["talos_urdf"] = str(s.robot.urdf_path)
out["talos_robot"] = s.robot.name if robot_entry(s.robot.name).owns_urdf(
    s.robot.urdf_path) else None
out["resolved"] = scenario_to_toml(s)
print(json.dumps(out))
"""


def test_paths_resolve_without_the_source_tree(tmp_path):
    """A copy of the package alone (as a wheel installs it), run from an empty directory."""
    import json

    site = tmp_path / "site"
    shutil.copytree(REPO / "rh2_sim", site / "rh2_sim",
                    ignore=shutil.ignore_patterns("__pycache__"))
    work = tmp_path / "work"
    work.mkdir()
    env = {**os.environ, "PYTHONPATH": str(site)}
    proc = subprocess.run([sys.executable, "-c", _LOOKUPS], cwd=work, env=env,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert Path(out["package"]) == site / "rh2_sim"
    assert out["gaits"] == sorted(p.name for p in (REPO / "gaits").glob("*.toml"))
    for name in ("rh2", "talos"):
        for path in map(Path, out[name]):
            assert path.is_relative_to(site) and path.is_file(), path
    assert Path(out["talos_urdf"]) == site / "rh2_sim/resources/models/talos/talos.urdf"
    assert out["talos_robot"] == "talos"
    assert 'urdf_path = "package:models/talos/talos.urdf"' in out["resolved"]


def test_resolved_scenario_works_from_another_directory(tmp_path, monkeypatch):
    s = load_scenario(REPO / "gaits" / "acyclic_step.toml")
    text = scenario_to_toml(s)
    assert 'urdf_path = "package:models/rh2/rh2.urdf"' in text
    run = tmp_path / "somewhere" / "run"
    run.mkdir(parents=True)
    (run / "scenario.toml").write_text(text)
    monkeypatch.chdir(tmp_path)
    assert load_scenario(run / "scenario.toml") == s
    assert s.robot.urdf_path == URDF_PATH and s.robot.name == "rh2"
    assert robot_entry("rh2").owns_urdf(URDF_PATH)


def test_user_urdf_is_relative_to_the_scenario_and_recorded_absolute(tmp_path, monkeypatch):
    user = tmp_path / "mine"
    (user / "robots").mkdir(parents=True)
    shutil.copy(REPO / "models/talos/talos.urdf", user / "robots" / "copy.urdf")
    (user / "step.toml").write_text('[robot]\nname = "talos"\nurdf_path = "robots/copy.urdf"\n')
    monkeypatch.chdir(tmp_path)  # not the scenario's directory
    s = load_scenario(user / "step.toml")
    assert s.robot.urdf_path == user / "robots" / "copy.urdf"
    assert f'urdf_path = "{user / "robots" / "copy.urdf"}"' in scenario_to_toml(s)
    # a byte-identical copy of the named robot's generated URDF walks that robot's legs
    assert robot_entry("talos").owns_urdf(s.robot.urdf_path)
    assert robot_entry("talos").owns_urdf(REPO / "models/talos/talos.urdf")
    assert not robot_entry("rh2").owns_urdf(s.robot.urdf_path)


def test_package_references():
    assert package_ref(GAITS_DIR / "acyclic_step.toml") == "package:gaits/acyclic_step.toml"
    assert package_ref(REPO / "gaits" / "acyclic_step.toml") is None
    assert resolve_path("package:models/rh2/rh2.urdf") == URDF_PATH
    for bad in ("package:", "package:../pyproject.toml", "package:/etc/passwd"):
        with pytest.raises(ConfigError, match="a package reference must be"):
            resolve_path(bad, field="robot.urdf_path")


def test_sync_copies_every_file_and_removes_orphans(tmp_path):
    src, dst = tmp_path / "models", tmp_path / "pkg" / "models"
    (src / "rh2" / "meshes").mkdir(parents=True)
    (src / "rh2" / "scene.xml").write_text("<mujoco/>")
    (src / "rh2" / "meshes" / "foot.stl").write_bytes(b"\x00\x01")
    (src / "rh2" / ".hidden").write_text("editor state")
    (dst / "old").mkdir(parents=True)
    (dst / "old" / "gone.toml").write_text("x = 1")
    changed = sync_tree(src, dst)
    assert _files(dst) == {Path("rh2/scene.xml"), Path("rh2/meshes/foot.stl")}
    assert (dst / "rh2/meshes/foot.stl").read_bytes() == b"\x00\x01"
    assert not (dst / "old").exists() and len(changed) == 3
    assert sync_tree(src, dst) == []
