"""CLI: error paths are one line; a short run writes a complete run directory."""

import json

import pytest

from rh2_sim.cli import main


def _err(capsys):
    return capsys.readouterr().err.strip()


def test_bad_controller(capsys):
    assert main(["joint", "--controller", "pid,ipd"]) == 2
    msg = _err(capsys)
    assert "ipd" in msg and "choose one of" in msg and len(msg.splitlines()) == 1


def test_bad_scenario_and_duration(capsys, tmp_path):
    assert main(["joint", "--scenario", "papr"]) == 2
    assert "did you mean 'paper'" in _err(capsys)
    assert main(["joint", "--duration", "-1"]) == 2
    assert "--duration" in _err(capsys)
    assert main(["tune", "--budget", "0"]) == 2
    assert "--budget" in _err(capsys)


def test_short_run_writes_run_directory(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["joint", "--controller", "pid,pidff", "--duration", "0.12", "--pre-roll",
                 "0.05", "--out", str(out)]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    # the console names the wall time as wall time, next to the simulated span
    assert "wall time" in last and "simulate 0.17 s of 2 controllers" in last, last
    assert {p.name for p in out.iterdir()} == {"scenario.toml", "summary.json", "run.json",
                                              "arrays.npz", "fig5.png"}
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["controllers"]) == {"pid", "pidff"}
    assert not list(tmp_path.glob(".*partial"))
    assert main(["joint", "--out", str(out)]) == 2  # never overwrite a finished run


# -- one vocabulary (issue 15 item 17) ------------------------------------------------------

SUBCOMMANDS = ("walk", "view", "plan", "model", "joint", "tune", "domain", "montecarlo")


def _parser(name):
    import argparse

    from rh2_sim.cli import build_parser

    parser = build_parser([name])
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices[name]


def test_every_option_shows_its_default_the_same_way():
    """Each option that takes a value ends its help with ``(default: X)``; the shared ones
    are spelt alike everywhere."""
    for name in SUBCOMMANDS:
        p = _parser(name)
        for action in p._actions:
            if not action.option_strings or action.nargs == 0:
                continue  # positionals and flags
            assert action.help.rstrip().endswith(")") and "(default: " in action.help, (
                name, action.option_strings, action.help)
            assert action.help.count("(default: ") == 1, (name, action.help)
        options = {s for a in p._actions for s in a.option_strings}
        if name in ("walk", "plan", "joint", "tune", "domain", "montecarlo"):
            assert "--scenario" in options, name
        if name in ("walk", "joint", "tune", "domain", "montecarlo"):
            assert {"--controllers", "--controller"} <= options, name
        if name in ("walk", "joint", "domain", "montecarlo"):
            assert "--no-progress" in options, name
        assert "--debug" in options, name


def test_controllers_all_and_alias_mean_the_same():
    from rh2_sim.commands.options import controller_names
    from rh2_sim.control import CONTROLLER_NAMES

    assert controller_names("all") == tuple(CONTROLLER_NAMES)
    assert controller_names(" pid, ipid ") == ("pid", "ipid")
    a = _parser("domain").parse_args(["--controller", "pid"])
    b = _parser("domain").parse_args(["--controllers", "pid"])
    assert a.controllers == b.controllers == "pid"


def test_positional_scenario_is_a_shorthand_for_the_option():
    from rh2_sim.commands.options import scenario_arg
    from rh2_sim.errors import ConfigError

    p = _parser("walk")
    assert str(scenario_arg(p.parse_args([]))) == "gaits/acyclic_step.toml"
    assert scenario_arg(p.parse_args(["x.toml"])) == "x.toml"
    assert scenario_arg(p.parse_args(["--scenario", "x.toml"])) == "x.toml"
    assert scenario_arg(p.parse_args(["x.toml", "--scenario", "x.toml"])) == "x.toml"
    assert scenario_arg(_parser("plan").parse_args(["--scenario", "y.toml"])) == "y.toml"
    with pytest.raises(ConfigError, match="scenario given twice"):
        scenario_arg(_parser("plan").parse_args(["x.toml", "--scenario", "y.toml"]))


def test_debug_after_the_subcommand_shows_the_traceback():
    from rh2_sim.errors import ConfigError

    with pytest.raises(ConfigError, match="did you mean 'ipid'"):
        main(["joint", "--debug", "--controllers", "ipd"])
    with pytest.raises(ConfigError, match="did you mean 'ipid'"):
        main(["--debug", "walk", "--controllers", "ipd"])


def test_view_refuses_a_file_that_is_not_a_recording(tmp_path, capsys, monkeypatch):
    import subprocess

    summary = tmp_path / "summary.json"
    summary.write_text("{}\n")
    def no_viewer(*args, **kwargs):
        pytest.fail("the viewer was started")

    monkeypatch.setattr(subprocess, "call", no_viewer)
    assert main(["view", str(summary)]) == 2
    err = _err(capsys)
    assert "is not a Rerun recording" in err and ".rrd" in err and len(err.splitlines()) == 1
    assert main(["view", str(tmp_path)]) == 2  # a directory
    assert "is not a Rerun recording" in _err(capsys)


def test_progress_bar_on_stderr_only_on_a_terminal_unless_refused(monkeypatch):
    import io

    from rh2_sim.progress import progress_bar, progress_enabled

    class Tty(io.StringIO):
        def isatty(self):
            return True

    monkeypatch.setattr("sys.stderr", io.StringIO())
    assert not progress_enabled()
    monkeypatch.setattr("sys.stderr", Tty())
    assert progress_enabled() and not progress_enabled(no_progress=True)
    bar, task = progress_bar("walk ipid", 2.0, unit="s", enabled=True)
    assert bar.console.stderr and not bar.disable
    bar, _ = progress_bar("x", 3, unit="samples", enabled=False)
    assert bar.disable


def test_table_1_headers_show_their_units(tmp_path, capsys):
    assert main(["joint", "--controllers", "pid", "--duration", "0.05", "--pre-roll", "0.05",
                 "--out", str(tmp_path / "run"), "--no-progress"]) == 0
    out = capsys.readouterr().out
    for header in ("mean|e| [rad]", "median|e| [rad]", "max|e| [rad]", "RMS e [rad]",
                   "[-]", "centroid [Hz]", "saturated [%]", "[rad]"):
        assert header in out, header
def test_joint_says_which_controllers_a_gains_file_leaves_on_defaults(tmp_path, capsys):
    gains = tmp_path / "only_hlpid.toml"
    gains.write_text("[hlpid]\nkp = 0.2\n")
    assert main(["joint", "--controller", "pid,hlpid", "--gains", str(gains), "--duration",
                 "0.05", "--pre-roll", "0", "--out", str(tmp_path / "run")]) == 0
    err = " ".join(capsys.readouterr().err.split())  # rich may wrap the long path
    assert "has no table for pid: package defaults" in err
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["gains"]["hlpid"]["kp"] == 0.2
