"""The walk's balance figures and Rerun entities on a two-step walk with a push: the
footstep figure (planned vs landed footholds, CoM and ZMP), the ZMP–DCM–CoM figure, Fig. 8
over every footstep, the recording's footstep/ZMP/DCM/force/push/phase entities, and the
DCM itself (ξ = c + ċ/ω, ξ̇ = ω (ξ − p) on the plan)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from rh2_sim.params.disturbances import Push
from rh2_sim.walk import WalkConfig, run_walk
from rh2_sim.walk.balance_figures import balance_figure, footsteps_figure
from rh2_sim.walk.dcm import omega_rad_per_s, planned_dcm_m, simulated_dcm_m, walk_omega_rad_per_s
from rh2_sim.walk.figures import fig8_figure
from rh2_sim.walk.landings import step_landings
from rh2_sim.walk.zmp import measured_zmp_m, sole_to_world_xy_m

PUSH = Push(body="trunk", start_s=1.5, duration_s=0.05, force_n=(0.0, 10.0, 0.0))
"""A small lateral push in the first single support (simulation time)."""


@pytest.fixture(scope="module")
def walk(two_step_plan):
    scenario, plan = two_step_plan  # tests/conftest.py: 2 steps, 0.10 m forward each
    return run_walk(WalkConfig(scenario=replace(scenario, disturbances=(PUSH,))), plan)


@pytest.fixture(scope="module")
def recording(walk, tmp_path_factory):
    from rh2_sim.walk.rerun_log import save_rerun

    return save_rerun(walk, tmp_path_factory.mktemp("rerun") / "walk.rrd")


def _lines(ax) -> dict:
    return {line.get_label(): line for line in ax.lines}


def test_planned_dcm_is_c_plus_cdot_over_omega_and_diverges_from_the_zmp(walk):
    plan = walk.plan
    omega = walk_omega_rad_per_s(walk)
    assert omega == pytest.approx(math.sqrt(9.81 / plan.metadata["com_height_m"]), rel=1e-12)
    xi = planned_dcm_m(plan, omega)
    np.testing.assert_allclose(xi, plan.com_m[:, :2] + plan.com_velocity_m_per_s[:, :2] / omega,
                               rtol=0, atol=1e-15)
    # LIPM: ξ̇ = ω (ξ − p) with the plan's cart-table ZMP p (its own, independent array)
    t = plan.time_s
    rate = np.gradient(xi, t, axis=0)
    moving = (t > plan.gait.moving_span_s[0] + 0.05) & (t < plan.gait.moving_span_s[1] - 0.05)
    err = np.abs(rate - omega * (xi - plan.zmp_m))[moving]
    assert np.abs(rate[moving]).max() > 0.1  # the DCM moves, so the check means something
    assert err.max() < 0.01 * np.abs(rate[moving]).max()
    with pytest.raises(ValueError, match="z_c > 0"):
        omega_rad_per_s(0.0, 9.81)


def test_simulated_dcm_follows_the_plan_while_walking(walk):
    o = walk.config.settle_s
    xi = simulated_dcm_m(walk)
    planned = planned_dcm_m(walk.plan, walk_omega_rad_per_s(walk))[walk.plan_index]
    after = walk.time_s > o + 0.1
    gap = np.linalg.norm(xi - planned, axis=1)[after]
    assert 1e-4 < gap.max() < 0.05  # simulated, not a copy of the plan; within 5 cm of it


def test_sole_frame_points_turn_with_the_sole():
    sole = np.array([[1.0, 2.0, 0.0]])
    ahead = np.array([[0.05, 0.0]])
    np.testing.assert_allclose(sole_to_world_xy_m(sole, np.array([math.pi / 2]), ahead),
                               [[1.0, 2.05]], atol=1e-15)
    np.testing.assert_array_equal(sole_to_world_xy_m(sole, np.zeros(1), ahead), [[1.05, 2.0]])


def test_measured_zmp_of_an_unturned_walk_is_unchanged_bit_for_bit(walk):
    """Zero yaw: the measured ZMP is the sole-frame CoP added to the planned sole, as
    before turned soles were handled."""
    from rh2_sim.walk.metrics import foot_reference_m

    s = walk.sensors
    num, den = np.zeros((walk.time_s.size, 2)), np.zeros(walk.time_s.size)
    for j, side in enumerate(("left", "right")):
        cop = s.foot_cop_m[:, j]
        fz = np.where(np.isfinite(cop).all(axis=1), s.foot_normal_force_n[:, j], 0.0)
        num += fz[:, None] * (foot_reference_m(walk, side)[:, :2] + np.nan_to_num(cop))
        den += fz
    with np.errstate(invalid="ignore", divide="ignore"):
        before = np.where(den[:, None] > 0, num / den[:, None], np.nan)
    np.testing.assert_array_equal(measured_zmp_m(walk), before)


def test_footstep_figure_draws_planned_and_landed_footholds_and_both_paths(walk):
    fig = footsteps_figure(walk)
    top = fig.axes[0]
    gait = walk.plan.gait
    labels = [line.get_label() for line in top.lines]
    assert labels.count("initial foothold") == 2
    for foot in ("left", "right"):
        assert labels.count(f"planned foothold, {foot} foot") == 1
        assert labels.count(f"landed foothold, {foot} foot") == 1
    landed = [line for line in top.lines if line.get_label().startswith("landed")]
    for line, step, land in zip(landed, gait.footsteps, step_landings(walk), strict=True):
        corners = np.column_stack([line.get_xdata(), line.get_ydata()])[:4]
        np.testing.assert_allclose(corners.mean(axis=0), land["landed_position_m"], atol=1e-12)
        assert np.ptp(corners[:, 0]) > 0.2 and step.foot in line.get_label()
    lines = _lines(top)
    np.testing.assert_array_equal(lines["planned CoM"].get_xdata(), walk.plan.com_m[:, 0])
    np.testing.assert_array_equal(lines["planned ZMP"].get_ydata(), walk.plan.zmp_m[:, 1])
    after = walk.time_s >= walk.config.settle_s
    np.testing.assert_array_equal(lines["simulated CoM (MuJoCo)"].get_xdata(),
                                  walk.bodies.com_m[after, 0])
    np.testing.assert_array_equal(lines["measured ZMP (ankle F/T)"].get_ydata(),
                                  measured_zmp_m(walk)[after, 1])
    bars = fig.axes[1].patches
    assert len(bars) == len(gait.footsteps)
    assert [b.get_height() for b in bars] == pytest.approx(
        [1e3 * s["landing_error_m"] for s in step_landings(walk)])


def test_balance_figure_has_every_series_and_the_support_phases(walk):
    fig = balance_figure(walk)
    axes = [ax for ax in fig.axes if ax.lines]
    assert len(axes) == 2
    omega = walk_omega_rad_per_s(walk)
    for i, ax in enumerate(axes):
        lines = _lines(ax)
        assert set(lines) == {"planned ZMP", "measured ZMP (ankle F/T)", "planned CoM",
                              "simulated CoM (MuJoCo)", "planned DCM ξ = c + ċ/ω",
                              "simulated DCM (MuJoCo)"}
        np.testing.assert_array_equal(lines["planned DCM ξ = c + ċ/ω"].get_ydata(),
                                      planned_dcm_m(walk.plan, omega)[:, i])
        np.testing.assert_array_equal(lines["simulated DCM (MuJoCo)"].get_ydata(),
                                      simulated_dcm_m(walk)[:, i])
        single = [p for p in ax.patches if p.get_label().startswith("single support")]
        assert len(single) == len(walk.plan.gait.footsteps)
    tops = {t.get_text() for ax in axes for child in ax.child_axes
            for t in child.get_xticklabels()}
    assert {"settle", "1L", "2R"} <= tops


def test_fig8_of_a_walk_shows_both_legs_over_every_footstep(walk):
    fig = fig8_figure(walk)
    names = {ax.get_ylabel() for ax in fig.axes}
    for side in ("left", "right"):
        assert {f"{side} knee [deg]", f"{side} ankle roll [deg]",
                f"{side} ankle pitch [deg]"} <= names
    ax = fig.axes[0]
    assert sorted(ax.get_xlim())[1] >= walk.time_s[-1] - 1e-9
    single = [p for p in ax.patches if p.get_label().startswith("single support")]
    assert len(single) == 2
    lift = [line for line in ax.lines if line.get_label().endswith("lift-off")]
    assert sorted(line.get_xdata()[0] for line in lift) == pytest.approx(
        [walk.config.settle_s + s.lift_off_s for s in walk.plan.gait.footsteps])


def test_rerun_recording_holds_the_balance_entities(walk, recording):
    import rerun as rr

    from rh2_sim.walk.rerun_balance import BALANCE_ENTITIES

    rows: dict[str, int] = {}
    for chunk in rr.chunk.RrdReader(recording).stream():
        rows[chunk.entity_path.lstrip("/")] = rows.get(chunk.entity_path.lstrip("/"), 0) \
            + chunk.num_rows
    assert set(BALANCE_ENTITIES) <= set(rows)
    assert {"world/footsteps/landed/1", "world/footsteps/landed/2"} <= set(rows)
    n = walk.time_s.size
    assert rows["world/contact_force/left"] >= n and rows["world/dcm/simulated"] >= n
    for axis in "xy":
        assert rows[f"balance/{axis}/dcm_planned"] == n + 1  # and its static style
    phases = [p for p in walk.plan.gait.phases if p.stop_s > p.start_s]
    assert rows["phases"] == len(phases)
    assert rows["world/support_polygon"] == len(phases)
    t = walk.time_s
    window = int(((t >= PUSH.start_s - 1e-9) & (t < PUSH.start_s + PUSH.duration_s - 1e-9)).sum())
    assert window > 0
    assert rows["world/push/0"] == window + 2  # the arrows, its static style, the clear


def test_a_fall_is_marked_and_the_measured_zmp_stops_there(walk, monkeypatch):
    import rh2_sim.walk.balance_figures as bf
    from rh2_sim.walk.falls import FallReport

    fall = FallReport(True, 2.0, "trunk", "tilt [rad]", 0.2, 0.17)
    monkeypatch.setattr(bf, "fall_report", lambda result: fall)
    top = footsteps_figure(walk).axes[0]
    lines = _lines(top)
    zmp = lines["measured ZMP (ankle F/T) until the fall"]
    t = walk.time_s
    after = t >= walk.config.settle_s
    assert len(zmp.get_xdata()) == int((after & (t <= 2.0)).sum())
    rest = lines["measured ZMP (ankle F/T) after the fall"]
    assert len(rest.get_xdata()) == int((after & (t > 2.0)).sum()) > 0
    assert "fall detected, t = 2.000 s (trunk tilt [rad])" in top.figure.get_suptitle()
    marker = lines["simulated CoM at the fall, t = 2.000 s"]
    k = int(np.searchsorted(t, 2.0))
    assert marker.get_xdata()[0] == walk.bodies.com_m[k, 0]
    for ax in [ax for ax in balance_figure(walk).axes if ax.lines]:
        assert any("fall detected" in line.get_label() and line.get_xdata()[0] == 2.0
                   for line in ax.lines)


def test_the_default_blueprint_shows_the_balance_views(recording):
    import rerun as rr

    reader = rr.chunk.RrdReader(recording)
    views = set()
    for chunk in reader.stream(store=reader.blueprints()[0]):
        batch = chunk.to_record_batch()
        if "ViewBlueprint:space_origin" in batch.schema.names:
            kind = batch.column("ViewBlueprint:class_identifier").to_pylist()[0][0]
            origin = batch.column("ViewBlueprint:space_origin").to_pylist()[0][0]
            views.add((kind, origin))
    assert {("3D", "world"), ("TimeSeries", "balance/x"), ("TimeSeries", "balance/y"),
            ("TextLog", "phases")} <= views


def test_a_push_arrow_ends_at_the_bodys_centre_of_mass_as_mujoco_places_it(walk):
    import mujoco

    from rh2_sim.walk.rerun_balance import body_com_world_m

    model = walk.legs.model
    data = mujoco.MjData(model)
    data.qpos[:] = model.qpos0
    data.qpos[3:7] = [np.cos(0.3), 0.2 * np.sin(0.3), -0.5 * np.sin(0.3), 0.84 * np.sin(0.3)]
    data.qpos[3:7] /= np.linalg.norm(data.qpos[3:7])
    mujoco.mj_forward(model, data)
    b = model.body("trunk").id
    com = body_com_world_m(data.xpos[b][None], data.xquat[b][None], model.body_ipos[b])
    assert np.linalg.norm(model.body_ipos[b]) > 1e-3  # an offset, so the rotation matters
    assert abs(data.xquat[b][0]) < 0.99  # and the trunk is turned
    np.testing.assert_allclose(com[0], data.xipos[b], atol=1e-12)
