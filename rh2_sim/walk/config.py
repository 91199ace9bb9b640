"""What one walk simulation runs: scenario, controller, seed, clocks."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from rh2_sim.control import check_name
from rh2_sim.errors import ParameterError
from rh2_sim.params.thermal import ThermalConditions
from rh2_sim.physics_steps import WALK_PHYSICS_STEP_S
from rh2_sim.planning import Scenario
from rh2_sim.plant.drive import delay_steps
from rh2_sim.robot.registry import robot_entry

__all__ = ["WalkConfig"]


@dataclass(frozen=True)
class WalkConfig:
    """One closed-loop walk: the scenario's bus (``[bus]``: cycle, delays, encoder noise)
    and faults; the noise seed defaults to the scenario's."""

    scenario: Scenario = field(default_factory=Scenario)
    controller: str = ""
    """Joint controller on every joint (a registered ``rh2_sim.control`` name); ``""``
    (the default): the scenario's ``closed_loop.controller``."""
    noise_seed: int | None = None
    """Encoder-noise seed; ``None``: the scenario's ``closed_loop.noise_seed``."""
    physics_step_s: float = WALK_PHYSICS_STEP_S
    """MuJoCo step [s] (:data:`~rh2_sim.physics_steps.WALK_PHYSICS_STEP_S`, 0.2 ms, the
    model files' step; implicitfast)."""
    settle_s: float = 0.6
    """Extra standing before the plan starts [s], so the controllers settle: the springs
    start relaxed and take their gravity deflection in the first ticks. Simulated and
    reported (window ``settle`` of :attr:`rh2_sim.walk.WalkResult.phase_windows_s`; the
    other windows come from the plan's gait); a whole number of control cycles."""
    gains_path: Path | None = None
    """Per-joint gains file; ``None``: the robot's (``models/<robot>/gains.toml``)."""
    thermal: ThermalConditions | None = None
    """The winding-temperature model's conditions (ambient, initial temperature); ``None``
    (the default): the model is off, today's numbers (docs/plant.md)."""
    stabilizer: bool | None = None
    """Balance stabilizer on or off; ``None``: the scenario's (``[stabilizer] enabled``,
    by default on for a walk, off for the paper's ``[step]``)."""

    def __post_init__(self) -> None:
        if not self.controller:
            object.__setattr__(self, "controller", self.scenario.closed_loop.controller)
        check_name(self.controller)
        if self.noise_seed is not None and (not isinstance(self.noise_seed, int)
                                            or self.noise_seed < 0):
            raise ParameterError("noise_seed", self.noise_seed, "an integer >= 0 or None")
        if not 1e-5 <= self.physics_step_s <= 1e-3:
            raise ParameterError("physics_step_s", self.physics_step_s, "1e-5 .. 1e-3 s")
        bus = self.scenario.bus
        for name, value in (("bus.cycle_s", bus.cycle_s),
                            ("bus.sensor_delay_s", bus.sensor_delay_s),
                            ("bus.actuator_delay_s", bus.actuator_delay_s),
                            ("faults.sensor_jitter_s", self.scenario.faults.sensor_jitter_s)):
            delay_steps(name, value, self.physics_step_s)
        cycles = self.settle_s / self.scenario.timing.control_dt_s
        if self.settle_s < 0 or abs(cycles - round(cycles)) > 1e-6:
            raise ParameterError("settle_s", self.settle_s,
                                 "a whole number >= 0 of control cycles "
                                 f"({self.scenario.timing.control_dt_s:g} s)")
        robot = robot_entry(self.robot)
        spec = self.scenario.robot
        if not robot.owns_urdf(spec.urdf_path):  # the plan must be of the robot simulated
            raise ParameterError("robot.urdf_path", str(spec.urdf_path),
                                 f"robot {robot.name!r}'s generated URDF ({robot.urdf_path}) "
                                 "or a byte-identical copy: the walk simulates the robot "
                                 "named by robot.name (any URDF plans, only a registered "
                                 "robot walks)")
        missing = [n for n in robot.joint_names if n not in spec.joint_names]
        if missing:  # the walk drives every joint of the robot from the plan's columns
            raise ParameterError("robot.joint_names", list(spec.joint_names),
                                 f"names that include the {len(robot.joint_names)} leg joints "
                                 "the walk drives; missing: " + ", ".join(missing))
        object.__setattr__(self, "gains_path", Path(self.gains_path or robot.gains_path))
        if self.thermal is not None:
            _check_thermal(self.thermal, robot.actuators_path)
        if self.stabilizer is not None and not isinstance(self.stabilizer, bool):
            raise ParameterError("stabilizer", self.stabilizer, "True, False or None")
        if self.scenario.disturbances or not self.scenario.plant.nominal:
            from rh2_sim.walk.plant_errors import check_walk_plant  # builds the model

            check_walk_plant(self)

    @property
    def robot(self) -> str:
        """The robot the walk simulates: the scenario's ``robot.name`` (its MJCF,
        actuators and gains, :func:`rh2_sim.robot.robot_entry`)."""
        return self.scenario.robot.name

    @property
    def stabilizer_enabled(self) -> bool:
        """Whether the balance stabilizer runs (:attr:`stabilizer`)."""
        if self.stabilizer is not None:
            return self.stabilizer
        return self.scenario.stabilizer.enabled_for(self.scenario.kind)

    @property
    def seed(self) -> int:
        """The encoder-noise seed actually used."""
        return self.scenario.closed_loop.noise_seed if self.noise_seed is None \
            else self.noise_seed

    @property
    def settle_ticks(self) -> int:
        return round(self.settle_s / self.scenario.timing.control_dt_s)

    @property
    def duration_s(self) -> float:
        """Simulated time [s] of the scenario's own plan (:meth:`duration_for_s`)."""
        return self.duration_for_s(self.scenario.plan_duration_s)

    def duration_for_s(self, plan_duration_s: float) -> float:
        """Simulated time [s] of a plan lasting ``plan_duration_s`` [s]: settle + the whole
        plan (its last sample included)."""
        return self.settle_s + plan_duration_s + self.scenario.timing.control_dt_s


def _check_thermal(conditions: ThermalConditions, actuators_path: Path) -> None:
    """Every motor has thermal data, and every limit is above the ambient and the start
    (checked before any planning)."""
    from rh2_sim.robot import load_actuators

    if not isinstance(conditions, ThermalConditions):
        raise ParameterError("thermal", conditions, "a ThermalConditions or None")
    for name, act in load_actuators(actuators_path).items():
        if act.params.motor.thermal is None:
            raise ParameterError(f"{actuators_path}: {name} motor {act.motor_name!r} thermal",
                                 None, f"a [thermal.{act.motor_name}] table when the thermal "
                                       "model is on")
        conditions.check_limit(f"{actuators_path}: thermal.{act.motor_name}",
                               act.params.motor.thermal)
