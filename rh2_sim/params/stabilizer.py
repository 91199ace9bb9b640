"""Gains and limits of the walk's balance stabilizer (a walk scenario's ``[stabilizer]``).

The law they parametrise is :mod:`rh2_sim.balance.law` (equations in ``docs/walking.md``,
"Stabilizer"). Every gain is in SI units named in its key.
"""

from __future__ import annotations

from dataclasses import dataclass

from rh2_sim.errors import ParameterError
from rh2_sim.params.validation import check_nonnegative, check_positive, check_range

__all__ = ["HEADING_FEEDBACK_MODES", "StabilizerParams"]

HEADING_FEEDBACK_MODES = ("turning", "always", "off")
"""``[stabilizer] heading_feedback``'s values."""


@dataclass(frozen=True)
class StabilizerParams:
    """DCM tracking with ZMP feedback, CoM correction and ankle CoP admittance."""

    enabled: bool | None = None
    """On or off; ``None`` (the default): on for a ``[walk]`` or ``[[footsteps]]``
    scenario, off for the paper's ``[step]`` (``rh2-sim walk --stabilizer`` overrides)."""
    dcm_gain_per_s: float = 1.0
    """k_ξ: the DCM error's commanded decay rate [1/s]; the desired ZMP moves by
    (1 + k_ξ/ω)·(ξ − ξ_ref)."""
    zmp_gain_per_s: float = 0.5
    """k_p: CoM velocity correction per metre of ZMP error (measured − desired) [1/s];
    0 ≤ k_p < ω for the CoM–ZMP loop to be stable."""
    com_gain_per_s: float = 0.5
    """k_c: CoM velocity correction per metre of estimated CoM error [1/s]."""
    ankle_admittance_rad_per_n_m_s: float = 0.0005
    """A: ankle rate per N·m of CoP torque error, F_z·(CoP_desired − CoP_measured)
    [rad/(N·m·s)]."""
    leak_time_s: float = 1.0
    """Time constant of the corrections' leak back to the plan [s]."""
    max_com_offset_m: float = 0.03
    """Largest CoM correction per horizontal axis [m]."""
    max_ankle_offset_rad: float = 0.05
    """Largest ankle roll/pitch correction per foot [rad]."""
    max_zmp_shift_m: float = 0.05
    """Largest shift of the desired ZMP from the plan's per axis [m]."""
    velocity_cutoff_hz: float = 2.0
    """Cut-off of the first-order filters on the estimated CoM error and its rate [Hz]."""
    # -- heading feedback and landing consistency (rh2_sim/balance/heading.py) --
    heading_feedback: str = "turning"
    """When they run: ``"turning"`` (the default: for a plan whose footholds turn; a
    straight or sideways walk is then unchanged bit for bit), ``"always"`` or ``"off"``."""
    heading_gain: float = 1.0
    """Fraction of the measured trunk heading error (IMU vs plan) that each swing foot's
    yaw corrects by its touchdown [-]; 0: no heading feedback."""
    heading_cutoff_hz: float = 1.0
    """Cut-off of the first-order filter on the trunk heading error [Hz]."""
    landing_absorb_time_s: float = 0.03
    """Time constant with which a landing foot's reference follows the two soles' measured
    relative pose (x, y, yaw) [s]."""
    landing_absorb_window_s: float = 0.15
    """How long after its planned touchdown a landing foot's reference follows the soles'
    measured relative pose [s]; 0: never (gaits/walk_forward.toml: 0.25, with its sole roll
    feedforward)."""
    landing_contact_force_n: float = 50.0
    """Ankle F/T normal force that marks a touchdown before the planned one (in the last
    fifth of the swing) [N]."""
    dcm_integral_gain_per_s: float = 0.0
    """k_i: the desired ZMP also moves by k_i·I, I the leaky integral of the DCM error
    (İ = e_ξ − I/T_leak) [1/s] (Caron's DCM-PI); 0 (the default): no integral term."""
    foot_force_gain_m_per_n_s: float = 0.0
    """K_f: foot force difference control (Kajita 2010): the soles' height difference
    Δz = z_left − z_right (relative to the trunk) moves at K_f per newton of normal-force
    difference error, (F_L − F_R) − (F_L − F_R)_desired [m/(N·s)]; 0 (the default): off.
    The loop gain is K_f times the legs' and contact's vertical stiffness: the shipped RH-2
    walks set 2e-4; on Talos 1e-4 falls (docs/walking.md)."""
    max_foot_height_difference_m: float = 0.02
    """Largest |Δz| of the foot force difference control [m]."""
    # -- step adjustment (capture-point stepping, rh2_sim/balance/step_adjustment.py) --
    step_adjustment_gain: float = 0.0
    """k_s: the swing foot's foothold moves along the trunk's x (forward/backward) by k_s
    times the estimated DCM error beyond ``step_adjustment_threshold_m`` [-]; 0 (the
    default): no step adjustment.
    Runs with the heading feedback and landing consistency (``heading_feedback`` must not
    be ``"off"``; a straight walk then gets them too)."""
    step_adjustment_lateral_gain: float = 0.0
    """The same along the trunk's y (sideways) [-]; 0 (the default): the foothold moves
    forward/backward only (a lateral adjustment lowered the lateral push limits of
    walk_forward, docs/walking.md "Push recovery")."""
    step_adjustment_threshold_m: float = 0.01
    """θ: the DCM error per axis the ankle strategy is left to absorb [m]."""
    max_step_adjustment_m: float = 0.05
    """Largest foothold adjustment per horizontal axis [m]."""
    # -- sole tilt compensation (rh2_sim/balance/posture.py) --
    sole_roll_gain: float = 0.0
    """g_roll: fraction of the plan's single-support stance sole's measured roll on the
    compliant contact (IMU and encoders) that its ankle turns back, so the leg above keeps
    nearer its planned orientation [-]; 0 (the default): off (rh2_sim/balance/posture.py;
    0.5 alone broke turn_left's targets on seeds 1-3; 1 makes the rocking worse; 0.6 with
    sole_roll_feedforward_gain 0.4 halves walk_forward's DCM error under model errors but,
    with the default landing_absorb_window_s, makes it fall more under actuator spread,
    docs/walking.md)."""
    sole_pitch_gain: float = 0.0
    """g_pitch: the same for the sole's pitch [-]; 0 (the default): off (with it at 0.3 or
    0.5 a landing of turn_left slides past the fall detector's 5 mm)."""
    sole_roll_feedforward_gain: float = 0.0
    """g_ff,roll: fraction of the plan's single-support stance sole's predicted roll on the
    nominal compliant contact (the plan's ZMP and vertical force on the sole's corner
    springs, no measurement) that its ankle turns back in advance [-]; 0 (the default):
    off (rh2_sim/balance/posture.py); gaits/walk_forward.toml sets 0.8."""
    sole_pitch_feedforward_gain: float = 0.0
    """g_ff,pitch: the same for the sole's pitch [-]; 0 (the default): off."""
    sole_tilt_time_s: float = 0.02
    """Time constant of the sole tilt compensation's first-order lag [s]."""
    max_sole_tilt_offset_rad: float = 0.05
    """Largest sole tilt compensation per foot and axis (roll, pitch) [rad]."""

    def __post_init__(self) -> None:
        if self.enabled is not None and not isinstance(self.enabled, bool):
            raise ParameterError("stabilizer.enabled", self.enabled, "true or false")
        for name in ("dcm_gain_per_s", "zmp_gain_per_s", "com_gain_per_s",
                     "ankle_admittance_rad_per_n_m_s", "dcm_integral_gain_per_s",
                     "foot_force_gain_m_per_n_s"):
            check_nonnegative(f"stabilizer.{name}", getattr(self, name))
        check_range("stabilizer.dcm_gain_per_s", self.dcm_gain_per_s, 0.0, 50.0)
        check_range("stabilizer.dcm_integral_gain_per_s", self.dcm_integral_gain_per_s,
                    0.0, 50.0)
        check_positive("stabilizer.leak_time_s", self.leak_time_s)
        check_range("stabilizer.max_com_offset_m", self.max_com_offset_m, 0.0, 0.1)
        check_range("stabilizer.max_ankle_offset_rad", self.max_ankle_offset_rad, 0.0, 0.3)
        check_range("stabilizer.max_zmp_shift_m", self.max_zmp_shift_m, 0.0, 0.2)
        check_range("stabilizer.foot_force_gain_m_per_n_s", self.foot_force_gain_m_per_n_s,
                    0.0, 0.01)
        check_range("stabilizer.max_foot_height_difference_m",
                    self.max_foot_height_difference_m, 0.0, 0.05)
        check_range("stabilizer.velocity_cutoff_hz", self.velocity_cutoff_hz, 0.1, 100.0)
        if self.heading_feedback not in HEADING_FEEDBACK_MODES:
            raise ParameterError("stabilizer.heading_feedback", self.heading_feedback,
                                 "one of " + ", ".join(repr(m) for m in HEADING_FEEDBACK_MODES))
        check_range("stabilizer.heading_gain", self.heading_gain, 0.0, 1.0)
        check_range("stabilizer.heading_cutoff_hz", self.heading_cutoff_hz, 0.1, 100.0)
        check_range("stabilizer.landing_absorb_time_s", self.landing_absorb_time_s, 0.005, 1.0)
        check_range("stabilizer.landing_absorb_window_s", self.landing_absorb_window_s, 0.0, 1.0)
        check_positive("stabilizer.landing_contact_force_n", self.landing_contact_force_n)
        check_range("stabilizer.step_adjustment_gain", self.step_adjustment_gain, 0.0, 3.0)
        check_range("stabilizer.step_adjustment_lateral_gain",
                    self.step_adjustment_lateral_gain, 0.0, 3.0)
        check_range("stabilizer.step_adjustment_threshold_m", self.step_adjustment_threshold_m,
                    0.0, 0.1)
        check_range("stabilizer.max_step_adjustment_m", self.max_step_adjustment_m, 0.0, 0.15)
        for key in ("step_adjustment_gain", "step_adjustment_lateral_gain"):
            if getattr(self, key) > 0 and self.heading_feedback == "off":
                raise ParameterError(f"stabilizer.{key}", getattr(self, key),
                                     "0 while heading_feedback = 'off' (the step adjustment "
                                     "runs with the landing consistency)")
        check_range("stabilizer.sole_roll_gain", self.sole_roll_gain, 0.0, 2.0)
        check_range("stabilizer.sole_pitch_gain", self.sole_pitch_gain, 0.0, 2.0)
        check_range("stabilizer.sole_roll_feedforward_gain", self.sole_roll_feedforward_gain,
                    0.0, 2.0)
        check_range("stabilizer.sole_pitch_feedforward_gain", self.sole_pitch_feedforward_gain,
                    0.0, 2.0)
        check_range("stabilizer.sole_tilt_time_s", self.sole_tilt_time_s, 0.005, 1.0)
        check_range("stabilizer.max_sole_tilt_offset_rad", self.max_sole_tilt_offset_rad,
                    0.0, 0.3)

    def enabled_for(self, kind: str) -> bool:
        """Whether the stabilizer runs for a scenario of ``kind`` (``"step"``, ``"walk"``,
        ``"footsteps"``) when the command line does not say."""
        return (kind != "step") if self.enabled is None else self.enabled

    def gains(self) -> dict[str, float]:
        """The gains and limits (every field but the switches ``enabled`` and
        ``heading_feedback``), for the summary."""
        return {k: float(getattr(self, k)) for k in self.__dataclass_fields__
                if k not in ("enabled", "heading_feedback")}
