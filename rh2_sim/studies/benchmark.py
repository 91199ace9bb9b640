"""The single-joint benchmark (paper Sec. 4-5.1, Table 1): several controllers, one model.

Every controller drives its own copy of Table 2's nominal joint; all copies live in one
MuJoCo model (``build_fixture(n_sim=…)``) stepped together, with one encoder-noise
generator (``seed``) for all rows. The reference and load run from t = 0; the first
``pre_roll_s`` are the settling period (the paper's advice for the i-PID's initial
transient): simulated, recorded and reported with their own metrics, and excluded from the
Table 1 window ``[pre_roll_s, pre_roll_s + duration_s)``.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any, cast

import numpy as np

from rh2_sim.bus import BusTiming, EncoderNoise
from rh2_sim.control import JointController, SecondOrderModel, StackedController, check_name
from rh2_sim.control.registry import names as controller_names
from rh2_sim.control.registry import uses_model
from rh2_sim.errors import ConfigError
from rh2_sim.params import JointFixtureParams
from rh2_sim.params.thermal import ThermalConditions, ThermalParams
from rh2_sim.plant import build_fixture
from rh2_sim.simulation import (
    Recording,
    Sinusoid,
    SinusoidalLoad,
    VoltageDemandRecorder,
    WindingTemperatureRecorder,
    fault_generator,
    run_closed_loop,
)
from rh2_sim.studies.gains import build_controllers, load_gains, load_identified_model
from rh2_sim.studies.metrics import JointMetrics, joint_metrics
from rh2_sim.studies.scenario import JointScenario

__all__ = ["BenchmarkResult", "check_names", "run_benchmark", "simulate_rows",
           "simulate_rows_with_demand", "window_metrics"]


def check_names(names: Sequence[str]) -> tuple[str, ...]:
    """Validate controller names (ConfigError naming the bad one and the choices)."""
    for n in names:
        check_name(n)
    if len(set(names)) != len(names) or not names:
        raise ConfigError(f"controllers {list(names)!r}: give each name once, at least one")
    return tuple(names)


def simulate_rows(scenario: JointScenario, controllers: Sequence[JointController],
                  rows: Sequence[int] | None = None, *,
                  params: JointFixtureParams = JointFixtureParams(),
                  on_tick: Callable[[int, float], None] | None = None,
                  ) -> tuple[Recording, np.ndarray]:
    """Run ``pre_roll_s + duration_s`` of ``scenario`` with ``controllers`` stacked on the
    rows of one model; returns the recording (shape (n_tick, n_rows, 1)) and the runaway
    flags (n_rows,). Runaways are flagged, not raised."""
    rec, diverged, _ = _simulate(scenario, controllers, rows, params, on_tick, False)
    return rec, diverged


def simulate_rows_with_demand(scenario: JointScenario, controllers: Sequence[JointController],
                              rows: Sequence[int] | None = None, *,
                              params: JointFixtureParams = JointFixtureParams(),
                              ) -> tuple[Recording, np.ndarray, np.ndarray]:
    """:func:`simulate_rows` plus the driver's unclamped voltage demand V/E, shape
    (n_tick, n_rows, 1) (:class:`~rh2_sim.simulation.VoltageDemandRecorder`)."""
    return _simulate(scenario, controllers, rows, params, None, True)


def _simulate(scenario, controllers, rows, params, on_tick, with_demand, thermal=None,
              recorders=()):
    stack = StackedController(controllers, rows)
    if not scenario.encoder.ideal:  # the scenario's encoder counts on the fixture's joint
        params = replace(params, actuator=replace(params.actuator, encoder=scenario.encoder))
    plant = build_fixture(params, scenario.bus, n_sim=stack.n_rows, **(
        {} if thermal is None else {"thermal": thermal}))
    timing = BusTiming.build(scenario.bus, plant.shape, plant.model.opt.timestep)
    noise = EncoderNoise(scenario.bus.encoder_noise_rad, np.random.default_rng(scenario.seed))
    reference = Sinusoid(scenario.reference_amplitude_rad, scenario.reference_frequency_hz)
    load = SinusoidalLoad(scenario.load_amplitude_nm, scenario.load_frequency_hz, plant.shape)
    duration_s = scenario.pre_roll_s + scenario.duration_s
    demand = VoltageDemandRecorder() if with_demand else None
    rec, diverged = run_closed_loop(plant, stack, reference, timing, noise, duration_s,
                                    load=load, raise_on_divergence=False, on_tick=on_tick,
                                    fault_rng=fault_generator(scenario.seed),
                                    recorders=(() if demand is None else (demand,))
                                    + tuple(recorders))
    return rec, diverged[:, 0], None if demand is None else demand.result()


def window_metrics(rec: Recording, start_s: float, stop_s: float) -> list[JointMetrics]:
    """Table 1 metrics of every row over ``[start_s, stop_s)`` (control signal: u_m)."""
    w = rec.window(start_s, stop_s)
    dt = float(rec.time_s[1] - rec.time_s[0])
    return joint_metrics(w.error_rad[..., 0], w.voltage_modulation[..., 0], w.saturated[..., 0],
                         dt)


@dataclass(frozen=True)
class BenchmarkResult:
    """One benchmark run: row k of ``recording`` is controller ``names[k]``."""

    scenario: JointScenario
    names: tuple[str, ...]
    gains: Mapping[str, Mapping]
    """Gains actually used, per controller (all fields, defaults filled in)."""
    recording: Recording
    """Whole run, pre-roll included, shape (n_tick, n_controller, 1)."""
    metrics: Mapping[str, JointMetrics]
    """Table 1 window."""
    pre_roll_metrics: Mapping[str, JointMetrics]
    """Settling period [0, pre_roll_s) (empty if there is none)."""
    diverged: Mapping[str, bool]
    wall_time_s: float

    winding_temperature_c: np.ndarray | None = None
    """Winding temperature per tick and row [°C], (n_tick, n_controller); ``None``: the
    thermal model was off."""
    thermal_limit_c: float = float("nan")
    """The motor's winding limit [°C] (with the thermal model on)."""
    thermal_conditions: Mapping[str, float] | None = None
    """``ambient_c``, ``initial_temperature_c`` [°C] (with the thermal model on)."""

    def summary(self) -> dict:
        """JSON-ready summary (``controllers.<name>.<metric>``; with the thermal model on
        also ``controllers.<name>.peak_winding_temperature_c`` and ``thermal``)."""
        out = self._summary()
        temp = self.winding_temperature_c
        if temp is None:
            return out
        joints = {}
        for k, n in enumerate(self.names):
            peak = float(temp[:, k].max())
            out["controllers"][n]["peak_winding_temperature_c"] = peak
            joints[n] = {"peak_winding_temperature_c": peak,
                         "final_winding_temperature_c": float(temp[-1, k]),
                         "max_winding_temperature_c": self.thermal_limit_c,
                         "over_limit": peak > self.thermal_limit_c}
        return {**out, "thermal": {"conditions": self.thermal_conditions, "joints": joints}}

    def _summary(self) -> dict:
        s = self.scenario
        return {
            "scenario": s.name,
            "window_s": [s.pre_roll_s, s.pre_roll_s + s.duration_s],
            "control_signal": "u_m, the driver's voltage modulation V/E [-]",
            "controllers": {n: {**self.metrics[n].as_dict(), "diverged": self.diverged[n]}
                            for n in self.names},
            "pre_roll": {n: m.as_dict() for n, m in self.pre_roll_metrics.items()},
            "gains": {n: dict(g) for n, g in self.gains.items()},
            "timing": {"wall_time_s": self.wall_time_s},
        }


