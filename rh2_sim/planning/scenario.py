"""A walking scenario: what step to take, with which timing, on which robot.

Frozen dataclasses validated on construction; :func:`rh2_sim.planning.load_scenario` builds
them from a TOML file under ``gaits/``. Defaults are the paper's Sec. 5.2 step (RH-2: a
0.4 s double support, then a 0.5 s right-stance single support moving the left foot 0.20 m
forward with a 0.04 m apex).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import cast

from rh2_sim.config import to_dict
from rh2_sim.control import registry as controllers
from rh2_sim.errors import ParameterError, did_you_mean
from rh2_sim.params.bus import BusParams
from rh2_sim.params.disturbances import PlantErrors, Push
from rh2_sim.params.faults import BusFaults
from rh2_sim.params.sensors import SensorNoise
from rh2_sim.params.stabilizer import StabilizerParams
from rh2_sim.params.validation import (
    check_choice,
    check_nonnegative,
    check_positive,
    check_range,
)
from rh2_sim.resources import recorded_path
from rh2_sim.robot.registry import ROBOT_NAMES, robot_entry
from rh2_sim.user_inputs import check_name_list, check_path_text, check_run_name

__all__ = [
    "StepSpec",
    "WalkSpec",
    "FootstepSpec",
    "TimingSpec",
    "ComSpec",
    "RobotSpec",
    "ClosedLoopSpec",
    "FaultsSpec",
    "Scenario",
    "LEGS",
]

LEGS: tuple[str, ...] = ("left", "right")
"""Valid values of ``step.swing_leg``."""

_TIME_TOL_S = 1e-9


@dataclass(frozen=True)
class StepSpec:
    """The step itself."""

    stride_m: float = 0.20
    """Forward displacement of the swing foot [m] (paper: 20 cm in x)."""
    lift_height_m: float = 0.04
    """Apex height of the swing sole above the ground [m] (paper: 4 cm in z)."""
    swing_leg: str = "left"
    """Which leg swings (``"left"`` or ``"right"``); the other one is the stance leg."""

    def __post_init__(self) -> None:
        check_range("step.stride_m", self.stride_m, -0.5, 0.5)
        check_range("step.lift_height_m", self.lift_height_m, 0.0, 0.3)
        check_choice("step.swing_leg", self.swing_leg, LEGS)

    @property
    def stance_leg(self) -> str:
        """The leg that stays on the ground during single support."""
        return "right" if self.swing_leg == "left" else "left"


def _check_optional_duration(field: str, value: object) -> None:
    if value is not None:
        check_positive(field, value)


@dataclass(frozen=True)
class WalkSpec:
    """A generated walk (``[walk]``): ``steps`` single supports, each foothold
    ``step_length_m`` ahead of, ``step_width_m`` beside and ``turn_deg_per_step`` turned
    from the previous one's walking frame (:mod:`rh2_sim.planning.walk_gait`)."""

    steps: int = 10
    """Number of footsteps (each a single support) [-], 1 to 200; the last one closes the
    stance (lands beside the other foot, same heading) when ``steps >= 2``."""
    step_length_m: float = 0.15
    """Forward displacement between successive footholds [m] (in the walking frame)."""
    step_width_m: float = 0.0
    """Lateral drift of the walking frame per step [m] (+ left)."""
    turn_deg_per_step: float = 0.0
    """Heading change per step [deg] (+ left, about the vertical)."""
    first_swing_leg: str = "left"
    """The foot of the first footstep (``"left"`` or ``"right"``); the feet alternate."""
    lift_height_m: float = 0.04
    """Swing apex above the straight line between footholds [m]."""
    single_support_s: float | None = None
    """Swing duration of every step [s]; ``None``: ``[timing] single_support_s``."""
    double_support_s: float | None = None
    """Double support between successive steps [s]; ``None``: ``[timing]
    double_support_s`` (the first weight shift is always ``[timing]``'s)."""

    def __post_init__(self) -> None:
        if isinstance(self.steps, bool) or not isinstance(self.steps, int) \
                or not 1 <= self.steps <= 200:
            raise ParameterError("walk.steps", self.steps, "an integer in [1, 200]")
        check_range("walk.step_length_m", self.step_length_m, -1.0, 1.0)
        check_range("walk.step_width_m", self.step_width_m, -1.0, 1.0)
        check_range("walk.turn_deg_per_step", self.turn_deg_per_step, -90.0, 90.0)
        check_choice("walk.first_swing_leg", self.first_swing_leg, LEGS)
        check_range("walk.lift_height_m", self.lift_height_m, 0.0, 0.3)
        _check_optional_duration("walk.single_support_s", self.single_support_s)
        _check_optional_duration("walk.double_support_s", self.double_support_s)


