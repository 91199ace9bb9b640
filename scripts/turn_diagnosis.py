"""What the soles carry in a walk: the plan's free vertical moment and, in simulation, each
sole's contact force and vertical moment per single and double support (issue 13,
turn_left; numbers in docs/walking.md "Turning (turn_left)").

Usage: ``PYTHONPATH=. python scripts/turn_diagnosis.py [GAIT] [--stop-s T]``
(GAIT: a file in ``gaits/``, default ``turn_left``; the stabilizer as the scenario says).

- The plan: Pinocchio RNEA of the planned (q, v, a) gives the ground wrench; its vertical
  moment about the whole-body ZMP is the free moment the stance sole must carry [N·m]
  (max per phase).
- The walk (``run_walk``, i-PID, seed 0, up to ``--stop-s``): a recorder sums each sole's
  four corner forces (``mj_contactForce``, world frame, the floor's force on the sole) and
  their vertical moment about the sole site. Printed per phase: the normal force range,
  the largest tangential force and |M_z| per sole. A recorder, not a controller, reads
  MuJoCo's state here.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin

from rh2_sim.planning import HumanoidModel, load_scenario, plan_gait
from rh2_sim.robot import FLOOR_NAME
from rh2_sim.walk.config import WalkConfig
from rh2_sim.walk.run import run_walk

SIDES = ("left", "right")


class SoleContactRecorder:
    """Per tick and sole: the floor's force on the sole (world, [N]) and its vertical moment
    about the sole site [N·m], from the sole's corner contacts."""

    def start(self, n_tick: int, stepper) -> None:
        self.m, self.d = stepper.plant.model, stepper.plant.data
        self.geoms = [self.m.geom(f"{s}_sole").id for s in SIDES]
        self.sites = [self.m.site(f"{s}_sole").id for s in SIDES]
        self.floor = self.m.geom(FLOOR_NAME).id
        self.force = np.zeros((n_tick, 2, 3))
        self.moment = np.zeros((n_tick, 2))
        self.n = 0

    def record(self, k: int, stepper) -> None:
        wrench = np.zeros(6)
        for i in range(self.d.ncon):
            con = self.d.contact[i]
            for f, geom in enumerate(self.geoms):
                if geom not in (con.geom1, con.geom2):
                    continue
                mujoco.mj_contactForce(self.m, self.d, i, wrench)
                world = con.frame.reshape(3, 3).T @ wrench[:3]  # on geom2, from geom1
                world = world if con.geom2 == geom else -world
                r = con.pos - self.d.site_xpos[self.sites[f]]
                self.force[k, f] += world
                self.moment[k, f] += r[0] * world[1] - r[1] * world[0]
        self.n = k + 1

    def result(self):
        return self.force[:self.n], self.moment[:self.n]


def plan_free_moment_nm(robot: HumanoidModel, plan) -> np.ndarray:
    """Vertical moment about the whole-body ZMP of the plan's ground wrench [N·m], (n_t,)."""
    data = robot.model.createData()
    out = np.empty(plan.n_samples)
    for k in range(plan.n_samples):
        tau = pin.rnea(robot.model, data, plan.configuration[k],
                       plan.generalized_velocity[k], plan.generalized_acceleration[k])
        w = pin.XYZQUATToSE3(plan.configuration[k, :7]).act(pin.Force(tau[:6]))
        f, n = w.linear, w.angular
        zmp = (-n[1] / f[2], n[0] / f[2])
        out[k] = n[2] - (zmp[0] * f[1] - zmp[1] * f[0])
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("gait", nargs="?", default="turn_left")
    parser.add_argument("--stop-s", type=float, default=None)
    args = parser.parse_args()
    scenario = load_scenario(Path("gaits") / f"{args.gait}.toml")
    plan = plan_gait(scenario)
    moment = plan_free_moment_nm(HumanoidModel(scenario.robot), plan)
    print(f"{args.gait}: the plan's free vertical moment per phase [N·m] (plan time)")
    for i, phase in enumerate(plan.gait.phases):
        sel = plan.phase == i
        if sel.any():
            print(f"  {phase.name:24s} {phase.start_s:5.2f}-{phase.stop_s:5.2f} s  "
                  f"max |M_z| {np.abs(moment[sel]).max():6.2f}")
    config = WalkConfig(scenario=scenario, controller="ipid", noise_seed=0)
    recorder = SoleContactRecorder()
    result = run_walk(config, plan, recorders=(recorder,), stop_s=args.stop_s)
    force, mz = recorder.result()
    t = result.joints.time_s[:force.shape[0]]
    print("simulation (simulation time = plan time + settle): per phase and sole, f_n "
          "min/max [N], max |f_t| [N], max |M_z| [N·m]")
    for phase in plan.gait.phases:
        a, b = phase.start_s + config.settle_s, phase.stop_s + config.settle_s
        sel = (t >= a) & (t < b)
        if not sel.any():
            continue
        cells = []
        for f, side in enumerate(SIDES):
            fn = force[sel, f, 2]
            ft = np.hypot(force[sel, f, 0], force[sel, f, 1])
            cells.append(f"{side[0].upper()} {fn.min():4.0f}/{fn.max():4.0f} {ft.max():5.1f} "
                         f"{np.abs(mz[sel, f]).max():5.1f}")
        print(f"  {phase.name:24s} {a:5.2f}-{b:5.2f} s  " + " | ".join(cells))


if __name__ == "__main__":
    main()