def run_benchmark(scenario: JointScenario, names: Sequence[str] | None = None, *,
                  gains: Mapping[str, Mapping] | None = None,
                  model: SecondOrderModel | None = None,
                  duration_s: float | None = None, pre_roll_s: float | None = None,
                  seed: int | None = None, params: JointFixtureParams = JointFixtureParams(),
                  on_tick: Callable[[int, float], None] | None = None,
                  thermal: ThermalConditions | None = None) -> BenchmarkResult:
    """Run the benchmark of ``scenario`` for controllers ``names`` (default: all registered).

    ``gains``: per-controller gains (default: the scenario's tuned-gains file);
    ``model``: PID+FF's model (default: the identified one in ``rh2_sim/data``);
    ``duration_s``, ``pre_roll_s``, ``seed`` override the scenario's. ``thermal``: the
    winding-temperature model on (default: off), with the thermal data of ``params``' motor
    or, when it has none, RH-2's RE 35 (``[thermal.re35_48v]``, Table 2's motor).
    """
    names = check_names(list(controller_names() if names is None else names))
    over: dict[str, Any] = {k: v for k, v in (("duration_s", duration_s),
                                              ("pre_roll_s", pre_roll_s), ("seed", seed))
                            if v is not None}
    scenario = replace(scenario, **over)
    gains = load_gains(scenario.gains) if gains is None else dict(gains)
    if model is None and uses_model(names):
        model = load_identified_model()
    controllers = build_controllers(names, gains, model)
    windings: tuple[WindingTemperatureRecorder, ...] = ()
    if thermal is not None:
        params = thermal_fixture_params(thermal, params)
        windings = (WindingTemperatureRecorder(),)
    t0 = time.perf_counter()
    if thermal is None:
        rec, diverged = simulate_rows(scenario, controllers, params=params, on_tick=on_tick)
    else:
        rec, diverged, _ = _simulate(scenario, controllers, None, params, on_tick, False,
                                     thermal, windings)
    wall = time.perf_counter() - t0
    p = scenario.pre_roll_s
    main = window_metrics(rec, p, p + scenario.duration_s)
    pre = window_metrics(rec, 0.0, p) if p >= 2 * scenario.bus.cycle_s else []
    from dataclasses import asdict
    return BenchmarkResult(
        scenario=scenario, names=names,
        gains={n: asdict(cast(Any, c).gains) for n, c in zip(names, controllers, strict=True)},
        recording=rec, metrics=dict(zip(names, main, strict=True)),
        pre_roll_metrics=dict(zip(names, pre, strict=False)),
        diverged={n: bool(d) for n, d in zip(names, diverged, strict=True)}, wall_time_s=wall,
        winding_temperature_c=None if thermal is None else windings[0].result()[:, :, 0],
        thermal_limit_c=(float("nan") if thermal is None
                         else _thermal_of(params).max_winding_temperature_c),
        thermal_conditions=None if thermal is None else {
            "ambient_c": float(thermal.ambient_c), "initial_temperature_c": thermal.start_c})


def thermal_fixture_params(thermal: ThermalConditions,
                           params: JointFixtureParams = JointFixtureParams()
                           ) -> JointFixtureParams:
    """``params`` with RH-2's RE 35 thermal data when its motor has none; raises a
    :class:`~rh2_sim.errors.ParameterError` when the winding limit is not above the
    ambient and the start of ``thermal`` (check it before any long work)."""
    if params.actuator.motor.thermal is None:
        from rh2_sim.robot import load_actuators

        re35 = next(a for a in load_actuators().values() if a.motor_name == "re35_48v")
        motor = replace(params.actuator.motor, thermal=re35.params.motor.thermal)
        params = replace(params, actuator=replace(params.actuator, motor=motor))
    thermal.check_limit("motor.thermal", _thermal_of(params))
    return params


def _thermal_of(params: JointFixtureParams) -> ThermalParams:
    """The fixture motor's thermal data (set by :func:`thermal_fixture_params`)."""
    data = params.actuator.motor.thermal
    if data is None:
        raise ConfigError("the joint fixture's motor has no thermal data")
    return data