@dataclass(frozen=True)
class FootstepSpec:
    """One explicit footstep (``[[footsteps]]``): ``foot`` lands with its sole frame at
    (``x_m``, ``y_m``) [m] on the ground, turned ``yaw_deg`` [deg] (+ left), in the start
    frame (origin on the ground midway between the initial soles, x forward)."""

    foot: str
    x_m: float
    y_m: float
    yaw_deg: float = 0.0
    single_support_s: float | None = None
    """This step's swing [s]; ``None``: ``[timing] single_support_s``."""
    double_support_s: float | None = None
    """The double support before this step's lift-off [s]; ``None``: ``[timing]
    double_support_s``."""
    lift_height_m: float | None = None
    """Swing apex [m]; ``None``: 0.04 m (``[walk]``'s default)."""

    def __post_init__(self) -> None:
        check_choice("footsteps.foot", self.foot, LEGS)
        check_range("footsteps.x_m", self.x_m, -100.0, 100.0)
        check_range("footsteps.y_m", self.y_m, -100.0, 100.0)
        check_range("footsteps.yaw_deg", self.yaw_deg, -360.0, 360.0)
        _check_optional_duration("footsteps.single_support_s", self.single_support_s)
        _check_optional_duration("footsteps.double_support_s", self.double_support_s)
        if self.lift_height_m is not None:
            check_range("footsteps.lift_height_m", self.lift_height_m, 0.0, 0.3)


@dataclass(frozen=True)
class TimingSpec:
    """Phase durations [s] and clocks [s].

    Phases in order: pre-roll (standing), double support (CoM moves over the stance foot),
    single support (swing), final double support (CoM moves to the centre of the new
    support), post-roll (standing). Durations must be whole multiples of
    ``planning_dt_s``.
    """

    pre_roll_s: float = 0.3
    double_support_s: float = 0.4
    single_support_s: float = 0.5
    final_double_support_s: float = 0.6
    post_roll_s: float = 0.3
    planning_dt_s: float = 0.01
    """Time step of the LIPM/ZMP planner [s] (10 ms, not 50 ms:
    docs/paper-readings.md §16)."""
    control_dt_s: float = 0.0024
    """Control clock on which the references are sampled [s] (paper: 2.4 ms CPU cycle).
    In a :class:`Scenario` always its bus cycle ``bus.cycle_s`` (set by the scenario; not a
    ``[timing]`` key of a scenario file)."""

    def __post_init__(self) -> None:
        check_range("timing.planning_dt_s", self.planning_dt_s, 1e-4, 0.1)
        check_range("timing.control_dt_s", self.control_dt_s, 1e-4, 0.1)
        for name in ("pre_roll_s", "final_double_support_s", "post_roll_s"):
            check_nonnegative(f"timing.{name}", getattr(self, name))
        check_positive("timing.double_support_s", self.double_support_s)
        check_positive("timing.single_support_s", self.single_support_s)
        if self.final_double_support_s <= 0.0:
            raise ParameterError(
                "timing.final_double_support_s",
                self.final_double_support_s,
                "a number > 0 (the CoM must move onto the new support before standing)",
            )
        for name in self.phase_names:
            value = getattr(self, f"{name}_s")
            steps = value / self.planning_dt_s
            if abs(steps - round(steps)) > 1e-6:
                raise ParameterError(
                    f"timing.{name}_s",
                    value,
                    f"a whole multiple of timing.planning_dt_s = {self.planning_dt_s:g} s",
                )

    @property
    def phase_names(self) -> tuple[str, ...]:
        """Phase labels in time order."""
        return (
            "pre_roll",
            "double_support",
            "single_support",
            "final_double_support",
            "post_roll",
        )

    @property
    def phase_starts_s(self) -> tuple[float, ...]:
        """Start time of each phase [s], same order as :attr:`phase_names`."""
        starts, t = [], 0.0
        for name in self.phase_names:
            starts.append(t)
            t += getattr(self, f"{name}_s")
        return tuple(starts)

    @property
    def duration_s(self) -> float:
        """Total duration of the plan [s]."""
        return math.fsum(getattr(self, f"{n}_s") for n in self.phase_names)

    @property
    def lift_off_s(self) -> float:
        """Time the swing foot leaves the ground [s]."""
        return self.pre_roll_s + self.double_support_s

    @property
    def touchdown_s(self) -> float:
        """Time the swing foot lands [s]."""
        return self.lift_off_s + self.single_support_s


