"""Divergence and falls: the message names the time, the joint or body and the quantity;
in a batch the diverged row is flagged and the others go on."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from rh2_sim.bus import BusTiming, EncoderNoise
from rh2_sim.cli import main
from rh2_sim.commands.walk import EXIT_FELL
from rh2_sim.errors import DivergenceError
from rh2_sim.params import BusParams
from rh2_sim.plant import build_fixture
from rh2_sim.simulation import Sinusoid, SinusoidalLoad, run_closed_loop
from rh2_sim.studies.gains import build_controllers

ABSURD_LOAD_NM = 1e5
"""A load no drive can hold: the link accelerates past the runaway velocity in ms."""
ROW_TOL_RAD = 1e-12


def _fixture(n_sim=1):
    bus = BusParams()
    plant = build_fixture(bus=bus, n_sim=n_sim)
    return plant, BusTiming.build(bus, plant.shape, plant.model.opt.timestep)


def test_runaway_velocity_names_time_drive_and_quantity():
    plant, timing = _fixture()
    ctrl = build_controllers(["pid"], {}, None)[0]
    with pytest.raises(DivergenceError) as exc:
        run_closed_loop(plant, ctrl, Sinusoid(0.035, 5.0), timing,
                        EncoderNoise(5e-5, np.random.default_rng(0)), 1.0,
                        load=SinusoidalLoad(ABSURD_LOAD_NM, 0.5, plant.shape))
    msg = str(exc.value)
    assert re.search(r"at t = \d+\.\d{4} s: drive \(0, 0\) link velocity ω_l = ", msg), msg
    assert "\n" not in msg and 0 < exc.value.time_s < 1.0 and exc.value.where == "drive (0, 0)"


def test_runaway_row_is_flagged_and_the_other_row_is_untouched():
    plant, timing = _fixture(n_sim=2)
    ctrl = build_controllers(["pid"], {}, None)[0]
    load = SinusoidalLoad(np.array([[0.0], [ABSURD_LOAD_NM]]), 0.5, plant.shape)
    rec, diverged = run_closed_loop(plant, ctrl, Sinusoid(0.035, 5.0), timing,
                                    EncoderNoise(0.0, np.random.default_rng(0)), 0.2,
                                    load=load, raise_on_divergence=False)
    assert diverged[:, 0].tolist() == [False, True]
    alone, alone_timing = _fixture()
    ref, _ = run_closed_loop(alone, build_controllers(["pid"], {}, None)[0],
                             Sinusoid(0.035, 5.0), alone_timing,
                             EncoderNoise(0.0, np.random.default_rng(0)), 0.2,
                             load=SinusoidalLoad(0.0, 0.5, alone.shape))
    # rows share one MuJoCo model (one constraint solve): equal to round-off, not bits
    np.testing.assert_allclose(rec.link_rad[:, 0], ref.link_rad[:, 0], rtol=0, atol=ROW_TOL_RAD)


ABSURD_GAINS = """schema = 1
[hlpid]
mode = "literal"
default = { kp = 30.0, ki = 0.0, kd = 0.0 }
"""
"""A set-point gain 150 times the legs' (0.2): the loop rings and a stance sole slips."""


def test_a_fall_in_the_walk_names_time_body_and_quantity(tmp_path, capsys):
    """The command writes the run (nothing lost), then stops with one line, status 3."""
    gains, out = tmp_path / "absurd.toml", tmp_path / "run"
    gains.write_text(ABSURD_GAINS)
    assert main(["walk", "--controller", "hlpid", "--gains", str(gains), "--out",
                 str(out)]) == EXIT_FELL
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert re.fullmatch(r"rh2-sim walk: hlpid: fell at t = \d+\.\d{4} s: (left|right)_sole "
                        r"stance slip \[m\] = [\d.]+ \(limit 0\.005\)", err[0]), err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["fell"] and summary["fall"]["body"].endswith("_sole")
    assert summary["fall"]["quantity"] == "stance slip [m]"
    assert summary["fall"]["time_s"] == pytest.approx(float(err[0].split("t = ")[1][:6]))


def test_every_controller_falling_is_not_a_success(tmp_path, capsys):
    """``--controllers A,B`` when both fall: status 3 (not 0), one line per fallen run,
    every run written and marked in its summary and in comparison.json."""
    gains, out = tmp_path / "absurd.toml", tmp_path / "run"
    gains.write_text(ABSURD_GAINS + ABSURD_GAINS.split("\n", 1)[1].replace("hlpid", "pidff"))
    assert main(["walk", "--controllers", "hlpid,pidff", "--gains", str(gains), "--out",
                 str(out), "--no-progress"]) == EXIT_FELL
    printed = capsys.readouterr()
    err = printed.err.strip().splitlines()
    assert [line.split(":")[1].strip() for line in err] == ["hlpid", "pidff"], err
    for unit in ("max |e| [deg]", "[mm]", "[N·m]", "[A]", "RTF [-]"):  # shown, not markup
        assert unit in printed.out, unit
    comparison = json.loads((out / "comparison.json").read_text())
    for name in ("hlpid", "pidff"):
        assert comparison[name]["fell"]
        assert json.loads((out / f"{name}_summary.json").read_text())["fell"]
