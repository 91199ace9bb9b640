"""Session-wide shared runs: the plans and the default walk several test files need.

A plan takes seconds and a whole walk more; the results are frozen dataclasses, and every
array here is made read-only, so a test that wrote into a shared result would fail
(ValueError) instead of changing what the next test sees.

- ``shipped_plan(path)``: ``(scenario, plan_gait(scenario))`` of a gait file, once per path.
- ``walk_gait_plan(robot)``: the same for a robot's ``walk_gait`` (``walk_scenario(robot)``).
- ``default_plan(scenario)``: the default step's plan for a :class:`Scenario` that differs
  from ``Scenario()`` only in what the planner never reads (sensors, bus, faults, pushes,
  plant errors, closed loop, description) — the plan ``run_walk`` would compute itself for
  it (:func:`rh2_sim.planning.plan_gait` reads the name, kind, step/walk/footsteps,
  timing, CoM and robot). Anything else is refused.
- ``two_step_plan``: the two-step gait on RH-2 (left, then right, each 0.10 m forward)
  that tests/walk/test_walk_gait.py walks as it is and tests/walk/test_walk_figures.py
  with a push.
- ``default_walk_result``: ``run_walk`` of ``gaits/acyclic_step.toml`` with the default
  :class:`WalkConfig` (the i-PID acceptance walk), whole.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from rh2_sim.planning import (
    Footstep,
    HumanoidModel,
    Scenario,
    gait_from_footsteps,
    load_scenario,
    plan_gait,
)
from rh2_sim.walk import WalkConfig, run_walk

REPO = Path(__file__).resolve().parents[1]
DEFAULT_GAIT = REPO / "gaits" / "acyclic_step.toml"
NOT_PLANNED = ("description", "closed_loop", "bus", "faults", "disturbances", "plant",
               "sensors")
"""Scenario fields :func:`plan_gait` does not read."""


def read_only(obj, _seen=None):
    """Make every NumPy array reachable through ``obj``'s dataclass fields, dicts, lists and
    tuples read-only; return ``obj``."""
    seen = set() if _seen is None else _seen
    if id(obj) in seen:
        return obj
    seen.add(id(obj))
    if isinstance(obj, np.ndarray):
        obj.flags.writeable = False
    elif dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        for f in dataclasses.fields(obj):
            read_only(getattr(obj, f.name), seen)
    elif isinstance(obj, dict):
        for v in obj.values():
            read_only(v, seen)
    elif isinstance(obj, list | tuple):
        for v in obj:
            read_only(v, seen)
    return obj


@pytest.fixture(scope="session")
def shipped_plan():
    """``shipped_plan(path) -> (scenario, plan)``: a gait file's scenario and plan, each
    file planned once per session (path relative to the repository or absolute)."""
    cache: dict[Path, tuple] = {}

    def get(path):
        key = (REPO / path).resolve()
        if key not in cache:
            scenario = load_scenario(key)
            cache[key] = (scenario, read_only(plan_gait(scenario)))
        return cache[key]

    return get


@pytest.fixture(scope="session")
def walk_gait_plan(shipped_plan):
    """``walk_gait_plan(robot) -> (walk_scenario(robot), its plan)``, once per session."""
    from rh2_sim.planning.robot_gaits import GAITS_DIR
    from rh2_sim.robot.registry import robot_entry

    return lambda robot: shipped_plan(GAITS_DIR / f"{robot_entry(robot).walk_gait}.toml")


@pytest.fixture(scope="session")
def default_plan(shipped_plan):
    """``default_plan(scenario) -> plan``: the default step's plan, for a ``scenario`` equal
    to ``Scenario()`` but for :data:`NOT_PLANNED` fields (``gaits/acyclic_step.toml`` is
    ``Scenario()`` with a description)."""
    file_scenario, plan = shipped_plan(DEFAULT_GAIT)
    blank = {name: getattr(Scenario(), name) for name in NOT_PLANNED}
    assert dataclasses.replace(file_scenario, **blank) == Scenario()

    def get(scenario: Scenario):
        assert dataclasses.replace(scenario, **blank) == Scenario(), (
            "default_plan is only the plan of the default step")
        return plan

    return get


@pytest.fixture(scope="session")
def default_walk_result(shipped_plan):
    """The whole default walk (``gaits/acyclic_step.toml``, default :class:`WalkConfig`)."""
    scenario, plan = shipped_plan(DEFAULT_GAIT)
    return read_only(run_walk(WalkConfig(scenario=scenario), plan))


@pytest.fixture(scope="session")
def two_step_plan():
    """``(scenario, plan)``: ``gaits/acyclic_step.toml`` and its plan of two footsteps, left
    lifting off at 0.7 s, right at 1.6 s, each 0.5 s long, 0.04 m high, 0.10 m forward,
    weight shift from 0.3 s, standing from 2.7 s, the gait ending at 3.0 s."""
    scenario = load_scenario(DEFAULT_GAIT)
    robot = HumanoidModel(scenario.robot)
    soles = robot.neutral_soles_m()
    steps = tuple(Footstep(foot, tuple(soles[foot] + [0.10, 0.0, 0.0]),
                           lift_off, 0.5, 0.04)
                  for foot, lift_off in (("left", 0.7), ("right", 1.6)))
    plan = plan_gait(scenario, robot, gait_from_footsteps(soles, steps, 0.3, 2.7, 3.0))
    return scenario, read_only(plan)
