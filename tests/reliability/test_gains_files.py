"""Gains files are read strictly, by one shared helper (rh2_sim.gains_file): the walk's
leg gains and the single-joint tuned gains refuse the same bad files with one line, and a
misspelt table never leaves a controller silently on its package defaults."""

from __future__ import annotations

import pytest

from rh2_sim.errors import ConfigError
from rh2_sim.robot.registry import ROBOT_NAMES, robot_entry
from rh2_sim.studies.gains import DATA_DIR, load_gains
from rh2_sim.walk.gains import load_leg_gains

BAD_FILES = {  # name: (content, text of the message)
    "binary": (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", "is a binary file, not TOML text"),
    "not_utf8": (b"[ipid]\nnote = \"\xff\xfe\"\n", "is a binary file, not TOML text"),
    "empty": (b"", "no controller table; allowed: [pid], [hlpid]"),
    "comments_only": (b"# nothing here\n", "no controller table"),
    "misspelt_table": (b"[ipdi]\nkp = 0.1\n",
                       "unknown controller table [ipdi] (did you mean 'ipid'?)"),
    "scalar_at_top": (b"default = 5\n", "unknown controller table [default]"),
    "controller_not_a_table": (b"ipid = 5\n", "ipid = 5 is invalid; allowed: a table [ipid]"),
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
@pytest.mark.parametrize("reader", ["walk", "joint"])
def test_both_readers_refuse_the_same_bad_file(name, reader, tmp_path):
    content, message = BAD_FILES[name]
    path = tmp_path / f"{name}.toml"
    path.write_bytes(content)
    with pytest.raises(ConfigError) as exc:
        if reader == "walk":
            load_leg_gains("ipid", path)
        else:
            load_gains(path)
    assert message in str(exc.value) and str(path) in str(exc.value)
    assert len(str(exc.value).splitlines()) == 1


WALK_BAD = {
    "schema = 2\n[ipid]\nmode = \"literal\"\n": "schema = 2 is invalid; allowed: 1",
    "[ipid]\ndefault = 5\n": "ipid.default = 5 is invalid; allowed: a table of ipid's gains",
    "[ipid]\ndefault = { kpp = 0.1 }\n":
        ("unknown key 'kpp' in [ipid.default]; valid keys: ", "(did you mean 'kp'?)"),
    "[ipid]\ndefault = { alpha = -1.0 }\n":
        "ipid.default: alpha = -1.0 is invalid; allowed: a finite number > 0",
    "[ipid]\nmdoe = \"literal\"\n":
        "unknown key 'mdoe' in [ipid]; valid keys: mode, default, joint, note (did you mean "
        "'mode'?)",
    "[ipid]\njoint = { knee = { kp = \"x\" } }\n": "ipid.joint.knee: kp = 'x' is invalid",
    "[ipid]\njoint = 3\n": "ipid.joint = 3 is invalid",
    # a misspelt table is refused even when the asked controller's table is fine
    "[hlpid]\nmode = \"literal\"\n[adcr]\nmode = \"literal\"\n": "did you mean 'adrc'?",
}


@pytest.mark.parametrize("text", list(WALK_BAD))
def test_walk_gains_refuse_bad_tables(text, tmp_path):
    path = tmp_path / "gains.toml"
    path.write_text(text)
    with pytest.raises(ConfigError) as exc:
        load_leg_gains("hlpid" if "hlpid" in text else "ipid", path)
    expected = WALK_BAD[text]
    for fragment in (expected,) if isinstance(expected, str) else expected:
        assert fragment in str(exc.value), str(exc.value)


def test_walk_gains_absent_controller_gets_defaults_and_schema_is_optional(tmp_path):
    path = tmp_path / "gains.toml"
    path.write_text("[hlpid]\nmode = \"literal\"\ndefault = { kp = 0.3 }\n"
                    "joint = { knee = { ki = 1.0 } }\n")
    hl = load_leg_gains("hlpid", path)
    assert hl.for_joint("left_knee") == {"kp": 0.3, "ki": 1.0}
    assert hl.for_joint("left_hip_yaw") == {"kp": 0.3}
    adrc = load_leg_gains("adrc", path)
    assert adrc.mode == "literal" and dict(adrc.default) == {}


@pytest.mark.parametrize("path", [robot_entry(name).gains_path for name in ROBOT_NAMES])
def test_shipped_leg_gains_files_load(path):
    for name in ("pid", "hlpid", "pidff", "ipid", "ipid2", "adrc"):
        load_leg_gains(name, path)


@pytest.mark.parametrize("name", ["paper", "feasible"])
def test_shipped_tuned_gains_files_load(name):
    assert set(load_gains(DATA_DIR / "gains" / f"{name}.toml")) == {
        "pid", "hlpid", "pidff", "ipid", "ipid2", "adrc"}
