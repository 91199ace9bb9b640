"""One default physics step per use, each typed once (rh2_sim/physics_steps.py)."""

from __future__ import annotations

import argparse
import ast
import dataclasses
import re
from pathlib import Path

import rh2_sim
from rh2_sim.physics_steps import (
    BENCHMARK_PHYSICS_STEP_S,
    MC_PHYSICS_STEP_S,
    WALK_PHYSICS_STEP_S,
)

PACKAGE = Path(rh2_sim.__file__).parent


def test_the_default_steps_are_typed_only_in_physics_steps():
    found = []
    for path in PACKAGE.rglob("*.py"):
        if path.name == "physics_steps.py":
            continue
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Constant) and type(node.value) is float and node.value in (
                    WALK_PHYSICS_STEP_S, MC_PHYSICS_STEP_S):
                found.append(f"{path.relative_to(PACKAGE)}:{node.lineno}")
    assert not found, f"0.2 ms typed outside rh2_sim/physics_steps.py: {found}"


def test_every_use_defaults_to_its_constant():
    from rh2_sim.commands import montecarlo, walk
    from rh2_sim.plant import build_fixture
    from rh2_sim.studies.robustness.study import McStudy
    from rh2_sim.walk import WalkConfig

    assert WalkConfig().physics_step_s == WALK_PHYSICS_STEP_S
    study_default = {f.name: f.default for f in dataclasses.fields(McStudy)}["physics_step_s"]
    assert study_default == MC_PHYSICS_STEP_S
    assert build_fixture().model.opt.timestep == BENCHMARK_PHYSICS_STEP_S
    parser = argparse.ArgumentParser()
    walk.add_arguments(parser)
    assert parser.parse_args([]).physics_step == WALK_PHYSICS_STEP_S
    for module, value in ((walk, WALK_PHYSICS_STEP_S), (montecarlo, MC_PHYSICS_STEP_S)):
        parser = argparse.ArgumentParser()
        module.add_arguments(parser)
        text = parser.format_help()
        assert f"(default: {value:g})" in re.sub(r"\s+", " ", text), module.__name__


def test_the_shipped_model_files_use_the_walks_step():
    steps = {p.name: float(m.group(1)) for p in PACKAGE.rglob("*.xml")
             if (m := re.search(r'<option timestep="([^"]+)"', p.read_text(encoding="utf-8")))}
    assert steps and set(steps.values()) == {WALK_PHYSICS_STEP_S}, steps
