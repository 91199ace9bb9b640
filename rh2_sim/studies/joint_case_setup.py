"""Controller gains and PID+FF model for the robustness studies, from the benchmark's data.

The studies use the nominal tuned gains of the benchmark scenario
(:func:`rh2_sim.studies.gains.load_gains`) and the identified PID+FF model
(:func:`rh2_sim.studies.gains.load_identified_model`). Until those files exist (``rh2-sim
tune`` writes them) the controllers' documented defaults and the nominal model stand in,
and the returned note says so.
"""

from __future__ import annotations

from rh2_sim.control import SecondOrderModel
from rh2_sim.control.registry import uses_model
from rh2_sim.errors import ConfigError
from rh2_sim.studies.gains import MODEL_FILE, gains_path, load_gains, load_identified_model
from rh2_sim.studies.joint_case import Case
from rh2_sim.studies.scenario import JointScenario

__all__ = ["controller_setup", "scenario_case"]


def controller_setup(scenario: JointScenario, names
                     ) -> tuple[dict, SecondOrderModel | None, list[str]]:
    """``(gains, pidff_model, notes)`` for controllers ``names`` under ``scenario``."""
    notes = []
    gains: dict = {}
    if scenario.gains and gains_path(scenario.gains).is_file():
        gains = {n: g for n, g in load_gains(scenario.gains).items() if n in names}
        notes.append(f"gains: {gains_path(scenario.gains).name}")
    else:
        notes.append(f"gains: controller defaults (no tuned file {scenario.gains!r})")
    missing = [n for n in names if n not in gains]
    if gains and missing:
        notes.append(f"defaults for {', '.join(missing)} (not in the gains file)")
    model = None
    if uses_model(names):
        try:
            model = load_identified_model()
            notes.append(f"pidff model: {MODEL_FILE.name}")
        except ConfigError:
            notes.append("pidff model: nominal J_l/c stand-in (no identified model file)")
    return gains, model, notes


def scenario_case(scenario: JointScenario) -> Case:
    """The scenario's nominal case: Table 2 plant, its bus, reference and load."""
    return Case(bus=scenario.bus,
                reference_amplitude_rad=scenario.reference_amplitude_rad,
                reference_frequency_hz=scenario.reference_frequency_hz,
                load_amplitude_nm=scenario.load_amplitude_nm,
                load_frequency_hz=scenario.load_frequency_hz)
