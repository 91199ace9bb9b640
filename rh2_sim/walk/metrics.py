"""Tracking metrics of a walk, per phase window: joints, swing foot, fall, timing."""

from __future__ import annotations

import numpy as np

from rh2_sim.balance.heading import heading_feedback_runs
from rh2_sim.config import to_dict
from rh2_sim.simulation import RUNAWAY_LINK_RAD
from rh2_sim.walk.falls import FallCriteria, detect_fall
from rh2_sim.walk.landings import base_summary, step_landings
from rh2_sim.walk.phases import stance_masks, swing_foot
from rh2_sim.walk.run import WalkResult

__all__ = ["CURRENT_SATURATION_FRACTION", "joint_metrics", "foot_error_m", "summarize",
           "divergence", "fault_record", "stabilizer_summary"]

CURRENT_SATURATION_FRACTION = 0.999
"""|i| at or above this fraction of the driver's clamp counts as current-saturated."""


def _mask(result: WalkResult, window: tuple[float, float]) -> np.ndarray:
    t = result.time_s
    return (t >= window[0] - 1e-9) & (t < window[1] - 1e-9)


def joint_metrics(result: WalkResult, window: tuple[float, float]) -> dict[str, dict]:
    """Per joint over ``window`` [s]: max/RMS |e| [deg], peak |τ_fl| [N·m] (the spring
    torque the joint transmits, ``joints.npz``'s ``spring_torque_nm``), peak |i| [A],
    fraction of ticks voltage-clamped and current-clamped."""
    m = _mask(result, window)
    rec = result.joints
    e = np.degrees(rec.error_rad[m, 0])
    spring = np.abs(rec.spring_torque_nm[m, 0])
    cur = np.abs(rec.current_a[m, 0])
    vsat = rec.saturated[m, 0]
    isat = cur >= CURRENT_SATURATION_FRACTION * result.legs.peak_current_a
    out = {}
    for j, name in enumerate(result.legs.joint_names):
        out[name] = {
            "max_abs_error_deg": float(np.abs(e[:, j]).max()),
            "rms_error_deg": float(np.sqrt(np.mean(e[:, j] ** 2))),
            "max_abs_spring_torque_nm": float(spring[:, j].max()),
            "peak_current_a": float(cur[:, j].max()),
            "voltage_saturated_fraction": float(vsat[:, j].mean()),
            "current_saturated_fraction": float(isat[:, j].mean()),
        }
    return out


def foot_reference_m(result: WalkResult, side: str) -> np.ndarray:
    """Planned sole position at each tick [m], shape (n_tick, 3) (world frame)."""
    plan = result.plan
    ref = plan.left_sole_m if side == "left" else plan.right_sole_m
    return ref[result.plan_index]


def foot_error_m(result: WalkResult, side: str) -> np.ndarray:
    """Actual − planned sole position [m], shape (n_tick, 3) (world frame)."""
    return result.bodies.sole_m(side) - foot_reference_m(result, side)


def _foot(result: WalkResult, side: str, window: tuple[float, float]) -> dict:
    err = foot_error_m(result, side)[_mask(result, window)]
    return {
        "side": side,
        "max_abs_error_m": dict(zip("xyz", map(float, np.abs(err).max(0)), strict=True)),
        "rms_error_m": dict(zip("xyz", map(float, np.sqrt(np.mean(err ** 2, 0))),
                                strict=True)),
    }


def divergence(result: WalkResult) -> dict:
    """The first tick where a link angle is not finite or runs away: time, joint, quantity,
    value and a one-line message (``diverged: False`` if none)."""
    link = result.joints.link_rad[:, 0]
    bad = ~np.isfinite(link) | (np.abs(np.nan_to_num(link, nan=np.inf)) > RUNAWAY_LINK_RAD)
    if not bad.any():
        if result.diverged:  # flagged by the loop on what the recording does not show
            return {"diverged": True, "message": "diverged: a non-finite set-point, a link "
                                                 "velocity beyond the runaway limit or a "
                                                 "MuJoCo state reset (rerun with the loop's "
                                                 "raise_on_divergence for the time)"}
        return {"diverged": False, "message": "did not diverge"}
    k, j = np.argwhere(bad)[0]
    t, joint, value = float(result.time_s[k]), result.legs.joint_names[j], float(link[k, j])
    return {"diverged": True, "time_s": t, "joint": joint, "quantity": "link angle [rad]",
            "value": value, "message": f"diverged at t = {t:.4f} s: {joint} link angle "
                                       f"θ_l = {value:.4g} rad (limit ±{RUNAWAY_LINK_RAD:g})"}


def fault_record(result: WalkResult) -> dict:
    """Per joint: control ticks on which the controller held its last valid input (sample
    lost or encoder out) and on which the driver kept the previous command."""
    rec, names = result.joints, result.legs.joint_names
    held = (~rec.sample_valid[:, 0]).sum(0)
    kept = (~rec.command_delivered[:, 0]).sum(0)
    return {"ticks": int(rec.time_s.size),
            "held_samples": dict(zip(names, map(int, held), strict=True)),
            "kept_commands": dict(zip(names, map(int, kept), strict=True))}


