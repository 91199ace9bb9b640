"""A Monte Carlo study killed (SIGKILL) or interrupted (SIGINT) resumes with ``--resume``
to the same final result as an uninterrupted run; meanwhile the run directory never looks
complete."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq

from rh2_sim.cli import main
from rh2_sim.provenance import without_run_blocks

STUDY = ["montecarlo", "--samples", "32", "--batch-size", "2", "--duration", "0.1",
         "--pre-roll", "0.05", "--workers", "1", "--controllers", "pidff,ipid"]
WAIT_S = 60.0
ROOT = Path(__file__).resolve().parents[2]


def _start(out: Path, *extra: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "rh2_sim.cli", *STUDY, "--out", str(out),
                             *extra], cwd=ROOT, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def _batches(out: Path) -> list[Path]:
    return list((out.with_name(out.name + ".partial") / "batches").glob("batch_*.parquet"))


def _wait_for_batches(proc: subprocess.Popen, out: Path, n: int, *,
                      may_finish: bool = False) -> None:
    deadline = time.monotonic() + WAIT_S
    while len(_batches(out)) < n:
        if may_finish and proc.poll() is not None and out.exists():
            return  # it wrote its last batches and finished between two looks
        assert proc.poll() is None, "the study ended before it could be interrupted"
        assert time.monotonic() < deadline, "no batch written in time"
        time.sleep(0.02)


def test_sigkill_then_sigint_then_resume_gives_the_uninterrupted_result(tmp_path, capsys):
    whole, broken = tmp_path / "whole", tmp_path / "broken"
    assert main([*STUDY, "--out", str(whole)]) == 0

    proc = _start(broken)
    _wait_for_batches(proc, broken, 1)
    os.killpg(proc.pid, signal.SIGKILL)  # the study and its worker processes
    proc.wait()
    assert not broken.exists(), "a killed study must not look complete"

    # wait for a batch the resumed study wrote itself: a signal that lands while the new
    # interpreter is still starting (before Python installs its SIGINT handler) kills it
    # outright, which is no test of the study (a fast machine may have written every
    # batch it waits for before the SIGKILL landed)
    kept = len(_batches(broken))
    proc = _start(broken, "--resume")
    _wait_for_batches(proc, broken, kept + 1, may_finish=True)
    os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C
    _, err = proc.communicate(timeout=WAIT_S)
    # the study may have finished before the signal landed (then it is complete, whatever
    # the signal did to the exiting interpreter); otherwise it stopped as a Ctrl-C should
    if not broken.exists():
        assert proc.returncode == 130, err
        assert err.strip().splitlines()[-1] == "rh2-sim montecarlo: interrupted", err
        assert "Traceback" not in err
        assert main([*STUDY, "--out", str(broken), "--resume"]) == 0

    assert without_run_blocks(json.loads((broken / "summary.json").read_text())) == \
        without_run_blocks(json.loads((whole / "summary.json").read_text()))
    assert pq.read_table(broken / "results.parquet").equals(
        pq.read_table(whole / "results.parquet"))
    assert not broken.with_name("broken.partial").exists()


def _children(pid: int) -> list[int]:
    kids = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                kids.append(int(d.name))
    return kids


def _running(pid: int) -> bool:
    """Alive and not a zombie (an orphan's zombie may wait for a container's init)."""
    try:
        return (Path(f"/proc/{pid}") / "stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def test_killing_the_study_alone_ends_its_workers(tmp_path):
    """Issue 15 item 6: `kill -9` of the study's process (not its group) left both workers
    and the resource tracker running; now they end within a few seconds."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "rh2_sim.cli", "montecarlo", "--samples", "8", "--duration",
         "2", "--pre-roll", "0.2", "--batch-size", "2", "--workers", "2",
         "--out", str(tmp_path / "M")], cwd=ROOT, start_new_session=True,
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    kids: list[int] = []
    try:
        deadline = time.monotonic() + WAIT_S
        while len(kids) < 3:  # the resource tracker and two workers
            assert proc.poll() is None and time.monotonic() < deadline, "no workers started"
            time.sleep(0.05)
            kids = _children(proc.pid)
        time.sleep(0.5)  # let the workers get into their batches
        os.kill(proc.pid, signal.SIGKILL)  # the parent alone
        proc.wait()
        deadline = time.monotonic() + 5.0
        while any(map(_running, kids)) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not [k for k in kids if _running(k)], "orphaned processes still running"
    finally:
        for k in kids:
            if _running(k):
                os.kill(k, signal.SIGKILL)
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)


class _Stop(Exception):
    pass


def test_a_truncated_batch_file_is_computed_again_on_resume(tmp_path, capsys):
    """A batch file cut short (disk full, a copy gone wrong) is named on one line on
    --resume and computed again: the result equals an uninterrupted run's."""
    from concurrent.futures import ThreadPoolExecutor

    from rh2_sim.studies.batch_store import BatchStore
    from rh2_sim.studies.robustness.montecarlo import run_montecarlo
    from rh2_sim.studies.robustness.study import McStudy

    study = McStudy(samples=4, batch_size=1, pre_roll_s=0.02, duration_s=0.05)
    whole, broken = tmp_path / "whole", tmp_path / "broken"

    def stop_after_three(k):
        if k == 2:
            raise _Stop

    with ThreadPoolExecutor(1) as ex:
        run_montecarlo(study, whole, ex)
        try:
            run_montecarlo(study, broken, ex, on_batch=stop_after_three, max_in_flight=1)
        except _Stop:
            pass
        bad = BatchStore(broken).batch_path(1)
        bad.write_bytes(bad.read_bytes()[:100])
        capsys.readouterr()
        run_montecarlo(study, broken, ex, resume=True)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and repr(str(bad)) in err[0], err
    assert "computing batch 1 again" in err[0]
    assert json.loads((broken / "run.json").read_text())["timing"]["batches_run"] == 2
    assert pq.read_table(broken / "results.parquet").equals(
        pq.read_table(whole / "results.parquet"))
