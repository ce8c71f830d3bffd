"""ftarm against Pinocchio on robots nobody here wrote (example-robot-data): chains and trees,
revolute (aligned and not), continuous and prismatic joints, meshes resolved through
package_dirs. FK, Jacobians, RNEA, M, C, G and ABA on random states to 1e-9."""

from __future__ import annotations

import numpy as np
import pytest

import ftarm

from .conftest import erd_share_dir, require

ROBOTS = [
    "ur_description/urdf/ur5_robot.urdf",
    "ur_description/urdf/ur10_robot.urdf",
    "panda_description/urdf/panda.urdf",
    "z1_description/urdf/z1.urdf",
    "xarm_description/urdf/xarm7.urdf",
    "so_arm_description/urdf/so100.urdf",
    "double_pendulum_description/urdf/double_pendulum_continuous.urdf",
    "allegro_hand_description/urdf/allegro_right_hand.urdf",
    "baxter_description/urdf/baxter.urdf",
    "pr2_description/urdf/pr2.urdf",
]
TOL = 1e-9
N_STATES = 10


class Pair:
    """One URDF loaded by both libraries, with the maps between their coordinates."""

    def __init__(self, rel: str):
        pin = require("pinocchio")
        self.pin = pin
        share = erd_share_dir()
        path = share / "example-robot-data" / "robots" / rel
        self.robot = ftarm.Robot.from_urdf(path, package_dirs=[share])
        self.model = pin.buildModelFromUrdf(str(path))
        self.data = self.model.createData()
        assert self.model.nv == self.robot.dof
        names = self.robot.joint_names
        # velocity index in Pinocchio of each ftarm joint
        self.vidx = np.array([self.model.joints[self.model.getJointId(n)].idx_v for n in names])
        self.qidx = [(self.model.joints[self.model.getJointId(n)].idx_q, self.model.joints[self.model.getJointId(n)].nq) for n in names]

    def pin_q(self, q):
        out = np.zeros(self.model.nq)
        for k, (iq, nq) in enumerate(self.qidx):
            if nq == 1:
                out[iq] = q[k]
            else:  # continuous joint: (cos, sin)
                out[iq : iq + 2] = np.cos(q[k]), np.sin(q[k])
        return out

    def pin_v(self, v):
        out = np.zeros(self.model.nv)
        out[self.vidx] = v
        return out

    def from_pin_v(self, v):
        return np.asarray(v)[self.vidx]

    def from_pin_mat(self, m):
        return np.asarray(m)[np.ix_(self.vidx, self.vidx)]

    def random_state(self, rng):
        lim = self.robot.limits
        lo = np.where(np.isfinite(lim["lower"]), lim["lower"], -np.pi)
        hi = np.where(np.isfinite(lim["upper"]), lim["upper"], np.pi)
        q = rng.uniform(lo, hi)
        return q, rng.uniform(-2, 2, self.robot.dof), rng.uniform(-3, 3, self.robot.dof)


@pytest.fixture(scope="module", params=ROBOTS, ids=lambda r: r.split("/")[-1])
def pair(request):
    return Pair(request.param)


def close(ours, theirs, what):
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=TOL, err_msg=what)


def test_dynamics(pair, rng):
    pin, model, data = pair.pin, pair.model, pair.data
    for _ in range(N_STATES):
        q, qd, qdd = pair.random_state(rng)
        qp, vp, ap = pair.pin_q(q), pair.pin_v(qd), pair.pin_v(qdd)
        close(pair.robot.rnea(q, qd, qdd), pair.from_pin_v(pin.rnea(model, data, qp, vp, ap)), "rnea")
        m = pin.crba(model, data, qp)
        m = np.triu(m) + np.triu(m, 1).T
        close(pair.robot.mass_matrix(q), pair.from_pin_mat(m), "M")
        close(pair.robot.coriolis(q, qd), pair.from_pin_mat(pin.computeCoriolisMatrix(model, data, qp, vp)), "C")
        close(pair.robot.gravity(q), pair.from_pin_v(pin.computeGeneralizedGravity(model, data, qp)), "G")
        tau = rng.uniform(-5, 5, pair.robot.dof)
        close(pair.robot.aba(q, qd, tau), pair.from_pin_v(pin.aba(model, data, qp, vp, pair.pin_v(tau))), "ABA")


def test_kinematics(pair, rng):
    pin, model, data = pair.pin, pair.model, pair.data
    links = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
    for _ in range(N_STATES):
        q, _, _ = pair.random_state(rng)
        qp = pair.pin_q(q)
        pin.forwardKinematics(model, data, qp)
        pin.updateFramePlacements(model, data)
        poses = pair.robot.link_poses(q)
        for name in links:
            close(poses[name], data.oMf[model.getFrameId(name, pin.FrameType.BODY)].homogeneous, f"pose of {name}")
        pin.computeJointJacobians(model, data, qp)
        for name in links[-3:]:
            fid = model.getFrameId(name, pin.FrameType.BODY)
            for ref, pref in (("world_aligned", pin.LOCAL_WORLD_ALIGNED), ("local", pin.LOCAL), ("world", pin.WORLD)):
                j = pin.getFrameJacobian(model, data, fid, pref)
                close(pair.robot.jacobian(q, name, ref), np.asarray(j)[:, pair.vidx], f"J {ref} of {name}")
            close(pair.robot.fk(q, name), data.oMf[fid].homogeneous, f"fk of {name}")


def test_batch_matches_single_calls(pair, rng):
    states = [pair.random_state(rng) for _ in range(7)]
    q, qd, qdd = (np.array(x) for x in zip(*states))
    batch = pair.robot.rnea(q, qd, qdd)
    for k in range(len(q)):
        np.testing.assert_array_equal(batch[k], pair.robot.rnea(q[k], qd[k], qdd[k]))
    mm = pair.robot.mass_matrix(q)
    assert mm.shape == (7, pair.robot.dof, pair.robot.dof)
    np.testing.assert_array_equal(mm[3], pair.robot.mass_matrix(q[3]))
