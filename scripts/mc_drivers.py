"""What drives J_tot in a Monte Carlo study: the numbers behind docs/reproduction.md.

    python scripts/mc_drivers.py RUN_DIR [--controller pidff]

Reads ``RUN_DIR/results.parquet`` (``rh2-sim montecarlo``) and prints, per controller, the
number of samples with J_tot >= 1, the paired comparisons, and for ``--controller`` the
Pearson correlation of its J_tot with every drawn value and the medians of f_u and A_u
over its valid and invalid samples.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

from rh2_sim.studies.joint_case import SYMBOLS


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--controller", default="pidff")
    ap.add_argument("--valid-j-tot", type=float, default=0.2)
    args = ap.parse_args()
    table = pq.read_table(args.run_dir / "results.parquet")
    cols = {c: table[c].to_numpy(zero_copy_only=False) for c in table.column_names}
    names = list(dict.fromkeys(cols["controller"]))
    j = {n: cols["j_tot"][cols["controller"] == n] for n in names}  # sample-major rows
    out = {"samples": int(j[names[0]].size),
           "j_tot_at_least_1": {n: int(np.sum(j[n] >= 1.0)) for n in names},
           "paired_lower_j_tot": {f"{a} < {b}": int(np.sum(j[a] < j[b]))
                                  for a in names for b in names if a != b}}
    mine = cols["controller"] == args.controller
    jc = j[args.controller]
    finite = np.isfinite(jc)
    corr = {}
    for s in SYMBOLS:
        x = cols[s][mine][finite]
        if np.ptp(x) > 0:
            corr[s] = round(float(np.corrcoef(x, jc[finite])[0, 1]), 3)
    valid = jc <= args.valid_j_tot
    out[args.controller] = {
        "corr_j_tot_with": corr,
        "median_f_u_hz": {"valid": float(np.median(cols["f_u"][mine][valid])),
                          "invalid": float(np.median(cols["f_u"][mine][~valid]))},
        "median_A_u_rad": {"valid": float(np.median(cols["A_u"][mine][valid])),
                           "invalid": float(np.median(cols["A_u"][mine][~valid]))},
    }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