def summarize(result: WalkResult, criteria: FallCriteria | None = None) -> dict:
    """The run's ``summary.json`` content. Top level: the maneuver (step start to t_f);
    ``phases.<name>`` repeats joints and foot for every window of non-zero length. Phases,
    contacts and the reported (first stepping) foot come from the plan's gait. ``steps``
    and ``base``: where each footstep landed and where the trunk ended
    (:mod:`rh2_sim.walk.landings`)."""
    cfg = result.config
    gait = result.plan.gait
    windows = result.phase_windows_s
    swing = swing_foot(gait)
    stance = stance_masks(gait, result.plan.phase[result.plan_index])
    fall = detect_fall(result.time_s, result.bodies, stance, criteria or FallCriteria())
    phases = {name: {"window_s": list(w), "joints": joint_metrics(result, w),
                     "foot": _foot(result, swing, w)}
              for name, w in windows.items() if w[1] > w[0]}
    man = phases["maneuver"]
    summary = {
        "scenario": cfg.scenario.name,
        "controller": cfg.controller,
        "controller_mode": result.gains.mode,
        "noise_seed": cfg.seed,
        "physics_step_s": cfg.physics_step_s,
        "fell": fall.fell,
        "diverged": result.diverged,
        "divergence": divergence(result),
        "faults": {**cfg.scenario.to_dict()["faults"], **fault_record(result)},
        "fall": {"message": fall.message(), "time_s": fall.time_s, "body": fall.body,
                 "quantity": fall.quantity, "value": fall.value, "limit": fall.limit,
                 "max_trunk_tilt_deg": fall.max_trunk_tilt_deg,
                 "max_stance_slip_m": fall.max_stance_slip_m},
        "maneuver_window_s": man["window_s"],
        "joints": man["joints"],
        "foot": man["foot"],
        "phases": phases,
        "timing": {"sim_time_s": result.sim_time_s, "wall_time_s": result.wall_time_s,
                   "realtime_factor": result.realtime_factor},
        **_disturbances_and_zmp(result),
        "steps": step_landings(result, fall.time_s if fall.fell else None),
        "base": base_summary(result),
        "stabilizer": stabilizer_summary(result),
    }
    return _with_thermal(summary, result)


def _with_thermal(summary: dict, result: WalkResult) -> dict:
    """With the thermal model on: ``joints.<name>.peak_winding_temperature_c`` (whole run)
    and the ``thermal`` block (:func:`rh2_sim.walk.thermal.thermal_summary`); else as is."""
    from rh2_sim.walk.thermal import thermal_summary

    thermal = thermal_summary(result)
    if thermal is None:
        return summary
    for name, joint in summary["joints"].items():
        joint["peak_winding_temperature_c"] = thermal["joints"][name][
            "peak_winding_temperature_c"]
    return {**summary, "thermal": thermal}


def _abs_stats_deg(x_rad: np.ndarray) -> dict:
    """Max of |x| and RMS of x over every element of ``x_rad`` [deg]."""
    return {"max": float(np.degrees(np.abs(x_rad)).max()),
            "rms": float(np.degrees(np.sqrt(np.mean(x_rad ** 2))))}


def stabilizer_summary(result: WalkResult) -> dict:
    """``enabled``, the gains and limits, and (when on) ``heading_feedback`` (whether the
    turning walk's heading feedback ran) and the size of the corrections over the
    whole run: CoM offset, sole roll/pitch offsets (the CoP admittance's, and the sole
    tilt compensation's), joint offsets per joint, and the
    estimated DCM error (max of the horizontal norm, and RMS)."""
    params = result.config.scenario.stabilizer
    out: dict = {"enabled": result.stabilizer is not None, "gains": params.gains()}
    rec = result.stabilizer
    if rec is None:
        return out
    # the heading feedback and landing consistency ran (balance/heading.py)
    out["heading_feedback"] = heading_feedback_runs(params, result.plan.gait)

    def norm_stats(x: np.ndarray) -> dict:
        n = np.linalg.norm(np.nan_to_num(x), axis=-1)
        return {"max": float(n.max()), "rms": float(np.sqrt(np.mean(n ** 2)))}

    out["corrections"] = {
        "com_offset_m": norm_stats(rec.com_offset_m),
        "ankle_offset_deg": _abs_stats_deg(rec.ankle_offset_rad),
        "sole_tilt_offset_deg": _abs_stats_deg(rec.sole_tilt_offset_rad),
        "joint_offset_deg": {name: _abs_stats_deg(rec.joint_offset_rad[:, j])
                             for j, name in enumerate(result.legs.joint_names)},
    }
    out["estimate"] = {"dcm_error_m": norm_stats(rec.dcm_error_m),
                       "com_error_m": norm_stats(rec.com_error_m)}
    return out


def _disturbances_and_zmp(result: WalkResult) -> dict:
    """The measured ZMP's ``zmp`` block, and the scenario's disturbances, plant errors and
    sensor noise echoed (``disturbances``: each push with its impulse [N·s])."""
    from rh2_sim.walk.zmp import zmp_summary  # zmp reads this module's foot references

    sc = result.config.scenario
    return {
        "zmp": zmp_summary(result),
        "disturbances": [{**to_dict(p), "stop_s": p.stop_s, "impulse_n_s": list(p.impulse_n_s)}
                         for p in sc.disturbances],
        "plant": {**to_dict(sc.plant), "nominal": sc.plant.nominal},
        "sensors": to_dict(sc.sensors),
    }
