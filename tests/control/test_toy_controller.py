"""Adding a controller is one module: a P-only controller defined and registered in this
file alone runs in ``rh2-sim joint`` and ``rh2-sim walk``, shows in every derived list
(help, gains classes, tuning spaces, figure colour, scenario check), and is gone again
after :func:`rh2_sim.control.registry.unregister` (docs/extending.md)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import pytest

from rh2_sim.cli import main
from rh2_sim.control import CONTROLLER_NAMES, GAINS_CLASSES, make_controller, registry
from rh2_sim.control.base import DriveCommand, Observation
from rh2_sim.control.feedback import FeedbackController, SetpointGains
from rh2_sim.control.limits import check_gain, saturate
from rh2_sim.control.spec import ControllerSpec
from rh2_sim.errors import ConfigError, ParameterError

BUILTIN = ("pid", "hlpid", "pidff", "ipid", "ipid2", "adrc")


@dataclass(frozen=True)
class ToyGains(SetpointGains):
    """P-only: ``v = θ_d(t + T_ca) + K_P e``."""

    kp: float = 0.05
    """K_P [-]."""
    setpoint_rate: str = "reference"

    def check(self) -> None:
        check_gain("kp", self.kp)


class ToyController(FeedbackController):
    """``v = θ_d(t + T_ca) + K_P (θ_d(t − T_sc) − θ_l)``, saturated."""

    name = "toy"
    gains_cls = ToyGains

    def step(self, obs: Observation) -> DriveCommand:
        g = self.gains
        ref = self.reference_actuated(obs)
        e = obs.ref_measured.position_rad - self.measurement(obs)
        v = saturate(ref + g.kp * e, ref, g.correction_limit_rad, g.position_limit_rad)
        return self.command(v, obs)


SPEC = ControllerSpec(
    name="toy", controller_cls=ToyController, gains_cls=ToyGains, color="black",
    description="P-only test controller", tuning_bounds={"kp": (0.001, 1.0)},
    leg_gains={"mode": "around_reference", "default": {"kp": 0.05}})


@pytest.fixture
def toy():
    registry.register(SPEC)
    try:
        yield SPEC
    finally:
        registry.unregister("toy")


def test_registered_toy_appears_in_every_derived_list(toy, capsys):
    from rh2_sim.planning.scenario import ClosedLoopSpec
    from rh2_sim.studies.figures import _color
    from rh2_sim.studies.tuning import GAIN_SPACES

    assert CONTROLLER_NAMES == (*BUILTIN, "toy")
    assert GAINS_CLASSES["toy"] is ToyGains
    assert GAIN_SPACES["toy"].bounds == {"kp": (0.001, 1.0)}
    assert _color("toy") == "black"
    assert ClosedLoopSpec(controller="toy").controller == "toy"
    assert make_controller("toy", {"kp": 0.1}).gains == ToyGains(kp=0.1)
    with pytest.raises(ParameterError, match="kp"):
        ToyGains(kp=-1.0)
    with pytest.raises(SystemExit):
        main(["joint", "--help"])
    help_text = " ".join(capsys.readouterr().out.split())
    assert "adrc, toy" in help_text and "toy: P-only test controller" in help_text
    with pytest.raises(ConfigError, match="already registered"):
        registry.register(SPEC)


def test_unregistered_toy_is_unknown_again():
    assert "toy" not in registry.names()
    assert tuple(CONTROLLER_NAMES) == BUILTIN
    with pytest.raises(ConfigError, match=r"unknown controller 'toy'; choose one of: pid"):
        make_controller("toy")


def test_toy_runs_in_joint(toy, tmp_path):
    out = tmp_path / "joint"
    assert main(["joint", "--controllers", "toy", "--duration", "0.05", "--pre-roll", "0",
                 "--out", str(out), "--no-progress"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert list(summary["controllers"]) == ["toy"]
    toy_row = summary["controllers"]["toy"]
    assert not toy_row["diverged"]
    assert 0.0 < toy_row["mean_abs_error_rad"] < math.inf
    assert summary["gains"]["toy"]["kp"] == 0.05


def test_toy_walks(toy, tmp_path):
    out = tmp_path / "walk"
    status = main(["walk", "--controllers", "toy", "--out", str(out), "--no-progress"])
    summary = json.loads((out / "summary.json").read_text())
    assert summary["controller"] == "toy"
    assert summary["controller_mode"] == "around_reference"  # the spec's default leg gains
    assert status == 0 and not summary["fell"], summary["fall"]["message"]


def test_the_example_of_docs_extending_registers_and_runs():
    import re
    from pathlib import Path

    import numpy as np

    from rh2_sim.control.base import Reference

    text = (Path(__file__).parents[2] / "docs" / "extending.md").read_text(encoding="utf-8")
    block = re.search(r"## Add a controller.*?```python\n(.*?)```", text, re.S).group(1)
    namespace: dict = {}
    exec(compile(block, "docs/extending.md", "exec"), namespace)  # noqa: S102
    registry.register(namespace["SPEC"])
    try:
        ctrl = make_controller("p")
        ctrl.reset((1, 2), 0.0024)
        ref = Reference(*(np.zeros((1, 2)) for _ in range(3)))
        obs = Observation(0.0, np.full((1, 2), 0.1), np.ones((1, 2), bool), ref, ref)
        np.testing.assert_allclose(ctrl.step(obs).position_rad, -0.05 * 0.1)
    finally:
        registry.unregister("p")
    assert "p" not in registry.names()


def test_the_walk_runs_the_scenarios_controller_unless_told_otherwise(capsys):
    from dataclasses import replace

    from rh2_sim.planning import load_scenario
    from rh2_sim.planning.scenario import ClosedLoopSpec
    from rh2_sim.walk import WalkConfig

    shipped = load_scenario("gaits/high_step_left.toml")
    assert WalkConfig(scenario=shipped).controller == shipped.closed_loop.controller == "ipid"
    adrc = replace(shipped, closed_loop=ClosedLoopSpec(controller="adrc"))  # once refused
    assert WalkConfig(scenario=adrc).controller == "adrc"
    assert WalkConfig(scenario=adrc, controller="hlpid").controller == "hlpid"
    with pytest.raises(SystemExit):
        main(["walk", "--help"])
    help_text = " ".join(capsys.readouterr().out.split())
    assert "(default: the scenario's closed_loop.controller)" in help_text
