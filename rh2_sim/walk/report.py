"""Terminal tables of a walk (rich): per joint, swing foot, fall, timing; comparison."""

from __future__ import annotations

from collections.abc import Mapping

__all__ = ["print_walk", "print_comparison"]


def _console():
    from rich.console import Console

    console = Console()
    return console if console.is_terminal else Console(width=130)


def print_walk(summary: Mapping) -> None:
    """The per-joint table over the maneuver, then foot, fall, other phases and timing."""
    from rich.markup import escape  # "[deg]" would be read as a style tag
    from rich.table import Table

    c = _console()
    w = summary["maneuver_window_s"]
    tab = Table(title=f"{summary['scenario']} — {summary['controller']} "
                      f"({summary['controller_mode']}), seed {summary['noise_seed']}: "
                      f"maneuver t = {w[0]:.2f}–{w[1]:.2f} s")
    for col in ("joint", "max |e| [deg]", "RMS e [deg]", "peak |τ_spring| [N·m]", "peak i [A]",
                "V sat [%]", "I sat [%]"):
        tab.add_column(escape(col), justify="left" if col == "joint" else "right")
    for name, m in summary["joints"].items():
        tab.add_row(name, f"{m['max_abs_error_deg']:.3f}", f"{m['rms_error_deg']:.3f}",
                    f"{m['max_abs_spring_torque_nm']:.1f}", f"{m['peak_current_a']:.2f}",
                    f"{100 * m['voltage_saturated_fraction']:.1f}",
                    f"{100 * m['current_saturated_fraction']:.1f}")
    c.print(tab)
    f = summary["foot"]["max_abs_error_m"]
    c.print(f"swing foot ({summary['foot']['side']}) max |error|: x {1e3 * f['x']:.2f} mm, "
            f"y {1e3 * f['y']:.2f} mm, z {1e3 * f['z']:.2f} mm (world)")
    fall = summary["fall"]
    slip = fall["max_stance_slip_m"]
    c.print(f"fall: {fall['message']}; max trunk tilt {fall['max_trunk_tilt_deg']:.2f} deg, "
            f"stance slip left {1e3 * slip['left']:.2f} mm, right {1e3 * slip['right']:.2f} mm")
    zmp = summary.get("zmp", {})
    if zmp.get("single_support_inside_fraction") is not None:
        c.print(f"measured ZMP (ankle F/T): inside the stance sole "
                f"{100 * zmp['single_support_inside_fraction']:.1f} % of single support, "
                f"min margin {1e3 * zmp['min_margin_m']:.1f} mm")
    _print_steps(c, summary.get("steps", []))
    _print_stabilizer(c, summary.get("stabilizer"))
    base = summary.get("base")
    if base is not None:
        x, y, z = base["final_position_m"]
        c.print(f"trunk at the end: x {x:.3f} m, y {y:.3f} m, z {z:.3f} m, "
                f"yaw {base['final_yaw_deg']:.2f} deg")
    for push in summary.get("disturbances", []):
        force = ", ".join(f"{f:g}" for f in push["force_n"])
        c.print(escape(f"push on {push['body']}: [{force}] N (world) from t = "
                       f"{push['start_s']:.3f} s for {push['duration_s']:.3f} s"))
    if not summary.get("plant", {}).get("nominal", True):
        plant = {k: v for k, v in summary["plant"].items() if k != "nominal"}
        c.print(escape(f"model errors [plant]: {plant}"))
    for name, ph in summary["phases"].items():
        if name == "maneuver":
            continue
        worst = max(ph["joints"].items(), key=lambda kv: kv[1]["max_abs_error_deg"])
        c.print(f"  {name:22s} t = {ph['window_s'][0]:.2f}–{ph['window_s'][1]:.2f} s: "
                f"max |e| {worst[1]['max_abs_error_deg']:.3f} deg ({worst[0]})")
    tm = summary["timing"]
    c.print(f"simulated {tm['sim_time_s']:.3f} s in {tm['wall_time_s']:.3f} s wall: "
            f"real-time factor {tm['realtime_factor']:.2f}")


