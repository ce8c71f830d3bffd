"""Kinematics and dynamics of the built-in UR5: pose, Jacobian, M, C, G, and a check that
forward dynamics (ABA) inverts inverse dynamics (RNEA)."""

import numpy as np

import ftarm

robot = ftarm.Robot.builtin("ur5")
q = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])
qd = np.array([0.3, -0.2, 0.1, 0.4, -0.3, 0.2])
qdd = np.array([1.0, 0.5, -0.5, 0.2, 0.1, -0.3])

print("tool0 pose:\n", robot.fk(q, "tool0").round(4))
print("Jacobian (world-aligned):\n", robot.jacobian(q).round(4))
M, C, G = robot.mass_matrix(q), robot.coriolis(q, qd), robot.gravity(q)
tau = robot.rnea(q, qd, qdd)
print("tau = M qdd + C qd + G:", np.allclose(tau, M @ qdd + C @ qd + G))
print("ABA(RNEA(qdd)) == qdd:", np.allclose(robot.aba(q, qd, tau), qdd))
print("holding torque against gravity (N m):", G.round(3))
