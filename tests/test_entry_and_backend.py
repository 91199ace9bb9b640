"""``python -m rh2_sim`` is the ``rh2-sim`` command; importing the package or writing its
figures never selects or switches matplotlib's backend."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_python_m_rh2_sim_is_the_command():
    proc = subprocess.run([sys.executable, "-m", "rh2_sim", "model"], capture_output=True,
                          text=True, timeout=60, env={**os.environ, "PYTHONPATH": str(REPO)})
    assert proc.returncode == 2
    assert proc.stderr.strip().endswith("nothing to do; use: rh2-sim model --check")


_BACKEND = """
import sys
import matplotlib
matplotlib.use("svg")
import numpy as np, pyarrow as pa
import rh2_sim.planning, rh2_sim.walk.figures, rh2_sim.walk.balance_figures, rh2_sim.studies.figures
from rh2_sim.studies.robustness.report import plot_fig6
table = pa.table({"controller": ["pid"] * 4, "j_tot": np.array([0.1, 0.2, 3.0, np.inf])})
plot_fig6(table, ["pid"], 1.0, sys.argv[1])
print(matplotlib.get_backend(), "matplotlib.pyplot" in sys.modules)
"""


def test_figures_leave_the_matplotlib_backend_alone(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    env["PYTHONPATH"] = str(REPO)
    png = tmp_path / "fig6.png"
    proc = subprocess.run([sys.executable, "-c", _BACKEND, str(png)], capture_output=True,
                          text=True, timeout=120, env=env)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["svg", "False"]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
