"""A walk's winding temperatures (the thermal model on, :mod:`rh2_sim.plant.thermal`;
recorded by :class:`~rh2_sim.simulation.recorders.WindingTemperatureRecorder`): the
summary's entries and the over-limit warnings."""

from __future__ import annotations

__all__ = ["thermal_summary", "over_limit_warnings", "print_thermal"]


def thermal_summary(result) -> dict | None:
    """``{"thermal": …}`` block and per-joint peaks of a walk
    (:class:`~rh2_sim.walk.run.WalkResult`), or ``None`` when its thermal model was off.

    Returns ``{"conditions": {ambient_c, initial_temperature_c}, "joints": {name:
    {peak_winding_temperature_c, final_winding_temperature_c, max_winding_temperature_c,
    over_limit}}}``: peaks over the whole run, settle included.
    """
    temp = result.winding_temperature_c
    if temp is None:
        return None
    nodes = result.legs.plant.thermal
    cond = result.config.thermal
    joints = {}
    for j, name in enumerate(result.legs.joint_names):
        peak, limit = float(temp[:, j].max()), float(nodes.limit_c[0, j])
        joints[name] = {"peak_winding_temperature_c": peak,
                        "final_winding_temperature_c": float(temp[-1, j]),
                        "max_winding_temperature_c": limit,
                        "over_limit": peak > limit}
    return {"conditions": {"ambient_c": cond.ambient_c,
                           "initial_temperature_c": cond.initial_temperature_c},
            "joints": joints}


def over_limit_warnings(summary: dict) -> list[str]:
    """One line per joint whose winding passed its limit (empty when none or off)."""
    thermal = summary.get("thermal")
    if not thermal:
        return []
    out = []
    for name, j in thermal["joints"].items():
        if j["over_limit"]:
            out.append(f"warning: {name} winding reached {j['peak_winding_temperature_c']:.1f}"
                       f" °C, above its limit {j['max_winding_temperature_c']:.1f} °C")
    return out


def print_thermal(summary: dict) -> None:
    """With the thermal model on: one line of peak winding temperatures (the hottest
    joints first), then the over-limit warnings (on stderr)."""
    import sys

    thermal = summary.get("thermal")
    if not thermal:
        return
    cond = thermal["conditions"]
    peaks = sorted(((j["peak_winding_temperature_c"], n) for n, j in thermal["joints"].items()),
                   reverse=True)
    print(f"winding temperature (ambient {cond['ambient_c']:g} °C, start "
          f"{cond['initial_temperature_c']:g} °C), peak: "
          + ", ".join(f"{n} {t:.1f} °C" for t, n in peaks[:4]))
    for line in over_limit_warnings(summary):
        print(line, file=sys.stderr)