def _landing(step: Mapping) -> tuple[str, str]:
    """Landing error [mm] and yaw error [deg] of a ``steps`` row, or "not measured"."""
    if step["landing_error_m"] is None:
        return "not measured", "—"
    return f"{1e3 * step['landing_error_m']:.2f}", f"{step['landing_yaw_error_deg']:.2f}"


def _print_steps(c, steps: list) -> None:
    """The summary's ``steps``: one line for a single footstep, else a table."""
    from rich.markup import escape
    from rich.table import Table

    from rh2_sim.walk.landings import LANDING_SETTLE_S

    if len(steps) == 1:
        s = steps[0]
        err, yaw = _landing(s)
        c.print(f"footstep ({s['foot']}): touchdown t = {s['touchdown_s']:.3f} s, landing "
                f"error {err} mm, yaw error {yaw} deg"
                + (" (measured after the fall)" if s.get("after_fall") else ""))
        return
    if not steps:
        return
    fell = any(s.get("after_fall") for s in steps)
    tab = Table(title=f"Footsteps (landed: {LANDING_SETTLE_S:g} s after touchdown)",
                caption="after fall: measured at or after the fall time (already falling)"
                if fell else None)
    for col in ("#", "foot", "lift-off [s]", "touchdown [s]", "planned x, y [m]",
                "landed x, y [m]", "error [mm]", "yaw error [deg]") + (("after fall",)
                                                                     if fell else ()):
        tab.add_column(escape(col), justify="left" if col == "foot" else "right")
    for k, s in enumerate(steps):
        err, yaw = _landing(s)
        px, py = s["planned_position_m"]
        landed = ("—" if s["landed_position_m"] is None
                  else "{:.3f}, {:.3f}".format(*s["landed_position_m"]))
        mark = (("yes" if s.get("after_fall") else "",) if fell else ())
        tab.add_row(str(k), s["foot"], f"{s['lift_off_s']:.3f}", f"{s['touchdown_s']:.3f}",
                    f"{px:.3f}, {py:.3f}", landed, err, yaw, *mark)
    c.print(tab)


def print_comparison(summaries: Mapping[str, Mapping]) -> None:
    """One row per controller: worst ankle, knee, any joint, foot x/z, fall, RTF."""
    from rich.markup import escape  # "[deg]" would be read as a style tag
    from rich.table import Table

    tab = Table(title="Controllers on the same step (maneuver)")
    for col in ("controller", "mode", "ankles max |e| [deg]", "knees max |e| [deg]",
                "all joints max |e| [deg]", "foot x [mm]", "foot z [mm]", "fell", "RTF [-]"):
        tab.add_column(escape(col), justify="left" if col in ("controller", "mode") else "right")
    for name, s in summaries.items():
        j = s["joints"]
        ank = max(v["max_abs_error_deg"] for k, v in j.items() if "ankle" in k)
        kn = max(v["max_abs_error_deg"] for k, v in j.items() if "knee" in k)
        every = max(v["max_abs_error_deg"] for v in j.values())
        f = s["foot"]["max_abs_error_m"]
        tab.add_row(name, s["controller_mode"], f"{ank:.3f}", f"{kn:.3f}", f"{every:.3f}",
                    f"{1e3 * f['x']:.2f}", f"{1e3 * f['z']:.2f}",
                    "yes" if s["fell"] else "no", f"{s['timing']['realtime_factor']:.2f}")
    _console().print(tab)


def _print_stabilizer(c, stab: Mapping | None) -> None:
    """One line: the stabilizer off, or on with the size of its corrections."""
    if stab is None:
        return
    if not stab["enabled"]:
        c.print("stabilizer: off (joint references replayed)")
        return
    cor, est = stab["corrections"], stab["estimate"]
    c.print(f"stabilizer: on; max CoM correction {1e3 * cor['com_offset_m']['max']:.2f} mm, "
            f"max ankle correction {cor['ankle_offset_deg']['max']:.3f} deg, "
            + (f"max sole tilt correction {tilt:.3f} deg, "
               if (tilt := cor["sole_tilt_offset_deg"]["max"]) > 0 else "")
            + f"max estimated DCM error {1e3 * est['dcm_error_m']['max']:.2f} mm"
            + ("; heading feedback and landing consistency on"
               if stab.get("heading_feedback") else ""))
