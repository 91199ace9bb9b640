"""The Monte Carlo study's numerics (0.2 ms, Euler) against a finer reference.

The full convergence table (200 samples, 11 s each) is ``python scripts/bench.py --only
mc_steps`` (docs/performance.md §6); this is its short version on a few samples.
"""

import numpy as np
import pytest

from rh2_sim.errors import ConfigError
from rh2_sim.studies.joint_case_setup import controller_setup
from rh2_sim.studies.robustness.study import (
    STUDY_INTEGRATOR,
    STUDY_PHYSICS_STEP_S,
    McStudy,
    run_batch,
)
from rh2_sim.studies.scenario import load_scenario

RUN = dict(samples=4, batch_size=4, pre_roll_s=0.5, duration_s=1.5)
"""The study's controllers with its tuned gains, on short runs."""
J_TOT_REL_TOL = 0.05
"""Per-sample |J_tot − J_ref| / J_ref allowed at the study's numerics (the table's largest
over 200 samples of 11 s is 3.8 %)."""


def _j_tot(**numerics) -> np.ndarray:
    scenario = load_scenario("feasible")
    gains, model, _ = controller_setup(scenario, ("pidff", "ipid"))
    study = McStudy(**RUN, bus=scenario.bus, gains=gains, pidff_model=model, **numerics)
    return run_batch(study, 0).column("j_tot").to_numpy()


def test_study_numerics_stay_close_to_a_four_times_finer_implicit_step():
    study = _j_tot()
    reference = _j_tot(physics_step_s=STUDY_PHYSICS_STEP_S / 4, integrator="implicitfast")
    coarse = _j_tot(physics_step_s=STUDY_PHYSICS_STEP_S * 2)
    assert np.all(np.isfinite(study)) and np.all(np.isfinite(reference))
    err = np.abs(study - reference) / reference
    assert err.max() < J_TOT_REL_TOL
    # and the error shrinks with the step: twice the study's step is further off
    assert np.median(np.abs(coarse - reference) / reference) > np.median(err)


def test_the_defaults_are_the_documented_numerics():
    study = McStudy()
    assert (study.physics_step_s, study.integrator) == (2e-4, "euler")
    assert (STUDY_PHYSICS_STEP_S, STUDY_INTEGRATOR) == (2e-4, "euler")


@pytest.mark.parametrize("kw, text", [
    (dict(physics_step_s=7e-4), "physics_step_s = 0.0007 is invalid"),
    (dict(physics_step_s=0.0), "physics_step_s = 0.0 is invalid"),
    (dict(integrator="rk4"), "integrator = 'rk4' is invalid; allowed: implicitfast or euler"),
])
def test_bad_numerics_are_refused_with_one_line(kw, text):
    with pytest.raises(ConfigError, match=text.replace("(", r"\(").replace(".", r"\.")):
        McStudy(**kw)
