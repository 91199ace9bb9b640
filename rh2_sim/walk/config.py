"""What one walk simulation runs: scenario, controller, seed, clocks."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from rh2_sim.control import CONTROLLER_NAMES
from rh2_sim.errors import ConfigError, ParameterError, did_you_mean
from rh2_sim.physics_steps import WALK_PHYSICS_STEP_S
from rh2_sim.planning import Scenario
from rh2_sim.plant.drive import delay_steps
from rh2_sim.robot import JOINT_NAMES
from rh2_sim.robot.robots import named_robot, robot_for_urdf

__all__ = ["WalkConfig"]


@dataclass(frozen=True)
class WalkConfig:
    """One closed-loop walk. Delays and the noise seed default to the scenario's."""

    scenario: Scenario = field(default_factory=Scenario)
    controller: str = "ipid"
    """Joint controller on every joint (``rh2_sim.control`` name)."""
    noise_seed: int | None = None
    """Encoder-noise seed; ``None``: the scenario's ``closed_loop.noise_seed``."""
    encoder_noise_rad: float = 5e-5
    """Encoder noise σ [rad] (``BusParams`` default)."""
    physics_step_s: float = WALK_PHYSICS_STEP_S
    """MuJoCo step [s] (:data:`~rh2_sim.physics_steps.WALK_PHYSICS_STEP_S`, 0.2 ms, the
    model files' step; implicitfast)."""
    settle_s: float = 0.6
    """Extra standing before the plan starts [s], so the controllers settle: the springs
    start relaxed and take their gravity deflection in the first ticks. Simulated and
    reported (phase ``settle``); a whole number of control cycles."""
    gains_path: Path | None = None
    """Per-joint gains file; ``None``: the robot's (``models/<robot>/gains.toml``)."""
    robot: str | None = None
    """Which legs to simulate (``"rh2"``, ``"talos"``); ``None``: the robot whose generated
    URDF the scenario plans on, RH-2 for any other URDF."""

    def __post_init__(self) -> None:
        if self.controller not in CONTROLLER_NAMES:
            raise ConfigError(f"unknown controller {self.controller!r}"
                              f"{did_you_mean(self.controller, CONTROLLER_NAMES)}; choose one "
                              f"of: {', '.join(CONTROLLER_NAMES)}")
        if self.noise_seed is not None and (not isinstance(self.noise_seed, int)
                                            or self.noise_seed < 0):
            raise ParameterError("noise_seed", self.noise_seed, "an integer >= 0 or None")
        if not self.encoder_noise_rad >= 0:
            raise ParameterError("encoder_noise_rad", self.encoder_noise_rad, ">= 0")
        if not 1e-5 <= self.physics_step_s <= 1e-3:
            raise ParameterError("physics_step_s", self.physics_step_s, "1e-5 .. 1e-3 s")
        cl, tm = self.scenario.closed_loop, self.scenario.timing
        for name, value in (("timing.control_dt_s", tm.control_dt_s),
                            ("closed_loop.sensor_delay_s", cl.sensor_delay_s),
                            ("closed_loop.actuator_delay_s", cl.actuator_delay_s),
                            ("faults.sensor_jitter_s", self.scenario.faults.sensor_jitter_s)):
            delay_steps(name, value, self.physics_step_s)
        cycles = self.settle_s / self.scenario.timing.control_dt_s
        if self.settle_s < 0 or abs(cycles - round(cycles)) > 1e-6:
            raise ParameterError("settle_s", self.settle_s,
                                 "a whole number >= 0 of control cycles "
                                 f"({self.scenario.timing.control_dt_s:g} s)")
        if self.robot is None:
            object.__setattr__(self, "robot",
                               robot_for_urdf(self.scenario.robot.urdf_path) or "rh2")
        robot = named_robot(self.robot)
        missing = [n for n in JOINT_NAMES if n not in self.scenario.robot.joint_names]
        if missing:  # the walk drives all 12 leg joints from the plan's columns
            raise ParameterError("robot.joint_names", list(self.scenario.robot.joint_names),
                                 "names that include the 12 leg joints the walk drives; "
                                 "missing: " + ", ".join(missing))
        object.__setattr__(self, "gains_path", Path(self.gains_path or robot.gains_path))

    @property
    def seed(self) -> int:
        """The encoder-noise seed actually used."""
        return self.scenario.closed_loop.noise_seed if self.noise_seed is None \
            else self.noise_seed

    @property
    def settle_ticks(self) -> int:
        return round(self.settle_s / self.scenario.timing.control_dt_s)

    @property
    def phase_windows_s(self) -> dict[str, tuple[float, float]]:
        """Simulation-time windows [s]: settle, pre_roll, maneuver (step start to t_f),
        final_double_support, post_roll."""
        tm = self.scenario.timing
        o = self.settle_s
        return {
            "settle": (0.0, o),
            "pre_roll": (o, o + tm.pre_roll_s),
            "maneuver": (o + tm.pre_roll_s, o + tm.touchdown_s),
            "final_double_support": (o + tm.touchdown_s,
                                     o + tm.touchdown_s + tm.final_double_support_s),
            "post_roll": (o + tm.touchdown_s + tm.final_double_support_s,
                          o + tm.duration_s + 1e-9),
        }

    @property
    def duration_s(self) -> float:
        """Simulated time [s]: settle + the whole plan (its last sample included)."""
        tm = self.scenario.timing
        return self.settle_s + tm.duration_s + tm.control_dt_s
