"""The atomic run directory: complete or absent, never overwritten, never mixed with another
run's, never deleting what it did not create, clear errors."""

from __future__ import annotations

import os
import stat
import subprocess
import sys
from pathlib import Path

import pyarrow as pa
import pytest

from rh2_sim.errors import ConfigError
from rh2_sim.run_directory import atomic_run_dir, check_destination, partial_path, write_atomic
from rh2_sim.studies.batch_store import BatchStore

ROOT = Path(__file__).resolve().parents[2]


class _Boom(Exception):
    pass


def _names(path: Path) -> list[str]:
    return sorted(p.name for p in path.iterdir())


def test_complete_run_appears_in_one_rename(tmp_path):
    out = tmp_path / "a" / "run"
    with atomic_run_dir(out) as tmp:
        assert tmp.parent == out.parent and tmp.name.startswith(".run.partial-")
        assert not out.exists()
        (tmp / "summary.json").write_text("{}")
    assert (out / "summary.json").read_text() == "{}"
    assert _names(out.parent) == ["run"], "no temporary or lock file may stay behind"


def test_a_failure_inside_leaves_nothing(tmp_path):
    out = tmp_path / "new" / "run"
    with pytest.raises(_Boom), atomic_run_dir(out) as tmp:
        (tmp / "half.npz").write_bytes(b"x")
        raise _Boom
    assert _names(tmp_path) == [], "not even the parent directory it created"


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
    assert _names(tmp_path) == ["run"]


def test_a_users_partial_directory_is_never_deleted(tmp_path):
    """Issue 15 item 4: `rh2-sim plan --out p` removed p.partial/precious.txt."""
    out = tmp_path / "p"
    partial_path(out).mkdir()
    (partial_path(out) / "precious.txt").write_text("mine")
    with atomic_run_dir(out) as tmp:
        (tmp / "summary.json").write_text("{}")
    assert (partial_path(out) / "precious.txt").read_text() == "mine"
    assert _names(out) == ["summary.json"]


def test_a_run_appearing_meanwhile_is_not_replaced(tmp_path):
    """Even an empty directory (which a plain rename replaces) made while we ran."""
    out = tmp_path / "run"
    with pytest.raises(ConfigError, match="already holds a finished run"):
        with atomic_run_dir(out) as tmp:
            (tmp / "summary.json").write_text("{}")
            out.mkdir()
    assert _names(out) == [] and _names(tmp_path) == ["run"]


