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

STUDY = ["montecarlo", "--samples", "16", "--batch-size", "2", "--duration", "0.1",
         "--pre-roll", "0.05", "--workers", "1", "--controllers", "pidff,ipid"]
WAIT_S = 60.0
ROOT = Path(__file__).resolve().parents[2]


def _start(out: Path, *extra: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "rh2_sim.cli", *STUDY, "--out", str(out),
                             *extra], cwd=ROOT, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def _wait_for_batches(proc: subprocess.Popen, out: Path, n: int) -> None:
    batches = out.with_name(out.name + ".partial") / "batches"
    deadline = time.monotonic() + WAIT_S
    while len(list(batches.glob("batch_*.parquet"))) < n:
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

    proc = _start(broken, "--resume")
    _wait_for_batches(proc, broken, 3)
    os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C
    _, err = proc.communicate(timeout=WAIT_S)
    if proc.returncode != 0:  # (0 only if the last batch landed before the signal)
        assert proc.returncode == 130, err
        assert err.strip().splitlines()[-1] == "rh2-sim montecarlo: interrupted", err
        assert "Traceback" not in err
        assert not broken.exists()
        assert main([*STUDY, "--out", str(broken), "--resume"]) == 0

    assert without_run_blocks(json.loads((broken / "summary.json").read_text())) == \
        without_run_blocks(json.loads((whole / "summary.json").read_text()))
    assert pq.read_table(broken / "results.parquet").equals(
        pq.read_table(whole / "results.parquet"))
    assert not broken.with_name("broken.partial").exists()
