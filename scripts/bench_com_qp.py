"""How long planning takes, and how the CoM QP's size and time grow with the footsteps.

    PYTHONPATH=$PWD python scripts/bench_com_qp.py [--steps 3,6,10,20,40] [--repeats 3]
    PYTHONPATH=$PWD python scripts/bench_com_qp.py --plan acyclic_step,walk_forward,...

``--plan``: for each shipped gait, :func:`~rh2_sim.planning.plan_gait` on its robot, with
the wall and process (CPU, all threads) time of the CoM QP (``schedule_and_com``) and of
the whole plan, and the machine's load (run it with ``PYTHONPATH`` at another checkout to
time that version's planner on the same machine). Otherwise:

``gaits/walk_forward.toml`` with its ``[walk] steps`` replaced, on RH-2: the jerk knots,
the constraint times (planning knots ∪ control samples of the moving span), the
inequality rows (one per support-polygon edge per constraint time), and the time of
:func:`~rh2_sim.planning.planner.schedule_and_com` (contact schedule + CoM QP), best of
``--repeats`` wall and process (CPU) times, with the machine's load.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import time
from pathlib import Path

from rh2_sim.planning import HumanoidModel, load_scenario
from rh2_sim.planning.lipm import JerkBasis
from rh2_sim.planning.planner import schedule_and_com
from rh2_sim.planning.zmp_planner import _constraint_times

REPO = Path(__file__).resolve().parents[1]


def time_plans(gaits: list[str]) -> None:
    """Print the ``--plan`` table."""
    import rh2_sim.planning.planner as planner
    from rh2_sim.planning import plan_gait

    real, qp = planner.schedule_and_com, {}

    def timed(*args, **kwargs):
        wall, cpu = time.perf_counter(), time.process_time()
        out = real(*args, **kwargs)
        qp["wall"], qp["cpu"] = time.perf_counter() - wall, time.process_time() - cpu
        return out

    planner.schedule_and_com = timed
    print("| gait | samples | CoM QP wall / CPU [s] | plan_gait wall / CPU [s] | load |")
    print("|---|---|---|---|---|")
    for name in gaits:
        sc = load_scenario(REPO / "gaits" / f"{name}.toml")
        robot = HumanoidModel(sc.robot)
        wall, cpu = time.perf_counter(), time.process_time()
        plan = plan_gait(sc, robot)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        print(f"| {name} | {plan.n_samples} | {qp['wall']:.2f} / {qp['cpu']:.2f} | "
              f"{wall:.2f} / {cpu:.2f} | {os.getloadavg()[0]:.1f} |", flush=True)
    planner.schedule_and_com = real


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", default="3,6,10,20,40")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--plan", default=None, help="comma-separated shipped gait names")
    args = parser.parse_args(argv)
    if args.plan:
        time_plans(args.plan.split(","))
        return 0
    base = load_scenario(REPO / "gaits" / "walk_forward.toml")
    robot = HumanoidModel(base.robot)
    print("| steps | jerk knots | constraint times | inequality rows | QP wall [s] | "
          "QP CPU [s] | load |")
    print("|---|---|---|---|---|---|---|")
    for n in (int(s) for s in args.steps.split(",")):
        sc = dataclasses.replace(base, walk=dataclasses.replace(base.walk, steps=n))
        wall, cpu = [], []
        for _ in range(args.repeats):
            w, c = time.perf_counter(), time.process_time()
            schedule, com_plan, t = schedule_and_com(sc, robot)
            wall.append(time.perf_counter() - w)
            cpu.append(time.process_time() - c)
        basis: JerkBasis = com_plan.basis
        times = _constraint_times(basis, t)
        polygons, phase = schedule.polygons(), schedule.phase_index(times)
        rows = int(sum(polygons[k].vertices.shape[0] for k in phase))
        print(f"| {n} | {basis.n_knot} | {times.size} | {rows} | {min(wall):.2f} | "
              f"{min(cpu):.2f} | {os.getloadavg()[0]:.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
