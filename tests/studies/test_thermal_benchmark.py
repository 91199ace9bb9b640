"""The joint benchmark with the winding-temperature model on (issue 17)."""

from __future__ import annotations

from rh2_sim.params.thermal import ThermalConditions
from rh2_sim.studies.benchmark import run_benchmark
from rh2_sim.studies.scenario import load_scenario


def test_joint_benchmark_reports_each_controllers_winding():
    """``run_benchmark(thermal=…)``: Table 2's motor with RH-2's RE 35 thermal data; each
    controller's row heats from the start, and the summary carries the peaks and limit."""
    result = run_benchmark(load_scenario("feasible"), ["pid", "ipid"], duration_s=0.2,
                           pre_roll_s=0.0, thermal=ThermalConditions(ambient_c=30.0))
    s = result.summary()
    assert s["thermal"]["conditions"] == {"ambient_c": 30.0, "initial_temperature_c": 30.0}
    for name in ("pid", "ipid"):
        peak = s["controllers"][name]["peak_winding_temperature_c"]
        assert peak == s["thermal"]["joints"][name]["peak_winding_temperature_c"] > 30.0
        assert s["thermal"]["joints"][name]["max_winding_temperature_c"] == 155.0
    assert "thermal" not in run_benchmark(load_scenario("feasible"), ["pid"], duration_s=0.05,
                                          pre_roll_s=0.0).summary()
