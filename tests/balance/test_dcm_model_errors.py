"""scripts/dcm_model_errors.py: its pure parts (the DCM error statistics over a window, the
case names, the refused options) and, in two 2.7 s walks, issue 13's DCM target on the
shipped walk_forward."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "dcm_model_errors.py"


@pytest.fixture(scope="module")
def dme():
    spec = importlib.util.spec_from_file_location("dcm_model_errors", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    yield module
    del sys.modules[spec.name]


def test_statistics_over_the_window_only(dme):
    t = np.arange(0.0, 3.0, 0.01)
    e = np.zeros((t.size, 2))
    inside = (t >= 0.6 - 1e-9) & (t <= 2.7 + 1e-9)
    e[inside, 0] = 0.003  # 3 mm forward, constant
    e[inside, 1] = 0.004 * np.where(np.arange(inside.sum()) % 2 == 0, 1.0, -1.0)  # ±4 mm
    e[~inside] = 1.0  # outside the window: must not count
    s = dme.dcm_statistics(t, e, 0.6, 2.7)
    assert s["rms_m"] == pytest.approx(0.005)  # |(3, ±4)| = 5 mm at every tick
    assert s["max_m"] == pytest.approx(0.005)
    assert s["mean_x_m"] == pytest.approx(0.003) and s["std_x_m"] == pytest.approx(0.0, abs=1e-12)
    assert abs(s["mean_y_m"]) < 1e-4 and s["std_y_m"] == pytest.approx(0.004, rel=1e-3)
    assert s["n_ticks"] == inside.sum()
    with pytest.raises(ValueError):
        dme.dcm_statistics(t, e, 5.0, 6.0)


def test_cases_and_aliases(dme):
    assert dme.parse_cases("replay,stabilizer") == ("errors-off", "errors-on")
    assert dme.parse_cases("stabilizer,errors-on,payload-off") == ("errors-on", "payload-off")
    assert len(dme.parse_cases("all")) == 2 * len(dme.VARIANTS)
    assert dme.VARIANTS["errors"] == {"payload_kg": 5.0, "payload_offset_m": (0.03, 0.0, 0.1),
                                      "floor_friction": 0.6, "stiffness_scale": 0.7}


def test_ratio_is_to_the_same_variants_replay(dme):
    stats = {"rms_m": 0.004, "max_m": 0.01, "mean_x_m": 0.0, "mean_y_m": 0.0,
             "std_x_m": 0.0, "std_y_m": 0.0}
    rows = [{"case": "errors-off", "variant": "errors", "stabilizer": False, "fall": "no",
             "max_tilt_deg": 0.5, "stats": dict(stats, rms_m=0.008)},
            {"case": "errors-on", "variant": "errors", "stabilizer": True, "fall": "no",
             "max_tilt_deg": 0.5, "stats": stats},
            {"case": "payload-on", "variant": "payload", "stabilizer": True, "fall": "no",
             "max_tilt_deg": 0.5, "stats": stats}]
    lines = dme.table(rows).splitlines()
    assert lines[3].endswith("| 0.50 |") and lines[2].endswith("| 1.00 |")
    assert lines[4].endswith("| — |")  # no payload replay run


@pytest.mark.parametrize("argv, needle", [
    (["--cases", "errors-sideways"], "--cases"),
    (["--set", "dcm_gain_per_s"], "KEY=VALUE"),
    (["--set", "dcm_gain_per_s=fast"], "TOML"),
    (["--start-s", "nan"], "--start-s"),
    (["--start-s", "2", "--stop-s", "1"], "--stop-s"),
])
def test_bad_options_refused_in_one_line(dme, argv, needle, capsys):
    with pytest.raises(SystemExit) as exc:
        dme.parse_args(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert needle in err


@pytest.mark.parametrize("setting, needle", [
    ("dcm_gain=1", "dcm_gain"),  # unknown key: the valid ones named
    ("dcm_gain_per_s=-1", "stabilizer.dcm_gain_per_s"),
])
def test_bad_stabilizer_key_refused_before_any_walk(dme, setting, needle, capsys):
    assert dme.main(["--set", setting]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err


def test_the_shipped_walk_forward_halves_the_dcm_error_under_the_model_errors(dme):
    """Issue 13's target on gaits/walk_forward.toml as shipped: under the four model errors
    the stabilizer's estimated DCM error over t = 0.6–2.7 s is at most half the replay's
    (two walks of 2.7 s on one plan; the file before its sole roll feedforward gave 0.71)."""
    from rh2_sim.planning import plan_gait

    gait = SCRIPT.parents[1] / "gaits" / "walk_forward.toml"
    args = dme.parse_args(["--gait", str(gait), "--cases", "replay,stabilizer"])
    scenario, cases = dme._scenarios(args)
    plan = plan_gait(scenario)
    rms = {}
    for case, (_variant, on, sc) in cases.items():
        result, dcm = dme.run_case(sc, plan, on, args.stop_s)
        assert dme.fall_text(result) == "no", case
        rms[case] = dme.dcm_statistics(result.time_s, dcm, args.start_s, args.stop_s)["rms_m"]
    assert rms["errors-off"] > 0.005  # the replay's error is millimetres, not noise
    assert rms["errors-on"] <= 0.5 * rms["errors-off"]