@dataclass(frozen=True)
class ComSpec:
    """Centre-of-mass plan."""

    height_m: float = 0.70
    """Constant CoM height above the ground of the LIPM (cart-table) model [m]."""
    zmp_margin_m: float = 0.02
    """Required distance of the planned ZMP from the support polygon's edges [m]."""

    def __post_init__(self) -> None:
        check_range("com.height_m", self.height_m, 0.1, 3.0)
        check_range("com.zmp_margin_m", self.zmp_margin_m, 0.0, 0.1)


@dataclass(frozen=True)
class RobotSpec:
    """Which robot, and the names the planner needs; nothing RH-2 specific is hard-coded."""

    name: str = "rh2"
    """The registered robot (:data:`rh2_sim.robot.ROBOT_NAMES`, folder ``models/<name>``):
    the default URDF and joint names, and what the walk simulates (its MJCF, actuators,
    gains)."""
    urdf_path: Path = cast(Path, None)
    """URDF file (in a scenario file: ``package:models/<robot>/<robot>.urdf`` for a shipped
    model, or a path, relative ones from that file's directory; default (``None``): the
    named robot's generated URDF). Planning takes any URDF with the frames and joints below;
    the walk needs the named robot's."""
    trunk_frame: str = "trunk"
    left_sole_frame: str = "left_sole"
    right_sole_frame: str = "right_sole"
    sole_length_m: float = 0.22
    """Sole length along the sole frame's x axis [m]; the sole is centred on the frame."""
    sole_width_m: float = 0.12
    """Sole width along the sole frame's y axis [m]."""
    joint_names: tuple[str, ...] = cast(tuple[str, ...], None)
    """Order of the columns of the joint references; default (``None``): the named robot's
    joints."""

    def __post_init__(self) -> None:
        if self.name not in ROBOT_NAMES:
            raise ParameterError("robot.name", self.name, "a registered robot: "
                                 + ", ".join(ROBOT_NAMES) + did_you_mean(str(self.name),
                                                                         ROBOT_NAMES))
        entry = robot_entry(self.name)
        if self.urdf_path is None:
            object.__setattr__(self, "urdf_path", entry.urdf_path)
        object.__setattr__(self, "urdf_path", check_path_text("robot.urdf_path", self.urdf_path))
        if self.joint_names is None:
            object.__setattr__(self, "joint_names", entry.joint_names)
        object.__setattr__(self, "joint_names",
                           check_name_list("robot.joint_names", self.joint_names))
        check_range("robot.sole_length_m", self.sole_length_m, 0.01, 1.0)
        check_range("robot.sole_width_m", self.sole_width_m, 0.01, 1.0)
        for name in ("trunk_frame", "left_sole_frame", "right_sole_frame"):
            value = getattr(self, name)
            if not isinstance(value, str) or not value:
                raise ParameterError(f"robot.{name}", value, "a non-empty frame name")

    def sole_frame(self, leg: str) -> str:
        """Sole frame of ``leg`` (``"left"`` or ``"right"``)."""
        return self.left_sole_frame if leg == "left" else self.right_sole_frame


@dataclass(frozen=True)
class ClosedLoopSpec:
    """Settings of the closed-loop simulation of this step (validated, unused by planning);
    the bus timing and noise are the scenario's ``[bus]`` (:class:`BusParams`)."""

    controller: str = "ipid"
    """The walk's controller when ``rh2-sim walk`` is given no ``--controllers`` (a
    registered name, :mod:`rh2_sim.control.registry`); ``--controllers`` overrides it."""
    noise_seed: int = 0
    """Seed of the encoder-noise generator."""

    def __post_init__(self) -> None:
        check_choice("closed_loop.controller", self.controller, controllers.names())
        if isinstance(self.noise_seed, bool) or not isinstance(self.noise_seed, int):
            raise ParameterError("closed_loop.noise_seed", self.noise_seed, "an integer")
        if self.noise_seed < 0:
            raise ParameterError("closed_loop.noise_seed", self.noise_seed, "an integer >= 0")