def _hold(out: Path) -> subprocess.Popen:
    """Another process that claims ``out`` and holds it until its stdin closes."""
    code = ("import sys; from rh2_sim.claims import claim; claim(sys.argv[1]); "
            "print('held', flush=True); sys.stdin.read()")
    proc = subprocess.Popen([sys.executable, "-c", code, str(out)], cwd=ROOT, text=True,
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert proc.stdout.readline() == "held\n"
    return proc


def test_a_second_run_on_the_same_out_stops_at_once(tmp_path):
    """Issue 15 item 3 (the mechanism): while another run writes X, a run on X stops with
    one line naming it; once that run is gone (here: it dies without releasing), X is free."""
    out = tmp_path / "X"
    holder = _hold(out)
    try:
        with pytest.raises(ConfigError, match=rf"'{out}' is being written by another run "
                                              rf"\(pid {holder.pid}\)"):
            check_destination(out)
        with pytest.raises(ConfigError, match="being written by another run"):
            BatchStore.open(out, {"study": 1})
        assert not out.exists() and not partial_path(out).exists()
    finally:
        holder.stdin.close()
        holder.wait()
    with atomic_run_dir(out) as tmp:
        (tmp / "summary.json").write_text("{}")
    assert _names(tmp_path) == ["X"]


def test_two_concurrent_runs_on_the_same_out_do_not_mix(tmp_path):
    """Issue 15 item 3 end to end: two `rh2-sim plan` of different scenarios on one --out:
    one wins, the other exits 2 with one line, the directory is the winner's alone."""
    out = tmp_path / "X"
    cmd = [sys.executable, "-m", "rh2_sim.cli", "plan"]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    procs = [subprocess.Popen([*cmd, f"gaits/{name}.toml", "--out", str(out)], cwd=ROOT,
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                              text=True) for name in ("acyclic_step", "short_step_right")]
    results = [(p.wait(timeout=120), p.stderr.read()) for p in procs]
    codes = sorted(code for code, _ in results)
    assert codes == [0, 2], results
    winner = [code for code, _ in results].index(0)
    err = results[1 - winner][1].strip().splitlines()
    assert len(err) == 1 and ("being written by another run" in err[0]
                              or "already holds a finished run" in err[0]), err
    assert _names(out) == ["plan.npz", "plan.png", "scenario.toml", "summary.json"]
    name = ("acyclic_step", "short_step_right")[winner]
    assert f'name = "{name}"' in (out / "scenario.toml").read_text()
    assert _names(tmp_path) == ["X"]


def test_files_get_the_umask_mode(tmp_path):
    """Issue 15 item 13: run files were 0600 (mkstemp); now what the umask gives."""
    def mode(p):
        return stat.S_IMODE(p.stat().st_mode)

    old = os.umask(0o027)
    try:
        write_atomic(tmp_path / "gains.toml", "x")
        assert mode(tmp_path / "gains.toml") == 0o640
        with atomic_run_dir(tmp_path / "run") as tmp:
            (tmp / "summary.json").write_text("{}")
        BatchStore.open(tmp_path / "study", {"study": 1}).close()
    finally:
        os.umask(old)
    assert mode(tmp_path / "run") == 0o750
    assert mode(tmp_path / "run" / "summary.json") == 0o640
    assert mode(partial_path(tmp_path / "study")) == 0o750
    assert mode(partial_path(tmp_path / "study") / "manifest.json") == 0o640


def test_a_dangling_symlink_is_no_destination(tmp_path):
    (tmp_path / "out").symlink_to(tmp_path / "nowhere")
    with pytest.raises(ConfigError, match="'.*out' is a dangling symbolic link"):
        check_destination(tmp_path / "out")
    with pytest.raises(ConfigError, match="is not a directory"):
        check_destination(tmp_path / "out" / "run")
    assert _names(tmp_path) == ["out"]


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


# -- the resumable study store --------------------------------------------------------------

MANIFEST = {"samples": 4, "seed": 0}


def _interrupted(out: Path, manifest=MANIFEST, batches=(0, 1)) -> None:
    rd = BatchStore.open(out, manifest)
    for k in batches:
        rd.write_batch(k, pa.table({"x": [float(k), 1.0]}))
    rd.close()


def test_a_leftover_partial_says_how_to_go_on(tmp_path):
    """Issue 15 item 7: the message says --resume when it can, else what to delete."""
    out = tmp_path / "m"
    _interrupted(out)
    shown = repr(str(partial_path(out)))
    with pytest.raises(ConfigError) as exc:
        BatchStore.open(out, MANIFEST)
    assert "finish it with --resume" in str(exc.value) and f"delete {shown}" in str(exc.value)
    assert "2 batches done" in str(exc.value)
    with pytest.raises(ConfigError) as exc:
        BatchStore.open(out, {**MANIFEST, "seed": 1})
    assert "differs in seed" in str(exc.value) and f"delete {shown}" in str(exc.value)
    rd = BatchStore.open(out, MANIFEST, resume=True)
    assert rd.done() == {0, 1}
    rd.close()


def test_a_partial_that_is_not_a_study_is_left_alone(tmp_path):
    """A `<out>.partial` without a manifest is not ours: no --resume advice, not written
    into (the original code created batches/ and manifest.json in it on --resume)."""
    out = tmp_path / "m"
    partial_path(out).mkdir()
    (partial_path(out) / "precious.txt").write_text("mine")
    for resume in (False, True):
        with pytest.raises(ConfigError) as exc:
            BatchStore.open(out, MANIFEST, resume=resume)
        msg = str(exc.value)
        assert "no manifest.json" in msg and f"delete {str(partial_path(out))!r}" in msg
        assert "finish it with --resume" not in msg
    assert _names(partial_path(out)) == ["precious.txt"]
    assert _names(tmp_path) == ["m.partial"]


def test_a_truncated_batch_is_named_and_computed_again(tmp_path, capsys):
    out = tmp_path / "m"
    _interrupted(out, batches=(0, 1, 2))
    bad = BatchStore(out).batch_path(1)
    bad.write_bytes(bad.read_bytes()[: bad.stat().st_size // 2])
    rd = BatchStore.open(out, MANIFEST, resume=True)
    assert rd.done(rows=lambda k: 2) == {0, 2}
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and repr(str(bad)) in err[0] and "computing batch 1 again" in err[0]
    assert rd.done(rows=lambda k: 3) == set(), "a batch with the wrong row count is redone"
    rd.close()


def test_a_killed_runs_temporary_directory_is_named_not_deleted(tmp_path, capsys):
    out = tmp_path / "run"
    left = tmp_path / ".run.partial-999999-abcd"
    left.mkdir()
    (left / "plan.npz").write_bytes(b"half")
    with atomic_run_dir(out) as tmp:
        (tmp / "summary.json").write_text("{}")
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and repr(str(left)) in err[0] and "delete it" in err[0], err
    assert (left / "plan.npz").read_bytes() == b"half"
    assert _names(tmp_path) == [left.name, "run"]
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
