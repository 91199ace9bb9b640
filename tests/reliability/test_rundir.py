"""The atomic run directory: complete or absent, never overwritten, clear errors."""

from __future__ import annotations

import pytest

from rh2_sim.errors import ConfigError
from rh2_sim.rundir import atomic_run_dir, check_destination, partial_path, write_atomic


class _Boom(Exception):
    pass


def test_complete_run_appears_in_one_rename(tmp_path):
    out = tmp_path / "a" / "run"
    with atomic_run_dir(out) as tmp:
        assert tmp == partial_path(out) and not out.exists()
        (tmp / "summary.json").write_text("{}")
    assert (out / "summary.json").read_text() == "{}"
    assert not partial_path(out).exists()


def test_a_failure_inside_leaves_nothing(tmp_path):
    out = tmp_path / "run"
    with pytest.raises(_Boom), atomic_run_dir(out) as tmp:
        (tmp / "half.npz").write_bytes(b"x")
        raise _Boom
    assert not out.exists() and not partial_path(out).exists()


def test_a_finished_run_is_kept_unless_overwrite(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    (out / "summary.json").write_text("old")
    with pytest.raises(ConfigError, match="already holds a finished run"):
        with atomic_run_dir(out):
            pass
    assert (out / "summary.json").read_text() == "old"
    with atomic_run_dir(out, overwrite=True) as tmp:
        (tmp / "summary.json").write_text("new")
    assert (out / "summary.json").read_text() == "new"
    assert [p.name for p in tmp_path.iterdir()] == ["run"]


def test_a_stale_partial_from_a_killed_run_is_replaced(tmp_path):
    out = tmp_path / "run"
    partial_path(out).mkdir()
    (partial_path(out) / "junk").write_text("killed")
    with atomic_run_dir(out) as tmp:
        assert not (tmp / "junk").exists()
    assert sorted(p.name for p in out.iterdir()) == []


@pytest.mark.parametrize("where, message", [
    ("file/run", "is not a directory"),
    ("file", "is a file"),
])
def test_bad_destinations_are_named(tmp_path, where, message):
    (tmp_path / "file").write_text("x")
    with pytest.raises(ConfigError, match=message):
        check_destination(tmp_path / where)


def test_unwritable_parent(tmp_path):
    with pytest.raises(ConfigError, match="'/proc' is not writable"):
        check_destination("/proc/rh2-sim-test/run")


def test_write_atomic_replaces_whole_files(tmp_path):
    path = tmp_path / "gains.toml"
    path.write_text("old")
    write_atomic(path, "new")
    assert path.read_text() == "new"
    assert [p.name for p in tmp_path.iterdir()] == ["gains.toml"]


def test_write_atomic_keeps_the_file_mode(tmp_path):
    import os
    import stat

    old = tmp_path / "old.toml"
    old.write_text("old")
    old.chmod(0o640)
    write_atomic(old, "new")
    assert stat.S_IMODE(old.stat().st_mode) == 0o640  # not mkstemp's 0o600
    umask = os.umask(0o022)
    try:
        new = write_atomic(tmp_path / "new.toml", "new")
    finally:
        os.umask(umask)
    assert stat.S_IMODE(new.stat().st_mode) == 0o644  # as open() would create it