@dataclass(frozen=True)
class FaultsSpec:
    """Bus and encoder faults of the closed loop (:class:`~rh2_sim.params.BusFaults`; none by
    default). Times are plan time [s] (0 = start of the plan's pre-roll, as in
    ``[timing]``); the fault draws come from a generator derived from the noise seed."""

    sensor_frame_loss: float = 0.0
    """Probability that one sensor → controller frame is lost [-], in [0, 0.999]."""
    command_frame_loss: float = 0.0
    """Probability that one controller → driver frame is lost [-], in [0, 0.999]."""
    sensor_jitter_s: float = 0.0
    """Largest extra sensor delay [s] (a whole number of physics steps)."""
    encoder_outages_s: tuple[tuple[float, float], ...] = ()
    """Windows ``[start_s, duration_s]`` (plan time) during which the encoders are out."""
    encoder_outage_joints: tuple[str, ...] = ()
    """Joints whose absolute encoder the outages hit (names); empty: every joint."""

    def __post_init__(self) -> None:
        outages = self.encoder_outages_s
        if not isinstance(outages, list | tuple) or not all(
                isinstance(w, list | tuple) for w in outages):
            raise ParameterError("faults.encoder_outages_s", outages,
                                 "a list of [start_s, duration_s] pairs")
        joints = self.encoder_outage_joints
        if not isinstance(joints, list | tuple) or not all(isinstance(j, str) for j in joints):
            raise ParameterError("faults.encoder_outage_joints", joints, "a list of joint names")
        object.__setattr__(self, "encoder_outages_s", tuple(tuple(w) for w in outages))
        object.__setattr__(self, "encoder_outage_joints", tuple(joints))
        faults = BusFaults(self.sensor_frame_loss, self.command_frame_loss,
                           self.sensor_jitter_s, self.encoder_outages_s)  # validates values
        object.__setattr__(self, "encoder_outages_s", faults.encoder_outages_s)

    def bus_faults(self, joint_names: tuple[str, ...], time_offset_s: float = 0.0) -> BusFaults:
        """The :class:`BusFaults` of a plant whose columns are ``joint_names``, outages
        shifted by ``time_offset_s`` [s] (simulation time = plan time + offset)."""
        names = list(joint_names)
        for j in self.encoder_outage_joints:
            if j not in names:
                raise ParameterError("faults.encoder_outage_joints", j,
                                     "joints of the robot: " + ", ".join(names)
                                     + did_you_mean(j, names))
        return BusFaults(
            sensor_frame_loss=self.sensor_frame_loss,
            command_frame_loss=self.command_frame_loss,
            sensor_jitter_s=self.sensor_jitter_s,
            encoder_outages_s=tuple((start + time_offset_s, dur)
                                    for start, dur in self.encoder_outages_s),
            encoder_outage_joints=tuple(names.index(j) for j in self.encoder_outage_joints))


