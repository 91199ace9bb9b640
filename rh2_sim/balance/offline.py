"""The stabilizer's estimate of a recorded walk, computed afterwards from its recordings
(the encoders of ``joints.npz``, the IMU and F/T of ``sensors.npz``: with the stabilizer on,
exactly the readings it used). For a replay (stabilizer off) this is the DCM error the
stabilizer would have measured: the comparison of the two runs on the same estimator.
Without the step adjustment's frame (:mod:`rh2_sim.balance.step_adjustment`): with it on,
equal to the online estimate only until a foothold is adjusted."""

from __future__ import annotations

import numpy as np

from rh2_sim.balance.estimator import estimate_tick
from rh2_sim.balance.law import StabilizerLaw
from rh2_sim.balance.linearisation import linearise_plan
from rh2_sim.robot.contact import STANDARD_GRAVITY_M_S2
from rh2_sim.walk.run import WalkResult

__all__ = ["estimated_errors", "held_encoder_rad"]


def held_encoder_rad(result: WalkResult) -> np.ndarray:
    """The encoder readings the stabilizer used [rad], (n_tick, n_joint): each joint's
    last valid sample where a frame was lost (tick 0's reading before any valid one)."""
    enc, valid = result.joints.encoder_rad[:, 0], result.joints.sample_valid[:, 0].copy()
    valid[0] = True
    n = enc.shape[0]
    last = np.maximum.accumulate(np.where(valid, np.arange(n)[:, None], 0), axis=0)
    return enc[last, np.arange(enc.shape[1])]


def estimated_errors(result: WalkResult) -> tuple[np.ndarray, np.ndarray]:
    """(filtered CoM error, DCM error) [m], each (n_tick, 2), of ``result`` as the
    stabilizer estimates them (:mod:`rh2_sim.balance.stabilizer`)."""
    cfg = result.config
    sc = cfg.scenario
    lin = linearise_plan(result.plan, cfg.robot, (sc.robot.left_sole_frame,
                                                  sc.robot.right_sole_frame),
                         result.legs.joint_names)
    t = result.time_s
    dt_plan = float(result.plan.time_s[1] - result.plan.time_s[0])
    sample = np.clip(np.round((t - sc.bus.sensor_delay_s - cfg.settle_s) / dt_plan)
                     .astype(int), 0, lin.n_samples - 1)
    sens, encoder = result.sensors, held_encoder_rad(result)
    law = StabilizerLaw(sc.stabilizer, float(np.sqrt(STANDARD_GRAVITY_M_S2
                                                     / lin.com_height_m)),
                        sc.bus.cycle_s, n=1)
    com, dcm = np.empty((t.size, 2)), np.empty((t.size, 2))
    for k, s in enumerate(sample.tolist()):  # the online stabilizer's tick, once per tick
        com_error, zmp, loaded = estimate_tick(lin, s, encoder[k],
                                               sens.imu_orientation_wxyz[k],
                                               sens.foot_normal_force_n[k], sens.foot_cop_m[k])
        law.step(com_error, zmp - lin.zmp_m[s], loaded, lin.sole_yaw_rad[s][None],
                 correct=False)
        com[k], dcm[k] = law.com_error_m[0], law.dcm_error_m[0]
    return com, dcm
