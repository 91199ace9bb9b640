"""Pinocchio (URDF) vs MuJoCo (MJCF) pose agreement of any registered robot."""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator

import mujoco
import numpy as np
import pinocchio as pin

from rh2_sim.robot import ROOT_JOINT_NAME

POSE_TOL_M = 1e-9
ROT_TOL = 1e-9


def random_configs(pin_model, rng: np.random.Generator, n: int) -> Iterator[np.ndarray]:
    """Pinocchio configurations: base anywhere in a 2 m cube, any orientation, joints
    uniform within the URDF limits."""
    for _ in range(n):
        q = pin.randomConfiguration(pin_model)
        q[:3] = rng.uniform(-1.0, 1.0, 3)
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
        yield q


def mj_qpos(m: mujoco.MjModel, q: np.ndarray, joint_names) -> np.ndarray:
    """MuJoCo qpos of Pinocchio's ``q`` (quaternion xyzw → wxyz; rotors left at qpos0),
    whose joints are ``joint_names`` in order."""
    qpos = m.qpos0.copy()
    adr = m.joint(ROOT_JOINT_NAME).qposadr[0]
    qpos[adr:adr + 3] = q[:3]
    qpos[adr + 3:adr + 7] = [q[6], q[3], q[4], q[5]]
    for k, name in enumerate(joint_names):
        qpos[m.joint(name).qposadr[0]] = q[7 + k]
    return qpos


def assert_frames_agree(m: mujoco.MjModel, pin_model, frames: Iterable[str],
                        configs: Iterable[np.ndarray]) -> None:
    """Every frame's position and rotation agree at every configuration (trunk: a body,
    the others: sites)."""
    d = mujoco.MjData(m)
    pdata = pin_model.createData()
    for q in configs:
        d.qpos[:] = mj_qpos(m, q, pin_model.names[2:])
        mujoco.mj_kinematics(m, d)
        pin.framesForwardKinematics(pin_model, pdata, q)
        for name in frames:
            el = d.body(name) if name == "trunk" else d.site(name)
            ref = pdata.oMf[pin_model.getFrameId(name)]
            np.testing.assert_allclose(el.xpos, ref.translation, atol=POSE_TOL_M, err_msg=name)
            np.testing.assert_allclose(el.xmat.reshape(3, 3), ref.rotation, atol=ROT_TOL,
                                       err_msg=name)


MASS_TOL_KG = 1e-6
"""The drives' rotor bodies weigh 1e-9 kg each (12e-9 kg in all)."""
COM_TOL_M = 1e-9


def assert_mass_and_com_agree(m: mujoco.MjModel, pin_model,
                              configs: Iterable[np.ndarray]) -> None:
    """Total mass, and the whole-body CoM at every configuration."""
    d = mujoco.MjData(m)
    pdata = pin_model.createData()
    assert abs(float(np.sum(m.body_mass)) - pin.computeTotalMass(pin_model)) <= MASS_TOL_KG
    for q in configs:
        d.qpos[:] = mj_qpos(m, q, pin_model.names[2:])
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        com = pin.centerOfMass(pin_model, pdata, q)
        np.testing.assert_allclose(d.subtree_com[m.body("trunk").id], com, atol=COM_TOL_M)


def assert_only_soles_touch_the_floor(m: mujoco.MjModel, floor_name: str) -> None:
    """Contact filtering: a geom pair can collide iff it is a sole and the floor."""
    floor = m.geom(floor_name).id
    soles = {m.geom("left_sole").id, m.geom("right_sole").id}
    for a, b in itertools.combinations(range(m.ngeom), 2):
        collide = (m.geom_contype[a] & m.geom_conaffinity[b]) or (
            m.geom_contype[b] & m.geom_conaffinity[a])
        assert bool(collide) == ({a, b} & soles != set() and floor in (a, b)), (
            m.geom(a).name, m.geom(b).name)