@dataclass(frozen=True)
class Scenario:
    """A complete, validated walking scenario."""

    name: str = "acyclic_step"
    """Names the default run directory ``runs/<command>-<name>-<time>``: 1 to 64 of
    A-Z a-z 0-9 . _ -, not starting with '.' (:data:`rh2_sim.user_inputs.NAME_RULE`)."""
    description: str = ""
    step: StepSpec = field(default_factory=StepSpec)
    """The one step of a ``[step]`` scenario (ignored when :attr:`walk` or
    :attr:`footsteps` is given)."""
    walk: WalkSpec | None = None
    """A generated walk (``[walk]``), or ``None``."""
    footsteps: tuple[FootstepSpec, ...] = ()
    """An explicit footstep list (``[[footsteps]]``), or empty."""
    timing: TimingSpec = field(default_factory=TimingSpec)
    com: ComSpec = field(default_factory=ComSpec)
    robot: RobotSpec = field(default_factory=RobotSpec)
    closed_loop: ClosedLoopSpec = field(default_factory=ClosedLoopSpec)
    bus: BusParams = field(default_factory=BusParams)
    """Control cycle, delays and encoder noise of the closed loop (the same
    :class:`BusParams` as a joint scenario's ``[bus]``); its ``faults`` stay empty: a walk's
    faults are :attr:`faults` (joints by name, plan time)."""
    faults: FaultsSpec = field(default_factory=FaultsSpec)
    disturbances: tuple[Push, ...] = ()
    """Pushes on the simulated robot (``[[disturbances]]``; simulation time)."""
    plant: PlantErrors = field(default_factory=PlantErrors)
    """How the simulated robot differs from the planned one (``[plant]``)."""
    sensors: SensorNoise = field(default_factory=SensorNoise)
    """Noise of the IMU and ankle force/torque readings (``[sensors]``)."""
    stabilizer: StabilizerParams = field(default_factory=StabilizerParams)
    """The balance stabilizer's switch, gains and limits (``[stabilizer]``)."""

    def __post_init__(self) -> None:
        check_run_name("name", self.name)
        if not isinstance(self.disturbances, tuple) or not all(
                isinstance(p, Push) for p in self.disturbances):
            raise ParameterError("disturbances", self.disturbances, "a tuple of Push")
        check_range("bus.cycle_s", self.bus.cycle_s, 1e-4, 0.1)
        check_range("bus.sensor_delay_s", self.bus.sensor_delay_s, 0.0, 1.0)
        check_range("bus.actuator_delay_s", self.bus.actuator_delay_s, 0.0, 1.0)
        if self.bus.faults != BusFaults():
            raise ParameterError("bus.faults", self.bus.faults,
                                 "none: a walk's faults are its [faults] table (FaultsSpec)")
        if self.walk is not None and self.footsteps:
            raise ParameterError("footsteps", f"{len(self.footsteps)} footsteps",
                                 "none when [walk] is given (exactly one of [step], [walk], "
                                 "[[footsteps]])")
        object.__setattr__(self, "footsteps", tuple(self.footsteps))
        self._check_step_durations()
        if self.timing.control_dt_s != self.bus.cycle_s:  # the control clock is the bus's
            object.__setattr__(self, "timing",
                               replace(self.timing, control_dt_s=self.bus.cycle_s))

    @property
    def kind(self) -> str:
        """``"step"``, ``"walk"`` or ``"footsteps"``: which gait section the scenario has."""
        return "walk" if self.walk is not None else "footsteps" if self.footsteps else "step"

    def footstep_durations_s(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """(single supports, double supports before each lift-off) [s] of a ``[walk]`` or
        ``[[footsteps]]`` scenario, one per footstep: the walk's or step's own, else
        ``[timing]``'s (the first weight shift always ``[timing] double_support_s`` for a
        generated walk)."""
        t = self.timing
        if self.walk is not None:
            n, w = self.walk.steps, self.walk
            single = (w.single_support_s or t.single_support_s,) * n
            double = (t.double_support_s,) + (w.double_support_s or t.double_support_s,) * (n - 1)
            return single, double
        return (tuple(s.single_support_s or t.single_support_s for s in self.footsteps),
                tuple(s.double_support_s or t.double_support_s for s in self.footsteps))

    @property
    def plan_duration_s(self) -> float:
        """Duration of the scenario's plan [s]: ``[timing]``'s for a ``[step]``, else
        pre-roll + every footstep's double and single support + final double support +
        post-roll."""
        if self.kind == "step":
            return self.timing.duration_s
        single, double = self.footstep_durations_s()
        t = self.timing
        return math.fsum((t.pre_roll_s, *single, *double, t.final_double_support_s,
                          t.post_roll_s))

    def _check_step_durations(self) -> None:
        """Every walk or footstep duration a whole multiple of ``timing.planning_dt_s``."""
        rows = []
        if self.walk is not None:
            rows = [(f"walk.{n}", getattr(self.walk, n))
                    for n in ("single_support_s", "double_support_s")]
        for k, s in enumerate(self.footsteps):
            rows += [(f"footsteps[{k}].{n}", getattr(s, n))
                     for n in ("single_support_s", "double_support_s")]
        dt = self.timing.planning_dt_s
        for name, value in rows:
            if value is not None and abs(value / dt - round(value / dt)) > 1e-6:
                raise ParameterError(name, value,
                                     f"a whole multiple of timing.planning_dt_s = {dt:g} s")

    def to_dict(self) -> dict:
        """Plain nested dict of the scenario file's keys, e.g. for a resolved TOML/JSON
        copy; the URDF as a ``package:`` reference if shipped, else as an absolute path
        (valid from anywhere)."""
        out = to_dict(self)
        out["robot"]["urdf_path"] = recorded_path(self.robot.urdf_path)
        del out["timing"]["control_dt_s"]  # = bus.cycle_s
        del out["bus"]["faults"]  # always none; the walk's are [faults]
        if not self.disturbances:  # written as [[disturbances]] tables when there are some
            del out["disturbances"]
        if self.kind != "step":  # exactly one gait section
            del out["step"]
        if not self.footsteps:
            del out["footsteps"]
        if self.stabilizer == StabilizerParams():  # written when the scenario sets it
            del out["stabilizer"]
        return out
